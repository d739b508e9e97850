//! The paper's preprocessing, one importance value per tile
//! (importance.wgsl), and the tiles' classification into one list per
//! sample count, with the indirect arguments of each (classify.wgsl).

use super::{Pass, Spec, Stage};
use crate::variant_key::Key;

pub(super) const PASS: Pass = Pass {
    name: "adaptive",
    variants: |grid| {
        if !grid.adaptive {
            return Vec::new();
        }
        let importance = grid.tile_sizes.iter().map(|&tile| {
            Spec::compute(Key::Importance { tile }, "importance.wgsl").param("TILE_SIZE", format!("{tile}u"))
        });
        let classify =
            [(Key::ClassifyLevels, "build_levels"), (Key::Classify, "main"), (Key::ClassifyArgs, "write_args")]
                .map(|(key, entry)| Spec::compute(key, "classify.wgsl").entry(entry, Stage::Compute));
        importance.chain(classify).collect()
    },
};
