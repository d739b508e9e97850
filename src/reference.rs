//! CPU reference of the screen-space passes: the same algorithms as the WGSL
//! templates, in Rust with glam and the same Halton points, run on a
//! G-buffer read back from the GPU. Tests compare the two pass by pass.
//!
//! Textures are read as the GPU's nearest, clamped sampler reads them.
//! Comparisons are written as in the shaders (`!(x > 0.0)`), so that NaN
//! takes the same branch on both sides.

#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod bitmask;

use crate::constants::STRATUM;
use crate::halton;
use crate::passes::{FrameUniforms, TemporalUniforms};
use crate::Estimator;
use glam::{Mat3, Mat4, Vec2, Vec3, Vec4, Vec4Swizzles};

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

    fn index(&self, x: u32, y: u32) -> usize {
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

    fn store(&mut self, x: u32, y: u32, v: Vec4) {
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
    view_proj: Mat4,
    inv_view_proj: Mat4,
    sky: Vec3,
    ground: Vec3,
    up: Vec3,
    radius: f32,
    bias: f32,
    depth_sigma: f32,
    normal_power: f32,
    full: Vec2,
    compute: Vec2,
    lin: Vec2,
    far_depth: f32,
    bounce_strength: f32,
    thickness: f32,
    /// The occlusion pass's estimator (a variant's, not a uniform).
    estimator: Estimator,
    /// March's steps per radius (a variant's).
    march_steps: u32,
    /// The bitmask's steps per slice side (a variant's).
    bitmask_steps: u32,
    /// Whether the occlusion pass reads the back-face layer (a variant's):
    /// then depth images carry it in their second channel (x the depth, y
    /// the back-face layer's).
    back_faces: bool,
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
    fn occluder_thickness(&self, d: f32, back: f32) -> f32 {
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
    fn occluder_weight(&self, depth: &Image, uv: Vec2, delta: f32) -> f32 {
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

    fn view_distance(&self, depth: f32) -> f32 {
        1.0 / (self.lin.x * depth + self.lin.y)
    }

    /// The hardware depth at view distance `d` (view_distance's inverse).
    fn depth_at_distance(&self, d: f32) -> f32 {
        (1.0 / d - self.lin.y) / self.lin.x
    }

    fn is_background(&self, depth: f32) -> bool {
        let d = self.view_distance(depth);
        depth == self.far_depth || !(d > 0.0) || !(d < 3.0e38)
    }

    fn world_position(&self, uv: Vec2, depth: f32) -> Vec3 {
        let p = self.inv_view_proj * Vec4::new(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, depth, 1.0);
        p.truncate() / p.w
    }

    fn environment_radiance(&self, w: Vec3) -> Vec3 {
        let t = (0.5 + 0.5 * w.dot(self.up)).clamp(0.0, 1.0);
        self.ground.lerp(self.sky, t)
    }

    /// Unoccluded irradiance of the environment on normal `n` (common.wgsl).
    fn environment_irradiance(&self, n: Vec3) -> Vec3 {
        let a = 0.5 * (self.sky + self.ground);
        let b = 0.5 * (self.sky - self.ground);
        std::f32::consts::PI * a + 2.094_395_1 * b * n.dot(self.up)
    }

    fn geometry_weight(&self, d_center: f32, n_center: Vec3, d: f32, n: Vec3) -> f32 {
        let rel = (d - d_center).abs() / (self.depth_sigma * d_center);
        let w = (-rel * rel).exp() * n.dot(n_center).max(0.0).powf(self.normal_power);
        if w.is_nan() {
            0.0
        } else {
            w
        }
    }
}

fn decode_normal(raw: Vec3) -> Vec3 {
    let len2 = raw.dot(raw);
    if !(len2 > 1.0e-12) || !(len2 < 1.0e30) {
        return Vec3::Y;
    }
    raw / len2.sqrt()
}

fn hash_u32(v: u32) -> u32 {
    let state = v.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
    (word >> 22) ^ word
}

fn pixel_rotation(x: u32, y: u32) -> f32 {
    let h = hash_u32(x ^ hash_u32(y));
    (h >> 8) as f32 * (std::f32::consts::TAU / 16_777_216.0)
}

fn tangent_frame(n: Vec3) -> Mat3 {
    let s = if n.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (s + n.z);
    let b = n.x * n.y * a;
    Mat3::from_cols(Vec3::new(1.0 + s * n.x * n.x * a, s * b, -s * n.x), Vec3::new(b, s + n.y * n.y * a, -n.y), n)
}

fn smoothstep(x: f32) -> f32 {
    let t = x.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

fn uv_of(x: u32, y: u32, size: Vec2) -> Vec2 {
    (Vec2::new(x as f32, y as f32) + 0.5) / size
}

/// Where a point (its clip-space position) lands on screen and how far behind the visible surface it
/// lies: uv, view-distance difference and hardware depth there; `None` off
/// screen, behind the camera or in the pixel's own texel (`project_sample`).
fn project(f: &Frame, depth: &Image, clip: Vec4, pixel: (u32, u32)) -> Option<(Vec2, f32, f32)> {
    if !(clip.w > 0.0) {
        return None;
    }
    let ndc = clip.truncate().truncate() / clip.w;
    let uv = Vec2::new(0.5 + 0.5 * ndc.x, 0.5 - 0.5 * ndc.y);
    let texel = uv * f.compute;
    let own = (texel.x as u32, texel.y as u32) == pixel;
    if !(uv.cmpge(Vec2::ZERO).all() && uv.cmple(Vec2::ONE).all()) || own {
        return None;
    }
    let d = depth.sample(uv).x;
    Some((uv, clip.w - f.view_distance(d), d))
}

/// `thickness_weight` in estimator.wgsl.
fn thickness_weight(delta: f32, bias: f32, inv_thickness: f32) -> f32 {
    if !(delta > bias) {
        return 0.0;
    }
    (2.0 - delta * inv_thickness).clamp(0.0, 1.0)
}

/// Screen position, occlusion weight and hardware depth of the occluder of
/// the segment p → s, by the frame's estimator (`sample_occluder` in
/// estimator.wgsl); the segment is `reach` × the radius long.
fn sample_occluder(f: &Frame, depth: &Image, p: Vec3, s: Vec3, reach: f32, pixel: (u32, u32)) -> (Vec2, f32, f32) {
    let bias = f.bias * f.radius;
    match f.estimator {
        Estimator::Point | Estimator::Thickness | Estimator::Reach => {
            let Some((uv, delta, d)) = project(f, depth, f.view_proj * s.extend(1.0), pixel) else {
                return (Vec2::ZERO, 0.0, 0.0);
            };
            let w = match f.estimator {
                Estimator::Thickness => f.occluder_weight(depth, uv, delta),
                _ if !(delta > bias) => 0.0,
                Estimator::Reach => (2.0 - f.world_position(uv, d).distance(p) / (reach * f.radius)).clamp(0.0, 1.0),
                _ => smoothstep(f.radius / delta),
            };
            (uv, w, d)
        }
        // ssao_with and ssdo_with take the bitmask's own path (bitmask.rs).
        Estimator::Bitmask => unreachable!("the bitmask estimator has no segments"),
        Estimator::March => {
            // Steps of at most R / march_steps along the segment, `reach` × R long.
            let (clip_p, clip_s) = (f.view_proj * p.extend(1.0), f.view_proj * s.extend(1.0));
            let steps = Estimator::March.depth_fetches(reach, f.march_steps);
            let (mut hit, mut open) = ((Vec2::ZERO, 0.0, 0.0), 1.0);
            for k in 1..=steps {
                // Interpolated in clip space, with mix() as the shader computes it.
                let t = k as f32 / steps as f32;
                if let Some((uv, delta, d)) = project(f, depth, clip_p * (1.0 - t) + clip_s * t, pixel) {
                    let w = f.occluder_weight(depth, uv, delta);
                    if w > hit.1 {
                        hit = (uv, w, d);
                    }
                    open *= 1.0 - w;
                }
            }
            (hit.0, 1.0 - open, hit.2)
        }
    }
}

/// Pixel setup shared by SSAO and SSDO: position, normal, basis, rotation.
struct Pixel {
    p: Vec3,
    n: Vec3,
    basis: Mat3,
    cos: f32,
    sin: f32,
}

fn pixel_setup(f: &Frame, depth: &Image, normals: &Image, x: u32, y: u32) -> Option<Pixel> {
    pixel_setup_seeded(f, depth, normals, (x, y), (x, y))
}

/// [`pixel_setup`] at `pixel` with the rotation of texel `seed` (the
/// temporal gradient's re-evaluation of another frame's samples).
fn pixel_setup_seeded(f: &Frame, depth: &Image, normals: &Image, pixel: (u32, u32), seed: (u32, u32)) -> Option<Pixel> {
    let uv = uv_of(pixel.0, pixel.1, f.compute);
    let d = depth.sample(uv).x;
    if f.is_background(d) {
        return None;
    }
    let n = decode_normal(normals.sample(uv).truncate());
    let angle = pixel_rotation(seed.0, seed.1);
    Some(Pixel { p: f.world_position(uv, d), n, basis: tangent_frame(n), cos: angle.cos(), sin: angle.sin() })
}

fn sample_direction(px: &Pixel, s: &halton::HemisphereSample) -> Vec3 {
    let [x, y, z] = s.dir;
    px.basis * Vec3::new(px.cos * x - px.sin * y, px.sin * x + px.cos * y, z)
}

/// SSAO visibility at the compute resolution (one channel).
pub fn ssao(f: &Frame, depth: &Image, normals: &Image, samples: u32) -> Image {
    ssao_with(f, depth, normals, &halton::hemisphere_samples(samples))
}

/// [`ssao`] with the sample set `set` (a temporal frame's subset, say).
pub fn ssao_with(f: &Frame, depth: &Image, normals: &Image, set: &[halton::HemisphereSample]) -> Image {
    let samples = set.len();
    let mut out = Image::new(depth.width, depth.height, 1);
    for y in 0..depth.height {
        for x in 0..depth.width {
            if f.estimator == Estimator::Bitmask {
                let open = bitmask::pixel(f, depth, normals, None, samples as u32, (x, y)).map_or(1.0, |p| p.0);
                out.store(x, y, Vec4::splat(open));
                continue;
            }
            let visibility = ssao_seeded(f, depth, normals, set, (x, y), (x, y)).unwrap_or(1.0);
            out.store(x, y, Vec4::splat(visibility));
        }
    }
    out
}

/// SSAO's visibility at `pixel` with the rotation of texel `seed` (a Halton
/// estimator); `None` on the background.
fn ssao_seeded(
    f: &Frame,
    depth: &Image,
    normals: &Image,
    set: &[halton::HemisphereSample],
    pixel: (u32, u32),
    seed: (u32, u32),
) -> Option<f32> {
    let px = pixel_setup_seeded(f, depth, normals, pixel, seed)?;
    let occlusion: f32 = set
        .iter()
        .map(|s| {
            let end = px.p + sample_direction(&px, s) * (s.radius * f.radius);
            sample_occluder(f, depth, px.p, end, s.radius, pixel).1
        })
        .sum();
    Some((1.0 - occlusion / set.len() as f32).clamp(0.0, 1.0))
}

/// The bent normal at the compute resolution as ssao.wgsl and ssdo.wgsl
/// compute it with `bent` (Halton estimators): r the visibility, gba the
/// mean of the open sample directions, world space (visibility 1 and 0 on
/// the background).
pub fn bent_normals(f: &Frame, depth: &Image, normals: &Image, samples: u32) -> Image {
    let set = halton::hemisphere_samples(samples);
    let mut out = Image::new(depth.width, depth.height, 4);
    for y in 0..depth.height {
        for x in 0..depth.width {
            let Some(px) = pixel_setup(f, depth, normals, x, y) else {
                out.store(x, y, Vec4::X);
                continue;
            };
            let (blocked, open) = set.iter().fold((0.0, Vec3::ZERO), |(blocked, open), s| {
                let d = sample_direction(&px, s);
                let b = sample_occluder(f, depth, px.p, px.p + d * (s.radius * f.radius), s.radius, (x, y)).1;
                (blocked + b, open + (1.0 - b) * d)
            });
            let n = set.len() as f32;
            out.store(x, y, Vec4::new((1.0 - blocked / n).clamp(0.0, 1.0), open.x / n, open.y / n, open.z / n));
        }
    }
    out
}

/// `onto_normal` in neighbourhood.wgsl, as images: the filter or the
/// upsampling of a bent normal `bent` (r the visibility, gba the mean open
/// direction) relative to each texel's normal is the filter (or upsampling)
/// `average` of three images, the bent normal, its component s along its
/// texel's normal n, and n·s, recombined at each output pixel with its own
/// normal n0 as bent + n0·s − n·s. `normals` are the texels' (encoded), and
/// `normal_at(x, y)` the output pixel's decoded normal.
fn along_own_normal(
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

/// The bilateral filter of a bent normal (see [`bent_normals`]) relative to
/// each texel's normal, as bilateral.wgsl filters it with `bent`.
pub fn bilateral_bent(f: &Frame, depth: &Image, normals: &Image, bent: &Image, kernel: u32, axis: u32) -> Image {
    along_own_normal(
        bent,
        normals,
        |images| bilateral(f, depth, normals, images, kernel, axis),
        |x, y| decode_normal(normals.load(x, y).truncate()),
    )
}

/// The joint bilateral upsampling of a bent normal relative to each texel's
/// normal, onto each full-resolution pixel's own (jbu_kernel.wgsl with
/// `bent`); background pixels get visibility 1 and a bent normal of 0.
#[allow(clippy::too_many_arguments)]
pub fn upsample_bent(
    f: &Frame,
    low_depth: &Image,
    low_normals: &Image,
    full_depth: &Image,
    full_normals: &Image,
    bent: &Image,
    kernel: u32,
    scale: u32,
) -> Image {
    let background = [Vec4::X, Vec4::ZERO, Vec4::ZERO];
    let average = |images: &[&Image]| {
        upsample(f, low_depth, low_normals, full_depth, full_normals, images, &background, kernel, scale)
    };
    along_own_normal(bent, low_normals, average, |x, y| decode_normal(full_normals.load(x, y).truncate()))
}

/// `occluder_radiance` in ssdo.wgsl: the direct light the surface at `uv`
/// bounces, non-finite or negative light as 0.
fn occluder_radiance(direct: &Image, uv: Vec2) -> Vec3 {
    let raw = direct.sample(uv).truncate();
    Vec3::select(raw.cmpeq(raw), raw.clamp(Vec3::ZERO, Vec3::splat(65504.0)), Vec3::ZERO)
}

/// SSDO at the compute resolution: (visibility: rgb environment irradiance,
/// a open fraction; bounce: rgb irradiance).
pub fn ssdo(f: &Frame, depth: &Image, normals: &Image, direct: &Image, samples: u32) -> (Image, Image) {
    ssdo_with(f, depth, normals, direct, &halton::hemisphere_samples(samples))
}

/// [`ssdo`] with the sample set `set`.
pub fn ssdo_with(
    f: &Frame,
    depth: &Image,
    normals: &Image,
    direct: &Image,
    set: &[halton::HemisphereSample],
) -> (Image, Image) {
    let n_f = set.len() as f32;
    let area = std::f32::consts::PI * f.radius * f.radius / n_f;
    let mut vis = Image::new(depth.width, depth.height, 4);
    let mut bounce_out = Image::new(depth.width, depth.height, 4);
    for y in 0..depth.height {
        for x in 0..depth.width {
            if f.estimator == Estimator::Bitmask {
                let Some((open, env, bounce)) = bitmask::pixel(f, depth, normals, Some(direct), n_f as u32, (x, y))
                else {
                    vis.store(x, y, Vec4::new(0.0, 0.0, 0.0, 1.0));
                    bounce_out.store(x, y, Vec4::ZERO);
                    continue;
                };
                vis.store(x, y, env.extend(open));
                bounce_out.store(x, y, (bounce * f.bounce_strength).extend(1.0));
                continue;
            }
            let Some(px) = pixel_setup(f, depth, normals, x, y) else {
                vis.store(x, y, Vec4::new(0.0, 0.0, 0.0, 1.0));
                bounce_out.store(x, y, Vec4::ZERO);
                continue;
            };
            let (mut env, mut bounce, mut open) = (Vec3::ZERO, Vec3::ZERO, 0.0);
            for s in set {
                let w = sample_direction(&px, s);
                let (uv, occ, d) = sample_occluder(f, depth, px.p, px.p + w * (s.radius * f.radius), s.radius, (x, y));
                env += f.environment_radiance(w) * (1.0 - occ);
                open += 1.0 - occ;
                if occ > 0.0 {
                    let q = f.world_position(uv, d);
                    let nq = decode_normal(normals.sample(uv).truncate());
                    let radiance = occluder_radiance(direct, uv);
                    let v = px.p - q;
                    let d2 = v.dot(v).max(1.0e-12);
                    let dir = v / d2.sqrt();
                    let ff = area * nq.dot(dir).max(0.0) * px.n.dot(-dir).max(0.0) / d2;
                    let bounded = ff.min(std::f32::consts::PI / n_f);
                    bounce += occ * radiance * if bounded.is_nan() { 0.0 } else { bounded };
                }
            }
            vis.store(x, y, (env * (std::f32::consts::PI / n_f)).extend((open / n_f).clamp(0.0, 1.0)));
            bounce_out.store(x, y, (bounce * f.bounce_strength).extend(1.0));
        }
    }
    (vis, bounce_out)
}

/// The compute-resolution neighbour `q` of a bilateral kernel: its uv, view
/// distance and normal, or `None` outside the `size` texture or on the
/// background (the filter and the upsampling skip both).
fn neighbour(f: &Frame, depth: &Image, normals: &Image, q: (i32, i32), size: (i32, i32)) -> Option<(Vec2, f32, Vec3)> {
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

/// The geometry-aware bilateral filter of `signals` (one or two images) at
/// the compute resolution; `axis` 0 and 1 are the separable passes (x, y),
/// 2 the 2D kernel.
pub fn bilateral(f: &Frame, depth: &Image, normals: &Image, signals: &[&Image], kernel: u32, axis: u32) -> Vec<Image> {
    let mut out: Vec<Image> = signals.iter().map(|s| Image::new(s.width, s.height, s.channels)).collect();
    let half = kernel as i32 / 2;
    let sigma = 0.5 * half as f32 + 0.5;
    let inv_two_sigma2 = 1.0 / (2.0 * sigma * sigma);
    let (w, h) = (depth.width as i32, depth.height as i32);
    for y in 0..h {
        for x in 0..w {
            let uv = uv_of(x as u32, y as u32, f.compute);
            let d = depth.sample(uv).x;
            if f.is_background(d) {
                for (o, s) in out.iter_mut().zip(signals) {
                    o.store(x as u32, y as u32, s.sample(uv));
                }
                continue;
            }
            let d0 = f.view_distance(d);
            let n0 = decode_normal(normals.sample(uv).truncate());
            let mut sums = vec![Vec4::ZERO; signals.len()];
            let mut weight_sum = 0.0;
            let reach_y = if axis == 0 { 0 } else { half };
            let reach_x = if axis == 1 { 0 } else { half };
            for dy in -reach_y..=reach_y {
                for dx in -reach_x..=reach_x {
                    let Some((quv, qd, qn)) = neighbour(f, depth, normals, (x + dx, y + dy), (w, h)) else {
                        continue;
                    };
                    let spatial = (-((dx * dx + dy * dy) as f32) * inv_two_sigma2).exp();
                    let wgt = spatial * f.geometry_weight(d0, n0, qd, qn);
                    for (sum, s) in sums.iter_mut().zip(signals) {
                        *sum += wgt * s.sample(quv);
                    }
                    weight_sum += wgt;
                }
            }
            let inv = 1.0 / weight_sum.max(1.0);
            for (o, sum) in out.iter_mut().zip(sums) {
                o.store(x as u32, y as u32, sum * inv);
            }
        }
    }
    out
}

/// Joint bilateral upsampling of `signals` from the compute resolution to
/// full resolution, by `scale`. `background` is what background pixels get.
#[allow(clippy::too_many_arguments)]
pub fn upsample(
    f: &Frame,
    low_depth: &Image,
    low_normals: &Image,
    full_depth: &Image,
    full_normals: &Image,
    signals: &[&Image],
    background: &[Vec4],
    kernel: u32,
    scale: u32,
) -> Vec<Image> {
    let (fw, fh) = (full_depth.width, full_depth.height);
    let mut out: Vec<Image> = signals.iter().map(|s| Image::new(fw, fh, s.channels)).collect();
    let low_size = (low_depth.width as i32, low_depth.height as i32);
    let half = kernel as i32 / 2;
    let inv_two_sigma2 = 1.0 / (2.0 * 0.5 * 0.5 * (half * half + 1) as f32);
    for y in 0..fh {
        for x in 0..fw {
            let full_uv = uv_of(x, y, f.full);
            let d = full_depth.sample(full_uv).x;
            if f.is_background(d) {
                for (o, b) in out.iter_mut().zip(background) {
                    o.store(x, y, *b);
                }
                continue;
            }
            let d0 = f.view_distance(d);
            let n0 = decode_normal(full_normals.sample(full_uv).truncate());
            let low = (Vec2::new(x as f32, y as f32) + 0.5) / scale as f32 - 0.5;
            let nearest = (low + 0.5).floor();
            let nearest = ((nearest.x as i32).clamp(0, low_size.0 - 1), (nearest.y as i32).clamp(0, low_size.1 - 1));
            let mut sums = vec![Vec4::ZERO; signals.len()];
            let mut weight_sum = 0.0;
            // Kernel 2: the bilinear footprint, weighted bilinearly; else
            // kernel² texels around the nearest, weighted by a Gaussian.
            let bilinear = kernel == 2;
            let (centre, first, last) =
                if bilinear { ((low.x.floor() as i32, low.y.floor() as i32), 0, 1) } else { (nearest, -half, half) };
            for dy in first..=last {
                for dx in first..=last {
                    let q = (centre.0 + dx, centre.1 + dy);
                    let Some((quv, qd, qn)) = neighbour(f, low_depth, low_normals, q, low_size) else {
                        continue;
                    };
                    let offset = Vec2::new(q.0 as f32, q.1 as f32) - low;
                    let spatial = if bilinear {
                        let t = (Vec2::ONE - offset.abs()).max(Vec2::ZERO);
                        t.x * t.y
                    } else {
                        (-offset.dot(offset) * inv_two_sigma2).exp()
                    };
                    let wgt = spatial * f.geometry_weight(d0, n0, qd, qn);
                    for (sum, s) in sums.iter_mut().zip(signals) {
                        *sum += wgt * s.sample(quv);
                    }
                    weight_sum += wgt;
                }
            }
            let nearest_uv = uv_of(nearest.0 as u32, nearest.1 as u32, f.compute);
            for ((o, sum), s) in out.iter_mut().zip(sums).zip(signals) {
                let v = if weight_sum > 1.0e-6 { sum / weight_sum } else { s.sample(nearest_uv) };
                o.store(x, y, v);
            }
        }
    }
    out
}

/// The method's full-resolution signals a composite lights with: SSAO's
/// visibility, or SSDO's environment term and bounce.
pub enum Ambient<'a> {
    /// No GI: the unoccluded environment.
    None,
    /// SSAO.
    Ssao {
        /// Visibility, one channel.
        visibility: &'a Image,
    },
    /// SSDO with its signals separate.
    Ssdo {
        /// Environment irradiance through open directions (rgb), open fraction (a).
        occlusion: &'a Image,
        /// One-bounce irradiance (rgb).
        bounce: &'a Image,
    },
    /// SSDO's environment and bounce summed in one signal (rgb), as the
    /// pipeline keeps them when only the lighting is asked for.
    SsdoSummed {
        /// Environment plus bounce (rgb).
        ambient: &'a Image,
    },
}

/// The composite (shade.wgsl): outgoing radiance = direct + albedo / π ·
/// ambient irradiance at every full-resolution pixel; the background shows
/// the sky. The fused resolve is this of [`upsample`]'s output.
pub fn composite(f: &Frame, depth: &Image, normals: &Image, albedo: &Image, direct: &Image, ambient: Ambient) -> Image {
    let mut out = Image::new(depth.width, depth.height, 4);
    for y in 0..depth.height {
        for x in 0..depth.width {
            let uv = uv_of(x, y, f.full);
            let d = depth.sample(uv).x;
            if f.is_background(d) {
                let far = f.world_position(uv, f.far_depth);
                let near = f.world_position(uv, 1.0 - f.far_depth);
                out.store(x, y, f.environment_radiance((far - near).normalize()).extend(1.0));
                continue;
            }
            let n = decode_normal(normals.sample(uv).truncate());
            let irradiance = match &ambient {
                Ambient::None => f.environment_irradiance(n),
                Ambient::Ssao { visibility } => f.environment_irradiance(n) * visibility.sample(uv).x,
                Ambient::Ssdo { occlusion, bounce } => occlusion.sample(uv).truncate() + bounce.sample(uv).truncate(),
                Ambient::SsdoSummed { ambient } => ambient.sample(uv).truncate(),
            };
            let radiance = direct.sample(uv).truncate().max(Vec3::ZERO)
                + albedo.sample(uv).truncate() * (std::f32::consts::FRAC_1_PI * irradiance);
            let finite = radiance.clamp(Vec3::ZERO, Vec3::splat(65504.0));
            out.store(x, y, Vec3::select(radiance.cmpeq(radiance), finite, Vec3::ZERO).extend(1.0));
        }
    }
    out
}

/// Depth (one channel; with the back-face layer two, the second its
/// thickness from the layer at the same texel) and normals at 1/`scale`:
/// each block's depth medoid.
pub fn downsample(f: &Frame, full_depth: &Image, full_normals: &Image, scale: u32) -> (Image, Image) {
    let (lw, lh) = (f.compute.x as u32, f.compute.y as u32);
    let mut depth = Image::new(lw, lh, if f.back_faces { 2 } else { 1 });
    let mut normals = Image::new(lw, lh, 4);
    let max = (full_depth.width - 1, full_depth.height - 1);
    for y in 0..lh {
        for x in 0..lw {
            let texel = |i: u32| ((x * scale + i % scale).min(max.0), (y * scale + i / scale).min(max.1));
            let depths: Vec<f32> = (0..scale * scale)
                .map(|i| {
                    let (qx, qy) = texel(i);
                    let d = full_depth.load(qx, qy).x;
                    if (0.0..=1.0).contains(&d) {
                        d
                    } else {
                        f.far_depth
                    }
                })
                .collect();
            let mut best = (0usize, f32::MAX);
            for (i, &di) in depths.iter().enumerate() {
                let cost: f32 = depths.iter().map(|&dj| (di - dj).abs()).sum();
                if cost < best.1 {
                    best = (i, cost);
                }
            }
            let (qx, qy) = texel(best.0 as u32);
            let thickness =
                if f.back_faces { f.occluder_thickness(depths[best.0], full_depth.load(qx, qy).y) } else { 0.0 };
            depth.store(x, y, Vec4::new(depths[best.0], thickness, 0.0, 1.0));
            normals.store(x, y, full_normals.load(qx, qy));
        }
    }
    (depth, normals)
}

/// A full-resolution depth image with the back-face layer's depth in its
/// second channel, as [`downsample`] takes it with [`Frame::with_back_faces`].
pub fn back_layer(depth: &Image, back: &Image) -> Image {
    let mut out = Image::new(depth.width, depth.height, 4);
    for y in 0..depth.height {
        for x in 0..depth.width {
            out.store(x, y, Vec4::new(depth.load(x, y).x, back.load(x, y).x, 0.0, 1.0));
        }
    }
    out
}

/// Bins of the importance histogram (`HISTOGRAM_BINS` in common.wgsl).
pub const HISTOGRAM_BINS: usize = 64;

/// `importance_bin` of common.wgsl.
pub fn importance_bin(importance: f32) -> usize {
    ((importance.max(0.0) * HISTOGRAM_BINS as f32) as usize).min(HISTOGRAM_BINS - 1)
}

/// The histogram of tile importances, leaving out tiles without geometry (< 0).
pub fn importance_histogram(importance: &[f32]) -> [u32; HISTOGRAM_BINS] {
    let mut h = [0u32; HISTOGRAM_BINS];
    for &v in importance.iter().filter(|v| **v >= 0.0) {
        h[importance_bin(v)] += 1;
    }
    h
}

/// `build_levels` of classify.wgsl: the level of each bin, for the largest
/// importance scale whose mean count stays within `budget`.
pub fn level_table(histogram: &[u32; HISTOGRAM_BINS], counts: &[u32], budget: f32) -> [u32; HISTOGRAM_BINS] {
    let levels = counts.len() as u32;
    let bin_level = |b: usize, s: f32| {
        let center = (b as f32 + 0.5) / HISTOGRAM_BINS as f32;
        ((s * center * levels as f32).floor() as u32).min(levels - 1)
    };
    let total: f32 = histogram.iter().map(|&h| h as f32).sum();
    let (mut lo, mut hi) = (0.0f32, 1.0e6f32);
    for _ in 0..48 {
        let mid = 0.5 * (lo + hi);
        let sum: f32 =
            (0..HISTOGRAM_BINS).map(|b| histogram[b] as f32 * counts[bin_level(b, mid) as usize] as f32).sum();
        if sum <= budget * total {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    std::array::from_fn(|b| bin_level(b, lo))
}

/// The level of every tile (`main` of classify.wgsl): tiles without
/// geometry go to level 0.
pub fn classify(importance: &[f32], table: &[u32; HISTOGRAM_BINS]) -> Vec<u32> {
    importance.iter().map(|&v| if v < 0.0 { 0 } else { table[importance_bin(v)] }).collect()
}

/// The history the temporal accumulation reads: last frame's accumulated
/// signals (one or two images) and its geometry (length, view distance,
/// octahedral normal).
pub struct History<'a> {
    /// Accumulated signal (and SSDO's bounce), as written last frame.
    pub signals: Vec<&'a Image>,
    /// Its geometry.
    pub geometry: &'a Image,
}

/// The geometry the temporal accumulation reads at the compute resolution.
pub enum Geometry<'a> {
    /// Full resolution: the depth and the normals.
    Depth {
        /// Hardware depth.
        depth: &'a Image,
        /// Normals, [-1, 1] world space.
        normals: &'a Image,
    },
    /// A reduced scale: the downsampling's packed guides (view distance, 0
    /// on the background, and the decoded normal); the world position comes
    /// from the view distance.
    Guides(&'a Image),
}

impl Geometry<'_> {
    fn size(&self) -> (u32, u32) {
        let image = match self {
            Geometry::Depth { depth, .. } => depth,
            Geometry::Guides(guides) => guides,
        };
        (image.width, image.height)
    }

    /// The surface at `uv`: view distance, normal and world position, or
    /// `None` on the background.
    fn surface(&self, f: &Frame, uv: Vec2) -> Option<(f32, Vec3, Vec3)> {
        match self {
            Geometry::Depth { depth, normals } => {
                let d = depth.sample(uv).x;
                let n = decode_normal(normals.sample(uv).truncate());
                (!f.is_background(d)).then(|| (f.view_distance(d), n, f.world_position(uv, d)))
            }
            Geometry::Guides(guides) => {
                let g = guides.sample(uv);
                (g.x > 0.0).then(|| (g.x, Vec3::new(g.y, g.z, g.w), f.world_position(uv, f.depth_at_distance(g.x))))
            }
        }
    }
}

fn encode_octahedral(n: Vec3) -> Vec2 {
    let p = Vec2::new(n.x, n.y) / (n.x.abs() + n.y.abs() + n.z.abs());
    if n.z >= 0.0 {
        return p;
    }
    let sign = Vec2::select(p.cmpge(Vec2::ZERO), Vec2::ONE, Vec2::NEG_ONE);
    (Vec2::ONE - Vec2::new(p.y.abs(), p.x.abs())) * sign
}

fn decode_octahedral(e: Vec2) -> Vec3 {
    let z = 1.0 - e.x.abs() - e.y.abs();
    let t = (-z).max(0.0);
    let xy = e + Vec2::select(e.cmpge(Vec2::ZERO), Vec2::splat(-t), Vec2::splat(t));
    decode_normal(xy.extend(z))
}

fn finite(v: Vec4) -> bool {
    v.abs().cmplt(Vec4::splat(3.0e38)).all()
}

/// The temporal accumulation (temporal.wgsl) at the compute resolution, on
/// `geometry_in`:
/// `current` (this frame's signal, and SSDO's bounce) averaged into
/// `history` reprojected by the cameras, or by `motion` (full resolution,
/// uv this frame minus uv last frame), each history capped by the temporal
/// gradient's λ (one texel per stratum, [`temporal_gradient`]) where given.
/// Returns the accumulated signals and the geometry the next frame reads as
/// its history.
pub fn temporal(
    f: &Frame,
    t: &TemporalUniforms,
    geometry_in: &Geometry,
    current: &[&Image],
    history: &History,
    motion: Option<&Image>,
    gradient: Option<&Image>,
) -> (Vec<Image>, Image) {
    let previous_view_proj = Mat4::from_cols_array_2d(&t.previous_view_proj);
    let (w, h) = geometry_in.size();
    let size = f.compute;
    let mut out: Vec<Image> = current.iter().map(|c| Image::new(w, h, c.channels)).collect();
    let mut geometry = Image::new(w, h, 4);
    for y in 0..h {
        for x in 0..w {
            let uv = uv_of(x, y, size);
            let now: Vec<Vec4> = current.iter().map(|c| c.sample(uv)).collect();
            let Some((distance, n, p)) = geometry_in.surface(f, uv) else {
                for (o, v) in out.iter_mut().zip(&now) {
                    o.store(x, y, *v);
                }
                geometry.store(x, y, Vec4::ZERO);
                continue;
            };
            let clip = previous_view_proj * p.extend(1.0);
            let previous_uv = match motion {
                Some(m) => uv - m.sample(uv).truncate().truncate(),
                None => Vec2::new(0.5 + 0.5 * clip.x / clip.w, 0.5 - 0.5 * clip.y / clip.w),
            };
            let expected = clip.w;
            let mut sums = vec![Vec4::ZERO; now.len()];
            let (mut length, mut weight) = (0.0f32, 0.0f32);
            if t.history_valid != 0 && clip.w > 0.0 {
                let q = (previous_uv * size - 0.5) * 256.0;
                let tt = Vec2::new(q.x.round_ties_even(), q.y.round_ties_even()) / 256.0;
                let base = tt.floor();
                let fr = tt - base;
                for k in 0..4u32 {
                    let corner = Vec2::new((k & 1) as f32, (k >> 1) as f32);
                    let texel = base + corner;
                    let w2 = Vec2::select(corner.cmpgt(Vec2::splat(0.5)), fr, Vec2::ONE - fr);
                    let wt = w2.x * w2.y;
                    if !(wt > 0.0) || texel.cmplt(Vec2::ZERO).any() || !texel.cmplt(size).all() {
                        continue;
                    }
                    let tuv = (texel + 0.5) / size;
                    let g = history.geometry.sample(tuv);
                    let same_depth = (g.y - expected).abs() < t.depth_tolerance * expected;
                    let same_normal = decode_octahedral(Vec2::new(g.z, g.w)).dot(n) > t.normal_threshold;
                    if !(g.x >= 1.0) || !same_depth || !same_normal {
                        continue;
                    }
                    for (sum, image) in sums.iter_mut().zip(&history.signals) {
                        *sum += wt * image.sample(tuv);
                    }
                    length += wt * g.x;
                    weight += wt;
                }
            }
            let accepted = weight > 0.25 && sums.iter().all(|&v| finite(v)) && length < 3.0e38;
            let to_now = (p - Vec3::from(t.eye)).normalize();
            let to_then = (p - Vec3::from(t.previous_eye)).normalize();
            let turn = to_then.cross(to_now).length().atan2(to_then.dot(to_now));
            let allowed = if turn * t.max_history > t.view_angle { t.view_angle / turn } else { t.max_history };
            let shortest = t.max_history.min(2.0);
            let mut cap = allowed.clamp(shortest, t.max_history);
            if let Some(g) = gradient {
                // The largest λ of the 3 × 3 strata around this pixel's.
                let (sx, sy) = ((x / STRATUM) as i32, (y / STRATUM) as i32);
                let mut lambda = 0.0f32;
                for k in 0..9 {
                    let s =
                        ((sx + k % 3 - 1).clamp(0, g.width as i32 - 1), (sy + k / 3 - 1).clamp(0, g.height as i32 - 1));
                    lambda = lambda.max(g.load(s.0 as u32, s.1 as u32).x);
                }
                if lambda > 0.0 {
                    cap = cap.min((1.0 / lambda).max(shortest));
                }
            }
            let mut out_length = 1.0;
            let mut blended = now.clone();
            if accepted {
                let inv = 1.0 / weight;
                // The surviving footprint's share of the history (temporal.wgsl).
                out_length = length.min(cap - 1.0) + 1.0;
                let a = 1.0 / out_length;
                for (b, (sum, v)) in blended.iter_mut().zip(sums.iter().zip(&now)) {
                    *b = (*sum * inv).lerp(*v, a);
                }
            }
            for (o, v) in out.iter_mut().zip(&blended) {
                o.store(x, y, *v);
            }
            let e = encode_octahedral(n);
            geometry.store(x, y, Vec4::new(out_length, distance, e.x, e.y));
        }
    }
    (out, geometry)
}

/// What the temporal gradient reads of the previous frame.
pub struct PreviousFrame<'a> {
    /// Its subset of the temporal set.
    pub set: &'a [halton::HemisphereSample],
    /// Its occlusion output.
    pub signal: &'a Image,
    /// The history geometry it wrote (length, view distance, normal).
    pub geometry: &'a Image,
}

/// The temporal gradient (gradient.wgsl) of SSAO with a Halton estimator:
/// at the centre texel of each `STRATUM` × `STRATUM` stratum, the
/// visibility of the previous frame's subset at the rotation of the texel
/// where the previous frame saw the point, on this frame's `depth` and
/// `normals`, against the previous frame's output there; λ = gain ×
/// relative change, in [0, 1], and 0 where the previous frame did not see
/// the point (its history geometry shows another view distance there).
/// Reprojected by the cameras, or by `motion` (full resolution).
pub fn temporal_gradient(
    f: &Frame,
    t: &TemporalUniforms,
    depth: &Image,
    normals: &Image,
    previous: &PreviousFrame,
    motion: Option<&Image>,
) -> Image {
    let previous_view_proj = Mat4::from_cols_array_2d(&t.previous_view_proj);
    let (w, h) = (depth.width, depth.height);
    let mut out = Image::new(w.div_ceil(STRATUM), h.div_ceil(STRATUM), 1);
    for sy in 0..out.height {
        for sx in 0..out.width {
            let pixel = ((sx * STRATUM + STRATUM / 2).min(w - 1), (sy * STRATUM + STRATUM / 2).min(h - 1));
            let uv = uv_of(pixel.0, pixel.1, f.compute);
            let d = depth.sample(uv).x;
            let seed = (t.history_valid != 0 && !f.is_background(d))
                .then(|| {
                    let clip = previous_view_proj * f.world_position(uv, d).extend(1.0);
                    let previous_uv = match motion {
                        Some(m) => uv - m.sample(uv).truncate().truncate(),
                        None => Vec2::new(0.5 + 0.5 * clip.x / clip.w, 0.5 - 0.5 * clip.y / clip.w),
                    };
                    let texel = (previous_uv * f.compute).floor();
                    let on_screen = texel.cmpge(Vec2::ZERO).all() && texel.cmplt(f.compute).all();
                    let g = previous.geometry.sample((texel + 0.5) / f.compute);
                    let same = g.x >= 1.0 && (g.y - clip.w).abs() < t.depth_tolerance * clip.w;
                    (clip.w > 0.0 && on_screen && same).then_some((texel.x as u32, texel.y as u32))
                })
                .flatten();
            let lambda = seed.and_then(|seed| {
                let now = ssao_seeded(f, depth, normals, previous.set, pixel, seed)?;
                let then = previous.signal.sample((Vec2::new(seed.0 as f32, seed.1 as f32) + 0.5) / f.compute).x;
                let change = (now - then).abs() / now.max(then).max(1e-3);
                Some((t.gradient_gain * change).clamp(0.0, 1.0))
            });
            out.store(sx, sy, Vec4::splat(lambda.filter(|l| !l.is_nan()).unwrap_or(0.0)));
        }
    }
    out
}
