//! One declaration per pass: which variants a grid makes of it, and how each
//! specialises its template (entry point, stage, flags, parameters, baked
//! samples). The generator (`ssgi-macros`) loops over [`PASSES`] and
//! validates what each declares; the runtime plans a pass in `ssgi`'s module
//! of the same name (`src/passes/filter.rs` beside `filter.rs` here).
//!
//! A new pass is its template, its declaration here (a module, one line in
//! [`PASSES`], and its [`Key`] and [`PassKind`] at the end of this file), and
//! its plan in the runtime. The flags its templates test need no list of
//! their own: they are those its declaration sets ([`flags`]).

mod adaptive;
mod ambient;
mod composite;
mod downsample;
mod fetch_rate;
mod filter;
mod gbuffer;
mod gradient;
mod occlusion;
mod temporal;
mod upsample;

use crate::constants::{DEFAULT_BITMASK_STEPS, DEFAULT_MARCH_STEPS, TILE_SIZE};
use crate::grid::Grid;
use crate::variant_key::{Axis, Estimator, Method, Signal, Upsampling};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

/// Shader stage of a variant's entry point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// A vertex shader (the scene renderer's raster passes).
    Vertex,
    /// A fragment shader.
    Fragment,
    /// A compute shader (every GI pass).
    Compute,
    /// No entry point: functions and bindings for the app to include in a
    /// shader of its own (the in-app resolve). The generator validates it
    /// through its fragment entry point, then removes that.
    Module,
}

/// A pass's declaration: its name and the variants a grid makes of it.
pub struct Pass {
    /// The pass's name (its module's).
    pub name: &'static str,
    /// The variants `grid` asks for, each with its specialisation.
    pub variants: fn(&Grid) -> Vec<Spec>,
}

/// Every pass, in frame order: the scene renderer's raster passes, then the
/// GI's, then the bench's.
pub const PASSES: [Pass; 11] = [
    gbuffer::PASS,
    downsample::PASS,
    adaptive::PASS,
    occlusion::PASS,
    gradient::PASS,
    temporal::PASS,
    filter::PASS,
    upsample::PASS,
    ambient::PASS,
    composite::PASS,
    fetch_rate::PASS,
];

/// Every variant the grid asks for, pass by pass in frame order.
pub fn variants(grid: &Grid) -> Vec<Spec> {
    PASSES.iter().flat_map(|pass| (pass.variants)(grid)).collect()
}

/// Every `//#if` flag some declaration sets: those of the variants of the
/// [widest grid](Grid::widest). The generator takes a template's test of any
/// other flag for a typo, and fails.
pub fn flags() -> BTreeSet<&'static str> {
    variants(&Grid::widest()).into_iter().flat_map(|spec| spec.flags).collect()
}

/// How one variant specialises its template.
#[derive(Clone, Debug)]
pub struct Spec {
    /// The variant's key.
    pub key: Key,
    /// The template file it is generated from.
    pub template: &'static str,
    /// Its entry point (of a [`Stage::Module`], the one it is validated through).
    pub entry_point: &'static str,
    /// Its entry point's stage.
    pub stage: Stage,
    /// The `//#if` flags it sets.
    pub flags: Vec<&'static str>,
    /// The `//#param` constants it sets, by name, as WGSL literals.
    pub params: BTreeMap<&'static str, String>,
    /// The literal of each sample, for `//#unroll`.
    pub samples: Vec<String>,
}

impl Spec {
    /// A compute variant of `key` from `template`, entry point `main`, with
    /// the flag `generic` if the key is generic.
    pub fn compute(key: Key, template: &'static str) -> Spec {
        Spec {
            key,
            template,
            entry_point: "main",
            stage: Stage::Compute,
            flags: if key.is_generic() { vec!["generic"] } else { Vec::new() },
            params: BTreeMap::new(),
            samples: Vec::new(),
        }
    }

    /// Sets `//#param` constant `name` to the WGSL literal `value`.
    pub fn param(mut self, name: &'static str, value: impl std::fmt::Display) -> Spec {
        self.params.insert(name, value.to_string());
        self
    }

