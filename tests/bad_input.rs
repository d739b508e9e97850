//! Bad input to the library gets a typed error that names what is wrong and
//! what to do: configurations the registry cannot run, missing inputs, frames
//! over the memory budget, a lost device. Nothing panics. (Malformed meshes
//! and the command line's errors: tools/tests/bad_input.rs.)

use crate::common;

use ssgi::{Config, Error, Method, Samples};
use ssgi_tools::DEFAULT_VARIANTS;

#[test]
fn configuration_errors_name_the_field_and_the_range() {
    let bad = |c: Config| c.validate(&DEFAULT_VARIANTS).map_err(|e| e.to_string()).err().unwrap_or_default();
    let ok = Config::default();
    assert!(ok.validate(&DEFAULT_VARIANTS).is_ok());
    assert_eq!(
        bad(Config { samples: Samples::Uniform(15), ..ok }),
        "invalid configuration: `samples` = 15; expected 10, 20, 30, 40 or 50"
    );
    assert!(bad(Config { filter_kernel: 4, ..ok }).contains("`filter_kernel` = 4; expected 1 (off) or an odd kernel"));
    assert!(bad(Config { upsample_kernel: 4, ..ok }).contains("`upsample_kernel` = 4"));
    assert!(bad(Config { scale: 3, ..ok }).contains("`scale` = 3; expected 1, 2 or 4"));
    assert!(bad(Config { radius: 0.0, ..ok }).contains("`radius` = 0"));
    assert!(bad(Config { radius: -1.0, ..ok }).contains("`radius` = -1"));
    assert!(bad(Config { radius: f32::NAN, ..ok }).contains("`radius` = NaN"));
    assert!(bad(Config { bias: 1.0, ..ok }).contains("`bias`"));
    assert!(bad(Config { depth_sigma: 0.0, ..ok }).contains("`depth_sigma`"));
    for view_angle in [0.0, -1.0, f32::NAN] {
        let temporal = Some(ssgi::Temporal { view_angle, ..Default::default() });
        let message = bad(Config { temporal, ..ok });
        assert!(message.contains("`temporal.view_angle`") && message.contains("degrees > 0"), "{message}");
    }
    for gradient in [-1.0, 65.0, f32::NAN] {
        let temporal = Some(ssgi::Temporal { gradient, ..Default::default() });
        let message = bad(Config { temporal, ..ok });
        assert!(message.contains("`temporal.gradient`") && message.contains("a gain in [0, 64]"), "{message}");
    }
}

#[test]
fn a_value_the_registry_did_not_generate_lists_what_it_has() {
    static SMALL: ssgi::Registry = ssgi::variants! { method: [ssao], samples: [10, 30], filter_kernel: [7] };
    let ok = Config { method: Method::Ssao, scale: 1, ..Config::default() };
    let msg = |c: Config| c.validate(&SMALL).map_err(|e| e.to_string()).err().unwrap_or_default();
    assert!(msg(Config { samples: Samples::Uniform(20), ..ok }).contains("(it has [10, 30])"));
    assert!(msg(Config { filter_kernel: 5, ..ok }).contains("(it has [7] and 1 (off))"));
    assert!(msg(Config { scale: 2, ..ok }).contains("`scale` = 2 was not generated"));
    assert!(msg(Config { method: Method::Ssdo, ..ok }).contains("`method` = ssdo was not generated"));
}

/// A grid miss is found from the passes' declarations (the plan's first
/// variant the registry lacks, and the grid key that would make it), not
/// from checks of each field: so every field a plan asks of a grid is named,
/// the ones above and these, each with the value to add and what the grid has.
#[test]
fn each_field_the_grid_lacks_is_named_with_what_to_add() {
    static SMALL: ssgi::Registry = ssgi::variants! {
        method: [ssao], samples: [10, 20, 30, 40, 50], filter_kernel: [3], scale: [1, 2], upsample_kernel: [3]
    };
    let ok = Config { method: Method::Ssao, scale: 2, filter_kernel: 3, ..Config::default() };
    assert_eq!(ok.validate(&SMALL).map_err(|e| e.to_string()), Ok(()));
    let bent = ssgi::Outputs { bent_normals: true, ..ssgi::Outputs::OCCLUSION };
    let adaptive = Samples::Adaptive(Default::default());
    let cases = [
        (Config { tile_size: 16, ..ok }, "tile_size", "16", "[8]"),
        (Config { upsample_kernel: 5, ..ok }, "upsample_kernel", "5", "[3]"),
        (Config { scale: 4, ..ok }, "scale", "4", "[1, 2]"),
        (Config { filter_2d: true, ..ok }, "filter_2d", "true", "no 2D filter (`filter_2d: true`)"),
        (Config { temporal: Some(Default::default()), ..ok }, "temporal", "on", "no temporal accumulation"),
        (Config { outputs: bent, ..ok }, "outputs.bent_normals", "on", "no bent-normal variants"),
        (Config { samples: adaptive, ..ok }, "samples", "adaptive", "no adaptive passes (`adaptive: true`)"),
        (Config { shader: ssgi::Shader::Generic, ..ok }, "shader", "generic", "no generic variants"),
    ];
    for (config, name, value, has) in cases {
        let err = config.validate(&SMALL);
        let Err(Error::NotInGrid { field, value: v, generated }) = &err else { panic!("{name}: {err:?}") };
        assert_eq!((*field, v.as_str()), (name, value), "{err:?}");
        assert!(generated.contains(has), "{name}: {generated}");
    }
    // A variant two keys short: one of them is named, with what to add.
    let err = Config { tile_size: 16, estimator: ssgi::Estimator::Point, ..ok }.validate(&SMALL);
    assert!(matches!(&err, Err(Error::NotInGrid { field: "estimator" | "tile_size", .. })), "{err:?}");
}

