//! Which variants a grid makes: each pass is specialised only on the
//! parameters it depends on, so the count is a sum over passes, not a
//! Cartesian product of the grid.

use crate::grid::Grid;
use crate::halton;
use crate::variant_key as key;
use std::collections::BTreeMap;

pub struct Spec {
    pub key: String,
    /// `ssgi::registry::PassKind` variant name.
    pub pass: &'static str,
    pub template: &'static str,
    pub entry_point: &'static str,
    pub stage: naga::ShaderStage,
    pub flags: Vec<&'static str>,
    pub params: BTreeMap<&'static str, String>,
    /// Sample literals for `//#unroll`.
    pub samples: Vec<String>,
}

fn spec(key: String, pass: &'static str, template: &'static str) -> Spec {
    Spec {
        key,
        pass,
        template,
        entry_point: "main",
        stage: naga::ShaderStage::Compute,
        flags: Vec::new(),
        params: BTreeMap::from([("TILE_SIZE", format!("{}u", key::TILE_SIZE))]),
        samples: Vec::new(),
    }
}

/// The Halton sample set of `count` as WGSL literals: direction xyz, radius w.
fn sample_literals(count: u32) -> Vec<String> {
    halton::hemisphere_samples(count)
        .iter()
        .map(|s| format!("vec4<f32>({:e}, {:e}, {:e}, {:e})", s.dir[0], s.dir[1], s.dir[2], s.radius))
        .collect()
}

pub fn specs(grid: &Grid) -> Vec<Spec> {
    let mut out = Vec::new();
    if grid.gbuffer {
        for (k, pass, entry, stage) in [
            (key::SHADOW_VERTEX, "Shadow", "vs_shadow", naga::ShaderStage::Vertex),
            (key::GBUFFER_VERTEX, "Gbuffer", "vs_main", naga::ShaderStage::Vertex),
            (key::GBUFFER_FRAGMENT, "Gbuffer", "fs_main", naga::ShaderStage::Fragment),
        ] {
            let mut s = spec(k.to_string(), pass, "gbuffer.wgsl");
            s.params.clear();
            s.entry_point = entry;
            s.stage = stage;
            out.push(s);
        }
    }
    for &scale in grid.scales.iter().filter(|&&s| s > 1) {
        let mut s = spec(key::downsample(scale), "Downsample", "downsample.wgsl");
        s.params.insert("SCALE", format!("{scale}u"));
        out.push(s);
    }
    if grid.adaptive {
        for &tile in &grid.tile_sizes {
            let mut s = spec(key::importance(tile), "Importance", "importance.wgsl");
            s.params.insert("TILE_SIZE", format!("{tile}u"));
            out.push(s);
        }
        for (k, entry) in
            [(key::CLASSIFY_LEVELS, "build_levels"), (key::CLASSIFY, "main"), (key::CLASSIFY_ARGS, "write_args")]
        {
            let mut s = spec(k.to_string(), "Classify", "classify.wgsl");
            s.params.clear();
            s.entry_point = entry;
            out.push(s);
        }
    }
    for method in &grid.methods {
        let flag = method_flag(method);
        let (pass, template) = if flag == "ssao" { ("Ssao", "ssao.wgsl") } else { ("Ssdo", "ssdo.wgsl") };
        for &tile in &grid.tile_sizes {
            for &n in &grid.samples {
                let mut s = spec(key::occlusion(method, n, tile), pass, template);
                s.params.insert("SAMPLE_COUNT", format!("{n}u"));
                s.params.insert("TILE_SIZE", format!("{tile}u"));
                s.samples = sample_literals(n);
                out.push(s);
            }
        }
        for &k in &grid.filter_kernels {
            // The separable x and y passes are the filter; the 2D kernel on request.
            let mut axes = vec![(0, key::filter_axis(method, k, "x")), (1, key::filter_axis(method, k, "y"))];
            if grid.filter_2d {
                axes.push((2, key::filter(method, k)));
            }
            let axes = &axes;
            for (axis, name) in axes {
                let mut s = spec(name.clone(), "Filter", "bilateral.wgsl");
                s.params.insert("KERNEL", k.to_string());
                s.params.insert("AXIS", format!("{axis}u"));
                s.flags.push(flag);
                out.push(s);
            }
        }
        for &scale in grid.scales.iter().filter(|&&s| s > 1) {
            for &k in &grid.upsample_kernels {
                // The separate upsampling, and the fused resolve into the lighting.
                for (k_, pass, template) in [
                    (key::upsample(method, k, scale), "Upsample", "upsample.wgsl"),
                    (key::resolve(method, k, scale), "Resolve", "resolve.wgsl"),
                ] {
                    let mut s = spec(k_, pass, template);
                    s.params.insert("KERNEL", k.to_string());
                    s.params.insert("SCALE", format!("{scale}u"));
                    s.flags.push(flag);
                    out.push(s);
                }
            }
        }
    }
    if grid.generic {
        out.extend(generic_specs(grid));
    }
    if grid.fetch_rate {
        for scattered in [false, true] {
            for fetch in [true, false] {
                let mut s = spec(key::fetch_rate(scattered, fetch), "FetchRate", "fetch_rate.wgsl");
                s.params.insert("FETCHES", format!("{}u", key::FETCH_RATE_FETCHES));
                s.params.insert("SCATTERED", scattered.to_string());
                s.params.insert("FETCH", fetch.to_string());
                out.push(s);
            }
        }
    }
    // Composite for each method, and without GI ("none") for comparison.
    for flag in std::iter::once("none").chain(grid.methods.iter().map(|m| method_flag(m))) {
        let mut s = spec(key::composite(flag), "Composite", "composite.wgsl");
        s.flags.push(flag);
        out.push(s);
    }
    out
}

/// One variant per pass for every sample count, kernel and scale, which it
/// reads from the `generic` uniform (only the tile size, which is the
/// workgroup size, and the filter axis stay constants).
fn generic_specs(grid: &Grid) -> Vec<Spec> {
    let mut out = Vec::new();
    let generic = |key: String, pass, template, flags: &[&'static str]| {
        let mut s = spec(key, pass, template);
        s.flags.push("generic");
        s.flags.extend(flags);
        s
    };
    if grid.scales.iter().any(|&s| s > 1) {
        out.push(generic(key::DOWNSAMPLE_GENERIC.to_string(), "Downsample", "downsample.wgsl", &[]));
    }
    for method in &grid.methods {
        let flag = method_flag(method);
        let (pass, template) = if flag == "ssao" { ("Ssao", "ssao.wgsl") } else { ("Ssdo", "ssdo.wgsl") };
        for &tile in &grid.tile_sizes {
            let mut s = generic(key::occlusion_generic(method, tile), pass, template, &[]);
            s.params.insert("TILE_SIZE", format!("{tile}u"));
            out.push(s);
        }
        let mut axes = vec![(0, "x"), (1, "y")];
        if grid.filter_2d {
            axes.push((2, ""));
        }
        for (axis, name) in axes {
            let mut s = generic(key::filter_generic(method, name), "Filter", "bilateral.wgsl", &[flag]);
            s.params.insert("AXIS", format!("{axis}u"));
            out.push(s);
        }
        if grid.scales.iter().any(|&s| s > 1) {
            out.push(generic(key::upsample_generic(method), "Upsample", "upsample.wgsl", &[flag]));
            out.push(generic(key::resolve_generic(method), "Resolve", "resolve.wgsl", &[flag]));
        }
    }
    out
}

fn method_flag(method: &str) -> &'static str {
    match method {
        "ssao" => "ssao",
        "ssdo" => "ssdo",
        _ => "none",
    }
}
