//! Bad input gets a typed error that names what is wrong and what to do:
//! malformed meshes, configurations the registry cannot run, missing inputs,
//! no adapter. Nothing panics and no output is left half-written.

mod common;

use ssgi::scenes::{load_obj, parse_obj, Scene};
use ssgi::{Config, Error, Method, Samples, DEFAULT_VARIANTS};
use std::path::Path;

fn parse(text: &str) -> Result<ssgi::scenes::Mesh, String> {
    parse_obj(text.as_bytes(), |_| None)
}

fn expect_error(text: &str, needle: &str) {
    match parse(text) {
        Err(e) => assert!(e.contains(needle), "error `{e}` should mention `{needle}`"),
        Ok(m) => panic!("{text:?} loaded ({} triangles), expected an error mentioning `{needle}`", m.triangle_count()),
    }
}

const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

#[test]
fn a_missing_file_names_the_path() {
    let err = load_obj(Path::new("/nonexistent/mesh.obj")).map(|_| ()).map_err(|e| e.to_string());
    assert!(matches!(&err, Err(e) if e.contains("/nonexistent/mesh.obj")), "{err:?}");
    let scene = Scene::load("/nonexistent/mesh.obj.gz").map(|_| ()).map_err(|e| e.to_string());
    assert!(matches!(&scene, Err(e) if e.contains("/nonexistent/mesh.obj.gz")), "{scene:?}");
}

#[test]
fn an_empty_file_has_no_triangles() {
    expect_error("", "no faces");
    expect_error("# only a comment\n", "no faces");
}

#[test]
fn malformed_lines_name_the_line() {
    expect_error("v 0 0 0\nv 1 zero 0\n", "line 2: `zero` is not a number");
    expect_error("v 0 0\n", "line 1: a vertex needs 3 coordinates");
    expect_error(&format!("{TRIANGLE}f 1 2\n"), "line 5: a face needs at least 3 vertices");
    expect_error(&format!("{TRIANGLE}frobnicate 1\n"), "line 5: unknown statement `frobnicate`");
    expect_error(&format!("{TRIANGLE}f 1 x 3\n"), "line 5: `x` is not a vertex index");
}

#[test]
fn non_finite_coordinates_name_the_line() {
    expect_error("v 0 nan 0\n", "line 1: coordinate `nan` is not finite");
    expect_error("v inf 0 0\n", "line 1: coordinate `inf` is not finite");
}

#[test]
fn out_of_range_indices_name_the_line() {
    expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "line 4: face refers to vertex 4, but 3 vertices are defined");
    expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 -2 -1\n", "line 4: face refers to vertex -4");
    expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "line 4: face refers to vertex 0");
}

#[test]
fn degenerate_and_duplicate_triangles_are_dropped_and_counted() {
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n\
                f 1 2 3\nf 1 3 2\nf 2 3 1\nf 1 2 4\nf 1 1 2\nv 0 2 0\nf 1 2 5\n";
    let mesh = parse(text).unwrap_or_else(|e| panic!("{e}"));
    // Kept: 1 2 3 and 1 2 5. Duplicates (either winding): 1 3 2, 2 3 1.
    // Degenerate: 1 2 4 (collinear, zero area), 1 1 2 (repeated vertex).
    assert_eq!(mesh.triangle_count(), 2);
    assert_eq!(mesh.report.duplicates_removed, 2);
    assert_eq!(mesh.report.degenerate_removed, 2);
    assert!(mesh.report.normals_computed);
    assert!(mesh.normals.iter().all(|n| n.iter().all(|c| c.is_finite())));
}

