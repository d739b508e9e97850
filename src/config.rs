//! The one settings struct of an ssgi [`Pipeline`](crate::Pipeline).

use crate::constants::{
    one_of, BITMASK_STEPS, DEFAULT_BITMASK_STEPS, DEFAULT_MARCH_STEPS, FILTER_KERNELS, MARCH_STEPS, MAX_GRADIENT_GAIN,
    MAX_HISTORY, SAMPLE_COUNTS, SCALES, TILE_SIZES, UPSAMPLE_KERNELS,
};
use crate::passes::Plan;
use crate::registry::Registry;
pub use crate::variant_key::{Estimator, Method};
use crate::Error;
use ssgi_templates::grid::Lack;

/// Parses a frame size `WIDTHxHEIGHT` (each side a whole number; validity
/// against the adapter is checked when the pipeline is made).
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once('x').ok_or_else(|| format!("size `{s}` is not WIDTHxHEIGHT"))?;
    let side = |v: &str| v.trim().parse::<u32>().map_err(|_| format!("size `{s}`: `{v}` is not a whole number"));
    Ok((side(w)?, side(h)?))
}

/// The environment light: sky radiance above, ground radiance below, blended
/// linearly in the cosine to `up`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EnvironmentLight {
    /// Radiance seen looking straight up (linear RGB, ≥ 0). Default (0.7, 0.78, 0.95).
    pub sky: [f32; 3],
    /// Radiance seen looking straight down (linear RGB, ≥ 0). Default (0.3, 0.26, 0.2).
    pub ground: [f32; 3],
    /// World-space up direction (any length > 0). Default +y.
    pub up: [f32; 3],
}

impl Default for EnvironmentLight {
    fn default() -> Self {
        Self { sky: [0.7, 0.78, 0.95], ground: [0.3, 0.26, 0.2], up: [0.0, 1.0, 0.0] }
    }
}

/// Which kind of variant runs the passes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Shader {
    /// One variant per configuration, its sample count, kernels, scale and
    /// Halton set baked in as constants and unrolled (ssgi's way).
    #[default]
    Specialised,
    /// One variant per pass that reads them from a uniform, as most engines
    /// ship SSAO; generated with `generic: true`, for comparison.
    Generic,
}

impl std::str::FromStr for Shader {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "specialised" => Ok(Shader::Specialised),
            "generic" => Ok(Shader::Generic),
            _ => Err(format!("unknown shader `{s}`: expected specialised or generic")),
        }
    }
}

impl Shader {
    /// Lower-case name, as the command line spells it.
    pub fn name(self) -> &'static str {
        match self {
            Shader::Specialised => "specialised",
            Shader::Generic => "generic",
        }
    }
}

/// The full-resolution results an app asks the pipeline for. The pipeline
/// builds only the passes and textures these need ("model only what a scene
/// requires"):
///
/// | asked for | full-resolution passes (scale > 1) | full-resolution textures |
/// |---|---|---|
/// | lighting only ([`Outputs::LIGHTING`]) | one fused resolve (upsampling into the composite) | the lighting |
/// | occlusion and/or bounce | joint bilateral upsampling | occlusion (and SSDO's bounce) |
/// | lighting and occlusion and/or bounce ([`Outputs::ALL`]) | upsampling, then the composite (the paper's) | all three |
/// | nothing ([`Outputs::NONE`]) | none: the compute-resolution signals only ([`Pipeline::signal`](crate::Pipeline::signal)) | none |
/// | the in-app resolve alone ([`Outputs::AMBIENT`]) | none: the app's own pass resolves ([`Pipeline::ambient`](crate::Pipeline::ambient)) | none |
///
/// Bent normals ([`Outputs::bent_normals`]) ride with the occlusion through
/// the filter and the upsampling: SSAO packs them into its signal (its
/// occlusion texture is then Rgba16Float, r the visibility), SSDO carries
/// them as a third signal.
///
/// SSDO's upsampling writes its occlusion and bounce together, so asking for
/// either gives both. At scale 1 the last compute-resolution stage writes
/// the occlusion (and bounce) and the composite reads them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Outputs {
    /// The lit composite, [`Pipeline::lighting`](crate::Pipeline::lighting);
    /// needs the albedo and direct-light inputs.
    pub lighting: bool,
    /// Full-resolution occlusion, [`Pipeline::occlusion`](crate::Pipeline::occlusion).
    pub occlusion: bool,
    /// Full-resolution bounce (SSDO), [`Pipeline::bounce`](crate::Pipeline::bounce).
    pub bounce: bool,
    /// The in-app resolve, [`Pipeline::ambient`](crate::Pipeline::ambient):
    /// a WGSL module and its bind group with which the app's own
    /// full-resolution pass (its lighting, say) upsamples the GI at its
    /// pixel, so that ssgi runs no full-resolution pass for it. Needs a
    /// method; reads no albedo or direct light (the app's pass has them).
    #[cfg_attr(feature = "serde", serde(default))]
    pub ambient: bool,
    /// Full-resolution bent normals, [`Pipeline::bent_normals`](crate::Pipeline::bent_normals):
    /// the occlusion pass also averages its open directions, and the filter
    /// and upsampling carry that relative to each texel's normal, packed
    /// with SSAO's visibility or as SSDO's third signal. Needs a Halton
    /// estimator (not the bitmask), no temporal accumulation, and a grid
    /// with `bent_normals: true`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub bent_normals: bool,
}

