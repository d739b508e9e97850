//! `ssgi bench --back-faces`: the back-face layer ([`ssgi::Config::back_faces`])
//! against the ray-traced truth, and what it costs.
//!
//! Each estimator that assumes a thickness (thickness, march at 2, 4 and 8
//! steps per radius, bitmask, each at its best assumed thickness from
//! `ssgi bench --estimators`) runs with and without the layer, judged
//! converged (50 samples, full resolution, unfiltered: the method's own
//! error) and at the paper's settings. Cost, interleaved on every scene at
//! the paper's settings: each setting's occlusion pass and GI, with and
//! without the layer, against march's default (2 steps, no layer), and the
//! scene renderer's raster with the layer against without (the extra
//! depth-only pass of the back faces).
//!
//! The choice (see [`choose`]): of the settings with the layer, the lowest
//! mean converged RMSE relative to march's default, over the scenes of the
//! choice ([`crate::scenes::NAMES`]); any other scene is held out, and
//! judged with the chosen setting only. Every setting is also judged
//! against the targets, a row each in the report.

use super::charts;
use super::core::{converged, met, paper, scene_truth, Case, JUDGED, TIMED};
use super::ratio::{self, Pair, Ratio};
use super::results::TruthInfo;
use crate::frame::SceneFrame;
use crate::scenes::Scene;
use crate::timing::time_submission;
use crate::Error;
use ssgi::constants::DEFAULT_MARCH_STEPS;
use ssgi::{Config, Estimator, Gpu, Method, VariantCache};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// An estimator that takes the layer, at its assumed thickness (kept where
/// the layer shows no back) and, for march, its steps per radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setting {
    pub estimator: Estimator,
    pub thickness: f32,
    /// March's steps per radius ([`Config::march_steps`]); the default for the others.
    pub march_steps: u32,
}

impl Setting {
    const fn new(estimator: Estimator, thickness: f32, march_steps: u32) -> Setting {
        Setting { estimator, thickness, march_steps }
    }

    fn config(self, config: Config, back_faces: bool) -> Config {
        Config {
            estimator: self.estimator,
            thickness: self.thickness,
            march_steps: self.march_steps,
            back_faces,
            ..config
        }
    }

    fn label(self, back_faces: bool) -> String {
        let steps = match self.estimator {
            Estimator::March if self.march_steps != DEFAULT_MARCH_STEPS => format!(", {} steps", self.march_steps),
            _ => String::new(),
        };
        let back = if back_faces { " + back faces" } else { "" };
        format!("{} {}{steps}{back}", self.estimator.name(), self.thickness)
    }

    fn of(e: &ErrorRecord) -> Setting {
        Setting::new(e.estimator, e.thickness, e.march_steps)
    }
}

/// What every setting is judged against: march at its default steps, without the layer.
pub const MARCH: Setting = Setting::new(Estimator::March, 0.5, DEFAULT_MARCH_STEPS);

/// Each estimator at its best assumed thickness (bench/lavapipe-estimators),
/// march at each step count.
pub const SETTINGS: [Setting; 5] = [
    Setting::new(Estimator::Thickness, 0.75, DEFAULT_MARCH_STEPS),
    MARCH,
    Setting::new(Estimator::March, 0.5, 4),
    Setting::new(Estimator::March, 0.5, 8),
    Setting::new(Estimator::Bitmask, 0.75, DEFAULT_MARCH_STEPS),
];
/// The targets: the chosen setting's converged RMSE at least this
/// fraction below march's on [`SCENES_TARGET`] scenes for both methods; its
/// mean signed error within ±[`BIAS_TARGET`] on every scene; at the paper's
/// settings and within [`TIME_TARGET`]× march's occlusion pass, a total error
/// below march's on [`SCENES_TARGET`] scenes.
pub const GAIN_TARGET: f32 = 0.25;
pub const SCENES_TARGET: usize = 3;
pub const BIAS_TARGET: f32 = 0.01;
pub const TIME_TARGET: f64 = 1.1;

