//! The speed/accuracy sweep behind `ssgi bench`: every configuration's GI
//! time (median per pass, as `ssgi render --timings`) against its error to a
//! ray-traced ground truth, per scene; results as JSON, Markdown (with the
//! paper's Table 1) and Pareto charts.

pub mod estimators;
pub mod fetch;
pub mod ratio;
pub mod temporal;

pub use ratio::Ratio;

use crate::frame::SceneFrame;
use crate::ground_truth::{self, GroundTruth, Setup, Tracer};
use crate::metrics::{self, Errors};
use crate::scenes::Scene;
use crate::timing::time_passes;
use crate::{Error, DEFAULT_VARIANTS};
use glam::Vec3;
use ssgi::{Adaptive, Config, Gpu, Method, Outputs, SampleSet, Samples, Shader};
use std::path::{Path, PathBuf};

/// Which configurations a run sweeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sweep {
    /// Samples × scale, filter and upsampling kernels, adaptive budgets, and
    /// the generic shader at the paper's settings.
    All,
    /// Only the filter comparison: 2D against separable at every kernel.
    Filters,
    /// Only the shader comparison: specialised against generic at every
    /// sample count, filter kernel and scale, side by side.
    Shaders,
    /// Only the GI time against the triangle count: the same dragon at
    /// 201,031 and at 11,102 faces, framed alike, interleaved.
    Triangles,
}

/// What to sweep.
#[derive(Clone, Debug)]
pub struct Options {
    pub scenes: Vec<String>,
    /// Where to write each scene's ground-truth images (`truth-<scene>-ao.png`, …), if anywhere.
    pub images: Option<PathBuf>,
    pub width: u32,
    pub height: u32,
    /// Rays per pixel of the ground truth.
    pub gt_samples: u32,
    pub warmup: usize,
    pub frames: usize,
    /// Interleaved rounds of each ratio (see [`ratio`]).
    pub rounds: usize,
    pub quick: bool,
    /// Which configurations.
    pub sweep: Sweep,
    /// Where ground truths are cached.
    pub cache: PathBuf,
}

impl Options {
    /// The full sweep: the four scenes at 1024×768, 1024-ray ground truth.
    pub fn full(cache: PathBuf) -> Self {
        Options {
            scenes: crate::scenes::NAMES.iter().map(|s| s.to_string()).collect(),
            images: None,
            width: 1024,
            height: 768,
            gt_samples: 1024,
            warmup: 3,
            frames: 20,
            rounds: 15,
            quick: false,
            sweep: Sweep::All,
            cache,
        }
    }

    /// A reduced sweep at a small size, for CI.
    pub fn quick(cache: PathBuf) -> Self {
        Options {
            scenes: vec!["cornell".into(), "boxes".into()],
            images: None,
            width: 160,
            height: 120,
            gt_samples: 64,
            warmup: 1,
            frames: 5,
            rounds: 3,
            quick: true,
            sweep: Sweep::All,
            cache,
        }
    }
}

/// One configuration's measurements.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Record {
    pub scene: String,
    pub faces: usize,
    pub method: String,
    /// A number, or "adaptive".
    pub samples: serde_json::Value,
    /// Adaptive: the sample counts tiles may get.
    pub counts: Option<Vec<u32>>,
    pub budget: Option<f32>,
    /// Mean samples per covered pixel (the uniform count, or the adaptive frame's).
    pub mean_samples: f64,
    pub scale: u32,
    pub filter: u32,
    /// "separable", "2d", or "off" (kernel 1).
    #[serde(default = "two_d")]
    pub filter_mode: String,
    pub upsample: u32,
    /// "specialised" (one variant per configuration) or "generic" (samples,
    /// kernels and scale in a uniform).
    pub shader: String,
    /// The outputs the timed pipeline computed (`ssgi render --outputs`):
    /// "final", the lit composite alone through the fused resolve. The error
    /// is judged on the same frame's full-resolution signals, from a second
    /// pipeline of the same configuration.
    #[serde(default = "all_outputs")]
    pub outputs: String,
    /// Total of the GI passes, median ms per pass summed.
    pub ms: f64,
    pub gbuffer_ms: f64,
    /// Per pass: (name, median ms).
    pub passes: Vec<(String, f64)>,
    /// Errors against the ray-traced ground truth.
    pub rmse: f32,
    pub bias: f32,
    pub p99: f32,
    pub ssim: f32,
    /// RMSE against the converged screen-space result (50 samples, full
    /// resolution, unfiltered): the error the speed-ups add.
    pub rmse_vs_converged: f32,
    /// Separable filter: RMSE against the 2D filter's output of the same configuration.
    #[serde(default)]
    pub rmse_vs_2d: Option<f32>,
    pub gpu_bytes: u64,
    /// Each pass against the time its texture fetches take at the measured rate.
    #[serde(default)]
    pub fetch_bounds: Vec<fetch::PassBound>,
    /// Mean FLIP of the final image (the composite) against the composite
    /// of the ground truth's ambient light, as the PNG previews show them.
    #[serde(default)]
    pub flip: Option<f32>,
}

fn two_d() -> String {
    "2d".into()
}

/// Records from before outputs could be chosen timed every output.
fn all_outputs() -> String {
    "final,occlusion,bounce".into()
}

/// A scene's ground truth, as recorded.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct TruthInfo {
    pub scene: String,
    pub samples: u32,
    pub ao_noise: f32,
    pub ambient_noise: f32,
    pub cached: bool,
    pub seconds: f64,
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Results {
    /// The command line that made these results.
    #[serde(default)]
    pub command: String,
    pub device: String,
    pub width: u32,
    pub height: u32,
    pub frames: usize,
    pub ground_truth: Vec<TruthInfo>,
    /// The adapter's texture fetch rates, measured in the same run.
    #[serde(default)]
    pub fetch_rates: Vec<fetch::FetchRate>,
    pub records: Vec<Record>,
    /// Every ratio the report states, each from interleaved rounds.
    #[serde(default)]
    pub ratios: Vec<Ratio>,
}

/// A configuration without its filter mode: a separable record's 2D twin.
type TwinKey = (Method, String, u32, u32, u32);

/// A configuration of the sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Case {
    method: Method,
    samples: Samples,
    scale: u32,
    filter: u32,
    upsample: u32,
    separable: bool,
    shader: Shader,
}

impl Case {
    /// The case a record was measured as.
    fn of(record: &Record) -> Option<Case> {
        let c = config_for(record).ok()?;
        Some(Case {
            method: c.method,
            samples: c.samples,
            scale: c.scale,
            filter: c.filter_kernel,
            upsample: c.upsample_kernel,
            separable: !c.filter_2d,
            shader: c.shader,
        })
    }

    fn config(&self, outputs: Outputs) -> Config {
        Config {
            method: self.method,
            samples: self.samples,
            scale: self.scale,
            filter_kernel: self.filter,
            upsample_kernel: self.upsample,
            filter_2d: !self.separable,
            shader: self.shader,
            outputs,
            ..Config::default()
        }
    }

    /// "ssdo 10 spp 1/2 f7 u3" and what differs from that.
    fn label(&self) -> String {
        let samples = match self.samples {
            Samples::Uniform(n) => format!("{n} spp"),
            Samples::Adaptive(a) => format!("adaptive {:?} budget {}", a.counts.counts(), a.budget),
        };
        let mut l = format!("{} {samples} 1/{} f{} u{}", self.method.name(), self.scale, self.filter, self.upsample);
        if !self.separable && self.filter > 1 {
            l.push_str(" 2D");
        }
        if self.shader == Shader::Generic {
            l.push_str(" generic");
        }
        l
    }
}

