//! The speed/accuracy sweep behind `ssgi bench`: every configuration's GI
//! time (median per pass, as `ssgi render --timings`) against its error to a
//! ray-traced ground truth, per scene, and the interleaved ratios between
//! them; and its focused sweeps (filters, shaders, triangles).

use super::core::{
    adaptive, converged, converged_signals, judged, outputs_label, paper, paper_adaptive, scene_truth, Case,
    SceneTruth, Timed, JUDGED, TIMED,
};
use super::results::{Record, Results, SampleCount};
use super::{fetch, ratio};
use crate::frame::SceneFrame;
use crate::ground_truth;
use crate::metrics::{self, Errors};
use crate::scenes::Scene;
use crate::timing::time_passes;
use crate::{Error, DEFAULT_VARIANTS};
use glam::Vec3;
use ssgi::passes::Plan;
use ssgi::{Config, Gpu, Method, Outputs, Samples, Shader, VariantCache};
use std::path::PathBuf;
use std::sync::Arc;

/// Which configurations a run sweeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sweep {
    /// Samples × scale, filter and upsampling kernels, adaptive budgets, and
    /// the generic shader at the paper's settings.
    All,
    /// Only the filter comparison: 2D against separable at every kernel.
    Filters,
    /// Only the shader comparison: specialised against generic at every
    /// sample count, filter kernel and scale, side by side.
    Shaders,
    /// Only the GI time against the triangle count: the same dragon at
    /// 201,031 and at 11,102 faces, framed alike, interleaved.
    Triangles,
    /// Only the upsampling kernels at the paper's settings: the 2×2 bilinear
    /// footprint, 3×3 and 5×5, judged against the truth and timed side by side.
    Upsampling,
}

/// What to sweep.
#[derive(Clone, Debug)]
pub struct Options {
    pub scenes: Vec<String>,
    /// Where to write each scene's ground-truth images (`truth-<scene>-ao.png`, …), if anywhere.
    pub images: Option<PathBuf>,
    pub width: u32,
    pub height: u32,
    /// Rays per pixel of the ground truth.
    pub gt_samples: u32,
    pub warmup: usize,
    pub frames: usize,
    /// Interleaved rounds of each ratio (see [`ratio`]).
    pub rounds: usize,
    pub quick: bool,
    /// Which configurations.
    pub sweep: Sweep,
    /// Where ground truths are cached.
    pub cache: PathBuf,
}

impl Options {
    /// The full sweep: the four scenes at 1024×768, 1024-ray ground truth.
    pub fn full(cache: PathBuf) -> Self {
        Options {
            scenes: crate::scenes::NAMES.iter().map(|s| s.to_string()).collect(),
            images: None,
            width: 1024,
            height: 768,
            gt_samples: 1024,
            warmup: 3,
            frames: 20,
            rounds: 15,
            quick: false,
            sweep: Sweep::All,
            cache,
        }
    }

    /// A reduced sweep at a small size, for CI.
    pub fn quick(cache: PathBuf) -> Self {
        Options {
            scenes: vec!["cornell".into(), "boxes".into()],
            images: None,
            width: 160,
            height: 120,
            gt_samples: 64,
            warmup: 1,
            frames: 5,
            rounds: 3,
            quick: true,
            sweep: Sweep::All,
            cache,
        }
    }
}

/// A configuration without its filter mode: a separable record's 2D twin.
type TwinKey = (Method, String, u32, u32, u32);

/// The shader comparison: each configuration specialised, then generic,
/// over every sample count, every filter kernel and every scale (one at a
/// time from the paper's settings).
fn shader_cases() -> Vec<Case> {
    let mut out = Vec::new();
    for method in [Method::Ssao, Method::Ssdo] {
        out.push(converged(method));
        let base = paper(method);
        let mut varied: Vec<Case> = [10, 20, 30, 40, 50].map(|n| Case { samples: Samples::Uniform(n), ..base }).into();
        varied.extend([1, 3, 5, 9].map(|filter| Case { filter, ..base }));
        varied.extend([1, 4].map(|scale| Case { scale, ..base }));
        for case in varied {
            out.push(case);
            out.push(Case { shader: Shader::Generic, ..case });
        }
    }
    out
}

