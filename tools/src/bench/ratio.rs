//! Ratios that are not noise. On a shared machine one timing of an unchanged
//! pass swings by ±40 %, so two configurations are never compared from two
//! separate measurements: A and B run interleaved in one loop (A, B, then
//! B, A, so that a drift in the machine's speed lands on both), and the
//! ratio is the median of the per-round ratios, with their spread beside it.

use crate::frame::SceneFrame;
use crate::timing::{median, quantile, time_submission};
use crate::Error;
use ssgi::Gpu;

/// One interleaved comparison: how many times longer B takes than A.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Ratio {
    pub scene: String,
    /// What is compared, e.g. "half / full".
    pub name: String,
    /// The configurations, as labels.
    pub a: String,
    pub b: String,
    /// The pass compared, or "GI" for every GI pass together.
    pub pass: String,
    /// Median ms of A and of B over the rounds.
    pub a_ms: f64,
    pub b_ms: f64,
    /// Median over the rounds of B ms / A ms (above 1: A is faster).
    pub ratio: f64,
    /// Quartiles and extremes of the per-round ratios.
    pub q1: f64,
    pub q3: f64,
    pub min: f64,
    pub max: f64,
    pub rounds: usize,
}

/// Ms per pass of one frame of `frame`'s GI, each pass one submission
/// (wall clock, as `timing::time_passes` times a CPU adapter), the fastest
/// of `repeats` submissions: an interruption only ever adds time.
pub(super) fn frame_ms(gpu: &Gpu, frame: &SceneFrame, repeats: usize) -> Result<Vec<f64>, Error> {
    let inputs = frame.inputs();
    frame.pipeline.prepare(&inputs)?;
    (0..frame.pipeline.pass_names().len())
        .map(|i| {
            let mut best = f64::INFINITY;
            for _ in 0..repeats.max(1) {
                best = best.min(time_submission(gpu, |e| frame.pipeline.encode_pass(e, &inputs, i))?);
            }
            Ok(best)
        })
        .collect()
}

/// The ms of the passes of a frame that `pass` selects ("GI": all of them;
/// otherwise those whose name starts with it, so "ssdo" covers an adaptive
/// frame's per-count passes).
fn selected(frame: &SceneFrame, times: &[f64], pass: &str) -> f64 {
    frame
        .pipeline
        .pass_names()
        .iter()
        .zip(times)
        .filter(|(name, _)| pass == "GI" || name.starts_with(pass))
        .map(|(_, t)| t)
        .sum()
}

/// What one comparison measures: the two frames (the same frame twice for
/// an A / A control) and their labels.
pub struct Pair<'a> {
    pub name: String,
    pub a: (&'a SceneFrame, String),
    pub b: (&'a SceneFrame, String),
}

/// Runs `rounds` interleaved rounds of the pair (after a warm-up frame of
/// each: lavapipe compiles at the first dispatch) and returns one ratio per
/// entry of `passes`, all from the same rounds. A pass that B or A does not
/// run is left out.
pub fn measure(gpu: &Gpu, scene: &str, pair: &Pair, passes: &[&str], rounds: usize) -> Result<Vec<Ratio>, Error> {
    measure_best_of(gpu, scene, pair, passes, rounds, 1)
}

/// [`measure`] with each pass of a round timed `repeats` times, its fastest
/// kept: for passes of a few ms, where one interruption of lavapipe's
/// threads can double a single timing.
pub fn measure_best_of(
    gpu: &Gpu,
    scene: &str,
    pair: &Pair,
    passes: &[&str],
    rounds: usize,
    repeats: usize,
) -> Result<Vec<Ratio>, Error> {
    let (a, b) = (pair.a.0, pair.b.0);
    for f in [a, b] {
        f.warm_up(gpu)?;
        f.render(gpu)?;
    }
    let mut rounds_ms = Vec::with_capacity(rounds);
    for round in 0..rounds {
        let (ta, tb) = if round % 2 == 0 {
            let ta = frame_ms(gpu, a, repeats)?;
            (ta, frame_ms(gpu, b, repeats)?)
        } else {
            let tb = frame_ms(gpu, b, repeats)?;
            (frame_ms(gpu, a, repeats)?, tb)
        };
        rounds_ms.push((ta, tb));
    }
    let mut out = Vec::new();
    for &pass in passes {
        let (a_ms, b_ms): (Vec<f64>, Vec<f64>) =
            rounds_ms.iter().map(|(ta, tb)| (selected(a, ta, pass), selected(b, tb, pass))).unzip();
        if a_ms.iter().chain(&b_ms).any(|&t| t <= 0.0) {
            continue;
        }
        let labels = [pair.name.as_str(), pair.a.1.as_str(), pair.b.1.as_str(), pass];
        out.push(Ratio::of_rounds(scene, labels, &a_ms, &b_ms));
    }
    Ok(out)
}

impl Ratio {
    /// The ratio of interleaved rounds' times `a_ms[i]`, `b_ms[i]` (ms),
    /// labelled [name, a, b, pass].
    pub fn of_rounds(scene: &str, [name, a, b, pass]: [&str; 4], a_ms: &[f64], b_ms: &[f64]) -> Ratio {
        let mut ratios: Vec<f64> = a_ms.iter().zip(b_ms).map(|(ta, tb)| tb / ta).collect();
        ratios.sort_by(|x, y| x.total_cmp(y));
        Ratio {
            scene: scene.to_string(),
            name: name.to_string(),
            a: a.to_string(),
            b: b.to_string(),
            pass: pass.to_string(),
            a_ms: median(a_ms),
            b_ms: median(b_ms),
            ratio: quantile(&ratios, 0.5),
            q1: quantile(&ratios, 0.25),
            q3: quantile(&ratios, 0.75),
            min: ratios.first().copied().unwrap_or(f64::NAN),
            max: ratios.last().copied().unwrap_or(f64::NAN),
            rounds: ratios.len(),
        }
    }

    /// "1.52 (1.41–1.60)": the median and the interquartile range.
    pub fn spread(&self) -> String {
        format!("{:.2} ({:.2}–{:.2})", self.ratio, self.q1, self.q3)
    }
}