#[test]
fn every_face_degenerate_is_an_error() {
    expect_error("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "every face is degenerate");
}

#[test]
fn a_missing_material_file_is_a_warning_with_a_grey_albedo() {
    let dir = std::env::temp_dir().join(format!("ssgi-missing-mtl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    let path = dir.join("mesh.obj");
    std::fs::write(&path, format!("mtllib nowhere.mtl\nusemtl red\n{TRIANGLE}")).unwrap_or_else(|e| panic!("{e}"));
    let mesh = load_obj(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(mesh.triangle_count(), 1);
    assert!(mesh.report.warnings.iter().any(|w| w.contains("nowhere.mtl")), "{:?}", mesh.report.warnings);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_shipped_meshes_load_with_their_known_defects_repaired() {
    // The Buddha has 24 duplicate triangles; the dragon's were removed upstream.
    let buddha = Scene::load("buddha").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(buddha.mesh.report.faces_in_file, 100_000);
    assert_eq!(buddha.mesh.report.duplicates_removed, 24);
    let dragon =
        load_obj(&ssgi::scenes::assets_dir().join("dragon_vrip_res4.obj.gz")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(dragon.report.faces_in_file, 11_102);
    assert_eq!(dragon.report.duplicates_removed, 502);
    for mesh in [&buddha.mesh, &dragon] {
        assert!(mesh.report.normals_computed, "the scans have no normals");
        assert!(mesh.normals.iter().flatten().all(|c| c.is_finite()));
    }
    let cornell = Scene::load("cornell").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(cornell.mesh.triangle_count(), 30);
    assert!(cornell.mesh.albedo.iter().any(|a| a[0] > 0.6 && a[1] < 0.1), "the red wall keeps its material");
    assert_eq!(Scene::boxes().mesh.triangle_count(), 2294);
}

#[test]
fn an_unknown_scene_says_what_is_accepted() {
    let err = Scene::load("teapot").map(|_| ()).map_err(|e| e.to_string());
    assert_eq!(
        err,
        Err("unknown scene `teapot`: expected dragon, buddha, cornell, boxes, or a path to an .obj or .obj.gz file"
            .into())
    );
}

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

#[test]
fn size_zero_is_a_frame_size_error() {
    let gpu = common::gpu();
    for (w, h) in [(0, 10), (10, 0)] {
        let r = ssgi::Pipeline::new(&gpu.device, &gpu.queue, &DEFAULT_VARIANTS, Config::default(), w, h);
        match r {
            Err(Error::FrameSize { .. }) => {}
            Err(e) => panic!("{w}x{h}: {e}"),
            Ok(_) => panic!("{w}x{h} was accepted"),
        }
    }
}

#[test]
fn ssdo_without_direct_light_is_a_missing_input_error() {
    let gpu = common::gpu();
    let config = Config { outputs: ssgi::Outputs { lighting: false, ..ssgi::Outputs::ALL }, ..Config::default() };
    let pipeline =
        ssgi::Pipeline::new(&gpu.device, &gpu.queue, &DEFAULT_VARIANTS, config, 8, 8).unwrap_or_else(|e| panic!("{e}"));
    let tex = |format| {
        ssgi::gpu::texture_2d(&gpu.device, "input", (8, 8), format, wgpu::TextureUsages::TEXTURE_BINDING)
            .create_view(&Default::default())
    };
    let (depth, normals) = (tex(wgpu::TextureFormat::R32Float), tex(wgpu::TextureFormat::Rgba16Float));
    let camera = common::synthetic::standard_camera(8, 8);
    let inputs = ssgi::Inputs { depth: &depth, normals: &normals, albedo: None, direct_light: None, camera };
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    let err = pipeline.encode(&mut encoder, &inputs).map_err(|e| e.to_string());
    assert_eq!(err, Err("input `direct_light` is required by SSDO's bounce".into()));
}

#[test]
fn no_adapter_says_how_to_install_software_vulkan() {
    // A backend with no adapter on Linux: the CLI must fail with the hint, not panic.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ssgi"))
        .args(["render", "--scene", "cornell", "--size", "8x8", "--out"])
        .arg(std::env::temp_dir().join("ssgi-no-adapter"))
        .env("WGPU_BACKEND", "metal")
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "stderr: {stderr}");
    assert!(stderr.contains("no GPU adapter found") && stderr.contains("mesa-vulkan-drivers"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// Runs `ssgi render ARGS --out DIR`, under `ulimit -v KIB` if given, and
/// returns its stderr after checking that it failed (exit code 1) and left
/// nothing in DIR.
fn failed_render(name: &str, args: &[&str], address_space_kib: Option<u64>) -> String {
    let dir = std::env::temp_dir().join(format!("ssgi-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let ssgi = env!("CARGO_BIN_EXE_ssgi");
    let mut command = match address_space_kib {
        Some(kib) => {
            let mut sh = std::process::Command::new("sh");
            sh.arg("-c").arg(format!(r#"ulimit -v {kib} && exec "$0" "$@""#)).arg(ssgi);
            sh
        }
        None => std::process::Command::new(ssgi),
    };
    let out = command.arg("render").args(args).arg("--out").arg(&dir).output().unwrap_or_else(|e| panic!("{e}"));
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "stderr: {stderr}");
    let files: Vec<_> = std::fs::read_dir(&dir).map(|d| d.flatten().map(|e| e.path()).collect()).unwrap_or_default();
    assert!(files.is_empty(), "left behind: {files:?}");
    stderr
}

#[test]
fn a_failed_render_leaves_no_output_file() {
    let stderr = failed_render("failed-render", &["--scene", "/nonexistent.obj", "--size", "8x8"], None);
    assert!(stderr.contains("/nonexistent.obj"));
}

#[test]
fn a_lost_device_is_a_typed_error_not_a_panic() {
    let gpu = common::gpu();
    let g = common::synthetic::SyntheticGBuffer::new(16, 16, common::synthetic::standard_camera(16, 16));
    let config = Config { radius: 0.5, ..Config::default() };
    let _ = common::synthetic::run(&gpu, &DEFAULT_VARIANTS, config, &g);
    gpu.device.destroy();
    match gpu.finish() {
        Err(Error::DeviceLost(reason)) => assert!(reason.contains("Destroyed"), "{reason}"),
        other => panic!("expected DeviceLost, got {other:?}"),
    }
}

fn pipeline(gpu: &ssgi::Gpu, config: Config, (w, h): (u32, u32)) -> Result<ssgi::Pipeline, Error> {
    ssgi::Pipeline::new(&gpu.device, &gpu.queue, &DEFAULT_VARIANTS, config, w, h)
}

#[test]
fn a_frame_over_the_memory_budget_is_out_of_memory_before_allocating() {
    let gpu = common::gpu();
    for config in [Config::default(), Config { samples: Samples::Adaptive(Default::default()), ..Config::default() }] {
        let needed = pipeline(&gpu, config, (256, 192)).unwrap_or_else(|e| panic!("{e}")).allocated_bytes();
        // The estimate made before allocating is exact: the budget it names admits it, one byte less does not.
        assert!(pipeline(&gpu, Config { memory_budget: Some(needed), ..config }, (256, 192)).is_ok());
        match pipeline(&gpu, Config { memory_budget: Some(needed - 1), ..config }, (256, 192)) {
            Err(Error::OutOfMemory { needed: n, width: 256, height: 192, .. }) => assert_eq!(n, needed),
            other => panic!("expected OutOfMemory, got {:?}", other.map(|p| p.allocated_bytes())),
        }
    }
    // The largest frame the adapter allows, against a 1 GiB budget.
    let max = gpu.device.limits().max_texture_dimension_2d;
    let config = Config { scale: 1, memory_budget: Some(1 << 30), ..Config::default() };
    let message = match pipeline(&gpu, config, (max, max)) {
        Err(e @ Error::OutOfMemory { .. }) => e.to_string(),
        other => panic!("expected OutOfMemory, got {:?}", other.map(|p| p.allocated_bytes())),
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
    let mut p = pipeline(&gpu, Config { radius: 0.5, memory_budget: Some(64 << 20), ..Config::default() }, (64, 48))
        .unwrap_or_else(|e| panic!("{e}"));
    let bytes = p.allocated_bytes();
    assert!(matches!(p.resize(8192, 8192), Err(Error::OutOfMemory { .. })));
    assert_eq!((p.size(), p.allocated_bytes()), ((64, 48), bytes));
    // Still a working pipeline at its old size.
    let textures = g.upload(&gpu);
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
fn render_over_the_memory_budget_fails_cleanly() {
    let args = ["--scene", "boxes", "--size", "8192x8192", "--memory-budget-mib", "256"];
    let stderr = failed_render("oom-render", &args, None);
    assert!(stderr.contains("out of memory") && stderr.contains("8192x8192"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// A real refusal by the driver: under a 2 GB address-space limit lavapipe's
/// allocation fails, and the error scope around it turns that into the same
/// typed error (the host-memory check passes, since /proc/meminfo does not
/// see the limit).
#[test]
fn a_driver_that_refuses_the_allocation_is_out_of_memory() {
    let args = ["--scene", "boxes", "--size", "8192x8192", "--scale", "1"];
    let stderr = failed_render("oom-driver", &args, Some(2_000_000));
    assert!(
        stderr.contains("out of memory: the GI pipeline at 8192x8192") && stderr.contains("driver refused"),
        "{stderr}"
    );
}

#[test]
fn outputs_parse_from_the_cli_list_and_unknown_names_are_errors() {
    use ssgi::Outputs;
    assert_eq!("final".parse::<Outputs>(), Ok(Outputs::LIGHTING));
    assert_eq!("final,occlusion,bounce".parse::<Outputs>(), Ok(Outputs::ALL));
    assert_eq!("none".parse::<Outputs>(), Ok(Outputs::NONE));
    assert_eq!(Outputs::ALL.names(), ["final", "occlusion", "bounce"]);
    let err = "final,ambient".parse::<Outputs>().err().unwrap_or_default();
    assert!(err.contains("unknown output `ambient`") && err.contains("final, occlusion, bounce"), "{err}");
    // The command line reports it and writes nothing.
    let dir = std::env::temp_dir().join(format!("ssgi-bad-outputs-{}", std::process::id()));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ssgi"))
        .args(["render", "--scene", "cornell", "--size", "8x8", "--outputs", "final,ambient", "--out"])
        .arg(&dir)
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("unknown output `ambient`"), "{stderr}");
    assert!(!dir.exists(), "{} was created", dir.display());
}

#[test]
fn the_lighting_alone_still_needs_albedo_and_direct_light() {
    let gpu = common::gpu();
    let g = common::synthetic::SyntheticGBuffer::new(16, 16, common::synthetic::standard_camera(16, 16));
    let textures = g.upload(&gpu);
    let config = Config { outputs: ssgi::Outputs::LIGHTING, ..Config::default() };
    let pipeline = ssgi::Pipeline::new(&gpu.device, &gpu.queue, &ssgi::DEFAULT_VARIANTS, config, 16, 16)
        .unwrap_or_else(|e| panic!("{e}"));
    let mut inputs = textures.inputs(g.camera);
    inputs.albedo = None;
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    let err = pipeline.encode(&mut encoder, &inputs).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(err.contains("albedo") && err.contains("Config::outputs.lighting"), "{err}");
}
