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
