//! Temporal accumulation on the synthetic G-buffer (lavapipe): five frames
//! of 10 samples are the 50-sample estimate, an unchanged camera reprojects
//! exactly, a depth step uncovered by a moving camera is rejected, the GPU
//! pass matches the CPU reference, and the extremes stay finite.

use crate::common;

use common::synthetic::{self, SyntheticGBuffer, Uploaded};
use common::{diff, gpu, read, TestGpu};
use glam::Vec3;
use ssgi::passes::temporal_uniforms;
use ssgi::reference::{self, Frame, Geometry, History, Image};
use ssgi::{Camera, Config, Gpu, Inputs, Method, Outputs, Pipeline, Samples, Target, Temporal};

static GRID: ssgi::Registry = ssgi::variants! {
    method: [ssao, ssdo],
    samples: [10, 20, 50],
    filter_kernel: [5],
    upsample_kernel: [3],
    scale: [1, 2],
    adaptive: true,
    generic: true,
    temporal: true,
};

const W: u32 = 160;
const H: u32 = 120;

fn orbit_camera(degrees: f32) -> Camera {
    let base = synthetic::standard_camera(W, H);
    let target = Vec3::new(0.0, 0.6, 0.0);
    let eye = glam::Quat::from_rotation_y(degrees.to_radians()) * (Vec3::new(0.5, 2.0, 5.0) - target) + target;
    synthetic::camera(eye, target, base.proj)
}

fn config(method: Method, samples: u32, scale: u32, filter_kernel: u32) -> Config {
    Config {
        method,
        samples: Samples::Uniform(samples),
        scale,
        filter_kernel,
        outputs: Outputs::OCCLUSION,
        temporal: Some(Temporal::default()),
        ..Config::default()
    }
}

/// A G-buffer per camera, uploaded, and one pipeline that renders them in turn.
struct Sequence {
    frames: Vec<(SyntheticGBuffer, Uploaded)>,
    pipeline: Pipeline,
}

impl Sequence {
    fn new(gpu: &TestGpu, config: Config, cameras: &[Camera]) -> Sequence {
        Self::with_motion(gpu, config, cameras, None)
    }

    fn with_motion(gpu: &TestGpu, config: Config, cameras: &[Camera], motion: Option<&wgpu::TextureView>) -> Sequence {
        let gbuffers = cameras.iter().map(|&c| SyntheticGBuffer::new(W, H, c)).collect();
        Self::of(gpu, config, gbuffers, motion)
    }

    /// A sequence of the G-buffers `gbuffers`, each with its own camera.
    fn of(
        gpu: &TestGpu,
        config: Config,
        gbuffers: Vec<SyntheticGBuffer>,
        motion: Option<&wgpu::TextureView>,
    ) -> Sequence {
        let frames: Vec<_> = gbuffers
            .into_iter()
            .map(|g| {
                let up = g.upload(gpu);
                (g, up)
            })
            .collect();
        let inputs = Inputs { motion, ..frames[0].1.inputs(frames[0].0.camera) };
        let pipeline = gpu.pipeline(&GRID, config, &inputs).unwrap_or_else(|e| panic!("{e}"));
        Sequence { frames, pipeline }
    }

    fn inputs(&self, i: usize, frame: u32) -> Inputs<'_> {
        let (g, up) = &self.frames[i];
        Inputs { frame, ..up.inputs(g.camera) }
    }

    /// Renders G-buffer `i` as frame `frame` and waits.
    fn render(&self, gpu: &Gpu, i: usize, frame: u32) {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        self.pipeline.encode(&mut encoder, &self.inputs(i, frame)).unwrap_or_else(|e| panic!("{e}"));
        gpu.queue.submit([encoder.finish()]);
        gpu.finish().unwrap_or_else(|e| panic!("frame {frame}: {e}"));
    }

    fn current(&self, gpu: &Gpu, t: Target) -> Image {
        read(gpu, self.pipeline.target(t).unwrap_or_else(|| panic!("no {t:?}")))
    }

    fn previous(&self, gpu: &Gpu, t: Target) -> Image {
        read(gpu, self.pipeline.previous_target(t).unwrap_or_else(|| panic!("no history of {t:?}")))
    }

    /// History lengths (frames) of this frame's pixels.
    fn lengths(&self, gpu: &Gpu) -> Vec<f32> {
        self.current(gpu, Target::HistoryGeometry).data.chunks_exact(4).map(|g| g[0]).collect()
    }
}

fn assert_finite(image: &Image, what: &str) {
    for (i, v) in image.data.iter().enumerate() {
        assert!(v.is_finite(), "{what}: value {i} is {v}");
    }
}