impl Outputs {
    /// The lighting, the occlusion and the bounce (the paper's separate
    /// upsampling and composite).
    pub const ALL: Outputs =
        Outputs { lighting: true, occlusion: true, bounce: true, ambient: false, bent_normals: false };
    /// The lighting alone, through the fused resolve.
    pub const LIGHTING: Outputs =
        Outputs { lighting: true, occlusion: false, bounce: false, ambient: false, bent_normals: false };
    /// The full-resolution occlusion alone (and SSDO's bounce, which its
    /// upsampling writes with it): no albedo or direct light needed for SSAO.
    pub const OCCLUSION: Outputs =
        Outputs { lighting: false, occlusion: true, bounce: false, ambient: false, bent_normals: false };
    /// No full-resolution output: the compute-resolution signals only.
    pub const NONE: Outputs =
        Outputs { lighting: false, occlusion: false, bounce: false, ambient: false, bent_normals: false };
    /// The in-app resolve alone: no full-resolution pass of ssgi's; the
    /// app's own pass includes the module ([`Pipeline::ambient`](crate::Pipeline::ambient)).
    pub const AMBIENT: Outputs =
        Outputs { lighting: false, occlusion: false, bounce: false, ambient: true, bent_normals: false };

    /// Whether any full-resolution signal (occlusion, bounce or bent normals) is asked for.
    pub fn signals(self) -> bool {
        self.occlusion || self.bounce || self.bent_normals
    }

    /// Whether the lit result is asked for, from ssgi's resolve or the app's.
    pub fn lit(self) -> bool {
        self.lighting || self.ambient
    }

    /// The comma list `ssgi render --outputs` takes: `final`, `occlusion`,
    /// `bounce`, `ambient`, `bent_normals`.
    pub fn names(self) -> Vec<&'static str> {
        [
            (self.lighting, "final"),
            (self.occlusion, "occlusion"),
            (self.bounce, "bounce"),
            (self.ambient, "ambient"),
            (self.bent_normals, "bent_normals"),
        ]
        .into_iter()
        .filter_map(|(on, name)| on.then_some(name))
        .collect()
    }
}

impl Default for Outputs {
    fn default() -> Self {
        Outputs::ALL
    }
}

impl std::str::FromStr for Outputs {
    type Err = String;
    /// A comma list of `final`, `occlusion`, `bounce`, `ambient` and `bent_normals`, or `none`.
    fn from_str(s: &str) -> Result<Self, String> {
        let mut outputs = Outputs::NONE;
        for name in s.split(',').map(str::trim) {
            match name {
                "final" => outputs.lighting = true,
                "occlusion" => outputs.occlusion = true,
                "bounce" => outputs.bounce = true,
                "ambient" => outputs.ambient = true,
                "bent_normals" => outputs.bent_normals = true,
                "none" => {}
                _ => {
                    return Err(format!(
                        "unknown output `{name}`: expected a comma list of final, occlusion, bounce, ambient, bent_normals (or none)"
                    ))
                }
            }
        }
        Ok(outputs)
    }
}

/// A set of sample counts (10, 20, 30, 40, 50): bit k stands for 10·(k + 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(into = "Vec<u32>", try_from = "Vec<u32>"))]
pub struct SampleSet(u8);

