//! The typed key of every shader variant, shared by the generator
//! (`ssgi-macros`), which makes one variant per key, and the runtime, which
//! asks the registry for the key a configuration needs: what one generates is
//! what the other finds. A key's [`Display`](std::fmt::Display) is the
//! variant's name (`ssao_s10`, `filter_ssdo_k7_x`, `resolve_ssdo_ambient_k3_x2`),
//! which `ssgi variants list` prints and file names use.

use crate::constants::{DEFAULT_BITMASK_STEPS, DEFAULT_MARCH_STEPS, TILE_SIZE};
use std::fmt;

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

/// Which screen-space method computes the ambient term.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Method {
    /// Ambient occlusion: a scalar visibility that scales the environment light.
    Ssao,
    /// Directional occlusion of the environment light plus one indirect bounce.
    Ssdo,
    /// No GI: the composite lights with the unoccluded environment (the
    /// baseline the paper's Figure 2 compares against).
    None,
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "ssao" => Ok(Method::Ssao),
            "ssdo" => Ok(Method::Ssdo),
            "none" => Ok(Method::None),
            _ => Err(format!("unknown method `{s}`: expected ssao, ssdo or none")),
        }
    }
}

impl Method {
    /// Lower-case name, as used in variant keys and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Method::Ssao => "ssao",
            Method::Ssdo => "ssdo",
            Method::None => "none",
        }
    }
}

/// How a method's signal travels from the occlusion pass to the lighting.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Signal {
    /// SSAO's visibility.
    Ssao,
    /// SSDO's environment term and bounce, separate (for apps that want them
    /// at full resolution).
    Ssdo,
    /// SSDO's environment and bounce summed into one signal: only the
    /// lighting can be made from it, so it has no separate upsampling.
    SsdoSummed,
    /// SSAO's visibility and its bent normal packed in one rgba16float
    /// signal: r the visibility, gba the bent normal (see [`Signal::bent`]).
    SsaoBent,
    /// SSDO's environment and bounce apart, and the bent normal as a third
    /// signal (rgba16float: r the open fraction, gba the bent normal).
    SsdoBent,
}

impl Signal {
    /// The name in variant keys.
    pub fn name(self) -> &'static str {
        match self {
            Signal::Ssao => "ssao",
            Signal::Ssdo => "ssdo",
            Signal::SsdoSummed => "ssdo_ambient",
            Signal::SsaoBent => "ssao_bent",
            Signal::SsdoBent => "ssdo_bent",
        }
    }

    /// The method whose signal it is.
    pub fn method(self) -> Method {
        match self {
            Signal::Ssao | Signal::SsaoBent => Method::Ssao,
            Signal::Ssdo | Signal::SsdoSummed | Signal::SsdoBent => Method::Ssdo,
        }
    }

    /// Whether it carries the bent normal: the cosine-weighted mean of the
    /// open sample directions (world space, length at most the visibility),
    /// which the filter and upsampling average relative to each texel's
    /// normal. SSAO packs it with its visibility; SSDO carries it as a third
    /// texture ([`Signal::bent_texture`]).
    pub fn bent(self) -> bool {
        matches!(self, Signal::SsaoBent | Signal::SsdoBent)
    }

    /// Whether the bent normal is a texture of its own (SSDO's), not packed
    /// into the signal (SSAO's).
    pub fn bent_texture(self) -> bool {
        self == Signal::SsdoBent
    }

    /// The same layout without the bent normal.
    pub fn without_bent(self) -> Signal {
        match self {
            Signal::SsaoBent => Signal::Ssao,
            Signal::SsdoBent => Signal::Ssdo,
            other => other,
        }
    }

    /// The template flags of the occlusion pass.
    pub fn occlusion_flags(self) -> &'static [&'static str] {
        match self {
            Signal::Ssao => &["ssao"],
            Signal::Ssdo => &["ssdo"],
            Signal::SsdoSummed => &["ssdo", "ambient"],
            Signal::SsaoBent => &["ssao", "bent"],
            Signal::SsdoBent => &["ssdo", "bent"],
        }
    }

    /// The template flags of the passes after it (filter, upsampling, composite).
    pub fn stage_flags(self) -> &'static [&'static str] {
        match self {
            Signal::Ssao => &["ssao"],
            Signal::Ssdo => &["ssdo"],
            Signal::SsdoSummed => &["ambient"],
            Signal::SsaoBent => &["packed", "bent"],
            Signal::SsdoBent => &["ssdo", "bent"],
        }
    }
}

