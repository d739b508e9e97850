//! The visibility bitmask estimator on the CPU: the `//#if bitmask` half of
//! estimator.wgsl, ssao.wgsl and ssdo.wgsl, operation for operation.

use super::{decode_normal, hash_u32, occluder_radiance, pixel_rotation, uv_of, Frame, Image};
use crate::Estimator;
use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_PI_2, PI};

/// `bitmask_jitter`: the slices' reach jitter.
fn jitter(x: u32, y: u32) -> f32 {
    let h = hash_u32(hash_u32(y ^ hash_u32(x)).wrapping_add(2_654_435_769));
    (h >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// `bitmask_sectors`: the sectors from `lo` to `hi` radians off the projected normal.
fn sectors(lo: f32, hi: f32) -> u32 {
    let edge = |a: f32| ((a * std::f32::consts::FRAC_1_PI + 0.5).clamp(0.0, 1.0) * 32.0 + 0.5).floor() as u32;
    let (first, last) = (edge(lo), edge(hi));
    let count = last - first.min(last);
    // insertBits(0, ~0, first, count), with WGSL's clamping of offset and count.
    let first = first.min(32);
    let count = count.min(32 - first);
    if count == 0 {
        0
    } else {
        (((1u64 << count) - 1) << first) as u32
    }
}

/// One slice's cosine-weighted open and total measure, its weight, and
/// (for SSDO) the environment light through its open sectors and the bounce
/// from the sectors its samples occupied (`BitmaskSlice`).
#[derive(Default)]
struct Slice {
    open: f32,
    total: f32,
    weight: f32,
    environment: Vec3,
    bounce: Vec3,
}

/// The pixel's inputs to its slices.
struct At<'a> {
    f: &'a Frame,
    depth: &'a Image,
    normals: &'a Image,
    /// SSDO's direct light, when the bounce is wanted.
    direct: Option<&'a Image>,
    pixel: (u32, u32),
    uv: Vec2,
    hardware_depth: f32,
    p: Vec3,
    n: Vec3,
    v: Vec3,
}

/// `bitmask_slice`.
fn slice(at: &At, angle: f32, reach: f32) -> Slice {
    let f = at.f;
    let (radius, bias) = (f.radius, f.bias * f.radius);
    let texel = Vec2::new(angle.cos(), angle.sin()) / f.compute;
    let side = f.world_position(at.uv + texel, at.hardware_depth) - at.p;
    let across = (side - at.v * side.dot(at.v)).normalize();
    let radius_texels = reach * radius / side.dot(side).max(1.0e-30).sqrt();
    let (nv, na) = (at.n.dot(at.v), at.n.dot(across));
    let length_n = (nv * nv + na * na).sqrt();
    let inv_n = 1.0 / length_n.max(1.0e-6);
    let tilted = length_n > 1.0e-6;
    let x = if tilted { (at.v * nv + across * na) * inv_n } else { at.v };
    let y = if tilted { (across * nv - at.v * na) * inv_n } else { across };
    let back = at.v * (f.thickness * radius);

    let mut mask = 0u32;
    let mut out = Slice::default();
    for side_sign in [-1.0f32, 1.0] {
        for k in 0..f.bitmask_steps {
            let t = (k + 1) as f32 / f.bitmask_steps as f32;
            let step_uv = at.uv + texel * (side_sign * radius_texels * t);
            let texel_of = (step_uv * f.compute).as_uvec2();
            let on_screen = step_uv.cmpge(Vec2::ZERO).all() && step_uv.cmple(Vec2::ONE).all();
            if !on_screen || (texel_of.x, texel_of.y) == at.pixel {
                continue;
            }
            let q_uv = ((step_uv * f.compute).floor() + 0.5) / f.compute;
            let q_depth = at.depth.sample(q_uv).x;
            if f.is_background(q_depth) {
                continue;
            }
            let delta = f.world_position(q_uv, q_depth) - at.p;
            if !(delta.dot(delta) <= reach * reach * radius * radius) || !(delta.dot(at.n) > bias) {
                continue;
            }
            let front = Vec2::new(delta.dot(at.n) * inv_n, delta.dot(y));
            let behind = if f.back_faces { delta - at.v * at.depth.sample(q_uv).y } else { delta - back };
            let rear = Vec2::new(behind.dot(at.n) * inv_n, behind.dot(y));
            let a = front.y.atan2(front.x);
            let b = a + (front.x * rear.y - front.y * rear.x).atan2(front.dot(rear));
            let occupied = sectors(a.min(b), a.max(b));
            if let Some(direct) = at.direct {
                let new = occupied & !mask;
                if new != 0 {
                    let nq = decode_normal(at.normals.sample(q_uv).truncate());
                    let radiance = occluder_radiance(direct, q_uv);
                    let mid = 0.5 * (a.clamp(-FRAC_PI_2, FRAC_PI_2) + b.clamp(-FRAC_PI_2, FRAC_PI_2));
                    let weight = mid.cos() * (mid + na.atan2(nv)).sin().abs();
                    if nq.dot(delta) < 0.0 {
                        out.bounce += radiance * (new.count_ones() as f32 * weight);
                    }
                }
            }
            mask |= occupied;
        }
    }
    // Read the mask at the sectors' centres, turning (cos α, sin α) by π/32.
    let (cos_gamma, sin_gamma) = if tilted { (nv * inv_n, na * inv_n) } else { (1.0, 0.0) };
    let (mut c, mut s) = (0.049_067_674_f32, -0.998_795_46_f32);
    for i in 0..32 {
        let w = c * (s * cos_gamma + c * sin_gamma).abs();
        out.total += w;
        if mask & (1 << i) == 0 {
            out.open += w;
            if at.direct.is_some() {
                out.environment += w * f.environment_radiance(c * x + s * y);
            }
        }
        let turned = c * 0.995_184_7 - s * 0.098_017_14;
        s = s * 0.995_184_7 + c * 0.098_017_14;
        c = turned;
    }
    out.weight = length_n.max(1.0e-6);
    out
}

/// The pixel's slices summed by weight: (open fraction, environment
/// irradiance, bounce irradiance); `None` on the background.
pub(crate) fn pixel(
    f: &Frame,
    depth: &Image,
    normals: &Image,
    direct: Option<&Image>,
    samples: u32,
    (x, y): (u32, u32),
) -> Option<(f32, Vec3, Vec3)> {
    let uv = uv_of(x, y, f.compute);
    let hardware_depth = depth.sample(uv).x;
    if f.is_background(hardware_depth) {
        return None;
    }
    let p = f.world_position(uv, hardware_depth);
    let n = decode_normal(normals.sample(uv).truncate());
    let v = (f.world_position(uv, 1.0 - f.far_depth) - p).normalize();
    let at = At { f, depth, normals, direct, pixel: (x, y), uv, hardware_depth, p, n, v };
    let angle = pixel_rotation(x, y);
    let jitter = jitter(x, y);
    let slices = Estimator::bitmask_slices(samples, f.bitmask_steps);
    let (mut open, mut total, mut environment, mut bounce) = (0.0, 0.0, Vec3::ZERO, Vec3::ZERO);
    for j in 0..slices {
        let phi = (j as f32 + angle * 0.159_154_94) * (PI / slices as f32);
        let reach = 0.1 + 0.9 * (jitter + j as f32 * 0.618_034).fract();
        let s = slice(&at, phi, reach);
        open += s.weight * s.open;
        total += s.weight * s.total;
        environment += s.weight * s.environment;
        bounce += s.weight * s.bounce;
    }
    let inv_total = 1.0 / total;
    Some(((open * inv_total).clamp(0.0, 1.0), environment * (PI * inv_total), bounce * (PI * inv_total)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::passes::{frame_uniforms, Camera};
    use crate::Config;
    use glam::{Mat4, Vec4};

    #[test]
    fn sectors_round_to_the_nearest_edges_and_stay_in_the_half_circle() {
        assert_eq!(sectors(-FRAC_PI_2, FRAC_PI_2), u32::MAX);
        assert_eq!(sectors(-4.0, 4.0), u32::MAX, "clamped to the half circle");
        assert_eq!(sectors(0.0, FRAC_PI_2), 0xFFFF_0000);
        assert_eq!(sectors(-FRAC_PI_2, 0.0), 0x0000_FFFF);
        // Less than half a sector rounds to none: a tangent plane occupies nothing.
        assert_eq!(sectors(FRAC_PI_2 - 0.4 * PI / 32.0, FRAC_PI_2), 0);
        assert_eq!(sectors(FRAC_PI_2 - 0.6 * PI / 32.0, FRAC_PI_2), 0x8000_0000);
        assert_eq!(sectors(1.0, 0.5), 0, "an empty span");
    }

    /// The depth and normals that `camera` sees of the floor y = 0 and,
    /// with `wall` = Some(x), of the wall x = x above it (the floor ends
    /// there); ray-cast per pixel centre, the background at depth 1.
    fn ray_cast(camera: &Camera, (w, h): (u32, u32), wall: Option<f32>) -> (Image, Image) {
        let view_proj = camera.proj * camera.view;
        let inv = view_proj.inverse();
        let (mut depth, mut normals) = (Image::new(w, h, 1), Image::new(w, h, 4));
        for y in 0..h {
            for x in 0..w {
                let uv = uv_of(x, y, Vec2::new(w as f32, h as f32));
                let at = |z: f32| {
                    let p = inv * Vec4::new(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, z, 1.0);
                    p.truncate() / p.w
                };
                let (o, dir) = (at(0.0), (at(0.5) - at(0.0)).normalize());
                let mut hit = (f32::INFINITY, Vec3::Y);
                if dir.y < 0.0 && wall.is_none_or(|wx| (o + dir * (-o.y / dir.y)).x <= wx) {
                    hit = (-o.y / dir.y, Vec3::Y);
                }
                if let Some(wx) = wall.filter(|_| dir.x > 0.0) {
                    let t = (wx - o.x) / dir.x;
                    if (o + dir * t).y >= 0.0 && t < hit.0 {
                        hit = (t, -Vec3::X);
                    }
                }
                let clip = view_proj * (o + dir * hit.0).extend(1.0);
                depth.store(x, y, Vec4::splat(if hit.0.is_finite() { clip.z / clip.w } else { 1.0 }));
                normals.store(x, y, hit.1.extend(0.0));
            }
        }
        (depth, normals)
    }

    /// A camera that sees the floor run up to the wall x = 1 (`ray_cast`'s), from in front of it.
    fn corner_camera(w: u32, h: u32) -> Camera {
        Camera {
            view: Mat4::look_at_rh(Vec3::new(-2.0, 1.5, 0.3), Vec3::new(1.0, 0.0, 0.0), Vec3::Y),
            proj: Mat4::perspective_rh(0.9, w as f32 / h as f32, 0.1, 100.0),
        }
    }

    /// An open plane is unoccluded: its own samples lie in its tangent plane,
    /// which rounds to no sector, so visibility is 1 (to rounding) and the
    /// environment light is the unoccluded cosine integral.
    #[test]
    fn an_open_plane_is_exactly_unoccluded() {
        let (w, h) = (48, 32);
        let camera = Camera {
            view: Mat4::look_at_rh(Vec3::new(0.0, 2.0, 3.0), Vec3::ZERO, Vec3::Y),
            proj: Mat4::perspective_rh(0.9, w as f32 / h as f32, 0.1, 100.0),
        };
        let config = Config { radius: 1.0, thickness: 4.0, ..Config::default() };
        let f = Frame::new(&frame_uniforms(&config, &camera, (w, h), (w, h))).with_estimator(Estimator::Bitmask);
        let (depth, normals) = ray_cast(&camera, (w, h), None);
        let direct = Image::new(w, h, 4);
        let sky = f.environment_radiance(Vec3::Y);
        let ground = f.environment_radiance(-Vec3::Y);
        // ∫ L cos dω over the upper hemisphere of L = mix(ground, sky, ½ + ½ cos θ): π (5 sky + ground) / 6.
        // The slices estimate it (each slice's directions lean towards the
        // eye differently): one slice (10 samples) is off by up to 9 % at a
        // pixel, four (50 samples) within 5 %.
        let expected = (sky * 5.0 + ground) * (PI / 6.0);
        for samples in [10, 50] {
            for (x, y) in [(4, 4), (24, 16), (43, 27)] {
                let (open, env, bounce) = pixel(&f, &depth, &normals, Some(&direct), samples, (x, y))
                    .unwrap_or_else(|| panic!("the floor covers the frame"));
                // No sector occupied: open and total measures are the same sums.
                assert!((open - 1.0).abs() <= 1e-6, "{samples} samples at ({x}, {y}): {open}");
                let off = (env - expected).abs().max_element() / expected.max_element();
                eprintln!("{samples} samples at ({x}, {y}): environment off by {off:.3}");
                assert!(off < if samples == 50 { 0.05 } else { 0.1 }, "{env} against {expected}");
                assert_eq!(bounce, Vec3::ZERO);
            }
        }
    }

    /// The back-face layer's thickness (estimator.wgsl's `occluder_thickness`):
    /// a layer at the surface itself (every surface seen from its back)
    /// keeps the assumed thickness, and one exactly the assumed thickness
    /// behind it changes nothing; a thin layer only opens (floor pixels that
    /// the wall blocked), and a layer with no back face anywhere (the floor
    /// and the wall single-sided, nothing behind them) only blocks.
    #[test]
    fn the_layer_gives_each_occluder_its_own_thickness() {
        let (w, h) = (96, 64);
        let camera = corner_camera(w, h);
        let (depth, normals) = ray_cast(&camera, (w, h), Some(1.0));
        let config = Config { radius: 1.0, thickness: 0.5, ..Config::default() };
        let uniforms = frame_uniforms(&config, &camera, (w, h), (w, h));
        // The layer `behind` (view distance) behind each texel's front; None: no back face.
        let layer = |f: &Frame, behind: Option<f32>| {
            let mut back = Image::new(w, h, 1);
            for y in 0..h {
                for x in 0..w {
                    let d = depth.load(x, y).x;
                    let b = match behind {
                        Some(t) if d < 1.0 => (1.0 / (f.view_distance(d) + t) - f.lin.y) / f.lin.x,
                        _ => 1.0,
                    };
                    back.store(x, y, glam::Vec4::splat(b));
                }
            }
            // As the occlusion pass reads it: each texel's thickness beside its depth.
            let f = Frame::new(&uniforms).with_back_faces(true);
            super::super::downsample(&f, &super::super::back_layer(&depth, &back), &normals, 1).0
        };
        let mean = |i: &Image| i.data.iter().sum::<f32>() / i.data.len() as f32;
        for estimator in [Estimator::Thickness, Estimator::March, Estimator::Bitmask] {
            let f = Frame::new(&uniforms).with_estimator(estimator);
            let without = super::super::ssao(&f, &depth, &normals, 20);
            let f = f.with_back_faces(true);
            let largest =
                |a: &Image, b: &Image| a.data.iter().zip(&b.data).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max);
            let at_surface = super::super::ssao(&f, &layer(&f, Some(0.0)), &normals, 20);
            let off = largest(&at_surface, &without);
            assert!(off <= 1e-5, "{estimator:?}: a layer at the surface moved a pixel by {off}");
            let same = super::super::ssao(&f, &layer(&f, Some(0.5)), &normals, 20);
            let off = largest(&same, &without);
            assert!(off <= 1e-3, "{estimator:?}: the assumed thickness as a layer moved a pixel by {off}");
            // A thinner occluder can only open a sample, a thicker one only block it.
            let pixels = |a: &Image, b: &Image| a.data.iter().zip(&b.data).map(|(x, y)| x - y).collect::<Vec<f32>>();
            let thin = super::super::ssao(&f, &layer(&f, Some(0.02)), &normals, 20);
            let opened = pixels(&thin, &without);
            assert!(opened.iter().all(|&d| d >= -1e-6), "{estimator:?}: a thin layer blocked a pixel");
            assert!(mean(&thin) > mean(&without) + 0.01, "{estimator:?}: {} against {}", mean(&thin), mean(&without));
            let none = super::super::ssao(&f, &layer(&f, None), &normals, 20);
            let closed = pixels(&without, &none);
            assert!(closed.iter().all(|&d| d >= -1e-6), "{estimator:?}: no back face opened a pixel");
            // The bitmask's wall samples already occupy the wall's span between
            // them at the assumed thickness (0.001 more at most here).
            let most = closed.iter().copied().fold(0.0, f32::max);
            assert!(estimator == Estimator::Bitmask || most > 0.01, "{estimator:?}: no pixel more blocked ({most})");
        }
    }

    /// The analytic visibility of a floor point at distance `d` from an
    /// infinite wall: cosine-weighted directions (uniform on the projected
    /// disc) towards the wall hit it at d / x, blocked when that is within
    /// t·R, t uniform in [0.1, 1) as the truth draws it.
    fn corner_visibility(d: f32, radius: f32) -> f32 {
        let n = 20_000;
        let blocked: f32 = (0..n)
            .map(|i| {
                let x = (i as f32 + 0.5) / n as f32;
                let a = d / (radius * x);
                let reached = if a < 0.1 { 1.0 } else { ((1.0 - a) / 0.9).clamp(0.0, 1.0) };
                2.0 * (1.0 - x * x).sqrt() * reached / n as f32
            })
            .sum();
        1.0 - blocked / PI
    }

    /// A probe with an analytic answer: floor pixels near a wall that faces
    /// the camera, with a thickness that makes the wall solid. Measured with
    /// 6 even steps: mean errors of +0.009 to +0.018 per band of distance;
    /// with 3 steps spaced as t² about +0.045 (the occupied span ended
    /// short of the reach). The bounds sit between the two.
    #[test]
    fn a_corner_matches_the_analytic_visibility() {
        let (w, h) = (192, 128);
        let camera = corner_camera(w, h);
        // The floor up to the wall x = 1, and the wall above it.
        let (depth, normals) = ray_cast(&camera, (w, h), Some(1.0));
        let config = Config { radius: 1.0, thickness: 64.0, ..Config::default() };
        let f = Frame::new(&frame_uniforms(&config, &camera, (w, h), (w, h))).with_estimator(Estimator::Bitmask);
        let visibility = super::super::ssao(&f, &depth, &normals, 50);
        let mut bands = [(0.0f32, 0u32); 4];
        for y in 0..h {
            for x in 0..w {
                let uv = uv_of(x, y, Vec2::new(w as f32, h as f32));
                let d = depth.sample(uv).x;
                let p = f.world_position(uv, d);
                let distance = 1.0 - p.x;
                if d >= 1.0 || p.y.abs() > 1e-3 || p.z.abs() > 0.3 || !(0.03..0.6).contains(&distance) {
                    continue;
                }
                let band = [0.06, 0.15, 0.3, 0.6].iter().position(|&edge| distance < edge).unwrap_or(3);
                bands[band].0 += visibility.sample(uv).x - corner_visibility(distance, 1.0);
                bands[band].1 += 1;
            }
        }
        let (sum, count) = bands.iter().fold((0.0, 0), |(s, c), b| (s + b.0, c + b.1));
        eprintln!("corner: mean error per band {:?}", bands.map(|b| b.0 / b.1.max(1) as f32));
        assert!(bands.iter().all(|b| b.1 >= 3), "too few floor pixels in a band: {bands:?}");
        assert!(bands.iter().all(|b| (b.0 / b.1 as f32).abs() <= 0.025), "{bands:?}");
        assert!((sum / count as f32).abs() <= 0.02, "bias {} over {count} pixels", sum / count as f32);
    }
}
