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

/// The pass's CPU reference, re-exported in [`crate::reference`]: the lighting from the full-resolution signals.
pub mod reference {
    #![allow(clippy::neg_cmp_op_on_partial_ord)]

    use crate::reference::*;
    use glam::Vec3;

    /// The method's full-resolution signals a composite lights with: SSAO's
    /// visibility, or SSDO's environment term and bounce.
    pub enum Ambient<'a> {
        /// No GI: the unoccluded environment.
        None,
        /// SSAO.
        Ssao {
            /// Visibility, one channel.
            visibility: &'a Image,
        },
        /// SSDO with its signals separate.
        Ssdo {
            /// Environment irradiance through open directions (rgb), open fraction (a).
            occlusion: &'a Image,
            /// One-bounce irradiance (rgb).
            bounce: &'a Image,
        },
        /// SSDO's environment and bounce summed in one signal (rgb), as the
        /// pipeline keeps them when only the lighting is asked for.
        SsdoSummed {
            /// Environment plus bounce (rgb).
            ambient: &'a Image,
        },
    }

    /// The composite (shade.wgsl): outgoing radiance = direct + albedo / π ·
    /// ambient irradiance at every full-resolution pixel; the background shows
    /// the sky. The fused resolve is this of [`upsample`]'s output.
    pub fn composite(
        f: &Frame,
        depth: &Image,
        normals: &Image,
        albedo: &Image,
        direct: &Image,
        ambient: Ambient,
    ) -> Image {
        let mut out = Image::new(depth.width, depth.height, 4);
        for y in 0..depth.height {
            for x in 0..depth.width {
                let uv = uv_of(x, y, f.full);
                let d = depth.sample(uv).x;
                if f.is_background(d) {
                    let far = f.world_position(uv, f.far_depth);
                    let near = f.world_position(uv, 1.0 - f.far_depth);
                    out.store(x, y, f.environment_radiance((far - near).normalize()).extend(1.0));
                    continue;
                }
                let n = decode_normal(normals.sample(uv).truncate());
                let irradiance = match &ambient {
                    Ambient::None => f.environment_irradiance(n),
                    Ambient::Ssao { visibility } => f.environment_irradiance(n) * visibility.sample(uv).x,
                    Ambient::Ssdo { occlusion, bounce } => {
                        occlusion.sample(uv).truncate() + bounce.sample(uv).truncate()
                    }
                    Ambient::SsdoSummed { ambient } => ambient.sample(uv).truncate(),
                };
                let radiance = direct.sample(uv).truncate().max(Vec3::ZERO)
                    + albedo.sample(uv).truncate() * (std::f32::consts::FRAC_1_PI * irradiance);
                let finite = radiance.clamp(Vec3::ZERO, Vec3::splat(65504.0));
                out.store(x, y, Vec3::select(radiance.cmpeq(radiance), finite, Vec3::ZERO).extend(1.0));
            }
        }
        out
    }
}
