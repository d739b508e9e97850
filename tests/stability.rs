//! The stability matrix: at the ends of every range, every output value is
//! finite, occlusion is in [0, 1], lighting is ≥ 0, and wgpu reports no
//! validation error (each run fails on one). Synthetic G-buffers
//! (tests/common/synthetic.rs) make the extreme inputs.

use crate::common;

use common::synthetic::{self, assert_defined, run, SyntheticGBuffer};
use glam::{Mat4, Vec3};
use ssgi::{Config, Estimator, Method, Outputs, Samples};
use ssgi_tools::DEFAULT_VARIANTS;

const W: u32 = 48;
const H: u32 = 32;

fn base(method: Method) -> Config {
    Config { method, radius: 0.5, ..Config::default() }
}

/// Every output a pipeline may end in: the paper's separate upsampling and
/// composite, the fused resolve (the lighting alone), and the in-app resolve
/// (the app's own lighting pass with ssgi's module).
const OUTPUTS: [Outputs; 3] = [Outputs::ALL, Outputs::LIGHTING, Outputs::AMBIENT];

/// Samples 10 and 50 × every filter kernel × the upsampling kernels × the
/// three kinds of resolve, at one scale.
fn matrix(method: Method, scale: u32) {
    let gpu = common::gpu();
    let g = SyntheticGBuffer::new(W, H, synthetic::standard_camera(W, H));
    for samples in [10, 50] {
        for (i, filter_kernel) in [1, 3, 5, 7, 9].into_iter().enumerate() {
            for outputs in OUTPUTS {
                let upsample_kernel = [3, 5, 2][i % 3];
                let config = Config {
                    samples: Samples::Uniform(samples),
                    filter_kernel,
                    upsample_kernel,
                    scale,
                    outputs,
                    ..base(method)
                };
                assert_defined(&run(gpu, &DEFAULT_VARIANTS, config, &g), &format!("{config:?}"));
            }
        }
    }
}

#[test]
fn matrix_ssao_full_resolution() {
    matrix(Method::Ssao, 1);
}
#[test]
fn matrix_ssao_half_resolution() {
    matrix(Method::Ssao, 2);
}
#[test]
fn matrix_ssao_quarter_resolution() {
    matrix(Method::Ssao, 4);
}
#[test]
fn matrix_ssdo_full_resolution() {
    matrix(Method::Ssdo, 1);
}
#[test]
fn matrix_ssdo_half_resolution() {
    matrix(Method::Ssdo, 2);
}
#[test]
fn matrix_ssdo_quarter_resolution() {
    matrix(Method::Ssdo, 4);
}

fn frame_size(w: u32, h: u32) {
    let gpu = common::gpu();
    let g = SyntheticGBuffer::new(w, h, synthetic::standard_camera(w, h));
    for method in [Method::Ssao, Method::Ssdo] {
        for scale in [1, 2, 4] {
            for outputs in OUTPUTS {
                let config = Config { scale, outputs, ..base(method) };
                assert_defined(&run(gpu, &DEFAULT_VARIANTS, config, &g), &format!("{w}x{h} {config:?}"));
            }
        }
    }
}

#[test]
fn frame_1x1() {
    frame_size(1, 1);
}
#[test]
fn frame_2x2() {
    frame_size(2, 2);
}
#[test]
fn frame_3x7() {
    frame_size(3, 7);
}
#[test]
fn frame_1023x767() {
    frame_size(1023, 767);
}

/// The largest side the adapter allows, on a frame thin enough to fit in memory.
#[test]
fn frame_of_the_largest_side_the_adapter_allows() {
    let gpu = common::gpu();
    let max = gpu.device.limits().max_texture_dimension_2d;
    let g = SyntheticGBuffer::new(max, 8, synthetic::standard_camera(max, 8));
    for outputs in OUTPUTS {
        let config = Config { scale: 2, outputs, ..base(Method::Ssdo) };
        assert_defined(&run(gpu, &DEFAULT_VARIANTS, config, &g), &format!("{max}x8 {outputs:?}"));
    }
    let config = Config { scale: 2, ..base(Method::Ssdo) };
    let mut p = common::pipeline(gpu, &DEFAULT_VARIANTS, config, (8, 8)).unwrap_or_else(|e| panic!("{e}"));
    let too_big = p.resize(max + 1, 8);
    assert!(matches!(too_big, Err(ssgi::Error::FrameSize { .. })), "a side above the limit is a FrameSize error");
}