/// The outputs every record is timed with: the lit composite alone.
const TIMED: Outputs = Outputs::LIGHTING;
/// The outputs every record is judged on.
const JUDGED: Outputs = Outputs { lighting: false, occlusion: true, bounce: true };

fn adaptive(counts: &[u32], budget: f32) -> Samples {
    // Counts are constants of the sweep, all valid.
    let counts = SampleSet::new(counts).unwrap_or(SampleSet::ALL);
    Samples::Adaptive(Adaptive { counts, budget, ..Adaptive::default() })
}

/// The paper's settings: 10 samples, 7×7 filter, 3×3 upsampling (at half resolution).
fn paper(method: Method) -> Case {
    Case {
        method,
        samples: Samples::Uniform(10),
        scale: 2,
        filter: 7,
        upsample: 3,
        separable: true,
        shader: Shader::Specialised,
    }
}

/// The paper's SSDOv: 20 to 50 samples per tile.
fn paper_adaptive() -> Case {
    Case { samples: adaptive(&[20, 30, 40, 50], 30.0), ..paper(Method::Ssdo) }
}

fn converged(method: Method) -> Case {
    Case { samples: Samples::Uniform(50), scale: 1, filter: 1, separable: false, ..paper(method) }
}

/// The shader comparison: each configuration specialised, then generic,
/// over every sample count, every filter kernel and every scale (one at a
/// time from the paper's settings).
fn shader_cases() -> Vec<Case> {
    let mut out = Vec::new();
    for method in [Method::Ssao, Method::Ssdo] {
        out.push(converged(method));
        let base = paper(method);
        let mut varied: Vec<Case> = [10, 20, 30, 40, 50].map(|n| Case { samples: Samples::Uniform(n), ..base }).into();
        varied.extend([1, 3, 5, 9].map(|filter| Case { filter, ..base }));
        varied.extend([1, 4].map(|scale| Case { scale, ..base }));
        for case in varied {
            out.push(case);
            out.push(Case { shader: Shader::Generic, ..case });
        }
    }
    out
}

/// The filter comparison: each kernel in 2D, then separable.
fn filter_cases() -> Vec<Case> {
    let mut out = Vec::new();
    for method in [Method::Ssao, Method::Ssdo] {
        out.push(converged(method));
        for filter in [3, 5, 7, 9] {
            for separable in [false, true] {
                out.push(Case { filter, separable, ..paper(method) });
            }
        }
    }
    out
}

fn cases(quick: bool) -> Vec<Case> {
    let mut out = Vec::new();
    for method in [Method::Ssao, Method::Ssdo] {
        out.push(converged(method));
        let base = paper(method);
        let generic50 = Case { samples: Samples::Uniform(50), shader: Shader::Generic, ..base };
        if quick {
            out.push(base);
            out.push(Case { samples: Samples::Uniform(50), ..base });
            out.push(generic50);
            out.push(Case { scale: 1, ..base });
            out.push(Case { samples: adaptive(&[10, 20, 30, 40, 50], 30.0), ..base });
            continue;
        }
        for n in [10, 20, 30, 40, 50] {
            for scale in [1, 2, 4] {
                out.push(Case { samples: Samples::Uniform(n), scale, ..base });
            }
        }
        for filter in [1, 3, 5, 9] {
            out.push(Case { filter, ..base });
        }
        out.push(Case { upsample: 5, ..base });
        out.push(Case { shader: Shader::Generic, ..base });
        out.push(generic50);
        for budget in [20.0, 30.0, 40.0] {
            out.push(Case { samples: adaptive(&[10, 20, 30, 40, 50], budget), ..base });
        }
    }
    out.push(paper_adaptive());
    out
}

fn luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// The value a method is judged on, per pixel (NaN on the background): SSAO
/// visibility; SSDO's ambient irradiance (environment through open
/// directions + bounce) as luminance over the unoccluded irradiance.
fn judged(
    method: Method,
    occlusion: &[f32],
    bounce: Option<&[f32]>,
    normals: &[f32],
    covered: &[bool],
    env: &ssgi::EnvironmentLight,
) -> Vec<f32> {
    (0..covered.len())
        .map(|i| {
            if !covered[i] {
                return f32::NAN;
            }
            match (method, bounce) {
                (Method::Ssdo, Some(b)) => {
                    let n = Vec3::new(normals[4 * i], normals[4 * i + 1], normals[4 * i + 2]).normalize_or(Vec3::Y);
                    let ambient = Vec3::new(
                        occlusion[4 * i] + b[4 * i],
                        occlusion[4 * i + 1] + b[4 * i + 1],
                        occlusion[4 * i + 2] + b[4 * i + 2],
                    );
                    luminance(ambient) / luminance(ground_truth::environment_irradiance(env, n)).max(1e-6)
                }
                _ => occlusion[i],
            }
        })
        .collect()
}

fn progress_bar(len: u64, label: String) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(len);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} rows, {eta} left")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_message(label);
    bar
}

/// The scene's ground truth at `setup`, from the cache or traced (and cached).
fn ground_truth(setup: &Setup, cache: &Path) -> Result<(GroundTruth, TruthInfo), Error> {
    let key = ground_truth::cache_key(setup);
    let path = cache.join(format!("{key}.f32"));
    let start = std::time::Instant::now();
    let info = |gt: &GroundTruth, cached| TruthInfo {
        scene: setup.scene.name.clone(),
        samples: setup.samples,
        ao_noise: gt.ao_noise,
        ambient_noise: gt.ambient_noise,
        cached,
        seconds: start.elapsed().as_secs_f64(),
    };
    if let Some(gt) = std::fs::read(&path).ok().and_then(|b| GroundTruth::from_bytes(&b)) {
        return Ok((gt.clone(), info(&gt, true)));
    }
    let tracer = Tracer::new(&setup.scene.mesh);
    let bar =
        progress_bar(u64::from(setup.height), format!("ground truth {} ({} rays/px)", setup.scene.name, setup.samples));
    // Without a terminal the bar draws nothing: print a line per 10 % instead.
    let hidden = bar.is_hidden();
    let done = std::sync::atomic::AtomicU32::new(0);
    let report = |n: u32| {
        bar.inc(u64::from(n));
        let d = done.fetch_add(n, std::sync::atomic::Ordering::Relaxed) + n;
        if hidden && d.is_multiple_of((setup.height / 10).max(1)) {
            eprintln!("ground truth {}: {} of {} rows", setup.scene.name, d, setup.height);
        }
    };
    let gt = ground_truth::trace(setup, &tracer, &report);
    bar.finish_and_clear();
    std::fs::create_dir_all(cache).map_err(|source| Error::Io { path: cache.to_path_buf(), source })?;
    crate::output::write_atomic(&path, |tmp| std::fs::write(tmp, gt.to_bytes()).map_err(|e| e.to_string()))?;
    Ok((gt.clone(), info(&gt, false)))
}

/// A scene's ground truth at a frame's size, with what judging against it needs.
struct SceneTruth {
    gt: GroundTruth,
    /// SSDO's judged value: ambient luminance over the unoccluded irradiance.
    ssdo: Vec<f32>,
    covered: Vec<bool>,
    normals: Vec<f32>,
    environment: ssgi::EnvironmentLight,
    info: TruthInfo,
}

