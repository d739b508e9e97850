//! `ssgi bench --temporal`: temporal accumulation of 10 samples a frame (at
//! each view angle compared) against uniform 10, 20 and 50 samples, frame by
//! frame along a static camera and orbits at several speeds. Every frame is
//! judged on its sampling error (the RMSE to the converged screen-space
//! result of that frame's camera) over every covered pixel and over the
//! disoccluded ones, and on its flicker (judge.rs), each configuration on
//! the same pixels.

mod judge;
mod report;

use super::core::{self, judged, Case, JUDGED, TIMED};
use super::ratio::{self, Ratio};
use crate::frame::{CameraPath, SceneFrame};
use crate::scenes::Scene;
use crate::timing::time_passes;
use crate::{Error, DEFAULT_VARIANTS};
use judge::{Correspondence, Seen};
use ssgi::constants::TEMPORAL_PHASES;
use ssgi::{Config, Gpu, Inputs, Method, Pipeline, Samples, Temporal};

/// What `ssgi bench --temporal` runs.
#[derive(Clone, Debug)]
pub struct Options {
    pub scenes: Vec<String>,
    pub width: u32,
    pub height: u32,
    /// Frames of the static path, and of each orbit.
    pub static_frames: u32,
    pub orbit_frames: u32,
    /// The orbits: degrees each turns a frame.
    pub orbit_degrees: Vec<f32>,
    /// The accumulation's view angles compared, degrees (infinity: no limit);
    /// the first is the one timed.
    pub view_angles: Vec<f32>,
    /// Interleaved rounds of the cost ratios; 0 measures the errors alone.
    pub rounds: usize,
    /// The accumulation's other settings.
    pub temporal: Temporal,
    /// The ray-traced truth of each orbit frame after warm-up: rays a pixel
    /// (0: none) at one pixel in `truth_stride` × `truth_stride`, cached in
    /// `cache`.
    pub truth_rays: u32,
    pub truth_stride: u32,
    pub cache: std::path::PathBuf,
}

impl Options {
    /// The four scenes and the moving one at 1024×768: 6 static frames (the fifth is judged), 20
    /// on orbits of 0.25°, 1° and 3° a frame; the default view angle against
    /// none.
    pub fn full() -> Self {
        Options {
            scenes: crate::scenes::NAMES.iter().chain([&crate::scenes::MOVING]).map(|s| s.to_string()).collect(),
            width: 1024,
            height: 768,
            static_frames: 6,
            orbit_frames: 20,
            orbit_degrees: vec![0.25, 1.0, 3.0],
            view_angles: vec![Temporal::default().view_angle, f32::INFINITY],
            rounds: 15,
            temporal: Temporal::default(),
            truth_rays: 256,
            truth_stride: 4,
            cache: "bench/cache".into(),
        }
    }

    /// The configurations compared, temporal ones first.
    fn compared(&self) -> Vec<Compared> {
        let temporal = self.view_angles.iter().map(|&a| Compared { view_angle: Some(a), samples: 10 });
        temporal.chain([10, 20, 50].map(|samples| Compared { view_angle: None, samples })).collect()
    }
}

/// One configuration compared: temporal accumulation of `samples` a frame
/// at a view angle (degrees, may be infinite), or uniform sampling (`None`).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Compared {
    view_angle: Option<f32>,
    samples: u32,
}

