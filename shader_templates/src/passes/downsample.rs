//! Depth and normals to the compute resolution, and the upsampling's packed
//! guides (downsample.wgsl): one variant per reduced scale. Where the grid
//! asks for the back-face layer, one more per reduced scale that packs each
//! texel's thickness beside its depth, and at full resolution one that packs
//! the layer alone (`full`: the other passes read the app's own geometry).

use super::{Pass, Spec};
use crate::constants::TILE_SIZE;
use crate::variant_key::Key;

pub(super) const PASS: Pass = Pass {
    name: "downsample",
    variants: |grid| {
        let reduced = grid.reduced_scales();
        let spec = |scale: Option<u32>, back_faces: bool| {
            let key = Key::Downsample { scale, back_faces };
            let mut s = Spec::compute(key, "downsample.wgsl").param("TILE_SIZE", format!("{TILE_SIZE}u"));
            if back_faces {
                s = s.flags(&["back"]);
            }
            if scale == Some(1) {
                s = s.flags(&["full"]);
            }
            match scale {
                Some(scale) => s.param("SCALE", format!("{scale}u")),
                None => s,
            }
        };
        let mut out = Vec::new();
        if !reduced.is_empty() {
            out.extend(grid.with_generic(&reduced).into_iter().map(|scale| spec(scale, false)));
        }
        if !grid.back_face_estimators().is_empty() {
            if grid.scales.contains(&1) {
                out.push(spec(Some(1), true));
            }
            if !reduced.is_empty() {
                out.extend(grid.with_generic(&reduced).into_iter().map(|scale| spec(scale, true)));
            }
        }
        out
    },
};