/// What `ssgi bench --back-faces` runs.
#[derive(Clone, Debug)]
pub struct Options {
    /// Scene names or OBJ paths; those not in [`crate::scenes::NAMES`] are held out of the choice.
    pub scenes: Vec<String>,
    pub width: u32,
    pub height: u32,
    /// Rays per pixel of the truth.
    pub gt_samples: u32,
    pub cache: PathBuf,
    /// Interleaved rounds of the cost, each pass the fastest of `repeats` submissions.
    pub rounds: usize,
    pub repeats: usize,
}

impl Options {
    /// The four scenes and the held-out `CornellBox-Original.obj` at
    /// 512×384 (the estimators bench's size and cached truths), 2048 rays,
    /// 9 rounds of the fastest of 3.
    pub fn full(cache: PathBuf) -> Self {
        let mut scenes: Vec<String> = crate::scenes::NAMES.iter().map(|s| s.to_string()).collect();
        scenes.push("tools/assets/CornellBox-Original.obj".into());
        Options { scenes, width: 512, height: 384, gt_samples: 2048, cache, rounds: 9, repeats: 3 }
    }

    /// Cornell at 96×72, a 64-ray truth, three rounds: the structure, not the figures.
    pub fn quick(cache: PathBuf) -> Self {
        Options {
            scenes: vec!["cornell".into()],
            width: 96,
            height: 72,
            gt_samples: 64,
            rounds: 3,
            repeats: 1,
            ..Self::full(cache)
        }
    }
}

/// One setting's error on one scene and method, converged and at the paper's settings.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct ErrorRecord {
    pub scene: String,
    pub method: String,
    pub estimator: Estimator,
    pub thickness: f32,
    /// March's steps per radius (2 in results from before the step count was a setting).
    #[serde(default = "default_march_steps")]
    pub march_steps: u32,
    pub back_faces: bool,
    pub converged_rmse: f32,
    pub converged_mean_error: f32,
    pub paper_rmse: f32,
    pub paper_mean_error: f32,
}