/// One frame of one configuration on one path.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct TemporalRecord {
    pub scene: String,
    /// The scene has a moving part (reprojected by its motion vectors).
    #[serde(default)]
    pub moving: bool,
    pub method: String,
    /// Temporal accumulation (10 samples a frame), or uniform sampling.
    pub temporal: bool,
    /// Temporal: its view angle, degrees; none is no limit (as before the
    /// view angle existed).
    #[serde(default)]
    pub view_angle: Option<f32>,
    /// Samples a frame.
    pub samples: u32,
    /// "static" or "orbit".
    pub camera_path: String,
    /// The orbit's turn a frame, degrees (0: static).
    #[serde(default)]
    pub orbit_degrees: f32,
    pub frame: u32,
    /// The configuration's GI time (temporal pass included), median ms per
    /// pass summed, static camera (NaN, null in JSON: not timed).
    #[serde(deserialize_with = "null_as_nan")]
    pub ms: f64,
    /// RMSE to the converged screen-space result of this frame's camera.
    #[serde(deserialize_with = "null_as_nan")]
    pub rmse_vs_converged: f32,
    /// The same over the pixels that show what the previous frame did not
    /// (judge.rs; NaN, null in JSON: none did).
    #[serde(deserialize_with = "null_as_nan")]
    pub rmse_disoccluded: f32,
    /// Those pixels' share of the covered ones.
    pub disoccluded_fraction: f64,
    /// RMS change of the error since the previous frame at the same points
    /// (judge.rs; NaN, null in JSON: the first frame).
    #[serde(default = "nan", deserialize_with = "null_as_nan")]
    pub flicker: f32,
    /// RMSE to the ray-traced truth of this frame's camera, over the pixels
    /// it traced (NaN, null in JSON: not traced), and the truth's own
    /// sampling noise (RMSE, from its replicates).
    #[serde(default = "nan", deserialize_with = "null_as_nan")]
    pub rmse_vs_truth: f32,
    #[serde(default = "nan", deserialize_with = "null_as_nan")]
    pub truth_noise: f32,
}

fn nan() -> f32 {
    f32::NAN
}

/// JSON has no NaN: serde_json writes it as null, which reads back as NaN.
fn null_as_nan<'de, D: serde::Deserializer<'de>, T: serde::Deserialize<'de> + From<f32>>(d: D) -> Result<T, D::Error> {
    Ok(<Option<T> as serde::Deserialize>::deserialize(d)?.unwrap_or_else(|| T::from(f32::NAN)))
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct TemporalResults {
    pub command: String,
    pub device: String,
    pub width: u32,
    pub height: u32,
    /// The orbits' turns a frame, degrees.
    #[serde(default)]
    pub orbits: Vec<f32>,
    /// The truth's rays a pixel and stride (0, 0: not traced).
    #[serde(default)]
    pub truth: (u32, u32),
    pub max_history: u32,
    /// The temporal gradient's gain (0: off).
    #[serde(default)]
    pub gradient: f32,
    pub records: Vec<TemporalRecord>,
    /// Per scene and method: the temporal and the uniform-10 frame,
    /// interleaved: GI, occlusion pass and temporal pass.
    pub ratios: Vec<Ratio>,
}

/// Frames the orbit's history takes to fill; the targets are judged after.
pub fn warm_up(results: &TemporalResults) -> u32 {
    results.max_history
}

/// The configuration of `c`; a moving scene's accumulation follows its motion vectors.
fn case(options: &Options, scene: &Scene, method: Method, c: Compared) -> Config {
    let paper = Case { samples: Samples::Uniform(c.samples), ..core::paper(method) };
    let temporal = c.view_angle.map(|view_angle| Temporal { view_angle, ..scene.temporal(options.temporal) });
    Config { temporal, ..paper.config(JUDGED) }
}

/// RMSE of `a` against `b` over the pixels where `mask` holds and `b` is a
/// number (a NaN in `a` there makes it NaN).
fn rmse(a: &[f32], b: &[f32], mask: impl Fn(usize) -> bool) -> f32 {
    root_mean_square((0..a.len()).filter(|&i| mask(i) && !b[i].is_nan()).map(|i| f64::from(a[i] - b[i])))
}

/// The root mean square of `values`, NaN when there are none.
fn root_mean_square(values: impl Iterator<Item = f64>) -> f32 {
    let (sum, n) = values.fold((0.0f64, 0usize), |(sum, n), v| (sum + v * v, n + 1));
    if n == 0 {
        f32::NAN
    } else {
        (sum / n as f64).sqrt() as f32
    }
}

