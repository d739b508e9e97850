//! The temporal bench's report: results.md (every target, met or missed, with
//! its figures) and the charts of error and flicker against frame.

use super::{warm_up, TemporalRecord, TemporalResults};
use crate::bench::charts::{legend, panel, plot, Figure};
use crate::bench::core::met;
use crate::Error;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// A configuration as the records name it: temporal with a view angle
/// (degrees, `None`: no limit), or uniform (`temporal` false).
#[derive(Clone, Copy, PartialEq)]
struct Series {
    temporal: bool,
    view_angle: Option<f32>,
    samples: u32,
}

const UNIFORM_10: Series = Series { temporal: false, view_angle: None, samples: 10 };
const UNIFORM_20: Series = Series { temporal: false, view_angle: None, samples: 20 };
const UNIFORM_50: Series = Series { temporal: false, view_angle: None, samples: 50 };

impl Series {
    fn of(r: &TemporalRecord) -> Self {
        Series { temporal: r.temporal, view_angle: r.view_angle, samples: r.samples }
    }

    fn label(&self) -> String {
        match (self.temporal, self.view_angle) {
            (true, Some(a)) => format!("temporal {}, view angle {a}°", self.samples),
            (true, None) => format!("temporal {}, no view angle", self.samples),
            (false, _) => format!("uniform {}", self.samples),
        }
    }
}

/// The temporal configurations in the results, in the order they were run.
fn temporal_series(r: &TemporalResults) -> Vec<Series> {
    let mut out: Vec<Series> = Vec::new();
    for s in r.records.iter().filter(|x| x.temporal).map(Series::of) {
        if !out.contains(&s) {
            out.push(s);
        }
    }
    out
}

/// The records of one configuration on one path, in frame order.
fn find<'a>(
    r: &'a TemporalResults,
    scene: &str,
    method: &str,
    path: (&str, f32),
    s: Series,
) -> Vec<&'a TemporalRecord> {
    r.records
        .iter()
        .filter(|x| {
            x.scene == scene
                && x.method == method
                && x.camera_path == path.0
                && x.orbit_degrees == path.1
                && Series::of(x) == s
        })
        .collect()
}

/// The mean of the values that are numbers; NaN where there are none (no
/// truth traced, no pixel disoccluded), so that a table says so.
fn mean(values: impl Iterator<Item = f32>) -> f32 {
    let v: Vec<f32> = values.filter(|x| !x.is_nan()).collect();
    if v.is_empty() {
        return f32::NAN;
    }
    v.iter().sum::<f32>() / v.len() as f32
}

fn scenes(r: &TemporalResults) -> BTreeSet<&str> {
    r.records.iter().map(|x| x.scene.as_str()).collect()
}

/// Means over the frames after warm-up of one configuration on one orbit.
struct Judged {
    error: f32,
    truth: f32,
    truth_noise: f32,
    flicker: f32,
    disoccluded: f32,
    share: f64,
}

fn judged(r: &TemporalResults, scene: &str, method: &str, path: (&str, f32), s: Series) -> Option<Judged> {
    let after: Vec<_> = find(r, scene, method, path, s).into_iter().filter(|x| x.frame >= warm_up(r)).collect();
    (!after.is_empty()).then(|| Judged {
        error: mean(after.iter().map(|x| x.rmse_vs_converged)),
        truth: mean(after.iter().map(|x| x.rmse_vs_truth)),
        truth_noise: mean(after.iter().map(|x| x.truth_noise)),
        flicker: mean(after.iter().map(|x| x.flicker)),
        disoccluded: mean(after.iter().map(|x| x.rmse_disoccluded)),
        share: after.iter().map(|x| x.disoccluded_fraction).sum::<f64>() / after.len() as f64,
    })
}

