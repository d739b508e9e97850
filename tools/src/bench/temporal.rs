//! `ssgi bench --temporal`: temporal accumulation of 10 samples a frame
//! against uniform 10, 20 and 50 samples, frame by frame along a static and
//! an orbiting camera. Every frame's error is the sampling error: the RMSE
//! to the converged screen-space result (50 samples, full resolution,
//! unfiltered) of that frame's camera, over every covered pixel and over the
//! pixels whose history the accumulation rejected this frame (disoccluded),
//! each configuration on the same pixels.

use super::core::{self, judged, met, Case, JUDGED, TIMED};
use super::ratio::{self, Ratio};
use crate::frame::{CameraPath, SceneFrame};
use crate::scenes::Scene;
use crate::timing::time_passes;
use crate::{Error, DEFAULT_VARIANTS};
use ssgi::constants::TEMPORAL_PHASES;
use ssgi::{Config, Gpu, Inputs, Method, Pipeline, Samples, Target, Temporal};
use std::path::{Path, PathBuf};

/// What `ssgi bench --temporal` runs.
#[derive(Clone, Debug)]
pub struct Options {
    pub scenes: Vec<String>,
    pub width: u32,
    pub height: u32,
    /// Frames of the static path, and of the orbit.
    pub static_frames: u32,
    pub orbit_frames: u32,
    /// Degrees the orbit turns a frame.
    pub orbit_degrees: f32,
    /// Interleaved rounds of the cost ratios; 0 measures the errors alone.
    pub rounds: usize,
    /// The accumulation's settings.
    pub temporal: Temporal,
}

impl Options {
    /// The four scenes at 1024×768: 10 static frames, 40 orbiting at 1° a frame.
    pub fn full() -> Self {
        Options {
            scenes: crate::scenes::NAMES.iter().map(|s| s.to_string()).collect(),
            width: 1024,
            height: 768,
            static_frames: 10,
            orbit_frames: 40,
            orbit_degrees: 1.0,
            rounds: 15,
            temporal: Temporal::default(),
        }
    }
}

/// One frame of one configuration on one path.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct TemporalRecord {
    pub scene: String,
    pub method: String,
    /// Temporal accumulation (10 samples a frame), or uniform sampling.
    pub temporal: bool,
    /// Samples a frame.
    pub samples: u32,
    /// "static" or "orbit".
    pub camera_path: String,
    pub frame: u32,
    /// The configuration's GI time (temporal pass included), median ms per
    /// pass summed, static camera (NaN, null in JSON: not timed).
    #[serde(deserialize_with = "null_as_nan")]
    pub ms: f64,
    /// RMSE to the converged screen-space result of this frame's camera.
    #[serde(deserialize_with = "null_as_nan")]
    pub rmse_vs_converged: f32,
    /// The same over the pixels whose history the temporal run rejected
    /// this frame (NaN, null in JSON: none were).
    #[serde(deserialize_with = "null_as_nan")]
    pub rmse_disoccluded: f32,
    /// Those pixels' share of the covered ones.
    pub disoccluded_fraction: f64,
}

/// JSON has no NaN: serde_json writes it as null, which reads back as NaN.
fn null_as_nan<'de, D: serde::Deserializer<'de>, T: serde::Deserialize<'de> + From<f32>>(d: D) -> Result<T, D::Error> {
    Ok(<Option<T> as serde::Deserialize>::deserialize(d)?.unwrap_or_else(|| T::from(f32::NAN)))
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct TemporalResults {
    pub command: String,
    pub device: String,
    pub width: u32,
    pub height: u32,
    pub orbit_degrees: f32,
    pub max_history: u32,
    pub records: Vec<TemporalRecord>,
    /// Per scene and method: the temporal and the uniform-10 frame,
    /// interleaved: GI, occlusion pass and temporal pass.
    pub ratios: Vec<Ratio>,
}

/// The configurations compared: (temporal, samples a frame).
const CONFIGS: [(bool, u32); 4] = [(true, 10), (false, 10), (false, 20), (false, 50)];
/// Frames the orbit's history takes to fill; the targets are judged after.
pub fn warm_up(results: &TemporalResults) -> u32 {
    results.max_history
}

fn case(options: &Options, method: Method, temporal: bool, samples: u32) -> Config {
    let paper = Case { samples: Samples::Uniform(samples), ..core::paper(method) };
    Config { temporal: temporal.then_some(options.temporal), ..paper.config(JUDGED) }
}

