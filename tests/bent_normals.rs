//! Bent normals ([`Outputs::bent_normals`]): the GPU's against the CPU
//! reference's at each stage (occlusion, filter, upsampling, each averaging
//! relative to the texels' normals), the occlusion unchanged by asking for
//! them, the bound |bent| ≤ visibility, and the geometry they describe: on
//! the open floor the normal, in front of a wall tilted away from it.

use crate::common;

use common::synthetic::{self, run, SyntheticGBuffer};
use common::{diff, read};
use glam::Vec3;
use ssgi::reference::{self, Frame, Image};
use ssgi::{Config, Method, Outputs, Samples, Target};
use ssgi_tools::frame::SceneFrame;
use ssgi_tools::DEFAULT_VARIANTS;

const BENT: Outputs = Outputs { occlusion: true, bent_normals: true, ..Outputs::NONE };

fn config(method: Method) -> Config {
    Config {
        method,
        samples: Samples::Uniform(20),
        scale: 2,
        filter_kernel: 5,
        upsample_kernel: 3,
        ..Config::default()
    }
}

/// |bent| ≤ the visibility in r at every texel, to f16 rounding: a mean of
/// unit vectors over the open samples; after the filter a fit whose length
/// is held to the visibility; after the upsampling a weighted mean of such
/// (their move onto each pixel's normal changes no length where the
/// neighbours share a normal, as on cornell's walls and blocks).
fn assert_bounded(bent: &Image, what: &str) {
    for (t, v) in bent.data.chunks_exact(4).enumerate() {
        let b = Vec3::new(v[1], v[2], v[3]).length();
        assert!(b <= v[0] + 2e-3, "{what}: texel {t}: |bent| {b} > visibility {}", v[0]);
    }
}

/// SSDO's bent normal between its passes at a reduced scale, kept along and
/// across its texel's normal (common.wgsl's `tangent_bent`: r the component c
/// along the normal n, gba the tangential part t), as the output and the
/// reference keep it: r the visibility (the signal's a), gba t + n c. `normal`
/// is each texel's n: the one the pass that wrote it split along.
fn as_output(tangent: &Image, signal: &Image, normal: impl Fn(usize) -> Vec3) -> Image {
    let mut data = Vec::with_capacity(tangent.data.len());
    for (t, (v, s)) in tangent.data.chunks_exact(4).zip(signal.data.chunks_exact(4)).enumerate() {
        let b = Vec3::new(v[1], v[2], v[3]) + normal(t) * v[0];
        data.extend([s[3], b.x, b.y, b.z]);
    }
    Image { data, ..tangent.clone() }
}

fn check_cornell(method: Method) {
    let gpu = common::gpu();
    let scene = || common::scene("cornell");
    let frame = |outputs| {
        let config = Config { outputs, ..config(method) };
        let f = SceneFrame::sharing(gpu, scene(), config, (64, 48), &gpu.compiled).unwrap_or_else(|e| panic!("{e}"));
        f.render(gpu).unwrap_or_else(|e| panic!("{e}"));
        f
    };
    let (with, without) = (frame(BENT), frame(Outputs::OCCLUSION));
    let p = &with.pipeline;
    let t = |target: Target| read(gpu, p.target(target).unwrap_or_else(|| panic!("no {target:?}")));
    // SSAO packs the bent normal with its visibility; SSDO keeps it apart.
    let (raw_target, x_target, y_target) = match method {
        Method::Ssao => (Target::Raw, Target::FilteredX, Target::Filtered),
        _ => (Target::RawBent, Target::FilteredXBent, Target::FilteredBent),
    };

    // Asking for bent normals leaves the occlusion as it was: SSDO's bit for
    // bit, SSAO's visibility to f16 rounding (packed, it is stored in f16 by
    // the occlusion pass, both filter passes and the upsampling: four
    // roundings of at most 2^-11 below 1).
    let occlusion = t(Target::Occlusion);
    let plain = read(gpu, without.pipeline.occlusion().unwrap_or_else(|| panic!("no occlusion")));
    if method == Method::Ssdo {
        assert_eq!(occlusion, plain, "the occlusion changed with bent normals asked for");
    } else {
        let visibility = Image { channels: 1, data: occlusion.data.chunks_exact(4).map(|v| v[0]).collect(), ..plain };
        let d = diff(&visibility, &plain, 4.0 / 2048.0);
        assert!(d.above == 0.0, "SSAO's visibility moved by up to {} with bent normals asked for", d.max);
    }

    // The occlusion pass against the reference, on the GPU's own low-resolution
    // geometry; a sample on a texel boundary may flip (1/N of a direction), as
    // in gpu_matches_cpu.rs.
    let f = Frame::new(&p.frame_uniforms(&with.camera));
    let (low_depth, low_normals) = (t(Target::LowDepth), t(Target::LowNormals));
    // SSDO's, at this reduced scale, as the output keeps it: the occlusion
    // pass splits along the decoded normals, the filter along the guides'.
    let low_guides = t(Target::LowGuides);
    let output_form = |target: Target, signal: Target, guides: bool| {
        let image = t(target);
        if method == Method::Ssao {
            return image;
        }
        let normals = if guides { &low_guides } else { &low_normals };
        let normal = |texel: usize| {
            let v = &normals.data[4 * texel..4 * texel + 4];
            if guides {
                Vec3::new(v[1], v[2], v[3])
            } else {
                Vec3::new(v[0], v[1], v[2]).try_normalize().unwrap_or(Vec3::Y)
            }
        };
        as_output(&image, &t(signal), normal)
    };
    let raw = output_form(raw_target, Target::Raw, false);
    let d = diff(&reference::bent_normals(&f, &low_depth, &low_normals, 20), &raw, 1e-2);
    eprintln!("{method:?} raw bent: mean {:.2e} max {:.2e} above {:.4}", d.mean, d.max, d.above);
    assert!(d.mean <= 2e-3 && d.above <= 0.02, "{method:?} raw bent: mean {} max {} above {}", d.mean, d.max, d.above);

    // Filter and upsampling: each on the GPU's own input, continuous in it.
    let (between, filtered) =
        (output_form(x_target, Target::FilteredX, true), output_form(y_target, Target::Filtered, true));
    let x = reference::bilateral_bent(&f, &low_depth, &low_normals, &raw, 5, 0);
    let y = reference::bilateral_bent(&f, &low_depth, &low_normals, &between, 5, 1);
    let (depth, normals) = (read(gpu, &with.renderer.gbuffer.depth), read(gpu, &with.renderer.gbuffer.normals));
    let full = read(gpu, p.bent_normals().unwrap_or_else(|| panic!("no bent normals")));
    let up = reference::upsample_bent(&f, &low_depth, &low_normals, &depth, &normals, &filtered, 3, 2);
    for (stage, cpu, gpu_out) in [("filter x", &x, &between), ("filter y", &y, &filtered), ("upsample", &up, &full)] {
        let d = diff(cpu, gpu_out, 4e-3);
        eprintln!("{method:?} {stage} bent: mean {:.2e} max {:.2e}", d.mean, d.max);
        assert!(d.above == 0.0, "{method:?} {stage} bent: max {} mean {}", d.max, d.mean);
    }

    assert_bounded(&raw, "raw");
    assert_bounded(&filtered, "filtered");
    assert_bounded(&full, "full resolution");
}

