//! `ssgi bench --in-app`: what the in-app resolve costs. An app that embeds
//! ssgi already has a full-resolution lighting pass; with the in-app resolve
//! ssgi's GI stops at the compute resolution and that pass calls the module's
//! function. Its marginal cost is the app's pass with the function against
//! the same pass without GI: the module's unoccluded environment, so that
//! the app still reads its normal and draws its sky (tools/src/lighting).
//! What it adds over the cheapest pass, a flat ambient and sky with no
//! normal read, is reported beside it. Both are set beside the standalone
//! resolve that it replaces and the whole GI of both paths.
//! Every round times all of them, interleaved (the order flips each round),
//! and each figure is the median of its per-round ratios, with their spread.
//!
//! Then the paper's levers on both paths ([`Lever`]): half resolution
//! against full, specialised variants against generic, adaptive sampling
//! against uniform, each pair's GI timed in the same rounds on the
//! standalone path and on the in-app one.

use super::core::{met, paper, paper_adaptive, Case};
use super::ratio::frame_ms;
use crate::frame::SceneFrame;
use crate::lighting::{self, Ambient, AppLighting};
use crate::scenes::Scene;
use crate::timing::{median, quantile, time_submission};
use crate::Error;
use ssgi::{Gpu, Method, Outputs, Samples, Shader, VariantCache};
use std::sync::Arc;

/// What `ssgi bench --in-app` runs.
#[derive(Clone, Debug)]
pub struct Options {
    pub scenes: Vec<String>,
    pub width: u32,
    pub height: u32,
    /// Interleaved rounds.
    pub rounds: usize,
    /// Submissions per timing, the fastest kept (an interruption only adds time).
    pub repeats: usize,
    pub(super) cases: Vec<Case>,
    pub(super) levers: Vec<Lever>,
}

/// One of the paper's levers: `b` against `a`, where `b` is the costlier
/// (full resolution, generic variants, uniform 50), so that B / A is what
/// the lever saves.
#[derive(Clone, Copy, Debug)]
pub struct Lever {
    pub name: &'static str,
    pub(super) a: Case,
    pub(super) b: Case,
}

impl Lever {
    /// Half resolution against full, a quarter against half, specialised
    /// against generic at 50 samples (SSAO), adaptive against uniform 50
    /// (SSDO, the paper's SSDOv): the comparisons of issue 21's targets.
    fn paper_levers() -> Vec<Lever> {
        let ssao = paper(Method::Ssao);
        let ssao50 = Case { samples: Samples::Uniform(50), ..ssao };
        let adaptive = paper_adaptive();
        vec![
            Lever { name: "full / half", a: ssao, b: Case { scale: 1, ..ssao } },
            Lever { name: "half / quarter", a: Case { scale: 4, ..ssao }, b: ssao },
            Lever { name: "generic / specialised", a: ssao50, b: Case { shader: Shader::Generic, ..ssao50 } },
            Lever { name: "uniform 50 / adaptive", a: adaptive, b: Case { samples: Samples::Uniform(50), ..adaptive } },
        ]
    }
}

impl Options {
    /// The dragon at 1024×768, paper settings: SSAO 10 and 20, SSDO 10, from
    /// half resolution, with the 3×3 and the 2×2 upsampling, and SSAO 10
    /// from a quarter; 15 rounds.
    pub fn full() -> Self {
        let ssao = paper(Method::Ssao);
        let ssao20 = Case { samples: Samples::Uniform(20), ..ssao };
        let ssdo = paper(Method::Ssdo);
        Options {
            scenes: vec!["dragon".into()],
            width: 1024,
            height: 768,
            rounds: 15,
            repeats: 3,
            cases: vec![
                ssao,
                ssao20,
                ssdo,
                Case { scale: 4, ..ssao },
                Case { upsample: 2, ..ssao20 },
                Case { upsample: 2, ..ssdo },
            ],
            levers: Lever::paper_levers(),
        }
    }