/// RMSE of `a` against `b` over the pixels where `mask` holds and `b` is a number.
fn rmse(a: &[f32], b: &[f32], mask: impl Fn(usize) -> bool) -> f32 {
    let (mut sum, mut n) = (0.0f64, 0usize);
    for i in 0..a.len() {
        if mask(i) && !b[i].is_nan() {
            let d = f64::from(a[i] - b[i]);
            sum += d * d;
            n += 1;
        }
    }
    if n == 0 {
        f32::NAN
    } else {
        (sum / n as f64).sqrt() as f32
    }
}

/// Runs the comparison.
pub fn run(gpu: &Gpu, options: &Options) -> Result<TemporalResults, Error> {
    let (w, h) = (options.width, options.height);
    let mut records = Vec::new();
    let mut ratios = Vec::new();
    for name in &options.scenes {
        let scene = Scene::load(name)?;
        for method in [Method::Ssao, Method::Ssdo] {
            // The GI time of each configuration (lighting alone, as the main
            // sweep times it), then the temporal frame against uniform 10 interleaved.
            let mut ms = Vec::new();
            for &(temporal, samples) in CONFIGS.iter().filter(|_| options.rounds > 0) {
                let config = Config { outputs: TIMED, ..case(options, method, temporal, samples) };
                let frame = SceneFrame::new(gpu, &DEFAULT_VARIANTS, scene.clone(), config, true, w, h)?;
                let times = time_passes(gpu, &frame.pipeline, &frame.inputs(), None, 3, 10)?;
                ms.push(times.total_ms(&[]));
            }
            ms.resize(CONFIGS.len(), f64::NAN);
            let timed = |temporal| {
                let config = Config { outputs: TIMED, ..case(options, method, temporal, 10) };
                SceneFrame::new(gpu, &DEFAULT_VARIANTS, scene.clone(), config, true, w, h)
            };
            let (uniform, temporal) = (timed(false)?, timed(true)?);
            let pair = ratio::Pair {
                name: "temporal 10 / uniform 10".into(),
                a: (&uniform, "uniform 10".into()),
                b: (&temporal, "temporal 10".into()),
            };
            // The temporal frame against itself (an A / A control): its
            // temporal pass and its GI from the same rounds, for the pass's share.
            let control = ratio::Pair {
                name: "temporal 10 A/A".into(),
                a: (&temporal, "temporal 10".into()),
                b: (&temporal, "temporal 10".into()),
            };
            let measured = match options.rounds {
                0 => [Vec::new(), Vec::new()],
                rounds => [
                    ratio::measure(gpu, name, &pair, &["GI", method.name()], rounds)?,
                    ratio::measure(gpu, name, &control, &["GI", "temporal"], rounds)?,
                ],
            };
            for r in measured.into_iter().flatten() {
                eprintln!(
                    "[ratio] {name} {} {} {}: {} ({:.1} ms against {:.1})",
                    method.name(),
                    r.name,
                    r.pass,
                    r.spread(),
                    r.b_ms,
                    r.a_ms
                );
                ratios.push(Ratio { name: format!("{} {}", method.name(), r.name), ..r });
            }
            drop((uniform, temporal));

            for (path, frames) in [
                (CameraPath::Static, options.static_frames),
                (CameraPath::Orbit { degrees: options.orbit_degrees }, options.orbit_frames),
            ] {
                let path_name = if path == CameraPath::Static { "static" } else { "orbit" };
                let out = sequence(gpu, options, &scene, method, path, frames)?;
                for (frame, errors) in out.iter().enumerate() {
                    for (k, &(temporal, samples)) in CONFIGS.iter().enumerate() {
                        records.push(TemporalRecord {
                            scene: name.clone(),
                            method: method.name().into(),
                            temporal,
                            samples,
                            camera_path: path_name.into(),
                            frame: frame as u32,
                            ms: ms[k],
                            rmse_vs_converged: errors.all[k],
                            rmse_disoccluded: errors.disoccluded[k],
                            disoccluded_fraction: errors.disoccluded_fraction,
                        });
                    }
                }
                let last = &out[out.len() - 1];
                eprintln!(
                    "{name} {} {path_name}: frame {} rmse vs converged temporal {:.4}, uniform 10/20/50 {:.4} {:.4} {:.4}",
                    method.name(),
                    out.len() - 1,
                    last.all[0],
                    last.all[1],
                    last.all[2],
                    last.all[3]
                );
            }
        }
    }
    Ok(TemporalResults {
        command: String::new(),
        device: gpu.describe(),
        width: w,
        height: h,
        orbit_degrees: options.orbit_degrees,
        max_history: options.temporal.max_history,
        records,
        ratios,
    })
}