/// The chosen setting.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
pub struct Choice {
    pub estimator: Estimator,
    pub thickness: f32,
    #[serde(default = "default_march_steps")]
    pub march_steps: u32,
    /// Mean over the choice's scenes and both methods of its converged RMSE
    /// over march's without the layer.
    pub relative_rmse: f32,
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct BackFaceResults {
    pub command: String,
    pub device: String,
    pub size: (u32, u32),
    pub ground_truth: Vec<TruthInfo>,
    pub errors: Vec<ErrorRecord>,
    /// Per scene and method, each setting's occlusion pass and GI against
    /// march's without the layer, at the paper's settings.
    pub ratios: Vec<Ratio>,
    /// The scene renderer's raster with the layer (B) against without (A).
    pub raster: Vec<Ratio>,
    pub choice: Option<Choice>,
    /// Per scene, where march's converged SSAO error changes with the layer
    /// (not kept in results.json: the pictures are written with the run).
    #[serde(skip)]
    pub change_maps: Vec<ChangeMap>,
}

/// March's converged |error| to the truth per pixel, without and with the layer.
#[derive(Clone, Debug)]
pub struct ChangeMap {
    pub scene: String,
    pub size: (u32, u32),
    pub without: Vec<f32>,
    pub with: Vec<f32>,
}

fn default_march_steps() -> u32 {
    DEFAULT_MARCH_STEPS
}

/// Whether `scene` takes part in the choice (else it is held out).
fn chosen_on(scene: &str) -> bool {
    crate::scenes::NAMES.contains(&scene)
}

pub fn run(gpu: &Gpu, options: &Options) -> Result<BackFaceResults, Error> {
    let (w, h) = (options.width, options.height);
    let cache = Arc::new(VariantCache::new());
    let mut results = BackFaceResults {
        command: String::new(),
        device: gpu.describe(),
        size: (w, h),
        ground_truth: Vec::new(),
        errors: Vec::new(),
        ratios: Vec::new(),
        raster: Vec::new(),
        choice: None,
        change_maps: Vec::new(),
    };
    for name in &options.scenes {
        let scene = Scene::load(name)?;
        let mut frame =
            SceneFrame::sharing(gpu, scene.clone(), converged(Method::Ssao).config(JUDGED), (w, h), &cache)?;
        frame.render(gpu)?;
        let truth = scene_truth(gpu, &frame, options.gt_samples, 0, &options.cache)?;
        results.ground_truth.push(truth.info.clone());
        for method in [Method::Ssao, Method::Ssdo] {
            for setting in SETTINGS {
                for back in [false, true] {
                    let judge = |frame: &mut SceneFrame, case: Case| -> Result<_, Error> {
                        let config = Config {
                            radius: scene.radius,
                            environment: scene.environment,
                            ..setting.config(case.config(JUDGED), back)
                        };
                        frame.reconfigure(gpu, &crate::DEFAULT_VARIANTS, config)?;
                        let values = truth.judged(gpu, frame, method)?;
                        Ok((truth.compare(&values, method), values))
                    };
                    let (c, values) = judge(&mut frame, converged(method))?;
                    if method == Method::Ssao && setting == MARCH {
                        let error: Vec<f32> =
                            values.iter().zip(truth.reference(method)).map(|(v, t)| (v - t).abs()).collect();
                        match results.change_maps.iter_mut().find(|m| m.scene == scene.name) {
                            Some(m) => m.with = error,
                            None => results.change_maps.push(ChangeMap {
                                scene: scene.name.clone(),
                                size: (w, h),
                                without: error,
                                with: Vec::new(),
                            }),
                        }
                    }
                    let (p, _) = judge(&mut frame, paper(method))?;
                    eprintln!(
                        "[back faces] {} {} {}: converged {:.4} ({:+.4}), paper {:.4} ({:+.4})",
                        scene.name,
                        method.name(),
                        setting.label(back),
                        c.rmse,
                        c.bias,
                        p.rmse,
                        p.bias
                    );
                    results.errors.push(ErrorRecord {
                        scene: scene.name.clone(),
                        method: method.name().into(),
                        estimator: setting.estimator,
                        thickness: setting.thickness,
                        march_steps: setting.march_steps,
                        back_faces: back,
                        converged_rmse: c.rmse,
                        converged_mean_error: c.bias,
                        paper_rmse: p.rmse,
                        paper_mean_error: p.bias,
                    });
                }
            }
        }
        if !chosen_on(name) {
            continue;
        }
        // The cost, at the paper's settings: every setting, with the layer
        // and without, against march's default without it.
        for method in [Method::Ssao, Method::Ssdo] {
            let timed = |setting: Setting, back| {
                let config = setting.config(paper(method).config(TIMED), back);
                SceneFrame::sharing(gpu, scene.clone(), config, (w, h), &cache)
            };
            let base = timed(MARCH, false)?;
            let others = SETTINGS.iter().flat_map(|&s| [(s, false), (s, true)]).filter(|&o| o != (MARCH, false));
            for (setting, back) in others {
                let other = timed(setting, back)?;
                let pair = Pair {
                    name: cost_name(method.name(), setting, back),
                    a: (&base, MARCH.label(false)),
                    b: (&other, setting.label(back)),
                };
                let passes = [method.name(), "GI"];
                for r in ratio::measure_best_of(gpu, &scene.name, &pair, &passes, options.rounds, options.repeats)? {
                    eprintln!("[back faces] {} {} {}: {}", scene.name, r.name, r.pass, r.spread());
                    results.ratios.push(r);
                }
            }
            if method == Method::Ssao {
                let with = timed(MARCH, true)?;
                results.raster.push(raster_cost(gpu, &scene.name, &base, &with, options)?);
            }
        }
    }
    results.choice = choose(&results.errors);
    Ok(results)
}

/// The scene renderer's raster of `a` (without the layer) and `b` (with),
/// interleaved, each the fastest of the options' repeats.
fn raster_cost(gpu: &Gpu, scene: &str, a: &SceneFrame, b: &SceneFrame, options: &Options) -> Result<Ratio, Error> {
    let time = |f: &SceneFrame| -> Result<f64, Error> {
        let mut best = f64::INFINITY;
        for _ in 0..options.repeats.max(1) {
            best = best.min(time_submission(gpu, |e| {
                f.renderer.encode(e, &f.camera);
                Ok(())
            })?);
        }
        Ok(best)
    };
    // The first draw of each renders the shadow map and compiles the pipelines.
    time(a)?;
    time(b)?;
    let (mut ta, mut tb) = (Vec::new(), Vec::new());
    for round in 0..options.rounds {
        if round % 2 == 0 {
            ta.push(time(a)?);
            tb.push(time(b)?);
        } else {
            tb.push(time(b)?);
            ta.push(time(a)?);
        }
    }
    let cost = Ratio::of_rounds(scene, ["back faces / none", "without", "with", "raster"], &ta, &tb);
    eprintln!(
        "[back faces] {scene} raster with / without: {} ({:.1} against {:.1} ms)",
        cost.spread(),
        cost.b_ms,
        cost.a_ms
    );
    Ok(cost)
}

/// The name of a setting's cost against march's default.
fn cost_name(method: &str, setting: Setting, back_faces: bool) -> String {
    format!("{method}: {} / march", setting.label(back_faces))
}

/// `setting`'s record on `scene` and `method`, with or without the layer.
fn record_of<'a>(
    errors: &'a [ErrorRecord],
    scene: &str,
    method: &str,
    (setting, back_faces): (Setting, bool),
) -> Option<&'a ErrorRecord> {
    errors
        .iter()
        .find(|e| e.scene == scene && e.method == method && Setting::of(e) == setting && e.back_faces == back_faces)
}