    /// Cornell at 160×120, two cases, three rounds: the structure, not the figures.
    pub fn quick() -> Self {
        Options {
            scenes: vec!["cornell".into()],
            width: 160,
            height: 120,
            rounds: 3,
            repeats: 1,
            cases: vec![paper(Method::Ssao), Case { upsample: 2, ..paper(Method::Ssdo) }],
            levers: Lever::paper_levers().into_iter().take(1).collect(),
        }
    }
}

/// A median of per-round values and their interquartile range.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Spread {
    pub median: f64,
    pub q1: f64,
    pub q3: f64,
}

impl Spread {
    fn of(values: &[f64]) -> Self {
        let mut sorted: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        sorted.sort_by(f64::total_cmp);
        Spread { median: quantile(&sorted, 0.5), q1: quantile(&sorted, 0.25), q3: quantile(&sorted, 0.75) }
    }

    fn text(&self) -> String {
        format!("{:.2} ({:.2}–{:.2})", self.median, self.q1, self.q3)
    }
}

/// One configuration on one scene.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct InAppRecord {
    pub scene: String,
    pub config: String,
    pub method: String,
    pub samples: u32,
    pub scale: u32,
    pub upsample: u32,
    /// Medians over the rounds, ms: today's path, the standalone resolve
    /// with the 3×3 upsampling (`Outputs::LIGHTING`), its GI (every pass)
    /// and its resolve alone; and the same with this configuration's kernel.
    pub baseline_gi_ms: f64,
    pub baseline_resolve_ms: f64,
    pub standalone_gi_ms: f64,
    pub standalone_resolve_ms: f64,
    /// The in-app path's GI up to the compute resolution (`Outputs::AMBIENT`).
    pub chain_ms: f64,
    /// The app's lighting pass with ssgi's function, without GI (the
    /// unoccluded environment; 0 in results from before it was timed), and
    /// with a flat ambient.
    pub app_pass_ms: f64,
    #[serde(default)]
    pub unoccluded_pass_ms: f64,
    pub flat_pass_ms: f64,
    /// Per round: (app pass − unoccluded pass) / today's resolve.
    pub marginal_over_resolve: Spread,
    /// Per round: (chain + app pass − unoccluded pass) / today's GI.
    pub gi_over_standalone: Spread,
    /// Per round: this kernel's standalone resolve / today's.
    pub standalone_over_baseline: Spread,
    /// Per round: app pass − unoccluded pass, ms (in results from before
    /// the unoccluded pass was timed: app pass − flat pass).
    pub marginal_ms: Spread,
    /// Per round: app pass − flat pass, ms.
    #[serde(default)]
    pub marginal_over_flat_ms: Option<Spread>,
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct InAppResults {
    pub command: String,
    pub device: String,
    pub width: u32,
    pub height: u32,
    pub rounds: usize,
    pub repeats: usize,
    pub records: Vec<InAppRecord>,
    /// The paper's levers on both paths (absent from results before them).
    #[serde(default)]
    pub levers: Vec<LeverRecord>,
}

/// One lever on one scene: its B / A on each path, per round.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct LeverRecord {
    pub scene: String,
    pub lever: String,
    pub a: String,
    pub b: String,
    /// Medians over the rounds, ms: the standalone path's GI (`Outputs::LIGHTING`,
    /// every pass), and the in-app path's (`Outputs::AMBIENT`'s passes and what
    /// ssgi's function adds to the app's pass), of A and of B.
    pub standalone_ms: (f64, f64),
    pub in_app_ms: (f64, f64),
    /// Per round: B / A on each path.
    pub standalone: Spread,
    pub in_app: Spread,
}

/// The fastest of `repeats` submissions of `encode`, ms.
fn best_of(
    gpu: &Gpu,
    repeats: usize,
    mut encode: impl FnMut(&mut wgpu::CommandEncoder) -> Result<(), Error>,
) -> Result<f64, Error> {
    let mut best = f64::INFINITY;
    for _ in 0..repeats.max(1) {
        let mut result = Ok(());
        let ms = time_submission(gpu, |e| {
            result = encode(e);
            Ok(())
        })?;
        result?;
        best = best.min(ms);
    }
    Ok(best)
}