/// One frame's errors, per configuration of [`CONFIGS`].
struct FrameErrors {
    all: Vec<f32>,
    disoccluded: Vec<f32>,
    disoccluded_fraction: f64,
}

/// Renders `frames` frames along `path`: the converged result and every
/// configuration on one G-buffer a frame; the temporal one keeps its history.
fn sequence(
    gpu: &Gpu,
    options: &Options,
    scene: &Scene,
    method: Method,
    path: CameraPath,
    frames: u32,
) -> Result<Vec<FrameErrors>, Error> {
    let (w, h) = (options.width, options.height);
    // The reference: 250 samples a pixel (the five 50-sample phases of a still
    // camera, averaged), full resolution, unfiltered. One 50-sample frame is
    // not converged per pixel (its own noise is of the order of the errors
    // judged) and shares its sample pattern with uniform sampling, so it
    // would favour the configurations that repeat that pattern.
    let still = Temporal { max_history: TEMPORAL_PHASES, ..Temporal::default() };
    let converged = Config { temporal: Some(still), ..core::converged(method).config(JUDGED) };
    let mut base = SceneFrame::new(gpu, &DEFAULT_VARIANTS, scene.clone(), converged, true, w, h)?;
    let pipelines: Vec<Pipeline> = CONFIGS
        .iter()
        .map(|&(temporal, samples)| {
            let config = Config {
                radius: scene.radius,
                environment: scene.environment,
                ..case(options, method, temporal, samples)
            };
            Ok(Pipeline::new(&gpu.device, &gpu.queue, &DEFAULT_VARIANTS, config, &base.inputs())?)
        })
        .collect::<Result<_, Error>>()?;
    base.warm_up(gpu)?;
    for p in &pipelines {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        p.encode_warm_up(&mut encoder, &base.inputs())?;
        gpu.queue.submit([encoder.finish()]);
        gpu.finish()?;
    }
    let read_judged = |p: &Pipeline, normals: &[f32], covered: &[bool]| -> Result<Vec<f32>, Error> {
        let occlusion = gpu.read_texture(p.occlusion().ok_or_else(|| Error::gpu("no occlusion output"))?)?;
        let bounce = p.bounce().map(|b| gpu.read_texture(b)).transpose()?;
        Ok(judged(method, &occlusion, bounce.as_deref(), normals, covered, &scene.environment))
    };
    let mut out = Vec::new();
    for index in 0..frames {
        base.camera = path.camera(scene, w, h, index);
        base.pipeline.reset_history();
        base.frame = 0;
        base.render(gpu)?;
        for phase in 1..TEMPORAL_PHASES {
            let still = Inputs { frame: phase, ..base.renderer.gbuffer.inputs(base.camera) };
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            base.pipeline.encode(&mut encoder, &still)?;
            gpu.queue.submit([encoder.finish()]);
            gpu.finish()?;
        }
        let depth = gpu.read_texture(&base.renderer.gbuffer.depth)?;
        let normals = gpu.read_texture(&base.renderer.gbuffer.normals)?;
        let far = base.camera.far_depth();
        let covered: Vec<bool> = depth.iter().map(|&d| d != far && d.is_finite()).collect();
        let reference = read_judged(&base.pipeline, &normals, &covered)?;
        let inputs = Inputs { frame: index, ..base.renderer.gbuffer.inputs(base.camera) };
        let mut values = Vec::new();
        let mut rejected: Vec<bool> = Vec::new();
        for p in &pipelines {
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            p.encode(&mut encoder, &inputs)?;
            gpu.queue.submit([encoder.finish()]);
            gpu.finish()?;
            values.push(read_judged(p, &normals, &covered)?);
            if let Some(geometry) = p.target(Target::HistoryGeometry) {
                // Full-resolution pixels whose compute-resolution texel started afresh.
                let g = gpu.read_texture(geometry)?;
                let (cw, scale) = (p.compute_size().0, p.config().scale);
                rejected = (0..covered.len())
                    .map(|i| {
                        let (x, y) = (i as u32 % w / scale, i as u32 / w / scale);
                        let l = g[4 * (y * cw + x) as usize];
                        covered[i] && l > 0.0 && l <= 1.0
                    })
                    .collect();
            }
        }
        let n_covered = covered.iter().filter(|&&c| c).count().max(1);
        out.push(FrameErrors {
            all: values.iter().map(|v| rmse(v, &reference, |i| covered[i])).collect(),
            disoccluded: values.iter().map(|v| rmse(v, &reference, |i| rejected[i])).collect(),
            disoccluded_fraction: rejected.iter().filter(|&&r| r).count() as f64 / n_covered as f64,
        });
    }
    Ok(out)
}