#[test]
fn size_zero_is_a_frame_size_error() {
    let gpu = common::gpu();
    let mut p = pipeline(gpu, Config::default(), (8, 8)).unwrap_or_else(|e| panic!("{e}"));
    for (w, h) in [(0, 10), (10, 0)] {
        match p.resize(w, h) {
            Err(Error::FrameSize { .. }) => {}
            Err(e) => panic!("{w}x{h}: {e}"),
            Ok(()) => panic!("{w}x{h} was accepted"),
        }
    }
}

#[test]
fn ssdo_without_direct_light_is_a_missing_input_error_at_new() {
    let gpu = common::gpu();
    let config = Config { outputs: ssgi::Outputs { lighting: false, ..ssgi::Outputs::ALL }, ..Config::default() };
    let tex = |format| {
        ssgi::gpu::texture_2d(&gpu.device, "input", (8, 8), format, wgpu::TextureUsages::TEXTURE_BINDING)
            .create_view(&Default::default())
    };
    let (depth, normals) = (tex(wgpu::TextureFormat::R32Float), tex(wgpu::TextureFormat::Rgba16Float));
    let camera = common::synthetic::standard_camera(8, 8);
    let inputs = ssgi::Inputs {
        depth: &depth,
        normals: &normals,
        albedo: None,
        direct_light: None,
        motion: None,
        back_depth: None,
        camera,
        frame: 0,
    };
    let err = ssgi::Pipeline::new(&gpu.device, &gpu.queue, &DEFAULT_VARIANTS, config, &inputs).map(|_| ());
    assert_eq!(err.map_err(|e| e.to_string()), Err("input `direct_light` is required by SSDO's bounce".into()));
    // SSAO's occlusion alone reads neither.
    let ssao = Config { method: Method::Ssao, ..config };
    assert!(ssgi::Pipeline::new(&gpu.device, &gpu.queue, &DEFAULT_VARIANTS, ssao, &inputs).is_ok());
}

#[test]
fn a_lost_device_is_a_typed_error_not_a_panic() {
    let gpu = common::own_gpu();
    let g = common::synthetic::SyntheticGBuffer::new(16, 16, common::synthetic::standard_camera(16, 16));
    let config = Config { radius: 0.5, ..Config::default() };
    let _ = common::synthetic::run(&gpu, &DEFAULT_VARIANTS, config, &g);
    gpu.device.destroy();
    match gpu.finish() {
        Err(Error::DeviceLost(reason)) => assert!(reason.contains("Destroyed"), "{reason}"),
        other => panic!("expected DeviceLost, got {other:?}"),
    }
}

fn pipeline(gpu: &common::TestGpu, config: Config, size: (u32, u32)) -> Result<ssgi::Pipeline, Error> {
    common::pipeline(gpu, &DEFAULT_VARIANTS, config, size)
}

