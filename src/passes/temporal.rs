//! Temporal accumulation (temporal.wgsl): this frame's signal averaged into
//! the reprojected history, at the compute resolution, before the filter.
//! What it writes alternates between two textures from frame to frame
//! ([`TargetSpec::alternating`](super::plan::TargetSpec)): this frame's side
//! is what the next passes read, last frame's side is the history.

use super::planner::{Planner, StageTargets, COMMON, GUIDES};
use super::uniforms::{temporal_uniforms, Camera, GenericUniforms, TemporalUniforms};
use super::{Dispatch, Extent, Slot, Target};
use crate::registry::Key;
use crate::{Error, Temporal};
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::Mutex;

/// Plans the accumulation of stage `from` into stage `to`; returns `to`.
pub(super) fn plan(
    p: &mut Planner,
    geometry: &[(&'static str, Slot); 2],
    from: StageTargets,
    to: StageTargets,
    motion_vectors: bool,
    gradient: bool,
) -> Result<StageTargets, Error> {
    // 32-bit float: a running average's small updates survive.
    let format = if p.config.method == crate::Method::Ssao {
        wgpu::TextureFormat::R32Float
    } else {
        wgpu::TextureFormat::Rgba32Float
    };
    p.alternating(to.signal, format, to.extent);
    p.alternating(Target::HistoryGeometry, wgpu::TextureFormat::Rgba32Float, to.extent);
    let mut wiring: Vec<_> = COMMON.iter().chain(geometry).copied().collect();
    wiring.extend([
        ("temporal", Slot::Temporal),
        ("signal_in", Slot::Target(from.signal)),
        ("signal_out", Slot::Target(to.signal)),
        ("history_in", Slot::Previous(to.signal)),
        ("geometry_in", Slot::Previous(Target::HistoryGeometry)),
        ("geometry_out", Slot::Target(Target::HistoryGeometry)),
    ]);
    if p.separate_bounce() {
        p.alternating(to.bounce, wgpu::TextureFormat::Rgba32Float, to.extent);
        wiring.extend([
            ("bounce_in", Slot::Target(from.bounce)),
            ("bounce_out", Slot::Target(to.bounce)),
            ("bounce_history_in", Slot::Previous(to.bounce)),
        ]);
    }
    if motion_vectors {
        wiring.push(("motion_tex", Slot::Motion));
    }
    if gradient {
        wiring.push(("gradient_tex", Slot::Target(Target::Gradient)));
    }
    // At a reduced scale the geometry comes from the downsampling's packed guides.
    let guides = p.config.scale > 1;
    if guides {
        wiring.push(GUIDES);
    }
    let key = Key::Temporal { signal: p.signal(), motion: motion_vectors, gradient, guides };
    p.pass(Some("temporal"), key, wiring, Dispatch::Texels(Extent::Compute))?;
    Ok(to)
}

/// What the accumulation carries from frame to frame: its uniforms, which
/// side of each alternating target is this frame's, and the camera to
/// reproject from.
pub(super) struct History {
    /// `TemporalUniforms`.
    uniforms: wgpu::Buffer,
    /// With the temporal gradient: `GenericUniforms` of last frame's subset.
    previous_subset: Option<wgpu::Buffer>,
    /// Frames prepared: its parity is this frame's side of each alternating target.
    frames: AtomicU32,
    /// Whether last frame's side holds a whole frame at this size.
    written: AtomicBool,
    /// The camera of that frame.
    camera: Mutex<Option<Camera>>,
}

impl History {
    pub(super) fn new(device: &wgpu::Device, gradient: bool) -> Self {
        let uniform = |label, size: usize| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        History {
            uniforms: uniform("ssgi temporal uniforms", std::mem::size_of::<TemporalUniforms>()),
            previous_subset: gradient
                .then(|| uniform("ssgi temporal gradient subset", std::mem::size_of::<GenericUniforms>())),
            frames: AtomicU32::new(0),
            written: AtomicBool::new(false),
            camera: Mutex::new(None),
        }
    }

    pub(super) fn uniforms(&self) -> &wgpu::Buffer {
        &self.uniforms
    }

    pub(super) fn previous_subset(&self) -> Option<&wgpu::Buffer> {
        self.previous_subset.as_ref()
    }

    /// Bytes of its uniforms.
    pub(super) fn bytes(&self) -> u64 {
        self.uniforms.size() + self.previous_subset.as_ref().map_or(0, wgpu::Buffer::size)
    }

    /// This frame's side of an alternating target, or (`previous`) last frame's.
    pub(super) fn side(&self, previous: bool) -> u32 {
        (self.frames.load(Ordering::Relaxed) & 1) ^ u32::from(previous)
    }

    /// The next frame reads no history (new textures, a camera cut).
    pub(super) fn reset(&self) {
        self.written.store(false, Ordering::Relaxed);
    }

    /// Starts a frame seen by `camera`: the sides swap, and its uniforms
    /// reproject from the last prepared frame's camera when that frame wrote
    /// a whole history (else it starts afresh).
    pub(super) fn next_frame(&self, queue: &wgpu::Queue, temporal: &Temporal, camera: Camera) {
        self.frames.fetch_add(1, Ordering::Relaxed);
        let mut last = self.camera.lock().unwrap_or_else(|e| e.into_inner());
        let previous = if self.written.swap(true, Ordering::Relaxed) { last.as_ref() } else { None };
        let values = temporal_uniforms(temporal, previous, &camera);
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&values));
        *last = Some(camera);
    }
}

/// The pass's CPU reference, re-exported in [`crate::reference`]: the temporal accumulation.
pub mod reference {
    #![allow(clippy::neg_cmp_op_on_partial_ord)]

    use crate::constants::STRATUM;
    use crate::passes::TemporalUniforms;
    use crate::reference::*;
    use glam::{Mat4, Vec2, Vec3, Vec4};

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
                        let s = (
                            (sx + k % 3 - 1).clamp(0, g.width as i32 - 1),
                            (sy + k / 3 - 1).clamp(0, g.height as i32 - 1),
                        );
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
}
