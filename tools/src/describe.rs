//! A configuration written out as what reproduces it: the `ssgi render`
//! arguments, and the smallest `variants!` grid that generates it.

use ssgi::{Config, Method, Samples, Shader};

/// `ssgi render …` for `config` on `scene` at `width` × `height`
/// (`--radius` only when it is not the scene's own, `scene_radius`).
pub fn render_args(scene: &str, config: &Config, (width, height): (u32, u32), scene_radius: f32) -> String {
    let mut args = vec![
        "ssgi render".to_string(),
        format!("--scene {scene}"),
        format!("--method {}", config.method.name()),
        format!("--size {width}x{height}"),
    ];
    match config.samples {
        Samples::Uniform(n) => args.push(format!("--samples {n}")),
        Samples::Adaptive(a) => {
            let counts: Vec<String> = a.counts.counts().iter().map(u32::to_string).collect();
            args.push(format!("--samples adaptive --budget {} --counts {}", a.budget, counts.join(",")));
        }
    }
    args.push(format!("--scale {}", config.scale));
    args.push(format!("--filter {}", config.filter_kernel));
    if config.filter_2d {
        args.push("--filter-2d".into());
    }
    args.push(format!("--upsample {}", config.upsample_kernel));
    if config.tile_size != Config::default().tile_size {
        args.push(format!("--tile-size {}", config.tile_size));
    }
    if scene_radius != config.radius {
        args.push(format!("--radius {}", config.radius));
    }
    let default = Config::default();
    if config.estimator != default.estimator {
        args.push(format!("--estimator {}", config.estimator.name()));
    }
    if config.thickness != default.thickness {
        args.push(format!("--thickness {}", config.thickness));
    }
    if config.estimator == ssgi::Estimator::March && config.march_steps != default.march_steps {
        args.push(format!("--march-steps {}", config.march_steps));
    }
    if config.estimator == ssgi::Estimator::Bitmask && config.bitmask_steps != default.bitmask_steps {
        args.push(format!("--bitmask-steps {}", config.bitmask_steps));
    }
    if config.back_faces {
        args.push("--back-faces".into());
    }
    if config.bias != default.bias {
        args.push(format!("--bias {}", config.bias));
    }
    if config.shader == Shader::Generic {
        args.push("--shader generic".into());
    }
    if config.outputs != ssgi::Outputs::ALL {
        let names = config.outputs.names();
        args.push(format!("--outputs {}", if names.is_empty() { "none".to_string() } else { names.join(",") }));
    }
    if let Some(t) = config.temporal {
        args.push(format!("--temporal on --max-history {}", t.max_history));
        if t.view_angle != ssgi::Temporal::default().view_angle {
            args.push(format!("--view-angle {}", t.view_angle));
        }
    }
    args.join(" ")
}

/// The `ssgi::variants!` grid that generates exactly what `config` runs
/// (for method none, the grid of the composite alone does not exist:
/// a grid needs a method, so SSAO's is given).
pub fn grid(config: &Config) -> String {
    let method = match config.method {
        Method::None => Method::Ssao,
        m => m,
    };
    let samples: Vec<String> = config.samples.counts().iter().map(u32::to_string).collect();
    let mut lines = vec![format!("method: [{}]", method.name())];
    if config.estimator != ssgi::Estimator::default() {
        lines.push(format!("estimator: [{}]", config.estimator.name()));
    }
    if config.estimator == ssgi::Estimator::March && config.march_steps != Config::default().march_steps {
        lines.push(format!("march_steps: [{}]", config.march_steps));
    }
    if config.estimator == ssgi::Estimator::Bitmask && config.bitmask_steps != Config::default().bitmask_steps {
        lines.push(format!("bitmask_steps: [{}]", config.bitmask_steps));
    }
    lines.push(format!("samples: [{}]", samples.join(", ")));
    if config.filter_kernel > 1 {
        lines.push(format!("filter_kernel: [{}]", config.filter_kernel));
        if config.filter_2d {
            lines.push("filter_2d: true".into());
        }
    }
    if config.scale > 1 {
        lines.push(format!("upsample_kernel: [{}]", config.upsample_kernel));
        lines.push(format!("scale: [{}]", config.scale));
    }
    if config.tile_size != Config::default().tile_size {
        lines.push(format!("tile_size: [{}]", config.tile_size));
    }
    if matches!(config.samples, Samples::Adaptive(_)) {
        lines.push("adaptive: true".into());
    }
    if config.shader == Shader::Generic {
        lines.push("generic: true".into());
    }
    if config.temporal.is_some() {
        lines.push("temporal: true".into());
    }
    if config.outputs.bent_normals {
        lines.push("bent_normals: true".into());
    }
    if config.back_faces {
        lines.push("back_faces: true".into());
    }
    let body: String = lines.iter().map(|l| format!("    {l},\n")).collect();
    format!("ssgi::variants! {{\n{body}}}")
}
