//! The in-app resolve (`Outputs::ambient`): the app's own lighting pass
//! (tools/src/lighting) with ssgi's module gives the final image that ssgi's
//! standalone resolve gives (`Outputs::LIGHTING`), on every scene, method
//! and resolution, within the tolerance on 8-bit display values;
//! and the module the app includes is what its documentation says.

use crate::common;

use ssgi::registry::{PassKind, Stage};
use ssgi::{Config, Method, Outputs};
use ssgi_tools::frame::SceneFrame;
use ssgi_tools::output::{tonemap, PREVIEW_EXPOSURE};
use ssgi_tools::scenes::NAMES;
use ssgi_tools::DEFAULT_VARIANTS;

/// 8-bit display values of a lighting read-back, as final.png holds them.
fn display(data: &[f32]) -> Vec<f32> {
    data.chunks_exact(4)
        .flat_map(|p| p[..3].iter().map(|&v| (tonemap(v, PREVIEW_EXPOSURE).clamp(0.0, 1.0) * 255.0 + 0.5).floor()))
        .collect()
}

/// (mean, 99th percentile) of the absolute differences, in 8-bit steps.
fn difference(a: &[f32], b: &[f32]) -> (f64, f32) {
    let mut d: Vec<f32> = a.iter().zip(b).map(|(x, y)| (x - y).abs()).collect();
    let mean = d.iter().map(|&v| f64::from(v)).sum::<f64>() / d.len() as f64;
    d.sort_by(f32::total_cmp);
    (mean, d[(d.len() - 1) * 99 / 100])
}

#[test]
fn the_apps_lighting_pass_with_the_module_gives_the_standalone_resolves_final_image() {
    let gpu = common::gpu();
    let (w, h) = (128, 96);
    // Every scene and method at the 3×3 kernel from half resolution; full
    // resolution, and a quarter with the 5×5 kernel, on two scenes.
    let mut cases: Vec<(&str, Method, u32, u32)> = Vec::new();
    for name in NAMES {
        for method in [Method::Ssao, Method::Ssdo] {
            cases.push((name, method, 2, 3));
        }
    }
    cases.extend([("cornell", Method::Ssdo, 1, 3), ("dragon", Method::Ssao, 1, 3), ("boxes", Method::Ssdo, 4, 5)]);
    for (name, method, scale, upsample_kernel) in cases {
        let scene = common::scene(name);
        let config = Config { method, scale, upsample_kernel, ..Config::default() };
        let lit = |outputs| {
            let config = Config { outputs, ..config };
            let frame = SceneFrame::sharing(gpu, scene.clone(), config, (w, h), &gpu.compiled)
                .unwrap_or_else(|e| panic!("{name} {method:?} x{scale}: {e}"));
            frame.render(gpu).unwrap_or_else(|e| panic!("{e}"));
            let texture = frame.pipeline.lighting().or(frame.app_lighting());
            let texture = texture.unwrap_or_else(|| panic!("{name}: no lighting with {outputs:?}"));
            (gpu.read_texture(texture).unwrap_or_else(|e| panic!("{e}")), frame.pipeline.pass_names())
        };
        let (standalone, passes) = lit(Outputs::LIGHTING);
        let (in_app, app_passes) = lit(Outputs::AMBIENT);
        // No full-resolution pass of ssgi's: the last is at the compute resolution.
        assert!(passes.contains(&"resolve") || passes.contains(&"composite"), "{passes:?}");
        assert!(!app_passes.iter().any(|p| ["resolve", "composite", "upsample"].contains(p)), "{app_passes:?}");
        let (mean, p99) = difference(&display(&standalone), &display(&in_app));
        assert!(
            mean <= 255.0 / 1000.0 && p99 <= 4.0,
            "{name} {method:?} x{scale} k{upsample_kernel}: mean {mean} p99 {p99}"
        );
    }
}

#[test]
fn every_module_exports_its_functions_with_its_bindings_in_the_apps_group() {
    let modules: Vec<_> = DEFAULT_VARIANTS.variants.iter().filter(|v| v.key.pass() == PassKind::Ambient).collect();
    // Three signal layouts × (full resolution + 3 kernels × 2 scales).
    assert_eq!(modules.len(), 3 * 7);
    for v in modules {
        assert_eq!((v.stage, v.entry_point), (Stage::Module, ""), "{}", v.name);
        for f in [
            "ssgi_signal(",
            "ssgi_irradiance(",
            "ssgi_ambient(",
            "ssgi_unoccluded_ambient(",
            "ssgi_is_sky(",
            "ssgi_sky(",
        ] {
            assert!(v.wgsl.contains(&format!("fn {f}")), "{}: no fn {f}", v.name);
        }
        let (module, _) = ssgi_tools::emit::module(v).unwrap_or_else(|e| panic!("{e}"));
        assert!(module.entry_points.is_empty(), "{}: the validation entry point is left", v.name);
        // Every module-scope name is the module's own, so none clashes with the app's.
        let names = module
            .functions
            .iter()
            .map(|(_, f)| f.name.clone())
            .chain(module.global_variables.iter().map(|(_, g)| g.name.clone()))
            .chain(module.constants.iter().map(|(_, c)| c.name.clone()))
            .chain(module.types.iter().map(|(_, t)| t.name.clone()));
        for name in names.flatten() {
            assert!(name.starts_with("ssgi_") || name.starts_with("Ssgi"), "{}: `{name}` is unprefixed", v.name);
        }
        // The bindings move to the app's group, and only they.
        let bindings = v.wgsl.matches("@group(0)").count();
        assert_eq!(bindings, v.bindings.len(), "{}", v.name);
        let moved = ssgi::AmbientModule::source_at(v, 3);
        assert_eq!((moved.matches("@group(3)").count(), moved.matches("@group(0)").count()), (bindings, 0));
    }
}