#[test]
fn ssao_bent_normals_match_the_reference_at_every_stage() {
    check_cornell(Method::Ssao);
}

#[test]
fn ssdo_bent_normals_match_the_reference_at_every_stage() {
    check_cornell(Method::Ssdo);
}

/// The 2D kernel fits the bent normal over both offsets (its own branch of
/// the fit), as the reference does.
#[test]
fn the_2d_filter_fits_the_bent_normal_as_the_reference_does() {
    let gpu = common::gpu();
    let scene = common::scene("cornell");
    let config = Config { outputs: BENT, filter_2d: true, ..config(Method::Ssao) };
    let frame = SceneFrame::sharing(gpu, scene, config, (64, 48), &gpu.compiled).unwrap_or_else(|e| panic!("{e}"));
    frame.render(gpu).unwrap_or_else(|e| panic!("{e}"));
    let p = &frame.pipeline;
    let t = |target: Target| read(gpu, p.target(target).unwrap_or_else(|| panic!("no {target:?}")));
    let f = Frame::new(&p.frame_uniforms(&frame.camera));
    let (low_depth, low_normals, raw, filtered) =
        (t(Target::LowDepth), t(Target::LowNormals), t(Target::Raw), t(Target::Filtered));
    let cpu = reference::bilateral_bent(&f, &low_depth, &low_normals, &raw, 5, 2);
    let d = diff(&cpu, &filtered, 4e-3);
    eprintln!("2D filter bent: mean {:.2e} max {:.2e}", d.mean, d.max);
    assert!(d.above == 0.0, "2D filter bent: max {} mean {}", d.max, d.mean);
    assert_bounded(&filtered, "filtered in 2D");
}

/// The synthetic floor: where nothing is within the radius (1) the bent
/// normal is the normal; just in front of the box's front face (z = 0.6,
/// facing +z) it leans away from the face, towards +z.
#[test]
fn the_bent_normal_is_the_normal_on_open_floor_and_leans_away_from_a_wall() {
    let gpu = common::gpu();
    let (w, h) = (160, 120);
    let g = SyntheticGBuffer::new(w, h, synthetic::standard_camera(w, h));
    let config = Config { outputs: BENT, ..config(Method::Ssao) };
    let out = run(gpu, &DEFAULT_VARIANTS, config, &g);
    let bent = out.bent_normals.unwrap_or_else(|| panic!("no bent normals"));
    let (mut open, mut front) = (Vec::new(), Vec::new());
    for (i, texel) in g.texels.iter().enumerate() {
        let b = Vec3::from_slice(&bent.data[4 * i + 1..4 * i + 4]);
        let p = texel.position;
        if g.is_background(i) || texel.normal[1] < 0.999 || b.length() < 1e-3 {
            continue;
        }
        let dir = b.normalize();
        if p.z > 2.0 && p.x.abs() < 4.0 {
            open.push(dir.angle_between(Vec3::Y).to_degrees());
        } else if p.z > 0.65 && p.z < 0.85 && p.x > 0.5 && p.x < 1.3 {
            front.push(dir);
        }
    }
    assert!(open.len() > 500 && front.len() > 20, "{} open and {} front texels", open.len(), front.len());
    let open_mean = open.iter().sum::<f32>() / open.len() as f32;
    let lean = front.iter().sum::<Vec3>().normalize();
    eprintln!("open floor: mean {open_mean:.2}° from the normal; in front of the box: {lean:?}");
    assert!(open_mean < 3.0, "open floor: the bent normal is {open_mean}° from the normal on average");
    let leaning = lean.angle_between(Vec3::Y).to_degrees();
    assert!(lean.z > 0.0 && leaning > 5.0, "in front of the box the bent normal leans {leaning}° to {lean:?}");
    assert!(lean.x.abs() < lean.z, "in front of the box the bent normal leans sideways: {lean:?}");
}
