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

/// The pass's CPU reference, re-exported in [`crate::reference`]: depth and normals to the compute resolution, and the back-face layer.
pub mod reference {
    #![allow(clippy::neg_cmp_op_on_partial_ord)]

    use crate::reference::*;
    use glam::Vec4;

    /// Depth (one channel; with the back-face layer two, the second its
    /// thickness from the layer at the same texel) and normals at 1/`scale`:
    /// each block's depth medoid.
    pub fn downsample(f: &Frame, full_depth: &Image, full_normals: &Image, scale: u32) -> (Image, Image) {
        let (lw, lh) = (f.compute.x as u32, f.compute.y as u32);
        let mut depth = Image::new(lw, lh, if f.back_faces { 2 } else { 1 });
        let mut normals = Image::new(lw, lh, 4);
        let max = (full_depth.width - 1, full_depth.height - 1);
        for y in 0..lh {
            for x in 0..lw {
                let texel = |i: u32| ((x * scale + i % scale).min(max.0), (y * scale + i / scale).min(max.1));
                let depths: Vec<f32> = (0..scale * scale)
                    .map(|i| {
                        let (qx, qy) = texel(i);
                        let d = full_depth.load(qx, qy).x;
                        if (0.0..=1.0).contains(&d) {
                            d
                        } else {
                            f.far_depth
                        }
                    })
                    .collect();
                let mut best = (0usize, f32::MAX);
                for (i, &di) in depths.iter().enumerate() {
                    let cost: f32 = depths.iter().map(|&dj| (di - dj).abs()).sum();
                    if cost < best.1 {
                        best = (i, cost);
                    }
                }
                let (qx, qy) = texel(best.0 as u32);
                let thickness =
                    if f.back_faces { f.occluder_thickness(depths[best.0], full_depth.load(qx, qy).y) } else { 0.0 };
                depth.store(x, y, Vec4::new(depths[best.0], thickness, 0.0, 1.0));
                normals.store(x, y, full_normals.load(qx, qy));
            }
        }
        (depth, normals)
    }

    /// A full-resolution depth image with the back-face layer's depth in its
    /// second channel, as [`downsample`] takes it with [`Frame::with_back_faces`].
    pub fn back_layer(depth: &Image, back: &Image) -> Image {
        let mut out = Image::new(depth.width, depth.height, 4);
        for y in 0..depth.height {
            for x in 0..depth.width {
                out.store(x, y, Vec4::new(depth.load(x, y).x, back.load(x, y).x, 0.0, 1.0));
            }
        }
        out
    }
}