fn projection(proj: Mat4, what: &str) {
    let gpu = common::gpu();
    let g = SyntheticGBuffer::new(W, H, synthetic::camera(Vec3::new(0.5, 2.0, 5.0), Vec3::new(0.0, 0.6, 0.0), proj));
    let covered = (0..g.texels.len()).filter(|&i| !g.is_background(i)).count();
    assert!(covered > 100, "{what}: the scene is in view ({covered} pixels)");
    for method in [Method::Ssao, Method::Ssdo] {
        let out = run(gpu, &DEFAULT_VARIANTS, base(method), &g);
        assert_defined(&out, what);
        // The occlusion found in the crease under the sphere and beside the box.
        let occ = out.occlusion.as_ref().map(|o| {
            if o.channels == 1 {
                o.data.clone()
            } else {
                o.data.iter().skip(3).step_by(4).copied().collect()
            }
        });
        let min = occ.unwrap_or_default().into_iter().fold(1.0f32, f32::min);
        assert!(min < 0.9, "{what} {method:?}: no occlusion found anywhere (min visibility {min})");
    }
}

#[test]
fn projection_near_1e_minus_4_far_1e6() {
    projection(Mat4::perspective_rh(0.9, W as f32 / H as f32, 1e-4, 1e6), "near 1e-4, far 1e6");
}
#[test]
fn projection_standard_near_0_1_far_100() {
    projection(Mat4::perspective_rh(0.9, W as f32 / H as f32, 0.1, 100.0), "near 0.1, far 100");
}
#[test]
fn projection_reversed_z() {
    // Reversed Z: near maps to 1, far to 0 (the background).
    projection(Mat4::perspective_rh(0.9, W as f32 / H as f32, 100.0, 0.1), "reversed Z");
}
#[test]
fn projection_reversed_z_infinite_far() {
    projection(Mat4::perspective_infinite_reverse_rh(0.9, W as f32 / H as f32, 0.1), "reversed Z, infinite far");
}

#[test]
fn radius_far_below_a_pixel_gives_exactly_no_occlusion() {
    let gpu = common::gpu();
    let g = SyntheticGBuffer::new(W, H, synthetic::standard_camera(W, H));
    for method in [Method::Ssao, Method::Ssdo] {
        let config = Config { radius: 1e-6, scale: 1, filter_kernel: 1, ..base(method) };
        let out = run(gpu, &DEFAULT_VARIANTS, config, &g);
        assert_defined(&out, "radius 1e-6");
        let occ = out.occlusion.unwrap_or_else(|| panic!("no occlusion output"));
        let channel = if occ.channels == 1 { 0 } else { 3 };
        for (i, t) in occ.data.chunks_exact(occ.channels).enumerate() {
            assert_eq!(t[channel], 1.0, "{method:?}: texel {i} has occlusion {} at a sub-pixel radius", t[channel]);
        }
    }
}

#[test]
fn radius_covering_the_whole_screen_is_defined() {
    let gpu = common::gpu();
    let g = SyntheticGBuffer::new(W, H, synthetic::standard_camera(W, H));
    for method in [Method::Ssao, Method::Ssdo] {
        for radius in [50.0, 1e6] {
            let config = Config { radius, ..base(method) };
            assert_defined(&run(gpu, &DEFAULT_VARIANTS, config, &g), &format!("radius {radius}"));
        }
    }
}