#[test]
fn five_static_frames_of_10_samples_are_the_50_sample_estimate() {
    let gpu = gpu();
    let camera = synthetic::standard_camera(W, H);
    // Scale 1 without a filter: the accumulation writes the occlusion output.
    let seq = Sequence::new(gpu, config(Method::Ssao, 10, 1, 1), &[camera]);
    let mut raws: Vec<Image> = Vec::new();
    for frame in 0..5u32 {
        seq.render(gpu, 0, frame);
        raws.push(seq.current(gpu, Target::Raw));
        let accumulated = seq.current(gpu, Target::Occlusion);
        // The identity reprojection reads each pixel's own history texel with
        // weight 1: the output is the exact mean of the frames so far.
        let mut mean = raws[0].clone();
        for (i, v) in mean.data.iter_mut().enumerate() {
            *v = raws.iter().map(|r| r.data[i]).sum::<f32>() / raws.len() as f32;
        }
        let d = diff(&mean, &accumulated, 1e-6);
        assert!(d.max < 2e-6, "frame {frame}: accumulation differs from the mean of the frames by {}", d.max);
        let lengths = seq.lengths(gpu);
        for (i, &l) in lengths.iter().enumerate() {
            let g = &seq.frames[0].0;
            let expected = if g.is_background(i) { 0.0 } else { (frame + 1) as f32 };
            assert_eq!(l, expected, "frame {frame}, pixel {i}: history length");
        }
    }
    // The five subsets together are the first 50 Halton samples.
    let uniform50 = common::synthetic::run(
        gpu,
        &GRID,
        Config { samples: Samples::Uniform(50), temporal: None, ..config(Method::Ssao, 10, 1, 1) },
        &seq.frames[0].0,
    );
    let converged = uniform50.occlusion.unwrap_or_else(|| panic!("no occlusion"));
    let d = diff(&converged, &seq.current(gpu, Target::Occlusion), 1e-5);
    assert!(d.max < 1e-5, "5 × 10 samples vs 50 samples: max difference {}", d.max);
    // and differ from one frame of 10 (the test would pass vacuously otherwise).
    assert!(diff(&converged, &raws[0], 1e-3).above > 0.1, "10 and 50 samples agree: a vacuous scene");
}

#[test]
fn a_static_view_at_half_resolution_reprojects_each_texel_onto_itself_through_the_guides() {
    let gpu = gpu();
    let camera = synthetic::standard_camera(W, H);
    // The world position comes from the guides' view distance (through the
    // depth it inverts to): it must still land on its own texel, weight 1.
    for method in [Method::Ssao, Method::Ssdo] {
        let config = config(method, 10, 2, 1);
        let temporal =
            common::plan(&GRID, &config).passes().iter().find(|p| p.name == "temporal").map(|p| p.variant.name);
        assert!(temporal.is_some_and(|k| k.ends_with("_guides")), "{method:?}: temporal pass {temporal:?}");
        let seq = Sequence::new(gpu, config, &[camera]);
        let mut raws: Vec<Image> = Vec::new();
        for frame in 0..5u32 {
            seq.render(gpu, 0, frame);
            raws.push(seq.current(gpu, Target::Raw));
            let mut mean = raws[0].clone();
            for (i, v) in mean.data.iter_mut().enumerate() {
                *v = raws.iter().map(|r| r.data[i]).sum::<f32>() / raws.len() as f32;
            }
            let d = diff(&mean, &seq.current(gpu, Target::Accumulated), 1e-6);
            assert!(d.max < 4e-6, "{method:?} frame {frame}: accumulation differs from the mean by {}", d.max);
            let guides = seq.current(gpu, Target::LowGuides);
            let surfaces = guides.data.chunks_exact(4).filter(|g| g[0] > 0.0).count();
            assert!(surfaces * 2 > guides.data.len() / 4, "{method:?}: a scene of mostly background");
            for (i, &l) in seq.lengths(gpu).iter().enumerate() {
                let expected = if guides.data[i * 4] > 0.0 { (frame + 1) as f32 } else { 0.0 };
                assert_eq!(l, expected, "{method:?} frame {frame}, texel {i}: history length");
            }
        }
    }
}

#[test]
fn the_generic_shader_takes_the_same_subsets() {
    let gpu = gpu();
    let camera = synthetic::standard_camera(W, H);
    let specialised = Sequence::new(gpu, config(Method::Ssao, 10, 1, 1), &[camera]);
    let generic =
        Sequence::new(gpu, Config { shader: ssgi::Shader::Generic, ..config(Method::Ssao, 10, 1, 1) }, &[camera]);
    for frame in 0..3 {
        specialised.render(gpu, 0, frame);
        generic.render(gpu, 0, frame);
        let d = diff(&specialised.current(gpu, Target::Occlusion), &generic.current(gpu, Target::Occlusion), 1e-5);
        assert!(d.max < 1e-5, "frame {frame}: generic vs specialised {}", d.max);
    }
}