/// results.md: every target, met or missed, with its figures.
pub fn markdown(r: &TemporalResults) -> String {
    let warm = warm_up(r);
    let temporal = temporal_series(r);
    let Some(&chosen) = temporal.first() else {
        return "# Temporal accumulation\n\nNo temporal records.\n".into();
    };
    let mut md = format!(
        "# Temporal accumulation on {}\n\n`{}`, {}×{}; 10 samples a frame (subset f mod 5 of the 50-sample set) against uniform 10, 20, 50, at the paper's settings (1/2 resolution, 7×7 filter, 3×3 upsampling); history up to {} frames, capped by the view angle where one is given{}; orbits about the scene's centre. Errors are RMSE to the converged screen-space result of each frame's camera (250 samples: the five 50-sample phases of a still camera averaged, full resolution, unfiltered). Flicker is the RMS change of the error between consecutive frames at the same points (reprojected on the CPU by the cameras or the scene's motion vectors, view distance within 2 %): the output's change less the converged result's. Disoccluded pixels show a point the previous frame did not (off screen, or a view distance more than 10 % off). The truth is ray traced for each judged frame after warm-up ({} rays a pixel, one pixel in {}×{}; its own noise, from its replicates, beside). Means over frames {}+; the targets are judged on **{}**.\n\n",
        r.device,
        r.command,
        r.width,
        r.height,
        r.max_history,
        if r.gradient > 0.0 { format!(" and by the temporal gradient at gain {}", r.gradient) } else { String::new() },
        r.truth.0,
        r.truth.1,
        r.truth.1,
        warm,
        chosen.label()
    );
    let moving: BTreeSet<&str> = r.records.iter().filter(|x| x.moving).map(|x| x.scene.as_str()).collect();
    md.push_str("## Still camera\n\n| scene | method | temporal at frame 5 | uniform 50 | ratio | target: equal (within 1 %) |\n|---|---|---|---|---|---|\n");
    for scene in scenes(r).into_iter().filter(|s| !moving.contains(s)) {
        for method in ["ssao", "ssdo"] {
            let (t, u) =
                (find(r, scene, method, ("static", 0.0), chosen), find(r, scene, method, ("static", 0.0), UNIFORM_50));
            if let (Some(t5), Some(u5)) = (t.get(4), u.get(4)) {
                let ratio = t5.rmse_vs_converged / u5.rmse_vs_converged;
                md.push_str(&format!(
                    "| {scene} | {method} | {:.5} | {:.5} | {ratio:.3} | {} |\n",
                    t5.rmse_vs_converged,
                    u5.rmse_vs_converged,
                    met((ratio - 1.0).abs() <= 0.01)
                ));
            }
        }
    }
    let mut orbits = r.orbits.clone();
    if orbits.is_empty() {
        for x in r.records.iter().filter(|x| x.camera_path == "orbit") {
            if !orbits.contains(&x.orbit_degrees) {
                orbits.push(x.orbit_degrees);
            }
        }
    }
    if !moving.is_empty() {
        md.push_str(&path_section(r, "Still camera, moving object", ("static", 0.0), &moving));
    }
    for &degrees in &orbits {
        md.push_str(&path_section(r, &format!("Orbit at {degrees}° a frame"), ("orbit", degrees), &scenes(r)));
    }
    md.push_str(&cost_table(r));
    md
}

