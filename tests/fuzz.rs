//! Property-based fuzzing of the two parsers that take user input: the mesh
//! loader and the configuration (frame size, method, every Config field).
//! Neither may panic; each returns a value or a typed error. CI runs the
//! default 256 cases per property; `PROPTEST_CASES=2000000 cargo test
//! --release --test integration fuzz::` is the long run recorded in the README.

use proptest::prelude::*;
use ssgi::{Config, Method, Samples};
use ssgi_tools::scenes::parse_obj;
use ssgi_tools::DEFAULT_VARIANTS;

/// OBJ-shaped lines: statements, numbers (including NaN, Inf, huge and
/// negative indices), separators and junk.
fn obj_line() -> impl Strategy<Value = String> {
    let number = prop_oneof![
        any::<f32>().prop_map(|v| v.to_string()),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        (-5i64..12).prop_map(|v| v.to_string()),
        any::<i64>().prop_map(|v| v.to_string()),
        "[a-z/]{0,3}",
    ];
    let index = prop_oneof![
        (-6i64..10).prop_map(|v| v.to_string()),
        (-6i64..10, -3i64..5).prop_map(|(a, b)| format!("{a}/{b}")),
        (-6i64..10, -3i64..5).prop_map(|(a, b)| format!("{a}//{b}")),
        any::<i64>().prop_map(|v| v.to_string()),
        "[0-9/x-]{0,4}",
    ];
    prop_oneof![
        4 => proptest::collection::vec(number.clone(), 0..5).prop_map(|v| format!("v {}", v.join(" "))),
        1 => proptest::collection::vec(number, 0..4).prop_map(|v| format!("vn {}", v.join(" "))),
        4 => proptest::collection::vec(index, 0..6).prop_map(|v| format!("f {}", v.join(" "))),
        1 => prop_oneof![Just("o a".to_string()), Just("g".to_string()), Just("usemtl red".to_string()), Just("mtllib x.mtl".to_string()), Just("s off".to_string())],
        1 => "[ -~]{0,20}",
        1 => Just("#".to_string()),
    ]
}

proptest! {
    #[test]
    fn mesh_loading_never_panics_on_obj_shaped_text(lines in proptest::collection::vec(obj_line(), 0..40), crlf in any::<bool>()) {
        let text = lines.join(if crlf { "\r\n" } else { "\n" });
        if let Ok(mesh) = parse_obj(text.as_bytes(), |_| None) {
            prop_assert!(mesh.triangle_count() > 0);
            prop_assert!(mesh.indices.iter().all(|&i| (i as usize) < mesh.positions.len()));
            prop_assert!(mesh.normals.iter().flatten().all(|c| c.is_finite()));
            prop_assert!(mesh.positions.iter().flatten().all(|c| c.is_finite()));
        }
    }

    #[test]
    fn mesh_loading_never_panics_on_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = parse_obj(&bytes, |_| None);
    }

    #[test]
    fn size_and_method_parsing_never_panic(s in "[ -~]{0,16}") {
        if let Ok((w, h)) = ssgi::config::parse_size(&s) {
            prop_assert!(s.contains('x'));
            let _ = (w, h);
        }
        let _ = s.parse::<Method>();
    }

    #[test]
    fn config_validation_never_panics_and_accepts_only_the_ranges(
        samples in any::<u32>(), scale in any::<u32>(), filter in any::<u32>(), upsample in any::<u32>(),
        radius in any::<f32>(), bias in any::<f32>(), sigma in any::<f32>(), power in any::<f32>(),
        sky in any::<[f32; 3]>(), up in any::<[f32; 3]>(), method in 0..3u8,
    ) {
        let method = [Method::Ssao, Method::Ssdo, Method::None][method as usize];
        let mut config = Config { method, samples: Samples::Uniform(samples), scale, filter_kernel: filter, upsample_kernel: upsample, radius, bias, depth_sigma: sigma, normal_power: power, ..Config::default() };
        config.environment.sky = sky;
        config.environment.up = up;
        if config.validate(&DEFAULT_VARIANTS).is_ok() {
            prop_assert!([10, 20, 30, 40, 50].contains(&samples));
            prop_assert!([1, 2, 4].contains(&scale));
            prop_assert!(radius.is_finite() && radius > 0.0);
            prop_assert!(filter == 1 || (filter % 2 == 1 && (3..=9).contains(&filter)));
        }
    }
}