/// Runs the comparison.
pub fn run(gpu: &Gpu, options: &Options) -> Result<TemporalResults, Error> {
    let (w, h) = (options.width, options.height);
    let compared = options.compared();
    let mut records = Vec::new();
    let mut ratios = Vec::new();
    for name in &options.scenes {
        let scene = Scene::load(name)?;
        for method in [Method::Ssao, Method::Ssdo] {
            let ms =
                if options.rounds > 0 { cost(gpu, options, name, &scene, method, &mut ratios)? } else { Vec::new() };
            // A moving scene's still camera is judged like an orbit, after warm-up.
            let still_frames = if scene.motion.is_some() { options.orbit_frames } else { options.static_frames };
            let paths = std::iter::once((CameraPath::Static, still_frames)).chain(
                options.orbit_degrees.iter().map(|&degrees| (CameraPath::Orbit { degrees }, options.orbit_frames)),
            );
            for (path, frames) in paths {
                let (path_name, degrees) = match path {
                    CameraPath::Static => ("static", 0.0),
                    CameraPath::Orbit { degrees } => ("orbit", degrees),
                };
                let out = sequence(gpu, options, &scene, method, path, frames)?;
                for (frame, errors) in out.iter().enumerate() {
                    for (k, c) in compared.iter().enumerate() {
                        records.push(TemporalRecord {
                            scene: name.clone(),
                            moving: scene.motion.is_some(),
                            method: method.name().into(),
                            temporal: c.view_angle.is_some(),
                            view_angle: c.view_angle.filter(|a| a.is_finite()),
                            samples: c.samples,
                            camera_path: path_name.into(),
                            orbit_degrees: degrees,
                            frame: frame as u32,
                            ms: ms.get(k).copied().unwrap_or(f64::NAN),
                            rmse_vs_converged: errors.all[k],
                            rmse_disoccluded: errors.disoccluded[k],
                            disoccluded_fraction: errors.disoccluded_fraction,
                            flicker: errors.flicker[k],
                            rmse_vs_truth: errors.truth[k],
                            truth_noise: errors.truth_noise,
                        });
                    }
                }
                let last = &out[out.len() - 1];
                eprintln!(
                    "{name} {} {path}: frame {}: rmse vs converged {:.4?}, flicker {:.4?} ({:?})",
                    method.name(),
                    out.len() - 1,
                    last.all,
                    last.flicker,
                    compared
                );
            }
        }
    }
    Ok(TemporalResults {
        command: String::new(),
        device: gpu.describe(),
        width: w,
        height: h,
        orbits: options.orbit_degrees.clone(),
        truth: if options.truth_rays > 0 { (options.truth_rays, options.truth_stride) } else { (0, 0) },
        max_history: options.temporal.max_history,
        gradient: options.temporal.gradient,
        records,
        ratios,
    })
}