#[test]
fn background_has_occlusion_one_and_no_bounce() {
    let gpu = common::gpu();
    let g = SyntheticGBuffer::new(W, H, synthetic::standard_camera(W, H));
    let background: Vec<usize> = (0..g.texels.len()).filter(|&i| g.is_background(i)).collect();
    assert!(!background.is_empty(), "the frame shows some background");
    for scale in [1, 2, 4] {
        let out = run(gpu, &DEFAULT_VARIANTS, Config { scale, ..base(Method::Ssdo) }, &g);
        let (occ, bounce) = (out.occlusion.unwrap_or_else(|| panic!()), out.bounce.unwrap_or_else(|| panic!()));
        for &i in &background {
            assert_eq!(occ.data[4 * i + 3], 1.0, "scale {scale}: background texel {i}");
            assert_eq!(&bounce.data[4 * i..4 * i + 3], &[0.0; 3], "scale {scale}: background texel {i} has a bounce");
        }
        let ssao = run(gpu, &DEFAULT_VARIANTS, Config { scale, ..base(Method::Ssao) }, &g);
        let occ = ssao.occlusion.unwrap_or_else(|| panic!());
        for &i in &background {
            assert_eq!(occ.data[i], 1.0, "SSAO scale {scale}: background texel {i}");
        }
    }
}

#[test]
fn grazing_view_is_defined() {
    // The camera skims the floor: n·v → 0 over most of the frame.
    let gpu = common::gpu();
    let proj = Mat4::perspective_rh(0.9, W as f32 / H as f32, 0.1, 100.0);
    let g = SyntheticGBuffer::new(W, H, synthetic::camera(Vec3::new(0.0, 0.01, 5.5), Vec3::new(0.0, 0.0, -5.0), proj));
    for method in [Method::Ssao, Method::Ssdo] {
        assert_defined(&run(gpu, &DEFAULT_VARIANTS, base(method), &g), "grazing view");
    }
}

#[test]
fn zero_nan_and_back_facing_normals_give_defined_output() {
    let gpu = common::gpu();
    let mut g = SyntheticGBuffer::new(W, H, synthetic::standard_camera(W, H));
    for (i, t) in g.texels.iter_mut().enumerate() {
        t.normal = match i % 4 {
            0 => [0.0; 4],
            1 => [f32::NAN, 0.0, f32::NAN, 0.0],
            2 => [-t.normal[0], -t.normal[1], -t.normal[2], 0.0],
            _ => t.normal,
        };
    }
    for method in [Method::Ssao, Method::Ssdo] {
        for scale in [1, 2] {
            for outputs in OUTPUTS {
                let config = Config { scale, outputs, ..base(method) };
                assert_defined(&run(gpu, &DEFAULT_VARIANTS, config, &g), "bad normals");
            }
        }
    }
}

#[test]
fn nan_and_inf_depth_and_light_give_defined_output() {
    let gpu = common::gpu();
    let mut g = SyntheticGBuffer::new(W, H, synthetic::standard_camera(W, H));
    for (i, t) in g.texels.iter_mut().enumerate() {
        match i % 7 {
            0 => t.depth = f32::NAN,
            1 => t.depth = f32::INFINITY,
            2 => t.depth = f32::NEG_INFINITY,
            3 => t.direct = [f32::NAN, f32::INFINITY, -1.0, 1.0],
            4 => t.albedo = [f32::INFINITY, f32::NAN, 0.5, 1.0],
            _ => {}
        }
    }
    for method in [Method::Ssao, Method::Ssdo] {
        for scale in [1, 2] {
            for outputs in OUTPUTS {
                let config = Config { scale, outputs, ..base(method) };
                assert_defined(&run(gpu, &DEFAULT_VARIANTS, config, &g), "bad depth");
            }
        }
    }
}

/// A back-face layer that is NaN, infinite, out of range, in front of the
/// surface, at the surface (no thickness) or just behind it: every
/// estimator that takes it keeps its outputs defined.
#[test]
fn bad_and_degenerate_back_face_layers_give_defined_output() {
    let gpu = common::gpu();
    let mut g = SyntheticGBuffer::new(W, H, synthetic::standard_camera(W, H));
    for (i, t) in g.texels.iter_mut().enumerate() {
        t.back_depth = match i % 8 {
            0 => f32::NAN,
            1 => f32::INFINITY,
            2 => f32::NEG_INFINITY,
            3 => -0.5,
            4 => t.depth * 0.5,
            5 => t.depth,
            6 => t.depth + 1e-7,
            _ => 2.0,
        };
    }
    for method in [Method::Ssao, Method::Ssdo] {
        for estimator in [Estimator::Thickness, Estimator::March, Estimator::Bitmask] {
            for scale in [1, 2] {
                let config = Config { scale, estimator, back_faces: true, outputs: Outputs::ALL, ..base(method) };
                assert_defined(&run(gpu, &DEFAULT_VARIANTS, config, &g), &format!("{config:?}"));
            }
        }
    }
}

