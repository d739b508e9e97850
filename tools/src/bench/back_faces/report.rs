//! The back-face bench's report: results.md (the truths, every setting's
//! error, the costs, the choice and every setting's standing against the
//! targets) and its pictures (where the layer changes march's error, and
//! time against error per scene).

use super::*;
use crate::bench::charts;
use crate::bench::core::met;
use std::path::Path;

/// One setting's standing against the targets for one method, on
/// the choice's scenes: per scene its converged gain over march's default
/// (1 − RMSE / march's), its converged mean signed error, and at the
/// paper's settings whether its error is lower than march's and its
/// occlusion pass's time over march's.
pub(super) struct Standing {
    gains: Vec<(String, f32)>,
    biases: Vec<(String, f32)>,
    paper: Vec<(String, bool, f64)>,
}

impl Standing {
    pub(super) fn of(r: &BackFaceResults, setting: (Setting, bool), method: &str) -> Standing {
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
    pub(super) fn gained(&self) -> usize {
        self.gains.iter().filter(|g| g.1 >= GAIN_TARGET).count()
    }

    pub(super) fn within_bias(&self) -> usize {
        self.biases.iter().filter(|b| b.1.abs() <= BIAS_TARGET).count()
    }

    /// Scenes where the paper's settings' error is lower at ≤ [`TIME_TARGET`]× march's occlusion time.
    pub(super) fn lower_in_time(&self) -> usize {
        self.paper.iter().filter(|p| p.1 && p.2 <= TIME_TARGET).count()
    }

    /// The three targets, met or not.
    pub(super) fn met(&self) -> [bool; 3] {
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
    let setting =
        Setting::new(c.estimator, c.thickness).with_march_steps(c.march_steps).with_bitmask_steps(c.bitmask_steps);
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
        const COLORS: [RGBColor; 7] = [
            RGBColor(31, 119, 180),
            RGBColor(44, 160, 44),
            RGBColor(214, 39, 40),
            RGBColor(148, 103, 189),
            RGBColor(255, 127, 14),
            RGBColor(140, 86, 75),
            RGBColor(227, 119, 194),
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

impl crate::bench::results::BenchResults for BackFaceResults {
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
