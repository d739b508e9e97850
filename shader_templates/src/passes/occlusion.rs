//! The occlusion pass (ssao.wgsl, ssdo.wgsl): one variant per signal layout,
//! tile size, estimator and sample count, its Halton set baked in as
//! unrolled literals; with temporal accumulation, one per phase of the
//! temporal set. The bent-normal layouts take the Halton estimators alone
//! and no temporal phases (the temporal pass does not carry them); so do
//! those that read the back-face layer (`back_faces: true`).

use super::{Pass, Spec};
use crate::constants::TEMPORAL_PHASES;
use crate::halton;
use crate::variant_key::{Estimator, Key, Method, Signal};

pub(super) const PASS: Pass = Pass {
    name: "occlusion",
    variants: |grid| {
        let mut out = Vec::new();
        for signal in grid.signals().into_iter().chain(grid.bent_signals()) {
            for &tile in grid.tile_sizes.iter() {
                for &estimator in grid.estimators.iter() {
                    if signal.bent() && !estimator.uses_halton_set() {
                        continue;
                    }
                    // Phase 0 is uniform sampling's set; temporal accumulation
                    // adds the others, which the bitmask (no Halton set) lacks.
                    let temporal = grid.temporal && estimator.uses_halton_set() && !signal.bent();
                    let phases = if temporal { TEMPORAL_PHASES } else { 1 };
                    for phase in 0..phases {
                        out.extend(grid.samples.iter().map(|&n| spec(signal, estimator, Some(n), tile, phase, false)));
                    }
                    if grid.generic {
                        out.push(spec(signal, estimator, None, tile, 0, false));
                    }
                }
            }
        }
        // The back-face layer's variants: uniform sampling's set alone (no
        // temporal phases, no bent normal), to keep the grid's expansion small.
        for signal in grid.signals() {
            for &tile in grid.tile_sizes.iter() {
                for estimator in grid.back_face_estimators() {
                    for samples in grid.with_generic(&grid.samples) {
                        out.push(spec(signal, estimator, samples, tile, 0, true));
                    }
                }
            }
        }
        out
    },
};

fn spec(signal: Signal, estimator: Estimator, samples: Option<u32>, tile: u32, phase: u32, back_faces: bool) -> Spec {
    let key = Key::Occlusion { signal, estimator, samples, tile, phase, back_faces };
    let template = if signal.method() == Method::Ssao { "ssao.wgsl" } else { "ssdo.wgsl" };
    let mut s = Spec::compute(key, template)
        .param("TILE_SIZE", format!("{tile}u"))
        .flags(&[estimator.flag()])
        .flags(signal.occlusion_flags());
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
