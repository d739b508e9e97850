//! `ssgi bench --back-faces`: the back-face layer ([`ssgi::Config::back_faces`])
//! against the ray-traced truth, and what it costs.
//!
//! Each estimator that assumes a thickness (thickness, march, bitmask, each
//! at its best assumed thickness from `ssgi bench --estimators`) runs with
//! and without the layer, judged converged (50 samples, full resolution,
//! unfiltered: the method's own error) and at the paper's settings. Cost,
//! interleaved on every scene at the paper's settings: each setting's
//! occlusion pass and GI against march's without the layer, and the scene
//! renderer's raster with the layer against without (the extra depth-only
//! pass of the back faces).
//!
//! The choice (see [`choose`]): of the settings with the layer, the lowest
//! mean converged RMSE relative to march's without it, over the scenes of
//! the choice ([`crate::scenes::NAMES`]); any other scene is held out, and
//! judged with the chosen setting only.

use super::core::{converged, met, paper, scene_truth, Case, JUDGED, TIMED};
use super::ratio::{self, Pair, Ratio};
use super::results::TruthInfo;
use crate::frame::SceneFrame;
use crate::scenes::Scene;
use crate::timing::time_submission;
use crate::Error;
use ssgi::{Config, Estimator, Gpu, Method, VariantCache};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The estimators that take the layer, each at its best assumed thickness
/// (bench/lavapipe-estimators), which stays where the layer shows no back.
pub const SETTINGS: [(Estimator, f32); 3] =
    [(Estimator::Thickness, 0.75), (Estimator::March, 0.5), (Estimator::Bitmask, 0.75)];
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

fn with_setting(config: Config, (estimator, thickness): (Estimator, f32), back_faces: bool) -> Config {
    Config { estimator, thickness, back_faces, ..config }
}

fn label((estimator, thickness): (Estimator, f32), back_faces: bool) -> String {
    format!("{} {thickness}{}", estimator.name(), if back_faces { " + back faces" } else { "" })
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
    let march = (Estimator::March, 0.5);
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
                            ..with_setting(case.config(JUDGED), setting, back)
                        };
                        frame.reconfigure(gpu, &crate::DEFAULT_VARIANTS, config)?;
                        let values = truth.judged(gpu, frame, method)?;
                        Ok((truth.compare(&values, method), values))
                    };
                    let (c, values) = judge(&mut frame, converged(method))?;
                    if method == Method::Ssao && setting == march {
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
                        label(setting, back),
                        c.rmse,
                        c.bias,
                        p.rmse,
                        p.bias
                    );
                    results.errors.push(ErrorRecord {
                        scene: scene.name.clone(),
                        method: method.name().into(),
                        estimator: setting.0,
                        thickness: setting.1,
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
        // The cost, at the paper's settings: every setting with the layer
        // against march without it.
        for method in [Method::Ssao, Method::Ssdo] {
            let timed = |setting, back| {
                let config = with_setting(paper(method).config(TIMED), setting, back);
                SceneFrame::sharing(gpu, scene.clone(), config, (w, h), &cache)
            };
            let base = timed(march, false)?;
            for setting in SETTINGS {
                let other = timed(setting, true)?;
                let pair = Pair {
                    name: format!("{}: {} / march", method.name(), label(setting, true)),
                    a: (&base, label(march, false)),
                    b: (&other, label(setting, true)),
                };
                let passes = [method.name(), "GI"];
                for r in ratio::measure_best_of(gpu, &scene.name, &pair, &passes, options.rounds, options.repeats)? {
                    eprintln!("[back faces] {} {} {}: {}", scene.name, r.name, r.pass, r.spread());
                    results.ratios.push(r);
                }
            }
            if method == Method::Ssao {
                let with = timed(march, true)?;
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

/// March without the layer on `scene` and `method`: what every setting is judged against.
fn march_of<'a>(errors: &'a [ErrorRecord], scene: &str, method: &str) -> Option<&'a ErrorRecord> {
    errors.iter().find(|e| e.scene == scene && e.method == method && e.estimator == Estimator::March && !e.back_faces)
}

/// Of the settings with the layer, the lowest mean converged RMSE relative
/// to march's without it over the choice's scenes and both methods.
pub fn choose(errors: &[ErrorRecord]) -> Option<Choice> {
    SETTINGS
        .iter()
        .filter_map(|&(estimator, thickness)| {
            let relative: Vec<f32> = errors
                .iter()
                .filter(|e| e.back_faces && e.estimator == estimator && chosen_on(&e.scene))
                .filter_map(|e| Some(e.converged_rmse / march_of(errors, &e.scene, &e.method)?.converged_rmse))
                .collect();
            (!relative.is_empty()).then(|| Choice {
                estimator,
                thickness,
                relative_rmse: relative.iter().sum::<f32>() / relative.len() as f32,
            })
        })
        .min_by(|a, b| a.relative_rmse.total_cmp(&b.relative_rmse))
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
            label((e.estimator, e.thickness), e.back_faces),
            e.converged_rmse,
            e.converged_mean_error,
            e.paper_rmse,
            e.paper_mean_error
        ));
    }
    md.push_str(
        "\n## Cost\n\nAt the paper's settings, interleaved: each setting with the layer (B) against march without \
         it (A); B / A is the median of the per-round ratios (interquartile range), each pass the fastest of its \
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
    md
}