/// The disocclusion test, independent of the pass: a pixel of frame 1 is
/// *disoccluded* when its surface point was hidden in frame 0 at every
/// texel around where it reprojects (frame 0 saw something nearer there),
/// and *stable* when every texel around it saw the same surface (view
/// distance within 2 %, same normal).
fn classify(frame0: &SyntheticGBuffer, frame1: &SyntheticGBuffer) -> (Vec<usize>, Vec<usize>) {
    let vp0 = frame0.camera.proj * frame0.camera.view;
    let inv1 = (frame1.camera.proj * frame1.camera.view).inverse();
    let (mut disoccluded, mut stable) = (Vec::new(), Vec::new());
    let distance0 = |x: i32, y: i32| -> Option<(f32, [f32; 4])> {
        if x < 0 || y < 0 || x >= W as i32 || y >= H as i32 {
            return None;
        }
        let t = &frame0.texels[(y as u32 * W + x as u32) as usize];
        if t.depth == frame0.camera.far_depth() {
            return None;
        }
        let ndc = glam::Vec4::new(
            (x as f32 + 0.5) / W as f32 * 2.0 - 1.0,
            1.0 - (y as f32 + 0.5) / H as f32 * 2.0,
            t.depth,
            1.0,
        );
        let clip = frame0.camera.proj.inverse() * ndc;
        Some((-(clip.z / clip.w), t.normal))
    };
    for y in 0..H {
        for x in 0..W {
            let i = (y * W + x) as usize;
            if frame1.is_background(i) {
                continue;
            }
            let t = &frame1.texels[i];
            let ndc = glam::Vec4::new(
                (x as f32 + 0.5) / W as f32 * 2.0 - 1.0,
                1.0 - (y as f32 + 0.5) / H as f32 * 2.0,
                t.depth,
                1.0,
            );
            let p = inv1 * ndc;
            let p = p.truncate() / p.w;
            let clip = vp0 * p.extend(1.0);
            let (px, py) = ((0.5 + 0.5 * clip.x / clip.w) * W as f32, (0.5 - 0.5 * clip.y / clip.w) * H as f32);
            let (cx, cy) = (px.floor() as i32, py.floor() as i32);
            let around: Vec<_> = (-1..=1).flat_map(|dy| (-1..=1).map(move |dx| (cx + dx, cy + dy))).collect();
            let seen: Vec<_> = around.iter().map(|&(ax, ay)| distance0(ax, ay)).collect();
            if seen.iter().all(|s| s.is_some_and(|(d, _)| d < clip.w * 0.8)) {
                disoccluded.push(i);
            } else if seen.iter().all(|s| s.is_some_and(|(d, n)| (d - clip.w).abs() < 0.02 * clip.w && n == t.normal)) {
                stable.push(i);
            }
        }
    }
    (disoccluded, stable)
}

#[test]
fn a_depth_step_uncovered_by_a_moving_camera_is_rejected() {
    let gpu = gpu();
    let base = synthetic::standard_camera(W, H);
    // A sideways step uncovers the floor behind the box's left side.
    let moved = synthetic::camera(Vec3::new(-0.3, 2.0, 5.0), Vec3::new(-0.8, 0.6, 0.0), base.proj);
    for method in [Method::Ssao, Method::Ssdo] {
        // The view's turn would cap the history too: this test is of the rejection alone.
        let unlimited = Temporal { view_angle: f32::INFINITY, ..Temporal::default() };
        let seq = Sequence::new(gpu, Config { temporal: Some(unlimited), ..config(method, 10, 1, 5) }, &[base, moved]);
        let (disoccluded, stable) = classify(&seq.frames[0].0, &seq.frames[1].0);
        assert!(
            disoccluded.len() > 100 && stable.len() > 5000,
            "{} disoccluded, {} stable",
            disoccluded.len(),
            stable.len()
        );
        seq.render(gpu, 0, 0);
        seq.render(gpu, 1, 1);
        let lengths = seq.lengths(gpu);
        let kept: Vec<_> = disoccluded.iter().filter(|&&i| lengths[i] != 1.0).collect();
        assert!(
            kept.is_empty(),
            "{method:?}: {} of {} disoccluded pixels kept their history",
            kept.len(),
            disoccluded.len()
        );
        let lost = stable.iter().filter(|&&i| lengths[i] != 2.0).count();
        assert!(lost * 100 < stable.len(), "{method:?}: {lost} of {} stable pixels lost their history", stable.len());
    }
}

/// The reference's view of frame `i` of `seq`, just rendered: the
/// accumulation computed on the CPU from what the GPU pass read.
fn reference_of(
    gpu: &Gpu,
    seq: &Sequence,
    previous_camera: &Camera,
    frame: u32,
    motion: Option<&Image>,
) -> (Vec<Image>, Image) {
    let p = &seq.pipeline;
    let camera = &seq.frames[(frame as usize).min(seq.frames.len() - 1)].0.camera;
    let f = Frame::new(&p.frame_uniforms(camera));
    let t = temporal_uniforms(&p.config().temporal.unwrap_or_default(), Some(previous_camera), camera);
    // At a reduced scale the pass reads the downsampling's packed guides.
    let (guides, depth, normals);
    let geometry_in = if p.config().scale > 1 {
        guides = seq.current(gpu, Target::LowGuides);
        Geometry::Guides(&guides)
    } else {
        let g = &seq.frames[frame as usize].0;
        depth = Image { width: W, height: H, channels: 1, data: g.texels.iter().map(|t| t.depth).collect() };
        normals = Image { width: W, height: H, channels: 4, data: g.texels.iter().flat_map(|t| t.normal).collect() };
        Geometry::Depth { depth: &depth, normals: &normals }
    };
    let separate = p.config().method == Method::Ssdo;
    let mut current = vec![seq.current(gpu, Target::Raw)];
    let mut history = vec![seq.previous(gpu, Target::Accumulated)];
    if separate {
        current.push(seq.current(gpu, Target::RawBounce));
        history.push(seq.previous(gpu, Target::AccumulatedBounce));
    }
    let geometry = seq.previous(gpu, Target::HistoryGeometry);
    let history = History { signals: history.iter().collect(), geometry: &geometry };
    let gradient = p.config().runs_gradient().then(|| seq.current(gpu, Target::Gradient));
    reference::temporal(&f, &t, &geometry_in, &current.iter().collect::<Vec<_>>(), &history, motion, gradient.as_ref())
}

