//! The temporal gradient (gradient.wgsl, with ssao.wgsl or ssdo.wgsl): at
//! one texel per stratum, the previous frame's samples re-evaluated under
//! this frame's geometry, against the previous frame's own value, so that
//! the temporal pass shortens the histories where the signal changed. It
//! reads last frame's side of the occlusion pass's output, which
//! alternates for it, and the subset of last frame's phase from a uniform
//! of its own ([`History`](super::temporal::History)).

use super::planner::{Planner, StageTargets, COMMON};
use super::{Dispatch, Extent, Slot, Target};
use crate::registry::Key;
use crate::{Error, Method};

/// Plans the gradient of stage `raw` (the occlusion pass's output), read by
/// the temporal pass as [`Target::Gradient`].
pub(super) fn plan(
    p: &mut Planner,
    geometry: &[(&'static str, Slot); 2],
    raw: StageTargets,
    motion_vectors: bool,
) -> Result<(), Error> {
    p.alternate(raw.signal);
    p.texture(Target::Gradient, wgpu::TextureFormat::R32Float, Extent::Strata);
    let mut wiring: Vec<_> = COMMON.iter().chain(geometry).copied().collect();
    // The previous frame's subset, not this frame's.
    wiring.retain(|&(name, _)| name != "generic");
    wiring.extend([
        ("generic", Slot::PreviousSubset),
        ("temporal", Slot::Temporal),
        ("signal_previous", Slot::Previous(raw.signal)),
        ("geometry_previous", Slot::Previous(Target::HistoryGeometry)),
        ("gradient_out", Slot::Target(Target::Gradient)),
    ]);
    if p.config.method == Method::Ssdo {
        wiring.push(("direct_tex", Slot::DirectLight));
    }
    if motion_vectors {
        wiring.push(("motion_tex", Slot::Motion));
    }
    let key = Key::Gradient {
        signal: p.signal(),
        estimator: p.config.estimator,
        steps: p.config.estimator.key_steps(p.config.march_steps, p.config.bitmask_steps),
        motion: motion_vectors,
    };
    p.pass(Some("gradient"), key, wiring, Dispatch::Texels(Extent::Strata))?;
    Ok(())
}

/// The pass's CPU reference, re-exported in [`crate::reference`]: the temporal gradient.
pub mod reference {
    #![allow(clippy::neg_cmp_op_on_partial_ord)]

    use crate::constants::STRATUM;
    use crate::halton;
    use crate::passes::occlusion::reference::ssao_seeded;
    use crate::passes::TemporalUniforms;
    use crate::reference::*;
    use glam::{Mat4, Vec2, Vec4};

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
}
