//! The temporal gradient (ssao.wgsl and ssdo.wgsl with `gradient`): the
//! occlusion pass's estimator at one texel per stratum, with the previous
//! frame's subset (read from its uniform: one generic variant serves every
//! sample count and phase) and rotation, under this frame's geometry. One
//! variant per signal layout, estimator (march: per step count) and
//! reprojection, with temporal accumulation; the estimators without a
//! Halton set take no temporal phases, so have no gradient.

use super::occlusion::estimators;
use super::{Pass, Spec};
use crate::constants::TILE_SIZE;
use crate::variant_key::{Estimator, Key, Method, Signal};

pub(super) const PASS: Pass = Pass {
    name: "gradient",
    variants: |grid| {
        if !grid.temporal {
            return Vec::new();
        }
        let halton = grid.estimators.iter().copied().filter(|e| e.uses_halton_set());
        let estimators = estimators(grid, halton);
        let mut out = Vec::new();
        for signal in grid.signals() {
            for &(estimator, steps) in &estimators {
                for motion in [false, true] {
                    out.push(spec(signal, (estimator, steps), motion));
                }
            }
        }
        out
    },
};

fn spec(signal: Signal, (estimator, steps): (Estimator, u32), motion: bool) -> Spec {
    let key = Key::Gradient { signal, estimator, steps, motion };
    let template = if signal.method() == Method::Ssao { "ssao.wgsl" } else { "ssdo.wgsl" };
    let mut s = Spec::compute(key, template)
        .param("TILE_SIZE", format!("{TILE_SIZE}u"))
        .flags(&["generic", "gradient", estimator.flag()])
        .flags(signal.occlusion_flags())
        .flags(if motion { &["motion"] } else { &[] });
    if estimator == Estimator::March {
        s = s.param("MARCH_STEPS", format!("{steps}u"));
    }
    s
}