/// March's default on `scene` and `method`: what every setting is judged against.
fn march_of<'a>(errors: &'a [ErrorRecord], scene: &str, method: &str) -> Option<&'a ErrorRecord> {
    record_of(errors, scene, method, (MARCH, false))
}

/// Of the settings with the layer, the lowest mean converged RMSE relative
/// to march's default over the choice's scenes and both methods.
pub fn choose(errors: &[ErrorRecord]) -> Option<Choice> {
    SETTINGS
        .iter()
        .filter_map(|&setting| {
            let relative: Vec<f32> = errors
                .iter()
                .filter(|e| e.back_faces && Setting::of(e) == setting && chosen_on(&e.scene))
                .filter_map(|e| Some(e.converged_rmse / march_of(errors, &e.scene, &e.method)?.converged_rmse))
                .collect();
            (!relative.is_empty()).then(|| Choice {
                estimator: setting.estimator,
                thickness: setting.thickness,
                march_steps: setting.march_steps,
                relative_rmse: relative.iter().sum::<f32>() / relative.len() as f32,
            })
        })
        .min_by(|a, b| a.relative_rmse.total_cmp(&b.relative_rmse))
}

/// One setting's standing against the targets for one method, on
/// the choice's scenes: per scene its converged gain over march's default
/// (1 − RMSE / march's), its converged mean signed error, and at the
/// paper's settings whether its error is lower than march's and its
/// occlusion pass's time over march's.
struct Standing {
    gains: Vec<(String, f32)>,
    biases: Vec<(String, f32)>,
    paper: Vec<(String, bool, f64)>,
}

impl Standing {
    fn of(r: &BackFaceResults, setting: (Setting, bool), method: &str) -> Standing {
        let mut s = Standing { gains: Vec::new(), biases: Vec::new(), paper: Vec::new() };
        for scene in scenes(r).into_iter().filter(|s| chosen_on(s)) {
            let (Some(w), Some(m)) = (record_of(&r.errors, scene, method, setting), march_of(&r.errors, scene, method))
            else {
                continue;
            };
            s.gains.push((scene.to_string(), 1.0 - w.converged_rmse / m.converged_rmse));
            s.biases.push((scene.to_string(), w.converged_mean_error));
            let name = cost_name(method, setting.0, setting.1);
            let time = r.ratios.iter().find(|q| q.scene == scene && q.pass == method && q.name == name);
            if let Some(time) = time {
                s.paper.push((scene.to_string(), w.paper_rmse < m.paper_rmse, time.ratio));
            }
        }
        s
    }

    /// Scenes where the converged RMSE is at least [`GAIN_TARGET`] below march's.
    fn gained(&self) -> usize {
        self.gains.iter().filter(|g| g.1 >= GAIN_TARGET).count()
    }

    fn within_bias(&self) -> usize {
        self.biases.iter().filter(|b| b.1.abs() <= BIAS_TARGET).count()
    }

    /// Scenes where the paper's settings' error is lower at ≤ [`TIME_TARGET`]× march's occlusion time.
    fn lower_in_time(&self) -> usize {
        self.paper.iter().filter(|p| p.1 && p.2 <= TIME_TARGET).count()
    }

