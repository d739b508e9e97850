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
