//! Depth and normals to the compute resolution, and the upsampling's packed
//! guides (downsample.wgsl): one variant per reduced scale.

use super::{Pass, Spec};
use crate::constants::TILE_SIZE;
use crate::variant_key::Key;

pub(super) const PASS: Pass = Pass {
    name: "downsample",
    variants: |grid| {
        let reduced = grid.reduced_scales();
        if reduced.is_empty() {
            return Vec::new();
        }
        let spec = |scale: Option<u32>| {
            let s =
                Spec::compute(Key::Downsample { scale }, "downsample.wgsl").param("TILE_SIZE", format!("{TILE_SIZE}u"));
            match scale {
                Some(scale) => s.param("SCALE", format!("{scale}u")),
                None => s,
            }
        };
        grid.with_generic(&reduced).into_iter().map(spec).collect()
    },
};
