//! `ssgi bench --bent-normals`: the bent normal ([`ssgi::Outputs::bent_normals`])
//! against the ray-traced truth's, and what it costs.
//!
//! Accuracy, per scene and configuration: the angle between the estimate's
//! direction and the truth's (the mean open direction of the same rays that
//! make the AO truth), where the truth is more than [`BENT_DEGREES`] from the
//! surface normal, set beside the plain normal's angle to the same truth; and
//! on open surfaces (the truth within [`BENT_DEGREES`] of the normal) the
//! estimate's angle alone. The truth's own noise (its replicates' spread) is
//! reported beside them.
//!
//! Cost: the GI with the occlusion output against the same with the bent
//! normals beside it, interleaved, the median of the per-round ratios.

use super::core::{converged, met, paper, sparse_scene_truth, Case};
use super::ratio::{self, Pair, Ratio};
use crate::frame::SceneFrame;
use crate::scenes::Scene;
use crate::snapshot::{bent_direction, bent_vector};
use crate::Error;
use glam::Vec3;
use ssgi::{Gpu, Method, Outputs, Samples, VariantCache};
use std::path::PathBuf;
use std::sync::Arc;

/// Where the truth's bent normal counts as bent: its angle to the normal, degrees.
pub const BENT_DEGREES: f32 = 5.0;
/// The targets: where bent, the estimate's mean angle at most this
/// fraction of the plain normal's, on at least [`SCENES_TARGET`] scenes; on
/// open surfaces at most [`OPEN_TARGET`] degrees; the GI with bent normals at
/// most [`COST_TARGET`] times the GI without.
pub const RATIO_TARGET: f32 = 0.5;
pub const SCENES_TARGET: usize = 3;
pub const OPEN_TARGET: f32 = 3.0;
pub const COST_TARGET: f64 = 1.25;

/// What `ssgi bench --bent-normals` runs.
#[derive(Clone, Debug)]
pub struct Options {
    pub scenes: Vec<String>,
    /// Frame size of the accuracy runs.
    pub width: u32,
    pub height: u32,
    /// Rays per pixel of the truth, at one pixel in `stride` × `stride`.
    pub gt_samples: u32,
    pub stride: u32,
    pub cache: PathBuf,
    /// The configurations judged.
    pub(super) cases: Vec<Case>,
    /// The cost: scene, frame size, interleaved rounds, submissions per
    /// pass (the fastest kept), and the configurations timed.
    pub cost_scene: String,
    pub cost_size: (u32, u32),
    pub rounds: usize,
    pub repeats: usize,
    pub(super) cost_cases: Vec<Case>,
}

impl Options {
    /// The four scenes at 512×384, a 2048-ray truth at one pixel in 2 × 2;
    /// SSAO at the paper's settings and at 20 samples, SSDO at the paper's
    /// (timed too), and four probes of where the error comes from: SSAO 20
    /// at full resolution (no upsampling); converged (50 samples, full
    /// resolution, unfiltered: the method's own error and its noise); the
    /// same at half resolution (the reduced scale and the upsampling, no
    /// filter); and the paper's SSAO with a 3 × 3 filter (the filter's
    /// reach). The cost on the dragon at 1024×768, 15 rounds.
    pub fn full(cache: PathBuf) -> Self {
        let ssao = paper(Method::Ssao);
        let ssao20 = Case { samples: Samples::Uniform(20), ..ssao };
        let timed = vec![ssao, ssao20, paper(Method::Ssdo)];
        let mut cases = timed.clone();
        let unfiltered = converged(Method::Ssao);
        cases.extend([
            Case { scale: 1, ..ssao20 },
            unfiltered,
            Case { scale: 2, ..unfiltered },
            Case { filter: 3, ..ssao },
        ]);
        Options {
            scenes: crate::scenes::NAMES.iter().map(|s| s.to_string()).collect(),
            width: 512,
            height: 384,
            gt_samples: 2048,
            stride: 2,
            cache,
            cost_cases: timed,
            cases,
            cost_scene: "dragon".into(),
            cost_size: (1024, 768),
            rounds: 15,
            repeats: 3,
        }
    }