/// How the occlusion pass decides that a sample's direction is blocked
/// (see docs/estimators.md in the repository). Each is its own variant, unrolled. The
/// default, `March`, is what `ssgi bench --estimators` chose: the lowest
/// error to the ray-traced truth on every scene, within 1.3× the paper's
/// occlusion time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "lowercase"))]
pub enum Estimator {
    /// The paper's test: the sample point lies behind the depth buffer (by
    /// more than the bias), faded out beyond the radius.
    Point,
    /// The point test, counted only within an assumed thickness behind the
    /// visible surface (`thickness` × radius), fading out over a second
    /// thickness: a point farther behind is taken to be in free space behind
    /// the surface.
    Thickness,
    /// The point test, counted only when the visible surface that hides the
    /// sample point lies within the sample's reach of the pixel (fading out
    /// to twice that distance): an occluder nearer to the pixel than the
    /// sample point most likely crosses the segment to it, one farther away
    /// (in front, towards the camera) most likely does not.
    Reach,
    /// The ray test the ground truth makes, against a depth buffer of
    /// assumed thickness: points along the segment from the pixel to the
    /// sample point, at most radius / steps apart (2, 4 or 8 steps per
    /// radius, [`MARCH_STEPS`](crate::constants::MARCH_STEPS), a variant
    /// each) and the sample point last, each tested as `Thickness` tests its
    /// point; the segment is blocked if any is. A segment shorter than one
    /// step tests its sample point alone ([`Estimator::depth_fetches`]).
    #[default]
    March,
    /// The visibility bitmask (Therrien, Levesque and Gilet 2023): in place
    /// of the Halton segments, [`Estimator::bitmask_slices`] planes through
    /// the pixel's eye ray, each marched 2, 3 or 6 steps on either side
    /// ([`BITMASK_STEPS`](crate::constants::BITMASK_STEPS), a variant each);
    /// each depth sample occupies the sectors, of 32 across the
    /// slice's half circle above the surface, between its front and its
    /// back (`thickness` × radius behind), and the mask is read with the
    /// sectors' cosine weights. SSDO's bounce comes from the sectors each
    /// sample newly occupies. Each slice reaches its own fraction of the
    /// radius in [0.1, 1), as each of the truth's rays does.
    Bitmask,
}

impl Estimator {
    /// Every estimator, in the grid's order.
    pub const ALL: [Estimator; 5] =
        [Estimator::Point, Estimator::Thickness, Estimator::Reach, Estimator::March, Estimator::Bitmask];