/// The upsampling comparison: each kernel at the paper's settings.
fn upsampling_cases() -> Vec<Case> {
    let mut out = Vec::new();
    for method in [Method::Ssao, Method::Ssdo] {
        out.push(converged(method));
        out.extend([2, 3, 5].map(|upsample| Case { upsample, ..paper(method) }));
    }
    out
}

/// The filter comparison: each kernel in 2D, then separable.
fn filter_cases() -> Vec<Case> {
    let mut out = Vec::new();
    for method in [Method::Ssao, Method::Ssdo] {
        out.push(converged(method));
        for filter in [3, 5, 7, 9] {
            for separable in [false, true] {
                out.push(Case { filter, separable, ..paper(method) });
            }
        }
    }
    out
}

fn cases(quick: bool) -> Vec<Case> {
    let mut out = Vec::new();
    for method in [Method::Ssao, Method::Ssdo] {
        out.push(converged(method));
        let base = paper(method);
        let generic50 = Case { samples: Samples::Uniform(50), shader: Shader::Generic, ..base };
        if quick {
            out.push(base);
            out.push(Case { samples: Samples::Uniform(50), ..base });
            out.push(generic50);
            out.push(Case { scale: 1, ..base });
            out.push(Case { samples: adaptive(&[10, 20, 30, 40, 50], 30.0), ..base });
            continue;
        }
        for n in [10, 20, 30, 40, 50] {
            for scale in [1, 2, 4] {
                out.push(Case { samples: Samples::Uniform(n), scale, ..base });
            }
        }
        for filter in [1, 3, 5, 9] {
            out.push(Case { filter, ..base });
        }
        out.push(Case { upsample: 5, ..base });
        out.push(Case { shader: Shader::Generic, ..base });
        out.push(generic50);
        for budget in [20.0, 30.0, 40.0] {
            out.push(Case { samples: adaptive(&[10, 20, 30, 40, 50], budget), ..base });
        }
    }
    out.push(paper_adaptive());
    out
}

/// Runs the sweep.
pub fn run(gpu: &Gpu, options: &Options) -> Result<Results, Error> {
    if options.sweep == Sweep::Triangles {
        return triangles(gpu, options);
    }
    let size = (options.width, options.height);
    let fetch_rates = fetch::measure(gpu, &DEFAULT_VARIANTS, size, options.warmup, options.frames)?;
    for r in &fetch_rates {
        eprintln!("fetch rate {:?} {:?}: {:.0} M/s", r.pattern, r.texel, r.per_ms / 1e3);
    }
    let all = match options.sweep {
        Sweep::All => cases(options.quick),
        Sweep::Filters => filter_cases(),
        Sweep::Shaders => shader_cases(),
        Sweep::Triangles => Vec::new(),
        Sweep::Upsampling => upsampling_cases(),
    };
    let sweep = Sweeping { gpu, options, fetch_rates, compiled: Arc::default() };
    let (mut records, mut ratios, mut truths) = (Vec::new(), Vec::new(), Vec::new());
    for name in &options.scenes {
        let scene = Scene::load(name)?;
        let judge = SceneJudge::new(gpu, options, &scene)?;
        truths.push(judge.truth.info.clone());
        let first_record = records.len();
        let mut twins = Twins::default();
        for (k, case) in all.iter().enumerate() {
            let record = sweep.measure(&scene, &judge, case, &mut twins)?;
            eprintln!(
                "[{}/{}] {name} {} samples {} scale {} filter {} ({}) upsample {} {}: {:.1} ms, rmse {:.4}",
                k + 1,
                all.len(),
                record.method,
                record.samples,
                record.scale,
                record.filter,
                record.filter_mode,
                record.upsample,
                record.shader,
                record.ms,
                record.rmse
            );
            records.push(record);
        }
        ratios.extend(sweep.scene_ratios(&scene, &all, &records[first_record..])?);
    }
    Ok(Results {
        command: String::new(),
        device: gpu.describe(),
        width: options.width,
        height: options.height,
        frames: options.frames,
        ground_truth: truths,
        fetch_rates: sweep.fetch_rates,
        records,
        ratios,
    })
}