#[test]
fn a_frame_over_the_memory_budget_is_out_of_memory_before_allocating() {
    let gpu = common::gpu();
    for config in [Config::default(), Config { samples: Samples::Adaptive(Default::default()), ..Config::default() }] {
        let needed = pipeline(gpu, config, (256, 192)).unwrap_or_else(|e| panic!("{e}")).allocated_bytes();
        // The estimate made before allocating is exact: the budget it names admits it, one byte less does not.
        assert!(pipeline(gpu, Config { memory_budget: Some(needed), ..config }, (256, 192)).is_ok());
        match pipeline(gpu, Config { memory_budget: Some(needed - 1), ..config }, (256, 192)) {
            Err(Error::OutOfMemory { needed: n, width: 256, height: 192, .. }) => assert_eq!(n, needed),
            other => panic!("expected OutOfMemory, got {:?}", other.map(|p| p.allocated_bytes())),
        }
    }
    // The largest frame the adapter allows, against a 1 GiB budget: the
    // check Pipeline::new runs on its plan before allocating (an app cannot
    // even make a G-buffer that size here, so the plan is checked directly).
    let max = gpu.device.limits().max_texture_dimension_2d;
    let config = Config { scale: 1, memory_budget: Some(1 << 30), ..Config::default() };
    let needed = common::plan(&DEFAULT_VARIANTS, &config).bytes(max, max, &gpu.device.limits());
    let message = match ssgi::memory::check(&gpu.device, "the GI pipeline", (max, max), needed, config.memory_budget, 0)
    {
        Err(e @ Error::OutOfMemory { .. }) => e.to_string(),
        other => panic!("expected OutOfMemory, got {other:?}"),
    };
    let size = format!("{max}x{max}");
    for needle in [size.as_str(), "MiB", "Config::memory_budget", "smaller frame"] {
        assert!(message.contains(needle), "`{message}` should mention `{needle}`");
    }
    gpu.finish().unwrap_or_else(|e| panic!("no wgpu error: {e}"));
}

#[test]
fn a_resize_over_the_memory_budget_keeps_the_previous_frame() {
    let gpu = common::gpu();
    let g = common::synthetic::SyntheticGBuffer::new(64, 48, common::synthetic::standard_camera(64, 48));
    let mut p = pipeline(gpu, Config { radius: 0.5, memory_budget: Some(64 << 20), ..Config::default() }, (64, 48))
        .unwrap_or_else(|e| panic!("{e}"));
    let bytes = p.allocated_bytes();
    assert!(matches!(p.resize(8192, 8192), Err(Error::OutOfMemory { .. })));
    assert_eq!((p.size(), p.allocated_bytes()), ((64, 48), bytes));
    // Still a working pipeline at its old size.
    let textures = g.upload(gpu);
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    p.encode(&mut encoder, &textures.inputs(g.camera)).unwrap_or_else(|e| panic!("{e}"));
    gpu.queue.submit([encoder.finish()]);
    let occlusion = p.occlusion().map(|t| gpu.read_texture(t));
    let values = occlusion.unwrap_or_else(|| panic!("SSDO has an occlusion output")).unwrap_or_else(|e| panic!("{e}"));
    assert!(values.iter().all(|v| v.is_finite()));
}

#[test]
fn the_host_memory_limit_of_cpu_adapters_is_read_from_meminfo() {
    let meminfo = "MemTotal:       24573820 kB\nMemFree:        21000000 kB\nMemAvailable:   23456789 kB\n";
    assert_eq!(ssgi::memory::parse_mem_available(meminfo), Some(23456789 * 1024));
    assert_eq!(ssgi::memory::parse_mem_available("MemTotal: 1 kB\n"), None);
    // CI runs on Linux, where the limit must be known.
    assert!(ssgi::memory::host_available().is_some_and(|b| b > 0));
}

#[test]
fn outputs_parse_from_the_cli_list_and_unknown_names_are_errors() {
    use ssgi::Outputs;
    assert_eq!("final".parse::<Outputs>(), Ok(Outputs::LIGHTING));
    assert_eq!("final,occlusion,bounce".parse::<Outputs>(), Ok(Outputs::ALL));
    assert_eq!("none".parse::<Outputs>(), Ok(Outputs::NONE));
    assert_eq!("ambient".parse::<Outputs>(), Ok(Outputs::AMBIENT));
    assert_eq!(Outputs::ALL.names(), ["final", "occlusion", "bounce"]);
    let err = "final,halo".parse::<Outputs>().err().unwrap_or_default();
    assert!(err.contains("unknown output `halo`") && err.contains("final, occlusion, bounce, ambient"), "{err}");
}

#[test]
fn the_lighting_alone_still_needs_albedo_and_direct_light() {
    let gpu = common::gpu();
    let g = common::synthetic::SyntheticGBuffer::new(16, 16, common::synthetic::standard_camera(16, 16));
    let textures = g.upload(gpu);
    let config = Config { outputs: ssgi::Outputs::LIGHTING, ..Config::default() };
    let mut inputs = textures.inputs(g.camera);
    inputs.albedo = None;
    // At Pipeline::new, and again at encode for a frame's inputs.
    let new = ssgi::Pipeline::new(&gpu.device, &gpu.queue, &DEFAULT_VARIANTS, config, &inputs);
    let err = new.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(err.contains("albedo") && err.contains("Config::outputs.lighting"), "{err}");
    let pipeline = ssgi::Pipeline::new(&gpu.device, &gpu.queue, &DEFAULT_VARIANTS, config, &textures.inputs(g.camera))
        .unwrap_or_else(|e| panic!("{e}"));
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    let err = pipeline.encode(&mut encoder, &inputs).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(err.contains("albedo") && err.contains("Config::outputs.lighting"), "{err}");
}