#[test]
fn the_gpu_pass_matches_the_cpu_reference_on_an_orbit() {
    let gpu = gpu();
    let cameras: Vec<Camera> = (0..3).map(|k| orbit_camera(4.0 * k as f32)).collect();
    // A view angle of 12° over 4° turns: a cap of about 3 frames, reached at
    // frame 2, so that some pixels are capped by the turn and some not.
    // With the temporal gradient, the reference caps by the GPU's λ.
    let turning = Temporal { view_angle: 12.0, ..Temporal::default() };
    let cases = [(Method::Ssdo, 2, 0.0), (Method::Ssao, 1, 0.0), (Method::Ssdo, 2, 2.0), (Method::Ssao, 1, 2.0)];
    for (method, scale, gradient) in cases {
        let temporal = Some(Temporal { gradient, ..turning });
        let seq = Sequence::new(gpu, Config { temporal, ..config(method, 10, scale, 5) }, &cameras);
        for frame in 0..3u32 {
            seq.render(gpu, frame as usize, frame);
        }
        let (signals, geometry) = reference_of(gpu, &seq, &cameras[1], 2, None);
        let gpu_geometry = seq.current(gpu, Target::HistoryGeometry);
        // A rejection on the edge of a threshold may fall either way in f32.
        let lengths = |g: &Image| g.data.chunks_exact(4).map(|v| v[0]).collect::<Vec<_>>();
        let (a, b) = (lengths(&geometry), lengths(&gpu_geometry));
        let differing: Vec<usize> = (0..a.len()).filter(|&i| (a[i] - b[i]).abs() > 1e-3).collect();
        assert!(
            differing.len() * 1000 < a.len(),
            "{method:?}: {} of {} history lengths differ",
            differing.len(),
            a.len()
        );
        assert!(a.iter().filter(|&&l| l >= 2.0).count() * 2 > a.len(), "{method:?}: most pixels should keep a history");
        let capped = a.iter().filter(|&&l| l > 1.0 && l.fract() != 0.0).count();
        assert!(capped * 10 > a.len(), "{method:?}: only {capped} of {} pixels capped by the view's turn", a.len());
        let mut targets = vec![Target::Accumulated];
        if method == Method::Ssdo {
            targets.push(Target::AccumulatedBounce);
        }
        for (reference, target) in signals.iter().zip(targets) {
            let got = seq.current(gpu, target);
            let channels = got.channels;
            // The reprojected position is quantised to 1/256 texel; where f32
            // rounding differs across a step, a tap's weight moves by 1/256,
            // so a value moves by at most 1/256 of its footprint's spread.
            let (mut worst, mut loose) = (0.0f32, 0usize);
            for i in (0..a.len()).filter(|i| !differing.contains(i)) {
                let mut pixel = 0.0f32;
                for c in 0..channels {
                    let (x, y) = (reference.data[i * channels + c], got.data[i * channels + c]);
                    assert!(y.is_finite(), "{method:?} {target:?}: pixel {i} is {y}");
                    pixel = pixel.max((x - y).abs() / x.abs().max(1.0));
                }
                worst = worst.max(pixel);
                loose += usize::from(pixel > 1e-4);
            }
            assert!(worst < 1.0 / 256.0, "{method:?} {target:?}: GPU vs CPU {worst}");
            assert!(loose * 200 < a.len(), "{method:?} {target:?}: {loose} pixels differ by more than 1e-4");
        }
    }
}