impl SampleSet {
    /// 10, 20, 30, 40 and 50.
    pub const ALL: SampleSet = SampleSet(0b11111);

    /// The set of `counts`; each must be one of 10, 20, 30, 40, 50.
    pub fn new(counts: &[u32]) -> Result<Self, Error> {
        let mut bits = 0u8;
        for &c in counts {
            if !SAMPLE_COUNTS.contains(&c) {
                return Err(invalid("adaptive counts", c, &one_of(&SAMPLE_COUNTS)));
            }
            bits |= 1 << (c / 10 - 1);
        }
        Ok(SampleSet(bits))
    }

    /// The counts, ascending.
    pub fn counts(self) -> Vec<u32> {
        (0..5).filter(|k| self.0 & (1 << k) != 0).map(|k| 10 * (k + 1)).collect()
    }
}

impl From<SampleSet> for Vec<u32> {
    fn from(s: SampleSet) -> Self {
        s.counts()
    }
}

impl TryFrom<Vec<u32>> for SampleSet {
    type Error = Error;
    fn try_from(v: Vec<u32>) -> Result<Self, Error> {
        SampleSet::new(&v)
    }
}

/// The paper's SSDOv: a sample count per tile, from the importance map.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Adaptive {
    /// The counts a tile may get (at least two, each generated). Default all five.
    pub counts: SampleSet,
    /// Target mean samples per pixel over the tiles that show geometry,
    /// between the smallest and the largest count. Default 30.
    pub budget: f32,
    /// Weight of the normal gradient in the importance (finite, ≥ 0). Default 1.
    pub normal_weight: f32,
    /// Weight of the depth gradient, relative to the view distance (finite, ≥ 0). Default 8.
    pub depth_weight: f32,
}

impl Default for Adaptive {
    fn default() -> Self {
        Self { counts: SampleSet::ALL, budget: 30.0, normal_weight: 1.0, depth_weight: 8.0 }
    }
}

/// Temporal accumulation: frame `f` takes subset `f mod 5` of a set five times
/// the per-frame sample count, and a pass at the compute resolution averages
/// the frames (reprojected, with disocclusions rejected) before the filter.
/// A static view gets the 5×-sample estimate after five frames. Needs a grid
/// with `temporal: true`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct Temporal {
    /// Longest history in frames, 1 (no accumulation) to 255: the running
    /// average is the exact mean up to it, an exponential average with weight
    /// 1/`max_history` after. Multiples of 5 keep the subsets evenly weighted.
    /// Default 10.
    pub max_history: u32,
    /// A history texel belongs to the same surface when its view distance is
    /// within this fraction of the reprojected point's (finite, > 0). Default 0.1.
    pub depth_tolerance: f32,
    /// ... and the cosine between its normal and the pixel's is above this,
    /// in [-1, 1). Default 0.8.
    pub normal_threshold: f32,
    /// The view angle a history may span, degrees, > 0 (infinity: no limit).
    /// Screen-space occlusion at a fixed point changes as the view turns, so
    /// a point whose direction from the eye turned by θ since the last frame
    /// keeps at most `view_angle / θ` frames of history, and at least 2 (or
    /// `max_history` if less): a still camera keeps all `max_history`, a
    /// 1°/frame orbit about 2. The turn is the camera's alone, also with
    /// motion vectors. Default 2.
    pub view_angle: f32,
    /// Reproject with the app's motion vectors ([`Inputs::motion`](crate::Inputs::motion),
    /// for moving objects) instead of the two cameras (static geometry). Default false.
    pub motion_vectors: bool,
    /// The temporal gradient's gain, 0 (off) to 64. At one texel in each
    /// 4 × 4 stratum a pass re-evaluates the previous frame's samples (its
    /// subset and rotation) under this frame's geometry; λ, this gain times
    /// their relative change and at most 1, caps the histories within a
    /// stratum of it at 1/λ frames (at least 2, as the view angle's cap). It
    /// catches what the reprojection's depth and normal tests cannot: the
    /// signal changing on geometry that did not (the floor beside a moving
    /// object, and the view-dependent change of screen-space occlusion as
    /// the camera moves). Where nothing moved, λ is 0 and a still camera
    /// keeps its whole history. Uniform sampling only: with adaptive
    /// sampling, whose tiles change sample counts from frame to frame, the
    /// history is capped by the view angle alone. Default 2 (docs/temporal.md:
    /// 4 trades flicker for error, 1 gains little).
    #[cfg_attr(feature = "serde", serde(default))]
    pub gradient: f32,
}

