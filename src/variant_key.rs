//! Names and constants shared by the shader generator (`ssgi-macros`) and the
//! runtime, so that the key the runtime asks for is the key that was
//! generated. This file is compiled into both crates.

/// Tile edge in pixels at the compute resolution; also the workgroup edge of
/// every screen-space pass (8 × 8 = 64 invocations).
pub const TILE_SIZE: u32 = 8;

/// Occlusion pass (`method` is "ssao" or "ssdo"): `ssao_s10`.
pub fn occlusion(method: &str, samples: u32) -> String {
    format!("{method}_s{samples}")
}

/// Geometry-aware bilateral filter: `filter_ssao_k7`.
pub fn filter(method: &str, kernel: u32) -> String {
    format!("filter_{method}_k{kernel}")
}

/// One pass (`axis` "x" or "y") of the separable filter: `filter_ssao_k7_x`.
pub fn filter_axis(method: &str, kernel: u32, axis: &str) -> String {
    format!("filter_{method}_k{kernel}_{axis}")
}

/// Joint bilateral upsampling from 1/`scale`: `upsample_ssdo_k3_x2`.
pub fn upsample(method: &str, kernel: u32, scale: u32) -> String {
    format!("upsample_{method}_k{kernel}_x{scale}")
}

/// Depth and normal downsampling to 1/`scale`: `downsample_x2`.
pub fn downsample(scale: u32) -> String {
    format!("downsample_x{scale}")
}

/// Composite (`method` is "none", "ssao" or "ssdo"): `composite_ssdo`.
pub fn composite(method: &str) -> String {
    format!("composite_{method}")
}

/// Importance map (the paper's preprocessing step).
pub const IMPORTANCE: &str = "importance";
/// The budget's table from importance bins to sample-count levels.
pub const CLASSIFY_LEVELS: &str = "classify_levels";
/// Tile classification into one list per sample count.
pub const CLASSIFY: &str = "classify";
/// Indirect dispatch arguments from the tile lists.
pub const CLASSIFY_ARGS: &str = "classify_args";
/// Scene renderer: G-buffer vertex and fragment stages, shadow-map vertex stage.
pub const GBUFFER_VERTEX: &str = "gbuffer_vertex";
/// See [`GBUFFER_VERTEX`].
pub const GBUFFER_FRAGMENT: &str = "gbuffer_fragment";
/// See [`GBUFFER_VERTEX`].
pub const SHADOW_VERTEX: &str = "shadow_vertex";
