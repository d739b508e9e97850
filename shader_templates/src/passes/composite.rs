//! The paper's composite (composite.wgsl): the lighting from the
//! full-resolution signals of each layout, and without GI for comparison.

use super::{Pass, Spec};
use crate::constants::TILE_SIZE;
use crate::variant_key::{Key, Signal};

pub(super) const PASS: Pass = Pass {
    name: "composite",
    variants: |grid| {
        let signals = std::iter::once(None).chain(grid.signals().into_iter().map(Some));
        let spec = |signal: Option<Signal>| {
            let s =
                Spec::compute(Key::Composite { signal }, "composite.wgsl").param("TILE_SIZE", format!("{TILE_SIZE}u"));
            s.flags(signal.map_or(&["none"][..], |signal| signal.stage_flags()))
        };
        signals.map(spec).collect()
    },
};
