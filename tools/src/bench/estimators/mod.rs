//! `ssgi bench --estimators`: the occlusion estimators (point, thickness,
//! reach, march, bitmask) against the ray-traced truth. Per scene and method it
//! sweeps each estimator's thickness and bias at the converged configuration
//! (50 samples, full resolution, unfiltered), where the error is the
//! method's own; times each estimator's occlusion pass against point's,
//! interleaved; picks one setting for all scenes (see `choose`); and times
//! each estimator at its best setting over the sample counts for the Pareto
//! charts.
//! `--truth-check` also traces a 4×-ray truth from independent rays and
//! measures the bench truth's real noise against it.

mod report;

pub use report::{charts, markdown};

use super::core::{self, Case, JUDGED, TIMED};
use super::ratio::{self, Ratio};
use super::results::TruthInfo;
use crate::frame::SceneFrame;
use crate::ground_truth::GroundTruth;
use crate::scenes::Scene;
use crate::timing::time_passes;
use crate::{Error, DEFAULT_VARIANTS};
use ssgi::{Config, Estimator, Gpu, Method, Samples, VariantCache};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The occlusion pass's time an estimator may take, over the paper's.
pub const TIME_LIMIT: f64 = 1.3;
/// The paper estimator's bias (the library's default before this sweep).
pub const PAPER_BIAS: f32 = 0.02;

/// What `ssgi bench --estimators` runs.
#[derive(Clone, Debug)]
pub struct Options {
    /// Scene names or OBJ paths.
    pub scenes: Vec<String>,
    /// Stand OBJ files on a ground plane.
    pub floor: bool,
    pub width: u32,
    pub height: u32,
    /// Rays per pixel of the truth.
    pub gt_samples: u32,
    /// The scene on which to also trace a truth of 4× the rays from
    /// independent ones, and measure the truth's noise against it.
    pub truth_check: Option<String>,
    pub cache: PathBuf,
    /// The settings swept: thickness (thickness and march) and bias, both
    /// fractions of the radius.
    pub thicknesses: Vec<f32>,
    pub biases: Vec<f32>,
    /// Interleaved rounds of the time ratios, each pass the fastest of
    /// `repeats` submissions; frames per timed configuration.
    pub rounds: usize,
    pub repeats: usize,
    pub frames: usize,
}

impl Options {
    /// The four scenes at 512×384 (a quarter of the main sweep's pixels:
    /// the sweep runs 44 settings per scene and method), 2048-ray truth.
    pub fn full(cache: PathBuf) -> Self {
        Options {
            scenes: crate::scenes::NAMES.iter().map(|s| s.to_string()).collect(),
            floor: false,
            width: 512,
            height: 384,
            gt_samples: 2048,
            truth_check: None,
            cache,
            thicknesses: vec![0.25, 0.5, 0.75, 1.0, 2.0],
            biases: vec![0.0, 0.01, 0.02, 0.05],
            rounds: 15,
            repeats: 3,
            frames: 10,
        }
    }

    /// A reduced sweep for CI: cornell at 96×72, 64-ray truth, two
    /// thicknesses and two biases, three rounds.
    pub fn quick(cache: PathBuf) -> Self {
        Options {
            scenes: vec!["cornell".into()],
            width: 96,
            height: 72,
            gt_samples: 64,
            thicknesses: vec![0.5, 1.0],
            biases: vec![0.0, PAPER_BIAS],
            rounds: 3,
            repeats: 1,
            frames: 3,
            ..Options::full(cache)
        }
    }
}

/// One setting's converged error on one scene.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct ErrorRecord {
    pub scene: String,
    pub method: String,
    pub estimator: Estimator,
    /// Fraction of the radius (unused by point and reach: recorded as 0).
    pub thickness: f32,
    pub bias: f32,
    pub rmse: f32,
    /// Mean signed error against the truth.
    pub mean_error: f32,
}

/// One timed configuration of the Pareto charts.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct TimedRecord {
    pub scene: String,
    pub method: String,
    pub estimator: Estimator,
    pub samples: u32,
    pub scale: u32,
    pub filter: u32,
    /// GI ms (median per pass, summed) and the occlusion pass's.
    pub ms: f64,
    pub occlusion_ms: f64,
    pub rmse: f32,
}

/// The bench truth's noise measured against a truth of 4× the rays from
/// independent ones: RMSE(truth, reference)² = noise² + reference noise².
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct TruthCheck {
    pub scene: String,
    pub samples: u32,
    pub reference_samples: u32,
    /// AO, then SSDO: the truth's estimated noise (its replicates), the
    /// reference's, the RMSE between the two, and the truth's noise that
    /// RMSE implies.
    pub estimated: [f32; 2],
    pub reference_estimated: [f32; 2],
    pub rmse_to_reference: [f32; 2],
    pub measured: [f32; 2],
    /// Seconds the reference took to trace, or whether it came from the cache.
    pub reference_seconds: f64,
    #[serde(default)]
    pub reference_cached: bool,
}