    /// Cornell at 96×72, a 64-ray truth, the paper's SSAO, three rounds:
    /// the structure, not the figures.
    pub fn quick(cache: PathBuf) -> Self {
        Options {
            scenes: vec!["cornell".into()],
            width: 96,
            height: 72,
            gt_samples: 64,
            stride: 1,
            cases: vec![paper(Method::Ssao)],
            cost_cases: vec![paper(Method::Ssao)],
            cost_scene: "cornell".into(),
            cost_size: (96, 72),
            rounds: 3,
            repeats: 1,
            ..Options::full(cache)
        }
    }
}

/// One configuration's bent normals on one scene, angles in degrees.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct AccuracyRecord {
    pub scene: String,
    pub config: String,
    /// Pixels with a truth, and the fraction of them where it is bent.
    pub pixels: usize,
    pub bent_fraction: f32,
    /// Where bent: the mean angle of the estimate, and of the plain
    /// normal, to the truth; and their ratio.
    pub bent_estimate: f32,
    pub bent_normal: f32,
    pub ratio: f32,
    /// On open surfaces: the estimate's mean angle to the truth.
    pub open_estimate: f32,
    /// The truth's own RMS angular noise.
    pub truth_noise: f32,
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct BentResults {
    pub command: String,
    pub device: String,
    pub size: (u32, u32),
    pub gt_samples: u32,
    pub stride: u32,
    pub accuracy: Vec<AccuracyRecord>,
    /// GI (and its passes) with the bent normals over without, per configuration.
    pub cost: Vec<Ratio>,
    pub cost_size: (u32, u32),
}

fn angle(a: Vec3, b: Vec3) -> f32 {
    a.dot(b).clamp(-1.0, 1.0).acos().to_degrees()
}

pub fn run(gpu: &Gpu, options: &Options) -> Result<BentResults, Error> {
    let cache = Arc::new(VariantCache::new());
    let with_bent = Outputs { bent_normals: true, ..Outputs::OCCLUSION };
    let mut accuracy = Vec::new();
    for name in &options.scenes {
        let scene = Scene::load(name)?;
        let size = (options.width, options.height);
        let mut truth = None;
        for case in &options.cases {
            let frame = SceneFrame::sharing(gpu, scene.clone(), case.config(with_bent), size, &cache)?;
            frame.warm_up(gpu)?;
            frame.render(gpu)?;
            let truth = match &truth {
                Some(t) => t,
                None => truth.insert(sparse_scene_truth(
                    gpu,
                    &frame,
                    (options.gt_samples, options.stride),
                    0,
                    &options.cache,
                )?),
            };
            let texture = frame.pipeline.bent_normals().ok_or_else(|| Error::gpu("no bent-normal output"))?;
            let estimate = gpu.read_texture(texture)?;
            let (mut bent, mut open) = (Vec::new(), Vec::new());
            for (i, t) in truth.gt.bent.iter().enumerate() {
                let t = Vec3::from(*t);
                let Some(t) = t.try_normalize() else { continue };
                let n4 = &truth.normals[4 * i..4 * i + 3];
                let n = Vec3::new(n4[0], n4[1], n4[2]).normalize_or(Vec3::Y);
                let e = Vec3::from(bent_direction(bent_vector(&estimate, i), n.to_array()));
                let plain = angle(n, t);
                if plain > BENT_DEGREES {
                    bent.push((angle(e, t), plain));
                } else {
                    open.push(angle(e, t));
                }
            }
            let mean = |v: &mut dyn Iterator<Item = f32>, count: usize| v.sum::<f32>() / count.max(1) as f32;
            let pixels = bent.len() + open.len();
            let bent_estimate = mean(&mut bent.iter().map(|b| b.0), bent.len());
            let bent_normal = mean(&mut bent.iter().map(|b| b.1), bent.len());
            accuracy.push(AccuracyRecord {
                scene: scene.name.clone(),
                config: case.label(),
                pixels,
                bent_fraction: bent.len() as f32 / pixels.max(1) as f32,
                bent_estimate,
                bent_normal,
                ratio: bent_estimate / bent_normal,
                open_estimate: mean(&mut open.iter().copied(), open.len()),
                truth_noise: truth.gt.bent_noise,
            });
            eprintln!("bent normals: {} {} judged", scene.name, case.label());
        }
    }
    let scene = Scene::load(&options.cost_scene)?;
    let mut cost = Vec::new();
    for case in &options.cost_cases {
        let frame = |outputs| SceneFrame::sharing(gpu, scene.clone(), case.config(outputs), options.cost_size, &cache);
        let (a, b) = (frame(Outputs::OCCLUSION)?, frame(with_bent)?);
        let pair = Pair {
            name: "bent normals / occlusion alone".into(),
            a: (&a, case.label()),
            b: (&b, format!("{} + bent normals", case.label())),
        };
        let passes = ["GI", case.method.name(), "filter", "upsample"];
        cost.extend(ratio::measure_best_of(gpu, &scene.name, &pair, &passes, options.rounds, options.repeats)?);
        eprintln!("bent normals: cost of {} measured", case.label());
    }
    Ok(BentResults {
        command: String::new(),
        device: gpu.describe(),
        size: (options.width, options.height),
        gt_samples: options.gt_samples,
        stride: options.stride,
        accuracy,
        cost,
        cost_size: options.cost_size,
    })
}