    /// The three targets, met or not.
    fn met(&self) -> [bool; 3] {
        let needed = |n: usize| SCENES_TARGET.min(n);
        [
            self.gained() >= needed(self.gains.len()),
            self.within_bias() == self.biases.len(),
            self.lower_in_time() >= needed(self.paper.len()),
        ]
    }
}

/// The scenes judged, in order.
fn scenes(r: &BackFaceResults) -> Vec<&str> {
    let mut s: Vec<&str> = r.errors.iter().map(|e| e.scene.as_str()).collect();
    s.dedup();
    s
}

/// Every setting but march's default against the targets, a row each.
fn standings(r: &BackFaceResults) -> String {
    let mut md = format!(
        "\n## Every setting against the targets\n\nPer method, on the {} scenes of the choice: converged RMSE \
         ≥ {gain:.0} % below march's default; converged mean signed error within ±{BIAS_TARGET}; at the \
         paper's settings, error below march's at ≤ {TIME_TARGET}× its occlusion pass. Each cell: the scenes \
         that meet it, **bold** where the target is met.\n\n| setting | SSAO ≥ {gain:.0} % | SSAO bias | SSAO ≤ \
         {TIME_TARGET}× | SSDO ≥ {gain:.0} % | SSDO bias | SSDO ≤ {TIME_TARGET}× |\n|---|---|---|---|---|---|---|\n",
        crate::scenes::NAMES.len(),
        gain = 100.0 * GAIN_TARGET
    );
    for setting in SETTINGS.iter().flat_map(|&s| [(s, false), (s, true)]).filter(|&o| o != (MARCH, false)) {
        let mut row = format!("| {} |", setting.0.label(setting.1));
        for method in ["ssao", "ssdo"] {
            let s = Standing::of(r, setting, method);
            let met = s.met();
            let counts =
                [(s.gained(), s.gains.len()), (s.within_bias(), s.biases.len()), (s.lower_in_time(), s.paper.len())];
            for ((n, of), met) in counts.into_iter().zip(met) {
                row.push_str(&if met { format!(" **{n} of {of}** |") } else { format!(" {n} of {of} |") });
            }
        }
        md.push_str(&row);
        md.push('\n');
    }
    md
}

pub fn markdown(r: &BackFaceResults) -> String {
    let mut md = format!(
        "# The back-face layer against the ray-traced truth\n\n`{}`\n\n{}; {}×{}. RMSE to the truth (mean signed \
         error), each estimator at its assumed thickness (kept where the layer shows no back), without and with \
         the layer. *Converged*: 50 samples, full resolution, unfiltered (the method's own error); *paper*: 10 \
         samples, 1/2, 7×7 filter, 3×3 upsampling.\n\n",
        r.command, r.device, r.size.0, r.size.1
    );
    for t in &r.ground_truth {
        md.push_str(&format!(
            "- truth of {}: {} rays, noise {:.4} (AO) / {:.4} (SSDO){}\n",
            t.scene,
            t.samples,
            t.ao_noise,
            t.ambient_noise,
            if t.cached { ", cached" } else { "" }
        ));
    }
    md.push_str("\n| scene | method | setting | converged | paper's settings |\n|---|---|---|---|---|\n");
    for e in &r.errors {
        md.push_str(&format!(
            "| {}{} | {} | {} | {:.4} ({:+.4}) | {:.4} ({:+.4}) |\n",
            e.scene,
            if chosen_on(&e.scene) { "" } else { " (held out)" },
            e.method,
            Setting::of(e).label(e.back_faces),
            e.converged_rmse,
            e.converged_mean_error,
            e.paper_rmse,
            e.paper_mean_error
        ));
    }
    md.push_str(
        "\n## Cost\n\nAt the paper's settings, interleaved: each setting with the layer and without (B) against \
         march's default, 2 steps without the layer (A); B / A is the median of the per-round ratios (interquartile range), each pass the fastest of its \
         repeats.\n\n| scene | comparison | pass | A ms | B ms | B / A |\n|---|---|---|---|---|---|\n",
    );
    for c in &r.ratios {
        md.push_str(&format!(
            "| {} | {} | {} | {:.2} | {:.2} | {} |\n",
            c.scene,
            c.name,
            c.pass,
            c.a_ms,
            c.b_ms,
            c.spread()
        ));
    }
    md.push_str(
        "\nThe scene renderer's raster (G-buffer, and with the layer its depth-only pass of the back faces; the \
         shadow map is drawn once, before the rounds):\n\n| scene | without ms | with ms | with / without |\n|---|---|---|---|\n",
    );
    for c in &r.raster {
        md.push_str(&format!("| {} | {:.1} | {:.1} | {} |\n", c.scene, c.a_ms, c.b_ms, c.spread()));
    }
    if let Some(c) = r.choice {
        md.push_str(&targets(r, c));
    }
    md.push_str(&standings(r));
    md
}

