//! The occlusion pass (ssao.wgsl, ssdo.wgsl): one workgroup per entry of a
//! tile list, every list dispatched with the variant specialised for its
//! sample count. Uniform sampling has one list of every tile; adaptive
//! sampling first builds the lists on the GPU ([`adaptive`](super::adaptive)).

use super::planner::{Planner, StageTargets, COMMON};
use super::{adaptive, Dispatch, Slot};
use crate::constants::TEMPORAL_PHASES;
use crate::registry::Key;
use crate::{Error, Method, Samples};

/// Plans the occlusion pass, writing stage `out`; returns it.
pub(super) fn plan(
    p: &mut Planner,
    geometry: &[(&'static str, Slot); 2],
    out: StageTargets,
) -> Result<StageTargets, Error> {
    p.stage(out);
    let mut wiring: Vec<_> = COMMON.iter().chain(geometry).copied().collect();
    if p.config.method == Method::Ssdo {
        wiring.extend([("visibility_out", Slot::Target(out.signal)), ("direct_tex", Slot::DirectLight)]);
        if p.separate_bounce() {
            wiring.push(("bounce_out", Slot::Target(out.bounce)));
        }
    } else {
        wiring.push(("occlusion_out", Slot::Target(out.signal)));
    }
    if p.signal().bent_texture() {
        wiring.push(("bent_out", Slot::Target(out.bent)));
    }
    // With temporal accumulation a specialised pass has one variant per
    // phase, each with its subset baked in, and runs its frame's; the generic
    // variant reads its frame's subset from its uniform.
    let phases = match p.config.temporal {
        Some(_) if p.config.shader == crate::Shader::Specialised => TEMPORAL_PHASES,
        _ => 1,
    };
    let keys = |p: &Planner, samples| -> Vec<Key> {
        (0..phases)
            .map(|phase| Key::Occlusion {
                signal: p.signal(),
                estimator: p.config.estimator,
                steps: p.config.estimator.key_steps(p.config.march_steps, p.config.bitmask_steps),
                samples: p.specialised(samples),
                tile: p.config.tile_size,
                phase,
                back_faces: p.config.back_faces,
            })
            .collect()
    };
    match p.config.samples {
        Samples::Uniform(n) => {
            wiring.push(("tile_list", Slot::AllTiles));
            p.phased_pass(Some(p.config.method.name()), &keys(p, n), wiring, Dispatch::AllTiles)?;
        }
        Samples::Adaptive(a) => {
            adaptive::plan(p, geometry)?;
            for (level, n) in a.counts.counts().into_iter().enumerate() {
                let mut wiring = wiring.clone();
                wiring.push(("tile_list", Slot::LevelTiles(level as u32)));
                p.phased_pass(None, &keys(p, n), wiring, Dispatch::Indirect(level as u32))?;
            }
        }
    }
    Ok(out)
}

/// The pass's CPU reference, re-exported in [`crate::reference`]: SSAO, SSDO and the bent normal, each estimator as the templates compute it.
pub mod reference {
    #![allow(clippy::neg_cmp_op_on_partial_ord)]

    use crate::halton;
    use crate::reference::*;
    use crate::Estimator;
    use glam::{Mat3, Vec2, Vec3, Vec4};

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
                    Estimator::Reach => {
                        (2.0 - f.world_position(uv, d).distance(p) / (reach * f.radius)).clamp(0.0, 1.0)
                    }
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
    fn pixel_setup_seeded(
        f: &Frame,
        depth: &Image,
        normals: &Image,
        pixel: (u32, u32),
        seed: (u32, u32),
    ) -> Option<Pixel> {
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
    pub(crate) fn ssao_seeded(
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
                    let (uv, occ, d) =
                        sample_occluder(f, depth, px.p, px.p + w * (s.radius * f.radius), s.radius, (x, y));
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
}
