//! CPU side of `FrameUniforms` in shader_templates/common.wgsl: change both together.

use crate::Config;
use glam::{Mat4, Vec3};

/// The camera of the G-buffer the app hands in. `proj` must be a perspective
/// projection with depth in [0, 1] (wgpu's convention); reversed Z is
/// recognised from it. The background is the far-plane depth (1, or 0 for
/// reversed Z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub view: Mat4,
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
}

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FrameUniforms {
    pub view_proj: [[f32; 4]; 4],
    pub inv_view_proj: [[f32; 4]; 4],
    pub sky: [f32; 4],
    pub ground: [f32; 4],
    pub up: [f32; 4],
    /// radius, bias, depth sigma, normal power.
    pub params: [f32; 4],
    /// full width, full height, compute width, compute height.
    pub sizes: [f32; 4],
    /// depth linearisation x, y; background depth; bounce strength.
    pub depth_params: [f32; 4],
}

impl FrameUniforms {
    pub fn new(config: &Config, camera: &Camera, full: (u32, u32), compute: (u32, u32)) -> Self {
        let view_proj = camera.proj * camera.view;
        let env = &config.environment;
        let up = Vec3::from(env.up).normalize_or(Vec3::Y);
        let (lx, ly) = camera.depth_linearization();
        Self {
            view_proj: view_proj.to_cols_array_2d(),
            inv_view_proj: view_proj.inverse().to_cols_array_2d(),
            sky: [env.sky[0], env.sky[1], env.sky[2], 0.0],
            ground: [env.ground[0], env.ground[1], env.ground[2], 0.0],
            up: [up.x, up.y, up.z, 0.0],
            params: [config.radius, config.bias, config.depth_sigma, config.normal_power],
            sizes: [full.0 as f32, full.1 as f32, compute.0 as f32, compute.1 as f32],
            depth_params: [lx, ly, camera.far_depth(), config.bounce_strength],
        }
    }
}

/// CPU side of `AdaptiveUniforms` in shader_templates/common.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct AdaptiveUniforms {
    /// normal weight, depth weight, budget, unused.
    pub weights: [f32; 4],
    /// tiles across, tiles down, words between lists, levels.
    pub tiles: [u32; 4],
    /// Sample count of each level.
    pub counts: [[u32; 4]; 2],
}

impl AdaptiveUniforms {
    pub fn new(adaptive: &crate::Adaptive, tiles: (u32, u32), list_stride: u32) -> Self {
        let counts = adaptive.counts.counts();
        let mut packed = [[0u32; 4]; 2];
        for (i, c) in counts.iter().enumerate() {
            packed[i / 4][i % 4] = *c;
        }
        Self {
            weights: [adaptive.normal_weight, adaptive.depth_weight, adaptive.budget, 0.0],
            tiles: [tiles.0, tiles.1, list_stride, counts.len() as u32],
            counts: packed,
        }
    }
}

/// Most samples a generic variant's uniform holds (shader_templates/generic.wgsl).
pub const GENERIC_MAX_SAMPLES: usize = 50;

/// CPU side of `GenericUniforms` in shader_templates/generic.wgsl: the
/// parameters a generic variant reads at run time.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GenericUniforms {
    /// Samples per pixel, filter kernel, upsampling kernel, scale.
    pub counts: [u32; 4],
    /// The Halton set the specialised variant of the same count bakes in.
    pub samples: [[f32; 4]; GENERIC_MAX_SAMPLES],
}

impl GenericUniforms {
    /// For a configuration with uniform sampling of `samples` per pixel.
    pub fn new(config: &Config, samples: u32) -> Self {
        let mut u = GenericUniforms {
            counts: [samples, config.filter_kernel, config.upsample_kernel, config.scale],
            samples: [[0.0; 4]; GENERIC_MAX_SAMPLES],
        };
        for (slot, s) in u.samples.iter_mut().zip(crate::halton::hemisphere_samples(samples)) {
            *slot = [s.dir[0], s.dir[1], s.dir[2], s.radius];
        }
        u
    }
}