/// The choice and the targets, each met or missed.
fn targets(r: &BackFaceResults, c: Choice) -> String {
    let setting = Setting::new(c.estimator, c.thickness, c.march_steps);
    let mut md = format!(
        "\n## The choice and the targets\n\nRule: of the settings with the layer, the lowest mean converged RMSE \
         relative to march's default (2 steps, no layer), over {} and both methods. Chosen: **{}** ({:.3}).\n\n",
        crate::scenes::NAMES.join(", "),
        setting.label(true),
        c.relative_rmse
    );
    let held_out: Vec<&str> = scenes(r).into_iter().filter(|s| !chosen_on(s)).collect();
    for method in ["ssao", "ssdo"] {
        let s = Standing::of(r, (setting, true), method);
        let [gain, bias, paper] = s.met();
        let listed: Vec<String> = s.gains.iter().map(|(s, g)| format!("{s} {:+.0} %", -100.0 * g)).collect();
        md.push_str(&format!(
            "- {method}, converged RMSE against march's: {} (target ≥ {:.0} % below on {}): {}.\n",
            listed.join(", "),
            100.0 * GAIN_TARGET,
            SCENES_TARGET.min(s.gains.len()),
            met(gain)
        ));
        let biases: Vec<String> = s.biases.iter().map(|(s, b)| format!("{s} {b:+.4}")).collect();
        md.push_str(&format!(
            "- {method}, converged mean signed error: {} (target within ±{BIAS_TARGET} on all): {}.\n",
            biases.join(", "),
            met(bias)
        ));
        let listed: Vec<String> = s
            .paper
            .iter()
            .map(|(s, lower, t)| format!("{s} {} at {t:.2}×", if *lower { "lower" } else { "not lower" }))
            .collect();
        md.push_str(&format!(
            "- {method}, paper's settings: error against march's, occlusion pass against march's: {} (target lower \
             at ≤ {TIME_TARGET}× on {}): {}.\n",
            listed.join(", "),
            SCENES_TARGET.min(s.paper.len()),
            met(paper)
        ));
        for scene in &held_out {
            let with = record_of(&r.errors, scene, method, (setting, true));
            if let Some((w, m)) = with.zip(march_of(&r.errors, scene, method)) {
                md.push_str(&format!(
                    "- {method}, held out {scene}: converged {:.4} against march's {:.4}, paper's settings {:.4} against {:.4} \
                     (target no worse converged): {}.\n",
                    w.converged_rmse,
                    m.converged_rmse,
                    w.paper_rmse,
                    m.paper_rmse,
                    met(w.converged_rmse <= m.converged_rmse)
                ));
            }
        }
    }
    md
}

/// Writes `back-faces-SCENE.png` per change map: green where the layer
/// lowers march's converged SSAO error, red where it raises it, by how much
/// (full at 0.1), grey where the pixel is not covered.
fn change_pictures(r: &BackFaceResults, out: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut written = Vec::new();
    for m in r.change_maps.iter().filter(|m| m.with.len() == m.without.len()) {
        let name = Path::new(&m.scene).file_stem().map_or(m.scene.clone(), |s| s.to_string_lossy().into_owned());
        let path = out.join(format!("back-faces-{name}.png"));
        crate::output::write_png_rgb(&path, m.size.0, m.size.1, |i| {
            let change = m.with[i] - m.without[i];
            if change.is_nan() {
                return [0.25; 3];
            }
            let t = (change.abs() * 10.0).min(1.0);
            if change < 0.0 {
                [0.1 * (1.0 - t), 0.1 + 0.9 * t, 0.1 * (1.0 - t)]
            } else {
                [0.1 + 0.9 * t, 0.1 * (1.0 - t), 0.1 * (1.0 - t)]
            }
        })?;
        written.push(path);
    }
    Ok(written)
}

