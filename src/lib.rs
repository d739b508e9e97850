//! ssgi: screen-space global illumination (SSAO, and SSDO with one indirect
//! bounce) on wgpu, after Szentandrás, "Modern methods of realistic lighting
//! in real time": Halton sampling, reduced-resolution computation,
//! geometry-aware bilateral filtering and joint bilateral upsampling.
//!
//! Every shader is a variant generated at compile time by [`variants!`] and
//! validated by naga; the runtime runs the variants a [`Config`] selects.
//! The app brings its device and its G-buffer ([`Inputs`]) and gets
//! occlusion and lighting back ([`Pipeline::lighting`], [`Pipeline::occlusion`]).
//!
//! # Embedding
//!
//! Generate only what the app runs, take a configuration from that grid, and
//! encode the passes into the app's own command encoder:
//!
//! ```no_run
//! use ssgi::wgpu;
//!
//! // SSAO, 10 samples, 5×5 filter, 3×3 upsampling from half resolution:
//! // five variants, each validated by naga while this compiles.
//! static VARIANTS: ssgi::Registry = ssgi::variants! {
//!     method: [ssao],
//!     samples: [10],
//!     filter_kernel: [5],
//!     upsample_kernel: [3],
//!     scale: [2],
//! };
//!
//! fn occlusion(
//!     device: &wgpu::Device,
//!     queue: &wgpu::Queue,
//!     depth: &wgpu::TextureView,   // the app's hardware depth, TEXTURE_BINDING
//!     normals: &wgpu::TextureView, // world-space normals, TEXTURE_BINDING
//!     camera: ssgi::Camera,
//! ) -> Result<(), ssgi::Error> {
//!     // The grid's first configuration, with only the occlusion asked for
//!     // (the lighting would need albedo and direct light too).
//!     let config = ssgi::Config { outputs: ssgi::Outputs::OCCLUSION, radius: 0.5, ..VARIANTS.config() };
//!     // The inputs a configuration reads are checked here; the frame size is theirs.
//!     let inputs =
//!         ssgi::Inputs { depth, normals, albedo: None, direct_light: None, motion: None, back_depth: None, camera, frame: 0 };
//!     let pipeline = ssgi::Pipeline::new(device, queue, &VARIANTS, config, &inputs)?;
//!     let mut encoder = device.create_command_encoder(&Default::default());
//!     pipeline.encode(&mut encoder, &inputs)?;
//!     queue.submit([encoder.finish()]);
//!     let _visibility: &wgpu::Texture = pipeline.occlusion().expect("asked for");
//!     Ok(())
//! }
//! ```
//!
//! `examples/embed` in the repository is the same as a whole app (its own
//! device and a ray-cast G-buffer), built by CI as a crate of its own.
//!
//! # Crates
//!
//! - `ssgi` (this crate): [`Pipeline`], [`Config`], [`Registry`], [`variants!`],
//!   [`Error`], the memory check ([`memory`]) and the CPU reference of every pass
//!   ([`reference`](mod@reference)). Normal dependencies: wgpu, glam, bytemuck, thiserror,
//!   pollster, half and the two below; serde behind the `serde` feature.
//! - `ssgi-macros`: the generator behind [`variants!`].
//! - `ssgi-templates`: the WGSL templates and what the generator and the
//!   runtime share ([`halton`], [`variant_key`], [`constants`], the uniform structs).
//! - `ssgi-tools` (not a dependency of this one): the `ssgi` command, scenes,
//!   ground truth, bench.

#![warn(missing_docs)]

extern crate self as ssgi;

pub mod config;
pub mod error;
pub mod gpu;
pub mod memory;
pub mod passes;
pub mod reference;
pub mod registry;

pub use ssgi_templates::{constants, halton, variant_key};

