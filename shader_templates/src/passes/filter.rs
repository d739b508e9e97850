//! The geometry-aware bilateral filter (bilateral.wgsl): the separable x and
//! y passes, and the 2D kernel on request, one variant per kernel; at a
//! reduced scale reading the downsampling's packed guides, at full
//! resolution the depth and normals. SSDO's bent normal at a reduced scale
//! is kept along and across each texel's normal (flag `tangent`).

use super::{Pass, Spec};
use crate::constants::TILE_SIZE;
use crate::variant_key::{Axis, Key, Signal};

pub(super) const PASS: Pass = Pass {
    name: "filter",
    variants: |grid| {
        let mut axes = vec![Axis::X, Axis::Y];
        if grid.filter_2d {
            axes.push(Axis::Both);
        }
        let geometry = grid.geometry_sources();
        let mut out = Vec::new();
        for signal in grid.signals().into_iter().chain(grid.bent_signals()) {
            for &guides in &geometry {
                for &axis in &axes {
                    for kernel in grid.with_generic(&grid.filter_kernels) {
                        let s = Spec::compute(Key::Filter { signal, kernel, axis, guides }, "bilateral.wgsl")
                            .param("TILE_SIZE", format!("{TILE_SIZE}u"))
                            .param("AXIS", format!("{}u", axis.index()))
                            .flags(signal.stage_flags())
                            .flags(if guides { &["guides"] } else { &[] })
                            .flags(if guides && signal == Signal::SsdoBent { &["tangent"] } else { &[] });
                        out.push(match kernel {
                            Some(k) => s.param("KERNEL", k),
                            None => s,
                        });
                    }
                }
            }
        }
        out
    },
};