pub fn markdown(r: &BentResults) -> String {
    let mut md = format!(
        "# Bent normals against the ray-traced truth\n\n`{}`\n\n{}; accuracy at {}×{}, the truth {} rays a pixel at one pixel in {} × {}. \
         Angles in degrees: the estimate's direction (the surface normal where it is 0) and the plain normal \
         against the truth's bent normal. *Bent*: pixels whose truth is more than {BENT_DEGREES}° from the normal; \
         *open*: the others.\n\n",
        r.command, r.device, r.size.0, r.size.1, r.gt_samples, r.stride, r.stride
    );
    md.push_str(&format!(
        "| scene | configuration | bent pixels | bent: estimate | bent: plain normal | ratio (target ≤ {RATIO_TARGET}) | open: estimate (target ≤ {OPEN_TARGET}°) | truth's own noise |\n\
         |---|---|---|---|---|---|---|---|\n"
    ));
    for a in &r.accuracy {
        md.push_str(&format!(
            "| {} | {} | {:.0} % of {} | {:.2} | {:.2} | {:.2}, {} | {:.2}, {} | {:.2} |\n",
            a.scene,
            a.config,
            100.0 * a.bent_fraction,
            a.pixels,
            a.bent_estimate,
            a.bent_normal,
            a.ratio,
            met(a.ratio <= RATIO_TARGET),
            a.open_estimate,
            met(a.open_estimate <= OPEN_TARGET),
            a.truth_noise
        ));
    }
    let configs: Vec<&str> = r.accuracy.iter().map(|a| a.config.as_str()).collect();
    let mut seen = Vec::new();
    for c in configs {
        if seen.contains(&c) {
            continue;
        }
        seen.push(c);
        let rows: Vec<_> = r.accuracy.iter().filter(|a| a.config == c).collect();
        let good = rows.iter().filter(|a| a.ratio <= RATIO_TARGET).count();
        let needed = SCENES_TARGET.min(rows.len());
        md.push_str(&format!(
            "\n{c}: the ratio is within {RATIO_TARGET} on {good} of {} scenes (target: {needed}), {}.",
            rows.len(),
            met(good >= needed)
        ));
    }
    md.push_str(&format!(
        "\n\n## Cost\n\n{} at {}×{}: the GI with `Outputs::OCCLUSION` (A) against the same with `bent_normals` (B), \
         interleaved; B / A is the median of the per-round ratios (interquartile range).\n\n\
         | configuration | pass | A ms | B ms | B / A (target ≤ {COST_TARGET} for the GI) |\n|---|---|---|---|---|\n",
        r.cost.first().map_or("", |c| c.scene.as_str()),
        r.cost_size.0,
        r.cost_size.1
    ));
    for c in &r.cost {
        let verdict = if c.pass == "GI" { format!(", {}", met(c.ratio <= COST_TARGET)) } else { String::new() };
        md.push_str(&format!("| {} | {} | {:.1} | {:.1} | {}{verdict} |\n", c.a, c.pass, c.a_ms, c.b_ms, c.spread()));
    }
    md
}

impl super::results::BenchResults for BentResults {
    const KIND: &'static str = "a bent-normal bench";
    fn command_mut(&mut self) -> &mut String {
        &mut self.command
    }
    fn markdown(&self) -> String {
        markdown(self)
    }
    fn summary(&self, _: usize) -> String {
        format!("{} judged, {} timed", self.accuracy.len(), self.cost.len())
    }
}
