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