/// Per scene of the choice, `pareto-back-faces-SCENE`: each setting's
/// occlusion pass time over march's default (interleaved, the median of the
/// rounds) against its RMSE to the truth, at the paper's settings (top) and
/// converged (bottom), SSAO left and SSDO right; a colour per setting (march
/// per step count), a ring without the layer joined to a disc with it.
fn pareto_charts(r: &BackFaceResults, out: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut written = Vec::new();
    for scene in scenes(r).into_iter().filter(|s| chosen_on(s)) {
        if !r.ratios.iter().any(|q| q.scene == scene) {
            continue;
        }
        let file = format!("pareto-back-faces-{scene}");
        written.extend(charts::plot(out, &file, (1100, 860), &Front { results: r, scene })?);
    }
    Ok(written)
}

struct Front<'a> {
    results: &'a BackFaceResults,
    scene: &'a str,
}

impl Front<'_> {
    /// (time over march's default, RMSE) of `setting` for `method`,
    /// converged or at the paper's settings; march's default is 1 by definition.
    fn point(&self, setting: (Setting, bool), method: &str, converged: bool) -> Option<(f64, f32)> {
        let e = record_of(&self.results.errors, self.scene, method, setting)?;
        let time = if setting == (MARCH, false) {
            1.0
        } else {
            let name = cost_name(method, setting.0, setting.1);
            self.results.ratios.iter().find(|q| q.scene == self.scene && q.pass == method && q.name == name)?.ratio
        };
        Some((time, if converged { e.converged_rmse } else { e.paper_rmse }))
    }
}

impl charts::Figure for Front<'_> {
    fn draw<DB: plotters::prelude::DrawingBackend>(
        &self,
        root: plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        use plotters::prelude::*;
        const COLORS: [RGBColor; 5] = [
            RGBColor(31, 119, 180),
            RGBColor(44, 160, 44),
            RGBColor(214, 39, 40),
            RGBColor(148, 103, 189),
            RGBColor(255, 127, 14),
        ];
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let panels = root.split_evenly((2, 2));
        let cells = [(false, "ssao"), (false, "ssdo"), (true, "ssao"), (true, "ssdo")];
        for (panel, (converged, method)) in panels.iter().zip(cells) {
            let points: Vec<(f64, f32)> = SETTINGS
                .iter()
                .flat_map(|&s| [(s, false), (s, true)])
                .filter_map(|setting| self.point(setting, method, converged))
                .collect();
            let xmax = points.iter().map(|p| p.0).fold(1.0f64, f64::max) * 1.1;
            let ymax = points.iter().map(|p| p.1).fold(0.01f32, f32::max) * 1.15;
            let what = if converged { "converged error" } else { "paper's settings" };
            let caption = format!("{}: {}, {what} (○ without the layer, ● with)", self.scene, method.to_uppercase());
            let axes =
                ["occlusion pass time at the paper's settings / march's default", "RMSE to the ray-traced truth"];
            let mut chart = charts::panel(panel, (&caption, 17), 0.0..xmax, 0.0..ymax, axes)?;
            for (i, &setting) in SETTINGS.iter().enumerate() {
                let color = COLORS[i % COLORS.len()];
                let pair: Vec<(f64, f32)> = [false, true]
                    .into_iter()
                    .filter_map(|back| self.point((setting, back), method, converged))
                    .collect();
                // Without the layer to with it: the arrow of what the layer buys and costs.
                chart.draw_series(LineSeries::new(pair.clone(), color.stroke_width(1))).map_err(|e| e.to_string())?;
                if let Some(&without) = pair.first() {
                    chart
                        .draw_series(std::iter::once(Circle::new(without, 5, color.stroke_width(2))))
                        .map_err(|e| e.to_string())?;
                }
                if let Some(&with) = pair.get(1) {
                    chart
                        .draw_series(std::iter::once(Circle::new(with, 5, color.filled())))
                        .map_err(|e| e.to_string())?
                        .label(setting.label(false))
                        .legend(move |(x, y)| Circle::new((x + 8, y), 5, color.filled()));
                }
            }
            charts::legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        }
        root.present().map_err(|e| e.to_string())
    }
}

