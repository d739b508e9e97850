//! Names and constants shared by the shader generator (`ssgi-macros`) and the
//! runtime, so that the key the runtime asks for is the key that was
//! generated. This file is compiled into both crates.

/// The default tile edge in pixels at the compute resolution; also the
/// workgroup edge of the per-pixel passes (8 × 8 = 64 invocations).
pub const TILE_SIZE: u32 = 8;

/// The tile edges a grid may ask for (`tile_size: [8, 16]`).
pub const TILE_SIZES: [u32; 2] = [8, 16];

/// Suffix of the tile-size-specialised keys: none for the default size.
fn tile_suffix(tile: u32) -> String {
    if tile == TILE_SIZE {
        String::new()
    } else {
        format!("_t{tile}")
    }
}

/// The key name of SSDO with its environment and bounce summed into one
/// signal, used when an app asks for the lighting alone: `ssdo_ambient_s10`,
/// `filter_ssdo_ambient_k7_x`, `resolve_ssdo_ambient_k3_x2`.
pub const SSDO_AMBIENT: &str = "ssdo_ambient";

/// Occlusion pass over `tile`-pixel tiles (`method` is "ssao" or "ssdo"):
/// `ssao_s10`, `ssao_s10_t16`.
pub fn occlusion(method: &str, samples: u32, tile: u32) -> String {
    format!("{method}_s{samples}{}", tile_suffix(tile))
}

/// Importance map, one value per `tile`-pixel tile: `importance`, `importance_t16`.
pub fn importance(tile: u32) -> String {
    format!("importance{}", tile_suffix(tile))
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

/// The fused resolve (joint bilateral upsampling into the composite, the
/// lighting alone) from 1/`scale`: `resolve_ssdo_k3_x2`.
pub fn resolve(method: &str, kernel: u32, scale: u32) -> String {
    format!("resolve_{method}_k{kernel}_x{scale}")
}

/// Depth and normal downsampling to 1/`scale`: `downsample_x2`.
pub fn downsample(scale: u32) -> String {
    format!("downsample_x{scale}")
}

/// Composite (`method` is "none", "ssao" or "ssdo"): `composite_ssdo`.
pub fn composite(method: &str) -> String {
    format!("composite_{method}")
}

/// The generic occlusion pass (sample count and Halton set in a uniform):
/// `ssao_generic`, `ssao_generic_t16`.
pub fn occlusion_generic(method: &str, tile: u32) -> String {
    format!("{method}_generic{}", tile_suffix(tile))
}

/// The generic filter (kernel in a uniform), one pass of the separable
/// filter (`axis` "x" or "y") or the 2D kernel (`axis` ""): `filter_ssao_generic_x`.
pub fn filter_generic(method: &str, axis: &str) -> String {
    if axis.is_empty() {
        format!("filter_{method}_generic")
    } else {
        format!("filter_{method}_generic_{axis}")
    }
}

/// The generic joint bilateral upsampling (kernel and scale in a uniform).
pub fn upsample_generic(method: &str) -> String {
    format!("upsample_{method}_generic")
}

/// The generic fused resolve (kernel and scale in a uniform).
pub fn resolve_generic(method: &str) -> String {
    format!("resolve_{method}_generic")
}

/// The generic downsampling (scale in a uniform).
pub const DOWNSAMPLE_GENERIC: &str = "downsample_generic";

/// Fetches per invocation of the fetch rate microbenchmark.
pub const FETCH_RATE_FETCHES: u32 = 32;

/// The fetch rate microbenchmark: `fetch_rate_coherent`,
/// `fetch_rate_scattered`, and their `_alu` twins without the fetch.
pub fn fetch_rate(scattered: bool, fetch: bool) -> String {
    let pattern = if scattered { "scattered" } else { "coherent" };
    format!("fetch_rate_{pattern}{}", if fetch { "" } else { "_alu" })
}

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
