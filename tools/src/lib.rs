//! ssgi-tools: the `ssgi` command and what it is built from, on top of the
//! embeddable `ssgi` library: the paper's scenes and OBJ loading
//! ([`scenes`]), the G-buffer renderer and frame driver ([`frame`]), GPU
//! timing ([`timing`]), PNG/EXR output ([`output`]), the ray-traced ground
//! truth ([`ground_truth`]), the app's own lighting pass with ssgi's
//! in-app resolve ([`lighting`]), error metrics ([`metrics`]), the bench
//! ([`bench`](mod@bench)), shader emission with naga's back ends ([`emit`]),
//! the files of one frame ([`snapshot`]), a configuration written out as
//! what reproduces it ([`describe`]) and the interactive viewer ([`viewer`]).

pub mod bench;
pub mod describe;
pub mod emit;
pub mod error;
pub mod frame;
pub mod ground_truth;
pub mod lighting;
pub mod metrics;
pub mod output;
pub mod scenes;
pub mod snapshot;
pub mod timing;
pub mod viewer;

pub use error::{Error, Result};

/// The default grid: both methods, every estimator (march and the bitmask
/// at each step count), every sample count, every kernel,
/// scale and tile size, the adaptive passes, the 2D filter (for measuring against the
/// separable one, which is the default), the generic variants and the fetch
/// rate microbenchmark (for the bench), the scene renderer's raster passes,
/// the bent-normal variants and those that read the back-face layer.
pub static DEFAULT_VARIANTS: ssgi::Registry = ssgi::variants! {
    method: [ssao, ssdo],
    estimator: [point, thickness, reach, march, bitmask],
    march_steps: [2, 4, 8],
    bitmask_steps: [2, 3, 6],
    samples: [10, 20, 30, 40, 50],
    filter_kernel: [3, 5, 7, 9],
    upsample_kernel: [2, 3, 5],
    scale: [1, 2, 4],
    tile_size: [8, 16],
    adaptive: true,
    gbuffer: true,
    filter_2d: true,
    generic: true,
    fetch_rate: true,
    temporal: true,
    bent_normals: true,
    back_faces: true,
};