#[test]
fn a_turning_view_caps_the_history_and_a_still_one_does_not() {
    let gpu = gpu();
    // Six frames at 1° a frame about the box's centre: a pixel keeps
    // view angle / θ frames, at least 2 and at most 6, θ the turn of its
    // point's direction from the eye over the last frame (computed here
    // from the G-buffer).
    let cameras: Vec<Camera> = (0..6).map(|k| orbit_camera(k as f32)).collect();
    let last = &cameras[5];
    let (eye, previous_eye) = (last.view.inverse().w_axis.truncate(), cameras[4].view.inverse().w_axis.truncate());
    let inverse = (last.proj * last.view).inverse();
    // The view angle's cap alone: no temporal gradient.
    let lengths_at = |view_angle: f32| {
        let temporal = Temporal { view_angle, gradient: 0.0, ..Temporal::default() };
        let seq = Sequence::new(gpu, Config { temporal: Some(temporal), ..config(Method::Ssao, 10, 1, 5) }, &cameras);
        for frame in 0..6u32 {
            seq.render(gpu, frame as usize, frame);
        }
        seq.lengths(gpu)
    };
    // Without a cap, a history whose footprint survived whole at every frame
    // holds all 6 frames; one resampled across an edge (part of its
    // footprint rejected) counts for the part that survived, and less.
    let uncapped = lengths_at(f32::INFINITY);
    let whole: Vec<bool> = uncapped.iter().map(|&l| (l - 6.0).abs() < 0.05).collect();
    let g = &SyntheticGBuffer::new(W, H, cameras[5]);
    for view_angle in [2.0f32, 4.0, f32::INFINITY] {
        let lengths = if view_angle.is_finite() { lengths_at(view_angle) } else { uncapped.clone() };
        let (mut near, mut whole_covered, mut above, mut covered, mut capped) =
            (0usize, 0usize, 0usize, 0usize, 0usize);
        for (i, &l) in lengths.iter().enumerate() {
            if g.is_background(i) {
                continue;
            }
            let (x, y) = ((i as u32 % W) as f32 + 0.5, (i as u32 / W) as f32 + 0.5);
            let ndc = glam::Vec4::new(x / W as f32 * 2.0 - 1.0, 1.0 - y / H as f32 * 2.0, g.texels[i].depth, 1.0);
            let p = inverse * ndc;
            let p = p.truncate() / p.w;
            let turn = (p - previous_eye).normalize().angle_between((p - eye).normalize()).to_degrees();
            let expected = (view_angle / turn).clamp(2.0, 6.0);
            covered += 1;
            above += usize::from(l > expected + 0.05);
            capped += usize::from(expected < 6.0);
            if whole[i] {
                whole_covered += 1;
                near += usize::from((l - expected).abs() < 0.05);
            }
        }
        // No history outgrows its cap; the whole ones (all but disocclusions
        // and the box's edges) follow the turn.
        assert!(above * 1000 < covered, "view angle {view_angle}: {above} of {covered} pixels above view angle / θ");
        assert!(whole_covered * 10 > covered * 8, "only {whole_covered} of {covered} footprints survived whole");
        assert!(
            near * 10 > whole_covered * 9,
            "view angle {view_angle}: {near} of {whole_covered} whole histories keep view angle / θ frames"
        );
        assert_eq!(capped == 0, view_angle == f32::INFINITY, "view angle {view_angle}: {capped} of {covered} capped");
    }
    // The floor of 2 frames does not lift a cap of 1 (no accumulation).
    let none = Temporal { max_history: 1, ..Temporal::default() };
    let seq = Sequence::new(gpu, Config { temporal: Some(none), ..config(Method::Ssao, 10, 1, 5) }, &cameras);
    for frame in 0..3u32 {
        seq.render(gpu, frame as usize, frame);
    }
    assert!(seq.lengths(gpu).iter().all(|&l| l <= 1.0), "max_history 1 accumulated");
    // A still camera keeps the whole history whatever the view angle.
    let tight = Temporal { view_angle: 1e-3, ..Temporal::default() };
    let seq = Sequence::new(gpu, Config { temporal: Some(tight), ..config(Method::Ssao, 10, 1, 5) }, &[cameras[0]]);
    for frame in 0..4u32 {
        seq.render(gpu, 0, frame);
    }
    let lengths = seq.lengths(gpu);
    assert!(lengths.iter().all(|&l| l == 0.0 || l == 4.0), "a still camera's history was cut short");
}

#[test]
fn motion_vectors_of_the_camera_motion_reproject_as_the_cameras_do() {
    let gpu = gpu();
    let cameras = [orbit_camera(0.0), orbit_camera(5.0)];
    // Motion of each full-resolution pixel: its uv now minus its uv then.
    let g1 = SyntheticGBuffer::new(W, H, cameras[1]);
    let (vp0, inv1) = (cameras[0].proj * cameras[0].view, (cameras[1].proj * cameras[1].view).inverse());
    let mut motion = Vec::with_capacity((W * H * 4) as usize);
    for y in 0..H {
        for x in 0..W {
            let t = &g1.texels[(y * W + x) as usize];
            let uv = glam::Vec2::new((x as f32 + 0.5) / W as f32, (y as f32 + 0.5) / H as f32);
            let p = inv1 * glam::Vec4::new(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, t.depth, 1.0);
            let c = vp0 * (p.truncate() / p.w).extend(1.0);
            let then = glam::Vec2::new(0.5 + 0.5 * c.x / c.w, 0.5 - 0.5 * c.y / c.w);
            let m = if g1.is_background((y * W + x) as usize) { glam::Vec2::ZERO } else { uv - then };
            motion.extend([m.x, m.y, 0.0, 0.0]);
        }
    }
    let usage = wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST;
    let texture = ssgi::gpu::texture_2d(&gpu.device, "motion", (W, H), wgpu::TextureFormat::Rgba32Float, usage);
    gpu.queue.write_texture(
        texture.as_image_copy(),
        bytemuck::cast_slice(&motion),
        wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(W * 16), rows_per_image: None },
        texture.size(),
    );
    let view = texture.create_view(&Default::default());

    // Both reproject; the view's turn, the cameras' in both, would only shorten the histories compared.
    let unlimited = Temporal { view_angle: f32::INFINITY, ..Temporal::default() };
    let camera_config = Config { temporal: Some(unlimited), ..config(Method::Ssao, 10, 1, 5) };
    let by_cameras = Sequence::new(gpu, camera_config, &cameras);
    let with_motion = Temporal { motion_vectors: true, ..unlimited };
    let motion_config = Config { temporal: Some(with_motion), ..camera_config };
    let by_motion = Sequence::with_motion(gpu, motion_config, &cameras, Some(&view));
    // Without the motion input the pipeline says what it needs.
    let missing =
        by_motion.pipeline.encode(&mut gpu.device.create_command_encoder(&Default::default()), &by_motion.inputs(0, 0));
    let message = missing.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(message.contains("motion"), "{message}");
    for (frame, i) in [(0u32, 0usize), (1, 1)] {
        by_cameras.render(gpu, i, frame);
        let inputs = Inputs { motion: Some(&view), ..by_motion.inputs(i, frame) };
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        by_motion.pipeline.encode(&mut encoder, &inputs).unwrap_or_else(|e| panic!("{e}"));
        gpu.queue.submit([encoder.finish()]);
        gpu.finish().unwrap_or_else(|e| panic!("{e}"));
    }
    let d = diff(&by_cameras.current(gpu, Target::Accumulated), &by_motion.current(gpu, Target::Accumulated), 1e-4);
    // Within one 1/256-texel step of the quantised reprojection (see the
    // reference test), and closer than 1e-4 almost everywhere.
    assert!(d.max < 1.0 / 256.0 && d.above < 0.01, "motion vs cameras: {} of pixels differ (max {})", d.above, d.max);
    let (a, b) = (by_cameras.lengths(gpu), by_motion.lengths(gpu));
    assert!(a.iter().zip(&b).filter(|(x, y)| x != y).count() * 500 < a.len(), "history lengths differ");
}

