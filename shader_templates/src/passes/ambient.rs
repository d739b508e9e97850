//! The in-app resolve (ambient.wgsl): a module of functions for the app's own
//! full-resolution pass, one per signal layout and specialised upsampling,
//! and at full resolution. Never generic: the app's pass is its own code.

use super::{upsample::upsamplings, Pass, Spec, Stage};
use crate::variant_key::{Key, Upsampling};

pub(super) const PASS: Pass = Pass {
    name: "ambient",
    variants: |grid| {
        let mut each: Vec<Option<Upsampling>> = Vec::new();
        if grid.scales.contains(&1) {
            each.push(None);
        }
        each.extend(upsamplings(grid).into_iter().map(Some));
        let mut out = Vec::new();
        for signal in grid.signals() {
            for &upsampling in &each {
                // Validated through its fragment entry point `ssgi_validate`,
                // which the generator then removes.
                let s = Spec::compute(Key::Ambient { signal, upsampling }, "ambient.wgsl")
                    .entry("ssgi_validate", Stage::Module)
                    .flags(signal.stage_flags());
                out.push(match upsampling {
                    Some(Upsampling { kernel, scale }) => s.param("KERNEL", kernel).param("SCALE", format!("{scale}u")),
                    None => s.flags(&["full"]),
                });
            }
        }
        out
    },
};
