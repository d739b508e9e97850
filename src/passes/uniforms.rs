//! The uniforms each frame writes: the shared structs
//! (`ssgi_templates::uniforms`, checked against the WGSL at generation time)
//! filled from a [`Config`] and a [`Camera`].

pub use crate::constants::MAX_SAMPLES;
pub use ssgi_templates::uniforms::{AdaptiveUniforms, FrameUniforms, GenericUniforms, TemporalUniforms};

use crate::constants::TEMPORAL_PHASES;
use crate::{Config, Temporal};
use glam::{Mat4, Vec3};
/// The camera of the G-buffer the app hands in. `proj` must be a perspective
/// projection with depth in [0, 1] (wgpu's convention); reversed Z is
/// recognised from it. The background is the far-plane depth (1, or 0 for
/// reversed Z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// World to view (right-handed, looking down −z).
    pub view: Mat4,
    /// View to clip, depth in [0, 1] (standard or reversed Z).
    pub proj: Mat4,
}

impl Camera {
    /// Hardware depth value of the background.
    pub fn far_depth(&self) -> f32 {
        // z_ndc tends to −P22 as the distance grows: ~1 for standard depth, ~0 reversed.
        if self.proj.z_axis.z > -0.5 {
            0.0
        } else {
            1.0
        }
    }

    /// (x, y) with view distance = 1 / (x · depth + y).
    pub fn depth_linearization(&self) -> (f32, f32) {
        let p22 = self.proj.z_axis.z;
        let p32 = self.proj.w_axis.z;
        (1.0 / p32, p22 / p32)
    }

    /// The eye, world space.
    pub fn eye(&self) -> Vec3 {
        self.view.inverse().w_axis.truncate()
    }
}

/// The frame's uniforms for `config` and `camera` at the `full` and `compute` resolutions.
pub fn frame_uniforms(config: &Config, camera: &Camera, full: (u32, u32), compute: (u32, u32)) -> FrameUniforms {
    let view_proj = camera.proj * camera.view;
    let env = &config.environment;
    let up = Vec3::from(env.up).normalize_or(Vec3::Y);
    let (lx, ly) = camera.depth_linearization();
    FrameUniforms {
        view_proj: view_proj.to_cols_array_2d(),
        inv_view_proj: view_proj.inverse().to_cols_array_2d(),
        sky: [env.sky[0], env.sky[1], env.sky[2], 0.0],
        ground: [env.ground[0], env.ground[1], env.ground[2], 0.0],
        up: [up.x, up.y, up.z, 0.0],
        radius: config.radius,
        bias: config.bias,
        depth_sigma: config.depth_sigma,
        normal_power: config.normal_power,
        full_size: [full.0 as f32, full.1 as f32],
        compute_size: [compute.0 as f32, compute.1 as f32],
        depth_linearization: [lx, ly],
        background_depth: camera.far_depth(),
        bounce_strength: config.bounce_strength,
        thickness: config.thickness,
        scale: config.scale as f32,
        pad1: 0.0,
        pad2: 0.0,
    }
}

/// The adaptive passes' uniforms: `adaptive`'s weights, budget and counts,
/// over `tiles` with tile lists `list_stride` words apart.
pub fn adaptive_uniforms(adaptive: &crate::Adaptive, tiles: (u32, u32), list_stride: u32) -> AdaptiveUniforms {
    let counts = adaptive.counts.counts();
    let mut packed = [[0u32; 4]; 2];
    for (i, c) in counts.iter().enumerate() {
        packed[i / 4][i % 4] = *c;
    }
    AdaptiveUniforms {
        normal_weight: adaptive.normal_weight,
        depth_weight: adaptive.depth_weight,
        budget: adaptive.budget,
        pad: 0.0,
        tiles: [tiles.0, tiles.1],
        list_stride,
        levels: counts.len() as u32,
        counts: packed,
    }
}

/// The generic variants' uniforms for `config` with uniform sampling of
/// `samples` per pixel: the values and the Halton set a specialised variant
/// bakes in (with temporal accumulation, the subset of frame `phase`).
pub fn generic_uniforms(config: &Config, samples: u32, phase: u32) -> GenericUniforms {
    let mut u = GenericUniforms {
        sample_count: samples,
        filter_kernel: config.filter_kernel,
        upsample_kernel: config.upsample_kernel,
        scale: config.scale,
        samples: [[0.0; 4]; MAX_SAMPLES as usize],
    };
    let set = match config.temporal {
        Some(_) => crate::halton::phase_samples(samples, phase, TEMPORAL_PHASES),
        None => crate::halton::hemisphere_samples(samples),
    };
    for (slot, s) in u.samples.iter_mut().zip(set) {
        *slot = [s.dir[0], s.dir[1], s.dir[2], s.radius];
    }
    u
}

/// The temporal accumulation's uniforms for a frame seen by `camera` whose
/// history was rendered with `previous` (`None`: no history to read).
pub fn temporal_uniforms(temporal: &Temporal, previous: Option<&Camera>, camera: &Camera) -> TemporalUniforms {
    let previous_view_proj = previous.map(|c| c.proj * c.view).filter(|m| m.is_finite());
    TemporalUniforms {
        previous_view_proj: previous_view_proj.unwrap_or(Mat4::ZERO).to_cols_array_2d(),
        history_valid: u32::from(previous_view_proj.is_some()),
        max_history: temporal.max_history as f32,
        depth_tolerance: temporal.depth_tolerance,
        normal_threshold: temporal.normal_threshold,
        eye: camera.eye().to_array(),
        view_angle: temporal.view_angle.to_radians(),
        previous_eye: previous.map_or(Vec3::ZERO, Camera::eye).to_array(),
        gradient_gain: temporal.gradient,
    }
}
