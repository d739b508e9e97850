//! ssgi: screen-space global illumination (SSAO, and SSDO with one indirect
//! bounce) on wgpu, after Szentandrás, "Modern methods of realistic lighting
//! in real time": Halton sampling, reduced-resolution computation,
//! geometry-aware bilateral filtering and joint bilateral upsampling.
//!
//! Every shader is a variant generated at compile time by [`variants!`] and
//! validated by naga; the runtime runs the variants a [`Config`] selects.

extern crate self as ssgi;

pub mod bench;
pub mod config;
pub mod emit;
pub mod error;
pub mod frame;
pub mod gpu;
pub mod ground_truth;
pub mod halton;
pub mod memory;
pub mod metrics;
pub mod output;
pub mod passes;
pub mod reference;
pub mod registry;
pub mod scenes;
pub mod timing;
pub mod variant_key;

pub use config::{Adaptive, Config, EnvironmentLight, Method, Outputs, SampleSet, Samples, Shader};
pub use error::{Error, Result};
/// The glam that [`Camera`] takes its matrices from.
pub use glam;
pub use gpu::Gpu;
pub use passes::{AdaptiveBuffer, Camera, Inputs, Pipeline, Target};
pub use registry::Registry;
/// Generates shader variants for a grid; see the crate README.
pub use ssgi_macros::variants;
pub use wgpu;

/// The default grid: both methods, every sample count, every kernel,
/// scale and tile size, the adaptive passes, the 2D filter (for measuring against the
/// separable one, which is the default) and the scene renderer's raster passes.
pub static DEFAULT_VARIANTS: Registry = variants! {
    method: [ssao, ssdo],
    samples: [10, 20, 30, 40, 50],
    filter_kernel: [3, 5, 7, 9],
    upsample_kernel: [3, 5],
    scale: [1, 2, 4],
    tile_size: [8, 16],
    adaptive: true,
    gbuffer: true,
    filter_2d: true,
    generic: true,
    fetch_rate: true,
};