/// The choice and the targets, each met or missed.
fn targets(r: &BackFaceResults, c: Choice) -> String {
    let chosen = label((c.estimator, c.thickness), true);
    let mut md = format!(
        "\n## The choice and the targets\n\nRule: of the settings with the layer, the lowest mean converged RMSE \
         relative to march's without it, over {} and both methods. Chosen: **{chosen}** ({:.3}).\n\n",
        crate::scenes::NAMES.join(", "),
        c.relative_rmse
    );
    let rows = |scene: &str, method: &str| {
        let with = r
            .errors
            .iter()
            .find(|e| e.scene == scene && e.method == method && e.back_faces && e.estimator == c.estimator);
        with.zip(march_of(&r.errors, scene, method))
    };
    let scenes: Vec<&str> = {
        let mut s: Vec<&str> = r.errors.iter().map(|e| e.scene.as_str()).collect();
        s.dedup();
        s
    };
    let (choice_scenes, held_out): (Vec<&str>, Vec<&str>) = scenes.iter().partition(|s| chosen_on(s));
    for method in ["ssao", "ssdo"] {
        let gains: Vec<(String, f32)> = choice_scenes
            .iter()
            .filter_map(|s| rows(s, method).map(|(w, m)| (s.to_string(), 1.0 - w.converged_rmse / m.converged_rmse)))
            .collect();
        let good = gains.iter().filter(|g| g.1 >= GAIN_TARGET).count();
        let needed = SCENES_TARGET.min(gains.len());
        let listed: Vec<String> = gains.iter().map(|(s, g)| format!("{s} {:+.0} %", -100.0 * g)).collect();
        md.push_str(&format!(
            "- {method}, converged RMSE against march's: {} (target ≥ {:.0} % below on {needed}): {}.\n",
            listed.join(", "),
            100.0 * GAIN_TARGET,
            met(good >= needed)
        ));
        let biases: Vec<String> = choice_scenes
            .iter()
            .filter_map(|s| rows(s, method).map(|(w, _)| format!("{s} {:+.4}", w.converged_mean_error)))
            .collect();
        let all_within = choice_scenes
            .iter()
            .filter_map(|s| rows(s, method))
            .all(|(w, _)| w.converged_mean_error.abs() <= BIAS_TARGET);
        md.push_str(&format!(
            "- {method}, converged mean signed error: {} (target within ±{BIAS_TARGET} on all): {}.\n",
            biases.join(", "),
            met(all_within)
        ));
        let paper: Vec<(String, bool, f64)> = choice_scenes
            .iter()
            .filter_map(|s| {
                let (w, m) = rows(s, method)?;
                let time = r
                    .ratios
                    .iter()
                    .find(|q| q.scene == *s && q.pass == method && q.name == format!("{method}: {chosen} / march"))?
                    .ratio;
                Some((s.to_string(), w.paper_rmse < m.paper_rmse, time))
            })
            .collect();
        let good = paper.iter().filter(|p| p.1 && p.2 <= TIME_TARGET).count();
        let listed: Vec<String> = paper
            .iter()
            .map(|(s, lower, t)| format!("{s} {} at {t:.2}×", if *lower { "lower" } else { "not lower" }))
            .collect();
        md.push_str(&format!(
            "- {method}, paper's settings: error against march's, occlusion pass against march's: {} (target lower \
             at ≤ {TIME_TARGET}× on {}): {}.\n",
            listed.join(", "),
            SCENES_TARGET.min(paper.len()),
            met(good >= SCENES_TARGET.min(paper.len()))
        ));
        for s in &held_out {
            if let Some((w, m)) = rows(s, method) {
                md.push_str(&format!(
                    "- {method}, held out {s}: converged {:.4} against march's {:.4}, paper's settings {:.4} against {:.4} \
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

impl super::results::BenchResults for BackFaceResults {
    const KIND: &'static str = "a back-face bench";
    fn command_mut(&mut self) -> &mut String {
        &mut self.command
    }
    fn markdown(&self) -> String {
        markdown(self)
    }
    fn charts(&self, out: &Path) -> Result<Vec<PathBuf>, Error> {
        change_pictures(self, out)
    }
    fn summary(&self, _: usize) -> String {
        format!("{} judged, {} timed", self.errors.len(), self.ratios.len())
    }
}