impl SceneTruth {
    /// The error against this truth of `frame`'s pipeline (judged outputs),
    /// run once more.
    fn errors(&self, gpu: &Gpu, frame: &SceneFrame, method: Method) -> Result<Errors, Error> {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        frame.pipeline.encode(&mut encoder, &frame.inputs())?;
        gpu.queue.submit([encoder.finish()]);
        gpu.finish()?;
        let p = &frame.pipeline;
        let occlusion = gpu.read_texture(p.occlusion().ok_or_else(|| Error::gpu("no occlusion output"))?)?;
        let bounce = p.bounce().map(|b| gpu.read_texture(b)).transpose()?;
        let values = judged(method, &occlusion, bounce.as_deref(), &self.normals, &self.covered, &self.environment);
        let reference = if method == Method::Ssao { &self.gt.ao } else { &self.ssdo };
        Ok(metrics::compare(&values, reference, self.gt.width, self.gt.height))
    }
}

/// The truth of the G-buffer `frame` rendered last, `samples` rays a pixel
/// from ray set `seed`: from the cache, or traced and cached.
fn scene_truth(gpu: &Gpu, frame: &SceneFrame, samples: u32, seed: u32, cache: &Path) -> Result<SceneTruth, Error> {
    let depth = gpu.read_texture(&frame.renderer.gbuffer.depth)?;
    let normals = gpu.read_texture(&frame.renderer.gbuffer.normals)?;
    let far = frame.camera.far_depth();
    let covered: Vec<bool> = depth.iter().map(|&d| d != far && d.is_finite()).collect();
    let scene = &frame.scene;
    let (width, height) = frame.pipeline.size();
    let setup = Setup {
        scene,
        camera: frame.camera,
        width,
        height,
        depth: &depth,
        normals: &normals,
        radius: scene.radius,
        environment: scene.environment,
        samples,
        seed,
    };
    let (gt, info) = ground_truth(&setup, cache)?;
    eprintln!(
        "ground truth {}: {} rays/px, noise {:.4} (AO) {:.4} (SSDO), {}",
        scene.name,
        info.samples,
        info.ao_noise,
        info.ambient_noise,
        if info.cached { "cached".to_string() } else { format!("{:.1} s", info.seconds) }
    );
    let ssdo = (0..covered.len())
        .map(|i| {
            if !covered[i] {
                return f32::NAN;
            }
            let n = Vec3::new(normals[4 * i], normals[4 * i + 1], normals[4 * i + 2]).normalize_or(Vec3::Y);
            luminance(Vec3::from(gt.ambient[i]))
                / luminance(ground_truth::environment_irradiance(&scene.environment, n)).max(1e-6)
        })
        .collect();
    Ok(SceneTruth { gt, ssdo, covered, normals, environment: scene.environment, info })
}

/// Runs the sweep.
pub fn run(gpu: &Gpu, options: &Options) -> Result<Results, Error> {
    let mut records = Vec::new();
    let mut ratios = Vec::new();
    let mut truths = Vec::new();
    if options.sweep == Sweep::Triangles {
        return triangles(gpu, options);
    }
    let size = (options.width, options.height);
    let fetch_rates = fetch::measure(gpu, &DEFAULT_VARIANTS, size, options.warmup, options.frames)?;
    for r in &fetch_rates {
        eprintln!("fetch rate {:?} {:?}: {:.0} M/s", r.pattern, r.texel, r.per_ms / 1e3);
    }
    let all = match options.sweep {
        Sweep::All => cases(options.quick),
        Sweep::Filters => filter_cases(),
        Sweep::Shaders => shader_cases(),
        Sweep::Triangles => Vec::new(),
    };
    for name in &options.scenes {
        let scene = Scene::load(name)?;
        let (w, h) = (options.width, options.height);
        // The G-buffer the ground truth starts from.
        let probe = SceneFrame::new(gpu, &DEFAULT_VARIANTS, scene.clone(), Config::default(), true, w, h)?;
        probe.render(gpu)?;
        let SceneTruth { gt, ssdo: gt_ssdo, covered, normals, info, .. } =
            scene_truth(gpu, &probe, options.gt_samples, 0, &options.cache)?;
        let covered_fraction = covered.iter().filter(|&&c| c).count() as f64 / covered.len().max(1) as f64;
        truths.push(info);
        // The composite (composite.wgsl) with the ground truth's ambient light;
        // None on the background, where both images show the environment.
        let albedo = gpu.read_texture(&probe.renderer.gbuffer.albedo)?;
        let direct = gpu.read_texture(&probe.renderer.gbuffer.direct)?;
        let truth_lighting = |method: Method| -> Vec<Option<[f32; 3]>> {
            (0..covered.len())
                .map(|i| {
                    if !covered[i] {
                        return None;
                    }
                    let n = Vec3::new(normals[4 * i], normals[4 * i + 1], normals[4 * i + 2]).normalize_or(Vec3::Y);
                    let ambient = match method {
                        Method::Ssdo => Vec3::from(gt.ambient[i]),
                        _ => ground_truth::environment_irradiance(&scene.environment, n) * gt.ao[i],
                    };
                    let [a, d] = [&albedo, &direct].map(|t| Vec3::new(t[4 * i], t[4 * i + 1], t[4 * i + 2]));
                    Some((d.max(Vec3::ZERO) + a * std::f32::consts::FRAC_1_PI * ambient).to_array())
                })
                .collect()
        };
        let truth_final = [Method::Ssao, Method::Ssdo].map(truth_lighting);
        drop(probe);
        if let Some(dir) = &options.images {
            std::fs::create_dir_all(dir).map_err(|source| Error::Io { path: dir.clone(), source })?;
            let shade = |v: f32| if v.is_nan() { 1.0 } else { v };
            crate::output::write_png_gray(&dir.join(format!("truth-{name}-ao.png")), w, h, |i| shade(gt.ao[i]))?;
            crate::output::write_png_gray(&dir.join(format!("truth-{name}-ssdo.png")), w, h, |i| {
                shade(gt_ssdo[i] * 0.8)
            })?;
        }

        let mut converged_values: Vec<(Method, Vec<f32>)> = Vec::new();
        let mut two_d_values: Vec<(TwinKey, Vec<f32>)> = Vec::new();
        let first_record = records.len();
        for (k, case) in all.iter().enumerate() {
            let config = case.config(TIMED);
            let frame = SceneFrame::new(gpu, &DEFAULT_VARIANTS, scene.clone(), config, true, w, h)?;
            let mut raster = |e: &mut wgpu::CommandEncoder| frame.renderer.encode(e, &frame.camera);
            let times =
                time_passes(gpu, &frame.pipeline, &frame.inputs(), Some(&mut raster), options.warmup, options.frames)?;
            let p = &frame.pipeline;
            // The same configuration with its full-resolution signals, for the
            // error: a second pipeline on the G-buffer the timing left.
            let judged_config = Config { outputs: JUDGED, ..*p.config() };
            let judge =
                ssgi::Pipeline::new(&gpu.device, &gpu.queue, &DEFAULT_VARIANTS, judged_config, &frame.inputs())?;
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            judge.encode(&mut encoder, &frame.inputs())?;
            gpu.queue.submit([encoder.finish()]);
            gpu.finish()?;
            let occlusion = gpu.read_texture(judge.occlusion().ok_or_else(|| Error::gpu("no occlusion output"))?)?;
            let bounce = judge.bounce().map(|b| gpu.read_texture(b)).transpose()?;
            drop(judge);
            let values = judged(case.method, &occlusion, bounce.as_deref(), &normals, &covered, &scene.environment);
            let reference = if case.method == Method::Ssao { &gt.ao } else { &gt_ssdo };
            let errors: Errors = metrics::compare(&values, reference, w, h);
            let twin = |c: &Case| (c.method, format!("{:?}", c.samples), c.scale, c.filter, c.upsample);
            let rmse_vs_2d = if case.shader == Shader::Generic {
                None
            } else if case.separable {
                two_d_values
                    .iter()
                    .find(|(k, _)| *k == twin(case))
                    .map(|(_, v)| metrics::compare(&values, v, w, h).rmse)
            } else {
                two_d_values.push((twin(case), values.clone()));
                None
            };
            let vs_converged = match converged_values.iter().find(|(m, _)| *m == case.method) {
                Some((_, c)) => metrics::compare(&values, c, w, h).rmse,
                None => {
                    let masked: Vec<f32> = values.clone();
                    converged_values.push((case.method, masked));
                    0.0
                }
            };
            let (samples, counts, budget, mean_samples) = match case.samples {
                Samples::Uniform(n) => (serde_json::json!(n), None, None, f64::from(n)),
                Samples::Adaptive(a) => (
                    serde_json::json!("adaptive"),
                    Some(a.counts.counts()),
                    Some(a.budget),
                    crate::frame::read_adaptive(gpu, p)?.mean_samples_per_covered_pixel,
                ),
            };
            let passes: Vec<(String, f64)> =
                times.passes.iter().cloned().zip(times.median_ms.iter().copied()).collect();
            let flip = match p.lighting() {
                Some(lighting) => {
                    let test: Vec<[f32; 3]> =
                        gpu.read_texture(lighting)?.chunks_exact(4).map(|c| [c[0], c[1], c[2]]).collect();
                    let truth = &truth_final[usize::from(case.method == Method::Ssdo)];
                    let reference: Vec<[f32; 3]> = truth.iter().zip(&test).map(|(t, x)| t.unwrap_or(*x)).collect();
                    Some(metrics::flip(&reference, &test, w, h, crate::output::PREVIEW_EXPOSURE))
                }
                None => None,
            };
            // The GI passes (after the raster pass) with the keys of their variants.
            let gi = passes.iter().skip(times.passes.len() - p.variants().len());
            let keyed: Vec<_> = p.variants().iter().zip(gi).map(|(v, (n, ms))| (v.key, n.clone(), *ms)).collect();
            let fetch_bounds =
                fetch::bounds(&config, p.size(), p.compute_size(), covered_fraction, &keyed, &fetch_rates);
            let record = Record {
                scene: name.clone(),
                faces: scene.object_faces,
                method: case.method.name().into(),
                samples,
                counts,
                budget,
                mean_samples,
                scale: case.scale,
                filter: case.filter,
                filter_mode: match (case.filter, case.separable) {
                    (0..=1, _) => "off".into(),
                    (_, true) => "separable".into(),
                    (_, false) => "2d".into(),
                },
                upsample: case.upsample,
                shader: case.shader.name().into(),
                outputs: TIMED.names().join(","),
                ms: times.total_ms(&["gbuffer"]),
                gbuffer_ms: passes.iter().find(|(n, _)| n == "gbuffer").map(|p| p.1).unwrap_or(0.0),
                passes,
                rmse: errors.rmse,
                bias: errors.bias,
                p99: errors.p99,
                ssim: errors.ssim,
                rmse_vs_converged: vs_converged,
                rmse_vs_2d,
                gpu_bytes: p.allocated_bytes(),
                fetch_bounds,
                flip,
            };
            eprintln!(
                "[{}/{}] {name} {} samples {} scale {} filter {} ({}) upsample {} {}: {:.1} ms, rmse {:.4}",
                k + 1,
                all.len(),
                record.method,
                record.samples,
                record.scale,
                record.filter,
                record.filter_mode,
                record.upsample,
                record.shader,
                record.ms,
                record.rmse
            );
            records.push(record);
        }
        let pairs = ratio_pairs(options.sweep, &all, &records[first_record..]);
        for (n, (comparison, a, b, passes)) in pairs.iter().enumerate() {
            let frame = |c: &Case, outputs| {
                SceneFrame::new(gpu, &DEFAULT_VARIANTS, scene.clone(), c.config(outputs), true, w, h)
            };
            let fa = frame(&a.0, a.1)?;
            // An A / A pair times one pipeline against itself.
            let fb = if a == b { None } else { Some(frame(&b.0, b.1)?) };
            let pair = ratio::Pair {
                name: comparison.clone(),
                a: (&fa, outputs_label(&a.0, a.1)),
                b: (fb.as_ref().unwrap_or(&fa), outputs_label(&b.0, b.1)),
            };
            for r in ratio::measure(gpu, name, &pair, passes, options.rounds)? {
                eprintln!(
                    "[ratio {}/{}] {} {}: {} ({} against {}, {})",
                    n + 1,
                    pairs.len(),
                    r.scene,
                    r.name,
                    r.spread(),
                    r.b,
                    r.a,
                    r.pass
                );
                ratios.push(r);
            }
        }
    }
    Ok(Results {
        command: String::new(),
        device: gpu.describe(),
        width: options.width,
        height: options.height,
        frames: options.frames,
        ground_truth: truths,
        fetch_rates,
        records,
        ratios,
    })
}