impl Default for Temporal {
    fn default() -> Self {
        Self {
            max_history: 10,
            depth_tolerance: 0.1,
            normal_threshold: 0.8,
            view_angle: 2.0,
            motion_vectors: false,
            gradient: 2.0,
        }
    }
}

/// How many samples each pixel takes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Samples {
    /// Every pixel: 10, 20, 30, 40 or 50 (multiples of the Halton period).
    Uniform(u32),
    /// Per tile, from the importance map.
    Adaptive(Adaptive),
}

impl Samples {
    /// The counts this setting can dispatch, ascending.
    pub fn counts(&self) -> Vec<u32> {
        match self {
            Samples::Uniform(n) => vec![*n],
            Samples::Adaptive(a) => a.counts.counts(),
        }
    }
}

/// Settings of the screen-space GI pipeline. [`Config::validate`] checks each
/// field against its range and against the variants a registry generated.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Config {
    /// SSAO or SSDO. Default SSDO.
    pub method: Method,
    /// Samples per pixel: uniform (10, 20, 30, 40 or 50, multiples of the
    /// Halton period), or adaptive per tile; counts the registry generated.
    /// Default uniform 10.
    pub samples: Samples,
    /// World-space radius of the sampled hemisphere (finite, > 0). Default 1.0.
    pub radius: f32,
    /// Minimum depth difference that counts as occlusion, as a fraction of
    /// the radius, [0, 1). Suppresses self-occlusion where the depth buffer is
    /// coarse; the paper's is 0.02. Default 0 (chosen by `ssgi bench
    /// --estimators`, as are the estimator and thickness).
    pub bias: f32,
    /// How a sample counts as blocked (see [`Estimator`]); the grid's
    /// `estimator:` list must hold it. Default [`Estimator::March`] (the
    /// paper's is [`Estimator::Point`]).
    #[cfg_attr(feature = "serde", serde(default))]
    pub estimator: Estimator,
    /// The `thickness`, `march` and `bitmask` estimators' assumed thickness of what
    /// the depth buffer shows, a fraction of the radius, (0, 64]. Default 0.5.
    #[cfg_attr(feature = "serde", serde(default = "default_thickness"))]
    pub thickness: f32,
    /// The `march` estimator's steps per radius along each sample's
    /// segment: 2, 4 or 8, each a variant of its own (the grid's
    /// `march_steps:` must hold it). More steps miss fewer thin occluders
    /// (buddha's folds) at more depth fetches a sample: 1.6, 2.7 and 4.9 at
    /// 2, 4 and 8 on the 10-sample Halton set. Alone they also find more
    /// assumed-thick solids that are not there; with [`Config::back_faces`]
    /// they pay: measured against the ray-traced truth (docs/estimators.md
    /// in the repository), 4 steps with the layer had a lower error than 2
    /// on every scene at 1.10–1.16× the GI's time on lavapipe, 8 lower again
    /// on most at up to 1.35×. Ignored by the other estimators. Default 2.
    #[cfg_attr(feature = "serde", serde(default = "default_march_steps"))]
    pub march_steps: u32,
    /// The `bitmask` estimator's steps on either side of the pixel along
    /// each slice: 2, 3 or 6, each a variant of its own (the grid's
    /// `bitmask_steps:` must hold it). The sample count sets its depth
    /// fetches, so fewer steps march more slices: at 20 samples, 6 steps
    /// make 2 slices and 3 steps make 3 (Bevy's High preset). 6 beat 3 at
    /// equal fetches against the ray-traced truth (docs/estimators.md in
    /// the repository); 2 and 3 are Bevy's. Ignored by the other
    /// estimators. Default 6.
    #[cfg_attr(feature = "serde", serde(default = "default_bitmask_steps"))]
    pub bitmask_steps: u32,
    /// Take each occluder's own thickness from the back-face layer
    /// ([`Inputs::back_depth`](crate::Inputs::back_depth)) wherever it shows
    /// the occluder's back, and the assumed `thickness` elsewhere. For the
    /// estimators that assume a thickness (thickness, march, bitmask), with
    /// uniform or adaptive sampling, no temporal accumulation and no bent
    /// normals; needs a grid with `back_faces: true`. Default false.
    #[cfg_attr(feature = "serde", serde(default))]
    pub back_faces: bool,
    /// Compute resolution divisor: 1 (full), 2 (half) or 4 (quarter). Default 2.
    pub scale: u32,
    /// Tile edge in pixels at the compute resolution, 8 or 16: the unit the
    /// occlusion pass is dispatched in and (adaptive) the importance map's
    /// cell. Default 8.
    pub tile_size: u32,
    /// Bilateral filter kernel: 1 (off) or odd 3 to 9. Default 7.
    pub filter_kernel: u32,
    /// Joint bilateral upsampling kernel: 2 (the bilinear footprint, four texels), 3 or 5 (unused at scale 1). Default 3.
    pub upsample_kernel: u32,
    /// Depth tolerance of the filter and upsampling, relative to the view
    /// distance (finite, > 0). Default 0.05.
    pub depth_sigma: f32,
    /// Exponent of the normal weight max(n·n₀, 0)^p (finite, ≥ 0). Default 16.
    pub normal_power: f32,
    /// Scale of SSDO's indirect bounce (finite, ≥ 0). Default 1.
    pub bounce_strength: f32,
    /// The environment light (SSDO samples it per direction; SSAO and the
    /// composite use its irradiance).
    pub environment: EnvironmentLight,
    /// Run the bilateral filter as one 2D pass instead of the default two
    /// separable passes (x, then y). The separable filter was measured 1.8
    /// to 5.7× faster at kernels 7 and 9 at equal output (see docs/speed-accuracy.md in the repository).
    /// Needs a grid with `filter_2d: true`. Default false.
    pub filter_2d: bool,
    /// The full-resolution results to produce (see [`Outputs`]). Default
    /// [`Outputs::ALL`]; [`Outputs::LIGHTING`] is the fastest way to the lit
    /// composite (one fused full-resolution pass).
    #[cfg_attr(feature = "serde", serde(default))]
    pub outputs: Outputs,
    /// Most bytes of GPU memory the pipeline may allocate; a frame size that
    /// needs more is an [`Error::OutOfMemory`],
    /// before anything is allocated. `None`: on a CPU adapter the host's
    /// available memory, on a GPU whatever the driver grants. Default `None`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub memory_budget: Option<u64>,
    /// Specialised variants, or the generic ones (uniform sampling only;
    /// needs a grid with `generic: true`). Default specialised.
    #[cfg_attr(feature = "serde", serde(default))]
    pub shader: Shader,
    /// Temporal accumulation of the occlusion pass's signal (see
    /// [`Temporal`]); `None`: every frame on its own. Default `None`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub temporal: Option<Temporal>,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            method: Method::Ssdo,
            samples: Samples::Uniform(10),
            radius: 1.0,
            bias: 0.0,
            estimator: Estimator::default(),
            thickness: default_thickness(),
            march_steps: DEFAULT_MARCH_STEPS,
            bitmask_steps: DEFAULT_BITMASK_STEPS,
            back_faces: false,
            scale: 2,
            tile_size: 8,
            filter_kernel: 7,
            upsample_kernel: 3,
            depth_sigma: 0.05,
            normal_power: 16.0,
            bounce_strength: 1.0,
            environment: EnvironmentLight::default(),
            filter_2d: false,
            outputs: Outputs::ALL,
            memory_budget: None,
            shader: Shader::Specialised,
            temporal: None,
        }
    }
}

