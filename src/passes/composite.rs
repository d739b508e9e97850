//! The paper's composite (composite.wgsl): direct light plus albedo / π
//! times the ambient term, from the full-resolution signals, or from the
//! environment alone without GI.

use super::planner::Planner;
use super::{Dispatch, Extent, Slot, Target};
use crate::registry::Key;
use crate::{Error, Method};

/// Plans the composite into the lighting.
pub(super) fn plan(p: &mut Planner) -> Result<(), Error> {
    p.texture(Target::Lighting, wgpu::TextureFormat::Rgba16Float, Extent::Full);
    let mut wiring = vec![
        ("frame", Slot::Frame),
        ("point_sampler", Slot::Sampler),
        ("full_depth_tex", Slot::Depth),
        ("full_normal_tex", Slot::Normals),
        ("albedo_tex", Slot::Albedo),
        ("direct_tex", Slot::DirectLight),
        ("occlusion_tex", Slot::Target(Target::Occlusion)),
        ("lighting_out", Slot::Target(Target::Lighting)),
    ];
    if p.separate_bounce() {
        wiring.push(("bounce_tex", Slot::Target(Target::Bounce)));
    }
    // The bent normal, if asked for, plays no part in the lighting.
    let key = Key::Composite { signal: (p.config.method != Method::None).then(|| p.signal().without_bent()) };
    p.pass(Some("composite"), key, wiring, Dispatch::Texels(Extent::Full))?;
    Ok(())
}
