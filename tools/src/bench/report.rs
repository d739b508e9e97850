//! The sweep's report: Table 1 beside the paper's, the targets, the ratios,
//! the fetch limit, specialised against generic, and every record.

use super::core::{converged, find, met, outputs_label, paper, paper_adaptive, Case, TIMED};
use super::ratio::Ratio;
use super::results::{Record, Results, SampleCount};
use crate::timing::median;
use ssgi::{Method, Samples};

pub(super) fn label(r: &Record) -> String {
    let samples = match &r.budget {
        Some(b) => format!("adaptive {}", b),
        None => r.samples.to_string(),
    };
    format!("{} {} 1/{} f{} u{}", r.method, samples, r.scale, r.filter, r.upsample)
}

/// The paper's Table 1 (Radeon HD 4850, frame FPS), for comparison.
const PAPER_TABLE: [(&str, u32, u32, u32, u32); 4] = [
    ("dragon", 201_037, 146, 104, 85),
    ("buddha", 290_939, 126, 95, 74),
    ("cornell", 30, 199, 142, 104),
    ("boxes", 2_294, 191, 130, 95),
];

/// The Markdown report: Table 1, the targets, and every record per scene.
pub fn markdown(results: &Results) -> String {
    let command = if results.command.is_empty() { "(not recorded)" } else { results.command.as_str() };
    let mut md = String::new();
    let fps = |ms: f64| if ms > 0.0 { 1000.0 / ms } else { 0.0 };
    md.push_str(&format!(
        "# ssgi bench\n\n`{command}`\n\nDevice: {}. {}×{}, median of {} frames per pass after warm-up.\n\n",
        results.device, results.width, results.height, results.frames
    ));
    if results.records.is_empty() {
        // A run of ratios alone (`--triangles`).
        md.push_str(&ratio_table(results));
        return md;
    }
    md.push_str("## Ground truth\n\n| scene | rays/px | own noise (RMSE), AO | own noise, SSDO |\n|---|---|---|---|\n");
    for t in &results.ground_truth {
        md.push_str(&format!("| {} | {} | {:.4} | {:.4} |\n", t.scene, t.samples, t.ao_noise, t.ambient_noise));
    }
    md.push_str("\n## Table 1\n\nFrame FPS = 1000 / (G-buffer + GI ms); GI FPS = 1000 / GI ms. 10 samples, 7×7 filter, 3×3 upsampling from half resolution; SSDOv: 20 to 50 samples per tile, budget 30. Paper: ATI Radeon HD 4850, frame FPS.\n\n");
    md.push_str("| scene | faces (paper) | SSAO paper | SSAO frame / GI FPS | SSAO RMSE | SSDO paper | SSDO frame / GI FPS | SSDO RMSE | SSDOv paper | SSDOv frame / GI FPS | SSDOv RMSE |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (scene, faces, pa, pd, pv) in PAPER_TABLE {
        let cell = |r: Option<&Record>| match r {
            Some(r) => {
                (format!("{:.1} / {:.1}", fps(r.gbuffer_ms + r.ms), fps(r.ms)), format!("{:.4}", r.rmse), r.faces)
            }
            None => ("–".into(), "–".into(), 0),
        };
        let (a, ae, f) = cell(find(results, scene, paper(Method::Ssao)));
        let (d, de, _) = cell(find(results, scene, paper(Method::Ssdo)));
        let (v, ve, _) = cell(find(results, scene, paper_adaptive()));
        if f == 0 {
            continue;
        }
        md.push_str(&format!(
            "| {scene} | {f} ({faces}) | {pa} | {a} | {ae} | {pd} | {d} | {de} | {pv} | {v} | {ve} |\n"
        ));
    }

    md.push_str(&targets(results));
    md.push_str(&ratio_table(results));
    if results.records.iter().any(|r| r.filter_mode == "2d" && r.filter > 1) {
        md.push_str("## Separable against 2D filter\n\nFilter ms: the filter passes' medians (2D: one pass; separable: x + y). RMSE against the ground truth; the last column is the RMSE between the two filters' outputs.\n\n| scene | method | kernel | 2D filter ms | separable ms | 2D RMSE | separable RMSE | separable vs 2D |\n|---|---|---|---|---|---|---|---|\n");
        let filter_ms =
            |r: &Record| r.passes.iter().filter(|(n, _)| n.starts_with("filter")).map(|(_, t)| t).sum::<f64>();
        for sep in results.records.iter().filter(|r| r.filter_mode == "separable") {
            let Some(twin) = results.records.iter().find(|r| {
                r.filter_mode == "2d"
                    && r.scene == sep.scene
                    && r.method == sep.method
                    && r.filter == sep.filter
                    && r.scale == sep.scale
                    && r.samples == sep.samples
            }) else {
                continue;
            };
            md.push_str(&format!(
                "| {} | {} | {} | {:.2} | {:.2} | {:.4} | {:.4} | {:.4} |\n",
                sep.scene,
                sep.method,
                sep.filter,
                filter_ms(twin),
                filter_ms(sep),
                twin.rmse,
                sep.rmse,
                sep.rmse_vs_2d.unwrap_or(f32::NAN)
            ));
        }
        md.push('\n');
    }
    md.push_str(&shader_comparison(results));
    md.push_str(&fetch_limit(results));

    md.push_str("## All configurations\n\n\"RMSE vs converged\" is the sampling error: the RMSE to the converged screen-space result of the same frame, 250 samples a pixel (the five 50-sample phases of a still camera averaged), full resolution, unfiltered.\n\n| scene | method | samples | mean spp | scale | filter | upsample | shader | GI ms | RMSE | bias | p99 | SSIM | FLIP (final image) | RMSE vs converged | GPU MB |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in &results.records {
        let samples = match r.budget {
            Some(b) => format!("adaptive {:?} budget {b}", r.counts.clone().unwrap_or_default()),
            None => r.samples.to_string(),
        };
        md.push_str(&format!(
            "| {} | {} | {} | {:.1} | 1/{} | {} | {} | {} | {:.2} | {:.4} | {:+.4} | {:.4} | {:.3} | {} | {:.4} | {:.2} |\n",
            r.scene,
            r.method,
            samples,
            r.mean_samples,
            r.scale,
            r.filter,
            r.upsample,
            r.shader,
            r.ms,
            r.rmse,
            r.bias,
            r.p99,
            r.ssim,
            r.flip.map_or("–".into(), |f| format!("{f:.4}")),
            r.rmse_vs_converged,
            r.gpu_bytes as f64 / 1e6
        ));
    }
    md
}

