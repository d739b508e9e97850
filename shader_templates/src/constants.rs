//! Constants and ranges shared by the CPU side and the WGSL, defined once.
//! The generator substitutes each into every template that declares it as
//! `const NAME: T = …; //#param` ([`WGSL`]); the macro checks a grid against
//! the ranges, and the runtime sizes its buffers and uniforms with them.

/// The Halton period: sample counts are multiples of it (see [`crate::halton`]).
pub const SAMPLE_PERIOD: u32 = 10;
/// The sample counts a variant may bake in.
pub const SAMPLE_COUNTS: [u32; 5] = [10, 20, 30, 40, 50];
/// The largest sample count; also the length of the generic variants' sample array.
pub const MAX_SAMPLES: u32 = 50;
/// Edges of the bilateral filter's kernel (1, no filter, needs no variant).
pub const FILTER_KERNELS: [u32; 4] = [3, 5, 7, 9];
/// Edges of the joint bilateral upsampling's kernel: 2 is the bilinear
/// footprint (the four texels around the pixel's centre, weighted
/// bilinearly), 3 and 5 the texels around the nearest one (a Gaussian).
pub const UPSAMPLE_KERNELS: [u32; 3] = [2, 3, 5];
/// Resolution scales: the compute resolution is 1/scale of the frame.
pub const SCALES: [u32; 3] = [1, 2, 4];
/// The default tile edge in pixels at the compute resolution; also the
/// workgroup edge of the per-pixel passes (8 × 8 = 64 invocations).
pub const TILE_SIZE: u32 = 8;
/// The tile edges a grid may ask for.
pub const TILE_SIZES: [u32; 2] = [8, 16];
/// Bins of the importance histogram that the adaptive budget is met over.
pub const HISTOGRAM_BINS: u32 = 64;
/// Sample-count levels the adaptive classification can hold (two `vec4<u32>`).
pub const MAX_LEVELS: u32 = 8;
/// Temporal accumulation: frame `f` takes subset `f mod TEMPORAL_PHASES` of a
/// set `TEMPORAL_PHASES` times the per-frame count (10 per frame: the 50-sample
/// set over 5 frames). 5 is the Halton period's azimuth base.
pub const TEMPORAL_PHASES: u32 = 5;
/// The longest temporal history, in frames, a configuration may ask for.
pub const MAX_HISTORY: u32 = 255;
/// The temporal gradient's strata: one texel in each `STRATUM` × `STRATUM`
/// block re-evaluates the previous frame's samples. A-SVGF takes 3 × 3; 4 × 4
/// costs 0.56× that and detects as well (docs/temporal.md, stop 39).
pub const STRATUM: u32 = 4;
/// The largest gain of the temporal gradient a configuration may ask for.
pub const MAX_GRADIENT_GAIN: f32 = 64.0;
/// The step counts a `march` variant may bake in: it steps along each
/// sample's segment by at most radius / steps, the sample point included.
/// With 2, a segment longer than half the radius tests its midpoint and its
/// end, a shorter one its end alone; more steps find thinner occluders at
/// more depth fetches ([`Estimator::depth_fetches`](crate::variant_key::Estimator::depth_fetches)).
pub const MARCH_STEPS: [u32; 3] = [2, 4, 8];
/// The default step count of the `march` estimator (variant names carry
/// `_m4`, `_m8` for the others).
pub const DEFAULT_MARCH_STEPS: u32 = 2;
/// The step counts a `bitmask` variant may bake in: it marches each slice
/// this many steps on either side of the pixel, evenly spaced out to the
/// slice's reach, over as many slices as the sample count's depth fetches
/// make ([`Estimator::bitmask_slices`](crate::variant_key::Estimator::bitmask_slices)).
/// 2 and 3 are Bevy's (its Low and Medium presets march 2, High and Ultra 3).
pub const BITMASK_STEPS: [u32; 3] = [2, 3, 6];
/// The default step count of the `bitmask` estimator (variant names carry
/// `_b2`, `_b3` for the others). Chosen by the truth (docs/estimators.md):
/// 6 steps over fewer slices beat 3, 4 and 12 at equal fetches.
pub const DEFAULT_BITMASK_STEPS: u32 = 6;
/// Fetches per invocation of the fetch rate microbenchmark.
pub const FETCH_RATE_FETCHES: u32 = 32;

/// `values` in words: "10, 20, 30, 40 or 50", "8 or 16".
pub fn one_of(values: &[u32]) -> String {
    match values {
        [] => String::new(),
        [only] => only.to_string(),
        [rest @ .., last] => {
            format!("{} or {last}", rest.iter().map(u32::to_string).collect::<Vec<_>>().join(", "))
        }
    }
}

/// The constants a template may declare with `//#param`, as WGSL literals.
pub const WGSL: [(&str, u32); 7] = [
    // March's variants set their own; the others never read it.
    ("MARCH_STEPS", DEFAULT_MARCH_STEPS),
    // The bitmask's variants set their own; the others never read it.
    ("BITMASK_STEPS", DEFAULT_BITMASK_STEPS),
    ("HISTOGRAM_BINS", HISTOGRAM_BINS),
    ("MAX_LEVELS", MAX_LEVELS),
    ("MAX_SAMPLES", MAX_SAMPLES),
    ("FETCHES", FETCH_RATE_FETCHES),
    ("STRATUM", STRATUM),
];

const _: () = assert!(MAX_SAMPLES == SAMPLE_COUNTS[SAMPLE_COUNTS.len() - 1]);
const _: () = assert!(SAMPLE_COUNTS.len() as u32 <= MAX_LEVELS);
const _: () = assert!(MARCH_STEPS[0] == DEFAULT_MARCH_STEPS);
const _: () = assert!(BITMASK_STEPS[BITMASK_STEPS.len() - 1] == DEFAULT_BITMASK_STEPS);
