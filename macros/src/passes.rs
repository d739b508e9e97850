//! Which variants a grid makes: each pass is specialised only on the
//! parameters it depends on, so the count is a sum over passes, not a
//! Cartesian product of the grid.

use crate::grid::Grid;
use crate::halton;
use ssgi_templates::constants::{TEMPORAL_PHASES, TILE_SIZE};
use ssgi_templates::variant_key::{Axis, Key, Signal, Upsampling};
use std::collections::BTreeMap;

pub struct Spec {
    pub key: Key,
    pub template: &'static str,
    pub entry_point: &'static str,
    pub stage: naga::ShaderStage,
    pub flags: Vec<&'static str>,
    pub params: BTreeMap<&'static str, String>,
    /// Sample literals for `//#unroll`.
    pub samples: Vec<String>,
}

/// A compute variant of `key` with its specialisation constants and flags.
fn spec(key: Key) -> Spec {
    let mut s = Spec {
        key,
        template: template(key),
        entry_point: "main",
        stage: naga::ShaderStage::Compute,
        flags: Vec::new(),
        params: BTreeMap::new(),
        samples: Vec::new(),
    };
    let mut param = |name, value: String| s.params.insert(name, value);
    match key {
        Key::ShadowVertex | Key::GbufferVertex | Key::GbufferFragment => {
            (s.entry_point, s.stage) = match key {
                Key::ShadowVertex => ("vs_shadow", naga::ShaderStage::Vertex),
                Key::GbufferVertex => ("vs_main", naga::ShaderStage::Vertex),
                _ => ("fs_main", naga::ShaderStage::Fragment),
            };
        }
        Key::ClassifyLevels => s.entry_point = "build_levels",
        Key::Classify => {}
        Key::ClassifyArgs => s.entry_point = "write_args",
        Key::Downsample { scale } => {
            param("TILE_SIZE", format!("{TILE_SIZE}u"));
            if let Some(scale) = scale {
                param("SCALE", format!("{scale}u"));
            }
        }
        Key::Importance { tile } => {
            param("TILE_SIZE", format!("{tile}u"));
        }
        Key::Occlusion { signal, estimator, samples, tile, phase } => {
            param("TILE_SIZE", format!("{tile}u"));
            s.flags.push(estimator.flag());
            if let Some(n) = samples {
                param("SAMPLE_COUNT", format!("{n}u"));
                s.samples = sample_literals(&halton::phase_samples(n, phase, TEMPORAL_PHASES));
            }
            s.flags.extend(signal.occlusion_flags());
        }
        Key::Temporal { signal, motion } => {
            param("TILE_SIZE", format!("{TILE_SIZE}u"));
            s.flags.extend(signal.stage_flags());
            if motion {
                s.flags.push("motion");
            }
        }
        Key::Filter { signal, kernel, axis } => {
            param("TILE_SIZE", format!("{TILE_SIZE}u"));
            param("AXIS", format!("{}u", axis.index()));
            if let Some(k) = kernel {
                param("KERNEL", k.to_string());
            }
            s.flags.extend(signal.stage_flags());
        }
        Key::Upsample { signal, upsampling } | Key::Resolve { signal, upsampling } => {
            param("TILE_SIZE", format!("{TILE_SIZE}u"));
            if let Some(Upsampling { kernel, scale }) = upsampling {
                param("KERNEL", kernel.to_string());
                param("SCALE", format!("{scale}u"));
            }
            s.flags.extend(signal.stage_flags());
        }
        Key::Ambient { signal, upsampling } => {
            // A module of functions: validated through its fragment entry
            // point `ssgi_validate`, which the generator then removes.
            (s.entry_point, s.stage) = ("ssgi_validate", naga::ShaderStage::Fragment);
            match upsampling {
                Some(Upsampling { kernel, scale }) => {
                    param("KERNEL", kernel.to_string());
                    param("SCALE", format!("{scale}u"));
                }
                None => s.flags.push("full"),
            }
            s.flags.extend(signal.stage_flags());
        }
        Key::Composite { signal } => {
            param("TILE_SIZE", format!("{TILE_SIZE}u"));
            match signal {
                Some(signal) => s.flags.extend(signal.stage_flags()),
                None => s.flags.push("none"),
            }
        }
        Key::FetchRate { scattered, fetch } => {
            param("TILE_SIZE", format!("{TILE_SIZE}u"));
            param("SCATTERED", scattered.to_string());
            param("FETCH", fetch.to_string());
        }
    }
    if key.is_generic() {
        s.flags.push("generic");
    }
    s
}

/// The template a key's variant is generated from.
fn template(key: Key) -> &'static str {
    match key {
        Key::ShadowVertex | Key::GbufferVertex | Key::GbufferFragment => "gbuffer.wgsl",
        Key::Downsample { .. } => "downsample.wgsl",
        Key::Importance { .. } => "importance.wgsl",
        Key::ClassifyLevels | Key::Classify | Key::ClassifyArgs => "classify.wgsl",
        Key::Occlusion { signal: Signal::Ssao, .. } => "ssao.wgsl",
        Key::Occlusion { .. } => "ssdo.wgsl",
        Key::Temporal { .. } => "temporal.wgsl",
        Key::Filter { .. } => "bilateral.wgsl",
        Key::Upsample { .. } => "upsample.wgsl",
        Key::Resolve { .. } => "resolve.wgsl",
        Key::Ambient { .. } => "ambient.wgsl",
        Key::Composite { .. } => "composite.wgsl",
        Key::FetchRate { .. } => "fetch_rate.wgsl",
    }
}

