//! Depth and normals to the compute resolution (downsample.wgsl): the
//! depth medoid of each block and its normal, so that the geometry the
//! occlusion pass sees is real geometry, never an average across an edge;
//! and the two packed (view distance, decoded normal) as the upsampling's
//! guides. With [`Config::back_faces`](crate::Config::back_faces), each
//! texel's thickness from the back-face layer beside its depth (Rg32Float),
//! so that the occlusion pass reads both in one fetch.

use super::planner::Planner;
use super::{Dispatch, Extent, Slot, Target};
use crate::registry::Key;
use crate::Error;

/// The compute-resolution depth's format: with the back-face layer, the thickness beside it.
fn depth_format(p: &Planner) -> wgpu::TextureFormat {
    if p.config.back_faces {
        wgpu::TextureFormat::Rg32Float
    } else {
        wgpu::TextureFormat::R32Float
    }
}

/// The app's geometry (and back-face layer) that every downsampling reads.
fn inputs(p: &Planner) -> Vec<(&'static str, Slot)> {
    let mut wiring = vec![
        ("frame", Slot::Frame),
        ("generic", Slot::Generic),
        ("full_depth_tex", Slot::Depth),
        ("full_normal_tex", Slot::Normals),
        ("depth_out", Slot::Target(Target::LowDepth)),
    ];
    if p.config.back_faces {
        wiring.push(("full_back_depth_tex", Slot::BackDepth));
    }
    wiring
}

/// Plans the downsampling (scale > 1); returns the compute-resolution depth
/// and normals for the passes after it.
pub(super) fn plan(p: &mut Planner) -> Result<[Slot; 2], Error> {
    p.texture(Target::LowDepth, depth_format(p), Extent::Compute);
    p.texture(Target::LowNormals, wgpu::TextureFormat::Rgba16Float, Extent::Compute);
    p.texture(Target::LowGuides, wgpu::TextureFormat::Rgba32Float, Extent::Compute);
    let mut wiring = inputs(p);
    wiring.extend([("normal_out", Slot::Target(Target::LowNormals)), ("guides_out", Slot::Target(Target::LowGuides))]);
    let key = Key::Downsample { scale: p.specialised(p.config.scale), back_faces: p.config.back_faces };
    p.pass(Some("downsample"), key, wiring, Dispatch::Texels(Extent::Compute))?;
    Ok([Slot::Target(Target::LowDepth), Slot::Target(Target::LowNormals)])
}

/// At full resolution with the back-face layer: the depth and its thickness
/// packed for the occlusion pass alone (always specialised: the other
/// passes read the app's own geometry); returns that texture.
pub(super) fn plan_layer(p: &mut Planner) -> Result<Slot, Error> {
    p.texture(Target::LowDepth, depth_format(p), Extent::Compute);
    let key = Key::Downsample { scale: Some(1), back_faces: true };
    p.pass(Some("back_faces"), key, inputs(p), Dispatch::Texels(Extent::Compute))?;
    Ok(Slot::Target(Target::LowDepth))
}
