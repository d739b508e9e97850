//! The paper's preprocessing, at one value per tile (importance.wgsl), and
//! the GPU's classification of the tiles into one list per sample count
//! (classify.wgsl): the histogram of importance, the bin → count table that
//! meets the budget, the lists, and the indirect arguments of each.

use super::planner::Planner;
use super::{AdaptiveBuffer as B, Dispatch, Extent, Slot, Target};
use crate::registry::Key;
use crate::Error;

/// Plans the importance map and the classification.
pub(super) fn plan(p: &mut Planner, geometry: &[(&'static str, Slot); 2]) -> Result<(), Error> {
    p.texture(Target::Importance, wgpu::TextureFormat::R32Float, Extent::Tiles);
    let mut wiring: Vec<_> = [("frame", Slot::Frame)].iter().chain(geometry).copied().collect();
    wiring.extend([
        ("adaptive", Slot::Buffer(B::Uniforms)),
        ("importance_out", Slot::Target(Target::Importance)),
        ("histogram", Slot::Buffer(B::Histogram)),
    ]);
    let key = Key::Importance { tile: p.config.tile_size };
    // Each pass clears what it accumulates into, so that any pass run again
    // on its own (`Pipeline::encode_pass`, as a per-pass timing does) gives
    // the same result: the importance its histogram, the classification its
    // lists.
    p.pass(Some("importance"), key, wiring, Dispatch::Texels(Extent::Tiles))?.clears = vec![B::Histogram];
    let classify = vec![
        ("adaptive", Slot::Buffer(B::Uniforms)),
        ("importance_tex", Slot::Target(Target::Importance)),
        ("tile_lists", Slot::Buffer(B::TileLists)),
        ("dispatch_args", Slot::Buffer(B::DispatchArgs)),
        ("histogram", Slot::Buffer(B::Histogram)),
        ("level_table", Slot::Buffer(B::LevelTable)),
    ];
    p.pass(Some("classify_levels"), Key::ClassifyLevels, classify.clone(), Dispatch::Once)?;
    p.pass(Some("classify"), Key::Classify, classify.clone(), Dispatch::Texels(Extent::Tiles))?.clears =
        vec![B::TileLists];
    p.pass(Some("classify_args"), Key::ClassifyArgs, classify, Dispatch::Once)?;
    Ok(())
}

/// The pass's CPU reference, re-exported in [`crate::reference`]: the importance map's histogram, the budget's level table and the tile classification.
pub mod reference {
    #![allow(clippy::neg_cmp_op_on_partial_ord)]

    /// Bins of the importance histogram (`HISTOGRAM_BINS` in common.wgsl).
    pub const HISTOGRAM_BINS: usize = 64;

    /// `importance_bin` of common.wgsl.
    pub fn importance_bin(importance: f32) -> usize {
        ((importance.max(0.0) * HISTOGRAM_BINS as f32) as usize).min(HISTOGRAM_BINS - 1)
    }

    /// The histogram of tile importances, leaving out tiles without geometry (< 0).
    pub fn importance_histogram(importance: &[f32]) -> [u32; HISTOGRAM_BINS] {
        let mut h = [0u32; HISTOGRAM_BINS];
        for &v in importance.iter().filter(|v| **v >= 0.0) {
            h[importance_bin(v)] += 1;
        }
        h
    }

    /// `build_levels` of classify.wgsl: the level of each bin, for the largest
    /// importance scale whose mean count stays within `budget`.
    pub fn level_table(histogram: &[u32; HISTOGRAM_BINS], counts: &[u32], budget: f32) -> [u32; HISTOGRAM_BINS] {
        let levels = counts.len() as u32;
        let bin_level = |b: usize, s: f32| {
            let center = (b as f32 + 0.5) / HISTOGRAM_BINS as f32;
            ((s * center * levels as f32).floor() as u32).min(levels - 1)
        };
        let total: f32 = histogram.iter().map(|&h| h as f32).sum();
        let (mut lo, mut hi) = (0.0f32, 1.0e6f32);
        for _ in 0..48 {
            let mid = 0.5 * (lo + hi);
            let sum: f32 =
                (0..HISTOGRAM_BINS).map(|b| histogram[b] as f32 * counts[bin_level(b, mid) as usize] as f32).sum();
            if sum <= budget * total {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        std::array::from_fn(|b| bin_level(b, lo))
    }

    /// The level of every tile (`main` of classify.wgsl): tiles without
    /// geometry go to level 0.
    pub fn classify(importance: &[f32], table: &[u32; HISTOGRAM_BINS]) -> Vec<u32> {
        importance.iter().map(|&v| if v < 0.0 { 0 } else { table[importance_bin(v)] }).collect()
    }
}