#[test]
fn the_in_app_resolve_plans_no_full_resolution_pass_and_the_layout_its_outputs_need() {
    let plan = |method, outputs| common::plan(&DEFAULT_VARIANTS, &Config { method, outputs, ..Config::default() });
    let ssdo = plan(Method::Ssdo, Outputs::AMBIENT);
    assert_eq!(
        ssdo.to_string(),
        "downsample: downsample_x2, ssdo: ssdo_ambient_s10, filter_x: filter_ssdo_ambient_k7_x_guides, \
         filter_y: filter_ssdo_ambient_k7_y_guides"
    );
    assert_eq!(ssdo.ambient().map(|v| v.name), Some("ambient_ssdo_ambient_k3_x2"), "the summed signal");
    let with_occlusion = plan(Method::Ssdo, Outputs { occlusion: true, ..Outputs::AMBIENT });
    assert_eq!(with_occlusion.ambient().map(|v| v.name), Some("ambient_ssdo_k3_x2"), "the separate signals");
    let full = common::plan(&DEFAULT_VARIANTS, &Config { scale: 1, outputs: Outputs::AMBIENT, ..Config::default() });
    assert_eq!(full.ambient().map(|v| v.name), Some("ambient_ssdo_ambient_full"));
    assert!(plan(Method::Ssao, Outputs::LIGHTING).ambient().is_none());

    let none = ssgi::passes::Plan::new(
        &DEFAULT_VARIANTS,
        &Config { method: Method::None, outputs: Outputs::AMBIENT, ..Config::default() },
    );
    let message = none.map(|_| ()).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(message.contains("outputs.ambient") && message.contains("method"), "{message}");
}

#[test]
fn the_apps_pass_without_gi_gives_ssgis_image_without_gi() {
    // The bench's baseline (the module's unoccluded ambient, the same sky)
    // is the app's pass without GI: the image of method none's composite.
    use ssgi_tools::lighting::{self, Ambient, AppLighting};
    let gpu = common::gpu();
    let (w, h) = (128, 96);
    let scene = common::scene("dragon");
    let frame = |method, outputs| {
        let config = Config { method, outputs, ..Config::default() };
        let frame = SceneFrame::sharing(gpu, scene.clone(), config, (w, h), &gpu.compiled)
            .unwrap_or_else(|e| panic!("{method:?}: {e}"));
        frame.render(gpu).unwrap_or_else(|e| panic!("{e}"));
        frame
    };
    let none = frame(Method::None, Outputs::LIGHTING);
    let none_lit = none.pipeline.lighting().unwrap_or_else(|| panic!("method none: no lighting"));
    let without = gpu.read_texture(none_lit).unwrap_or_else(|e| panic!("{e}"));
    for method in [Method::Ssao, Method::Ssdo] {
        let gi = frame(method, Outputs::AMBIENT);
        let module = gi.pipeline.ambient().unwrap_or_else(|| panic!("{method:?}: no module"));
        let pass = AppLighting::new(&gpu.device, Ambient::Unoccluded(module), lighting::FORMAT);
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
        let target = ssgi::gpu::texture_2d(&gpu.device, "unoccluded", (w, h), lighting::FORMAT, usage);
        let group = gi.pipeline.ambient_bind_group().unwrap_or_else(|e| panic!("{e}"));
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        pass.encode(&gpu.device, &mut encoder, &gi.inputs(), Some(&group), &target.create_view(&Default::default()))
            .unwrap_or_else(|e| panic!("{e}"));
        gpu.queue.submit([encoder.finish()]);
        let unoccluded = gpu.read_texture(&target).unwrap_or_else(|e| panic!("{e}"));
        let (mean, p99) = difference(&display(&without), &display(&unoccluded));
        assert!(mean <= 255.0 / 1000.0 && p99 <= 4.0, "{method:?}: mean {mean} p99 {p99}");
        // And GI darkens it: SSAO's ambient is the unoccluded one times the visibility.
        if method == Method::Ssao {
            let lit = gpu.read_texture(gi.app_lighting().unwrap_or_else(|| panic!("no app lighting")));
            let lit = lit.unwrap_or_else(|e| panic!("{e}"));
            let brighter = lit.iter().zip(&unoccluded).filter(|(g, u)| **g > **u * 1.001 + 1.0e-4).count();
            assert_eq!(brighter, 0, "SSAO lit some pixel above the unoccluded environment");
            assert!(lit.iter().zip(&unoccluded).any(|(g, u)| *g < *u * 0.99), "SSAO occluded nothing");
        }
    }
}