/// The setting chosen for all scenes.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
pub struct Choice {
    pub estimator: Estimator,
    pub thickness: f32,
    pub bias: f32,
    /// Mean over scenes and methods of RMSE / the paper setting's RMSE.
    pub relative_rmse: f32,
}

impl Choice {
    /// The paper's estimator and bias (the library's defaults before this sweep).
    pub const PAPER: Choice =
        Choice { estimator: Estimator::Point, thickness: 0.0, bias: PAPER_BIAS, relative_rmse: 1.0 };
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct EstimatorResults {
    pub command: String,
    pub device: String,
    pub width: u32,
    pub height: u32,
    pub ground_truth: Vec<TruthInfo>,
    /// Bytes of one scene's cached truth.
    pub truth_cache_bytes: u64,
    pub truth_checks: Vec<TruthCheck>,
    pub errors: Vec<ErrorRecord>,
    /// Each estimator's best setting (by mean relative RMSE), and the choice.
    pub best: Vec<Choice>,
    pub choice: Choice,
    /// Per scene and method: each estimator's occlusion pass and GI against
    /// point's, interleaved, at the paper's settings.
    pub ratios: Vec<Ratio>,
    pub timed: Vec<TimedRecord>,
}

/// The paper's setting, the baseline every ratio divides by.
fn paper_setting() -> (Estimator, f32, f32) {
    (Choice::PAPER.estimator, Choice::PAPER.thickness, Choice::PAPER.bias)
}

/// The settings swept: point at every bias, the others at every thickness and bias.
fn settings(options: &Options) -> Vec<(Estimator, f32, f32)> {
    let mut out = Vec::new();
    for estimator in Estimator::ALL {
        let thicknesses = if estimator.uses_thickness() { options.thicknesses.clone() } else { vec![0.0] };
        for &t in &thicknesses {
            out.extend(options.biases.iter().map(|&b| (estimator, t, b)));
        }
    }
    out
}

fn with_setting(config: Config, (estimator, thickness, bias): (Estimator, f32, f32)) -> Config {
    Config { estimator, thickness: if thickness > 0.0 { thickness } else { config.thickness }, bias, ..config }
}

fn load(options: &Options, name: &str) -> Result<Scene, Error> {
    if options.floor && !crate::scenes::NAMES.contains(&name) {
        Scene::load_on_floor(name)
    } else {
        Scene::load(name)
    }
}

/// Runs the sweep.
pub fn run(gpu: &Gpu, options: &Options) -> Result<EstimatorResults, Error> {
    let (w, h) = (options.width, options.height);
    let mut results = EstimatorResults {
        command: String::new(),
        device: gpu.describe(),
        width: w,
        height: h,
        ground_truth: Vec::new(),
        truth_cache_bytes: GroundTruth::cache_bytes(w, h),
        truth_checks: Vec::new(),
        errors: Vec::new(),
        best: Vec::new(),
        choice: Choice::PAPER,
        ratios: Vec::new(),
        timed: Vec::new(),
    };
    let swept = settings(options);
    let mut truths = Vec::new();
    // Every frame of the run shares the variants compiled so far.
    let compiled: Arc<VariantCache> = Arc::default();
    for name in &options.scenes {
        let scene = load(options, name)?;
        let converged = |method| core::converged(method).config(JUDGED);
        let mut frame = SceneFrame::sharing(gpu, scene.clone(), converged(Method::Ssao), (w, h), &compiled)?;
        frame.render(gpu)?;
        let truth = core::scene_truth(gpu, &frame, options.gt_samples, 0, &options.cache)?;
        results.ground_truth.push(truth.info.clone());
        if options.truth_check.as_deref() == Some(name.as_str()) {
            let reference = core::scene_truth(gpu, &frame, 4 * options.gt_samples, 1, &options.cache)?;
            let check = truth_check(&truth, &reference);
            eprintln!(
                "truth check {name}: measured noise {:.4} (AO) {:.4} (SSDO), estimated {:.4} {:.4}",
                check.measured[0], check.measured[1], check.estimated[0], check.estimated[1]
            );
            results.truth_checks.push(check);
        }
        for method in [Method::Ssao, Method::Ssdo] {
            let base = Config { radius: scene.radius, environment: scene.environment, ..converged(method) };
            for (k, &setting) in swept.iter().enumerate() {
                frame.reconfigure(gpu, &DEFAULT_VARIANTS, with_setting(base, setting))?;
                let e = truth.errors(gpu, &frame, method)?;
                eprintln!(
                    "[{}/{}] {name} {} {} thickness {} bias {}: rmse {:.4}, bias {:+.4}",
                    k + 1,
                    swept.len(),
                    method.name(),
                    setting.0.name(),
                    setting.1,
                    setting.2,
                    e.rmse,
                    e.bias
                );
                results.errors.push(ErrorRecord {
                    scene: scene.name.clone(),
                    method: method.name().into(),
                    estimator: setting.0,
                    thickness: setting.1,
                    bias: setting.2,
                    rmse: e.rmse,
                    mean_error: e.bias,
                });
            }
        }
        truths.push((scene, truth));
    }
    results.best = Estimator::ALL.iter().filter_map(|&e| best(&results.errors, e)).collect();

    for (scene, truth) in &truths {
        // Each estimator's occlusion pass against point's, interleaved, at the
        // paper's settings and at each estimator's best setting; point
        // against itself is the A / A control.
        for method in [Method::Ssao, Method::Ssdo] {
            let paper = core::paper(method).config(TIMED);
            let frame_of =
                |setting| SceneFrame::sharing(gpu, scene.clone(), with_setting(paper, setting), (w, h), &compiled);
            let point = frame_of(paper_setting())?;
            for b in &results.best {
                let other = match b.estimator {
                    Estimator::Point => None,
                    e => Some(frame_of((e, b.thickness, b.bias))?),
                };
                let pair = ratio::Pair {
                    name: format!("{}: {} / point", method.name(), b.estimator.name()),
                    a: (&point, "point".into()),
                    b: (other.as_ref().unwrap_or(&point), b.estimator.name().into()),
                };
                let passes = [method.name(), "GI"];
                for r in ratio::measure_best_of(gpu, &scene.name, &pair, &passes, options.rounds, options.repeats)? {
                    eprintln!("[ratio] {} {} {}: {}", scene.name, r.name, r.pass, r.spread());
                    results.ratios.push(r);
                }
            }
        }
        // The Pareto charts' points: each estimator at its best setting over
        // the sample counts at the paper's settings, and converged.
        for method in [Method::Ssao, Method::Ssdo] {
            let mut cases: Vec<Case> =
                [10, 20, 50].map(|n| Case { samples: Samples::Uniform(n), ..core::paper(method) }).into();
            cases.push(core::converged(method));
            for b in &results.best {
                for case in &cases {
                    let config = with_setting(case.config(TIMED), (b.estimator, b.thickness, b.bias));
                    let mut frame = SceneFrame::sharing(gpu, scene.clone(), config, (w, h), &compiled)?;
                    let mut raster = |e: &mut wgpu::CommandEncoder| frame.renderer.encode(e, &frame.camera);
                    let times =
                        time_passes(gpu, &frame.pipeline, &frame.inputs(), Some(&mut raster), 2, options.frames)?;
                    let occlusion_ms = times
                        .passes
                        .iter()
                        .zip(&times.median_ms)
                        .filter(|(n, _)| n.starts_with(method.name()))
                        .map(|(_, t)| t)
                        .sum();
                    let judged_config = Config { outputs: JUDGED, ..*frame.pipeline.config() };
                    frame.reconfigure(gpu, &DEFAULT_VARIANTS, judged_config)?;
                    let e = truth.errors(gpu, &frame, method)?;
                    let Samples::Uniform(samples) = case.samples else { continue };
                    let record = TimedRecord {
                        scene: scene.name.clone(),
                        method: method.name().into(),
                        estimator: b.estimator,
                        samples,
                        scale: case.scale,
                        filter: case.filter,
                        ms: times.total_ms(&["gbuffer"]),
                        occlusion_ms,
                        rmse: e.rmse,
                    };
                    eprintln!(
                        "[timed] {} {} {} {} spp 1/{} f{}: {:.1} ms, rmse {:.4}",
                        record.scene,
                        record.method,
                        b.estimator.name(),
                        samples,
                        case.scale,
                        case.filter,
                        record.ms,
                        record.rmse
                    );
                    results.timed.push(record);
                }
            }
        }
    }
    results.choice = choose(&results);
    Ok(results)
}

fn truth_check(truth: &core::SceneTruth, reference: &core::SceneTruth) -> TruthCheck {
    let rmse = |a: &[f32], b: &[f32]| {
        let (mut sum, mut n) = (0.0f64, 0usize);
        for (x, y) in a.iter().zip(b) {
            if !x.is_nan() && !y.is_nan() {
                sum += f64::from(x - y).powi(2);
                n += 1;
            }
        }
        (sum / n.max(1) as f64).sqrt() as f32
    };
    let between = [rmse(&truth.gt.ao, &reference.gt.ao), rmse(&truth.ssdo, &reference.ssdo)];
    let reference_estimated = [reference.gt.ao_noise, reference.gt.ambient_noise];
    TruthCheck {
        scene: truth.info.scene.clone(),
        samples: truth.info.samples,
        reference_samples: reference.info.samples,
        estimated: [truth.gt.ao_noise, truth.gt.ambient_noise],
        reference_estimated,
        rmse_to_reference: between,
        measured: [0, 1].map(|i| (between[i].powi(2) - reference_estimated[i].powi(2)).max(0.0).sqrt()),
        reference_seconds: reference.info.seconds,
        reference_cached: reference.info.cached,
    }
}

/// The paper setting's error of a scene and method.
fn paper_error<'a>(errors: &'a [ErrorRecord], scene: &str, method: &str) -> Option<&'a ErrorRecord> {
    let (e, t, b) = paper_setting();
    errors
        .iter()
        .find(|r| r.scene == scene && r.method == method && r.estimator == e && r.thickness == t && r.bias == b)
}

