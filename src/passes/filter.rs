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