    /// Sets the `//#if` flags `flags`.
    pub fn flags(mut self, flags: &[&'static str]) -> Spec {
        self.flags.extend(flags);
        self
    }

    /// Sets the entry point and its stage.
    pub fn entry(mut self, entry_point: &'static str, stage: Stage) -> Spec {
        (self.entry_point, self.stage) = (entry_point, stage);
        self
    }
}

/// Which pass a variant implements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PassKind {
    /// Scene renderer: shadow map.
    Shadow,
    /// Scene renderer: G-buffer raster.
    Gbuffer,
    /// Depth and normals to the compute resolution.
    Downsample,
    /// The importance map (the paper's preprocessing step).
    Importance,
    /// Tile classification and indirect arguments.
    Classify,
    /// Screen-space ambient occlusion.
    Ssao,
    /// Screen-space directional occlusion with one bounce.
    Ssdo,
    /// The temporal gradient: the previous frame's samples re-evaluated
    /// under this frame's geometry, at one texel per stratum.
    Gradient,
    /// Temporal accumulation of the occlusion pass's signal.
    Temporal,
    /// Geometry-aware bilateral filter.
    Filter,
    /// Joint bilateral upsampling.
    Upsample,
    /// Final lighting from the full-resolution outputs.
    Composite,
    /// Joint bilateral upsampling fused with the final lighting.
    Resolve,
    /// The in-app resolve: a WGSL module for the app's own full-resolution pass.
    Ambient,
    /// The texture fetch rate microbenchmark (bench only).
    FetchRate,
}

impl PassKind {
    /// Lower-case name, as `ssgi variants list` prints it.
    pub fn name(self) -> &'static str {
        match self {
            PassKind::Shadow => "shadow",
            PassKind::Gbuffer => "gbuffer",
            PassKind::Downsample => "downsample",
            PassKind::Importance => "importance",
            PassKind::Classify => "classify",
            PassKind::Ssao => "ssao",
            PassKind::Ssdo => "ssdo",
            PassKind::Gradient => "gradient",
            PassKind::Temporal => "temporal",
            PassKind::Filter => "filter",
            PassKind::Upsample => "upsample",
            PassKind::Composite => "composite",
            PassKind::Resolve => "resolve",
            PassKind::Ambient => "ambient",
            PassKind::FetchRate => "fetch_rate",
        }
    }
}