pub use config::{
    Adaptive, Config, EnvironmentLight, Estimator, Method, Outputs, SampleSet, Samples, Shader, Temporal,
};
pub use error::{Error, Result};
/// The glam that [`Camera`] takes its matrices from.
pub use glam;
pub use gpu::Gpu;
pub use passes::{AdaptiveBuffer, AmbientModule, Camera, Inputs, Pipeline, Target, VariantCache};
pub use registry::Registry;
/// Generates, at compile time, the shader variants of a grid and validates
/// each with naga; expands to a [`Registry`] (a `static` of `&'static` data).
/// A variant that fails validation, or a grid value out of range, is a
/// compile error that names the template line or the key.
///
/// Each pass is specialised only on what it depends on, so the variant count
/// is a sum over passes, not a product of the lists.
///
/// | key | values | default when left out |
/// |---|---|---|
/// | `method` | `[ssao]`, `[ssdo]` or both | **required** |
/// | `samples` | sample counts from 10, 20, 30, 40, 50 | **required** |
/// | `estimator` | occlusion estimators from `point`, `thickness`, `reach`, `march`, `bitmask` (see [`Estimator`]); variant names carry a suffix (`_point`, `_thick`, `_reach`, `_bitmask`) except the default's; the bitmask has no temporal phases | the default alone: `[march]` |
/// | `march_steps` | the `march` estimator's steps per radius from 2, 4, 8 ([`Config::march_steps`]); names carry `_m4`, `_m8` except the default's; needs `march` in `estimator` | `[2]` |
/// | `bitmask_steps` | the `bitmask` estimator's steps per slice side from 2, 3, 6 ([`Config::bitmask_steps`]); names carry `_b2`, `_b3` except the default's; needs `bitmask` in `estimator` | `[6]` |
/// | `filter_kernel` | odd kernel edges from 3, 5, 7, 9 | no filter variants: the grid runs `filter_kernel: 1` (no filter) only; `1` itself is not listed |
/// | `upsample_kernel` | 2 (the bilinear footprint), 3, 5 | none; **required** when `scale` lists 2 or 4 |
/// | `scale` | 1, 2, 4 (full, 1/2, 1/4 resolution) | `[1]` |
/// | `tile_size` | 8, 16 (pixels at the compute resolution) | `[8]` |
/// | `adaptive` | `true`, `false`: the importance map and tile classification (needs two or more `samples`) | `false` |
/// | `filter_2d` | `true`, `false`: the 2D filter beside the separable one | `false` |
/// | `generic` | `true`, `false`: the generic variants (values read from a uniform), to measure specialisation | `false` |
/// | `gbuffer` | `true`, `false`: the scene renderer's raster passes (ssgi-tools) | `false` |
/// | `fetch_rate` | `true`, `false`: the bench's fetch rate microbenchmark | `false` |
/// | `temporal` | `true`, `false`: temporal accumulation (the temporal pass, and an occlusion variant for each of the other four per-frame subsets of each count) | `false` |
/// | `bent_normals` | `true`, `false`: the occlusion, filter and upsampling variants that also carry the bent normal ([`Outputs::bent_normals`]; Halton estimators, phase 0) | `false` |
/// | `back_faces` | `true`, `false`: the occlusion variants of the estimators that assume a thickness (`thickness`, `march`, `bitmask`) that take each occluder's own from the back-face layer ([`Config::back_faces`]; phase 0, no bent normal), and the downsampling that packs it beside the depth (`_back`) | `false` |
/// | `template_dir` | a directory, relative to the invoking file, whose `.wgsl` files replace the bundled templates of the same name | the bundled templates |
///
/// Lists are in brackets (`samples: [10, 20]`), flags are `true`/`false`,
/// entries are separated by commas, each key at most once. For example:
///
/// ```
/// static VARIANTS: ssgi::Registry = ssgi::variants! {
///     method: [ssdo],
///     samples: [10],
///     filter_kernel: [5],
///     upsample_kernel: [3],
///     scale: [2],
/// };
/// // downsample, occlusion (separate and summed SSDO), filter x and y,
/// // resolve, upsample, composites: only what this grid can run.
/// assert!(VARIANTS.find("ssdo_s10").is_ok());
/// assert!(VARIANTS.find("ssdo_s20").is_err());
/// let config = VARIANTS.config(); // SSDO, 10 samples, 5x5, 3x3 from 1/2
/// assert_eq!((config.filter_kernel, config.scale), (5, 2));
/// ```
pub use ssgi_macros::variants;
pub use wgpu;

/// The README's Rust blocks, compiled as doctests so that its embedding
/// snippet stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
