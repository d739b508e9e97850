//! The bench's shared core: the configurations it measures (`Case`, the
//! paper's settings, the converged configuration), the ray-traced truth of a
//! scene (cached), and judging a frame against it.

use super::results::{config_for, Record, Results, SampleCount, TruthInfo};
use crate::frame::SceneFrame;
use crate::ground_truth::{self, GroundTruth, Setup, Tracer};
use crate::metrics::{self, Errors};
use crate::Error;
use glam::Vec3;
use ssgi::constants::TEMPORAL_PHASES;
use ssgi::passes::Plan;
use ssgi::{
    Adaptive, Config, Gpu, Inputs, Method, Outputs, Pipeline, SampleSet, Samples, Shader, Temporal, VariantCache,
};
use std::path::Path;

/// A configuration of the sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Case {
    pub(super) method: Method,
    pub(super) samples: Samples,
    pub(super) scale: u32,
    pub(super) filter: u32,
    pub(super) upsample: u32,
    pub(super) separable: bool,
    pub(super) shader: Shader,
}

impl Case {
    /// The case a record was measured as.
    pub(super) fn of(record: &Record) -> Option<Case> {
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

    pub(super) fn config(&self, outputs: Outputs) -> Config {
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
    pub(super) fn label(&self) -> String {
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
pub(super) const TIMED: Outputs = Outputs::LIGHTING;
/// The outputs every record is judged on.
pub(super) const JUDGED: Outputs = Outputs { occlusion: true, bounce: true, ..Outputs::NONE };

pub(super) fn adaptive(counts: &[u32], budget: f32) -> Samples {
    // Counts are constants of the sweep, all valid.
    let counts = SampleSet::new(counts).unwrap_or(SampleSet::ALL);
    Samples::Adaptive(Adaptive { counts, budget, ..Adaptive::default() })
}

/// The paper's settings: 10 samples, 7×7 filter, 3×3 upsampling (at half resolution).
pub(super) fn paper(method: Method) -> Case {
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
pub(super) fn paper_adaptive() -> Case {
    Case { samples: adaptive(&[20, 30, 40, 50], 30.0), ..paper(Method::Ssdo) }
}

/// The converged configuration: 50 samples, full resolution, unfiltered.
pub(super) fn converged(method: Method) -> Case {
    Case { samples: Samples::Uniform(50), scale: 1, filter: 1, separable: false, ..paper(method) }
}

pub(super) fn luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// The value a method is judged on, per pixel (NaN on the background): SSAO
/// visibility; SSDO's ambient irradiance (environment through open
/// directions + bounce) as luminance over the unoccluded irradiance.
pub(super) fn judged(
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

/// The converged screen-space reference of the frame `inputs` shows, as
/// `config` lights it (its radius and environment): 250 samples a pixel (the
/// five 50-sample phases of a still camera, averaged by the temporal
/// accumulation), full resolution, unfiltered; its full-resolution
/// occlusion and bounce. One 50-sample frame is not converged per pixel (its
/// own noise is of the order of the sampling errors it judges) and shares
/// its sample pattern with uniform sampling, so it would favour the
/// configurations that repeat that pattern.
pub(super) fn converged_signals(
    gpu: &Gpu,
    inputs: &Inputs,
    config: Config,
    cache: &VariantCache,
) -> Result<(Vec<f32>, Option<Vec<f32>>), Error> {
    let still = Temporal { max_history: TEMPORAL_PHASES, ..Temporal::default() };
    let config = Config { temporal: Some(still), ..converged(config.method).config(JUDGED).with_scene_of(&config) };
    let plan = Plan::new(&crate::DEFAULT_VARIANTS, &config)?;
    let pipeline = Pipeline::with_cache(&gpu.device, &gpu.queue, plan, inputs, cache)?;
    for phase in 0..TEMPORAL_PHASES {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        pipeline.encode(&mut encoder, &Inputs { frame: phase, ..*inputs })?;
        gpu.queue.submit([encoder.finish()]);
        gpu.finish()?;
    }
    let occlusion = gpu.read_texture(pipeline.occlusion().ok_or_else(|| Error::gpu("no occlusion output"))?)?;
    let bounce = pipeline.bounce().map(|b| gpu.read_texture(b)).transpose()?;
    Ok((occlusion, bounce))
}

trait SceneOf {
    /// This configuration with `other`'s scene-dependent settings (radius, environment).
    fn with_scene_of(self, other: &Config) -> Config;
}

impl SceneOf for Config {
    fn with_scene_of(self, other: &Config) -> Config {
        Config { radius: other.radius, environment: other.environment, ..self }
    }
}

pub(super) fn progress_bar(len: u64, label: String) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(len);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} rows, {eta} left")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_message(label);
    bar
}

/// The scene's ground truth at `setup`, from the cache or traced (and cached).
pub(super) fn ground_truth(setup: &Setup, cache: &Path) -> Result<(GroundTruth, TruthInfo), Error> {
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
pub(super) struct SceneTruth {
    pub(super) gt: GroundTruth,
    /// SSDO's judged value: ambient luminance over the unoccluded irradiance.
    pub(super) ssdo: Vec<f32>,
    pub(super) covered: Vec<bool>,
    pub(super) normals: Vec<f32>,
    pub(super) environment: ssgi::EnvironmentLight,
    pub(super) info: TruthInfo,
}

impl SceneTruth {
    /// The error against this truth of `frame`'s pipeline (judged outputs),
    /// run once more.
    pub(super) fn errors(&self, gpu: &Gpu, frame: &SceneFrame, method: Method) -> Result<Errors, Error> {
        Ok(self.compare(&self.judged(gpu, frame, method)?, method))
    }

    /// The error against this truth of `method`'s judged `values` (see [`judged`](Self::judged)).
    pub(super) fn compare(&self, values: &[f32], method: Method) -> Errors {
        metrics::compare(values, self.reference(method), self.gt.width, self.gt.height)
    }

    /// The truth of `method`'s judged value, per pixel (NaN where uncovered).
    pub(super) fn reference(&self, method: Method) -> &[f32] {
        if method == Method::Ssao {
            &self.gt.ao
        } else {
            &self.ssdo
        }
    }

    /// `frame`'s pipeline (judged outputs) run once more: its judged value per pixel.
    pub(super) fn judged(&self, gpu: &Gpu, frame: &SceneFrame, method: Method) -> Result<Vec<f32>, Error> {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        frame.pipeline.encode(&mut encoder, &frame.inputs())?;
        gpu.queue.submit([encoder.finish()]);
        gpu.finish()?;
        let p = &frame.pipeline;
        let occlusion = gpu.read_texture(p.occlusion().ok_or_else(|| Error::gpu("no occlusion output"))?)?;
        let bounce = p.bounce().map(|b| gpu.read_texture(b)).transpose()?;
        Ok(judged(method, &occlusion, bounce.as_deref(), &self.normals, &self.covered, &self.environment))
    }
}

/// The truth of the G-buffer `frame` rendered last, `samples` rays a pixel
/// from ray set `seed`: from the cache, or traced and cached.
pub(super) fn scene_truth(
    gpu: &Gpu,
    frame: &SceneFrame,
    samples: u32,
    seed: u32,
    cache: &Path,
) -> Result<SceneTruth, Error> {
    sparse_scene_truth(gpu, frame, (samples, 1), seed, cache)
}

/// [`scene_truth`] at one pixel in `stride` × `stride` (NaN elsewhere).
pub(super) fn sparse_scene_truth(
    gpu: &Gpu,
    frame: &SceneFrame,
    (samples, stride): (u32, u32),
    seed: u32,
    cache: &Path,
) -> Result<SceneTruth, Error> {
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
        stride,
    };
    let (gt, info) = ground_truth(&setup, cache)?;
    eprintln!(
        "ground truth {}: {} rays/px, noise {:.4} (AO) {:.4} (SSDO) {:.2}° (bent normal), {}",
        scene.name,
        info.samples,
        info.ao_noise,
        info.ambient_noise,
        gt.bent_noise,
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

pub(super) fn find<'a>(results: &'a Results, scene: &str, case: Case) -> Option<&'a Record> {
    results.records.iter().find(|r| {
        r.scene == scene
            && r.method == case.method.name()
            && r.scale == case.scale
            && r.filter == case.filter
            && r.upsample == case.upsample
            && r.shader == case.shader.name()
            && (r.filter_mode == "separable") == (case.separable && case.filter > 1)
            && match case.samples {
                Samples::Uniform(n) => r.samples == SampleCount::Uniform(n),
                Samples::Adaptive(a) => {
                    r.budget == Some(a.budget) && r.counts.as_deref() == Some(&a.counts.counts()[..])
                }
            }
    })
}

/// A case and the outputs it computes.
pub(super) type Timed = (Case, Outputs);

pub(super) fn outputs_label(case: &Case, outputs: Outputs) -> String {
    format!("{} → {}", case.label(), outputs.names().join(","))
}

/// "met" or "**missed**": every report states a target this way.
pub(super) fn met(ok: bool) -> &'static str {
    if ok {
        "met"
    } else {
        "**missed**"
    }
}