impl super::results::BenchResults for BackFaceResults {
    const KIND: &'static str = "a back-face bench";
    fn command_mut(&mut self) -> &mut String {
        &mut self.command
    }
    fn markdown(&self) -> String {
        markdown(self)
    }
    fn charts(&self, out: &Path) -> Result<Vec<PathBuf>, Error> {
        let mut written = change_pictures(self, out)?;
        written.extend(pareto_charts(self, out)?);
        Ok(written)
    }
    fn summary(&self, _: usize) -> String {
        format!("{} judged, {} timed", self.errors.len(), self.ratios.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(scene: &str, method: &str, (setting, back_faces): (Setting, bool), rmse: f32, bias: f32) -> ErrorRecord {
        ErrorRecord {
            scene: scene.into(),
            method: method.into(),
            estimator: setting.estimator,
            thickness: setting.thickness,
            march_steps: setting.march_steps,
            back_faces,
            converged_rmse: rmse,
            converged_mean_error: bias,
            paper_rmse: rmse + 0.01,
            paper_mean_error: bias,
        }
    }

    fn ratio(scene: &str, method: &str, setting: (Setting, bool), ratio: f64) -> Ratio {
        let name = cost_name(method, setting.0, setting.1);
        Ratio::of_rounds(scene, [name.as_str(), "a", "b", method], &[1.0], &[ratio])
    }

    /// The rule picks the setting with the layer of the lowest mean
    /// relative error, and each target counts the scenes that meet it.
    #[test]
    fn the_choice_and_the_standings_follow_the_records() {
        let (four, eight) = (SETTINGS[2], SETTINGS[3]);
        assert_eq!((four.march_steps, eight.march_steps), (4, 8));
        let mut errors = Vec::new();
        let mut ratios = Vec::new();
        for (i, scene) in crate::scenes::NAMES.iter().enumerate() {
            for method in ["ssao", "ssdo"] {
                errors.push(record(scene, method, (MARCH, false), 0.10, 0.02));
                // 4 steps: 30 % lower everywhere; 8 steps: 40 % lower but biased on one scene.
                errors.push(record(scene, method, (four, true), 0.07, 0.005));
                errors.push(record(scene, method, (eight, true), 0.06, if i == 0 { 0.02 } else { 0.0 }));
                ratios.push(ratio(scene, method, (four, true), 1.05));
                ratios.push(ratio(scene, method, (eight, true), 1.5));
            }
        }
        let choice = choose(&errors).unwrap_or_else(|| panic!("no choice"));
        assert_eq!((choice.estimator, choice.march_steps), (Estimator::March, 8));
        assert!((choice.relative_rmse - 0.6).abs() < 1e-5, "{}", choice.relative_rmse);
        let r = BackFaceResults {
            command: String::new(),
            device: String::new(),
            size: (1, 1),
            ground_truth: Vec::new(),
            errors,
            ratios,
            raster: Vec::new(),
            choice: Some(choice),
            change_maps: Vec::new(),
        };
        let four_ssao = Standing::of(&r, (four, true), "ssao");
        assert_eq!((four_ssao.gained(), four_ssao.within_bias(), four_ssao.lower_in_time()), (4, 4, 4));
        assert_eq!(four_ssao.met(), [true, true, true]);
        let eight_ssdo = Standing::of(&r, (eight, true), "ssdo");
        assert_eq!((eight_ssdo.gained(), eight_ssdo.within_bias(), eight_ssdo.lower_in_time()), (4, 3, 0));
        assert_eq!(eight_ssdo.met(), [true, false, false]);
        let md = markdown(&r);
        assert!(md.contains("Chosen: **march 0.5, 8 steps + back faces** (0.600)"), "{md}");
        assert!(md.contains("| march 0.5, 4 steps + back faces | **4 of 4** | **4 of 4** | **4 of 4** |"), "{md}");
    }
}
