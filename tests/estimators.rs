//! Each occlusion estimator against the CPU reference, SSAO and SSDO, on the
//! GPU's own compute-resolution G-buffer (tests/gpu_matches_cpu.rs checks
//! the default one through the whole pipeline); and their settings at the
//! extremes.

use crate::common;

use common::read;
use ssgi::reference::{self, Frame};
use ssgi::{Config, Error, Estimator, Method, Samples, Target};
use ssgi_tools::frame::SceneFrame;
use ssgi_tools::DEFAULT_VARIANTS;

const W: u32 = 64;
const H: u32 = 48;

/// The occlusion settings of a test: the estimator, its assumed thickness
/// and bias, march's and the bitmask's steps.
#[derive(Clone, Copy, Debug)]
struct Setting {
    estimator: Estimator,
    thickness: f32,
    bias: f32,
    march_steps: u32,
    bitmask_steps: u32,
}

impl Setting {
    fn of(estimator: Estimator) -> Setting {
        let d = Config::default();
        Setting {
            estimator,
            thickness: d.thickness,
            bias: d.bias,
            march_steps: d.march_steps,
            bitmask_steps: d.bitmask_steps,
        }
    }
}

/// The raw occlusion outputs of the GPU and of the reference, SSAO's
/// visibility or SSDO's visibility and bounce.
fn raw_outputs(name: &str, method: Method, s: Setting) -> Vec<(String, f32, f32)> {
    let gpu = common::gpu();
    let scene = common::scene(name);
    let Setting { estimator, thickness, bias, march_steps, bitmask_steps } = s;
    let config = Config {
        method,
        estimator,
        thickness,
        bias,
        march_steps,
        bitmask_steps,
        samples: Samples::Uniform(20),
        scale: 2,
        ..Config::default()
    };
    let frame = SceneFrame::sharing(gpu, scene, config, (W, H), &gpu.compiled).unwrap_or_else(|e| panic!("{e}"));
    frame.render(gpu).unwrap_or_else(|e| panic!("{e}"));
    let p = &frame.pipeline;
    let f = Frame::new(&p.frame_uniforms(&frame.camera))
        .with_estimator(estimator)
        .with_march_steps(march_steps)
        .with_bitmask_steps(bitmask_steps);
    let t = |target: Target| read(gpu, p.target(target).unwrap_or_else(|| panic!("no {target:?}")));
    let (low_depth, low_normals) = (t(Target::LowDepth), t(Target::LowNormals));
    let pairs = match method {
        Method::Ssao => vec![("visibility", reference::ssao(&f, &low_depth, &low_normals, 20), t(Target::Raw))],
        _ => {
            let direct = read(gpu, &frame.renderer.gbuffer.direct);
            let (vis, bounce) = reference::ssdo(&f, &low_depth, &low_normals, &direct, 20);
            vec![("visibility", vis, t(Target::Raw)), ("bounce", bounce, t(Target::RawBounce))]
        }
    };
    common::compare_outputs(&format!("{name} {method:?} {s:?}"), pairs)
}

/// The tolerance of tests/gpu_matches_cpu.rs: a sample landing on a texel
/// boundary may read a neighbour's depth on one side and not the other,
/// moving a pixel by at most 1/N; mean |Δ| ≤ 2e-3 and ≤ 2 % of texels off by
/// more than 1e-2.
fn check(name: &str, method: Method, estimator: Estimator) {
    check_setting(name, method, Setting::of(estimator));
}