/// Every setting with its mean RMSE relative to the paper setting's, over
/// every scene and method it was measured on.
fn scores(errors: &[ErrorRecord]) -> Vec<Choice> {
    let mut scores: Vec<Choice> = Vec::new();
    for r in errors {
        if scores.iter().any(|c| c.estimator == r.estimator && c.thickness == r.thickness && c.bias == r.bias) {
            continue;
        }
        let same: Vec<f32> = errors
            .iter()
            .filter(|x| x.estimator == r.estimator && x.thickness == r.thickness && x.bias == r.bias)
            .filter_map(|x| paper_error(errors, &x.scene, &x.method).map(|p| x.rmse / p.rmse.max(1e-9)))
            .collect();
        let relative_rmse = same.iter().sum::<f32>() / same.len().max(1) as f32;
        scores.push(Choice { estimator: r.estimator, thickness: r.thickness, bias: r.bias, relative_rmse });
    }
    scores
}

/// `estimator`'s setting of the lowest mean relative RMSE.
fn best(errors: &[ErrorRecord], estimator: Estimator) -> Option<Choice> {
    scores(errors)
        .into_iter()
        .filter(|c| c.estimator == estimator)
        .min_by(|a, b| a.relative_rmse.total_cmp(&b.relative_rmse))
}