/// What every case of a sweep is measured with: the adapter's fetch rates,
/// and the variants compiled so far, which the sweep's frames share.
struct Sweeping<'a> {
    gpu: &'a Gpu,
    options: &'a Options,
    fetch_rates: Vec<fetch::FetchRate>,
    compiled: Arc<VariantCache>,
}

/// A scene's truth at the sweep's size, and the composite lit by the truth's
/// ambient light (for FLIP).
struct SceneJudge {
    truth: SceneTruth,
    /// The share of pixels that show geometry.
    covered_fraction: f64,
    /// Per method (SSAO, SSDO): the composite (composite.wgsl) with the
    /// truth's ambient light; None on the background, where both images
    /// show the environment.
    truth_final: [Vec<Option<[f32; 3]>>; 2],
}

impl SceneJudge {
    fn new(gpu: &Gpu, options: &Options, scene: &Scene) -> Result<Self, Error> {
        let (w, h) = (options.width, options.height);
        // The G-buffer the ground truth starts from.
        let probe = SceneFrame::new(gpu, &DEFAULT_VARIANTS, scene.clone(), Config::default(), true, w, h)?;
        probe.render(gpu)?;
        let truth = scene_truth(gpu, &probe, options.gt_samples, 0, &options.cache)?;
        let covered = &truth.covered;
        let covered_fraction = covered.iter().filter(|&&c| c).count() as f64 / covered.len().max(1) as f64;
        let albedo = gpu.read_texture(&probe.renderer.gbuffer.albedo)?;
        let direct = gpu.read_texture(&probe.renderer.gbuffer.direct)?;
        let (gt, normals) = (&truth.gt, &truth.normals);
        let truth_lighting = |method: Method| -> Vec<Option<[f32; 3]>> {
            (0..covered.len())
                .map(|i| {
                    if !covered[i] {
                        return None;
                    }
                    let n = Vec3::new(normals[4 * i], normals[4 * i + 1], normals[4 * i + 2]).normalize_or(Vec3::Y);
                    let ambient = match method {
                        Method::Ssdo => Vec3::from(gt.ambient[i]),
                        _ => ground_truth::environment_irradiance(&scene.environment, n) * gt.ao[i],
                    };
                    let [a, d] = [&albedo, &direct].map(|t| Vec3::new(t[4 * i], t[4 * i + 1], t[4 * i + 2]));
                    Some((d.max(Vec3::ZERO) + a * std::f32::consts::FRAC_1_PI * ambient).to_array())
                })
                .collect()
        };
        let truth_final = [Method::Ssao, Method::Ssdo].map(truth_lighting);
        drop(probe);
        if let Some(dir) = &options.images {
            // Named by the scene (an OBJ's file name), not by the path it was given as.
            let name = &scene.name;
            std::fs::create_dir_all(dir).map_err(|source| Error::Io { path: dir.clone(), source })?;
            let shade = |v: f32| if v.is_nan() { 1.0 } else { v };
            crate::output::write_png_gray(&dir.join(format!("truth-{name}-ao.png")), w, h, |i| shade(gt.ao[i]))?;
            crate::output::write_png_gray(&dir.join(format!("truth-{name}-ssdo.png")), w, h, |i| {
                shade(truth.ssdo[i] * 0.8)
            })?;
        }
        Ok(SceneJudge { truth, covered_fraction, truth_final })
    }
}

/// The judged values a scene's later records compare with: the converged
/// configuration's per method, and each 2D filter's for its separable twin.
#[derive(Default)]
struct Twins {
    converged: Vec<(Method, Vec<f32>)>,
    two_d: Vec<(TwinKey, Vec<f32>)>,
}

