//! The occlusion pass (ssao.wgsl, ssdo.wgsl): one workgroup per entry of a
//! tile list, every list dispatched with the variant specialised for its
//! sample count. Uniform sampling has one list of every tile; adaptive
//! sampling first builds the lists on the GPU ([`adaptive`](super::adaptive)).

use super::plan::{Planner, Stage, COMMON};
use super::{adaptive, Dispatch, Slot};
use crate::registry::Key;
use crate::{Error, Method, Samples};

/// Plans the occlusion pass, writing stage `out`; returns it.
pub(super) fn plan(p: &mut Planner, geometry: &[(&'static str, Slot); 2], out: Stage) -> Result<Stage, Error> {
    p.stage(out);
    let mut wiring: Vec<_> = COMMON.iter().chain(geometry).copied().collect();
    if p.config.method == Method::Ssdo {
        wiring.extend([("visibility_out", Slot::Target(out.0)), ("direct_tex", Slot::DirectLight)]);
        if p.separate_bounce() {
            wiring.push(("bounce_out", Slot::Target(out.1)));
        }
    } else {
        wiring.push(("occlusion_out", Slot::Target(out.0)));
    }
    // A specialised variant takes its frame's subset of the temporal set by
    // the uniform's phase; the generic one reads the subset from its uniform.
    let temporal = p.config.temporal.is_some() && p.config.shader == crate::Shader::Specialised;
    if temporal {
        wiring.push(("temporal", Slot::Temporal));
    }
    let key = |p: &Planner, samples| Key::Occlusion {
        signal: p.signal(),
        samples: p.specialised(samples),
        tile: p.config.tile_size,
        temporal,
    };
    match p.config.samples {
        Samples::Uniform(n) => {
            wiring.push(("tile_list", Slot::AllTiles));
            p.pass(Some(p.config.method.name()), key(p, n), wiring, Dispatch::AllTiles)?;
        }
        Samples::Adaptive(a) => {
            adaptive::plan(p, geometry)?;
            for (level, n) in a.counts.counts().into_iter().enumerate() {
                let mut wiring = wiring.clone();
                wiring.push(("tile_list", Slot::LevelTiles(level as u32)));
                p.pass(None, key(p, n), wiring, Dispatch::Indirect(level as u32))?;
            }
        }
    }
    Ok(out)
}