/// The GI time of each configuration compared (lighting alone, as the main
/// sweep times it), then the first temporal one against uniform 10,
/// interleaved, and against itself (an A / A control: its temporal pass and
/// its GI from the same rounds, for the pass's share). Returns the times.
fn cost(
    gpu: &Gpu,
    options: &Options,
    name: &str,
    scene: &Scene,
    method: Method,
    ratios: &mut Vec<Ratio>,
) -> Result<Vec<f64>, Error> {
    let (w, h) = (options.width, options.height);
    let compared = options.compared();
    let timed = |c: Compared| {
        let config = Config { outputs: TIMED, ..case(options, scene, method, c) };
        SceneFrame::new(gpu, &DEFAULT_VARIANTS, scene.clone(), config, true, w, h)
    };
    let mut ms = Vec::new();
    for &c in &compared {
        let frame = timed(c)?;
        ms.push(time_passes(gpu, &frame.pipeline, &frame.inputs(), None, 3, 10)?.total_ms(&[]));
    }
    let (uniform, temporal) = (timed(Compared { view_angle: None, samples: 10 })?, timed(compared[0])?);
    let pair = ratio::Pair {
        name: "temporal 10 / uniform 10".into(),
        a: (&uniform, "uniform 10".into()),
        b: (&temporal, "temporal 10".into()),
    };
    let control = ratio::Pair {
        name: "temporal 10 A/A".into(),
        a: (&temporal, "temporal 10".into()),
        b: (&temporal, "temporal 10".into()),
    };
    // The temporal path: the temporal pass, and the gradient's where it runs.
    let gradient = temporal.pipeline.config().runs_gradient();
    let own: &[&str] = if gradient { &["GI", "temporal", "gradient"] } else { &["GI", "temporal"] };
    let measured = [
        ratio::measure(gpu, name, &pair, &["GI", method.name()], options.rounds)?,
        ratio::measure(gpu, name, &control, own, options.rounds)?,
    ];
    for r in measured.into_iter().flatten() {
        eprintln!(
            "[ratio] {name} {} {} {}: {} ({:.1} ms against {:.1})",
            method.name(),
            r.name,
            r.pass,
            r.spread(),
            r.b_ms,
            r.a_ms
        );
        ratios.push(Ratio { name: format!("{} {}", method.name(), r.name), ..r });
    }
    Ok(ms)
}

/// One frame's figures, per configuration compared.
struct FrameErrors {
    all: Vec<f32>,
    disoccluded: Vec<f32>,
    flicker: Vec<f32>,
    disoccluded_fraction: f64,
    /// Against the truth (NaN: not traced this frame), and its noise.
    truth: Vec<f32>,
    truth_noise: f32,
}