/// The interleaved ratio `name` of `scene` over `pass`.
fn ratio_of<'a>(results: &'a Results, scene: &str, name: &str, pass: &str) -> Option<&'a Ratio> {
    results.ratios.iter().find(|r| r.scene == scene && r.name == name && r.pass == pass)
}

/// The targets of the sweep, per scene, each stated met or missed. Every
/// ratio is an interleaved one: the median of the per-round ratios, with the
/// interquartile range in brackets.
fn targets(results: &Results) -> String {
    let mut md = String::from("\n## Targets\n\nTimes are the GI computing the lit composite alone (`--outputs final`: the fused resolve). Ratios: median of interleaved rounds (interquartile range).\n\n");
    for scene in results.records.iter().map(|r| r.scene.clone()).collect::<std::collections::BTreeSet<_>>() {
        let s = scene.as_str();
        md.push_str(&format!("### {s}\n\n"));
        if let Some(r) = ratio_of(results, s, "SSDO / SSAO", "GI") {
            md.push_str(&format!(
                "- SSDO / SSAO time at the paper's settings: {} (target ≤ 1.25, the paper 1.40: {})\n",
                r.spread(),
                met(r.ratio <= 1.25)
            ));
        }
        for (case, limit) in
            [(paper(Method::Ssdo), 40.0), (Case { samples: Samples::Uniform(20), ..paper(Method::Ssao) }, 29.0)]
        {
            if let Some(r) = find(results, s, case) {
                md.push_str(&format!(
                    "- {}: GI {:.1} ms (target ≤ {limit} ms on the dragon: {})\n",
                    case.label(),
                    r.ms,
                    if s == "dragon" { met(r.ms <= limit) } else { "not a target here" }
                ));
            }
        }
        if let Some(r) = find(results, s, paper(Method::Ssdo)) {
            let (resolve, occlusion) = (pass_ms(r, "resolve"), pass_ms(r, "ssdo"));
            md.push_str(&format!(
                "- SSDO 10 samples: the fused resolve {resolve:.1} ms against the occlusion pass {occlusion:.1} ms, {:.2}× (target ≤ 1: {}); GPU memory {:.1} MB (target ≤ 16: {})\n",
                resolve / occlusion,
                met(resolve <= occlusion),
                r.gpu_bytes as f64 / 1e6,
                met(r.gpu_bytes as f64 <= 16e6)
            ));
        }
        for method in [Method::Ssao, Method::Ssdo] {
            let m = method.name();
            if let Some(r) = ratio_of(results, s, &format!("{m}: A / A (control)"), "GI") {
                md.push_str(&format!(
                    "- {m}: the same pipeline against itself (control): {}, extremes {:.2}–{:.2}\n",
                    r.spread(),
                    r.min,
                    r.max
                ));
            }
            if let (Some(r), Some(full), Some(half)) = (
                ratio_of(results, s, &format!("{m}: full / half resolution"), "GI"),
                find(results, s, Case { scale: 1, ..paper(method) }),
                find(results, s, paper(method)),
            ) {
                let rmse = half.rmse / full.rmse.max(1e-9);
                md.push_str(&format!(
                    "- {m}: half resolution is {}× faster than full (target ≥ 3: {}) at {rmse:.2}× its RMSE (target ≤ 1.1: {})\n",
                    r.spread(),
                    met(r.ratio >= 3.0),
                    met(rmse <= 1.1)
                ));
            }
            if let Some(r) = ratio_of(results, s, &format!("{m}: separate upsample + composite / fused resolve"), "GI")
            {
                md.push_str(&format!(
                    "- {m}: GI time of the separate upsampling and composite over the fused resolve's: {} (above 1: the fused resolve is faster)\n",
                    r.spread()
                ));
            }
            let uniform50 = find(results, s, Case { samples: Samples::Uniform(50), ..paper(method) });
            if let (Some(u), Some(r)) = (uniform50, ratio_of(results, s, &format!("{m}: uniform 50 / adaptive"), "GI"))
            {
                let picked = results
                    .records
                    .iter()
                    .find(|x| x.scene == s && x.method == m && x.budget.is_some() && outputs_label_of(x) == r.a);
                if let Some(a) = picked {
                    let reaches = a.rmse_vs_converged <= u.rmse_vs_converged;
                    md.push_str(&format!(
                        "- {m}: adaptive (budget {}) {} uniform-50's sampling error ({:.4}, RMSE against the converged result) at {:.4}, in {}× less time (target: reach it ≥ 1.5× faster: {})\n",
                        a.budget.unwrap_or(0.0),
                        if reaches { "reaches" } else { "does not reach" },
                        u.rmse_vs_converged,
                        a.rmse_vs_converged,
                        r.spread(),
                        met(reaches && r.ratio >= 1.5)
                    ));
                }
            }
            for pass in ["GI", m] {
                if let Some(r) = ratio_of(results, s, &format!("{m}: generic / specialised at 50 samples"), pass) {
                    let target =
                        if pass == "GI" { format!(" (target ≥ 2: {})", met(r.ratio >= 2.0)) } else { String::new() };
                    md.push_str(&format!(
                        "- {m}: generic over specialised time at 50 samples, {}: {}{target}\n",
                        if pass == "GI" { "the whole GI".to_string() } else { format!("the {pass} pass") },
                        r.spread(),
                    ));
                }
            }
            if let Some(c) = find(results, s, converged(method)) {
                md.push_str(&format!(
                    "- {m}: the method's own error (50 samples, full resolution, unfiltered, against the ground truth): RMSE {:.4}, bias {:+.4}\n",
                    c.rmse, c.bias
                ));
            }
        }
        md.push('\n');
    }
    md
}