/// The scenes and methods on which setting `c` is more than 5 % worse than
/// the paper's.
fn worse_than_paper(errors: &[ErrorRecord], c: &Choice) -> Vec<String> {
    errors
        .iter()
        .filter(|x| x.estimator == c.estimator && x.thickness == c.thickness && x.bias == c.bias)
        .filter(|x| paper_error(errors, &x.scene, &x.method).is_some_and(|p| x.rmse > 1.05 * p.rmse))
        .map(|x| format!("{} {}", x.scene, x.method))
        .collect()
}

/// Whether `estimator`'s occlusion pass takes at most [`TIME_LIMIT`] × point's
/// on every scene and method timed (point always does).
pub fn within_time(results: &EstimatorResults, estimator: Estimator) -> bool {
    estimator == Estimator::Point
        || results
            .ratios
            .iter()
            .filter(|r| r.pass != "GI" && r.name.ends_with(&format!("{} / point", estimator.name())))
            .all(|r| r.ratio <= TIME_LIMIT)
}

/// The rule: of the settings whose estimator's occlusion pass is within the
/// time limit and that make no scene and method more than 5 % worse than the
/// paper's setting, the one of the lowest mean relative RMSE (the paper's
/// setting itself qualifies).
fn choose(results: &EstimatorResults) -> Choice {
    scores(&results.errors)
        .into_iter()
        .filter(|c| within_time(results, c.estimator) && worse_than_paper(&results.errors, c).is_empty())
        .min_by(|a, b| a.relative_rmse.total_cmp(&b.relative_rmse))
        .unwrap_or(results.choice)
}

impl super::results::BenchResults for EstimatorResults {
    const KIND: &'static str = "an estimator";
    fn command_mut(&mut self) -> &mut String {
        &mut self.command
    }
    fn markdown(&self) -> String {
        report::markdown(self)
    }
    fn charts(&self, out: &Path) -> Result<Vec<PathBuf>, Error> {
        report::charts(self, out)
    }
    fn summary(&self, _: usize) -> String {
        format!("{} settings judged; chosen: {:?}", self.errors.len(), self.choice)
    }
}