/// One round's timings, ms.
struct Round {
    baseline: Vec<f64>,
    standalone: Vec<f64>,
    chain: Vec<f64>,
    app: f64,
    unoccluded: f64,
    flat: f64,
}

/// The app's pass without GI, timed in every round beside the pass with it.
struct WithoutGi {
    unoccluded: (AppLighting, wgpu::TextureView),
    flat: (AppLighting, wgpu::TextureView),
}

impl WithoutGi {
    fn new(gpu: &Gpu, frame: &SceneFrame, size: (u32, u32)) -> Result<Self, Error> {
        let module = frame.pipeline.ambient().ok_or_else(|| {
            Error::invalid("outputs", "no in-app resolve", "Outputs::AMBIENT, whose module the app's pass includes")
        })?;
        let unoccluded = AppLighting::new(&gpu.device, Ambient::Unoccluded(module), lighting::FORMAT);
        Ok(WithoutGi { unoccluded: (unoccluded, lighting_target(gpu, size)), flat: flat_lighting(gpu, frame, size) })
    }

    /// The unoccluded pass (it takes `frame`'s bind group, as the pass with GI does), ms.
    fn time_unoccluded(&self, gpu: &Gpu, frame: &SceneFrame, repeats: usize) -> Result<f64, Error> {
        let (pass, view) = &self.unoccluded;
        let inputs = frame.inputs();
        let group = frame.pipeline.ambient_bind_group()?;
        best_of(gpu, repeats, |e| pass.encode(&gpu.device, e, &inputs, Some(&group), view))
    }

    fn time_flat(&self, gpu: &Gpu, frame: &SceneFrame, repeats: usize) -> Result<f64, Error> {
        let (pass, view) = &self.flat;
        let inputs = frame.inputs();
        best_of(gpu, repeats, |e| pass.encode(&gpu.device, e, &inputs, None, view))
    }
}