/// A Halton sample set as WGSL literals: direction xyz, radius w.
fn sample_literals(set: &[halton::HemisphereSample]) -> Vec<String> {
    set.iter().map(|s| format!("vec4<f32>({:e}, {:e}, {:e}, {:e})", s.dir[0], s.dir[1], s.dir[2], s.radius)).collect()
}

/// Every variant the grid asks for.
pub fn specs(grid: &Grid) -> Vec<Spec> {
    keys(grid).into_iter().map(spec).collect()
}

/// The keys of every variant the grid asks for, pass by pass in frame order.
fn keys(grid: &Grid) -> Vec<Key> {
    let mut out = Vec::new();
    let reduced: Vec<u32> = grid.scales.iter().copied().filter(|&s| s > 1).collect();
    // The generic variant of a pass, next to the specialised ones, on request.
    let generic = |out: &mut Vec<Key>, key| {
        if grid.generic {
            out.push(key)
        }
    };
    if grid.gbuffer {
        out.extend([Key::ShadowVertex, Key::GbufferVertex, Key::GbufferFragment]);
    }
    out.extend(reduced.iter().map(|&scale| Key::Downsample { scale: Some(scale) }));
    if !reduced.is_empty() {
        generic(&mut out, Key::Downsample { scale: None });
    }
    if grid.adaptive {
        out.extend(grid.tile_sizes.iter().map(|&tile| Key::Importance { tile }));
        out.extend([Key::ClassifyLevels, Key::Classify, Key::ClassifyArgs]);
    }
    // The separable x and y passes are the filter; the 2D kernel on request.
    let mut axes = vec![Axis::X, Axis::Y];
    if grid.filter_2d {
        axes.push(Axis::Both);
    }
    for signal in signals(grid) {
        for &tile in &grid.tile_sizes {
            for &estimator in &grid.estimators {
                // Phase 0 is uniform sampling's set; temporal accumulation
                // adds the others, which the bitmask (no Halton set) lacks.
                let phases = if grid.temporal && estimator.uses_halton_set() { TEMPORAL_PHASES } else { 1 };
                for phase in 0..phases {
                    out.extend(grid.samples.iter().map(|&n| Key::Occlusion {
                        signal,
                        estimator,
                        samples: Some(n),
                        tile,
                        phase,
                    }));
                }
                generic(&mut out, Key::Occlusion { signal, estimator, samples: None, tile, phase: 0 });
            }
        }
        if grid.temporal {
            out.extend([false, true].map(|motion| Key::Temporal { signal, motion }));
        }
        for &axis in &axes {
            out.extend(grid.filter_kernels.iter().map(|&k| Key::Filter { signal, kernel: Some(k), axis }));
            generic(&mut out, Key::Filter { signal, kernel: None, axis });
        }
        if !reduced.is_empty() {
            // The fused resolve into the lighting, and the separate
            // upsampling (whose outputs are the separate signals).
            let mut upsamplings: Vec<Option<Upsampling>> = Vec::new();
            for &scale in &reduced {
                upsamplings.extend(grid.upsample_kernels.iter().map(|&kernel| Some(Upsampling { kernel, scale })));
            }
            if grid.generic {
                upsamplings.push(None);
            }
            for &upsampling in &upsamplings {
                // The resolve runs for the lighting alone, where SSDO's
                // signal is always summed (Config::ssdo_summed).
                if signal != Signal::Ssdo {
                    out.push(Key::Resolve { signal, upsampling });
                }
                if signal != Signal::SsdoSummed {
                    out.push(Key::Upsample { signal, upsampling });
                }
            }
        }
        // The in-app resolve of each specialised upsampling, and at full
        // resolution (the app's pass is its own code: no generic module).
        if grid.scales.contains(&1) {
            out.push(Key::Ambient { signal, upsampling: None });
        }
        for &scale in &reduced {
            out.extend(
                grid.upsample_kernels
                    .iter()
                    .map(|&kernel| Key::Ambient { signal, upsampling: Some(Upsampling { kernel, scale }) }),
            );
        }
    }
    // Composite for each signal layout, and without GI for comparison.
    out.push(Key::Composite { signal: None });
    out.extend(signals(grid).into_iter().map(|signal| Key::Composite { signal: Some(signal) }));
    if grid.fetch_rate {
        for scattered in [false, true] {
            out.extend([true, false].map(|fetch| Key::FetchRate { scattered, fetch }));
        }
    }
    out
}

/// The signal layouts of the grid's methods: SSAO's visibility; SSDO's
/// environment and bounce, separate (for apps that want them at full
/// resolution) and summed (for the lighting alone).
fn signals(grid: &Grid) -> Vec<Signal> {
    let mut out = Vec::new();
    for method in &grid.methods {
        match method.as_str() {
            "ssao" => out.push(Signal::Ssao),
            "ssdo" => out.extend([Signal::Ssdo, Signal::SsdoSummed]),
            _ => {}
        }
    }
    out
}