/// The GI time of the same mesh at two triangle counts (the dragon's
/// `res2` and `res4` scans, both framed as `ssgi render --scene PATH` frames
/// them), SSAO and SSDO at the paper's settings, interleaved: the GI should
/// not depend on the geometry, only on the pixels.
fn triangles(gpu: &Gpu, options: &Options) -> Result<Results, Error> {
    let assets = crate::scenes::assets_dir();
    let load = |file: &str| Scene::load(&assets.join(file).to_string_lossy());
    let (w, h) = (options.width, options.height);
    let mut ratios = Vec::new();
    for method in [Method::Ssao, Method::Ssdo] {
        let config = paper(method).config(TIMED);
        let frame = |scene| SceneFrame::new(gpu, &DEFAULT_VARIANTS, scene, config, true, w, h);
        let coarse = frame(load("dragon_vrip_res4.obj.gz")?)?;
        let fine = frame(load("dragon_vrip_res2_dedup.obj.gz")?)?;
        let faces = |f: &SceneFrame| format!("{} faces", f.scene.object_faces);
        let pair = ratio::Pair {
            name: format!("{}: more / fewer triangles", method.name()),
            a: (&coarse, faces(&coarse)),
            b: (&fine, faces(&fine)),
        };
        for r in ratio::measure(gpu, "dragon (OBJ)", &pair, &["GI"], options.rounds)? {
            eprintln!("{}: {} ({} against {})", r.name, r.spread(), r.b, r.a);
            ratios.push(r);
        }
    }
    Ok(Results {
        command: String::new(),
        device: gpu.describe(),
        width: w,
        height: h,
        frames: options.frames,
        ground_truth: Vec::new(),
        fetch_rates: Vec::new(),
        records: Vec::new(),
        ratios,
    })
}

/// A case and the outputs it computes.
type Timed = (Case, Outputs);

fn outputs_label(case: &Case, outputs: Outputs) -> String {
    format!("{} → {}", case.label(), outputs.names().join(","))
}