pub fn run(gpu: &Gpu, options: &Options) -> Result<InAppResults, Error> {
    let cache = Arc::new(VariantCache::new());
    let size = (options.width, options.height);
    let (mut records, mut levers) = (Vec::new(), Vec::new());
    for name in &options.scenes {
        let scene = Scene::load(name)?;
        for case in &options.cases {
            let frame = |outputs| SceneFrame::sharing(gpu, scene.clone(), case.config(outputs), size, &cache);
            let (standalone, in_app) = (frame(Outputs::LIGHTING)?, frame(Outputs::AMBIENT)?);
            // Today's path: the 3×3 standalone resolve (the frame above when that is the case's).
            let today = Case { upsample: 3, ..*case };
            let other = (case.upsample != 3)
                .then(|| SceneFrame::sharing(gpu, scene.clone(), today.config(Outputs::LIGHTING), size, &cache))
                .transpose()?;
            let baseline = other.as_ref().unwrap_or(&standalone);
            let without = WithoutGi::new(gpu, &in_app, size)?;
            for f in [baseline, &standalone, &in_app] {
                f.warm_up(gpu)?;
                f.render(gpu)?;
            }
            let time_app = || best_of(gpu, options.repeats, |e| in_app.encode_app_lighting(gpu, e));
            let time_unoccluded = || without.time_unoccluded(gpu, &in_app, options.repeats);
            let time_flat = || without.time_flat(gpu, &in_app, options.repeats);
            time_unoccluded()?;
            time_flat()?;
            let mut rounds = Vec::with_capacity(options.rounds);
            for round in 0..options.rounds {
                // A (standalone) then B (in-app: chain, then the app pass with
                // and without GI, in alternating order), or B then A.
                let in_app_round = || -> Result<(Vec<f64>, [f64; 3]), Error> {
                    let chain = frame_ms(gpu, &in_app, options.repeats)?;
                    let passes = if round % 4 < 2 {
                        let app = time_app()?;
                        [app, time_unoccluded()?, time_flat()?]
                    } else {
                        let (flat, unoccluded) = (time_flat()?, time_unoccluded()?);
                        [time_app()?, unoccluded, flat]
                    };
                    Ok((chain, passes))
                };
                let standalone_round = || -> Result<(Vec<f64>, Vec<f64>), Error> {
                    let s = frame_ms(gpu, &standalone, options.repeats)?;
                    let b = if other.is_some() { frame_ms(gpu, baseline, options.repeats)? } else { s.clone() };
                    Ok((b, s))
                };
                let ((baseline_ms, standalone_ms), (chain, [app, unoccluded, flat])) = if round % 2 == 0 {
                    let s = standalone_round()?;
                    (s, in_app_round()?)
                } else {
                    let b = in_app_round()?;
                    (standalone_round()?, b)
                };
                rounds.push(Round { baseline: baseline_ms, standalone: standalone_ms, chain, app, unoccluded, flat });
            }
            let names = standalone.pipeline.pass_names();
            let resolve = names.iter().position(|&n| n == "resolve").ok_or_else(|| {
                Error::invalid("case", case.label(), "a reduced scale, whose lighting is the standalone resolve")
            })?;
            // The baseline's passes are the same, with the 3×3 resolve.
            let per_round = |f: &dyn Fn(&Round) -> f64| rounds.iter().map(f).collect::<Vec<f64>>();
            let total = |v: &[f64]| v.iter().sum::<f64>();
            let med = |f: &dyn Fn(&Round) -> f64| median(&per_round(f));
            records.push(InAppRecord {
                scene: scene.name.clone(),
                config: case.label(),
                method: case.method.name().to_string(),
                samples: case.samples.counts().first().copied().unwrap_or(0),
                scale: case.scale,
                upsample: case.upsample,
                baseline_gi_ms: med(&|r| total(&r.baseline)),
                baseline_resolve_ms: med(&|r| r.baseline[resolve]),
                standalone_gi_ms: med(&|r| total(&r.standalone)),
                standalone_resolve_ms: med(&|r| r.standalone[resolve]),
                chain_ms: med(&|r| total(&r.chain)),
                app_pass_ms: med(&|r| r.app),
                unoccluded_pass_ms: med(&|r| r.unoccluded),
                flat_pass_ms: med(&|r| r.flat),
                marginal_over_resolve: Spread::of(&per_round(&|r| (r.app - r.unoccluded) / r.baseline[resolve])),
                gi_over_standalone: Spread::of(&per_round(&|r| {
                    (total(&r.chain) + r.app - r.unoccluded) / total(&r.baseline)
                })),
                standalone_over_baseline: Spread::of(&per_round(&|r| r.standalone[resolve] / r.baseline[resolve])),
                marginal_ms: Spread::of(&per_round(&|r| r.app - r.unoccluded)),
                marginal_over_flat_ms: Some(Spread::of(&per_round(&|r| r.app - r.flat))),
            });
            eprintln!("in-app resolve: {} {} done", scene.name, case.label());
        }
        for lever in &options.levers {
            let record = lever_record(gpu, options, &scene, lever, &cache)?;
            eprintln!(
                "in-app resolve: {} {}: standalone {}, in-app {}",
                scene.name,
                lever.name,
                record.standalone.text(),
                record.in_app.text()
            );
            levers.push(record);
        }
    }
    Ok(InAppResults {
        command: String::new(),
        device: gpu.describe(),
        width: options.width,
        height: options.height,
        rounds: options.rounds,
        repeats: options.repeats,
        records,
        levers,
    })
}