impl Sweeping<'_> {
    /// One case of a scene: timed computing the lit composite alone, then judged
    /// on the same frame's full-resolution signals.
    fn measure(&self, scene: &Scene, judge: &SceneJudge, case: &Case, twins: &mut Twins) -> Result<Record, Error> {
        let (gpu, options, fetch_rates) = (self.gpu, self.options, &self.fetch_rates);
        let (w, h) = (options.width, options.height);
        let config = case.config(TIMED);
        let frame = SceneFrame::sharing(gpu, scene.clone(), config, (w, h), &self.compiled)?;
        let mut raster = |e: &mut wgpu::CommandEncoder| frame.renderer.encode(e, &frame.camera);
        let times =
            time_passes(gpu, &frame.pipeline, &frame.inputs(), Some(&mut raster), options.warmup, options.frames)?;
        let p = &frame.pipeline;
        // The same configuration with its full-resolution signals, for the
        // error: a second pipeline on the G-buffer the timing left.
        let judged_config = Config { outputs: JUDGED, ..*p.config() };
        let judge_plan = Plan::new(&DEFAULT_VARIANTS, &judged_config)?;
        let judge_pipeline =
            ssgi::Pipeline::with_cache(&gpu.device, &gpu.queue, judge_plan, &frame.inputs(), frame.cache())?;
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        judge_pipeline.encode(&mut encoder, &frame.inputs())?;
        gpu.queue.submit([encoder.finish()]);
        gpu.finish()?;
        let occlusion =
            gpu.read_texture(judge_pipeline.occlusion().ok_or_else(|| Error::gpu("no occlusion output"))?)?;
        let bounce = judge_pipeline.bounce().map(|b| gpu.read_texture(b)).transpose()?;
        drop(judge_pipeline);
        let truth = &judge.truth;
        let values =
            judged(case.method, &occlusion, bounce.as_deref(), &truth.normals, &truth.covered, &scene.environment);
        let reference = if case.method == Method::Ssao { &truth.gt.ao } else { &truth.ssdo };
        let errors: Errors = metrics::compare(&values, reference, w, h);
        let twin = |c: &Case| (c.method, format!("{:?}", c.samples), c.scale, c.filter, c.upsample);
        let rmse_vs_2d = if case.shader == Shader::Generic {
            None
        } else if case.separable {
            twins.two_d.iter().find(|(k, _)| *k == twin(case)).map(|(_, v)| metrics::compare(&values, v, w, h).rmse)
        } else {
            twins.two_d.push((twin(case), values.clone()));
            None
        };
        // The sampling error: against the 250-sample converged result, made
        // once a scene and method, beside its first (converged) record.
        if !twins.converged.iter().any(|(m, _)| *m == case.method) {
            let (occlusion, bounce) = converged_signals(gpu, &frame.inputs(), *p.config(), frame.cache())?;
            let reference =
                judged(case.method, &occlusion, bounce.as_deref(), &truth.normals, &truth.covered, &scene.environment);
            twins.converged.push((case.method, reference));
        }
        let vs_converged = match twins.converged.iter().find(|(m, _)| *m == case.method) {
            Some((_, c)) => metrics::compare(&values, c, w, h).rmse,
            None => f32::NAN,
        };
        let (samples, counts, budget, mean_samples) = match case.samples {
            Samples::Uniform(n) => (SampleCount::Uniform(n), None, None, f64::from(n)),
            Samples::Adaptive(a) => (
                SampleCount::Adaptive,
                Some(a.counts.counts()),
                Some(a.budget),
                crate::frame::read_adaptive(gpu, p)?.mean_samples_per_covered_pixel,
            ),
        };
        let passes: Vec<(String, f64)> = times.passes.iter().cloned().zip(times.median_ms.iter().copied()).collect();
        let flip = match p.lighting() {
            Some(lighting) => {
                let test: Vec<[f32; 3]> =
                    gpu.read_texture(lighting)?.chunks_exact(4).map(|c| [c[0], c[1], c[2]]).collect();
                let truth = &judge.truth_final[usize::from(case.method == Method::Ssdo)];
                let reference: Vec<[f32; 3]> = truth.iter().zip(&test).map(|(t, x)| t.unwrap_or(*x)).collect();
                Some(metrics::flip(&reference, &test, w, h, crate::output::PREVIEW_EXPOSURE))
            }
            None => None,
        };
        // The GI passes (after the raster pass) with the keys of their variants.
        let gi = passes.iter().skip(times.passes.len() - p.variants().len());
        let keyed: Vec<_> = p.variants().iter().zip(gi).map(|(v, (n, ms))| (v.key, n.clone(), *ms)).collect();
        let fetch_bounds =
            fetch::bounds(&config, p.size(), p.compute_size(), judge.covered_fraction, &keyed, fetch_rates);
        Ok(Record {
            scene: scene.name.clone(),
            faces: scene.object_faces,
            method: case.method.name().into(),
            samples,
            counts,
            budget,
            mean_samples,
            scale: case.scale,
            filter: case.filter,
            filter_mode: match (case.filter, case.separable) {
                (0..=1, _) => "off".into(),
                (_, true) => "separable".into(),
                (_, false) => "2d".into(),
            },
            upsample: case.upsample,
            shader: case.shader.name().into(),
            outputs: TIMED.names().join(","),
            ms: times.total_ms(&["gbuffer"]),
            gbuffer_ms: passes.iter().find(|(n, _)| n == "gbuffer").map(|p| p.1).unwrap_or(0.0),
            passes,
            rmse: errors.rmse,
            bias: errors.bias,
            p99: errors.p99,
            ssim: errors.ssim,
            rmse_vs_converged: vs_converged,
            rmse_vs_2d,
            gpu_bytes: p.allocated_bytes(),
            fetch_bounds,
            flip,
        })
    }

    /// The interleaved ratios of a scene's comparisons.
    fn scene_ratios(&self, scene: &Scene, all: &[Case], records: &[Record]) -> Result<Vec<ratio::Ratio>, Error> {
        let (gpu, options) = (self.gpu, self.options);
        let (w, h) = (options.width, options.height);
        let pairs = ratio_pairs(options.sweep, all, records);
        let mut ratios = Vec::new();
        for (n, (comparison, a, b, passes)) in pairs.iter().enumerate() {
            let frame =
                |c: &Case, outputs| SceneFrame::sharing(gpu, scene.clone(), c.config(outputs), (w, h), &self.compiled);
            let fa = frame(&a.0, a.1)?;
            // An A / A pair times one pipeline against itself.
            let fb = if a == b { None } else { Some(frame(&b.0, b.1)?) };
            let pair = ratio::Pair {
                name: comparison.clone(),
                a: (&fa, outputs_label(&a.0, a.1)),
                b: (fb.as_ref().unwrap_or(&fa), outputs_label(&b.0, b.1)),
            };
            for r in ratio::measure(gpu, &scene.name, &pair, passes, options.rounds)? {
                eprintln!(
                    "[ratio {}/{}] {} {}: {} ({} against {}, {})",
                    n + 1,
                    pairs.len(),
                    r.scene,
                    r.name,
                    r.spread(),
                    r.b,
                    r.a,
                    r.pass
                );
                ratios.push(r);
            }
        }
        Ok(ratios)
    }
}