/// The label a record's configuration has in the ratios.
fn outputs_label_of(r: &Record) -> String {
    Case::of(r).map_or_else(String::new, |case| outputs_label(&case, TIMED))
}

/// Every interleaved ratio of the run.
fn ratio_table(results: &Results) -> String {
    if results.ratios.is_empty() {
        return String::new();
    }
    let mut md = String::from("## Ratios\n\nEach from interleaved rounds in one run (A, B, then B, A, …): ratio = B ms / A ms per round; the median, its interquartile range and its extremes. The A / A control times one pipeline against itself: its spread is the machine's noise.\n\n| scene | comparison | pass | A | B | A ms | B ms | ratio (IQR) | min–max | rounds |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for r in &results.ratios {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {:.2} | {:.2} | {} | {:.2}–{:.2} | {} |\n",
            r.scene,
            r.name,
            r.pass,
            r.a,
            r.b,
            r.a_ms,
            r.b_ms,
            r.spread(),
            r.min,
            r.max,
            r.rounds
        ));
    }
    md.push('\n');
    md
}

/// The fetch rates, then each pass of the paper's configurations against its fetch bound.
fn fetch_limit(results: &Results) -> String {
    if results.fetch_rates.is_empty() {
        return String::new();
    }
    let mut md = format!(
        "## The limit: texture fetch rate\n\nMicrobenchmark (shader_templates/fetch_rate.wgsl): {} point-sampled `textureSampleLevel` fetches per invocation over a {}×{} texture, minus the same kernel without the fetches; median of {} runs.\n\n| pattern | texel | fetches/s | ms with fetches | ms without |\n|---|---|---|---|---|\n",
        ssgi::constants::FETCH_RATE_FETCHES,
        results.width,
        results.height,
        results.frames
    );
    for r in &results.fetch_rates {
        md.push_str(&format!(
            "| {:?} | {:?} | {:.0} M | {:.2} | {:.2} |\n",
            r.pattern,
            r.texel,
            r.per_ms / 1e3,
            r.fetch_ms,
            r.alu_ms
        ));
    }
    md.push_str("\nEach pass at the paper's settings against the time its fetches alone take at those rates (a lower bound: conditional reads are not counted). Target: ms / bound ≤ 2.\n\n| scene | method | pass | ms | M fetches | bound ms | ms / bound |\n|---|---|---|---|---|---|---|\n");
    let mut within = (0, 0);
    for method in [Method::Ssao, Method::Ssdo] {
        for r in results.records.iter().filter(|r| {
            r.method == method.name()
                && r.shader == "specialised"
                && r.samples == SampleCount::Uniform(10)
                && r.scale == 2
                && r.filter == 7
                && r.upsample == 3
                && r.filter_mode == "separable"
        }) {
            for b in &r.fetch_bounds {
                let ratio = b.ms / b.bound_ms;
                // An unknown bound (a rate within the noise) counts neither way.
                if !ratio.is_nan() {
                    within.1 += 1;
                    within.0 += usize::from(ratio <= 2.0);
                }
                md.push_str(&format!(
                    "| {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.1} |\n",
                    r.scene, r.method, b.pass, b.ms, b.mfetches, b.bound_ms, ratio
                ));
            }
        }
    }
    md.push_str(&format!("\n{} of {} passes are within 2× of their fetch bound.\n\n", within.0, within.1));
    md
}

