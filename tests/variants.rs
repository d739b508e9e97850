//! The generated registry: every default variant translates to all five
//! formats; keys and errors; a reduced grid from another crate.

use ssgi::passes::Plan;
use ssgi::registry::{PassKind, Stage};
use ssgi::{Adaptive, Config, Error, Estimator, Method, Outputs, Samples, Shader, Temporal};
use ssgi_tools::emit::{Format, Parsed};
use ssgi_tools::DEFAULT_VARIANTS;

#[test]
fn every_default_variant_translates_to_all_five_formats_and_each_app_module_to_wgsl() {
    for v in DEFAULT_VARIANTS.variants {
        let parsed = Parsed::new(v).unwrap_or_else(|e| panic!("{e}"));
        for f in Format::ALL {
            // An app module has no entry point: it is WGSL for the app's own shader.
            if v.stage == Stage::Module && f != Format::Wgsl {
                let e = parsed.write(f).map(|_| ()).map_err(|e| e.to_string());
                assert!(e.as_ref().is_err_and(|e| e.contains("no entry point")), "{} {}: {e:?}", v.name, f.ext());
                continue;
            }
            let out = parsed.write(f).unwrap_or_else(|e| panic!("{e}"));
            assert!(!out.is_empty(), "{} {}: empty output", v.name, f.ext());
        }
    }
}

#[test]
fn default_grid_makes_one_variant_per_pass_parameter_not_a_product() {
    let count = |pass| DEFAULT_VARIANTS.variants.iter().filter(|v| v.key.pass() == pass).count();
    // 5 counts × tile sizes 8 and 16, each in its five temporal phases
    // (`temporal: true`; phase 0 is uniform sampling's), and one generic
    // variant per tile size. SSDO twice: its environment and bounce
    // separate, and summed (`ssdo_ambient`). All of it once per estimator
    // (`estimator: [point, thickness, reach, march, bitmask]`), except that
    // the bitmask, which has no Halton set, has no temporal phases. With
    // the bent normal (`bent_normals: true`): once more per Halton
    // estimator, phase 0 alone (SSDO's layout with it keeps the bounce apart).
    // With the back-face layer (`back_faces: true`): once more per estimator
    // that assumes a thickness (thickness, march, bitmask), phase 0 alone.
    // March counts once per step count (`march_steps: [2, 4, 8]`), and so
    // does the bitmask (`bitmask_steps: [2, 3, 6]`): six Halton estimators,
    // three bitmasks, seven that assume a thickness.
    assert_eq!(count(PassKind::Ssao), 6 * (5 * 10 + 2) + 3 * (5 * 2 + 2) + 6 * (5 * 2 + 2) + 7 * (5 * 2 + 2));
    assert_eq!(count(PassKind::Ssdo), 2 * (6 * (5 * 10 + 2) + 3 * (5 * 2 + 2)) + 6 * (5 * 2 + 2) + 2 * 7 * (5 * 2 + 2));
    // The temporal pass: three signal layouts, by cameras or motion vectors,
    // capped by the temporal gradient or not; twice, as the filter (from the
    // depth and normals, from the guides).
    assert_eq!(count(PassKind::Temporal), 2 * 3 * 2 * 2);
    // The temporal gradient: three signal layouts × the six Halton
    // estimators (march per step count), by cameras or motion vectors; generic.
    assert_eq!(count(PassKind::Gradient), 3 * 6 * 2);
    // Five signal layouts (three, and the two with the bent normal) × the
    // separable x and y passes, and the 2D kernel (`filter_2d: true`);
    // generic: one of each. Twice: at full resolution from the depth and
    // normals, at a reduced scale from the packed guides.
    assert_eq!(count(PassKind::Filter), 2 * (5 * 4 * 3 + 5 * 3));
    // The separate upsampling for the four layouts that keep their signals
    // apart: 3 kernels (2, 3, 5) × 2 scales, and generic.
    assert_eq!(count(PassKind::Upsample), 4 * 3 * 2 + 4);
    // The fused resolve (the lighting alone) for the two layouts it can
    // read, SSAO's and SSDO's summed: 3 kernels × 2 scales, and generic.
    assert_eq!(count(PassKind::Resolve), 2 * 3 * 2 + 2);
    // The in-app resolve's modules: three layouts × (3 kernels × 2 scales,
    // and full resolution); never generic.
    assert_eq!(count(PassKind::Ambient), 3 * (3 * 2 + 1));
    // Two scales and generic, without and with the back-face layer, and the
    // layer alone at full resolution.
    assert_eq!(count(PassKind::Downsample), 2 * (2 + 1) + 1);
    assert_eq!(count(PassKind::FetchRate), 4);
    // 3 raster + 2 downsample + 2 importance + 3 classify + 30 occlusion + 72 filter + 12 upsample
    // + 12 resolve + 4 composite + 21 in-app modules = 161 for the GI, 29 generic, 4 fetch rate
    // kernels, 120 occlusion variants of phases 1 to 4 and 12 temporal passes;
    // then the other three Halton estimators' copies of the 156 occlusion
    // variants, and the bitmask's 36 (30 specialised, 6 generic; phase 0);
    // then the bent normal's 96 occlusion, 60 filter and 14 upsampling variants;
    // then the back-face layer's 108 occlusion and 4 downsampling variants;
    // then march's at 4 and 8 steps: twice its 156, 24 bent and 36 back-face ones;
    // then the bitmask's at 2 and 3 steps: twice its 36 and 36 back-face ones;
    // then the temporal gradient's 36 and its 12 temporal passes.
    assert_eq!(
        DEFAULT_VARIANTS.variants.len(),
        161 + 29 + 4 + 120 + 12 + 3 * 156 + 36 + 96 + 60 + 14 + 108 + 4 + 2 * (156 + 24 + 36) + 2 * (36 + 36) + 36 + 12
    );
    let mut keys: Vec<_> = DEFAULT_VARIANTS.names().collect();
    keys.sort_unstable();
    keys.dedup();
    assert_eq!(keys.len(), DEFAULT_VARIANTS.variants.len(), "keys are unique");
}