    /// The name in grids, the command line and results.
    pub fn name(self) -> &'static str {
        match self {
            Estimator::Point => "point",
            Estimator::Thickness => "thickness",
            Estimator::Reach => "reach",
            Estimator::March => "march",
            Estimator::Bitmask => "bitmask",
        }
    }

    /// Whether it reads the `thickness` setting, and so takes each
    /// occluder's own thickness from a back-face layer where one is given.
    pub fn uses_thickness(self) -> bool {
        matches!(self, Estimator::Thickness | Estimator::March | Estimator::Bitmask)
    }

    /// Depth fetches for a sample whose segment is `reach` × the radius long
    /// (a [`HemisphereSample`](crate::halton::HemisphereSample)'s `radius`):
    /// march steps by at most radius / `march_steps`, the others test the
    /// sample point alone. estimator.wgsl computes the same count.
    /// The bitmask has no segments: see [`Estimator::pixel_depth_fetches`].
    pub fn depth_fetches(self, reach: f32, march_steps: u32) -> u32 {
        match self {
            Estimator::March => ((reach * march_steps as f32).ceil() as u32).max(1),
            _ => 1,
        }
    }

    /// Depth fetches of one pixel at `samples` samples, at most (an
    /// off-screen step fetches nothing), `steps` its key's
    /// ([`Estimator::key_steps`]): the Halton set's segments, or the
    /// bitmask's slices × 2 × steps.
    pub fn pixel_depth_fetches(self, samples: u32, steps: u32) -> u32 {
        match self {
            Estimator::Bitmask => Estimator::bitmask_slices(samples, steps) * 2 * steps,
            _ => crate::halton::hemisphere_samples(samples).iter().map(|s| self.depth_fetches(s.radius, steps)).sum(),
        }
    }

    /// The step count a variant of this estimator bakes in: `march_steps`
    /// (per radius) for march, `bitmask_steps` (per slice side) for the
    /// bitmask, 0 for the others (they take no steps), so that a key never
    /// differs by a setting its shader ignores.
    pub fn key_steps(self, march_steps: u32, bitmask_steps: u32) -> u32 {
        match self {
            Estimator::March => march_steps,
            Estimator::Bitmask => bitmask_steps,
            _ => 0,
        }
    }

    /// The bitmask's slices at `samples` samples and `steps` steps a side:
    /// as many depth fetches, rounded, at 2 × steps a slice (at the default
    /// 6: 10 → 1, 20 → 2, 30 → 3, 40 → 3, 50 → 4; at Bevy's 3: 20 → 3, its
    /// High preset). estimator.wgsl computes the same count.
    pub fn bitmask_slices(samples: u32, steps: u32) -> u32 {
        ((samples + steps) / (2 * steps)).max(1)
    }

    /// Whether its variants bake the Halton set (and so the temporal
    /// subsets): every estimator but the bitmask.
    pub fn uses_halton_set(self) -> bool {
        self != Estimator::Bitmask
    }

    /// The estimator of a name.
    pub fn from_name(name: &str) -> Option<Estimator> {
        Estimator::ALL.into_iter().find(|e| e.name() == name)
    }

    /// The template flag (`//#if march`, …).
    pub fn flag(self) -> &'static str {
        self.name()
    }

    /// Suffix of variant names: none for the default.
    fn suffix(self) -> &'static str {
        match self {
            Estimator::Point => "_point",
            Estimator::Thickness => "_thick",
            Estimator::Reach => "_reach",
            Estimator::March => "",
            Estimator::Bitmask => "_bitmask",
        }
    }
}

impl fmt::Display for Estimator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Estimator {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Estimator::from_name(s).ok_or_else(|| format!("`{s}`: expected point, thickness, reach, march or bitmask"))
    }
}

/// Which pass of the bilateral filter: the separable x and y passes (the
/// filter) or the 2D kernel (for comparison).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    /// Horizontal pass of the separable filter.
    X,
    /// Vertical pass of the separable filter.
    Y,
    /// The whole 2D kernel in one pass.
    Both,
}

impl Axis {
    /// The template's `AXIS` constant.
    pub fn index(self) -> u32 {
        self as u32
    }

    fn suffix(self) -> &'static str {
        match self {
            Axis::X => "_x",
            Axis::Y => "_y",
            Axis::Both => "",
        }
    }
}

/// A joint bilateral upsampling's specialisation: kernel edge and scale.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Upsampling {
    /// Kernel edge at the compute resolution (2, the bilinear footprint; 3 or 5).
    pub kernel: u32,
    /// The compute resolution is 1/scale of the frame (2 or 4).
    pub scale: u32,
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
