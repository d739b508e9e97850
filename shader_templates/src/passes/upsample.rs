//! Joint bilateral upsampling (jbu.wgsl) at each reduced scale and kernel:
//! into the full-resolution signals (upsample.wgsl), or fused into the
//! lighting (resolve.wgsl).

use super::{Pass, Spec};
use crate::constants::TILE_SIZE;
use crate::grid::Grid;
use crate::variant_key::{Key, Signal, Upsampling};

pub(super) const PASS: Pass = Pass {
    name: "upsample",
    variants: |grid| {
        let mut out = Vec::new();
        for signal in grid.signals().into_iter().chain(grid.bent_signals()) {
            for upsampling in grid.with_generic(&upsamplings(grid)) {
                // The resolve runs for the lighting alone, where SSDO's
                // signal is always summed (Config::ssdo_summed) and no bent
                // normal is asked for; the separate upsampling's outputs are
                // the separate signals.
                if !matches!(signal, Signal::Ssdo | Signal::SsaoBent | Signal::SsdoBent) {
                    out.push(spec(Key::Resolve { signal, upsampling }, "resolve.wgsl", signal, upsampling));
                }
                if signal != Signal::SsdoSummed {
                    out.push(spec(Key::Upsample { signal, upsampling }, "upsample.wgsl", signal, upsampling));
                }
            }
        }
        out
    },
};

/// Every specialised upsampling: each reduced scale with each kernel (none
/// at full resolution alone).
pub(super) fn upsamplings(grid: &Grid) -> Vec<Upsampling> {
    let kernels = &grid.upsample_kernels;
    grid.reduced_scales()
        .into_iter()
        .flat_map(|scale| kernels.iter().map(move |&kernel| Upsampling { kernel, scale }))
        .collect()
}

fn spec(key: Key, template: &'static str, signal: Signal, upsampling: Option<Upsampling>) -> Spec {
    let s = Spec::compute(key, template).param("TILE_SIZE", format!("{TILE_SIZE}u")).flags(signal.stage_flags());
    match upsampling {
        Some(Upsampling { kernel, scale }) => s.param("KERNEL", kernel).param("SCALE", format!("{scale}u")),
        None => s,
    }
}