#[test]
fn extreme_frame_indices_and_non_finite_cameras_start_afresh_and_stay_finite() {
    let gpu = gpu();
    let camera = synthetic::standard_camera(W, H);
    let nan = Camera { view: glam::Mat4::from_cols_array(&[f32::NAN; 16]), ..camera };
    let inf = Camera { proj: glam::Mat4::from_cols_array(&[f32::INFINITY; 16]), ..camera };
    for method in [Method::Ssao, Method::Ssdo] {
        let seq = Sequence::new(gpu, config(method, 10, 2, 5), &[camera]);
        let (g, up) = &seq.frames[0];
        // Frame indices at the ends of u32, wrapping.
        for frame in [u32::MAX - 1, u32::MAX, 0] {
            seq.render(gpu, 0, frame);
            assert_finite(&seq.current(gpu, Target::Accumulated), "accumulated");
        }
        assert!(seq.lengths(gpu).contains(&3.0), "{method:?}: the history survives the wrap");
        // A frame with a non-finite camera, then a good one: its history is
        // not read (the camera it was made with cannot reproject).
        for bad in [nan, inf] {
            for (c, frame) in [(bad, 1u32), (g.camera, 2)] {
                let mut encoder = gpu.device.create_command_encoder(&Default::default());
                seq.pipeline.encode(&mut encoder, &Inputs { frame, ..up.inputs(c) }).unwrap_or_else(|e| panic!("{e}"));
                gpu.queue.submit([encoder.finish()]);
                gpu.finish().unwrap_or_else(|e| panic!("{e}"));
            }
            assert_finite(&seq.current(gpu, Target::Accumulated), "after a non-finite camera");
            assert!(
                seq.lengths(gpu).iter().all(|&l| l <= 1.0),
                "{method:?}: a history behind a non-finite camera was read"
            );
        }
    }
    // The reference with a NaN previous camera marked valid (the GPU's own
    // guards, without the CPU's): every pixel starts afresh, finite.
    let g = SyntheticGBuffer::new(W, H, camera);
    let depth = Image { width: W, height: H, channels: 1, data: g.texels.iter().map(|t| t.depth).collect() };
    let normals = Image { width: W, height: H, channels: 4, data: g.texels.iter().flat_map(|t| t.normal).collect() };
    let signal = Image { width: W, height: H, channels: 1, data: vec![0.5; (W * H) as usize] };
    let geometry = Image { width: W, height: H, channels: 4, data: [3.0, 5.0, 0.0, 1.0].repeat((W * H) as usize) };
    let f = Frame::new(&ssgi::passes::frame_uniforms(&Config::default(), &camera, (W, H), (W, H)));
    let mut t = temporal_uniforms(&Temporal::default(), Some(&camera), &camera);
    t.previous_view_proj = [[f32::NAN; 4]; 4];
    let history = History { signals: vec![&signal], geometry: &geometry };
    let geometry_in = Geometry::Depth { depth: &depth, normals: &normals };
    let (out, geometry_out) = reference::temporal(&f, &t, &geometry_in, &[&signal], &history, None, None);
    assert_finite(&out[0], "reference");
    assert!(geometry_out.data.chunks_exact(4).all(|v| v[0] <= 1.0), "NaN reprojection kept a history");
}

#[test]
fn a_resize_starts_the_history_afresh() {
    let gpu = gpu();
    let camera = synthetic::standard_camera(W, H);
    let mut seq = Sequence::new(gpu, config(Method::Ssdo, 10, 2, 5), &[camera]);
    seq.render(gpu, 0, 0);
    seq.render(gpu, 0, 1);
    assert!(seq.lengths(gpu).contains(&2.0));
    // Resize to a smaller size and back (the G-buffer must match the pipeline).
    let small = SyntheticGBuffer::new(W / 2, H / 2, synthetic::standard_camera(W / 2, H / 2));
    let small_up = small.upload(gpu);
    seq.pipeline.resize(W / 2, H / 2).unwrap_or_else(|e| panic!("{e}"));
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    seq.pipeline
        .encode(&mut encoder, &Inputs { frame: 2, ..small_up.inputs(small.camera) })
        .unwrap_or_else(|e| panic!("{e}"));
    gpu.queue.submit([encoder.finish()]);
    gpu.finish().unwrap_or_else(|e| panic!("{e}"));
    assert_finite(&seq.current(gpu, Target::Accumulated), "after the resize");
    assert!(seq.lengths(gpu).iter().all(|&l| l <= 1.0), "history read across a resize");
    seq.pipeline.resize(W, H).unwrap_or_else(|e| panic!("{e}"));
    seq.render(gpu, 0, 3);
    seq.render(gpu, 0, 4);
    assert!(seq.lengths(gpu).iter().all(|&l| l <= 2.0) && seq.lengths(gpu).contains(&2.0));
    assert_finite(&seq.current(gpu, Target::Accumulated), "after resizing back");
}