/// Median ms of the passes of `r` whose names start with `prefix`, summed.
fn pass_ms(r: &Record, prefix: &str) -> f64 {
    r.passes.iter().filter(|(n, _)| n.starts_with(prefix)).map(|(_, t)| t).sum()
}

/// Each specialised configuration against its generic twin (interleaved
/// ratios), then the medians per sample count, kernel and scale.
fn shader_comparison(results: &Results) -> String {
    let pairs: Vec<(&Record, &Record)> = results
        .records
        .iter()
        .filter(|g| g.shader == "generic")
        .filter_map(|g| {
            let twin = results.records.iter().find(|s| {
                s.shader == "specialised"
                    && (&s.scene, &s.method, &s.samples, s.scale, s.filter, s.upsample, &s.filter_mode)
                        == (&g.scene, &g.method, &g.samples, g.scale, g.filter, g.upsample, &g.filter_mode)
            })?;
            Some((twin, g))
        })
        .collect();
    // The interleaved ratio of a pair over `pass` ("occlusion": the method's own pass).
    let ratio = |s: &Record, pass: &str| -> Option<&Ratio> {
        let pass = if pass == "occlusion" { s.method.as_str() } else { pass };
        let label = outputs_label_of(s);
        results
            .ratios
            .iter()
            .find(|r| r.scene == s.scene && r.name.contains("generic / specialised") && r.a == label && r.pass == pass)
    };
    let pairs: Vec<_> = pairs.into_iter().filter(|(s, _)| ratio(s, "GI").is_some()).collect();
    if pairs.is_empty() {
        return String::new();
    }
    let cell = |r: Option<&Ratio>| r.map_or("–".into(), Ratio::spread);
    let mut md = String::from(
        "## Specialised against generic\n\nThe same passes as one generic shader per pass (sample count, Halton set, kernels and scale in a uniform). Ratio = generic ms / specialised ms (how many times faster the specialised variant is), the median of interleaved rounds with its interquartile range, for the whole GI and for the passes the parameters live in.\n\n| scene | method | samples | filter | scale | specialised GI ms | generic GI ms | GI ratio | occlusion pass ratio | filter ratio | resolve ratio | RMSE specialised / generic |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (s, g) in &pairs {
        md.push_str(&format!(
            "| {} | {} | {} | {} | 1/{} | {:.2} | {:.2} | {} | {} | {} | {} | {:.4} / {:.4} |\n",
            s.scene,
            s.method,
            s.samples,
            s.filter,
            s.scale,
            s.ms,
            g.ms,
            cell(ratio(s, "GI")),
            cell(ratio(s, "occlusion")),
            cell(ratio(s, "filter")),
            cell(ratio(s, "resolve")),
            s.rmse,
            g.rmse
        ));
    }
    let paper_rest = |r: &Record| r.filter == 7 && r.scale == 2;
    md.push_str("\nMedians over scenes and methods of the per-pair ratios (the paper's settings but the one parameter):\n\n| parameter | value | GI ratio | its pass's ratio |\n|---|---|---|---|\n");
    let mut row = |parameter: &str, value: String, pass: Option<&str>, keep: &dyn Fn(&Record) -> bool| {
        let sel: Vec<_> = pairs.iter().filter(|(s, _)| keep(s)).collect();
        if sel.is_empty() {
            return;
        }
        let of = |p: &str| median(&sel.iter().filter_map(|(s, _)| ratio(s, p)).map(|r| r.ratio).collect::<Vec<_>>());
        let its = match pass {
            Some(p) => format!("{:.2} ({p})", of(p)),
            None => "–".into(),
        };
        md.push_str(&format!("| {parameter} | {value} | {:.2} | {its} |\n", of("GI")));
    };
    for n in [10u32, 20, 30, 40, 50] {
        row("samples", n.to_string(), Some("occlusion"), &|s| s.samples == SampleCount::Uniform(n) && paper_rest(s));
    }
    let ten = |s: &Record| s.samples == SampleCount::Uniform(10);
    for k in [1u32, 3, 5, 7, 9] {
        let pass = (k > 1).then_some("filter");
        row("filter kernel", k.to_string(), pass, &|s| s.filter == k && s.scale == 2 && ten(s));
    }
    for scale in [1u32, 2, 4] {
        let pass = (scale > 1).then_some("resolve");
        row("scale", format!("1/{scale}"), pass, &|s| s.scale == scale && s.filter == 7 && ten(s));
    }
    md.push('\n');
    md
}