/// The comparisons a sweep reports, each as (name, A, B, passes compared):
/// the ratio is B's time over A's.
fn ratio_pairs(sweep: Sweep, cases: &[Case], records: &[Record]) -> Vec<(String, Timed, Timed, Vec<&'static str>)> {
    let mut out = Vec::new();
    let timed = |c: Case| (c, TIMED);
    let gi = || vec!["GI"];
    match sweep {
        Sweep::All => {
            for method in [Method::Ssao, Method::Ssdo] {
                let m = method.name();
                let base = paper(method);
                out.push((format!("{m}: A / A (control)"), timed(base), timed(base), gi()));
                out.push((format!("{m}: full / half resolution"), timed(base), timed(Case { scale: 1, ..base }), gi()));
                out.push((
                    format!("{m}: separate upsample + composite / fused resolve"),
                    timed(base),
                    (base, Outputs::ALL),
                    gi(),
                ));
                let fifty = Case { samples: Samples::Uniform(50), ..base };
                out.push((
                    format!("{m}: generic / specialised at 50 samples"),
                    timed(fifty),
                    timed(Case { shader: Shader::Generic, ..fifty }),
                    vec!["GI", m],
                ));
                if let Some(a) = adaptive_pick(records, method) {
                    out.push((format!("{m}: uniform 50 / adaptive"), timed(a), timed(fifty), gi()));
                }
            }
            out.push(("SSDO / SSAO".into(), timed(paper(Method::Ssao)), timed(paper(Method::Ssdo)), gi()));
        }
        Sweep::Shaders => {
            for pair in
                cases.windows(2).filter(|p| p[0].shader == Shader::Specialised && p[1].shader == Shader::Generic)
            {
                let m = pair[0].method.name();
                out.push((
                    format!("{m}: generic / specialised"),
                    timed(pair[0]),
                    timed(pair[1]),
                    vec!["GI", m, "filter", "resolve"],
                ));
            }
        }
        Sweep::Triangles => {}
        Sweep::Filters => {
            for pair in cases.windows(2).filter(|p| !p[0].separable && p[1].separable && p[0].filter == p[1].filter) {
                out.push((
                    format!("{}: 2D / separable filter", pair[0].method.name()),
                    timed(pair[1]),
                    timed(pair[0]),
                    vec!["GI", "filter"],
                ));
            }
        }
    }
    out
}

/// The adaptive configuration to time against uniform 50 at the paper's
/// settings: the fastest whose sampling error (RMSE against the converged
/// result) is at most uniform 50's, else the one with the least.
fn adaptive_pick(records: &[Record], method: Method) -> Option<Case> {
    let m = method.name();
    let uniform50 = records.iter().find(|r| {
        r.method == m
            && r.samples == serde_json::json!(50)
            && r.scale == 2
            && r.filter == 7
            && r.shader == "specialised"
    })?;
    let adaptive: Vec<&Record> = records.iter().filter(|r| r.method == m && r.budget.is_some()).collect();
    let pick = adaptive
        .iter()
        .filter(|r| r.rmse_vs_converged <= uniform50.rmse_vs_converged)
        .min_by(|a, b| a.ms.total_cmp(&b.ms))
        .or_else(|| adaptive.iter().min_by(|a, b| a.rmse_vs_converged.total_cmp(&b.rmse_vs_converged)))?;
    Case::of(pick)
}

/// Indices of the records on the Pareto front (no other is both faster and more accurate).
pub fn pareto_front(records: &[&Record]) -> Vec<usize> {
    pareto_front_by(records, |r| r.rmse)
}

/// The Pareto front of time against the error `error`.
fn pareto_front_by(records: &[&Record], error: fn(&Record) -> f32) -> Vec<usize> {
    (0..records.len())
        .filter(|&i| {
            let (ms, e) = (records[i].ms, error(records[i]));
            !records
                .iter()
                .enumerate()
                .any(|(j, r)| j != i && r.ms <= ms && error(r) <= e && (r.ms < ms || error(r) < e))
        })
        .collect()
}

fn label(r: &Record) -> String {
    let samples = match &r.budget {
        Some(b) => format!("adaptive {}", b),
        None => r.samples.to_string(),
    };
    format!("{} {} 1/{} f{} u{}", r.method, samples, r.scale, r.filter, r.upsample)
}

/// The paper's Table 1 (Radeon HD 4850, frame FPS), for comparison.
const PAPER_TABLE: [(&str, u32, u32, u32, u32); 4] = [
    ("dragon", 201_037, 146, 104, 85),
    ("buddha", 290_939, 126, 95, 74),
    ("cornell", 30, 199, 142, 104),
    ("boxes", 2_294, 191, 130, 95),
];

fn find<'a>(results: &'a Results, scene: &str, case: Case) -> Option<&'a Record> {
    results.records.iter().find(|r| {
        r.scene == scene
            && r.method == case.method.name()
            && r.scale == case.scale
            && r.filter == case.filter
            && r.upsample == case.upsample
            && r.shader == case.shader.name()
            && (r.filter_mode == "separable") == (case.separable && case.filter > 1)
            && match case.samples {
                Samples::Uniform(n) => r.samples == serde_json::json!(n),
                Samples::Adaptive(a) => {
                    r.budget == Some(a.budget) && r.counts.as_deref() == Some(&a.counts.counts()[..])
                }
            }
    })
}

/// The Markdown report: Table 1, the targets, and every record per scene.
pub fn markdown(results: &Results) -> String {
    let command = if results.command.is_empty() { "(not recorded)" } else { results.command.as_str() };
    let mut md = String::new();
    let fps = |ms: f64| if ms > 0.0 { 1000.0 / ms } else { 0.0 };
    md.push_str(&format!(
        "# ssgi bench\n\n`{command}`\n\nDevice: {}. {}×{}, median of {} frames per pass after warm-up.\n\n",
        results.device, results.width, results.height, results.frames
    ));
    if results.records.is_empty() {
        // A run of ratios alone (`--triangles`).
        md.push_str(&ratio_table(results));
        return md;
    }
    md.push_str("## Ground truth\n\n| scene | rays/px | own noise (RMSE), AO | own noise, SSDO |\n|---|---|---|---|\n");
    for t in &results.ground_truth {
        md.push_str(&format!("| {} | {} | {:.4} | {:.4} |\n", t.scene, t.samples, t.ao_noise, t.ambient_noise));
    }
    md.push_str("\n## Table 1\n\nFrame FPS = 1000 / (G-buffer + GI ms); GI FPS = 1000 / GI ms. 10 samples, 7×7 filter, 3×3 upsampling from half resolution; SSDOv: 20 to 50 samples per tile, budget 30. Paper: ATI Radeon HD 4850, frame FPS.\n\n");
    md.push_str("| scene | faces (paper) | SSAO paper | SSAO frame / GI FPS | SSAO RMSE | SSDO paper | SSDO frame / GI FPS | SSDO RMSE | SSDOv paper | SSDOv frame / GI FPS | SSDOv RMSE |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (scene, faces, pa, pd, pv) in PAPER_TABLE {
        let cell = |r: Option<&Record>| match r {
            Some(r) => {
                (format!("{:.1} / {:.1}", fps(r.gbuffer_ms + r.ms), fps(r.ms)), format!("{:.4}", r.rmse), r.faces)
            }
            None => ("–".into(), "–".into(), 0),
        };
        let (a, ae, f) = cell(find(results, scene, paper(Method::Ssao)));
        let (d, de, _) = cell(find(results, scene, paper(Method::Ssdo)));
        let (v, ve, _) = cell(find(results, scene, paper_adaptive()));
        if f == 0 {
            continue;
        }
        md.push_str(&format!(
            "| {scene} | {f} ({faces}) | {pa} | {a} | {ae} | {pd} | {d} | {de} | {pv} | {v} | {ve} |\n"
        ));
    }

    md.push_str(&targets(results));
    md.push_str(&ratio_table(results));
    if results.records.iter().any(|r| r.filter_mode == "2d" && r.filter > 1) {
        md.push_str("## Separable against 2D filter\n\nFilter ms: the filter passes' medians (2D: one pass; separable: x + y). RMSE against the ground truth; the last column is the RMSE between the two filters' outputs.\n\n| scene | method | kernel | 2D filter ms | separable ms | 2D RMSE | separable RMSE | separable vs 2D |\n|---|---|---|---|---|---|---|---|\n");
        let filter_ms =
            |r: &Record| r.passes.iter().filter(|(n, _)| n.starts_with("filter")).map(|(_, t)| t).sum::<f64>();
        for sep in results.records.iter().filter(|r| r.filter_mode == "separable") {
            let Some(twin) = results.records.iter().find(|r| {
                r.filter_mode == "2d"
                    && r.scene == sep.scene
                    && r.method == sep.method
                    && r.filter == sep.filter
                    && r.scale == sep.scale
                    && r.samples == sep.samples
            }) else {
                continue;
            };
            md.push_str(&format!(
                "| {} | {} | {} | {:.2} | {:.2} | {:.4} | {:.4} | {:.4} |\n",
                sep.scene,
                sep.method,
                sep.filter,
                filter_ms(twin),
                filter_ms(sep),
                twin.rmse,
                sep.rmse,
                sep.rmse_vs_2d.unwrap_or(f32::NAN)
            ));
        }
        md.push('\n');
    }
    md.push_str(&shader_comparison(results));
    md.push_str(&fetch_limit(results));

    md.push_str("## All configurations\n\n| scene | method | samples | mean spp | scale | filter | upsample | shader | GI ms | RMSE | bias | p99 | SSIM | FLIP (final image) | RMSE vs converged | GPU MB |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in &results.records {
        let samples = match r.budget {
            Some(b) => format!("adaptive {:?} budget {b}", r.counts.clone().unwrap_or_default()),
            None => r.samples.to_string(),
        };
        md.push_str(&format!(
            "| {} | {} | {} | {:.1} | 1/{} | {} | {} | {} | {:.2} | {:.4} | {:+.4} | {:.4} | {:.3} | {} | {:.4} | {:.2} |\n",
            r.scene,
            r.method,
            samples,
            r.mean_samples,
            r.scale,
            r.filter,
            r.upsample,
            r.shader,
            r.ms,
            r.rmse,
            r.bias,
            r.p99,
            r.ssim,
            r.flip.map_or("–".into(), |f| format!("{f:.4}")),
            r.rmse_vs_converged,
            r.gpu_bytes as f64 / 1e6
        ));
    }
    md
}

