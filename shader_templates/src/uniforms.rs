//! The uniform structs the CPU writes and the WGSL reads, defined once here.
//! The generator checks every variant's WGSL struct of the same name against
//! [`LAYOUTS`] (member names, offsets and size, through naga's layouter), so a
//! template and the runtime cannot drift apart.

use crate::constants::MAX_SAMPLES;
use std::mem::{offset_of, size_of};

/// `FrameUniforms` in common.wgsl: the camera, the environment light and
/// the per-frame settings of every screen-space pass.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FrameUniforms {
    /// Projection × view, column-major.
    pub view_proj: [[f32; 4]; 4],
    /// Its inverse.
    pub inv_view_proj: [[f32; 4]; 4],
    /// Sky radiance, rgb (w unused).
    pub sky: [f32; 4],
    /// Ground radiance, rgb (w unused).
    pub ground: [f32; 4],
    /// World-space up of the environment light, xyz (w unused).
    pub up: [f32; 4],
    /// Sampling radius in world units.
    pub radius: f32,
    /// Depth bias, a fraction of the radius.
    pub bias: f32,
    /// Bilateral depth sigma, relative to the view distance.
    pub depth_sigma: f32,
    /// Bilateral normal power.
    pub normal_power: f32,
    /// Full resolution in pixels.
    pub full_size: [f32; 2],
    /// Compute resolution in pixels.
    pub compute_size: [f32; 2],
    /// View distance = 1 / (x · depth + y).
    pub depth_linearization: [f32; 2],
    /// Hardware depth of the background (1, or 0 for reversed Z).
    pub background_depth: f32,
    /// Strength of SSDO's bounce.
    pub bounce_strength: f32,
    /// The `thickness` and `march` estimators' assumed thickness of a
    /// surface, a fraction of the radius.
    pub thickness: f32,
    /// The compute resolution's reduction (`Config::scale`): 1 at full
    /// resolution, 2 at half.
    pub scale: f32,
    /// Padding to the struct's 16-byte alignment.
    pub pad1: f32,
    /// Padding.
    pub pad2: f32,
}

/// `AdaptiveUniforms` in common.wgsl: the importance map's weights, the
/// budget and the tile lists' shape.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct AdaptiveUniforms {
    /// Weight of the normal gradient.
    pub normal_weight: f32,
    /// Weight of the depth gradient, relative to the view distance.
    pub depth_weight: f32,
    /// Target mean samples per pixel over tiles that show geometry.
    pub budget: f32,
    /// Padding (the WGSL's `pad`).
    pub pad: f32,
    /// Tiles across and down.
    pub tiles: [u32; 2],
    /// Words from one tile list to the next.
    pub list_stride: u32,
    /// Number of levels (sample counts).
    pub levels: u32,
    /// Sample count of each level, ascending, four to a `vec4<u32>`.
    pub counts: [[u32; 4]; 2],
}

/// `GenericUniforms` in generic.wgsl: what a specialised variant bakes in,
/// read at run time by the generic variants.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GenericUniforms {
    /// Samples per pixel.
    pub sample_count: u32,
    /// Bilateral filter kernel edge.
    pub filter_kernel: u32,
    /// Joint bilateral upsampling kernel edge.
    pub upsample_kernel: u32,
    /// Resolution scale.
    pub scale: u32,
    /// The Halton set the specialised variant of the same count bakes in:
    /// direction xyz, radius fraction w.
    pub samples: [[f32; 4]; MAX_SAMPLES as usize],
}

/// `TemporalUniforms` in uniforms.wgsl: what the temporal accumulation reads
/// besides the frame.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct TemporalUniforms {
    /// The previous frame's projection × view, column-major (reprojection).
    pub previous_view_proj: [[f32; 4]; 4],
    /// 1 when the history may be read; 0 starts every pixel afresh.
    pub history_valid: u32,
    /// Longest history, in frames: the running average's cap.
    pub max_history: f32,
    /// Largest relative difference of view distance a history texel may have.
    pub depth_tolerance: f32,
    /// Smallest cosine between a history texel's normal and the pixel's.
    pub normal_threshold: f32,
    /// This frame's eye, world space.
    pub eye: [f32; 3],
    /// The view angle a history may span (radians, may be infinite): a point
    /// whose direction from the eye turned by θ since the last frame keeps at
    /// most `view_angle / θ` frames.
    pub view_angle: f32,
    /// The previous frame's eye, world space.
    pub previous_eye: [f32; 3],
    /// The temporal gradient's gain: λ is its times the relative change of
    /// the re-evaluated samples (gradient.wgsl).
    pub gradient_gain: f32,
}

/// A uniform struct's layout: its WGSL name, size and (member, offset) pairs.
pub struct Layout {
    /// The struct's name in WGSL and Rust.
    pub name: &'static str,
    /// Size in bytes.
    pub size: usize,
    /// Every member with its byte offset, in declaration order.
    pub members: &'static [(&'static str, usize)],
}

macro_rules! layout {
    ($ty:ident { $($field:ident),* $(,)? }) => {
        Layout {
            name: stringify!($ty),
            size: size_of::<$ty>(),
            members: &[$((stringify!($field), offset_of!($ty, $field))),*],
        }
    };
}

/// The layout of every shared uniform struct, as the Rust compiler laid it out.
pub const LAYOUTS: [Layout; 4] = [
    layout!(FrameUniforms {
        view_proj,
        inv_view_proj,
        sky,
        ground,
        up,
        radius,
        bias,
        depth_sigma,
        normal_power,
        full_size,
        compute_size,
        depth_linearization,
        background_depth,
        bounce_strength,
        thickness,
        scale,
        pad1,
        pad2,
    }),
    layout!(AdaptiveUniforms { normal_weight, depth_weight, budget, pad, tiles, list_stride, levels, counts }),
    layout!(GenericUniforms { sample_count, filter_kernel, upsample_kernel, scale, samples }),
    layout!(TemporalUniforms {
        previous_view_proj,
        history_valid,
        max_history,
        depth_tolerance,
        normal_threshold,
        eye,
        view_angle,
        previous_eye,
        gradient_gain,
    }),
];
