//! CPU reference of the screen-space passes: the same algorithms as the WGSL
//! templates, in Rust with glam and the same Halton points, run on a
//! G-buffer read back from the GPU. Tests compare the two pass by pass.
//!
//! Textures are read as the GPU's nearest, clamped sampler reads them.
//! Comparisons are written as in the shaders (`!(x > 0.0)`), so that NaN
//! takes the same branch on both sides.
//!
//! Each pass's reference lives in the pass's own module (`src/passes/`,
//! beside its plan) and is re-exported here; this module holds what they
//! share: the images, the frame's uniforms, the sampling helpers and the
//! bitmask estimator.

#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub(crate) mod bitmask;

use crate::passes::FrameUniforms;
use crate::Estimator;
use glam::{Mat3, Mat4, Vec2, Vec3, Vec4, Vec4Swizzles};

pub use crate::passes::references::*;

/// A float image, `channels` values per texel, rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Values per texel (1, 2 or 4).
    pub channels: usize,
    /// `width × height × channels` values, row-major.
    pub data: Vec<f32>,
}

impl Image {
    /// A zeroed image.
    pub fn new(width: u32, height: u32, channels: usize) -> Self {
        Image { width, height, channels, data: vec![0.0; width as usize * height as usize * channels] }
    }

    pub(crate) fn index(&self, x: u32, y: u32) -> usize {
        (y as usize * self.width as usize + x as usize) * self.channels
    }

    /// Texel (x, y) as a Vec4 (missing channels are 0, alpha 1 for one channel).
    pub fn load(&self, x: u32, y: u32) -> Vec4 {
        let i = self.index(x, y);
        match self.channels {
            1 => Vec4::new(self.data[i], 0.0, 0.0, 1.0),
            2 => Vec4::new(self.data[i], self.data[i + 1], 0.0, 1.0),
            _ => Vec4::new(self.data[i], self.data[i + 1], self.data[i + 2], self.data[i + 3]),
        }
    }

    pub(crate) fn store(&mut self, x: u32, y: u32, v: Vec4) {
        let i = self.index(x, y);
        let c = self.channels;
        self.data[i..i + c].copy_from_slice(&v.to_array()[..c]);
    }

    /// What `textureSampleLevel` with a nearest, clamp-to-edge sampler returns.
    pub fn sample(&self, uv: Vec2) -> Vec4 {
        let size = Vec2::new(self.width as f32, self.height as f32);
        let t = (uv * size).floor();
        let x = t.x.clamp(0.0, size.x - 1.0) as u32;
        let y = t.y.clamp(0.0, size.y - 1.0) as u32;
        self.load(x, y)
    }
}

/// The frame's uniforms in glam types (mirrors `FrameUniforms` in common.wgsl).
pub struct Frame {
    pub(crate) view_proj: Mat4,
    pub(crate) inv_view_proj: Mat4,
    pub(crate) sky: Vec3,
    pub(crate) ground: Vec3,
    pub(crate) up: Vec3,
    pub(crate) radius: f32,
    pub(crate) bias: f32,
    pub(crate) depth_sigma: f32,
    pub(crate) normal_power: f32,
    pub(crate) full: Vec2,
    pub(crate) compute: Vec2,
    pub(crate) lin: Vec2,
    pub(crate) far_depth: f32,
    pub(crate) bounce_strength: f32,
    pub(crate) thickness: f32,
    /// The occlusion pass's estimator (a variant's, not a uniform).
    pub(crate) estimator: Estimator,
    /// March's steps per radius (a variant's).
    pub(crate) march_steps: u32,
    /// The bitmask's steps per slice side (a variant's).
    pub(crate) bitmask_steps: u32,
    /// Whether the occlusion pass reads the back-face layer (a variant's):
    /// then depth images carry it in their second channel (x the depth, y
    /// the back-face layer's).
    pub(crate) back_faces: bool,
}

impl Frame {
    /// The frame of the uniforms the GPU passes read.
    pub fn new(u: &FrameUniforms) -> Frame {
        Frame {
            view_proj: Mat4::from_cols_array_2d(&u.view_proj),
            inv_view_proj: Mat4::from_cols_array_2d(&u.inv_view_proj),
            sky: Vec4::from(u.sky).truncate(),
            ground: Vec4::from(u.ground).truncate(),
            up: Vec4::from(u.up).truncate(),
            radius: u.radius,
            bias: u.bias,
            depth_sigma: u.depth_sigma,
            normal_power: u.normal_power,
            full: Vec2::from(u.full_size),
            compute: Vec2::from(u.compute_size),
            lin: Vec2::from(u.depth_linearization),
            far_depth: u.background_depth,
            bounce_strength: u.bounce_strength,
            thickness: u.thickness,
            estimator: Estimator::default(),
            march_steps: crate::constants::DEFAULT_MARCH_STEPS,
            bitmask_steps: crate::constants::DEFAULT_BITMASK_STEPS,
            back_faces: false,
        }
    }

