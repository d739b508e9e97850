//! Each occlusion estimator against the CPU reference, SSAO and SSDO, on the
//! GPU's own compute-resolution G-buffer (tests/gpu_matches_cpu.rs checks
//! the default one through the whole pipeline); and their settings at the
//! extremes.

mod common;

use common::read;
use ssgi::reference::{self, Frame};
use ssgi::{Config, Error, Estimator, Method, Samples, Target};
use ssgi_tools::frame::SceneFrame;
use ssgi_tools::scenes::Scene;
use ssgi_tools::DEFAULT_VARIANTS;

const W: u32 = 64;
const H: u32 = 48;

/// The raw occlusion outputs of the GPU and of the reference, SSAO's
/// visibility or SSDO's visibility and bounce.
fn raw_outputs(name: &str, method: Method, estimator: Estimator, thickness: f32, bias: f32) -> Vec<(String, f32, f32)> {
    let gpu = common::gpu();
    let scene = Scene::load(name).unwrap_or_else(|e| panic!("{e}"));
    let config =
        Config { method, estimator, thickness, bias, samples: Samples::Uniform(20), scale: 2, ..Config::default() };
    let frame = SceneFrame::new(&gpu, &DEFAULT_VARIANTS, scene, config, true, W, H).unwrap_or_else(|e| panic!("{e}"));
    frame.render(&gpu).unwrap_or_else(|e| panic!("{e}"));
    let p = &frame.pipeline;
    let f = Frame::new(&p.frame_uniforms(&frame.camera)).with_estimator(estimator);
    let t = |target: Target| read(&gpu, p.target(target).unwrap_or_else(|| panic!("no {target:?}")));
    let (low_depth, low_normals) = (t(Target::LowDepth), t(Target::LowNormals));
    let pairs = match method {
        Method::Ssao => vec![("visibility", reference::ssao(&f, &low_depth, &low_normals, 20), t(Target::Raw))],
        _ => {
            let direct = read(&gpu, &frame.renderer.gbuffer.direct);
            let (vis, bounce) = reference::ssdo(&f, &low_depth, &low_normals, &direct, 20);
            vec![("visibility", vis, t(Target::Raw)), ("bounce", bounce, t(Target::RawBounce))]
        }
    };
    common::compare_outputs(&format!("{name} {method:?} {estimator:?}"), pairs)
}

/// The tolerance of tests/gpu_matches_cpu.rs: a sample landing on a texel
/// boundary may read a neighbour's depth on one side and not the other,
/// moving a pixel by at most 1/N; mean |Δ| ≤ 2e-3 and ≤ 2 % of texels off by
/// more than 1e-2.
fn check(name: &str, method: Method, estimator: Estimator) {
    for (what, mean, above) in raw_outputs(name, method, estimator, 0.5, 0.0) {
        assert!(mean <= 2e-3 && above <= 0.02, "{name} {method:?} {estimator:?} {what}: mean {mean} above {above}");
    }
}

#[test]
fn point_ssao_matches_reference() {
    check("cornell", Method::Ssao, Estimator::Point);
    check("boxes", Method::Ssao, Estimator::Point);
}

#[test]
fn point_ssdo_matches_reference() {
    check("cornell", Method::Ssdo, Estimator::Point);
    check("dragon", Method::Ssdo, Estimator::Point);
}

#[test]
fn thickness_ssao_matches_reference() {
    check("cornell", Method::Ssao, Estimator::Thickness);
    check("boxes", Method::Ssao, Estimator::Thickness);
}

#[test]
fn thickness_ssdo_matches_reference() {
    check("cornell", Method::Ssdo, Estimator::Thickness);
    check("dragon", Method::Ssdo, Estimator::Thickness);
}

#[test]
fn reach_ssao_matches_reference() {
    check("cornell", Method::Ssao, Estimator::Reach);
    check("boxes", Method::Ssao, Estimator::Reach);
}

#[test]
fn reach_ssdo_matches_reference() {
    check("cornell", Method::Ssdo, Estimator::Reach);
    check("dragon", Method::Ssdo, Estimator::Reach);
}

#[test]
fn march_ssao_matches_reference() {
    check("cornell", Method::Ssao, Estimator::March);
    check("boxes", Method::Ssao, Estimator::March);
}

#[test]
fn march_ssdo_matches_reference() {
    check("cornell", Method::Ssdo, Estimator::March);
    check("dragon", Method::Ssdo, Estimator::March);
}

#[test]
fn bitmask_ssao_matches_reference() {
    check("cornell", Method::Ssao, Estimator::Bitmask);
    check("boxes", Method::Ssao, Estimator::Bitmask);
}

#[test]
fn bitmask_ssdo_matches_reference() {
    check("cornell", Method::Ssdo, Estimator::Bitmask);
    check("dragon", Method::Ssdo, Estimator::Bitmask);
}

/// The bitmask has no Halton set for temporal accumulation to take subsets
/// of: asking for both is refused by name, not left to a missing variant.
#[test]
fn temporal_accumulation_with_the_bitmask_is_refused_by_name() {
    let config =
        Config { estimator: Estimator::Bitmask, temporal: Some(ssgi::Temporal::default()), ..Config::default() };
    let Err(err) = config.validate(&DEFAULT_VARIANTS) else { panic!("temporal with the bitmask was accepted") };
    assert!(matches!(err, Error::InvalidConfig { field: "temporal", .. }), "{err}");
    assert!(err.to_string().contains("bitmask") && err.to_string().contains("Halton"), "{err}");
}

/// The thinnest and thickest thickness the configuration allows, with bias
/// 0 and the largest bias: finite outputs that still match the reference.
#[test]
fn extreme_settings_stay_finite_and_match() {
    for (thickness, bias) in [(1e-6, 0.0), (64.0, 0.0), (1e-6, 0.999), (64.0, 0.999)] {
        for estimator in Estimator::ALL {
            for (what, mean, above) in raw_outputs("boxes", Method::Ssdo, estimator, thickness, bias) {
                assert!(
                    mean <= 2e-3 && above <= 0.02,
                    "thickness {thickness} bias {bias} {estimator:?} {what}: mean {mean} above {above}"
                );
            }
        }
    }
}

#[test]
fn bad_thickness_and_missing_estimator_are_named() {
    for thickness in [0.0, -1.0, 65.0, f32::NAN, f32::INFINITY] {
        let Err(err) = Config { thickness, ..Config::default() }.validate(&DEFAULT_VARIANTS) else {
            panic!("thickness {thickness} was accepted");
        };
        assert!(matches!(err, Error::InvalidConfig { field: "thickness", .. }), "{thickness}: {err}");
    }
    static POINT_ONLY: ssgi::Registry =
        ssgi::variants! { method: [ssao], estimator: [point], samples: [10], scale: [1] };
    let config = Config { method: Method::Ssao, scale: 1, estimator: Estimator::Thickness, ..Config::default() };
    let Err(err) = config.validate(&POINT_ONLY) else { panic!("thickness in a point-only grid was accepted") };
    assert!(matches!(err, Error::NotInGrid { field: "estimator", .. }), "{err}");
    assert!(err.to_string().contains("thickness") && err.to_string().contains("add it to the grid"), "{err}");
    // A grid without an `estimator:` list generates the default estimator.
    static DEFAULT_ONLY: ssgi::Registry = ssgi::variants! { method: [ssao], samples: [10], scale: [1] };
    let config = Config { method: Method::Ssao, scale: 1, filter_kernel: 1, ..Config::default() };
    if let Err(e) = config.validate(&DEFAULT_ONLY) {
        panic!("the default estimator is not in a grid without `estimator:`: {e}");
    }
}