#[test]
fn the_default_grid_is_the_widest_grid_whose_declarations_give_the_template_flags() {
    // The flags a template may test are those the passes' declarations set
    // over `Grid::widest()`; the default grid asks for every value too, so a
    // key or value added to one and not the other fails here.
    assert_eq!(DEFAULT_VARIANTS.grid, ssgi::registry::Grid::widest());
}

#[test]
fn samples_are_baked_as_unrolled_literals() {
    let v = DEFAULT_VARIANTS.find("ssao_s50").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(v.wgsl.matches("let SAMPLE = vec4<f32>(").count(), 50);
    assert!(!v.wgsl.contains("//#"), "directives are expanded");
    assert_eq!(v.workgroup_size, [8, 8, 1]);
    let names: Vec<_> = v.bindings.iter().map(|b| b.name).collect();
    assert_eq!(names, ["frame", "depth_tex", "normal_tex", "point_sampler", "tile_list", "occlusion_out"]);
}

#[test]
fn the_generic_variant_loops_over_the_sample_set_in_its_uniform() {
    let v = DEFAULT_VARIANTS.find("ssao_generic").unwrap_or_else(|e| panic!("{e}"));
    assert!(!v.wgsl.contains("let SAMPLE = vec4<f32>("), "no baked samples");
    assert_eq!(v.wgsl.matches("let SAMPLE = generic.samples[sample_index];").count(), 1);
    let names: Vec<_> = v.bindings.iter().map(|b| b.name).collect();
    assert!(names.contains(&"generic"), "{names:?}");
    let layout = std::mem::size_of::<ssgi::passes::GenericUniforms>();
    assert_eq!(layout, 16 + 50 * 16, "four counts and the 50 samples");
}

#[test]
fn a_key_that_was_not_generated_lists_the_keys_that_were() {
    match DEFAULT_VARIANTS.find("ssao_s15") {
        Err(Error::VariantNotGenerated { key, generated }) => {
            assert_eq!(key, "ssao_s15");
            assert!(generated.contains("ssao_s10") && generated.contains("composite_ssdo"), "{generated}");
        }
        other => panic!("expected VariantNotGenerated, got {other:?}"),
    }
}

// An app's own grid: only SSAO at 20 samples with a 5x5 filter, full resolution.
static APP: ssgi::Registry = ssgi::variants! {
    method: [ssao],
    samples: [20],
    filter_kernel: [5],
};

#[test]
fn a_reduced_grid_generates_only_its_variants() {
    assert_eq!(APP.variants.len(), 6);
    let mut keys: Vec<_> = APP.names().collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        ["ambient_ssao_full", "composite_none", "composite_ssao", "filter_ssao_k5_x", "filter_ssao_k5_y", "ssao_s20"]
    );
    let ok =
        Config { method: Method::Ssao, samples: Samples::Uniform(20), scale: 1, filter_kernel: 5, ..Config::default() };
    assert!(ok.validate(&APP).is_ok());
    let err = Config { samples: Samples::Uniform(10), ..ok }.validate(&APP).map_err(|e| e.to_string());
    assert_eq!(
        err,
        Err("`samples` = 10 was not generated by this registry's `ssgi::variants!` grid (it has [20]); add it to the grid".into())
    );
    assert!(Config { scale: 2, ..ok }.validate(&APP).is_err());
    assert!(Config { method: Method::Ssdo, ..ok }.validate(&APP).is_err());
}

