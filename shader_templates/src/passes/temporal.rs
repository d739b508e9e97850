//! Temporal accumulation (temporal.wgsl): one variant per signal layout,
//! reprojecting by the cameras or by the app's motion vectors.

use super::{Pass, Spec};
use crate::constants::TILE_SIZE;
use crate::variant_key::{Key, Signal};

pub(super) const PASS: Pass = Pass {
    name: "temporal",
    variants: |grid| {
        if !grid.temporal {
            return Vec::new();
        }
        let spec = |signal: Signal, motion| {
            let s = Spec::compute(Key::Temporal { signal, motion }, "temporal.wgsl")
                .param("TILE_SIZE", format!("{TILE_SIZE}u"))
                .flags(signal.stage_flags());
            if motion {
                s.flags(&["motion"])
            } else {
                s
            }
        };
        grid.signals().into_iter().flat_map(|signal| [spec(signal, false), spec(signal, true)]).collect()
    },
};
