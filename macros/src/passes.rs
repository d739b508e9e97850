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
    for layout in layouts(grid) {
        let (pass, template) = layout.occlusion_pass();
        for &tile in &grid.tile_sizes {
            for &n in &grid.samples {
                let mut s = spec(key::occlusion(layout.name, n, tile), pass, template);
                s.params.insert("SAMPLE_COUNT", format!("{n}u"));
                s.params.insert("TILE_SIZE", format!("{tile}u"));
                s.samples = sample_literals(n);
                s.flags.extend(layout.occlusion_flags);
                out.push(s);
            }
        }
        for &k in &grid.filter_kernels {
            // The separable x and y passes are the filter; the 2D kernel on request.
            let mut axes = vec![(0, key::filter_axis(layout.name, k, "x")), (1, key::filter_axis(layout.name, k, "y"))];
            if grid.filter_2d {
                axes.push((2, key::filter(layout.name, k)));
            }
            for (axis, name) in axes {
                let mut s = spec(name, "Filter", "bilateral.wgsl");
                s.params.insert("KERNEL", k.to_string());
                s.params.insert("AXIS", format!("{axis}u"));
                s.flags.extend(layout.stage_flags);
                out.push(s);
            }
        }
        for &scale in grid.scales.iter().filter(|&&s| s > 1) {
            for &k in &grid.upsample_kernels {
                // The separate upsampling (its outputs are the separate
                // signals), and the fused resolve into the lighting.
                let mut passes = vec![(key::resolve(layout.name, k, scale), "Resolve", "resolve.wgsl")];
                if !layout.ambient {
                    passes.push((key::upsample(layout.name, k, scale), "Upsample", "upsample.wgsl"));
                }
                for (k_, pass, template) in passes {
                    let mut s = spec(k_, pass, template);
                    s.params.insert("KERNEL", k.to_string());
                    s.params.insert("SCALE", format!("{scale}u"));
                    s.flags.extend(layout.stage_flags);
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
    // Composite for each signal layout, and without GI ("none") for comparison.
    let mut s = spec(key::composite("none"), "Composite", "composite.wgsl");
    s.flags.push("none");
    out.push(s);
    for layout in layouts(grid) {
        let mut s = spec(key::composite(layout.name), "Composite", "composite.wgsl");
        s.flags.extend(layout.stage_flags);
        out.push(s);
    }
    out
}

/// How a method's signal travels from the occlusion pass to the lighting.
struct Layout {
    /// The name in variant keys: `ssao`, `ssdo`, or [`key::SSDO_AMBIENT`].
    name: &'static str,
    /// Flags of the occlusion pass, and of the passes after it.
    occlusion_flags: &'static [&'static str],
    stage_flags: &'static [&'static str],
    /// SSDO's environment and bounce summed into one signal: only the
    /// lighting can be made from it, so it has no separate upsampling.
    ambient: bool,
}

impl Layout {
    fn occlusion_pass(&self) -> (&'static str, &'static str) {
        if self.name == "ssao" {
            ("Ssao", "ssao.wgsl")
        } else {
            ("Ssdo", "ssdo.wgsl")
        }
    }
}

/// The signal layouts of the grid's methods: SSAO's visibility; SSDO's
/// environment and bounce, separate (for apps that want them at full
/// resolution) and summed (for the lighting alone).
fn layouts(grid: &Grid) -> Vec<Layout> {
    let mut out = Vec::new();
    for method in &grid.methods {
        match method_flag(method) {
            "ssao" => {
                out.push(Layout { name: "ssao", occlusion_flags: &["ssao"], stage_flags: &["ssao"], ambient: false })
            }
            "ssdo" => {
                out.push(Layout { name: "ssdo", occlusion_flags: &["ssdo"], stage_flags: &["ssdo"], ambient: false });
                out.push(Layout {
                    name: key::SSDO_AMBIENT,
                    occlusion_flags: &["ssdo", "ambient"],
                    stage_flags: &["ambient"],
                    ambient: true,
                });
            }
            _ => {}
        }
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
    for layout in layouts(grid) {
        let (pass, template) = layout.occlusion_pass();
        for &tile in &grid.tile_sizes {
            let mut s = generic(key::occlusion_generic(layout.name, tile), pass, template, layout.occlusion_flags);
            s.params.insert("TILE_SIZE", format!("{tile}u"));
            out.push(s);
        }
        let mut axes = vec![(0, "x"), (1, "y")];
        if grid.filter_2d {
            axes.push((2, ""));
        }
        for (axis, name) in axes {
            let mut s = generic(key::filter_generic(layout.name, name), "Filter", "bilateral.wgsl", layout.stage_flags);
            s.params.insert("AXIS", format!("{axis}u"));
            out.push(s);
        }
        if grid.scales.iter().any(|&s| s > 1) {
            if !layout.ambient {
                out.push(generic(key::upsample_generic(layout.name), "Upsample", "upsample.wgsl", layout.stage_flags));
            }
            out.push(generic(key::resolve_generic(layout.name), "Resolve", "resolve.wgsl", layout.stage_flags));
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