fn default_thickness() -> f32 {
    0.5
}

#[cfg(feature = "serde")]
fn default_march_steps() -> u32 {
    DEFAULT_MARCH_STEPS
}

#[cfg(feature = "serde")]
fn default_bitmask_steps() -> u32 {
    DEFAULT_BITMASK_STEPS
}

fn invalid(field: &'static str, value: impl std::fmt::Display, expected: &str) -> Error {
    Error::InvalidConfig { field, value: value.to_string(), expected: expected.to_string() }
}

/// The grid key that lacks a variant the plan needs
/// ([`Grid::lacks`](crate::registry::Grid::lacks)), as the error that names
/// the configuration's field asking for it.
pub(crate) fn not_in_grid(Lack { key, value, has }: Lack) -> Error {
    // The grid's keys are the fields' names, but for these.
    let (field, value) = match (key, value) {
        ("generic", _) => ("shader", "generic".to_string()),
        ("adaptive", _) => ("samples", "adaptive".to_string()),
        ("bent_normals", _) => ("outputs.bent_normals", "on".to_string()),
        ("filter_2d", _) => ("filter_2d", "true".to_string()),
        (key, None) => (key, "on".to_string()),
        (key, Some(value)) => (key, value),
    };
    Error::NotInGrid { field, value, generated: has }
}