/// The key of one shader variant. `None` in a specialisable field is the
/// generic variant, which reads that value from a uniform at run time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Key {
    /// Scene renderer: the shadow map's vertex stage.
    ShadowVertex,
    /// Scene renderer: the G-buffer's vertex stage.
    GbufferVertex,
    /// Scene renderer: the G-buffer's fragment stage.
    GbufferFragment,
    /// Depth and normals to 1/`scale`.
    Downsample {
        /// 2 or 4; `None`: generic.
        scale: Option<u32>,
        /// Also the back-face layer's depth, at the front's representative
        /// texel ([`Key::Occlusion::back_faces`]).
        back_faces: bool,
    },
    /// The importance map, one value per `tile`-pixel tile.
    Importance {
        /// Tile edge in pixels.
        tile: u32,
    },
    /// The budget's table from importance bins to sample-count levels.
    ClassifyLevels,
    /// Tile classification into one list per sample count.
    Classify,
    /// Indirect dispatch arguments from the tile lists.
    ClassifyArgs,
    /// The occlusion pass (SSAO or SSDO) over `tile`-pixel tiles.
    Occlusion {
        /// Which method and signal layout.
        signal: Signal,
        /// How a sample counts as blocked.
        estimator: Estimator,
        /// The estimator's steps, baked in: march's per radius (2, 4, 8), the
        /// bitmask's per slice side (2, 3, 6); 0 for the others
        /// ([`Estimator::key_steps`]).
        steps: u32,
        /// Samples per pixel, baked in; `None`: generic.
        samples: Option<u32>,
        /// Tile edge in pixels (the workgroup edge).
        tile: u32,
        /// The subset of the temporal set it bakes in (temporal accumulation,
        /// frame `f` runs phase `f mod` [`TEMPORAL_PHASES`](crate::constants::TEMPORAL_PHASES)):
        /// samples `phase·n` to `(phase + 1)·n − 1`. Phase 0 is the first `n`,
        /// the set of uniform sampling. The generic variant reads its frame's
        /// subset from its uniform: always 0.
        phase: u32,
        /// Reads the back-face layer (the depth of the nearest back faces):
        /// an estimator that assumes a thickness takes each occluder's own
        /// where the layer shows its back ([`Estimator::uses_thickness`]).
        back_faces: bool,
    },
    /// The temporal gradient (A-SVGF's change detection): at one texel per
    /// stratum, the occlusion of the previous frame's subset and rotation
    /// under this frame's geometry, against the previous frame's own value.
    /// Generic (the subset read from its uniform), so that one variant
    /// serves every sample count and phase.
    Gradient {
        /// The signal whose change it measures.
        signal: Signal,
        /// How a sample counts as blocked, as the occlusion pass's.
        estimator: Estimator,
        /// The estimator's steps, as the occlusion pass's.
        steps: u32,
        /// Reprojection by the app's motion vectors (else by the cameras).
        motion: bool,
    },
    /// Temporal accumulation: the history reprojected into this frame and
    /// blended with its signal, before the filter.
    Temporal {
        /// The signal it accumulates.
        signal: Signal,
        /// Reprojection by the app's motion vectors (else by the cameras).
        motion: bool,
        /// Caps each history by the temporal gradient ([`Key::Gradient`]).
        gradient: bool,
        /// Reads the geometry from the downsampling's packed guides (at a
        /// reduced scale), else from the depth and normals (full resolution),
        /// as [`Key::Filter`]'s `guides`.
        guides: bool,
    },
    /// One pass of the geometry-aware bilateral filter.
    Filter {
        /// The signal it filters.
        signal: Signal,
        /// Kernel edge; `None`: generic.
        kernel: Option<u32>,
        /// Which pass.
        axis: Axis,
        /// Reads the geometry from the downsampling's packed guides (view
        /// distance and decoded normal in one texel: one fetch a neighbour
        /// in place of two, at a reduced scale), else from the depth and
        /// normals (full resolution, where there is no downsampling).
        guides: bool,
    },
    /// Joint bilateral upsampling into the full-resolution signals.
    Upsample {
        /// The signal it upsamples.
        signal: Signal,
        /// Kernel and scale; `None`: generic.
        upsampling: Option<Upsampling>,
    },
    /// The fused resolve: joint bilateral upsampling into the lighting.
    Resolve {
        /// The signal it upsamples.
        signal: Signal,
        /// Kernel and scale; `None`: generic.
        upsampling: Option<Upsampling>,
    },
    /// The in-app resolve: a WGSL module of functions (no entry point) that
    /// the app's own full-resolution pass calls, upsampling the
    /// compute-resolution signals at its pixel (see `ssgi::AmbientModule`).
    Ambient {
        /// The signal it reads.
        signal: Signal,
        /// Kernel and scale; `None`: the full resolution, nothing to upsample
        /// (the module is never generic).
        upsampling: Option<Upsampling>,
    },
    /// The lighting from full-resolution signals; `None`: without GI.
    Composite {
        /// The signal it lights with.
        signal: Option<Signal>,
    },
    /// The fetch rate microbenchmark.
    FetchRate {
        /// Scattered addresses (else coherent).
        scattered: bool,
        /// With the fetches (else only their address arithmetic).
        fetch: bool,
    },
}

impl Key {
    /// The pass the variant implements.
    pub fn pass(self) -> PassKind {
        match self {
            Key::ShadowVertex => PassKind::Shadow,
            Key::GbufferVertex | Key::GbufferFragment => PassKind::Gbuffer,
            Key::Downsample { .. } => PassKind::Downsample,
            Key::Importance { .. } => PassKind::Importance,
            Key::ClassifyLevels | Key::Classify | Key::ClassifyArgs => PassKind::Classify,
            Key::Occlusion { signal, .. } if signal.method() == Method::Ssao => PassKind::Ssao,
            Key::Occlusion { .. } => PassKind::Ssdo,
            Key::Gradient { .. } => PassKind::Gradient,
            Key::Temporal { .. } => PassKind::Temporal,
            Key::Filter { .. } => PassKind::Filter,
            Key::Upsample { .. } => PassKind::Upsample,
            Key::Resolve { .. } => PassKind::Resolve,
            Key::Ambient { .. } => PassKind::Ambient,
            Key::Composite { .. } => PassKind::Composite,
            Key::FetchRate { .. } => PassKind::FetchRate,
        }
    }

    /// Whether this is a generic variant (its specialisation read at run time).
    pub fn is_generic(self) -> bool {
        matches!(
            self,
            Key::Downsample { scale: None, .. }
                | Key::Occlusion { samples: None, .. }
                | Key::Filter { kernel: None, .. }
                | Key::Upsample { upsampling: None, .. }
                | Key::Resolve { upsampling: None, .. }
        )
    }
}