/// The GI time of the same mesh at two triangle counts (the dragon's
/// `res2` and `res4` scans, both framed as `ssgi render --scene PATH` frames
/// them), SSAO and SSDO at the paper's settings, interleaved: the GI should
/// not depend on the geometry, only on the pixels.
fn triangles(gpu: &Gpu, options: &Options) -> Result<Results, Error> {
    let assets = crate::scenes::assets_dir();
    let load = |file: &str| Scene::load(&assets.join(file).to_string_lossy());
    let (w, h) = (options.width, options.height);
    let mut ratios = Vec::new();
    for method in [Method::Ssao, Method::Ssdo] {
        let config = paper(method).config(TIMED);
        let frame = |scene| SceneFrame::new(gpu, &DEFAULT_VARIANTS, scene, config, true, w, h);
        let coarse = frame(load("dragon_vrip_res4.obj.gz")?)?;
        let fine = frame(load("dragon_vrip_res2_dedup.obj.gz")?)?;
        let faces = |f: &SceneFrame| format!("{} faces", f.scene.object_faces);
        let pair = ratio::Pair {
            name: format!("{}: more / fewer triangles", method.name()),
            a: (&coarse, faces(&coarse)),
            b: (&fine, faces(&fine)),
        };
        for r in ratio::measure(gpu, "dragon (OBJ)", &pair, &["GI"], options.rounds)? {
            eprintln!("{}: {} ({} against {})", r.name, r.spread(), r.b, r.a);
            ratios.push(r);
        }
    }
    Ok(Results {
        command: String::new(),
        device: gpu.describe(),
        width: w,
        height: h,
        frames: options.frames,
        ground_truth: Vec::new(),
        fetch_rates: Vec::new(),
        records: Vec::new(),
        ratios,
    })
}