#[test]
fn isolated_pixel_keeps_its_own_value_through_filter_and_upsampling() {
    // Geometry covering one compute-resolution texel (one pixel at scale 1,
    // a 2x2 block at scale 2) amid background: every neighbour is rejected,
    // and the result is the centre's value.
    let gpu = common::gpu();
    for scale in [1usize, 2] {
        let mut g = SyntheticGBuffer::new(16, 16, synthetic::standard_camera(16, 16));
        let far = g.camera.far_depth();
        let floor = g.texels.iter().position(|t| t.depth != far).unwrap_or_else(|| panic!("no geometry"));
        let (d, n) = (g.texels[floor].depth, g.texels[floor].normal);
        for (i, t) in g.texels.iter_mut().enumerate() {
            let (x, y) = (i % 16, i / 16);
            if x / scale == 8 / scale && y / scale == 8 / scale {
                (t.depth, t.normal) = (d, n);
            } else {
                t.depth = far;
            }
        }
        let out =
            run(gpu, &DEFAULT_VARIANTS, Config { scale: scale as u32, filter_kernel: 9, ..base(Method::Ssao) }, &g);
        assert_defined(&out, "isolated pixel");
        let (raw, occ) = (out.raw.unwrap_or_else(|| panic!()), out.occlusion.unwrap_or_else(|| panic!()));
        let low = 16 / scale;
        let raw_center = raw.data[(8 / scale) * low + 8 / scale];
        for (x, y) in [(8, 8), (8 + scale - 1, 8 + scale - 1)] {
            assert_eq!(occ.data[y * 16 + x], raw_center, "scale {scale}: pixel ({x}, {y}) keeps the centre's value");
        }
    }
}

#[test]
fn filter_does_not_bleed_across_a_depth_step() {
    // Two camera-facing planes: the left half at distance 2, the right half
    // at distance 4. Raw AO on the near plane is exactly 1 (nothing is in
    // front of it); the point estimator shades the far plane by the step,
    // its samples lying behind the near one (march, two radii behind it,
    // rightly would not). The filter must keep the near side at 1 and not
    // pull the far side's shade across the step.
    let gpu = common::gpu();
    let (w, h) = (64usize, 32usize);
    let proj = Mat4::perspective_rh(0.9, w as f32 / h as f32, 0.1, 100.0);
    let camera = synthetic::camera(Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0), proj);
    let mut g = SyntheticGBuffer::new(w as u32, h as u32, camera);
    for (i, t) in g.texels.iter_mut().enumerate() {
        let distance = if i % w < w / 2 { 2.0 } else { 4.0 };
        let clip = proj * glam::Vec4::new(0.0, 0.0, -distance, 1.0);
        t.depth = clip.z / clip.w;
        t.normal = [0.0, 0.0, 1.0, 0.0];
    }
    let config = Config { scale: 1, filter_kernel: 9, radius: 1.0, estimator: Estimator::Point, ..base(Method::Ssao) };
    let out = run(gpu, &DEFAULT_VARIANTS, config, &g);
    let (raw, filtered) = (out.raw.unwrap_or_else(|| panic!()), out.occlusion.unwrap_or_else(|| panic!()));
    let far_side_min = (0..h).map(|y| raw.data[y * w + w / 2]).fold(1.0f32, f32::min);
    assert!(far_side_min < 0.9, "the far side by the step is shaded (raw {far_side_min})");
    for y in 0..h {
        for x in w / 2 - 4..w / 2 {
            let i = y * w + x;
            assert_eq!(raw.data[i], 1.0, "raw AO on the near plane at ({x}, {y})");
            // 1e-5: the rounding of a normalised sum of 81 weights; a far-side
            // weight of even 1e-4 would darken by 5e-5.
            assert!(filtered.data[i] >= 1.0 - 1e-5, "filtered AO at ({x}, {y}) by the step: {}", filtered.data[i]);
        }
    }
}

