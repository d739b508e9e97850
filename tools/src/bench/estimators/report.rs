//! The estimator sweep's report: results.md (the truth, the sweep, the
//! choice and the targets) and its charts (converged error per estimator,
//! and GI time against error with each estimator a series).

use super::*;
use crate::bench::charts::{legend, panel, plot, Figure};
use crate::bench::core::met;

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
        written.extend(plot(out, &format!("estimators-{scene}"), (1100, 480), &Bars { results: r, scene })?);
        written.extend(plot(out, &format!("pareto-estimators-{scene}"), (1100, 520), &Front { results: r, scene })?);
    }
    Ok(written)
}

/// The paper's setting, then each estimator at its best.
const COLORS: [plotters::style::RGBColor; 6] = [
    plotters::style::RGBColor(120, 120, 120),
    plotters::style::RGBColor(31, 119, 180),
    plotters::style::RGBColor(214, 39, 40),
    plotters::style::RGBColor(44, 160, 44),
    plotters::style::RGBColor(148, 103, 189),
    plotters::style::RGBColor(255, 127, 14),
];

struct Bars<'a> {
    results: &'a EstimatorResults,
    scene: &'a str,
}

impl Figure for Bars<'_> {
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

impl Figure for Front<'_> {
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
        for (area, method) in panels.iter().zip(["ssao", "ssdo"]) {
            let records: Vec<&TimedRecord> =
                r.timed.iter().filter(|x| x.scene == self.scene && x.method == method).collect();
            let xmax = records.iter().map(|x| x.ms).fold(1.0f64, f64::max) * 1.1;
            let ymax = records.iter().map(|x| x.rmse).fold(0.01f32, f32::max) * 1.1;
            let caption = format!("{}: {} GI time against RMSE", self.scene, method.to_uppercase());
            let axes = ["GI ms", "RMSE to the ray-traced truth"];
            let mut chart = panel(area, (&caption, 18), 0.0..xmax, 0.0..ymax, axes)?;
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
            legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
        }
        root.present().map_err(|e| e.to_string())
    }
}
