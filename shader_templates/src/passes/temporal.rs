//! Temporal accumulation (temporal.wgsl): one variant per signal layout,
//! reprojecting by the cameras or by the app's motion vectors; at a reduced
//! scale reading the downsampling's packed guides, at full resolution the
//! depth and normals (as the filter does); with and without the temporal
//! gradient's cap.

use super::{Pass, Spec};
use crate::constants::TILE_SIZE;
use crate::variant_key::{Key, Signal};

pub(super) const PASS: Pass = Pass {
    name: "temporal",
    variants: |grid| {
        if !grid.temporal {
            return Vec::new();
        }
        let geometry = grid.geometry_sources();
        let spec = |signal: Signal, motion: bool, gradient: bool, guides: bool| {
            Spec::compute(Key::Temporal { signal, motion, gradient, guides }, "temporal.wgsl")
                .param("TILE_SIZE", format!("{TILE_SIZE}u"))
                .flags(signal.stage_flags())
                .flags(if motion { &["motion"] } else { &[] })
                .flags(if gradient { &["gradient"] } else { &[] })
                .flags(if guides { &["guides"] } else { &[] })
        };
        let mut out = Vec::new();
        for signal in grid.signals() {
            for &guides in &geometry {
                for motion in [false, true] {
                    out.extend([spec(signal, motion, false, guides), spec(signal, motion, true, guides)]);
                }
            }
        }
        out
    },
};
