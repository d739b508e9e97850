//! The back-face layer (`Config::back_faces`, `Inputs::back_depth`): the
//! scene renderer's layer of a real scene, its downsampling and each
//! estimator that takes it against the CPU reference, SSAO and SSDO, at
//! half and at full resolution; and the configurations it refuses, by name.

use crate::common;

use common::read;
use ssgi::reference::{self, Frame};
use ssgi::{Config, Error, Estimator, Method, Outputs, Samples, Target};
use ssgi_tools::frame::SceneFrame;
use ssgi_tools::DEFAULT_VARIANTS;

const W: u32 = 64;
const H: u32 = 48;

/// The raw occlusion outputs of the GPU with the layer and of the reference
/// given the same layer, at `scale`: (what, mean |Δ|, fraction above 1e-2).
/// At scale 2 the downsampled layer is checked against the reference's first.
fn raw_outputs(name: &str, method: Method, estimator: Estimator, scale: u32) -> Vec<(String, f32, f32)> {
    let gpu = common::gpu();
    let scene = common::scene(name);
    let config = Config {
        method,
        estimator,
        back_faces: true,
        samples: Samples::Uniform(20),
        scale,
        filter_kernel: 1,
        outputs: Outputs::OCCLUSION,
        ..Config::default()
    };
    let frame = SceneFrame::sharing(gpu, scene, config, (W, H), &gpu.compiled).unwrap_or_else(|e| panic!("{e}"));
    frame.render(gpu).unwrap_or_else(|e| panic!("{e}"));
    let p = &frame.pipeline;
    let f = Frame::new(&p.frame_uniforms(&frame.camera)).with_estimator(estimator).with_back_faces(true);
    let t = |target: Target| read(gpu, p.target(target).unwrap_or_else(|| panic!("no {target:?}")));
    let g = &frame.renderer.gbuffer;
    let back = g.back_depth.as_ref().unwrap_or_else(|| panic!("the renderer drew no back-face layer"));
    let (full_depth, full_back) = (read(gpu, &g.depth), read(gpu, &back.0));
    // The layer lies behind the visible surface where it shows a back, but
    // for a mesh's holes: through the dragon's, the G-buffer (back faces
    // culled) shows what lies behind, the layer the inside (2 texels of 812
    // at this size), where the estimators keep the assumed thickness.
    let covered = full_depth.data.iter().zip(&full_back.data).filter(|(d, _)| **d < 1.0);
    let (shown, behind) =
        covered.fold((0, 0), |(s, b), (d, k)| (s + usize::from(*k < 1.0), b + usize::from(*k < 1.0 && k >= d)));
    assert!(shown > 0 && behind * 100 >= shown * 99, "{name}: {behind} of {shown} back-face texels behind the front");
    // The depth and each texel's thickness, as the occlusion pass reads them.
    let full = reference::back_layer(&full_depth, &full_back);
    let (low_depth, _) = reference::downsample(&f, &full, &read(gpu, &g.normals), scale);
    let depth = t(Target::LowDepth);
    assert_eq!((depth.width, depth.height, depth.channels), (low_depth.width, low_depth.height, 2));
    let off = low_depth.data.iter().zip(&depth.data).filter(|(c, g)| (*c - *g).abs() > 1e-5 * c.abs().max(1.0)).count();
    assert_eq!(off, 0, "{name} 1/{scale}: {off} packed values differ from the reference's");
    let normals = if scale > 1 { t(Target::LowNormals) } else { read(gpu, &g.normals) };
    // Unfiltered: at full resolution the occlusion pass writes the outputs themselves.
    let (raw, raw_bounce) =
        if scale > 1 { (Target::Raw, Target::RawBounce) } else { (Target::Occlusion, Target::Bounce) };
    let pairs = match method {
        Method::Ssao => vec![("visibility", reference::ssao(&f, &depth, &normals, 20), t(raw))],
        _ => {
            let direct = read(gpu, &g.direct);
            let (vis, bounce) = reference::ssdo(&f, &depth, &normals, &direct, 20);
            vec![("visibility", vis, t(raw)), ("bounce", bounce, t(raw_bounce))]
        }
    };
    common::compare_outputs(&format!("{name} {method:?} {estimator:?} 1/{scale}"), pairs)
}