fn find<'a>(
    r: &'a TemporalResults,
    scene: &str,
    method: &str,
    path: &str,
    temporal: bool,
    samples: u32,
) -> Vec<&'a TemporalRecord> {
    r.records
        .iter()
        .filter(|x| {
            x.scene == scene
                && x.method == method
                && x.camera_path == path
                && x.temporal == temporal
                && x.samples == samples
        })
        .collect()
}

fn mean(values: impl Iterator<Item = f32>) -> f32 {
    let v: Vec<f32> = values.filter(|x| !x.is_nan()).collect();
    v.iter().sum::<f32>() / v.len().max(1) as f32
}

/// results.md: every target, met or missed, with its figures.
pub fn markdown(r: &TemporalResults) -> String {
    let warm = warm_up(r);
    let mut md = format!(
        "# Temporal accumulation on {}\n\n`{}`, {}×{}; 10 samples a frame (subset f mod 5 of the 50-sample set) against uniform 10, 20, 50, at the paper's settings (1/2 resolution, 7×7 filter, 3×3 upsampling); history up to {} frames; the orbit turns {}° a frame about the scene's centre. Errors are RMSE to the converged screen-space result of each frame's camera (250 samples: the five 50-sample phases of a still camera averaged, full resolution, unfiltered); after warm-up means frames {}+.\n\n",
        r.device, r.command, r.width, r.height, r.max_history, r.orbit_degrees, warm
    );
    md.push_str("| scene | method | static: temporal at frame 5 | uniform 50 | target ≤ u50 | orbit after warm-up: temporal (mean) | uniform 20 (mean) | frames ≤ u20 | target ≤ u20 | disoccluded: temporal (mean) | uniform 10 on the same pixels | disoccluded share | target ≤ u10 |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    let scenes: std::collections::BTreeSet<&str> = r.records.iter().map(|x| x.scene.as_str()).collect();
    for scene in &scenes {
        for method in ["ssao", "ssdo"] {
            let t_static = find(r, scene, method, "static", true, 10);
            let u50_static = find(r, scene, method, "static", false, 50);
            let (Some(t5), Some(u5)) = (t_static.get(4), u50_static.get(4)) else {
                continue;
            };
            let after = |temporal, samples| -> Vec<&TemporalRecord> {
                find(r, scene, method, "orbit", temporal, samples).into_iter().filter(|x| x.frame >= warm).collect()
            };
            let (t, u20, u10) = (after(true, 10), after(false, 20), after(false, 10));
            let holds = t.iter().zip(&u20).filter(|(a, b)| a.rmse_vs_converged <= b.rmse_vs_converged).count();
            let (tm, um) = (mean(t.iter().map(|x| x.rmse_vs_converged)), mean(u20.iter().map(|x| x.rmse_vs_converged)));
            let (td, ud) = (mean(t.iter().map(|x| x.rmse_disoccluded)), mean(u10.iter().map(|x| x.rmse_disoccluded)));
            let share = t.iter().map(|x| x.disoccluded_fraction).sum::<f64>() / t.len().max(1) as f64;
            md.push_str(&format!(
                "| {scene} | {method} | {:.5} | {:.5} | {} | {tm:.5} | {um:.5} | {holds}/{} | {} | {td:.5} | {ud:.5} | {:.2} % | {} |\n",
                t5.rmse_vs_converged,
                u5.rmse_vs_converged,
                met(t5.rmse_vs_converged <= u5.rmse_vs_converged),
                t.len(),
                met(tm <= um),
                share * 100.0,
                met(td <= ud),
            ));
        }
    }
    md.push_str("\n## Cost (static camera, interleaved rounds)\n\n| scene | method | temporal pass ms | GI ms (temporal 10) | temporal pass share | target ≤ 15 % | GI temporal 10 / uniform 10 (median, IQR) | occlusion pass temporal / uniform | GI ms uniform 10, 20, 50 |\n|---|---|---|---|---|---|---|---|---|\n");
    for scene in &scenes {
        for method in ["ssao", "ssdo"] {
            let ratio = |name: &str, pass: &str| {
                r.ratios.iter().find(|x| x.scene == *scene && x.name == format!("{method} {name}") && x.pass == pass)
            };
            let pair = "temporal 10 / uniform 10";
            let (Some(gi), Some(occ)) = (ratio(pair, "GI"), ratio(pair, method)) else {
                continue;
            };
            let (Some(own), Some(tp)) = (ratio("temporal 10 A/A", "GI"), ratio("temporal 10 A/A", "temporal")) else {
                continue;
            };
            let ms = |temporal, samples| {
                find(r, scene, method, "static", temporal, samples).first().map_or(f64::NAN, |x| x.ms)
            };
            let share = tp.b_ms / own.b_ms;
            md.push_str(&format!(
                "| {scene} | {method} | {:.2} | {:.2} | {:.1} % | {} | {} | {} | {:.1}, {:.1}, {:.1} |\n",
                tp.b_ms,
                own.b_ms,
                share * 100.0,
                met(share <= 0.15),
                gi.spread(),
                occ.spread(),
                ms(false, 10),
                ms(false, 20),
                ms(false, 50)
            ));
        }
    }
    md.push_str(&format!(
        "\nThe temporal pass's share is its median ms over the GI's median ms, both of the temporal frame, from the same {} rounds (the frame timed against itself); ratios are the median of the per-round ratios with their interquartile range.\n",
        r.ratios.first().map_or(0, |x| x.rounds)
    ));
    md
}

/// Error against frame number, one chart per scene and path (SSAO and SSDO
/// side by side), as PNG and SVG.
pub fn charts(r: &TemporalResults, out: &Path) -> Result<Vec<PathBuf>, Error> {
    let scenes: std::collections::BTreeSet<&str> = r.records.iter().map(|x| x.scene.as_str()).collect();
    let mut written = Vec::new();
    for scene in scenes {
        for path in ["static", "orbit"] {
            let file = format!("error-{scene}-{path}");
            written.extend(super::charts::plot(out, &file, (1200, 520), &ErrorChart { results: r, scene, path })?);
        }
    }
    Ok(written)
}

/// A line of the chart: its label, colour and (frame, RMSE) points.
type Series = (String, plotters::style::RGBColor, Vec<(f64, f32)>);

struct ErrorChart<'a> {
    results: &'a TemporalResults,
    scene: &'a str,
    path: &'a str,
}