/// The interleaved ratio `name` of `scene` over `pass`.
fn ratio_of<'a>(results: &'a Results, scene: &str, name: &str, pass: &str) -> Option<&'a Ratio> {
    results.ratios.iter().find(|r| r.scene == scene && r.name == name && r.pass == pass)
}

fn met(ok: bool) -> &'static str {
    if ok {
        "met"
    } else {
        "missed"
    }
}

/// The targets of the sweep, per scene, each stated met or missed. Every
/// ratio is an interleaved one: the median of the per-round ratios, with the
/// interquartile range in brackets.
fn targets(results: &Results) -> String {
    let mut md = String::from("\n## Targets\n\nTimes are the GI computing the lit composite alone (`--outputs final`: the fused resolve). Ratios: median of interleaved rounds (interquartile range).\n\n");
    for scene in results.records.iter().map(|r| r.scene.clone()).collect::<std::collections::BTreeSet<_>>() {
        let s = scene.as_str();
        md.push_str(&format!("### {s}\n\n"));
        if let Some(r) = ratio_of(results, s, "SSDO / SSAO", "GI") {
            md.push_str(&format!(
                "- SSDO / SSAO time at the paper's settings: {} (target ≤ 1.25, the paper 1.40: {})\n",
                r.spread(),
                met(r.ratio <= 1.25)
            ));
        }
        for (case, limit) in
            [(paper(Method::Ssdo), 40.0), (Case { samples: Samples::Uniform(20), ..paper(Method::Ssao) }, 29.0)]
        {
            if let Some(r) = find(results, s, case) {
                md.push_str(&format!(
                    "- {}: GI {:.1} ms (target ≤ {limit} ms on the dragon: {})\n",
                    case.label(),
                    r.ms,
                    if s == "dragon" { met(r.ms <= limit) } else { "not a target here" }
                ));
            }
        }
        if let Some(r) = find(results, s, paper(Method::Ssdo)) {
            let (resolve, occlusion) = (pass_ms(r, "resolve"), pass_ms(r, "ssdo"));
            md.push_str(&format!(
                "- SSDO 10 samples: the fused resolve {resolve:.1} ms against the occlusion pass {occlusion:.1} ms, {:.2}× (target ≤ 1: {}); GPU memory {:.1} MB (target ≤ 16: {})\n",
                resolve / occlusion,
                met(resolve <= occlusion),
                r.gpu_bytes as f64 / 1e6,
                met(r.gpu_bytes as f64 <= 16e6)
            ));
        }
        for method in [Method::Ssao, Method::Ssdo] {
            let m = method.name();
            if let Some(r) = ratio_of(results, s, &format!("{m}: A / A (control)"), "GI") {
                md.push_str(&format!(
                    "- {m}: the same pipeline against itself (control): {}, extremes {:.2}–{:.2}\n",
                    r.spread(),
                    r.min,
                    r.max
                ));
            }
            if let (Some(r), Some(full), Some(half)) = (
                ratio_of(results, s, &format!("{m}: full / half resolution"), "GI"),
                find(results, s, Case { scale: 1, ..paper(method) }),
                find(results, s, paper(method)),
            ) {
                let rmse = half.rmse / full.rmse.max(1e-9);
                md.push_str(&format!(
                    "- {m}: half resolution is {}× faster than full (target ≥ 3: {}) at {rmse:.2}× its RMSE (target ≤ 1.1: {})\n",
                    r.spread(),
                    met(r.ratio >= 3.0),
                    met(rmse <= 1.1)
                ));
            }
            if let Some(r) = ratio_of(results, s, &format!("{m}: separate upsample + composite / fused resolve"), "GI")
            {
                md.push_str(&format!(
                    "- {m}: GI time of the separate upsampling and composite over the fused resolve's: {} (above 1: the fused resolve is faster)\n",
                    r.spread()
                ));
            }
            let uniform50 = find(results, s, Case { samples: Samples::Uniform(50), ..paper(method) });
            if let (Some(u), Some(r)) = (uniform50, ratio_of(results, s, &format!("{m}: uniform 50 / adaptive"), "GI"))
            {
                let picked = results
                    .records
                    .iter()
                    .find(|x| x.scene == s && x.method == m && x.budget.is_some() && outputs_label_of(x) == r.a);
                if let Some(a) = picked {
                    let reaches = a.rmse_vs_converged <= u.rmse_vs_converged;
                    md.push_str(&format!(
                        "- {m}: adaptive (budget {}) {} uniform-50's sampling error ({:.4}, RMSE against the converged result) at {:.4}, in {}× less time (target: reach it ≥ 1.5× faster: {})\n",
                        a.budget.unwrap_or(0.0),
                        if reaches { "reaches" } else { "does not reach" },
                        u.rmse_vs_converged,
                        a.rmse_vs_converged,
                        r.spread(),
                        met(reaches && r.ratio >= 1.5)
                    ));
                }
            }
            for pass in ["GI", m] {
                if let Some(r) = ratio_of(results, s, &format!("{m}: generic / specialised at 50 samples"), pass) {
                    let target =
                        if pass == "GI" { format!(" (target ≥ 2: {})", met(r.ratio >= 2.0)) } else { String::new() };
                    md.push_str(&format!(
                        "- {m}: generic over specialised time at 50 samples, {}: {}{target}\n",
                        if pass == "GI" { "the whole GI".to_string() } else { format!("the {pass} pass") },
                        r.spread(),
                    ));
                }
            }
            if let Some(c) = find(results, s, converged(method)) {
                md.push_str(&format!(
                    "- {m}: the method's own error (50 samples, full resolution, unfiltered, against the ground truth): RMSE {:.4}, bias {:+.4}\n",
                    c.rmse, c.bias
                ));
            }
        }
        md.push('\n');
    }
    md
}

/// The label a record's configuration has in the ratios.
fn outputs_label_of(r: &Record) -> String {
    Case::of(r).map_or_else(String::new, |case| outputs_label(&case, TIMED))
}