/// The comparisons a sweep reports, each as (name, A, B, passes compared):
/// the ratio is B's time over A's.
fn ratio_pairs(sweep: Sweep, cases: &[Case], records: &[Record]) -> Vec<(String, Timed, Timed, Vec<&'static str>)> {
    let mut out = Vec::new();
    let timed = |c: Case| (c, TIMED);
    let gi = || vec!["GI"];
    match sweep {
        Sweep::All => {
            for method in [Method::Ssao, Method::Ssdo] {
                let m = method.name();
                let base = paper(method);
                out.push((format!("{m}: A / A (control)"), timed(base), timed(base), gi()));
                out.push((format!("{m}: full / half resolution"), timed(base), timed(Case { scale: 1, ..base }), gi()));
                out.push((
                    format!("{m}: separate upsample + composite / fused resolve"),
                    timed(base),
                    (base, Outputs::ALL),
                    gi(),
                ));
                let fifty = Case { samples: Samples::Uniform(50), ..base };
                out.push((
                    format!("{m}: generic / specialised at 50 samples"),
                    timed(fifty),
                    timed(Case { shader: Shader::Generic, ..fifty }),
                    vec!["GI", m],
                ));
                if let Some(a) = adaptive_pick(records, method) {
                    out.push((format!("{m}: uniform 50 / adaptive"), timed(a), timed(fifty), gi()));
                }
            }
            out.push(("SSDO / SSAO".into(), timed(paper(Method::Ssao)), timed(paper(Method::Ssdo)), gi()));
        }
        Sweep::Shaders => {
            for pair in
                cases.windows(2).filter(|p| p[0].shader == Shader::Specialised && p[1].shader == Shader::Generic)
            {
                let m = pair[0].method.name();
                out.push((
                    format!("{m}: generic / specialised"),
                    timed(pair[0]),
                    timed(pair[1]),
                    vec!["GI", m, "filter", "resolve"],
                ));
            }
        }
        Sweep::Triangles => {}
        Sweep::Upsampling => {
            for method in [Method::Ssao, Method::Ssdo] {
                let base = paper(method);
                for upsample in [2, 5] {
                    out.push((
                        format!("{}: {upsample}x{upsample} / 3x3 upsampling", method.name()),
                        timed(base),
                        timed(Case { upsample, ..base }),
                        vec!["GI", "resolve"],
                    ));
                }
            }
        }
        Sweep::Filters => {
            for pair in cases.windows(2).filter(|p| !p[0].separable && p[1].separable && p[0].filter == p[1].filter) {
                out.push((
                    format!("{}: 2D / separable filter", pair[0].method.name()),
                    timed(pair[1]),
                    timed(pair[0]),
                    vec!["GI", "filter"],
                ));
            }
        }
    }
    out
}

/// The adaptive configuration to time against uniform 50 at the paper's
/// settings: the fastest whose sampling error (RMSE against the converged
/// result) is at most uniform 50's, else the one with the least.
fn adaptive_pick(records: &[Record], method: Method) -> Option<Case> {
    let m = method.name();
    let uniform50 = records.iter().find(|r| {
        r.method == m
            && r.samples == SampleCount::Uniform(50)
            && r.scale == 2
            && r.filter == 7
            && r.shader == "specialised"
    })?;
    let adaptive: Vec<&Record> = records.iter().filter(|r| r.method == m && r.budget.is_some()).collect();
    let pick = adaptive
        .iter()
        .filter(|r| r.rmse_vs_converged <= uniform50.rmse_vs_converged)
        .min_by(|a, b| a.ms.total_cmp(&b.ms))
        .or_else(|| adaptive.iter().min_by(|a, b| a.rmse_vs_converged.total_cmp(&b.rmse_vs_converged)))?;
    Case::of(pick)
}