#[test]
fn adaptive_sampling_accumulates_every_levels_subsets() {
    let gpu = gpu();
    let camera = synthetic::standard_camera(W, H);
    let adaptive = Samples::Adaptive(ssgi::Adaptive {
        counts: ssgi::SampleSet::new(&[10, 20]).unwrap_or_else(|e| panic!("{e}")),
        budget: 15.0,
        ..Default::default()
    });
    let seq = Sequence::new(gpu, Config { samples: adaptive, ..config(Method::Ssdo, 10, 2, 5) }, &[camera]);
    for frame in 0..4 {
        seq.render(gpu, 0, frame);
    }
    let out = seq.current(gpu, Target::Accumulated);
    assert_finite(&out, "adaptive");
    let covered = seq.lengths(gpu).iter().filter(|&&l| l == 4.0).count();
    assert!(covered * 2 > (W * H / 4) as usize, "{covered} pixels kept four frames");
    // Its tiles change sample counts between frames: no temporal gradient.
    let temporal = Some(Temporal { gradient: 2.0, ..Temporal::default() });
    let plan = common::plan(&GRID, &Config { samples: adaptive, temporal, ..config(Method::Ssdo, 10, 2, 5) });
    let names: Vec<_> = plan.passes().iter().map(|p| p.name).collect();
    assert!(!names.contains(&"gradient"), "adaptive sampling planned a gradient: {names:?}");
    let uniform = common::plan(&GRID, &Config { temporal, ..config(Method::Ssdo, 10, 2, 5) });
    assert!(uniform.passes().iter().any(|p| p.name == "gradient"), "uniform sampling planned no gradient");
}

/// A G-buffer's depth and normals as the reference reads them.
fn depth_and_normals(g: &SyntheticGBuffer) -> (Image, Image) {
    let depth = Image { width: W, height: H, channels: 1, data: g.texels.iter().map(|t| t.depth).collect() };
    let normals = Image { width: W, height: H, channels: 4, data: g.texels.iter().flat_map(|t| t.normal).collect() };
    (depth, normals)
}

/// Five frames of a still camera and scene, then the box moved by 0.15
/// (about 5 texels), with the temporal gradient at `gain` (0: off), filtered
/// by `filter_kernel` (1: the accumulation is the output).
fn moving_box(gpu: &TestGpu, gain: f32, filter_kernel: u32) -> Sequence {
    let camera = synthetic::standard_camera(W, H);
    let gbuffers = vec![SyntheticGBuffer::new(W, H, camera), SyntheticGBuffer::with_box_shift(W, H, camera, 0.15)];
    let temporal = Some(Temporal { gradient: gain, ..Temporal::default() });
    Sequence::of(gpu, Config { temporal, ..config(Method::Ssao, 10, 1, filter_kernel) }, gbuffers, None)
}

#[test]
fn the_temporal_gradient_is_zero_where_nothing_moved_and_matches_the_cpu_reference_where_the_box_did() {
    let gpu = gpu();
    let seq = moving_box(gpu, 2.0, 5);
    let names: Vec<_> = seq.pipeline.pass_names();
    assert!(names.windows(2).any(|w| w == ["gradient", "temporal"]), "passes {names:?}");
    for frame in 0..5u32 {
        seq.render(gpu, 0, frame);
        // The previous frame's samples at the previous frame's texels: the
        // same values, to the rounding of the generic variant against the
        // specialised one that ran them.
        let lambda = seq.current(gpu, Target::Gradient);
        let worst = lambda.data.iter().fold(0.0f32, |m, &l| m.max(l));
        assert!(worst < 1e-3, "frame {frame}: λ up to {worst} on a still scene");
        assert!(seq.lengths(gpu).iter().all(|&l| l == 0.0 || l == (frame + 1) as f32), "frame {frame}: a history cut");
    }
    let raw = seq.current(gpu, Target::Raw);
    let geometry = seq.current(gpu, Target::HistoryGeometry);
    seq.render(gpu, 1, 5);
    let gpu_lambda = seq.current(gpu, Target::Gradient);

    let p = &seq.pipeline;
    let camera = seq.frames[1].0.camera;
    let f = Frame::new(&p.frame_uniforms(&camera));
    let t = temporal_uniforms(&p.config().temporal.unwrap_or_default(), Some(&camera), &camera);
    let (depth, normals) = depth_and_normals(&seq.frames[1].0);
    let set = ssgi::halton::phase_samples(10, 4, ssgi::constants::TEMPORAL_PHASES);
    let previous = reference::PreviousFrame { set: &set, signal: &raw, geometry: &geometry };
    let cpu_lambda = reference::temporal_gradient(&f, &t, &depth, &normals, &previous, None);
    assert_eq!((gpu_lambda.width, gpu_lambda.height), (cpu_lambda.width, cpu_lambda.height));
    let strata = cpu_lambda.data.len();
    // A sample on the edge of a depth test may fall either way in f32.
    let differing = (0..strata).filter(|&i| (cpu_lambda.data[i] - gpu_lambda.data[i]).abs() > 1e-3).count();
    assert!(differing * 100 < strata, "{differing} of {strata} strata: GPU λ differs from the CPU's");
    let changed = cpu_lambda.data.iter().filter(|&&l| l > 0.2).count();
    assert!(changed * 100 > strata, "only {changed} of {strata} strata saw the box move");
    assert!(changed * 4 < strata, "{changed} of {strata} strata changed: the scene moved more than its box");

    // The temporal pass caps each history by the largest λ around it, as
    // the reference does.
    let (signals, reference_geometry) = reference_of(gpu, &seq, &camera, 1, None);
    let lengths = |g: &Image| g.data.chunks_exact(4).map(|v| v[0]).collect::<Vec<_>>();
    let (a, b) = (lengths(&reference_geometry), lengths(&seq.current(gpu, Target::HistoryGeometry)));
    let differing = (0..a.len()).filter(|&i| (a[i] - b[i]).abs() > 1e-3).count();
    assert!(differing * 100 < a.len(), "{differing} of {} history lengths differ from the reference", a.len());
    let cut = a.iter().filter(|&&l| l > 0.0 && l < 6.0).count();
    assert!(cut * 100 > a.len(), "only {cut} of {} histories were cut by the gradient", a.len());
    let d = diff(&signals[0], &seq.current(gpu, Target::Accumulated), 1e-4);
    assert!(d.above < 0.01, "{} of the accumulation's pixels differ from the reference", d.above);
}