    /// This frame with the occlusion pass's estimator `estimator`.
    pub fn with_estimator(self, estimator: Estimator) -> Frame {
        Frame { estimator, ..self }
    }

    /// This frame with march's `march_steps` steps per radius.
    pub fn with_march_steps(self, march_steps: u32) -> Frame {
        Frame { march_steps, ..self }
    }

    /// This frame with the bitmask's `bitmask_steps` steps per slice side.
    pub fn with_bitmask_steps(self, bitmask_steps: u32) -> Frame {
        Frame { bitmask_steps, ..self }
    }

    /// This frame with the back-face layer read (`back_faces`): a
    /// full-resolution depth image then holds the layer's depth in its
    /// second channel ([`back_layer`] makes one), and a compute-resolution
    /// one (from [`downsample`], at scale 1 too) each texel's thickness.
    pub fn with_back_faces(self, back_faces: bool) -> Frame {
        Frame { back_faces, ..self }
    }

    /// `occluder_thickness` in downsample.wgsl: the thickness of the surface
    /// at hardware depth `d`, from the layer's depth `back` there.
    pub(crate) fn occluder_thickness(&self, d: f32, back: f32) -> f32 {
        if self.is_background(d) {
            return 0.0;
        }
        if self.is_background(back) {
            return 1.0e4 * self.radius;
        }
        let t = self.view_distance(back) - self.view_distance(d);
        if t > 0.0 {
            t
        } else {
            self.thickness * self.radius
        }
    }

    /// The weight of a point `delta` behind the surface at `uv`:
    /// `thickness_weight` at the assumed thickness, or estimator.wgsl's
    /// `layer_weight` at the surface's own (the depth image's second channel).
    pub(crate) fn occluder_weight(&self, depth: &Image, uv: Vec2, delta: f32) -> f32 {
        let bias = self.bias * self.radius;
        let assumed = self.thickness * self.radius;
        if !self.back_faces {
            return thickness_weight(delta, bias, 1.0 / assumed);
        }
        if !(delta > bias) {
            return 0.0;
        }
        let thickness = depth.sample(uv).y;
        let fade = thickness.min(assumed);
        ((thickness + fade - delta) / fade).clamp(0.0, 1.0)
    }

    pub(crate) fn view_distance(&self, depth: f32) -> f32 {
        1.0 / (self.lin.x * depth + self.lin.y)
    }

    /// The hardware depth at view distance `d` (view_distance's inverse).
    pub(crate) fn depth_at_distance(&self, d: f32) -> f32 {
        (1.0 / d - self.lin.y) / self.lin.x
    }

    pub(crate) fn is_background(&self, depth: f32) -> bool {
        let d = self.view_distance(depth);
        depth == self.far_depth || !(d > 0.0) || !(d < 3.0e38)
    }

    pub(crate) fn world_position(&self, uv: Vec2, depth: f32) -> Vec3 {
        let p = self.inv_view_proj * Vec4::new(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, depth, 1.0);
        p.truncate() / p.w
    }

    pub(crate) fn environment_radiance(&self, w: Vec3) -> Vec3 {
        let t = (0.5 + 0.5 * w.dot(self.up)).clamp(0.0, 1.0);
        self.ground.lerp(self.sky, t)
    }

    /// Unoccluded irradiance of the environment on normal `n` (common.wgsl).
    pub(crate) fn environment_irradiance(&self, n: Vec3) -> Vec3 {
        let a = 0.5 * (self.sky + self.ground);
        let b = 0.5 * (self.sky - self.ground);
        std::f32::consts::PI * a + 2.094_395_1 * b * n.dot(self.up)
    }

    pub(crate) fn geometry_weight(&self, d_center: f32, n_center: Vec3, d: f32, n: Vec3) -> f32 {
        let rel = (d - d_center).abs() / (self.depth_sigma * d_center);
        let w = (-rel * rel).exp() * n.dot(n_center).max(0.0).powf(self.normal_power);
        if w.is_nan() {
            0.0
        } else {
            w
        }
    }
}