/// Every interleaved ratio of the run.
fn ratio_table(results: &Results) -> String {
    if results.ratios.is_empty() {
        return String::new();
    }
    let mut md = String::from("## Ratios\n\nEach from interleaved rounds in one run (A, B, then B, A, …): ratio = B ms / A ms per round; the median, its interquartile range and its extremes. The A / A control times one pipeline against itself: its spread is the machine's noise.\n\n| scene | comparison | pass | A | B | A ms | B ms | ratio (IQR) | min–max | rounds |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for r in &results.ratios {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {:.2} | {:.2} | {} | {:.2}–{:.2} | {} |\n",
            r.scene,
            r.name,
            r.pass,
            r.a,
            r.b,
            r.a_ms,
            r.b_ms,
            r.spread(),
            r.min,
            r.max,
            r.rounds
        ));
    }
    md.push('\n');
    md
}

/// The fetch rates, then each pass of the paper's configurations against its fetch bound.
fn fetch_limit(results: &Results) -> String {
    if results.fetch_rates.is_empty() {
        return String::new();
    }
    let mut md = format!(
        "## The limit: texture fetch rate\n\nMicrobenchmark (shader_templates/fetch_rate.wgsl): {} point-sampled `textureSampleLevel` fetches per invocation over a {}×{} texture, minus the same kernel without the fetches; median of {} runs.\n\n| pattern | texel | fetches/s | ms with fetches | ms without |\n|---|---|---|---|---|\n",
        ssgi::constants::FETCH_RATE_FETCHES,
        results.width,
        results.height,
        results.frames
    );
    for r in &results.fetch_rates {
        md.push_str(&format!(
            "| {:?} | {:?} | {:.0} M | {:.2} | {:.2} |\n",
            r.pattern,
            r.texel,
            r.per_ms / 1e3,
            r.fetch_ms,
            r.alu_ms
        ));
    }
    md.push_str("\nEach pass at the paper's settings against the time its fetches alone take at those rates (a lower bound: conditional reads are not counted). Target: ms / bound ≤ 2.\n\n| scene | method | pass | ms | M fetches | bound ms | ms / bound |\n|---|---|---|---|---|---|---|\n");
    let mut within = (0, 0);
    for method in [Method::Ssao, Method::Ssdo] {
        for r in results.records.iter().filter(|r| {
            r.method == method.name()
                && r.shader == "specialised"
                && r.samples == serde_json::json!(10)
                && r.scale == 2
                && r.filter == 7
                && r.upsample == 3
                && r.filter_mode == "separable"
        }) {
            for b in &r.fetch_bounds {
                let ratio = b.ms / b.bound_ms;
                // An unknown bound (a rate within the noise) counts neither way.
                if !ratio.is_nan() {
                    within.1 += 1;
                    within.0 += usize::from(ratio <= 2.0);
                }
                md.push_str(&format!(
                    "| {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.1} |\n",
                    r.scene, r.method, b.pass, b.ms, b.mfetches, b.bound_ms, ratio
                ));
            }
        }
    }
    md.push_str(&format!("\n{} of {} passes are within 2× of their fetch bound.\n\n", within.0, within.1));
    md
}

/// Median ms of the passes of `r` whose names start with `prefix`, summed.
fn pass_ms(r: &Record, prefix: &str) -> f64 {
    r.passes.iter().filter(|(n, _)| n.starts_with(prefix)).map(|(_, t)| t).sum()
}

/// Each specialised configuration against its generic twin (interleaved
/// ratios), then the medians per sample count, kernel and scale.
fn shader_comparison(results: &Results) -> String {
    let pairs: Vec<(&Record, &Record)> = results
        .records
        .iter()
        .filter(|g| g.shader == "generic")
        .filter_map(|g| {
            let twin = results.records.iter().find(|s| {
                s.shader == "specialised"
                    && (&s.scene, &s.method, &s.samples, s.scale, s.filter, s.upsample, &s.filter_mode)
                        == (&g.scene, &g.method, &g.samples, g.scale, g.filter, g.upsample, &g.filter_mode)
            })?;
            Some((twin, g))
        })
        .collect();
    // The interleaved ratio of a pair over `pass` ("occlusion": the method's own pass).
    let ratio = |s: &Record, pass: &str| -> Option<&Ratio> {
        let pass = if pass == "occlusion" { s.method.as_str() } else { pass };
        let label = outputs_label_of(s);
        results
            .ratios
            .iter()
            .find(|r| r.scene == s.scene && r.name.contains("generic / specialised") && r.a == label && r.pass == pass)
    };
    let pairs: Vec<_> = pairs.into_iter().filter(|(s, _)| ratio(s, "GI").is_some()).collect();
    if pairs.is_empty() {
        return String::new();
    }
    let cell = |r: Option<&Ratio>| r.map_or("–".into(), Ratio::spread);
    let mut md = String::from(
        "## Specialised against generic\n\nThe same passes as one generic shader per pass (sample count, Halton set, kernels and scale in a uniform). Ratio = generic ms / specialised ms (how many times faster the specialised variant is), the median of interleaved rounds with its interquartile range, for the whole GI and for the passes the parameters live in.\n\n| scene | method | samples | filter | scale | specialised GI ms | generic GI ms | GI ratio | occlusion pass ratio | filter ratio | resolve ratio | RMSE specialised / generic |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (s, g) in &pairs {
        md.push_str(&format!(
            "| {} | {} | {} | {} | 1/{} | {:.2} | {:.2} | {} | {} | {} | {} | {:.4} / {:.4} |\n",
            s.scene,
            s.method,
            s.samples,
            s.filter,
            s.scale,
            s.ms,
            g.ms,
            cell(ratio(s, "GI")),
            cell(ratio(s, "occlusion")),
            cell(ratio(s, "filter")),
            cell(ratio(s, "resolve")),
            s.rmse,
            g.rmse
        ));
    }
    let median = |mut v: Vec<f64>| {
        v.retain(|x| x.is_finite());
        v.sort_by(f64::total_cmp);
        if v.is_empty() {
            f64::NAN
        } else {
            v[v.len() / 2]
        }
    };
    let paper_rest = |r: &Record| r.filter == 7 && r.scale == 2;
    md.push_str("\nMedians over scenes and methods of the per-pair ratios (the paper's settings but the one parameter):\n\n| parameter | value | GI ratio | its pass's ratio |\n|---|---|---|---|\n");
    let mut row = |parameter: &str, value: String, pass: Option<&str>, keep: &dyn Fn(&Record) -> bool| {
        let sel: Vec<_> = pairs.iter().filter(|(s, _)| keep(s)).collect();
        if sel.is_empty() {
            return;
        }
        let of = |p: &str| median(sel.iter().filter_map(|(s, _)| ratio(s, p)).map(|r| r.ratio).collect());
        let its = match pass {
            Some(p) => format!("{:.2} ({p})", of(p)),
            None => "–".into(),
        };
        md.push_str(&format!("| {parameter} | {value} | {:.2} | {its} |\n", of("GI")));
    };
    for n in [10u64, 20, 30, 40, 50] {
        row("samples", n.to_string(), Some("occlusion"), &|s| s.samples == serde_json::json!(n) && paper_rest(s));
    }
    let ten = |s: &Record| s.samples == serde_json::json!(10);
    for k in [1u32, 3, 5, 7, 9] {
        let pass = (k > 1).then_some("filter");
        row("filter kernel", k.to_string(), pass, &|s| s.filter == k && s.scale == 2 && ten(s));
    }
    for scale in [1u32, 2, 4] {
        let pass = (scale > 1).then_some("resolve");
        row("scale", format!("1/{scale}"), pass, &|s| s.scale == scale && s.filter == 7 && ten(s));
    }
    md.push('\n');
    md
}

