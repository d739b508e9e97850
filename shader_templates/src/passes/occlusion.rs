//! The occlusion pass (ssao.wgsl, ssdo.wgsl): one variant per signal layout,
//! tile size, estimator (march and bitmask: per step count) and sample count, its Halton set baked in as
//! unrolled literals; with temporal accumulation, one per phase of the
//! temporal set. The bent-normal layouts take the Halton estimators alone
//! and no temporal phases (the temporal pass does not carry them); so do
//! those that read the back-face layer (`back_faces: true`).

use super::{Pass, Spec};
use crate::constants::TEMPORAL_PHASES;
use crate::grid::Grid;
use crate::halton;
use crate::variant_key::{Estimator, Key, Method, Signal};

pub(super) const PASS: Pass = Pass {
    name: "occlusion",
    variants: |grid| {
        let mut out = Vec::new();
        for signal in grid.signals().into_iter().chain(grid.bent_signals()) {
            for &tile in grid.tile_sizes.iter() {
                for (estimator, steps) in estimators(grid, grid.estimators.iter().copied()) {
                    if signal.bent() && !estimator.uses_halton_set() {
                        continue;
                    }
                    // Phase 0 is uniform sampling's set; temporal accumulation
                    // adds the others, which the bitmask (no Halton set) lacks.
                    let temporal = grid.temporal && estimator.uses_halton_set() && !signal.bent();
                    let phases = if temporal { TEMPORAL_PHASES } else { 1 };
                    let v = |samples, phase| spec(signal, (estimator, steps), samples, tile, phase, false);
                    for phase in 0..phases {
                        out.extend(grid.samples.iter().map(|&n| v(Some(n), phase)));
                    }
                    if grid.generic {
                        out.push(v(None, 0));
                    }
                }
            }
        }
        // The back-face layer's variants: uniform sampling's set alone (no
        // temporal phases, no bent normal), to keep the grid's expansion small.
        for signal in grid.signals() {
            for &tile in grid.tile_sizes.iter() {
                for estimator in estimators(grid, grid.back_face_estimators().into_iter()) {
                    for samples in grid.with_generic(&grid.samples) {
                        out.push(spec(signal, estimator, samples, tile, 0, true));
                    }
                }
            }
        }
        out
    },
};

/// Each estimator with each step count the grid gives it (march's and the
/// bitmask's steps, 0 for the others).
pub(super) fn estimators(grid: &Grid, estimators: impl Iterator<Item = Estimator>) -> Vec<(Estimator, u32)> {
    estimators.flat_map(|e| grid.steps_of(e).into_iter().map(move |steps| (e, steps))).collect()
}

fn spec(
    signal: Signal,
    (estimator, steps): (Estimator, u32),
    samples: Option<u32>,
    tile: u32,
    phase: u32,
    back_faces: bool,
) -> Spec {
    let key = Key::Occlusion { signal, estimator, steps, samples, tile, phase, back_faces };
    let template = if signal.method() == Method::Ssao { "ssao.wgsl" } else { "ssdo.wgsl" };
    let mut s = Spec::compute(key, template)
        .param("TILE_SIZE", format!("{tile}u"))
        .flags(&[estimator.flag()])
        .flags(signal.occlusion_flags());
    // Each estimator that steps bakes its own count; the others never read
    // MARCH_STEPS or BITMASK_STEPS (the shared defaults stand).
    match estimator {
        Estimator::March => s = s.param("MARCH_STEPS", format!("{steps}u")),
        Estimator::Bitmask => s = s.param("BITMASK_STEPS", format!("{steps}u")),
        _ => {}
    }
    if back_faces {
        s = s.flags(&["back"]);
    }
    if let Some(n) = samples {
        s = s.param("SAMPLE_COUNT", format!("{n}u"));
        s.samples = sample_literals(&halton::phase_samples(n, phase, TEMPORAL_PHASES));
    }
    s
}

/// A Halton sample set as WGSL literals: direction xyz, radius w.
fn sample_literals(set: &[halton::HemisphereSample]) -> Vec<String> {
    set.iter().map(|s| format!("vec4<f32>({:e}, {:e}, {:e}, {:e})", s.dir[0], s.dir[1], s.dir[2], s.radius)).collect()
}
