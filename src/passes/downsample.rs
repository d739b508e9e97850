//! Depth and normals to the compute resolution (downsample.wgsl): the
//! depth medoid of each block and its normal, so that the geometry the
//! occlusion pass sees is real geometry, never an average across an edge;
//! and the two packed (view distance, decoded normal) as the upsampling's guides.

use super::planner::Planner;
use super::{Dispatch, Extent, Slot, Target};
use crate::registry::Key;
use crate::Error;

/// Plans the downsampling (scale > 1); returns the compute-resolution depth
/// and normals for the passes after it.
pub(super) fn plan(p: &mut Planner) -> Result<[Slot; 2], Error> {
    p.texture(Target::LowDepth, wgpu::TextureFormat::R32Float, Extent::Compute);
    p.texture(Target::LowNormals, wgpu::TextureFormat::Rgba16Float, Extent::Compute);
    p.texture(Target::LowGuides, wgpu::TextureFormat::Rgba32Float, Extent::Compute);
    let wiring = vec![
        ("frame", Slot::Frame),
        ("generic", Slot::Generic),
        ("full_depth_tex", Slot::Depth),
        ("full_normal_tex", Slot::Normals),
        ("depth_out", Slot::Target(Target::LowDepth)),
        ("normal_out", Slot::Target(Target::LowNormals)),
        ("guides_out", Slot::Target(Target::LowGuides)),
    ];
    let key = Key::Downsample { scale: p.specialised(p.config.scale) };
    p.pass(Some("downsample"), key, wiring, Dispatch::Texels(Extent::Compute))?;
    Ok([Slot::Target(Target::LowDepth), Slot::Target(Target::LowNormals)])
}