/// The targets on one path over `scenes`, then every configuration's error
/// to the truth and flicker.
fn path_section(r: &TemporalResults, title: &str, path: (&str, f32), scenes: &BTreeSet<&str>) -> String {
    let temporal = temporal_series(r);
    let chosen = temporal[0];
    let mut md = format!("\n## {title}\n\n| scene | method |");
    for s in &temporal {
        md.push_str(&format!(" {} |", s.label()));
    }
    md.push_str(" uniform 10 | uniform 20 | target (≤ u10) | vs truth: temporal | uniform 10 | truth's noise | target ≤ u10 | flicker: temporal | uniform 10 | target ≤ ½ u10 | disoccluded: temporal | uniform 10, same pixels | share | target ≤ u10 |\n|---|---|");
    md.push_str(&"---|".repeat(temporal.len() + 14));
    md.push('\n');
    let (mut under10, mut under20, mut pairs) = (0, 0, 0);
    let mut others = String::new();
    let all: Vec<Series> = temporal.iter().copied().chain([UNIFORM_10, UNIFORM_20, UNIFORM_50]).collect();
    for scene in scenes {
        for method in ["ssao", "ssdo"] {
            let (Some(t), Some(u10), Some(u20)) = (
                judged(r, scene, method, path, chosen),
                judged(r, scene, method, path, UNIFORM_10),
                judged(r, scene, method, path, UNIFORM_20),
            ) else {
                continue;
            };
            pairs += 1;
            under10 += usize::from(t.error <= u10.error);
            under20 += usize::from(t.error <= u20.error);
            md.push_str(&format!("| {scene} | {method} |"));
            for s in &temporal {
                let e = judged(r, scene, method, path, *s).map_or(f32::NAN, |j| j.error);
                md.push_str(&format!(" {e:.5} |"));
            }
            md.push_str(&format!(
                " {:.5} | {:.5} | {} | {:.5} | {:.5} | {:.4} | {} | {:.5} | {:.5} | {} | {:.5} | {:.5} | {:.2} % | {} |\n",
                u10.error,
                u20.error,
                met(t.error <= u10.error),
                t.truth,
                u10.truth,
                t.truth_noise,
                if t.truth.is_nan() { "not traced" } else { met(t.truth <= u10.truth) },
                t.flicker,
                u10.flicker,
                met(t.flicker <= 0.5 * u10.flicker),
                t.disoccluded,
                u10.disoccluded,
                t.share * 100.0,
                if t.disoccluded.is_nan() { "none disoccluded" } else { met(t.disoccluded <= u10.disoccluded) },
            ));
            others.push_str(&format!("| {scene} | {method} |"));
            for s in &all {
                let j = judged(r, scene, method, path, *s);
                others.push_str(&format!(" {:.5} |", j.as_ref().map_or(f32::NAN, |j| j.truth)));
            }
            for s in &all {
                let j = judged(r, scene, method, path, *s);
                others.push_str(&format!(" {:.5} |", j.as_ref().map_or(f32::NAN, |j| j.flicker)));
            }
            others.push('\n');
        }
    }
    md.push_str(&format!(
        "\nSampling error at or below uniform 10 on {under10} of {pairs} pairs, at or below uniform 20 on {under20} of {pairs}.\n\nEvery configuration, error to the truth, then flicker:\n\n| scene | method |"
    ));
    for what in ["truth", "flicker"] {
        for s in &all {
            md.push_str(&format!(" {what}: {} |", s.label()));
        }
    }
    md.push_str("\n|---|---|");
    md.push_str(&"---|".repeat(2 * all.len()));
    md.push('\n');
    md.push_str(&others);
    md
}

fn cost_table(r: &TemporalResults) -> String {
    let mut md = String::from("\n## Cost (still camera, interleaved rounds)\n\n| scene | method | temporal path ms | GI ms (temporal 10) | temporal path share | target ≤ 15 % | GI temporal 10 / uniform 10 (median, IQR) | occlusion pass temporal / uniform | GI ms uniform 10, 20, 50 |\n|---|---|---|---|---|---|---|---|---|\n");
    for scene in scenes(r) {
        for method in ["ssao", "ssdo"] {
            let ratio = |name: &str, pass: &str| {
                r.ratios.iter().find(|x| x.scene == scene && x.name == format!("{method} {name}") && x.pass == pass)
            };
            let pair = "temporal 10 / uniform 10";
            let (Some(gi), Some(occ), Some(own), Some(tp)) = (
                ratio(pair, "GI"),
                ratio(pair, method),
                ratio("temporal 10 A/A", "GI"),
                ratio("temporal 10 A/A", "temporal"),
            ) else {
                continue;
            };
            let ms = |s| find(r, scene, method, ("static", 0.0), s).first().map_or(f64::NAN, |x| x.ms);
            // The temporal path: the temporal pass and, where it ran, the gradient.
            let path_ms = tp.b_ms + ratio("temporal 10 A/A", "gradient").map_or(0.0, |g| g.b_ms);
            let share = path_ms / own.b_ms;
            md.push_str(&format!(
                "| {scene} | {method} | {:.2} | {:.2} | {:.1} % | {} | {} | {} | {:.1}, {:.1}, {:.1} |\n",
                path_ms,
                own.b_ms,
                share * 100.0,
                met(share <= 0.15),
                gi.spread(),
                occ.spread(),
                ms(UNIFORM_10),
                ms(UNIFORM_20),
                ms(UNIFORM_50)
            ));
        }
    }
    md.push_str(&format!(
        "\nThe temporal path's share is its median ms (the temporal pass's, plus the temporal gradient's where it runs) over the GI's median ms, both of the temporal frame, from the same {} rounds (the frame timed against itself); ratios are the median of the per-round ratios with their interquartile range.\n",
        r.ratios.first().map_or(0, |x| x.rounds)
    ));
    md
}