/// Every configuration of the default grid that validates: each dimension
/// only where it changes the plan (the upsampling kernel at reduced scales,
/// the 2D filter with a filter).
fn default_grid_configs() -> Vec<Config> {
    let g = &DEFAULT_VARIANTS.grid;
    let mut samples: Vec<Samples> = g.samples.iter().map(|&n| Samples::Uniform(n)).collect();
    if g.adaptive {
        samples.push(Samples::Adaptive(Adaptive::default()));
    }
    let filters: Vec<u32> = std::iter::once(1).chain(g.filter_kernels.iter().copied()).collect();
    let temporal = [None, Some(Temporal::default()), Some(Temporal { motion_vectors: true, ..Temporal::default() })];
    let bounce = Outputs { bounce: true, ..Outputs::NONE };
    let in_app = [
        Outputs::AMBIENT,
        Outputs { occlusion: true, ..Outputs::AMBIENT },
        Outputs { lighting: true, ..Outputs::AMBIENT },
    ];
    let bent = [Outputs { bent_normals: true, ..Outputs::OCCLUSION }, Outputs { bent_normals: true, ..Outputs::ALL }];
    let outputs = [
        Outputs::ALL,
        Outputs::LIGHTING,
        Outputs::OCCLUSION,
        bounce,
        Outputs::NONE,
        in_app[0],
        in_app[1],
        in_app[2],
        bent[0],
        bent[1],
    ];
    // Each dimension in turn multiplies the configurations so far.
    let expand = |configs: Vec<Config>, each: &dyn Fn(Config) -> Vec<Config>| -> Vec<Config> {
        configs.into_iter().flat_map(each).collect()
    };
    let c = vec![Config::default()];
    let c = expand(c, &|c| {
        std::iter::once(Method::None).chain(g.methods.iter().copied()).map(|method| Config { method, ..c }).collect()
    });
    let c = expand(c, &|c| g.estimators.iter().map(|&estimator| Config { estimator, ..c }).collect());
    let c = expand(c, &|c| {
        let steps = if c.estimator == Estimator::March { &g.march_steps[..] } else { &g.march_steps[..1] };
        steps.iter().map(|&march_steps| Config { march_steps, ..c }).collect()
    });
    let c = expand(c, &|c| {
        let default = [c.bitmask_steps];
        let steps = if c.estimator == Estimator::Bitmask { &g.bitmask_steps[..] } else { &default[..] };
        steps.iter().map(|&bitmask_steps| Config { bitmask_steps, ..c }).collect()
    });
    let c = expand(c, &|c| samples.iter().map(|&samples| Config { samples, ..c }).collect());
    let c = expand(c, &|c| filters.iter().map(|&filter_kernel| Config { filter_kernel, ..c }).collect());
    let c = expand(c, &|c| g.scales.iter().map(|&scale| Config { scale, ..c }).collect());
    let c = expand(c, &|c| {
        let kernels = if c.scale > 1 { &g.upsample_kernels[..] } else { &g.upsample_kernels[..1] };
        kernels.iter().map(|&upsample_kernel| Config { upsample_kernel, ..c }).collect()
    });
    let c = expand(c, &|c| g.tile_sizes.iter().map(|&tile_size| Config { tile_size, ..c }).collect());
    let c = expand(c, &|c| {
        let modes: &[bool] = if c.filter_kernel > 1 { &[false, true] } else { &[false] };
        modes.iter().map(|&filter_2d| Config { filter_2d, ..c }).collect()
    });
    let c = expand(c, &|c| [Shader::Specialised, Shader::Generic].map(|shader| Config { shader, ..c }).into());
    let c = expand(c, &|c| temporal.map(|temporal| Config { temporal, ..c }).into());
    let c = expand(c, &|c| outputs.map(|outputs| Config { outputs, ..c }).into());
    let c = expand(c, &|c| [false, true].map(|back_faces| Config { back_faces, ..c }).into());
    c.into_iter().filter(|c| c.validate(&DEFAULT_VARIANTS).is_ok()).collect()
}

/// No device: every plan of the default grid gives every group-0 binding of
/// every variant it runs a slot that can bind it (`Plan::check_wiring`,
/// which `Plan::new` runs), so a template and its pass module cannot drift
/// apart unseen until a frame is encoded.
#[test]
fn every_plan_of_the_default_grid_wires_every_binding_of_its_variants() {
    let configs = default_grid_configs();
    assert!(configs.len() > 1000, "{} configurations", configs.len());
    let mut variants = std::collections::BTreeSet::new();
    for config in &configs {
        let plan = Plan::new(&DEFAULT_VARIANTS, config).unwrap_or_else(|e| panic!("{config:?}: {e}"));
        assert_eq!(plan.check_wiring().map_err(|e| e.to_string()), Ok(()), "{config:?}");
        variants.extend(plan.passes().iter().flat_map(|p| p.variants()).chain(plan.ambient()).map(|v| v.name));
    }
    // Every screen-space variant of the grid is run by some plan, so each was checked.
    let screen_space = DEFAULT_VARIANTS
        .variants
        .iter()
        .filter(|v| !matches!(v.key.pass(), PassKind::Shadow | PassKind::Gbuffer | PassKind::FetchRate));
    let unplanned: Vec<_> = screen_space.filter(|v| !variants.contains(v.name)).map(|v| v.name).collect();
    assert!(unplanned.is_empty(), "variants no plan runs: {unplanned:?}");
}