impl super::charts::Figure for ErrorChart<'_> {
    fn draw<DB: plotters::prelude::DrawingBackend>(
        &self,
        root: plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let (r, scene, path) = (self.results, self.scene, self.path);
        use plotters::prelude::*;
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let panels = root.split_evenly((1, 2));
        for (panel, method) in panels.iter().zip(["ssao", "ssdo"]) {
            let series: Vec<Series> = [
                ("temporal 10", true, 10, RGBColor(0, 0, 0), false),
                ("uniform 10", false, 10, RGBColor(214, 39, 40), false),
                ("uniform 20", false, 20, RGBColor(255, 127, 14), false),
                ("uniform 50", false, 50, RGBColor(31, 119, 180), false),
                ("temporal 10, disoccluded pixels", true, 10, RGBColor(140, 140, 140), true),
                ("uniform 10, same pixels", false, 10, RGBColor(240, 150, 150), true),
            ]
            .into_iter()
            .filter(|s| !s.4 || path == "orbit")
            .map(|(label, temporal, samples, color, disoccluded)| {
                let points = find(r, scene, method, path, temporal, samples)
                    .iter()
                    .map(|x| (f64::from(x.frame), if disoccluded { x.rmse_disoccluded } else { x.rmse_vs_converged }))
                    .filter(|p| p.1.is_finite())
                    .collect();
                (label.to_string(), color, points)
            })
            .collect();
            let frames = series.iter().flat_map(|s| s.2.iter().map(|p| p.0)).fold(1.0f64, f64::max);
            let ymax = series.iter().flat_map(|s| s.2.iter().map(|p| p.1)).fold(0.0f32, f32::max) * 1.1;
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("{scene}, {path} camera: {}", method.to_uppercase()), ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(36)
                .y_label_area_size(56)
                .build_cartesian_2d(0.0f64..frames, 0.0f32..ymax.max(1e-3))
                .map_err(|e| e.to_string())?;
            chart.configure_mesh().x_desc("frame").y_desc("RMSE vs converged").draw().map_err(|e| e.to_string())?;
            for (label, color, points) in series {
                chart
                    .draw_series(LineSeries::new(points, color.stroke_width(2)))
                    .map_err(|e| e.to_string())?
                    .label(label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2)));
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())
    }
}

impl super::results::BenchResults for TemporalResults {
    const KIND: &'static str = "a temporal";
    fn command_mut(&mut self) -> &mut String {
        &mut self.command
    }
    fn markdown(&self) -> String {
        markdown(self)
    }
    fn charts(&self, out: &Path) -> Result<Vec<PathBuf>, Error> {
        charts(self, out)
    }
    fn summary(&self, _: usize) -> String {
        format!("{} records", self.records.len())
    }
}