#[test]
fn the_temporal_gradient_cuts_the_ghost_of_a_moving_box_and_changes_nothing_elsewhere() {
    let gpu = gpu();
    let (off, on) = (moving_box(gpu, 0.0, 1), moving_box(gpu, 2.0, 1));
    for seq in [&off, &on] {
        for frame in 0..5u32 {
            seq.render(gpu, 0, frame);
        }
        seq.render(gpu, 1, 5);
    }
    // What each should converge to: the moved scene's 50-sample estimate.
    let fifty = |i: usize| {
        let config = Config { samples: Samples::Uniform(50), temporal: None, ..config(Method::Ssao, 10, 1, 1) };
        let out = common::synthetic::run(gpu, &GRID, config, &on.frames[i].0);
        out.occlusion.unwrap_or_else(|| panic!("no occlusion"))
    };
    let (before, after) = (fifty(0), fifty(1));
    let (off_out, on_out) = (off.current(gpu, Target::Occlusion), on.current(gpu, Target::Occlusion));
    let lambda = on.current(gpu, Target::Gradient);
    let n = before.data.len();
    // Where the converged signal changed by more than 0.1 and the surface
    // did not (the history was kept): the floor beside the box.
    let off_lengths = off.lengths(gpu);
    let changed: Vec<usize> =
        (0..n).filter(|&i| (after.data[i] - before.data[i]).abs() > 0.1 && off_lengths[i] > 1.0).collect();
    assert!(changed.len() > 50, "only {} texels changed under a kept history", changed.len());
    let rmse = |out: &Image, texels: &[usize]| {
        let sum: f32 = texels.iter().map(|&i| (out.data[i] - after.data[i]).powi(2)).sum();
        (sum / texels.len() as f32).sqrt()
    };
    // There the gradient cuts the six-frame history to its floor of 2
    // frames, or a little above where λ < ½ (the old scene's share ½ to
    // ⅔, against 5/6 without it), on most texels ...
    let on_lengths = on.lengths(gpu);
    let cut = changed.iter().filter(|&&i| on_lengths[i] < 3.0 && off_lengths[i] == 6.0).count();
    assert!(cut * 10 > changed.len() * 8, "{cut} of {} changed texels cut below 3 frames", changed.len());
    // ... so the ghost's part of the error is 0.6 to 0.8 of it (the 10-sample
    // noise of this frame, which both carry, is the rest; measured 0.66).
    let (e_off, e_on) = (rmse(&off_out, &changed), rmse(&on_out, &changed));
    assert!(e_on < 0.7 * e_off, "where the box moved: RMSE {e_on} with the gradient, {e_off} without");
    // Farther than a stratum from every λ > 0 the two are the same.
    let (sw, sh) = (lambda.width as i32, lambda.height as i32);
    let quiet = |i: usize| {
        let stratum = ssgi::constants::STRATUM;
        let (sx, sy) = ((i as u32 % W / stratum) as i32, (i as u32 / W / stratum) as i32);
        (0..9).all(|k| {
            let (x, y) = ((sx + k % 3 - 1).clamp(0, sw - 1), (sy + k / 3 - 1).clamp(0, sh - 1));
            lambda.data[(y * sw + x) as usize] == 0.0
        })
    };
    let still: Vec<usize> = (0..n).filter(|&i| quiet(i)).collect();
    assert!(still.len() * 2 > n, "only {} of {n} texels away from the change", still.len());
    let moved = still.iter().filter(|&&i| off_out.data[i] != on_out.data[i]).count();
    assert_eq!(moved, 0, "{moved} texels away from every λ > 0 changed with the gradient");
}
