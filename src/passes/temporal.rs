//! Temporal accumulation (temporal.wgsl): this frame's signal averaged into
//! the reprojected history, at the compute resolution, before the filter.
//! What it writes alternates between two textures from frame to frame
//! ([`TargetSpec::alternating`](super::plan::TargetSpec)): this frame's side
//! is what the next passes read, last frame's side is the history.

use super::plan::{Planner, Stage, COMMON};
use super::{Dispatch, Extent, Slot, Target};
use crate::registry::Key;
use crate::Error;

/// Plans the accumulation of stage `from` into stage `to`; returns `to`.
pub(super) fn plan(
    p: &mut Planner,
    geometry: &[(&'static str, Slot); 2],
    from: Stage,
    to: Stage,
    motion_vectors: bool,
) -> Result<Stage, Error> {
    // 32-bit float: a running average's small updates survive.
    let format = if p.config.method == crate::Method::Ssao {
        wgpu::TextureFormat::R32Float
    } else {
        wgpu::TextureFormat::Rgba32Float
    };
    p.alternating(to.0, format, to.2);
    p.alternating(Target::HistoryGeometry, wgpu::TextureFormat::Rgba32Float, to.2);
    let mut wiring: Vec<_> = COMMON.iter().chain(geometry).copied().collect();
    wiring.extend([
        ("temporal", Slot::Temporal),
        ("signal_in", Slot::Target(from.0)),
        ("signal_out", Slot::Target(to.0)),
        ("history_in", Slot::Previous(to.0)),
        ("geometry_in", Slot::Previous(Target::HistoryGeometry)),
        ("geometry_out", Slot::Target(Target::HistoryGeometry)),
    ]);
    if p.separate_bounce() {
        p.alternating(to.1, wgpu::TextureFormat::Rgba32Float, to.2);
        wiring.extend([
            ("bounce_in", Slot::Target(from.1)),
            ("bounce_out", Slot::Target(to.1)),
            ("bounce_history_in", Slot::Previous(to.1)),
        ]);
    }
    if motion_vectors {
        wiring.push(("motion_tex", Slot::Motion));
    }
    let key = Key::Temporal { signal: p.signal(), motion: motion_vectors };
    p.pass(Some("temporal"), key, wiring, Dispatch::Texels(Extent::Compute))?;
    Ok(to)
}
