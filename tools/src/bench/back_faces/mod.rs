//! `ssgi bench --back-faces`: the back-face layer ([`ssgi::Config::back_faces`])
//! against the ray-traced truth, and what it costs.
//!
//! Each estimator that assumes a thickness (thickness, march at 2, 4 and 8
//! steps per radius, bitmask, each at its best assumed thickness from
//! `ssgi bench --estimators`; and the bitmask at Bevy's own settings, see
//! [`BEVY_THICKNESS`]) runs with and without the layer, judged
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
//! against the targets, a row each in the report (report.rs).

use super::core::{converged, paper, scene_truth, Case, JUDGED, TIMED};
use super::ratio::{self, Pair, Ratio};
use super::results::TruthInfo;
use crate::frame::SceneFrame;
use crate::scenes::Scene;
use crate::timing::time_submission;
use crate::Error;
use ssgi::constants::{DEFAULT_BITMASK_STEPS, DEFAULT_MARCH_STEPS};
use ssgi::{Config, Estimator, Gpu, Method, VariantCache};
use std::path::PathBuf;
use std::sync::Arc;

/// An estimator that takes the layer, at its assumed thickness (kept where
/// the layer shows no back) and, for march and the bitmask, its steps (the
/// other estimators' stay at the defaults, which their shaders ignore).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setting {
    pub estimator: Estimator,
    pub thickness: f32,
    /// March's steps per radius ([`Config::march_steps`]).
    pub march_steps: u32,
    /// The bitmask's steps per slice side ([`Config::bitmask_steps`]).
    pub bitmask_steps: u32,
}

impl Setting {
    /// `estimator` at `thickness` and the default steps.
    const fn new(estimator: Estimator, thickness: f32) -> Setting {
        Setting { estimator, thickness, march_steps: DEFAULT_MARCH_STEPS, bitmask_steps: DEFAULT_BITMASK_STEPS }
    }

    const fn with_march_steps(self, march_steps: u32) -> Setting {
        Setting { march_steps, ..self }
    }

    const fn with_bitmask_steps(self, bitmask_steps: u32) -> Setting {
        Setting { bitmask_steps, ..self }
    }

    fn config(self, config: Config, back_faces: bool) -> Config {
        let (estimator, thickness) = (self.estimator, self.thickness);
        let (march_steps, bitmask_steps) = (self.march_steps, self.bitmask_steps);
        Config { estimator, thickness, march_steps, bitmask_steps, back_faces, ..config }
    }

    fn label(self, back_faces: bool) -> String {
        let steps = self.estimator.key_steps(self.march_steps, self.bitmask_steps);
        let default = self.estimator.key_steps(DEFAULT_MARCH_STEPS, DEFAULT_BITMASK_STEPS);
        let steps = if steps != default { format!(", {steps} steps") } else { String::new() };
        let bevy = if BEVY.contains(&self) { " (Bevy)" } else { "" };
        let back = if back_faces { " + back faces" } else { "" };
        // Three decimals at most (Bevy's thickness is 0.3432 …), no trailing zeros.
        let thickness = format!("{:.3}", self.thickness);
        let thickness = thickness.trim_end_matches('0').trim_end_matches('.');
        format!("{} {thickness}{steps}{bevy}{back}", self.estimator.name())
    }

    fn of(e: &ErrorRecord) -> Setting {
        Setting::new(e.estimator, e.thickness).with_march_steps(e.march_steps).with_bitmask_steps(e.bitmask_steps)
    }
}

/// What every setting is judged against: march at its default steps, without the layer.
pub const MARCH: Setting = Setting::new(Estimator::March, 0.5);

/// Bevy's assumed thickness as a fraction of the radius: Bevy's SSAO (0.15
/// on, the visibility bitmask) assumes a constant object thickness of 0.25
/// view-space units with an effect radius of 0.5 × 1.457 = 0.7285 units.
/// Here both scale with the scene's radius, so that Bevy's settings are
/// judged against the same truth as every other.
pub const BEVY_THICKNESS: f32 = 0.25 / 0.7285;

/// Bevy's settings of the bitmask: its thickness, and its presets' steps
/// per slice side, 2 (Low: 1 slice, Medium: 2) and 3 (High: 3 slices,
/// Ultra: 9). The slices follow from the sample count here, at 2 × steps
/// depth fetches a slice ([`Estimator::bitmask_slices`]): at the paper's
/// 10 samples 3 slices of 2 and 2 of 3, converged (50) 13 of 2 and 8 of 3.
pub const BEVY: [Setting; 2] = [
    Setting::new(Estimator::Bitmask, BEVY_THICKNESS).with_bitmask_steps(2),
    Setting::new(Estimator::Bitmask, BEVY_THICKNESS).with_bitmask_steps(3),
];

/// Each estimator at its best assumed thickness (bench/lavapipe-estimators),
/// march at each step count, and the bitmask at Bevy's settings.
pub const SETTINGS: [Setting; 7] = [
    Setting::new(Estimator::Thickness, 0.75),
    MARCH,
    MARCH.with_march_steps(4),
    MARCH.with_march_steps(8),
    Setting::new(Estimator::Bitmask, 0.75),
    BEVY[0],
    BEVY[1],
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
    /// The bitmask's steps per slice side (6 in results from before the step count was a setting).
    #[serde(default = "default_bitmask_steps")]
    pub bitmask_steps: u32,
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
    #[serde(default = "default_bitmask_steps")]
    pub bitmask_steps: u32,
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

fn default_bitmask_steps() -> u32 {
    DEFAULT_BITMASK_STEPS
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
                        bitmask_steps: setting.bitmask_steps,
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
                bitmask_steps: setting.bitmask_steps,
                relative_rmse: relative.iter().sum::<f32>() / relative.len() as f32,
            })
        })
        .min_by(|a, b| a.relative_rmse.total_cmp(&b.relative_rmse))
}

mod report;
pub use report::markdown;

#[cfg(test)]
mod tests {
    use super::report::Standing;
    use super::*;

    fn record(scene: &str, method: &str, (setting, back_faces): (Setting, bool), rmse: f32, bias: f32) -> ErrorRecord {
        ErrorRecord {
            scene: scene.into(),
            method: method.into(),
            estimator: setting.estimator,
            thickness: setting.thickness,
            march_steps: setting.march_steps,
            bitmask_steps: setting.bitmask_steps,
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
        assert_eq!(Setting::of(&record("dragon", "ssao", (BEVY[1], false), 0.1, 0.0)), BEVY[1]);
        assert_eq!(BEVY[1].label(true), "bitmask 0.343, 3 steps (Bevy) + back faces");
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