/// Suffix of the tile-size-specialised keys: none for the default size.
fn tile_suffix(tile: u32) -> String {
    if tile == TILE_SIZE {
        String::new()
    } else {
        format!("_t{tile}")
    }
}

/// Suffix of march's and the bitmask's keys at other than their default
/// step count: `_m4`, `_b3`.
fn steps_suffix(estimator: Estimator, steps: u32) -> String {
    match estimator {
        Estimator::March if steps != DEFAULT_MARCH_STEPS => format!("_m{steps}"),
        Estimator::Bitmask if steps != DEFAULT_BITMASK_STEPS => format!("_b{steps}"),
        _ => String::new(),
    }
}

/// Suffix of the keys that read the back-face layer.
fn back_suffix(back_faces: bool) -> &'static str {
    if back_faces {
        "_back"
    } else {
        ""
    }
}

impl fmt::Display for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let jbu = |f: &mut fmt::Formatter<'_>, pass: &str, signal: Signal, u: Option<Upsampling>| match u {
            Some(u) => write!(f, "{pass}_{}_k{}_x{}", signal.name(), u.kernel, u.scale),
            None => write!(f, "{pass}_{}_generic", signal.name()),
        };
        match *self {
            Key::ShadowVertex => f.write_str("shadow_vertex"),
            Key::GbufferVertex => f.write_str("gbuffer_vertex"),
            Key::GbufferFragment => f.write_str("gbuffer_fragment"),
            Key::Downsample { scale, back_faces } => {
                let scale = scale.map_or("generic".to_string(), |s| format!("x{s}"));
                write!(f, "downsample_{scale}{}", back_suffix(back_faces))
            }
            Key::Importance { tile } => write!(f, "importance{}", tile_suffix(tile)),
            Key::ClassifyLevels => f.write_str("classify_levels"),
            Key::Classify => f.write_str("classify"),
            Key::ClassifyArgs => f.write_str("classify_args"),
            Key::Occlusion { signal, estimator, steps, samples: Some(n), tile, phase, back_faces } => {
                let phase = if phase > 0 { format!("_p{phase}") } else { String::new() };
                let (e, m) = (estimator.suffix(), steps_suffix(estimator, steps));
                let (t, b) = (tile_suffix(tile), back_suffix(back_faces));
                write!(f, "{}_s{n}{e}{m}{b}{t}{phase}", signal.name())
            }
            Key::Occlusion { signal, estimator, steps, samples: None, tile, back_faces, .. } => {
                let (e, m) = (estimator.suffix(), steps_suffix(estimator, steps));
                let (t, b) = (tile_suffix(tile), back_suffix(back_faces));
                write!(f, "{}_generic{e}{m}{b}{t}", signal.name())
            }
            Key::Gradient { signal, estimator, steps, motion } => {
                let (e, s) = (estimator.suffix(), steps_suffix(estimator, steps));
                write!(f, "gradient_{}{e}{s}{}", signal.name(), if motion { "_motion" } else { "" })
            }
            Key::Temporal { signal, motion, gradient, guides } => {
                let (m, g) = (if motion { "_motion" } else { "" }, if guides { "_guides" } else { "" });
                write!(f, "temporal_{}{m}{}{g}", signal.name(), if gradient { "_gradient" } else { "" })
            }
            Key::Filter { signal, kernel, axis, guides } => {
                let kernel = kernel.map_or("_generic".to_string(), |k| format!("_k{k}"));
                let guides = if guides { "_guides" } else { "" };
                write!(f, "filter_{}{kernel}{}{guides}", signal.name(), axis.suffix())
            }
            Key::Upsample { signal, upsampling } => jbu(f, "upsample", signal, upsampling),
            Key::Resolve { signal, upsampling } => jbu(f, "resolve", signal, upsampling),
            Key::Ambient { signal, upsampling: None } => write!(f, "ambient_{}_full", signal.name()),
            Key::Ambient { signal, upsampling } => jbu(f, "ambient", signal, upsampling),
            Key::Composite { signal } => write!(f, "composite_{}", signal.map_or("none", Signal::name)),
            Key::FetchRate { scattered, fetch } => write!(
                f,
                "fetch_rate_{}{}",
                if scattered { "scattered" } else { "coherent" },
                if fetch { "" } else { "_alu" }
            ),
        }
    }
}