/// `lever` on `scene`: A and B on the standalone path and on the in-app one,
/// all four in every round (the order flips each round). The in-app GI is
/// its passes up to the compute resolution plus the app pass with ssgi's
/// function less the same pass without GI (unoccluded), timed in the same round.
fn lever_record(
    gpu: &Gpu,
    options: &Options,
    scene: &Scene,
    lever: &Lever,
    cache: &Arc<VariantCache>,
) -> Result<LeverRecord, Error> {
    let size = (options.width, options.height);
    let frame = |case: &Case, outputs| SceneFrame::sharing(gpu, scene.clone(), case.config(outputs), size, cache);
    let standalone = [frame(&lever.a, Outputs::LIGHTING)?, frame(&lever.b, Outputs::LIGHTING)?];
    let in_app = [frame(&lever.a, Outputs::AMBIENT)?, frame(&lever.b, Outputs::AMBIENT)?];
    for f in standalone.iter().chain(&in_app) {
        f.warm_up(gpu)?;
        f.render(gpu)?;
    }
    let without = WithoutGi::new(gpu, &in_app[0], size)?;
    let time_without = || without.time_unoccluded(gpu, &in_app[0], options.repeats);
    time_without()?;
    let gi = |f: &SceneFrame| -> Result<f64, Error> { Ok(frame_ms(gpu, f, options.repeats)?.iter().sum()) };
    let in_app_gi = |f: &SceneFrame, without_ms: f64| -> Result<f64, Error> {
        let chain = gi(f)?;
        let app = best_of(gpu, options.repeats, |e| f.encode_app_lighting(gpu, e))?;
        Ok(chain + app - without_ms)
    };
    let (mut sa, mut sb, mut ia, mut ib) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for round in 0..options.rounds {
        let without_ms = time_without()?;
        if round % 2 == 0 {
            sa.push(gi(&standalone[0])?);
            sb.push(gi(&standalone[1])?);
            ia.push(in_app_gi(&in_app[0], without_ms)?);
            ib.push(in_app_gi(&in_app[1], without_ms)?);
        } else {
            ib.push(in_app_gi(&in_app[1], without_ms)?);
            ia.push(in_app_gi(&in_app[0], without_ms)?);
            sb.push(gi(&standalone[1])?);
            sa.push(gi(&standalone[0])?);
        }
    }
    let per_round = |a: &[f64], b: &[f64]| Spread::of(&a.iter().zip(b).map(|(a, b)| b / a).collect::<Vec<_>>());
    Ok(LeverRecord {
        scene: scene.name.clone(),
        lever: lever.name.to_string(),
        a: lever.a.label(),
        b: lever.b.label(),
        standalone_ms: (median(&sa), median(&sb)),
        in_app_ms: (median(&ia), median(&ib)),
        standalone: per_round(&sa, &sb),
        in_app: per_round(&ia, &ib),
    })
}

/// The app's lighting pass with a flat ambient (the app without GI), and its target.
fn flat_lighting(gpu: &Gpu, frame: &SceneFrame, size: (u32, u32)) -> (AppLighting, wgpu::TextureView) {
    let env = frame.pipeline.config().environment;
    let mean = |a: [f32; 3], b: [f32; 3]| std::array::from_fn(|c| 0.5 * (a[c] + b[c]));
    let irradiance = mean(env.sky, env.ground).map(|v| std::f32::consts::PI * v);
    let flat = AppLighting::new(&gpu.device, Ambient::Flat { irradiance, sky: env.sky }, lighting::FORMAT);
    (flat, lighting_target(gpu, size))
}

/// A target for a lighting pass timed without GI.
fn lighting_target(gpu: &Gpu, size: (u32, u32)) -> wgpu::TextureView {
    let target = ssgi::gpu::texture_2d(
        &gpu.device,
        "lighting without gi",
        size,
        lighting::FORMAT,
        wgpu::TextureUsages::RENDER_ATTACHMENT,
    );
    target.create_view(&Default::default())
}

/// The targets: the in-app resolve adds at most a quarter of the
/// standalone resolve; the GI with it is at most half the standalone GI for
/// SSAO 20 and SSDO 10.
const MARGINAL_TARGET: f64 = 0.25;
const GI_TARGET: f64 = 0.5;

fn gi_target_applies(r: &InAppRecord) -> bool {
    r.scale == 2 && ((r.method == "ssao" && r.samples == 20) || (r.method == "ssdo" && r.samples == 10))
}

/// The standalone resolve's target against today's 3×3 one.
const STANDALONE_TARGET: f64 = 0.55;

