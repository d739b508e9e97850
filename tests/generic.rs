//! The generic shader (samples, kernels and scale in a uniform) is the same
//! algorithm as the specialised variants: on the same G-buffer it gives the
//! same outputs, so the bench's speed comparison compares like with like.

use crate::common;

use common::synthetic::{self, SyntheticGBuffer};
use ssgi::{Config, Error, Method, Samples, Shader};
use ssgi_tools::DEFAULT_VARIANTS;

const W: u32 = 96;
const H: u32 = 64;

/// Largest |generic − specialised| over every output channel of `config`,
/// in units of the larger value's f16 spacing (2^-10 relative; outputs are
/// R32Float or Rgba16Float), so 1.0 is one f16 ulp.
fn largest_difference(gpu: &common::TestGpu, g: &SyntheticGBuffer, config: Config) -> f32 {
    let specialised = synthetic::run(gpu, &DEFAULT_VARIANTS, config, g);
    let generic = synthetic::run(gpu, &DEFAULT_VARIANTS, Config { shader: Shader::Generic, ..config }, g);
    synthetic::assert_defined(&generic, &format!("generic {config:?}"));
    let mut largest = 0.0f32;
    for (a, b) in [
        (&specialised.occlusion, &generic.occlusion),
        (&specialised.bounce, &generic.bounce),
        (&specialised.lighting, &generic.lighting),
    ] {
        match (a, b) {
            (Some(a), Some(b)) => {
                assert_eq!(a.data.len(), b.data.len());
                for (x, y) in a.data.iter().zip(&b.data) {
                    let ulp = x.abs().max(y.abs()).max(1e-3) * (1.0 / 1024.0);
                    largest = largest.max((x - y).abs() / ulp);
                }
            }
            (None, None) => {}
            _ => panic!("generic and specialised runs have different outputs for {config:?}"),
        }
    }
    largest
}

fn same_outputs(method: Method) {
    let gpu = common::gpu();
    let g = SyntheticGBuffer::new(W, H, synthetic::standard_camera(W, H));
    for (samples, filter_kernel, scale, upsample_kernel) in
        [(10, 1, 1, 3), (50, 1, 1, 3), (20, 7, 2, 3), (30, 3, 4, 5), (40, 9, 2, 5), (10, 5, 2, 2)]
    {
        let config = Config {
            method,
            samples: Samples::Uniform(samples),
            filter_kernel,
            scale,
            upsample_kernel,
            radius: 0.5,
            ..Config::default()
        };
        let d = largest_difference(gpu, &g, config);
        // Same operations in the same order; only the compiler's freedom with
        // an unrolled body against a loop remains, which may round an f16
        // output the other way: at most one f16 ulp.
        assert!(d <= 1.0, "{method:?} s{samples} k{filter_kernel} x{scale} u{upsample_kernel}: differs by {d} f16 ulp");
        println!("{method:?} s{samples} k{filter_kernel} x{scale} u{upsample_kernel}: largest difference {d} f16 ulp");
    }
}

#[test]
fn generic_ssao_matches_the_specialised_variants() {
    same_outputs(Method::Ssao);
}

#[test]
fn generic_ssdo_matches_the_specialised_variants() {
    same_outputs(Method::Ssdo);
}

#[test]
fn generic_with_the_2d_filter_matches() {
    let gpu = common::gpu();
    let g = SyntheticGBuffer::new(W, H, synthetic::standard_camera(W, H));
    let config = Config { method: Method::Ssao, filter_2d: true, filter_kernel: 5, radius: 0.5, ..Config::default() };
    let d = largest_difference(gpu, &g, config);
    assert!(d <= 1.0, "differs by {d} f16 ulp");
}

#[test]
fn generic_runs_the_generic_variants_and_only_uniform_sampling() {
    let config = Config { shader: Shader::Generic, ..Config::default() };
    let plan = common::plan(&DEFAULT_VARIANTS, &config);
    let keys: Vec<_> = plan.passes().iter().map(|p| p.variant.name).collect();
    assert_eq!(
        keys,
        [
            "downsample_generic",
            "ssdo_generic",
            "filter_ssdo_generic_x_guides",
            "filter_ssdo_generic_y_guides",
            "upsample_ssdo_generic",
            "composite_ssdo"
        ]
    );
    let adaptive = Config { samples: Samples::Adaptive(Default::default()), ..config };
    let err = adaptive.validate(&DEFAULT_VARIANTS).map_err(|e| e.to_string());
    assert!(matches!(&err, Err(e) if e.contains("`shader` = generic") && e.contains("uniform samples")), "{err:?}");
    static NO_GENERIC: ssgi::Registry = ssgi::variants! { method: [ssao], samples: [10] };
    let err = Config { method: Method::Ssao, scale: 1, filter_kernel: 1, ..config }.validate(&NO_GENERIC);
    assert!(matches!(err, Err(Error::NotInGrid { field: "shader", .. })), "{err:?}");
}
