//! The geometry-aware bilateral filter (bilateral.wgsl): two separable
//! passes, x then y, or the 2D kernel in one (`Config::filter_2d`).

use super::planner::{stage_wiring, Planner, StageTargets, GUIDES, OUTPUT};
use super::{Dispatch, Extent, Slot, Target};
use crate::registry::Key;
use crate::variant_key::Axis;
use crate::Error;

/// Plans the filter of stage `from`; returns the stage it writes (the
/// full-resolution outputs at scale 1).
pub(super) fn plan(
    p: &mut Planner,
    geometry: &[(&'static str, Slot); 2],
    from: StageTargets,
) -> Result<StageTargets, Error> {
    let to = if p.config.scale > 1 {
        StageTargets {
            signal: Target::Filtered,
            bounce: Target::FilteredBounce,
            bent: Target::FilteredBent,
            extent: Extent::Compute,
        }
    } else {
        OUTPUT
    };
    // At a reduced scale the geometry comes from the downsampling's packed guides.
    let guides = p.config.scale > 1;
    let extra: &[(&'static str, Slot)] = if guides { &[GUIDES] } else { &[] };
    let key = |p: &Planner, axis| Key::Filter {
        signal: p.signal(),
        kernel: p.specialised(p.config.filter_kernel),
        axis,
        guides,
    };
    if p.config.filter_2d {
        p.stage(to);
        let wiring = stage_wiring(p, geometry, from, to, extra);
        p.pass(Some("filter"), key(p, Axis::Both), wiring, Dispatch::Texels(to.extent))?;
    } else {
        let between = StageTargets {
            signal: Target::FilteredX,
            bounce: Target::FilteredXBounce,
            bent: Target::FilteredXBent,
            extent: Extent::Compute,
        };
        p.stage(between);
        p.stage(to);
        let wiring = stage_wiring(p, geometry, from, between, extra);
        p.pass(Some("filter_x"), key(p, Axis::X), wiring, Dispatch::Texels(between.extent))?;
        let wiring = stage_wiring(p, geometry, between, to, extra);
        p.pass(Some("filter_y"), key(p, Axis::Y), wiring, Dispatch::Texels(to.extent))?;
    }
    Ok(to)
}

/// The pass's CPU reference, re-exported in [`crate::reference`]: the geometry-aware bilateral filter, and its bent normal.
pub mod reference {
    #![allow(clippy::neg_cmp_op_on_partial_ord)]

    use crate::reference::*;
    use glam::{Vec2, Vec3, Vec4, Vec4Swizzles};

    /// The bilateral filter of a bent normal (see [`bent_normals`]) relative to
    /// each texel's normal, as bilateral.wgsl filters it with `bent`: the
    /// visibility (r) the kernel's mean, the direction (gba) its weighted
    /// local linear fit at the centre, its length relative to the visibility
    /// the fit's (at most 1).
    pub fn bilateral_bent(f: &Frame, depth: &Image, normals: &Image, bent: &Image, kernel: u32, axis: u32) -> Image {
        let decoded = |x, y| decode_normal(normals.load(x, y).truncate());
        let fit =
            along_own_normal(bent, normals, |images| filter(f, depth, normals, images, kernel, axis, true), decoded);
        // The visibility is the mean of r alone, which the move onto the normal leaves as it is.
        let mean = bilateral(f, depth, normals, &[bent], kernel, axis).remove(0);
        let mut out = Image::new(bent.width, bent.height, 4);
        for y in 0..out.height {
            for x in 0..out.width {
                let (visibility, lean) = (mean.load(x, y).x, fit.load(x, y));
                let scale = lean.x.max(lean.yzw().length());
                let g = if scale > 0.0 { lean.yzw() * (visibility / scale) } else { Vec3::ZERO };
                let background = f.is_background(depth.load(x, y).x);
                out.store(x, y, if background { bent.load(x, y) } else { Vec4::new(visibility, g.x, g.y, g.z) });
            }
        }
        out
    }

    /// The geometry-aware bilateral filter of `signals` (one or two images) at
    /// the compute resolution; `axis` 0 and 1 are the separable passes (x, y),
    /// 2 the 2D kernel.
    pub fn bilateral(
        f: &Frame,
        depth: &Image,
        normals: &Image,
        signals: &[&Image],
        kernel: u32,
        axis: u32,
    ) -> Vec<Image> {
        filter(f, depth, normals, signals, kernel, axis, false)
    }

    /// The weighted least-squares fit b ≈ c + g·o at the centre (c), from
    /// the kernel's sums (`s` = Σ w, `s_o` = Σ w o, `s_oo` = Σ w (x², xy, y²),
    /// and Σ w b, Σ w x b, Σ w y b), by Cramer's rule as bilateral.wgsl's
    /// `fit_at_centre` solves it; `None` where the offsets determine no slope.
    fn fit_at_centre(axis: u32, s: f32, s_o: Vec2, s_oo: Vec3, [sum, s_xb, s_yb]: [Vec4; 3]) -> Option<Vec4> {
        if axis == 2 {
            let c0 = s_oo.x * s_oo.z - s_oo.y * s_oo.y;
            let c1 = s_oo.y * s_o.y - s_o.x * s_oo.z;
            let c2 = s_o.x * s_oo.y - s_oo.x * s_o.y;
            let det = s * c0 + s_o.x * c1 + s_o.y * c2;
            (det > 1.0e-4 * s * s_oo.x * s_oo.z).then(|| (c0 * sum + c1 * s_xb + c2 * s_yb) / det)
        } else {
            let det = s * s_oo.x - s_o.x * s_o.x;
            (det > 1.0e-4 * s * s_oo.x).then(|| (s_oo.x * sum - s_o.x * s_xb) / det)
        }
    }

    /// The kernel's weighted mean of each signal, or with `fit` its weighted
    /// least-squares fit c + g·o over the neighbours' offsets o, at the
    /// centre (c; the mean where the offsets determine no slope).
    fn filter(
        f: &Frame,
        depth: &Image,
        normals: &Image,
        signals: &[&Image],
        kernel: u32,
        axis: u32,
        fit: bool,
    ) -> Vec<Image> {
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
                // Per signal: Σ w b, Σ w x b, Σ w y b; and Σ w, Σ w o, Σ w (x², xy, y²).
                let mut sums = vec![[Vec4::ZERO; 3]; signals.len()];
                let (mut weight_sum, mut s_o, mut s_oo) = (0.0, Vec2::ZERO, Vec3::ZERO);
                let reach_y = if axis == 0 { 0 } else { half };
                let reach_x = if axis == 1 { 0 } else { half };
                for dy in -reach_y..=reach_y {
                    for dx in -reach_x..=reach_x {
                        let Some((quv, qd, qn)) = neighbour(f, depth, normals, (x + dx, y + dy), (w, h)) else {
                            continue;
                        };
                        let spatial = (-((dx * dx + dy * dy) as f32) * inv_two_sigma2).exp();
                        let wgt = spatial * f.geometry_weight(d0, n0, qd, qn);
                        // The separable passes' offsets lie along their axis, in x.
                        let o =
                            if axis == 2 { Vec2::new(dx as f32, dy as f32) } else { Vec2::new((dx + dy) as f32, 0.0) };
                        for (sum, s) in sums.iter_mut().zip(signals) {
                            let b = s.sample(quv);
                            sum[0] += wgt * b;
                            sum[1] += wgt * o.x * b;
                            sum[2] += wgt * o.y * b;
                        }
                        weight_sum += wgt;
                        s_o += wgt * o;
                        s_oo += wgt * Vec3::new(o.x * o.x, o.x * o.y, o.y * o.y);
                    }
                }
                let inv = 1.0 / weight_sum.max(1.0);
                for (o, [sum, s_xb, s_yb]) in out.iter_mut().zip(sums) {
                    let centre = fit.then(|| fit_at_centre(axis, weight_sum, s_o, s_oo, [sum, s_xb, s_yb])).flatten();
                    o.store(x as u32, y as u32, centre.unwrap_or(sum * inv));
                }
            }
        }
        out
    }
}