pub fn markdown(results: &InAppResults) -> String {
    let mut md = format!(
        "# The in-app resolve: its marginal cost\n\n`{}`\n\n{}, {}×{}, {} interleaved rounds, each timing the fastest of {} submissions. \
         ms are medians over the rounds; ratios are medians of the per-round ratios (interquartile range). \
         Today's path is the standalone resolve with the 3×3 upsampling, timed in the same rounds.\n\n",
        results.command, results.device, results.width, results.height, results.rounds, results.repeats
    );
    md.push_str(
        "| scene | configuration | today's GI | today's resolve | in-app chain | app pass with GI | app pass without GI | app pass flat | marginal ms | over the flat pass, ms | marginal / today's resolve (target ≤ 0.25) | GI in-app / today's (target ≤ 0.5 for SSAO 20, SSDO 10) | standalone resolve / today's (target ≤ 0.55) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in &results.records {
        let gi_target = if gi_target_applies(r) {
            format!(", {}", met(r.gi_over_standalone.median <= GI_TARGET))
        } else {
            String::new()
        };
        let standalone = if r.upsample == 3 {
            "1 (it is today's)".to_string()
        } else {
            format!(
                "{} ({:.1} ms), {}",
                r.standalone_over_baseline.text(),
                r.standalone_resolve_ms,
                met(r.standalone_over_baseline.median <= STANDALONE_TARGET)
            )
        };
        let over_flat = r.marginal_over_flat_ms.as_ref().map_or_else(|| "–".to_string(), Spread::text);
        md.push_str(&format!(
            "| {} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {} | {}, {} | {}{} | {} |\n",
            r.scene,
            r.config,
            r.baseline_gi_ms,
            r.baseline_resolve_ms,
            r.chain_ms,
            r.app_pass_ms,
            r.unoccluded_pass_ms,
            r.flat_pass_ms,
            r.marginal_ms.text(),
            over_flat,
            r.marginal_over_resolve.text(),
            met(r.marginal_over_resolve.median <= MARGINAL_TARGET),
            r.gi_over_standalone.text(),
            gi_target,
            standalone
        ));
    }
    md.push_str(
        "\nThe standalone path is `Outputs::LIGHTING` (its last pass the fused resolve); the in-app path is \
         `Outputs::AMBIENT` (GI up to the compute resolution) plus the app's own lighting pass \
         (tools/src/lighting/lighting.wgsl) with ssgi's module appended. Without GI it is the same pass \
         lighting with the module's unoccluded environment (`ssgi_unoccluded_ambient`: the same normal read, \
         the same sky, none of ssgi's textures); the marginal cost is the difference of the two, what GI adds \
         to the app's pass. The flat pass (flat_ambient.wgsl: a constant ambient and sky, no normal read) is \
         the cheapest pass without GI, and what GI adds over it is given beside.\n",
    );
    if !results.levers.is_empty() {
        md.push_str(
            "\n## The paper's levers on both paths\n\nEach lever's B / A (the costlier configuration over the \
             cheaper: what the lever saves), its GI timed on both paths in the same rounds: standalone, every \
             pass of `Outputs::LIGHTING`; in-app, the passes of `Outputs::AMBIENT` plus what ssgi's function adds \
             to the app's pass (the app pass less the same pass without GI). ms are medians over the rounds (A → B).\n\n\
             | scene | lever | A | B | standalone B / A | standalone ms | in-app B / A | in-app ms |\n\
             |---|---|---|---|---|---|---|---|\n",
        );
        for l in &results.levers {
            md.push_str(&format!(
                "| {} | {} | {} | {} | {} | {:.1} → {:.1} | {} | {:.1} → {:.1} |\n",
                l.scene,
                l.lever,
                l.a,
                l.b,
                l.standalone.text(),
                l.standalone_ms.0,
                l.standalone_ms.1,
                l.in_app.text(),
                l.in_app_ms.0,
                l.in_app_ms.1
            ));
        }
    }
    md
}

impl super::results::BenchResults for InAppResults {
    const KIND: &'static str = "an in-app resolve";
    fn command_mut(&mut self) -> &mut String {
        &mut self.command
    }
    fn markdown(&self) -> String {
        markdown(self)
    }
    fn summary(&self, _: usize) -> String {
        format!("{} configurations, {} levers", self.records.len(), self.levers.len())
    }
}