/// A Pareto chart per scene (x = GI ms, log; y = RMSE), as PNG and SVG.
pub fn charts(results: &Results, out: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut written = Vec::new();
    let scenes: std::collections::BTreeSet<String> = results.records.iter().map(|r| r.scene.clone()).collect();
    for scene in scenes {
        let records: Vec<&Record> = results.records.iter().filter(|r| r.scene == scene).collect();
        // SSAO and SSDO are judged on different quantities: one front each.
        let mut front = Vec::new();
        for method in ["ssao", "ssdo"] {
            let idx: Vec<usize> = (0..records.len()).filter(|&i| records[i].method == method).collect();
            let subset: Vec<&Record> = idx.iter().map(|&i| records[i]).collect();
            front.extend(pareto_front(&subset).into_iter().map(|k| idx[k]));
        }
        let truth = Axis { file: "pareto", y: |r| r.rmse, what: "RMSE to the ray-traced ground truth" };
        written.extend(chart(out, &scene, &records, &front, &truth)?);
        // Time against the sampling error, where the sample counts show; the
        // converged configuration is its reference (0) and is left out.
        let sampled: Vec<&Record> = records.iter().copied().filter(|r| r.rmse_vs_converged > 0.0).collect();
        let mut front = Vec::new();
        for method in ["ssao", "ssdo"] {
            let idx: Vec<usize> = (0..sampled.len()).filter(|&i| sampled[i].method == method).collect();
            let subset: Vec<&Record> = idx.iter().map(|&i| sampled[i]).collect();
            front.extend(pareto_front_by(&subset, |r| r.rmse_vs_converged).into_iter().map(|k| idx[k]));
        }
        let sampling = Axis {
            file: "sampling",
            y: |r| r.rmse_vs_converged,
            what: "sampling error (RMSE to the converged screen-space result)",
        };
        written.extend(chart(out, &scene, &sampled, &front, &sampling)?);
    }
    Ok(written)
}

/// What a chart plots against the GI time.
struct Axis {
    /// File name prefix: `<file>-<scene>.png`.
    file: &'static str,
    y: fn(&Record) -> f32,
    what: &'static str,
}

/// A chart that can draw itself on any plotters backend.
trait Figure {
    fn draw<DB: plotters::prelude::DrawingBackend>(
        &self,
        root: plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static;
}

struct Pareto<'a> {
    scene: &'a str,
    records: &'a [&'a Record],
    front: &'a [usize],
    axis: &'a Axis,
}

impl Figure for Pareto<'_> {
    fn draw<DB: plotters::prelude::DrawingBackend>(
        &self,
        root: plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        draw_pareto(root, self.scene, self.records, self.front, self.axis)
    }
}

/// One chart as SVG and PNG.
fn chart(out: &Path, scene: &str, records: &[&Record], front: &[usize], axis: &Axis) -> Result<Vec<PathBuf>, Error> {
    plot(out, &format!("{}-{scene}", axis.file), (1000, 640), &Pareto { scene, records, front, axis })
}

/// `figure` as `<file>.svg` and `<file>.png` in `out`, `w` × `h`.
fn plot(out: &Path, file: &str, (w, h): (u32, u32), figure: &impl Figure) -> Result<Vec<PathBuf>, Error> {
    use plotters::prelude::*;
    static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
    let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    let svg = out.join(format!("{file}.svg"));
    figure
        .draw(SVGBackend::new(&svg, (w, h)).into_drawing_area())
        .map_err(|message| Error::Output { path: svg.clone(), message })?;
    let mut buffer = vec![0u8; (w * h * 3) as usize];
    let png = out.join(format!("{file}.png"));
    figure
        .draw(BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area())
        .map_err(|message| Error::Output { path: png.clone(), message })?;
    let img = image::RgbImage::from_raw(w, h, buffer)
        .ok_or_else(|| Error::Output { path: png.clone(), message: "chart buffer size".into() })?;
    crate::output::write_atomic(&png, |tmp| {
        img.save_with_format(tmp, image::ImageFormat::Png).map_err(|e| e.to_string())
    })?;
    Ok(vec![svg, png])
}

fn draw_pareto<DB: plotters::prelude::DrawingBackend>(
    root: plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    scene: &str,
    records: &[&Record],
    front: &[usize],
    axis: &Axis,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    use plotters::prelude::*;
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let xmax = records.iter().fold(0.0f64, |b, r| b.max(r.ms)) * 1.15;
    let y = axis.y;
    let (ymin, ymax) = records.iter().fold((f32::MAX, 0.0f32), |(a, b), r| (a.min(y(r)), b.max(y(r))));
    let pad = ((ymax - ymin) * 0.1).max(1e-3);
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{scene}: GI time against {}", axis.what), ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0f64..xmax.max(1e-3), (ymin - pad).max(0.0)..ymax + pad)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("GI time, ms (median per pass, summed)")
        .y_desc(if axis.file == "pareto" { "RMSE" } else { "RMSE vs converged" })
        .draw()
        .map_err(|e| e.to_string())?;
    for (method, color) in [("ssao", BLUE), ("ssdo", RED)] {
        let pts: Vec<(f64, f32)> = records.iter().filter(|r| r.method == method).map(|r| (r.ms, y(r))).collect();
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.mix(0.6).filled())))
            .map_err(|e| e.to_string())?
            .label(method.to_uppercase())
            .legend(move |(x, y)| Circle::new((x, y), 4, color.filled()));
        let mut line: Vec<(f64, f32)> =
            front.iter().map(|&i| records[i]).filter(|r| r.method == method).map(|r| (r.ms, y(r))).collect();
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart.draw_series(LineSeries::new(line.clone(), color.stroke_width(2))).map_err(|e| e.to_string())?;
        chart.draw_series(line.iter().map(|&p| Cross::new(p, 6, BLACK.stroke_width(2)))).map_err(|e| e.to_string())?;
    }
    for &i in front {
        let r = records[i];
        chart
            .draw_series(std::iter::once(Text::new(label(r), (r.ms, y(r)), ("sans-serif", 11))))
            .map_err(|e| e.to_string())?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

/// The most accurate record of `scene` whose GI time fits `budget_ms`.
/// Generic records are left out: they are measured only for comparison.
pub fn tune<'a>(results: &'a Results, scene: &str, budget_ms: f64) -> Option<&'a Record> {
    results
        .records
        .iter()
        .filter(|r| r.scene == scene && r.ms <= budget_ms && r.shader == "specialised")
        .min_by(|a, b| a.rmse.total_cmp(&b.rmse))
}

/// The configuration a record was measured with.
pub fn config_for(record: &Record) -> Result<Config, Error> {
    let method: Method = record.method.parse().map_err(|e: String| Error::invalid("method", &record.method, e))?;
    let samples = match (&record.counts, record.budget) {
        (Some(c), Some(b)) => {
            Samples::Adaptive(Adaptive { counts: SampleSet::new(c)?, budget: b, ..Adaptive::default() })
        }
        _ => Samples::Uniform(record.samples.as_u64().unwrap_or(10) as u32),
    };
    Ok(Config {
        method,
        samples,
        scale: record.scale,
        filter_kernel: record.filter,
        upsample_kernel: record.upsample,
        filter_2d: record.filter_mode == "2d",
        shader: if record.shader == "generic" { Shader::Generic } else { Shader::Specialised },
        // The outputs it was timed with (records from before outputs were
        // chosen timed every output).
        outputs: record.outputs.parse().unwrap_or(Outputs::ALL),
        ..Config::default()
    })
}
