//! `ssgi bench --estimators`: the occlusion estimators (point, thickness,
//! reach, march) against the ray-traced truth. Per scene and method it
//! sweeps each estimator's thickness and bias at the converged configuration
//! (50 samples, full resolution, unfiltered), where the error is the
//! method's own; times each estimator's occlusion pass against point's,
//! interleaved; picks one setting for all scenes (see `choose`); and times
//! each estimator at its best setting over the sample counts for the Pareto
//! charts.
//! `--truth-check` also traces a 4×-ray truth from independent rays and
//! measures the bench truth's real noise against it.

use super::ratio::{self, Ratio};
use super::{Case, TruthInfo, JUDGED, TIMED};
use crate::frame::SceneFrame;
use crate::ground_truth::GroundTruth;
use crate::scenes::Scene;
use crate::timing::time_passes;
use crate::{Error, DEFAULT_VARIANTS};
use ssgi::{Config, Estimator, Gpu, Method, Samples};
use std::path::{Path, PathBuf};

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
    for name in &options.scenes {
        let scene = load(options, name)?;
        let converged = |method| super::converged(method).config(JUDGED);
        let mut frame = SceneFrame::new(gpu, &DEFAULT_VARIANTS, scene.clone(), converged(Method::Ssao), true, w, h)?;
        frame.render(gpu)?;
        let truth = super::scene_truth(gpu, &frame, options.gt_samples, 0, &options.cache)?;
        results.ground_truth.push(truth.info.clone());
        if options.truth_check.as_deref() == Some(name.as_str()) {
            let reference = super::scene_truth(gpu, &frame, 4 * options.gt_samples, 1, &options.cache)?;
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
            let paper = super::paper(method).config(TIMED);
            let frame_of = |setting| {
                SceneFrame::new(gpu, &DEFAULT_VARIANTS, scene.clone(), with_setting(paper, setting), true, w, h)
            };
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
                [10, 20, 50].map(|n| Case { samples: Samples::Uniform(n), ..super::paper(method) }).into();
            cases.push(super::converged(method));
            for b in &results.best {
                for case in &cases {
                    let config = with_setting(case.config(TIMED), (b.estimator, b.thickness, b.bias));
                    let mut frame = SceneFrame::new(gpu, &DEFAULT_VARIANTS, scene.clone(), config, true, w, h)?;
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

fn truth_check(truth: &super::SceneTruth, reference: &super::SceneTruth) -> TruthCheck {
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

fn met(ok: bool) -> &'static str {
    if ok {
        "met"
    } else {
        "**missed**"
    }
}

fn setting_label(c: &Choice) -> String {
    match c.estimator {
        e if e.uses_thickness() => format!("{}, thickness {}, bias {}", e.name(), c.thickness, c.bias),
        e => format!("{}, bias {}", e.name(), c.bias),
    }
}

fn error_of<'a>(r: &'a EstimatorResults, scene: &str, method: &str, c: &Choice) -> Option<&'a ErrorRecord> {
    r.errors.iter().find(|x| {
        x.scene == scene
            && x.method == method
            && x.estimator == c.estimator
            && x.thickness == c.thickness
            && x.bias == c.bias
    })
}

/// results.md: the truth, the sweep, the choice and the targets.
pub fn markdown(r: &EstimatorResults) -> String {
    let mut md =
        format!("# ssgi bench --estimators\n\n`{}`\n\nDevice: {}. {}×{}.\n\n", r.command, r.device, r.width, r.height);
    md.push_str(
        "## Ground truth\n\n| scene | rays/px | noise AO | noise SSDO | time | cache |\n|---|---|---|---|---|---|\n",
    );
    for t in &r.ground_truth {
        md.push_str(&format!(
            "| {} | {} | {:.4} | {:.4} | {} | {:.1} MB |\n",
            t.scene,
            t.samples,
            t.ao_noise,
            t.ambient_noise,
            if t.cached { "cached".into() } else { format!("{:.0} s", t.seconds) },
            r.truth_cache_bytes as f64 / 1e6
        ));
    }
    md.push_str(&format!(
        "\nNoise: the standard error of the mean of {} independently scrambled Sobol sets per pixel, RMSE over the covered pixels.\n",
        crate::ground_truth::REPLICATES
    ));
    for c in &r.truth_checks {
        md.push_str(&format!(
            "\nChecked on {} against {} rays/px from independent rays ({}): RMSE between the two {:.4} (AO) / {:.4} (SSDO); less the reference's own estimated noise ({:.4} / {:.4}), the {}-ray truth's measured noise is **{:.4} / {:.4}**, where its replicates estimate {:.4} / {:.4}.\n",
            c.scene,
            c.reference_samples,
            if c.reference_cached { "cached".to_string() } else { format!("{:.0} s", c.reference_seconds) },
            c.rmse_to_reference[0],
            c.rmse_to_reference[1],
            c.reference_estimated[0],
            c.reference_estimated[1],
            c.samples,
            c.measured[0],
            c.measured[1],
            c.estimated[0],
            c.estimated[1]
        ));
    }
    let scenes: Vec<String> = r.ground_truth.iter().map(|t| t.scene.clone()).collect();
    md.push_str("\n## Converged error per estimator\n\n50 samples, full resolution, unfiltered. Each estimator at its best setting (lowest mean RMSE relative to the paper's over all scenes and methods); the paper's is point at bias 0.02.\n\n| scene | method |");
    let columns: Vec<Choice> = std::iter::once(Choice::PAPER).chain(r.best.iter().copied()).collect();
    for c in &columns {
        md.push_str(&format!(" {} |", setting_label(c)));
    }
    md.push_str("\n|---|---|");
    md.push_str(&"---|".repeat(columns.len()));
    md.push('\n');
    for scene in &scenes {
        for method in ["ssao", "ssdo"] {
            md.push_str(&format!("| {scene} | {method} |"));
            for c in &columns {
                match error_of(r, scene, method, c) {
                    Some(e) => md.push_str(&format!(" {:.4} ({:+.4}) |", e.rmse, e.mean_error)),
                    None => md.push_str(" – |"),
                }
            }
            md.push('\n');
        }
    }
    md.push_str("\nRMSE (mean signed error). Mean relative RMSE of each column's setting: ");
    md.push_str(
        &columns.iter().map(|c| format!("{} {:.3}", setting_label(c), c.relative_rmse)).collect::<Vec<_>>().join("; "),
    );
    md.push_str(".\n\n## Occlusion pass time against point\n\nAt the paper's settings (10 samples, 1/2, 7×7, 3×3), interleaved; median of the per-round ratios (interquartile range).\n\n| scene | comparison | occlusion pass | GI |\n|---|---|---|---|\n");
    for x in r.ratios.iter().filter(|x| x.pass != "GI") {
        let gi = r.ratios.iter().find(|g| g.pass == "GI" && g.scene == x.scene && g.name == x.name);
        md.push_str(&format!(
            "| {} | {} | {} ({:.1} against {:.1} ms) | {} |\n",
            x.scene,
            x.name,
            x.spread(),
            x.b_ms,
            x.a_ms,
            gi.map_or("–".into(), |g| g.spread())
        ));
    }
    md.push_str("\n## The choice\n\n");
    for b in &r.best {
        md.push_str(&format!(
            "- {}: mean relative RMSE {:.3}, occlusion pass within {TIME_LIMIT}× point's on every scene: {}\n",
            setting_label(b),
            b.relative_rmse,
            if within_time(r, b.estimator) { "yes" } else { "no" }
        ));
    }
    let c = r.choice;
    md.push_str(&format!("\nChosen for all scenes: **{}**.\n\n## Targets\n\n", setting_label(&c)));
    let paper = |scene: &str, method: &str| paper_error(&r.errors, scene, method);
    let chosen = |scene: &str, method: &str| error_of(r, scene, method, &c);
    for scene in scenes.iter().filter(|s| s.as_str() == "boxes") {
        for method in ["ssao", "ssdo"] {
            if let (Some(p), Some(x)) = (paper(scene, method), chosen(scene, method)) {
                md.push_str(&format!(
                    "- boxes {method} |bias| ≤ 0.02: {:+.4} (paper {:+.4}): {}\n",
                    x.mean_error,
                    p.mean_error,
                    met(x.mean_error.abs() <= 0.02)
                ));
            }
        }
    }
    let mut lower = 0;
    for scene in &scenes {
        let pairs: Vec<(f32, f32)> =
            ["ssao", "ssdo"].iter().filter_map(|m| Some((paper(scene, m)?.rmse, chosen(scene, m)?.rmse))).collect();
        let reductions: Vec<String> = pairs.iter().map(|(p, x)| format!("{:+.0} %", 100.0 * (x / p - 1.0))).collect();
        if pairs.iter().all(|(p, x)| *x <= 0.75 * p) {
            lower += 1;
        }
        md.push_str(&format!("- {scene}: RMSE change SSAO / SSDO {}\n", reductions.join(" / ")));
    }
    // The "3 of 4 scenes", for any number of scenes.
    let needed = (3 * scenes.len()).div_ceil(4);
    md.push_str(&format!(
        "- RMSE ≥ 25 % lower (both methods) on at least {needed} of {} scenes: {lower} of {}: {}\n",
        scenes.len(),
        scenes.len(),
        met(lower >= needed)
    ));
    let worse = worse_than_paper(&r.errors, &c);
    md.push_str(&format!(
        "- no scene worse by more than 5 %: {}{}\n",
        met(worse.is_empty()),
        if worse.is_empty() { String::new() } else { format!(" ({})", worse.join(", ")) }
    ));
    md.push_str(&format!(
        "- occlusion pass ≤ {TIME_LIMIT}× the paper estimator's: {}\n",
        met(within_time(r, c.estimator))
    ));
    let noisiest = r.ground_truth.iter().map(|t| t.ao_noise.max(t.ambient_noise)).fold(0.0f32, f32::max);
    let measured = r.truth_checks.iter().map(|t| t.measured[0].max(t.measured[1])).fold(0.0f32, f32::max);
    md.push_str(&format!(
        "- ground-truth noise ≤ 0.003: estimated at most {noisiest:.4} over the scenes{}: {}\n",
        if r.truth_checks.is_empty() { String::new() } else { format!(", measured {measured:.4}") },
        met(noisiest <= 0.003 && measured <= 0.003)
    ));
    md
}

/// Per scene: a bar chart of the converged RMSE and bias of each estimator,
/// and a Pareto chart (GI time against RMSE) with each estimator a series.
pub fn charts(r: &EstimatorResults, out: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut written = Vec::new();
    for t in &r.ground_truth {
        let scene = t.scene.as_str();
        written.extend(super::plot(out, &format!("estimators-{scene}"), (1100, 480), &Bars { results: r, scene })?);
        written.extend(super::plot(
            out,
            &format!("pareto-estimators-{scene}"),
            (1100, 520),
            &Front { results: r, scene },
        )?);
    }
    Ok(written)
}

/// The paper's setting, then point, thickness, reach and march at their best.
const COLORS: [plotters::style::RGBColor; 5] = [
    plotters::style::RGBColor(120, 120, 120),
    plotters::style::RGBColor(31, 119, 180),
    plotters::style::RGBColor(214, 39, 40),
    plotters::style::RGBColor(44, 160, 44),
    plotters::style::RGBColor(148, 103, 189),
];

struct Bars<'a> {
    results: &'a EstimatorResults,
    scene: &'a str,
}

impl super::Figure for Bars<'_> {
    fn draw<DB: plotters::prelude::DrawingBackend>(
        &self,
        root: plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        use plotters::prelude::*;
        let r = self.results;
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let columns: Vec<(String, Choice)> = std::iter::once(("point (paper)".to_string(), Choice::PAPER))
            .chain(r.best.iter().map(|b| (setting_label(b), *b)))
            .collect();
        let panels = root.split_evenly((1, 2));
        for (panel, method) in panels.iter().zip(["ssao", "ssdo"]) {
            let values: Vec<(f32, f32)> = columns
                .iter()
                .map(|(_, c)| error_of(r, self.scene, method, c).map_or((0.0, 0.0), |e| (e.rmse, e.mean_error)))
                .collect();
            let top = values.iter().map(|v| v.0.max(v.1.abs())).fold(0.01f32, f32::max) * 1.2;
            let n = columns.len() as f32;
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("{}: {} converged error", self.scene, method.to_uppercase()), ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(30)
                .y_label_area_size(56)
                .build_cartesian_2d(0.0f32..n, -top..top)
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(0)
                .y_desc("RMSE (solid), bias (hatched)")
                .draw()
                .map_err(|e| e.to_string())?;
            for (i, ((label, _), (rmse, bias))) in columns.iter().zip(&values).enumerate() {
                let color = COLORS[i % COLORS.len()];
                let x = i as f32;
                chart
                    .draw_series(std::iter::once(Rectangle::new([(x + 0.1, 0.0), (x + 0.45, *rmse)], color.filled())))
                    .map_err(|e| e.to_string())?
                    .label(label.clone())
                    .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.filled()));
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x + 0.5, 0.0), (x + 0.85, *bias)],
                        color.mix(0.45).filled(),
                    )))
                    .map_err(|e| e.to_string())?;
            }
            chart
                .draw_series(LineSeries::new([(0.0, 0.0), (n, 0.0)], BLACK.stroke_width(1)))
                .map_err(|e| e.to_string())?;
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerLeft)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 11))
                .draw()
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())
    }
}

