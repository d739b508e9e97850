//! The GPU passes against the CPU reference (`ssgi::reference`) on 64×48
//! frames of every scene. Each pass is checked in isolation: the CPU runs on
//! the GPU's own input to that pass, read back.

use crate::common;

use common::{diff, max_relative_diff, read};
use glam::Vec4;
use ssgi::reference::{self, Ambient, Frame};
use ssgi::{Config, Method, Outputs, Samples, Target};
use ssgi_tools::frame::SceneFrame;

const W: u32 = 64;
const H: u32 = 48;

fn check_scene(name: &str, method: Method, filter_2d: bool, upsample_kernel: u32) {
    let gpu = common::gpu();
    let scene = common::scene(name);
    let config = Config {
        method,
        samples: Samples::Uniform(20),
        scale: 2,
        filter_kernel: 5,
        upsample_kernel,
        filter_2d,
        ..Config::default()
    };
    let frame = SceneFrame::sharing(gpu, scene, config, (W, H), &gpu.compiled).unwrap_or_else(|e| panic!("{e}"));
    frame.render(gpu).unwrap_or_else(|e| panic!("{e}"));
    let p = &frame.pipeline;
    let f = Frame::new(&p.frame_uniforms(&frame.camera));
    let t = |target: Target| read(gpu, p.target(target).unwrap_or_else(|| panic!("no {target:?}")));
    let g = &frame.renderer.gbuffer;
    let (depth, normals, direct) = (read(gpu, &g.depth), read(gpu, &g.normals), read(gpu, &g.direct));
    let albedo = read(gpu, &g.albedo);
    let (low_depth, low_normals) = (t(Target::LowDepth), t(Target::LowNormals));
    let covered = low_depth.data.iter().filter(|&&d| d < 1.0).count();
    assert!(covered > 100, "{name}: only {covered} covered texels");

    // Downsampling picks texels: exact.
    let (cpu_depth, cpu_normals) = reference::downsample(&f, &depth, &normals, 2);
    assert_eq!(cpu_depth, low_depth, "{name}: downsampled depth");
    assert_eq!(cpu_normals, low_normals, "{name}: downsampled normals");

    // Occlusion: a sample whose projection lands on a texel boundary may read
    // a neighbouring depth on one side and not the other; one such flip moves
    // a pixel by at most 1/N (0.05 at 20 samples). Tolerance: mean |Δ| ≤ 2e-3
    // and ≤ 2 % of texels off by more than 1e-2 (f16 storage and transcendental
    // rounding stay below 1e-3).
    let (raw, signals, background): (Vec<_>, _, Vec<Vec4>) = match method {
        Method::Ssao => {
            let cpu = reference::ssao(&f, &low_depth, &low_normals, 20);
            (vec![(cpu, t(Target::Raw))], vec![t(Target::Raw)], vec![Vec4::new(1.0, 0.0, 0.0, 1.0)])
        }
        _ => {
            let (vis, bounce) = reference::ssdo(&f, &low_depth, &low_normals, &direct, 20);
            let gpu_raw = vec![t(Target::Raw), t(Target::RawBounce)];
            (
                vec![(vis, gpu_raw[0].clone()), (bounce, gpu_raw[1].clone())],
                gpu_raw,
                vec![Vec4::new(0.0, 0.0, 0.0, 1.0), Vec4::ZERO],
            )
        }
    };
    for (i, (cpu, gpu_img)) in raw.iter().enumerate() {
        let d = diff(cpu, gpu_img, 1e-2);
        eprintln!("{name} {method:?} occlusion {i}: mean {:.2e} max {:.2e} above {:.4}", d.mean, d.max, d.above);
        assert!(
            d.mean <= 2e-3 && d.above <= 0.02,
            "{name} {method:?} occlusion output {i}: mean {} max {} above {}",
            d.mean,
            d.max,
            d.above
        );
    }

    // Filter and upsampling are continuous in their inputs: 2e-3 everywhere
    // (f16 outputs for SSDO: 1e-3 relative at values up to ~2).
    // The separable filter, each pass on the GPU's own input to it.
    let pair = |a: Target, b: Target| match method {
        Method::Ssao => vec![t(a)],
        _ => vec![t(a), t(b)],
    };
    let filtered_gpu = pair(Target::Filtered, Target::FilteredBounce);
    let refs: Vec<_> = signals.iter().collect();
    let checks = if filter_2d {
        vec![("filter 2D", reference::bilateral(&f, &low_depth, &low_normals, &refs, 5, 2), filtered_gpu.clone())]
    } else {
        let between_gpu = pair(Target::FilteredX, Target::FilteredXBounce);
        let between_cpu = reference::bilateral(&f, &low_depth, &low_normals, &refs, 5, 0);
        let between_refs: Vec<_> = between_gpu.iter().collect();
        let filtered_cpu = reference::bilateral(&f, &low_depth, &low_normals, &between_refs, 5, 1);
        vec![("filter x", between_cpu, between_gpu), ("filter y", filtered_cpu, filtered_gpu.clone())]
    };
    for (pass, cpu, gpu_out) in &checks {
        for (c, g) in cpu.iter().zip(gpu_out.iter()) {
            let d = diff(c, g, 4e-3);
            eprintln!("{name} {method:?} {pass}: mean {:.2e} max {:.2e}", d.mean, d.max);
            assert!(d.above == 0.0, "{name} {method:?} {pass}: max {} mean {}", d.max, d.mean);
        }
    }
    let out_gpu: Vec<_> = match method {
        Method::Ssao => vec![t(Target::Occlusion)],
        _ => vec![t(Target::Occlusion), t(Target::Bounce)],
    };
    let frefs: Vec<_> = filtered_gpu.iter().collect();
    let out_cpu =
        reference::upsample(&f, &low_depth, &low_normals, &depth, &normals, &frefs, &background, upsample_kernel, 2);
    for (c, g) in out_cpu.iter().zip(&out_gpu) {
        let d = diff(c, g, 4e-3);
        eprintln!("{name} {method:?} filter/upsample: mean {:.2e} max {:.2e}", d.mean, d.max);
        assert!(d.above == 0.0, "{name} {method:?} upsample: max {} mean {}", d.max, d.mean);
    }

    // The paper's separate composite, on the GPU's own upsampled outputs,
    // and the fused resolve (the lighting alone) of the same frame, which is
    // the composite of the upsampling of the GPU's own filtered signals.
    // Lighting is stored as f16: within 4e-3 relative to max(1, value).
    fn ambient(method: Method, out: &[ssgi::reference::Image]) -> Ambient<'_> {
        match method {
            Method::Ssao => Ambient::Ssao { visibility: &out[0] },
            _ => Ambient::Ssdo { occlusion: &out[0], bounce: &out[1] },
        }
    }
    let composite_cpu = reference::composite(&f, &depth, &normals, &albedo, &direct, ambient(method, &out_gpu));
    let separate = t(Target::Lighting);
    let d = max_relative_diff(&composite_cpu, &separate);
    eprintln!("{name} {method:?} composite: max relative {d:.2e}");
    assert!(d <= 4e-3, "{name} {method:?} composite: max relative difference {d}");

    let fused_frame = SceneFrame::sharing(
        gpu,
        common::scene(name),
        Config { outputs: Outputs::LIGHTING, ..config },
        (W, H),
        &gpu.compiled,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    fused_frame.render(gpu).unwrap_or_else(|e| panic!("{e}"));
    let fp = &fused_frame.pipeline;
    assert!(fp.pass_names().contains(&"resolve") && fp.occlusion().is_none(), "{:?}", fp.pass_names());
    // The fused frame keeps SSDO's environment and bounce summed in one signal.
    let fused_signal = read(gpu, fp.signal().unwrap_or_else(|| panic!("no signal")));
    assert!(fp.signal_bounce().is_none(), "the lighting alone keeps no separate bounce");
    let up_cpu = reference::upsample(
        &f,
        &low_depth,
        &low_normals,
        &depth,
        &normals,
        &[&fused_signal],
        &background,
        upsample_kernel,
        2,
    );
    let fused_cpu = match method {
        Method::Ssao => {
            reference::composite(&f, &depth, &normals, &albedo, &direct, Ambient::Ssao { visibility: &up_cpu[0] })
        }
        _ => {
            // Its occlusion pass: the two-signal pass's outputs summed.
            let summed_gpu = read(gpu, fp.target(Target::Raw).unwrap_or_else(|| panic!("no raw signal")));
            let (vis, bounce) = (&raw[0].0, &raw[1].0);
            let mut summed_cpu = vis.clone();
            for (i, v) in summed_cpu.data.iter_mut().enumerate() {
                if i % 4 != 3 {
                    *v += bounce.data[i];
                }
            }
            let d = diff(&summed_cpu, &summed_gpu, 1e-2);
            eprintln!("{name} summed occlusion: mean {:.2e} max {:.2e} above {:.4}", d.mean, d.max, d.above);
            assert!(d.mean <= 2e-3 && d.above <= 0.02, "{name} summed occlusion: mean {} above {}", d.mean, d.above);
            reference::composite(&f, &depth, &normals, &albedo, &direct, Ambient::SsdoSummed { ambient: &up_cpu[0] })
        }
    };
    let fused = read(gpu, fp.lighting().unwrap_or_else(|| panic!("no lighting")));
    let d = max_relative_diff(&fused_cpu, &fused);
    eprintln!("{name} {method:?} fused resolve: max relative {d:.2e}");
    assert!(d <= 4e-3, "{name} {method:?} fused resolve: max relative difference {d}");

    // The in-app resolve of the same frame: the app's lighting pass with the
    // module (tools/src/lighting), against the same CPU lighting.
    let scene = common::scene(name);
    let app_config = Config { outputs: Outputs::AMBIENT, ..config };
    let app_frame =
        SceneFrame::sharing(gpu, scene, app_config, (W, H), &gpu.compiled).unwrap_or_else(|e| panic!("{e}"));
    app_frame.render(gpu).unwrap_or_else(|e| panic!("{e}"));
    let in_app = read(gpu, app_frame.app_lighting().unwrap_or_else(|| panic!("no app lighting")));
    let d = max_relative_diff(&fused_cpu, &in_app);
    eprintln!("{name} {method:?} in-app resolve: max relative {d:.2e}");
    assert!(d <= 4e-3, "{name} {method:?} in-app resolve: max relative difference {d}");
}

