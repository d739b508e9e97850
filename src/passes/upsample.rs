//! Joint bilateral upsampling to the full resolution (jbu.wgsl): into the
//! full-resolution signals (upsample.wgsl) when the app asks for them, or
//! straight into the lighting (resolve.wgsl, the fused resolve) when it asks
//! for the lighting alone.

use super::planner::{stage_wiring, Planner, StageTargets, COMMON, FULL_GEOMETRY, GUIDES, OUTPUT};
use super::{Dispatch, Extent, Slot, Target};
use crate::registry::Key;
use crate::Error;

/// Plans the upsampling of stage `from` (scale > 1).
pub(super) fn plan(p: &mut Planner, geometry: &[(&'static str, Slot); 2], from: StageTargets) -> Result<(), Error> {
    let (signal, upsampling) = (p.signal(), p.upsampling());
    if p.config.outputs.signals() {
        p.stage(OUTPUT);
        let extra = [FULL_GEOMETRY[0], FULL_GEOMETRY[1], GUIDES];
        let wiring = stage_wiring(p, geometry, from, OUTPUT, &extra);
        p.pass(Some("upsample"), Key::Upsample { signal, upsampling }, wiring, Dispatch::Texels(Extent::Full))?;
    } else if p.config.outputs.lighting {
        p.texture(Target::Lighting, wgpu::TextureFormat::Rgba16Float, Extent::Full);
        let mut wiring: Vec<_> = COMMON.iter().chain(geometry).chain(&FULL_GEOMETRY).copied().collect();
        wiring.extend([
            GUIDES,
            ("albedo_tex", Slot::Albedo),
            ("direct_tex", Slot::DirectLight),
            ("signal_in", Slot::Target(from.signal)),
            ("lighting_out", Slot::Target(Target::Lighting)),
        ]);
        if p.separate_bounce() {
            wiring.push(("bounce_in", Slot::Target(from.bounce)));
        }
        p.pass(Some("resolve"), Key::Resolve { signal, upsampling }, wiring, Dispatch::Texels(Extent::Full))?;
    }
    Ok(())
}

/// The pass's CPU reference, re-exported in [`crate::reference`]: joint bilateral upsampling, and its bent normal.
pub mod reference {
    #![allow(clippy::neg_cmp_op_on_partial_ord)]

    use crate::reference::*;
    use glam::{Vec2, Vec4};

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
                let nearest =
                    ((nearest.x as i32).clamp(0, low_size.0 - 1), (nearest.y as i32).clamp(0, low_size.1 - 1));
                let mut sums = vec![Vec4::ZERO; signals.len()];
                let mut weight_sum = 0.0;
                // Kernel 2: the bilinear footprint, weighted bilinearly; else
                // kernel² texels around the nearest, weighted by a Gaussian.
                let bilinear = kernel == 2;
                let (centre, first, last) = if bilinear {
                    ((low.x.floor() as i32, low.y.floor() as i32), 0, 1)
                } else {
                    (nearest, -half, half)
                };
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
}