pub(crate) fn decode_normal(raw: Vec3) -> Vec3 {
    let len2 = raw.dot(raw);
    if !(len2 > 1.0e-12) || !(len2 < 1.0e30) {
        return Vec3::Y;
    }
    raw / len2.sqrt()
}

pub(crate) fn hash_u32(v: u32) -> u32 {
    let state = v.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
    (word >> 22) ^ word
}

pub(crate) fn pixel_rotation(x: u32, y: u32) -> f32 {
    let h = hash_u32(x ^ hash_u32(y));
    (h >> 8) as f32 * (std::f32::consts::TAU / 16_777_216.0)
}

pub(crate) fn tangent_frame(n: Vec3) -> Mat3 {
    let s = if n.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (s + n.z);
    let b = n.x * n.y * a;
    Mat3::from_cols(Vec3::new(1.0 + s * n.x * n.x * a, s * b, -s * n.x), Vec3::new(b, s + n.y * n.y * a, -n.y), n)
}

pub(crate) fn smoothstep(x: f32) -> f32 {
    let t = x.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

pub(crate) fn uv_of(x: u32, y: u32, size: Vec2) -> Vec2 {
    (Vec2::new(x as f32, y as f32) + 0.5) / size
}

/// `thickness_weight` in estimator.wgsl.
pub(crate) fn thickness_weight(delta: f32, bias: f32, inv_thickness: f32) -> f32 {
    if !(delta > bias) {
        return 0.0;
    }
    (2.0 - delta * inv_thickness).clamp(0.0, 1.0)
}

/// `onto_normal` in neighbourhood.wgsl, as images: the filter or the
/// upsampling of a bent normal `bent` (r the visibility, gba the mean open
/// direction) relative to each texel's normal is the filter (or upsampling)
/// `average` of three images, the bent normal, its component s along its
/// texel's normal n, and n·s, recombined at each output pixel with its own
/// normal n0 as bent + n0·s − n·s. `normals` are the texels' (encoded), and
/// `normal_at(x, y)` the output pixel's decoded normal.
pub(crate) fn along_own_normal(
    bent: &Image,
    normals: &Image,
    average: impl Fn(&[&Image]) -> Vec<Image>,
    normal_at: impl Fn(u32, u32) -> Vec3,
) -> Image {
    let mut along = Image::new(bent.width, bent.height, 1);
    let mut weighted = Image::new(bent.width, bent.height, 4);
    for y in 0..bent.height {
        for x in 0..bent.width {
            let n = decode_normal(normals.load(x, y).truncate());
            let s = bent.load(x, y).yzw().dot(n);
            along.store(x, y, Vec4::splat(s));
            weighted.store(x, y, (n * s).extend(0.0));
        }
    }
    let [b, s, ns]: [Image; 3] = match average(&[bent, &along, &weighted]).try_into() {
        Ok(images) => images,
        Err(_) => unreachable!("three images in, three out"),
    };
    let mut out = b.clone();
    for y in 0..b.height {
        for x in 0..b.width {
            let v = b.load(x, y);
            let g = v.yzw() + normal_at(x, y) * s.load(x, y).x - ns.load(x, y).truncate();
            out.store(x, y, Vec4::new(v.x, g.x, g.y, g.z));
        }
    }
    out
}

/// `occluder_radiance` in ssdo.wgsl: the direct light the surface at `uv`
/// bounces, non-finite or negative light as 0.
pub(crate) fn occluder_radiance(direct: &Image, uv: Vec2) -> Vec3 {
    let raw = direct.sample(uv).truncate();
    Vec3::select(raw.cmpeq(raw), raw.clamp(Vec3::ZERO, Vec3::splat(65504.0)), Vec3::ZERO)
}

/// The compute-resolution neighbour `q` of a bilateral kernel: its uv, view
/// distance and normal, or `None` outside the `size` texture or on the
/// background (the filter and the upsampling skip both).
pub(crate) fn neighbour(
    f: &Frame,
    depth: &Image,
    normals: &Image,
    q: (i32, i32),
    size: (i32, i32),
) -> Option<(Vec2, f32, Vec3)> {
    if q.0 < 0 || q.1 < 0 || q.0 >= size.0 || q.1 >= size.1 {
        return None;
    }
    let uv = uv_of(q.0 as u32, q.1 as u32, f.compute);
    let d = depth.sample(uv).x;
    if f.is_background(d) {
        return None;
    }
    Some((uv, f.view_distance(d), decode_normal(normals.sample(uv).truncate())))
}

pub(crate) fn finite(v: Vec4) -> bool {
    v.abs().cmplt(Vec4::splat(3.0e38)).all()
}
