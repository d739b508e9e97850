//! The occlusion pass (ssao.wgsl, ssdo.wgsl): one workgroup per entry of a
//! tile list, every list dispatched with the variant specialised for its
//! sample count. Uniform sampling has one list of every tile; adaptive
//! sampling first builds the lists on the GPU ([`adaptive`](super::adaptive)).

use super::planner::{Planner, StageTargets, COMMON};
use super::{adaptive, Dispatch, Slot};
use crate::constants::TEMPORAL_PHASES;
use crate::registry::Key;
use crate::{Error, Method, Samples};

/// Plans the occlusion pass, writing stage `out`; returns it.
pub(super) fn plan(
    p: &mut Planner,
    geometry: &[(&'static str, Slot); 2],
    out: StageTargets,
) -> Result<StageTargets, Error> {
    p.stage(out);
    let mut wiring: Vec<_> = COMMON.iter().chain(geometry).copied().collect();
    if p.config.method == Method::Ssdo {
        wiring.extend([("visibility_out", Slot::Target(out.signal)), ("direct_tex", Slot::DirectLight)]);
        if p.separate_bounce() {
            wiring.push(("bounce_out", Slot::Target(out.bounce)));
        }
    } else {
        wiring.push(("occlusion_out", Slot::Target(out.signal)));
    }
    if p.signal().bent_texture() {
        wiring.push(("bent_out", Slot::Target(out.bent)));
    }
    // With temporal accumulation a specialised pass has one variant per
    // phase, each with its subset baked in, and runs its frame's; the generic
    // variant reads its frame's subset from its uniform.
    let phases = match p.config.temporal {
        Some(_) if p.config.shader == crate::Shader::Specialised => TEMPORAL_PHASES,
        _ => 1,
    };
    let keys = |p: &Planner, samples| -> Vec<Key> {
        (0..phases)
            .map(|phase| Key::Occlusion {
                signal: p.signal(),
                estimator: p.config.estimator,
                steps: p.config.estimator.key_steps(p.config.march_steps, p.config.bitmask_steps),
                samples: p.specialised(samples),
                tile: p.config.tile_size,
                phase,
                back_faces: p.config.back_faces,
            })
            .collect()
    };
    match p.config.samples {
        Samples::Uniform(n) => {
            wiring.push(("tile_list", Slot::AllTiles));
            p.phased_pass(Some(p.config.method.name()), &keys(p, n), wiring, Dispatch::AllTiles)?;
        }
        Samples::Adaptive(a) => {
            adaptive::plan(p, geometry)?;
            for (level, n) in a.counts.counts().into_iter().enumerate() {
                let mut wiring = wiring.clone();
                wiring.push(("tile_list", Slot::LevelTiles(level as u32)));
                p.phased_pass(None, &keys(p, n), wiring, Dispatch::Indirect(level as u32))?;
            }
        }
    }
    Ok(out)
}