struct Front<'a> {
    results: &'a EstimatorResults,
    scene: &'a str,
}

impl super::Figure for Front<'_> {
    fn draw<DB: plotters::prelude::DrawingBackend>(
        &self,
        root: plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        use plotters::prelude::*;
        let r = self.results;
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let panels = root.split_evenly((1, 2));
        for (panel, method) in panels.iter().zip(["ssao", "ssdo"]) {
            let records: Vec<&TimedRecord> =
                r.timed.iter().filter(|x| x.scene == self.scene && x.method == method).collect();
            let xmax = records.iter().map(|x| x.ms).fold(1.0f64, f64::max) * 1.1;
            let ymax = records.iter().map(|x| x.rmse).fold(0.01f32, f32::max) * 1.1;
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("{}: {} GI time against RMSE", self.scene, method.to_uppercase()), ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(36)
                .y_label_area_size(56)
                .build_cartesian_2d(0.0f64..xmax, 0.0f32..ymax)
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .x_desc("GI ms")
                .y_desc("RMSE to the ray-traced truth")
                .draw()
                .map_err(|e| e.to_string())?;
            for (i, e) in Estimator::ALL.iter().enumerate() {
                let color = COLORS[(i + 1) % COLORS.len()];
                let label = r.best.iter().find(|b| b.estimator == *e).map_or(e.name().to_string(), setting_label);
                let mut pts: Vec<(f64, f32)> =
                    records.iter().filter(|x| x.estimator == *e).map(|x| (x.ms, x.rmse)).collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                chart
                    .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                    .map_err(|e| e.to_string())?
                    .label(label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2)));
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled()))).map_err(|e| e.to_string())?;
            }
            for x in &records {
                let label = format!("{} 1/{} f{}", x.samples, x.scale, x.filter);
                chart
                    .draw_series(std::iter::once(Text::new(label, (x.ms, x.rmse), ("sans-serif", 10))))
                    .map_err(|e| e.to_string())?;
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerLeft)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())
    }
}