impl Config {
    /// Whether SSDO's environment and bounce travel summed in one signal:
    /// when the app asks for the lit result alone (ssgi's lighting or the
    /// in-app resolve), which needs only their sum (the filter and the
    /// upsampling are linear in it). Half the compute-resolution textures,
    /// and one texture fewer read per neighbour.
    pub fn ssdo_summed(&self) -> bool {
        self.method == Method::Ssdo && self.outputs.lit() && !self.outputs.signals()
    }

    /// Whether the temporal gradient runs: temporal accumulation with a gain
    /// above 0, uniform sampling ([`Temporal::gradient`]) and a method.
    pub fn runs_gradient(&self) -> bool {
        let uniform = matches!(self.samples, Samples::Uniform(_));
        self.method != Method::None && uniform && self.temporal.is_some_and(|t| t.gradient > 0.0)
    }

    /// Checks every field's range, then that `registry` generated the variants
    /// this configuration runs: plans its frame, which looks each up
    /// ([`Error::NotInGrid`] names the field whose value the grid lacks).
    pub fn validate(&self, registry: &Registry) -> Result<(), Error> {
        Plan::new(registry, self).map(drop)
    }

    /// Checks every field's range and the rules between fields: what
    /// [`validate`](Self::validate) checks before it plans.
    pub(crate) fn check_ranges(&self) -> Result<(), Error> {
        match self.samples {
            Samples::Uniform(n) if !SAMPLE_COUNTS.contains(&n) => {
                return Err(invalid("samples", n, &one_of(&SAMPLE_COUNTS)));
            }
            Samples::Adaptive(a) => {
                let counts = a.counts.counts();
                if counts.len() < 2 {
                    return Err(invalid(
                        "adaptive counts",
                        format!("{counts:?}"),
                        "at least two of 10, 20, 30, 40, 50",
                    ));
                }
                let (lo, hi) = (counts[0] as f32, counts[counts.len() - 1] as f32);
                if !(a.budget >= lo && a.budget <= hi) {
                    return Err(invalid("budget", a.budget, &format!("a mean sample count from {lo} to {hi}")));
                }
                if !(a.normal_weight.is_finite()
                    && a.normal_weight >= 0.0
                    && a.depth_weight.is_finite()
                    && a.depth_weight >= 0.0)
                {
                    return Err(invalid(
                        "adaptive weights",
                        format!("{} {}", a.normal_weight, a.depth_weight),
                        "finite values >= 0",
                    ));
                }
            }
            Samples::Uniform(_) => {}
        }
        if !(self.radius.is_finite() && self.radius > 0.0) {
            return Err(invalid("radius", self.radius, "a finite world-space radius > 0"));
        }
        if !(self.bias >= 0.0 && self.bias < 1.0) {
            return Err(invalid("bias", self.bias, "a fraction of the radius in [0, 1)"));
        }
        if !(self.thickness > 0.0 && self.thickness <= 64.0) {
            return Err(invalid("thickness", self.thickness, "a fraction of the radius in (0, 64]"));
        }
        if !MARCH_STEPS.contains(&self.march_steps) {
            return Err(invalid("march_steps", self.march_steps, &one_of(&MARCH_STEPS)));
        }
        if !BITMASK_STEPS.contains(&self.bitmask_steps) {
            return Err(invalid("bitmask_steps", self.bitmask_steps, &one_of(&BITMASK_STEPS)));
        }
        if !SCALES.contains(&self.scale) {
            return Err(invalid("scale", self.scale, &one_of(&SCALES)));
        }
        if !TILE_SIZES.contains(&self.tile_size) {
            return Err(invalid("tile_size", self.tile_size, &one_of(&TILE_SIZES)));
        }
        if !(self.filter_kernel == 1 || FILTER_KERNELS.contains(&self.filter_kernel)) {
            let expected = format!("1 (off) or an odd kernel: {}", one_of(&FILTER_KERNELS));
            return Err(invalid("filter_kernel", self.filter_kernel, &expected));
        }
        if !UPSAMPLE_KERNELS.contains(&self.upsample_kernel) {
            return Err(invalid("upsample_kernel", self.upsample_kernel, &one_of(&UPSAMPLE_KERNELS)));
        }
        if !(self.depth_sigma.is_finite() && self.depth_sigma > 0.0) {
            return Err(invalid("depth_sigma", self.depth_sigma, "a finite value > 0"));
        }
        if !(self.normal_power.is_finite() && self.normal_power >= 0.0) {
            return Err(invalid("normal_power", self.normal_power, "a finite value >= 0"));
        }
        if !(self.bounce_strength.is_finite() && self.bounce_strength >= 0.0) {
            return Err(invalid("bounce_strength", self.bounce_strength, "a finite value >= 0"));
        }
        let env = &self.environment;
        if env.sky.iter().chain(&env.ground).any(|c| !(c.is_finite() && *c >= 0.0)) {
            return Err(invalid("environment", format!("{env:?}"), "finite, non-negative sky and ground radiance"));
        }
        let up2: f32 = env.up.iter().map(|c| c * c).sum();
        if !(up2.is_finite() && up2 > 0.0) {
            return Err(invalid("environment.up", format!("{:?}", env.up), "a finite, non-zero direction"));
        }
        if let Some(t) = self.temporal {
            if !(1..=MAX_HISTORY).contains(&t.max_history) {
                return Err(invalid("temporal.max_history", t.max_history, &format!("1 to {MAX_HISTORY} frames")));
            }
            if !(t.depth_tolerance.is_finite() && t.depth_tolerance > 0.0) {
                return Err(invalid("temporal.depth_tolerance", t.depth_tolerance, "a finite fraction > 0"));
            }
            if !(t.normal_threshold >= -1.0 && t.normal_threshold < 1.0) {
                return Err(invalid("temporal.normal_threshold", t.normal_threshold, "a cosine in [-1, 1)"));
            }
            if t.view_angle.is_nan() || t.view_angle <= 0.0 {
                return Err(invalid("temporal.view_angle", t.view_angle, "degrees > 0 (infinity: no limit)"));
            }
            if !(0.0..=MAX_GRADIENT_GAIN).contains(&t.gradient) {
                return Err(invalid(
                    "temporal.gradient",
                    t.gradient,
                    &format!("a gain in [0, {MAX_GRADIENT_GAIN}] (0: off)"),
                ));
            }
            // Its frames take subsets of a Halton set; the bitmask has none.
            if !self.estimator.uses_halton_set() && self.method != Method::None {
                return Err(invalid(
                    "temporal",
                    format!("on with the {} estimator", self.estimator),
                    "off, or an estimator with a Halton set (point, thickness, reach or march)",
                ));
            }
        }

        if self.outputs.bent_normals && self.method != Method::None {
            // Averaged from the Halton set's directions, which the bitmask
            // lacks; the temporal pass does not carry a third signal.
            if !self.estimator.uses_halton_set() {
                return Err(invalid(
                    "outputs.bent_normals",
                    format!("on with the {} estimator", self.estimator),
                    "off, or an estimator with a Halton set (point, thickness, reach or march)",
                ));
            }
            if self.temporal.is_some() {
                return Err(invalid("outputs.bent_normals", "on with temporal accumulation", "off, or temporal off"));
            }
        }

        if self.back_faces && self.method != Method::None {
            if !self.estimator.uses_thickness() {
                return Err(invalid(
                    "back_faces",
                    format!("on with the {} estimator", self.estimator),
                    "off, or an estimator that assumes a thickness (thickness, march or bitmask)",
                ));
            }
            // Not generated: the back-face variants bake uniform sampling's set alone.
            if self.temporal.is_some() {
                return Err(invalid("back_faces", "on with temporal accumulation", "off, or temporal off"));
            }
            if self.outputs.bent_normals {
                return Err(invalid("back_faces", "on with outputs.bent_normals", "off, or bent normals off"));
            }
        }

        if self.shader == Shader::Generic && matches!(self.samples, Samples::Adaptive(_)) {
            return Err(invalid("shader", "generic", "uniform samples (the generic shader has no adaptive path)"));
        }
        if self.outputs.ambient && self.method == Method::None {
            return Err(invalid(
                "outputs.ambient",
                "true with method none",
                "a method (ssao or ssdo): without GI the app's pass has nothing to resolve",
            ));
        }
        Ok(())
    }
}