/// Renders `frames` frames along `path`: the converged result and every
/// configuration on one G-buffer a frame; the temporal ones keep their history.
fn sequence(
    gpu: &Gpu,
    options: &Options,
    scene: &Scene,
    method: Method,
    path: CameraPath,
    frames: u32,
) -> Result<Vec<FrameErrors>, Error> {
    let (w, h) = (options.width, options.height);
    // The reference: 250 samples a pixel (the five 50-sample phases of a still
    // camera, averaged), full resolution, unfiltered. One 50-sample frame is
    // not converged per pixel (its own noise is of the order of the errors
    // judged) and shares its sample pattern with uniform sampling, so it
    // would favour the configurations that repeat that pattern.
    let still = Temporal { max_history: TEMPORAL_PHASES, ..Temporal::default() };
    let converged = Config { temporal: Some(still), ..core::converged(method).config(JUDGED) };
    let mut base = SceneFrame::new(gpu, &DEFAULT_VARIANTS, scene.clone(), converged, true, w, h)?;
    let pipelines: Vec<Pipeline> = options
        .compared()
        .into_iter()
        .map(|c| {
            let config =
                Config { radius: scene.radius, environment: scene.environment, ..case(options, scene, method, c) };
            Ok(Pipeline::new(&gpu.device, &gpu.queue, &DEFAULT_VARIANTS, config, &base.inputs())?)
        })
        .collect::<Result<_, Error>>()?;
    base.warm_up(gpu)?;
    for p in &pipelines {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        p.encode_warm_up(&mut encoder, &base.inputs())?;
        gpu.queue.submit([encoder.finish()]);
        gpu.finish()?;
    }
    let read_judged = |p: &Pipeline, normals: &[f32], covered: &[bool]| -> Result<Vec<f32>, Error> {
        let occlusion = gpu.read_texture(p.occlusion().ok_or_else(|| Error::gpu("no occlusion output"))?)?;
        let bounce = p.bounce().map(|b| gpu.read_texture(b)).transpose()?;
        Ok(judged(method, &occlusion, bounce.as_deref(), normals, covered, &scene.environment))
    };
    let mut out = Vec::new();
    // The previous frame: what it saw, its reference and each configuration's values.
    let mut previous: Option<(Seen, Vec<f32>, Vec<Vec<f32>>)> = None;
    for index in 0..frames {
        base.camera = path.camera(scene, w, h, index);
        base.pipeline.reset_history();
        (base.frame, base.time) = (0, index);
        if scene.motion.is_some() {
            // The truth traces the part where it is now.
            base.scene = scene.at(index);
        }
        base.render(gpu)?;
        for phase in 1..TEMPORAL_PHASES {
            let still = Inputs { frame: phase, ..base.renderer.gbuffer.inputs(base.camera) };
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            base.pipeline.encode(&mut encoder, &still)?;
            gpu.queue.submit([encoder.finish()]);
            gpu.finish()?;
        }
        let motion = base.renderer.gbuffer.motion.as_ref().map(|m| gpu.read_texture(&m.0)).transpose()?;
        let seen = Seen { depth: gpu.read_texture(&base.renderer.gbuffer.depth)?, camera: base.camera, motion };
        let normals = gpu.read_texture(&base.renderer.gbuffer.normals)?;
        let covered = seen.covered();
        let reference = read_judged(&base.pipeline, &normals, &covered)?;
        let inputs = Inputs { frame: index, ..base.renderer.gbuffer.inputs(base.camera) };
        let mut values = Vec::new();
        for p in &pipelines {
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            p.encode(&mut encoder, &inputs)?;
            gpu.queue.submit([encoder.finish()]);
            gpu.finish()?;
            values.push(read_judged(p, &normals, &covered)?);
        }
        let correspondence = previous.as_ref().map(|(then, ..)| Correspondence::new(&seen, then, (w, h)));
        let disoccluded = correspondence.as_ref().map_or_else(|| vec![false; covered.len()], |c| c.disoccluded.clone());
        let flicker = values
            .iter()
            .enumerate()
            .map(|(k, v)| match (&correspondence, &previous) {
                (Some(c), Some((_, reference_then, values_then))) => {
                    c.flicker((v, &values_then[k]), (&reference, reference_then))
                }
                _ => f32::NAN,
            })
            .collect();
        let n_covered = covered.iter().filter(|&&c| c).count().max(1);
        let judged_path = path != CameraPath::Static || scene.motion.is_some();
        let traced = options.truth_rays > 0 && judged_path && index >= options.temporal.max_history;
        let (truth, truth_noise) = if traced {
            let rays = (options.truth_rays, options.truth_stride);
            let t = core::sparse_scene_truth(gpu, &base, rays, 0, &options.cache)?;
            let (reference, noise) =
                if method == Method::Ssao { (&t.gt.ao, t.info.ao_noise) } else { (&t.ssdo, t.info.ambient_noise) };
            (values.iter().map(|v| rmse(v, reference, |i| covered[i])).collect(), noise)
        } else {
            (vec![f32::NAN; values.len()], f32::NAN)
        };
        out.push(FrameErrors {
            all: values.iter().map(|v| rmse(v, &reference, |i| covered[i])).collect(),
            disoccluded: values.iter().map(|v| rmse(v, &reference, |i| disoccluded[i])).collect(),
            flicker,
            disoccluded_fraction: disoccluded.iter().filter(|&&r| r).count() as f64 / n_covered as f64,
            truth,
            truth_noise,
        });
        previous = Some((seen, reference, values));
    }
    Ok(out)
}

impl super::results::BenchResults for TemporalResults {
    const KIND: &'static str = "a temporal";
    fn command_mut(&mut self) -> &mut String {
        &mut self.command
    }
    fn markdown(&self) -> String {
        report::markdown(self)
    }
    fn charts(&self, out: &std::path::Path) -> Result<Vec<std::path::PathBuf>, Error> {
        report::charts(self, out)
    }
    fn summary(&self, _: usize) -> String {
        format!("{} records", self.records.len())
    }
}