/// tests/estimators.rs' tolerance: mean |Δ| ≤ 2e-3, ≤ 2 % of texels off by more than 1e-2.
fn check(name: &str, method: Method, estimator: Estimator, scale: u32) {
    for (what, mean, above) in raw_outputs(name, method, estimator, scale) {
        assert!(mean <= 2e-3 && above <= 0.02, "{name} {method:?} {estimator:?} {what}: mean {mean} above {above}");
    }
}

#[test]
fn ssao_with_the_layer_matches_the_reference() {
    for estimator in [Estimator::Thickness, Estimator::March, Estimator::Bitmask] {
        check("boxes", Method::Ssao, estimator, 2);
    }
    check("buddha", Method::Ssao, Estimator::March, 1);
}

#[test]
fn ssdo_with_the_layer_matches_the_reference() {
    for estimator in [Estimator::Thickness, Estimator::March, Estimator::Bitmask] {
        check("dragon", Method::Ssdo, estimator, 2);
    }
    check("cornell", Method::Ssdo, Estimator::March, 1);
}

/// What the layer cannot be combined with is refused by name, before any
/// variant is looked up; a grid without it, and a frame without the input,
/// say what to add.
#[test]
fn what_the_layer_needs_is_named() {
    let on = Config { back_faces: true, ..Config::default() };
    let refused = |config: Config, word: &str| {
        let Err(err) = config.validate(&DEFAULT_VARIANTS) else { panic!("{config:?} was accepted") };
        assert!(matches!(err, Error::InvalidConfig { field: "back_faces", .. }), "{err}");
        assert!(err.to_string().contains(word), "{err}");
    };
    refused(Config { estimator: Estimator::Point, ..on }, "point");
    refused(Config { estimator: Estimator::Reach, ..on }, "reach");
    refused(Config { temporal: Some(ssgi::Temporal::default()), ..on }, "temporal");
    refused(Config { outputs: Outputs { bent_normals: true, ..Outputs::OCCLUSION }, ..on }, "bent");

    static WITHOUT: ssgi::Registry = ssgi::variants! { method: [ssao], samples: [10], scale: [1] };
    let config = Config { method: Method::Ssao, scale: 1, filter_kernel: 1, ..on };
    let Err(err) = config.validate(&WITHOUT) else { panic!("back faces in a grid without them were accepted") };
    assert!(matches!(err, Error::NotInGrid { field: "back_faces", .. }), "{err}");
    assert!(err.to_string().contains("back_faces: true"), "{err}");

    // The input is checked when the pipeline is made: a missing layer is named.
    let gpu = common::gpu();
    static WITH: ssgi::Registry = ssgi::variants! { method: [ssao], samples: [10], scale: [1], back_faces: true };
    let view = |format| {
        ssgi::gpu::texture_2d(&gpu.device, "input", (W, H), format, wgpu::TextureUsages::TEXTURE_BINDING)
            .create_view(&Default::default())
    };
    let (depth, normals) = (view(wgpu::TextureFormat::R32Float), view(wgpu::TextureFormat::Rgba16Float));
    let inputs = ssgi::Inputs {
        depth: &depth,
        normals: &normals,
        albedo: None,
        direct_light: None,
        motion: None,
        back_depth: None,
        camera: common::synthetic::standard_camera(W, H),
        frame: 0,
    };
    let config = Config { outputs: Outputs::OCCLUSION, ..config };
    let Err(err) = ssgi::Pipeline::new(&gpu.device, &gpu.queue, &WITH, config, &inputs) else {
        panic!("a pipeline with back faces and no layer was made")
    };
    assert!(matches!(err, Error::MissingInput { input: "back_depth", .. }), "{err}");
    assert!(err.to_string().contains("back_faces"), "{err}");
}