fn check_setting(name: &str, method: Method, s: Setting) {
    for (what, mean, above) in raw_outputs(name, method, s) {
        assert!(mean <= 2e-3 && above <= 0.02, "{name} {method:?} {s:?} {what}: mean {mean} above {above}");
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

/// March at 4 and 8 steps per radius (`march_steps`), each its own variant
/// with the count baked in, against the reference stepping as often.
#[test]
fn march_at_each_step_count_matches_reference() {
    for march_steps in [4, 8] {
        let s = Setting { march_steps, ..Setting::of(Estimator::March) };
        check_setting("cornell", Method::Ssao, s);
        check_setting("dragon", Method::Ssdo, s);
    }
    let v = DEFAULT_VARIANTS.find("ssao_s10_m8").unwrap_or_else(|e| panic!("{e}"));
    assert!(v.wgsl.contains("const MARCH_STEPS: u32 = 8u;"), "ssao_s10_m8 does not bake 8 steps");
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

/// The bitmask at Bevy's 2 and 3 steps a slice side (`bitmask_steps`), each
/// its own variant with the count baked in, against the reference marching
/// as many slices of as many steps: at 20 samples, 5 slices of 2 and 3 of 3.
#[test]
fn bitmask_at_each_step_count_matches_reference() {
    for bitmask_steps in [2, 3] {
        let s = Setting { bitmask_steps, ..Setting::of(Estimator::Bitmask) };
        check_setting("cornell", Method::Ssao, s);
        check_setting("dragon", Method::Ssdo, s);
    }
    assert_eq!([2, 3, 6].map(|steps| Estimator::bitmask_slices(20, steps)), [5, 3, 2]);
    let v = DEFAULT_VARIANTS.find("ssao_s20_bitmask_b3").unwrap_or_else(|e| panic!("{e}"));
    assert!(v.wgsl.contains("const BITMASK_STEPS: u32 = 3u;"), "ssao_s20_bitmask_b3 does not bake 3 steps");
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
    // Every estimator, march at its most steps and the bitmask at its
    // fewest (the most slices) too.
    let most_steps = Setting { march_steps: 8, ..Setting::of(Estimator::March) };
    let most_slices = Setting { bitmask_steps: 2, ..Setting::of(Estimator::Bitmask) };
    let settings = Estimator::ALL.map(Setting::of).into_iter().chain([most_steps, most_slices]);
    for setting in settings {
        for (thickness, bias) in [(1e-6, 0.0), (64.0, 0.0), (1e-6, 0.999), (64.0, 0.999)] {
            let s = Setting { thickness, bias, ..setting };
            for (what, mean, above) in raw_outputs("boxes", Method::Ssdo, s) {
                assert!(mean <= 2e-3 && above <= 0.02, "{s:?} {what}: mean {mean} above {above}");
            }
        }
    }
}

/// A step-count setting at its extremes: each bad count refused by name,
/// with the counts it takes; a count the grid did not generate refused as
/// not in the grid, naming the grid's; the estimator that takes no such
/// steps accepting it; and a grid that lists the count generating its
/// variant beside the default's.
struct StepsCase {
    field: &'static str,
    /// Configurations with a count outside the range, and the range in words.
    bad: Vec<Config>,
    takes: &'static str,
    /// A count the first grid lacks, and that grid's list as the error gives it.
    missing: Config,
    grid: &'static ssgi::Registry,
    grid_list: &'static str,
    /// The same configuration with an estimator that ignores the setting.
    ignored_by: Estimator,
    /// A grid with the count, and the variant names it must hold.
    with_count: &'static ssgi::Registry,
    names: [&'static str; 2],
}

fn check_steps(c: StepsCase) {
    for config in &c.bad {
        let Err(err) = config.validate(&DEFAULT_VARIANTS) else { panic!("{} {config:?} was accepted", c.field) };
        assert!(matches!(err, Error::InvalidConfig { field, .. } if field == c.field), "{err}");
        assert!(err.to_string().contains(c.takes), "{err}");
    }
    let Err(err) = c.missing.validate(c.grid) else { panic!("{} not in the grid was accepted", c.field) };
    assert!(matches!(err, Error::NotInGrid { field, .. } if field == c.field), "{err}");
    assert!(err.to_string().contains(c.grid_list) && err.to_string().contains("add it to the grid"), "{err}");
    let other = Config { estimator: c.ignored_by, ..c.missing };
    if let Err(e) = other.validate(c.grid) {
        panic!("{:?}, which takes no such steps, was refused for {}: {e}", c.ignored_by, c.field);
    }
    assert_eq!(c.missing.validate(c.with_count).map_err(|e| e.to_string()), Ok(()));
    for name in c.names {
        assert!(c.with_count.find(name).is_ok(), "{name} not generated");
    }
}

/// March's step count outside 2, 4, 8, or one the grid did not generate,
/// is refused by name; the other estimators ignore it.
#[test]
fn bad_and_missing_march_steps_are_named() {
    static TWO_STEPS: ssgi::Registry =
        ssgi::variants! { method: [ssao], estimator: [point, march], samples: [10], scale: [1] };
    static FOUR_STEPS: ssgi::Registry =
        ssgi::variants! { method: [ssao], samples: [10], scale: [1], march_steps: [2, 4] };
    check_steps(StepsCase {
        field: "march_steps",
        bad: [0, 1, 3, 16].map(|march_steps| Config { march_steps, ..Config::default() }).into(),
        takes: "2, 4 or 8",
        missing: Config { method: Method::Ssao, scale: 1, filter_kernel: 1, march_steps: 4, ..Config::default() },
        grid: &TWO_STEPS,
        grid_list: "[2]",
        ignored_by: Estimator::Point,
        with_count: &FOUR_STEPS,
        names: ["ssao_s10_m4", "ssao_s10"],
    });
}

/// The bitmask's step count outside 2, 3, 6, or one the grid did not
/// generate, is refused by name; the other estimators ignore it.
#[test]
fn bad_and_missing_bitmask_steps_are_named() {
    static SIX_STEPS: ssgi::Registry =
        ssgi::variants! { method: [ssao], estimator: [march, bitmask], samples: [10], scale: [1] };
    static BEVY_STEPS: ssgi::Registry =
        ssgi::variants! { method: [ssao], estimator: [bitmask], samples: [10], scale: [1], bitmask_steps: [3, 6] };
    let bitmask = Config { estimator: Estimator::Bitmask, ..Config::default() };
    check_steps(StepsCase {
        field: "bitmask_steps",
        bad: [0, 1, 4, 12].map(|bitmask_steps| Config { bitmask_steps, ..bitmask }).into(),
        takes: "2, 3 or 6",
        missing: Config { method: Method::Ssao, scale: 1, filter_kernel: 1, bitmask_steps: 3, ..bitmask },
        grid: &SIX_STEPS,
        grid_list: "[6]",
        ignored_by: Estimator::March,
        with_count: &BEVY_STEPS,
        names: ["ssao_s10_bitmask_b3", "ssao_s10_bitmask"],
    });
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