fn adaptive_extreme(budget: f32) {
    let gpu = common::gpu();
    let g = SyntheticGBuffer::new(W, H, synthetic::standard_camera(W, H));
    let counts = ssgi::SampleSet::new(&[10, 30, 50]).unwrap_or_else(|e| panic!("{e}"));
    for method in [Method::Ssao, Method::Ssdo] {
        for scale in [1, 2, 4] {
            let samples = Samples::Adaptive(ssgi::Adaptive { counts, budget, ..ssgi::Adaptive::default() });
            let config = Config { samples, scale, ..base(method) };
            assert_defined(&run(gpu, &DEFAULT_VARIANTS, config, &g), &format!("{config:?}"));
        }
    }
}

#[test]
fn adaptive_with_every_tile_in_the_lowest_count() {
    adaptive_extreme(10.0);
}
#[test]
fn adaptive_with_every_tile_in_the_highest_count() {
    adaptive_extreme(50.0);
}

/// The fused resolve computes what the paper's separate upsampling and
/// composite compute, at frame sizes that leave partial blocks and tiles at
/// the right and bottom edges: the same lighting within f16 rounding (the
/// separate path stores its upsampled signals in f16 on the way).
#[test]
fn fused_resolve_matches_the_separate_upsampling_and_composite() {
    let gpu = common::gpu();
    for (w, h) in [(3, 7), (97, 61)] {
        let g = SyntheticGBuffer::new(w, h, synthetic::standard_camera(w, h));
        for method in [Method::Ssao, Method::Ssdo] {
            for (scale, upsample_kernel) in [(2, 3), (2, 5), (4, 3)] {
                let config = |outputs| Config { scale, upsample_kernel, outputs, ..base(method) };
                let lit = |outputs| {
                    let out = run(gpu, &DEFAULT_VARIANTS, config(outputs), &g);
                    out.lighting.unwrap_or_else(|| panic!("no lighting"))
                };
                let (separate, fused) = (lit(Outputs::ALL), lit(Outputs::LIGHTING));
                let d = common::max_relative_diff(&separate, &fused);
                assert!(d <= 4e-3, "{w}x{h} {:?}: max relative difference {d}", config(Outputs::LIGHTING));
            }
        }
    }
}

/// What each request of outputs builds: the passes after the filter, and the
/// full-resolution textures.
#[test]
fn only_the_requested_outputs_are_built() {
    let gpu = common::gpu();
    let build = |method, scale, outputs| {
        let config = Config { method, scale, outputs, ..base(method) };
        common::pipeline(gpu, &DEFAULT_VARIANTS, config, (W, H)).unwrap_or_else(|e| panic!("{e}"))
    };
    let tail =
        |p: &ssgi::Pipeline| p.pass_names().into_iter().skip_while(|n| *n != "filter_y").skip(1).collect::<Vec<_>>();
    for method in [Method::Ssao, Method::Ssdo] {
        let all = build(method, 2, Outputs::ALL);
        assert_eq!(tail(&all), ["upsample", "composite"]);
        assert!(all.occlusion().is_some() && all.lighting().is_some());

        let lighting = build(method, 2, Outputs::LIGHTING);
        assert_eq!(tail(&lighting), ["resolve"]);
        assert!(lighting.occlusion().is_none() && lighting.bounce().is_none() && lighting.lighting().is_some());
        assert!(lighting.allocated_bytes() < all.allocated_bytes());

        let signals = build(method, 2, Outputs { occlusion: true, bounce: true, ..Outputs::NONE });
        assert_eq!(tail(&signals), ["upsample"]);
        assert!(signals.lighting().is_none() && signals.occlusion().is_some());

        // Nothing at full resolution: the compute-resolution signal is the result.
        let none = build(method, 2, Outputs::NONE);
        assert!(tail(&none).is_empty(), "{:?}", none.pass_names());
        assert!(none.occlusion().is_none() && none.lighting().is_none());
        let signal = none.signal().unwrap_or_else(|| panic!("no compute-resolution signal"));
        assert_eq!((signal.width(), signal.height()), none.compute_size());
        assert_eq!(none.signal_bounce().is_some(), method == Method::Ssdo);

        // At full resolution there is nothing to upsample: the composite reads the filtered signal.
        let full = build(method, 1, Outputs::LIGHTING);
        assert_eq!(tail(&full), ["composite"]);
    }
}