/// Per scene: error against frame on the still camera, and error and
/// flicker against frame on each orbit (SSAO and SSDO side by side), as PNG
/// and SVG.
pub fn charts(r: &TemporalResults, out: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut written = Vec::new();
    let mut paths = vec![("static", 0.0f32)];
    for x in r.records.iter().filter(|x| x.camera_path == "orbit") {
        if !paths.contains(&("orbit", x.orbit_degrees)) {
            paths.push(("orbit", x.orbit_degrees));
        }
    }
    for scene in scenes(r) {
        for &path in &paths {
            let file = match path {
                ("static", _) => format!("still-{scene}"),
                (_, degrees) => format!("orbit-{scene}-{degrees}"),
            };
            let moving = r.records.iter().any(|x| x.scene == scene && x.moving);
            let rows = if path.0 == "static" && !moving { 1 } else { 2 };
            let figure = FrameChart { results: r, scene, path, flicker: rows == 2 };
            written.extend(plot(out, &file, (1200, 420 * rows), &figure)?);
        }
    }
    Ok(written)
}

/// A line of a chart: its label, colour and (frame, value) points.
type Line = (String, plotters::style::RGBColor, Vec<(f64, f32)>);

struct FrameChart<'a> {
    results: &'a TemporalResults,
    scene: &'a str,
    path: (&'a str, f32),
    /// A second row of flicker charts.
    flicker: bool,
}

impl Figure for FrameChart<'_> {
    fn draw<DB: plotters::prelude::DrawingBackend>(
        &self,
        root: plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        use plotters::prelude::*;
        let (r, scene, path) = (self.results, self.scene, self.path);
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let orbit = path.0 == "orbit";
        let panels = root.split_evenly((if self.flicker { 2 } else { 1 }, 2));
        let colours = [RGBColor(0, 0, 0), RGBColor(120, 120, 120), RGBColor(44, 160, 44), RGBColor(148, 103, 189)];
        let mut lines: Vec<(Series, RGBColor)> = temporal_series(r).into_iter().zip(colours).collect();
        lines.extend([
            (UNIFORM_10, RGBColor(214, 39, 40)),
            (UNIFORM_20, RGBColor(255, 127, 14)),
            (UNIFORM_50, RGBColor(31, 119, 180)),
        ]);
        for (k, area) in panels.iter().enumerate() {
            let method = ["ssao", "ssdo"][k % 2];
            let flicker = k >= 2;
            let series: Vec<Line> = lines
                .iter()
                .map(|&(s, colour)| {
                    let points = find(r, scene, method, path, s)
                        .iter()
                        .map(|x| (f64::from(x.frame), if flicker { x.flicker } else { x.rmse_vs_converged }))
                        .filter(|p| p.1.is_finite())
                        .collect();
                    (s.label(), colour, points)
                })
                .collect();
            let frames = series.iter().flat_map(|s| s.2.iter().map(|p| p.0)).fold(1.0f64, f64::max);
            let ymax = series.iter().flat_map(|s| s.2.iter().map(|p| p.1)).fold(0.0f32, f32::max) * 1.1;
            let camera = match (orbit, self.flicker) {
                (true, _) => format!("orbit {}°/frame", path.1),
                (false, true) => "still camera, moving object".into(),
                (false, false) => "still camera".into(),
            };
            let what = if flicker { "flicker" } else { "RMSE vs converged" };
            let caption = format!("{scene}, {camera}: {} {what}", method.to_uppercase());
            let mut chart = panel(area, (&caption, 18), 0.0..frames, 0.0..ymax.max(1e-3), ["frame", what])?;
            for (label, colour, points) in series {
                chart
                    .draw_series(LineSeries::new(points, colour.stroke_width(2)))
                    .map_err(|e| e.to_string())?
                    .label(label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], colour.stroke_width(2)));
            }
            legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
        root.present().map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::mean;

    /// A run without a truth (`--gt-samples 0`) records NaN for it: its mean
    /// is NaN, so the table says "not traced" rather than judging a zero.
    #[test]
    fn the_mean_of_no_numbers_is_not_a_number() {
        assert!(mean([f32::NAN, f32::NAN].into_iter()).is_nan());
        assert!(mean(std::iter::empty()).is_nan());
        assert_eq!(mean([1.0, f32::NAN, 3.0].into_iter()), 2.0);
    }
}