#[test]
fn dragon_ssao() {
    check_scene("dragon", Method::Ssao, false, 3);
}
#[test]
fn dragon_ssdo() {
    check_scene("dragon", Method::Ssdo, false, 3);
}
#[test]
fn buddha_ssao() {
    check_scene("buddha", Method::Ssao, false, 3);
}
#[test]
fn buddha_ssdo() {
    check_scene("buddha", Method::Ssdo, false, 3);
}
#[test]
fn cornell_ssao() {
    check_scene("cornell", Method::Ssao, false, 3);
}
#[test]
fn cornell_ssdo() {
    check_scene("cornell", Method::Ssdo, false, 3);
}
#[test]
fn boxes_ssao() {
    check_scene("boxes", Method::Ssao, false, 3);
}
#[test]
fn boxes_ssdo() {
    check_scene("boxes", Method::Ssdo, false, 3);
}
#[test]
fn dragon_ssao_filter_2d() {
    check_scene("dragon", Method::Ssao, true, 3);
}
#[test]
fn cornell_ssdo_filter_2d() {
    check_scene("cornell", Method::Ssdo, true, 3);
}
#[test]
fn dragon_ssao_bilinear_upsampling() {
    check_scene("dragon", Method::Ssao, false, 2);
}
#[test]
fn cornell_ssdo_bilinear_upsampling() {
    check_scene("cornell", Method::Ssdo, false, 2);
}
