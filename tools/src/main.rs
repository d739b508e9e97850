//! The `ssgi` command: render the paper's scenes (or any OBJ) through the
//! public API, and list or emit the generated shader variants.

use clap::{Args, Parser, Subcommand};
use ssgi::{Adaptive, Config, Gpu, Method, SampleSet, Samples};
use ssgi_tools::emit::Format;
use ssgi_tools::frame::{CameraPath, SceneFrame};
use ssgi_tools::output;
use ssgi_tools::scenes::Scene;
use ssgi_tools::snapshot::Run;
use ssgi_tools::{Error, DEFAULT_VARIANTS};
use std::path::{Path, PathBuf};

#[derive(Parser)]
#[command(name = "ssgi", about = "Screen-space global illumination (SSAO, SSDO) on wgpu", version)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene with GI and write the buffers, images and a summary.
    Render(RenderArgs),
    /// List or emit the generated shader variants.
    #[command(subcommand)]
    Variants(VariantsCommand),
    /// Sweep configurations per scene: GI time against error to a ray-traced ground truth.
    Bench(BenchArgs),
    /// Pick the most accurate configuration within a time budget, from a sweep.
    Tune(TuneArgs),
    /// Open a window on a scene: orbit it, switch every option with keys,
    /// see each pass's time and every buffer.
    View(ViewArgs),
}

#[derive(Args)]
struct BenchArgs {
    /// A reduced sweep (two scenes, 160x120, 64-ray ground truth) that runs
    /// in about a minute; with --estimators: cornell at 96x72, two
    /// thicknesses and two biases.
    #[arg(long)]
    quick: bool,
    /// Only the filter comparison: every kernel as two separable passes and as one 2D pass.
    #[arg(long, conflicts_with = "shaders")]
    filters: bool,
    /// Only the shader comparison: specialised against generic at every
    /// sample count, filter kernel and scale.
    #[arg(long, conflicts_with = "triangles")]
    shaders: bool,
    /// Only the GI time against the triangle count: the dragon at 201,031
    /// and 11,102 faces, interleaved.
    #[arg(long, conflicts_with = "filters")]
    triangles: bool,
    /// Only the upsampling kernels (2x2 bilinear footprint, 3x3, 5x5) at the
    /// paper's settings, judged against the truth and timed side by side.
    #[arg(long, conflicts_with_all = ["filters", "shaders", "triangles"])]
    upsampling: bool,
    #[arg(long, default_value = "bench/out")]
    out: PathBuf,
    /// Scenes to sweep (default: all four; --quick: cornell, boxes).
    #[arg(long, value_delimiter = ',')]
    scenes: Option<Vec<String>>,
    /// Frame size (default 1024x768; --quick: 160x120).
    #[arg(long, value_parser = ssgi::config::parse_size)]
    size: Option<(u32, u32)>,
    /// Rays per pixel of the ground truth (default 1024; --quick: 64; --estimators: 2048;
    /// --temporal: 256, at one pixel in 4 × 4, 0 for none).
    #[arg(long, allow_negative_numbers = true)]
    gt_samples: Option<u32>,
    /// Where ground truths are cached, keyed by everything they depend on.
    #[arg(long, default_value = "bench/cache")]
    cache: PathBuf,
    /// Run nothing: rewrite results.md and the charts in --out from its results.json.
    #[arg(long)]
    report: bool,
    /// Only temporal accumulation: 10 samples a frame against uniform 10, 20
    /// and 50, frame by frame on a still camera and orbits, each frame judged
    /// against the converged result, a ray-traced truth and for flicker
    /// (default --out bench/lavapipe-temporal is not implied: pass it).
    #[arg(long, conflicts_with_all = ["filters", "shaders", "triangles", "quick"])]
    temporal: bool,
    /// --temporal: frames of each orbit (default 20).
    #[arg(long, allow_negative_numbers = true)]
    orbit_frames: Option<u32>,
    /// --temporal: the orbits, degrees each turns a frame (default 0.25,1,3).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    orbit_degrees: Vec<f32>,
    /// --temporal: the accumulation's view angles compared, degrees, `inf`
    /// for no limit; the first is timed and judged (default: the library's
    /// default, then inf).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    view_angles: Vec<f32>,
    /// --temporal: the accumulation's longest history, frames.
    #[arg(long, default_value_t = ssgi::Temporal::default().max_history, allow_negative_numbers = true)]
    max_history: u32,
    /// --temporal: the temporal gradient's gain, 0 (off) to 64.
    #[arg(long, default_value_t = ssgi::Temporal::default().gradient, allow_negative_numbers = true)]
    gradient: f32,
    /// --temporal: the errors alone, no timing.
    #[arg(long)]
    errors_only: bool,
    /// Only the in-app resolve: the app's lighting pass with ssgi's function
    /// against the same pass without GI (the unoccluded environment; a flat
    /// ambient beside), beside the standalone resolve and both paths' GI,
    /// interleaved (default: the dragon at 1024x768; --quick: cornell at
    /// 160x120; pass --out).
    #[arg(long, conflicts_with_all = ["filters", "shaders", "triangles", "temporal", "estimators"])]
    in_app: bool,
    /// Only the occlusion estimators: point, thickness, reach, march and bitmask, their
    /// thickness and bias swept at the converged configuration against the
    /// ray-traced truth, the default chosen by the error, timed against
    /// point (default size 512x384; pass --out).
    #[arg(long, conflicts_with_all = ["filters", "shaders", "triangles", "temporal"])]
    estimators: bool,
    /// One scene to sweep: a name or any .obj / .obj.gz file, framed as
    /// `ssgi render --scene` frames it (same as --scenes with one entry).
    #[arg(long, conflicts_with = "scenes")]
    scene: Option<String>,
    /// Only bent normals: their angular error to the ray-traced truth's per
    /// scene, beside the plain normal's, and their cost against the
    /// occlusion alone, interleaved (default 512x384, the cost on the dragon
    /// at 1024x768; --quick: cornell at 96x72; pass --out).
    #[arg(long, conflicts_with_all = ["filters", "shaders", "triangles", "temporal", "estimators", "in_app"])]
    bent_normals: bool,
    /// Only the back-face layer and march's step count: each estimator that
    /// assumes a thickness (march at 2, 4 and 8 steps; the bitmask also at
    /// Bevy's settings) with and without the layer against the ray-traced
    /// truth (converged and at the paper's
    /// settings), its occlusion pass and GI against march's default and the
    /// extra raster, interleaved (default: the four scenes and the held-out
    /// CornellBox-Original.obj at 512x384; --quick: cornell at 96x72; pass --out).
    #[arg(long, conflicts_with_all = ["filters", "shaders", "triangles", "temporal", "estimators", "in_app", "bent_normals"])]
    back_faces: bool,
    /// --estimators: stand an OBJ scene on a ground plane.
    #[arg(long)]
    floor: bool,
    /// --estimators: on this scene also trace a truth of 4x the rays from
    /// independent ones, and measure the truth's real noise against it.
    #[arg(long)]
    truth_check: Option<String>,
}

#[derive(Args)]
struct TuneArgs {
    #[arg(long)]
    scene: String,
    /// GI time budget, ms.
    #[arg(long, allow_negative_numbers = true)]
    budget_ms: f64,
    /// A sweep's results.json; when it does not exist, that scene is swept now.
    #[arg(long, default_value = "bench/lavapipe/results.json")]
    results: PathBuf,
    /// Write the chosen configuration's variants here (all five formats).
    #[arg(long)]
    emit: Option<PathBuf>,
}

#[derive(Subcommand)]
enum VariantsCommand {
    /// Print key, pass and WGSL size of every variant.
    List,
    /// Write every variant through naga's back ends as NAME.EXT files.
    Emit {
        #[arg(long)]
        out: PathBuf,
        /// Comma-separated: wgsl, spv, msl, hlsl, glsl.
        #[arg(long, default_value = "wgsl,spv,msl,hlsl,glsl", value_delimiter = ',')]
        format: Vec<Format>,
    },
}

#[derive(Args)]
struct RenderArgs {
    #[command(flatten)]
    frame: FrameArgs,
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Print per-pass wall times (median of 20 frames after warm-up; the
    /// first, compiling dispatch separately).
    #[arg(long)]
    timings: bool,
    /// Frames to render along --camera-path; the files are the last frame's,
    /// summary.json has every frame's figures, contact_sheet.png a few frames.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    frames: u32,
    /// `static`, or `orbit` (about the scene's centre, --orbit-degrees a frame).
    #[arg(long, default_value = "static", value_parser = str::parse::<CameraPath>)]
    camera_path: CameraPath,
    /// Degrees the orbit turns each frame.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    orbit_degrees: f32,
}

#[derive(Args)]
struct ViewArgs {
    /// The scene, the window's size and the configuration the viewer starts
    /// with (its keys change it).
    #[command(flatten)]
    frame: FrameArgs,
    /// Replay this file's input (keys, orbit steps, waits, resizes,
    /// screenshots), then exit; see `ssgi_tools::viewer::script`.
    #[arg(long)]
    script: Option<PathBuf>,
    /// Where screenshots go (a folder a screenshot, with the files of `ssgi render`).
    #[arg(long, default_value = "out/view")]
    out: PathBuf,
}

/// What `ssgi render` and `ssgi view` both take: the scene, the frame size
/// and the GI configuration.
#[derive(Args)]
struct FrameArgs {
    /// dragon, buddha, cornell, boxes, cornell-moving (its short block
    /// slides), or a path to an .obj / .obj.gz file.
    #[arg(long, default_value = "dragon")]
    scene: String,
    /// Frame (or window) size, WIDTHxHEIGHT, physical pixels.
    #[arg(long, default_value = "1024x768", value_parser = ssgi::config::parse_size)]
    size: (u32, u32),
    #[command(flatten)]
    config: ConfigArgs,
}

/// The GI configuration, as `ssgi render` and `ssgi view` take it.
#[derive(Args)]
struct ConfigArgs {
    /// ssao, ssdo, or none (no GI).
    #[arg(long, default_value = "ssdo", value_parser = str::parse::<Method>)]
    method: Method,
    /// Samples per pixel: 10, 20, 30, 40 or 50, or `adaptive` (per tile,
    /// from the importance map; see --budget and --counts).
    #[arg(long, default_value = "10")]
    samples: String,
    /// Adaptive: target mean samples per pixel over the tiles that show geometry.
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
    budget: f32,
    /// Adaptive: the sample counts tiles may get.
    #[arg(long, default_value = "10,20,30,40,50", value_delimiter = ',')]
    counts: Vec<u32>,
    /// Resolution divisor of the GI passes: 1, 2 or 4.
    #[arg(long, default_value_t = 2, allow_negative_numbers = true)]
    scale: u32,
    /// Bilateral filter kernel: 1 (off), 3, 5, 7 or 9.
    #[arg(long, default_value_t = 7, allow_negative_numbers = true)]
    filter: u32,
    /// Joint bilateral upsampling kernel: 2 (the bilinear footprint), 3 or 5.
    #[arg(long, default_value_t = 3, allow_negative_numbers = true)]
    upsample: u32,
    /// Run the bilateral filter as one 2D pass instead of two separable ones.
    #[arg(long)]
    filter_2d: bool,
    /// World-space GI radius (default: the scene's).
    #[arg(long, allow_negative_numbers = true)]
    radius: Option<f32>,
    /// How a sample counts as blocked: point (the paper's), thickness, reach,
    /// march or bitmask (see docs/estimators.md).
    #[arg(long, default_value_t = Config::default().estimator, value_parser = str::parse::<ssgi::Estimator>)]
    estimator: ssgi::Estimator,
    /// Thickness assumed behind the depth buffer by the thickness, march and
    /// bitmask estimators, a fraction of the radius, (0, 64].
    #[arg(long, default_value_t = Config::default().thickness, allow_negative_numbers = true)]
    thickness: f32,
    /// The march estimator's steps per radius along each sample's segment:
    /// 2, 4 or 8 (more find thinner occluders, at more depth fetches).
    #[arg(long, default_value_t = Config::default().march_steps)]
    march_steps: u32,
    /// The bitmask estimator's steps on either side of the pixel along each
    /// slice: 2, 3 or 6 (fewer march more slices at the same sample count;
    /// 2 and 3 are Bevy's).
    #[arg(long, default_value_t = Config::default().bitmask_steps)]
    bitmask_steps: u32,
    /// Draw the back-face layer (the scene again, front faces culled) and
    /// take each occluder's own thickness from it where it shows the
    /// occluder's back (thickness, march and bitmask estimators).
    #[arg(long)]
    back_faces: bool,
    /// Depth bias, a fraction of the radius, [0, 1).
    #[arg(long, default_value_t = Config::default().bias, allow_negative_numbers = true)]
    bias: f32,
    /// Tile edge at the compute resolution: 8 or 16.
    #[arg(long, default_value_t = 8, allow_negative_numbers = true)]
    tile_size: u32,
    /// `specialised` (the generated variant of each pass) or `generic` (one
    /// variant per pass reading samples, kernels and scale from a uniform,
    /// for comparison; uniform sampling only).
    #[arg(long, default_value = "specialised", value_parser = str::parse::<ssgi::Shader>)]
    shader: ssgi::Shader,
    /// Most MiB of GPU memory the GI pipeline may allocate (default: no
    /// budget; on a CPU adapter the host's available memory).
    #[arg(long, allow_negative_numbers = true)]
    memory_budget_mib: Option<u64>,
    /// The full-resolution outputs to compute, a comma list of `final`,
    /// `occlusion`, `bounce`, `ambient`, `bent_normals` (bent_normals.png
    /// and .exr; Halton estimators, no temporal): `--outputs final` runs the fused
    /// resolve (upsampling and composite in one pass) and writes final.png
    /// alone of the GI images; `--outputs ambient` the in-app resolve (ssgi
    /// up to the compute resolution, then the tools' own lighting pass with
    /// ssgi's module: final.png, or final_app.png beside `final`).
    #[arg(long, default_value = "final,occlusion,bounce", value_parser = str::parse::<ssgi::Outputs>)]
    outputs: ssgi::Outputs,
    /// Temporal accumulation: `on` or `off` (default: on with more than one
    /// frame, except with the bitmask estimator, which has no temporal subsets).
    #[arg(long)]
    temporal: Option<OnOff>,
    /// Temporal accumulation: longest history in frames, 1 to 255.
    #[arg(long, default_value_t = ssgi::Temporal::default().max_history, allow_negative_numbers = true)]
    max_history: u32,
    /// Temporal accumulation: the view angle a history may span, degrees
    /// (`inf`: no limit); a point whose view turned by θ a frame keeps at
    /// most view-angle / θ frames.
    #[arg(long, default_value_t = ssgi::Temporal::default().view_angle, allow_negative_numbers = true)]
    view_angle: f32,
    /// Temporal accumulation: the temporal gradient's gain, 0 (off) to 64:
    /// where the previous frame's samples, re-evaluated, changed by a share
    /// c, a history keeps 1 / (gain · c) frames, at least 2.
    #[arg(long, default_value_t = ssgi::Temporal::default().gradient, allow_negative_numbers = true)]
    gradient: f32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum OnOff {
    On,
    Off,
}

impl std::str::FromStr for OnOff {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "on" => Ok(OnOff::On),
            "off" => Ok(OnOff::Off),
            _ => Err(format!("`{s}`: expected on or off")),
        }
    }
}

fn main() {
    // With no arguments: `ssgi render` at the paper's settings.
    let command = Cli::parse().command.or_else(|| Cli::parse_from(["ssgi", "render"]).command);
    let result = match command {
        None => Ok(()),
        Some(Command::Render(args)) => render(&args),
        Some(Command::Variants(VariantsCommand::List)) => {
            list_variants();
            Ok(())
        }
        Some(Command::Variants(VariantsCommand::Emit { out, format })) => emit_variants(&out, &format),
        Some(Command::Bench(args)) => run_bench(&args),
        Some(Command::Tune(args)) => run_tune(&args),
        Some(Command::View(args)) => view(&args),
    };
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn list_variants() {
    let width = DEFAULT_VARIANTS.variants.iter().map(|v| v.name.len()).max().unwrap_or(0).max(3);
    println!("{:<width$} {:<11} {:>10}", "key", "pass", "wgsl bytes");
    for v in DEFAULT_VARIANTS.variants {
        println!("{:<width$} {:<11} {:>10}", v.name, v.key.pass().name(), v.wgsl.len());
    }
    println!("{} variants", DEFAULT_VARIANTS.variants.len());
}

fn emit_variants(out: &Path, formats: &[Format]) -> Result<(), Error> {
    let written = emit(DEFAULT_VARIANTS.variants.iter(), out, formats)?;
    println!(
        "wrote {written} files ({} variants x {} formats, the in-app modules as WGSL alone) to {}",
        DEFAULT_VARIANTS.variants.len(),
        formats.len(),
        out.display()
    );
    Ok(())
}

/// Writes `<key>.<ext>` for each variant and format; returns the file count.
fn emit<'a>(
    variants: impl Iterator<Item = &'a ssgi::registry::Variant>,
    out: &Path,
    formats: &[Format],
) -> Result<usize, Error> {
    std::fs::create_dir_all(out).map_err(|source| Error::Io { path: out.to_path_buf(), source })?;
    let mut written = 0;
    for v in variants {
        // An in-app module is WGSL for the app's own shader: it has no entry point to translate.
        let module = v.stage == ssgi::registry::Stage::Module;
        let parsed = ssgi_tools::emit::Parsed::new(v)?;
        for &f in formats.iter().filter(|&&f| !module || f == Format::Wgsl) {
            let bytes = parsed.write(f)?;
            let path = out.join(format!("{}.{}", v.name, f.ext()));
            output::write_atomic(&path, |tmp| std::fs::write(tmp, &bytes).map_err(|e| e.to_string()))?;
            written += 1;
        }
    }
    Ok(written)
}

fn run_bench(args: &BenchArgs) -> Result<(), Error> {
    use ssgi_tools::bench::{self, back_faces, bent_normals, estimators, in_app, run_or_report, temporal};
    if args.temporal {
        run_or_report(&args.out, args.report, || {
            let mut options = temporal::Options::full();
            args.scenes_and_size(&mut options.scenes, (&mut options.width, &mut options.height));
            options.orbit_frames = args.orbit_frames.unwrap_or(options.orbit_frames);
            options.truth_rays = args.gt_samples.unwrap_or(options.truth_rays);
            options.cache = args.cache.clone();
            if let Some(&bad) = args.orbit_degrees.iter().find(|d| !(d.is_finite() && d.abs() <= 180.0)) {
                return Err(Error::invalid("orbit-degrees", bad, "finite turns a frame, in [-180, 180] degrees"));
            }
            if let Some(&bad) = args.view_angles.iter().find(|a| a.is_nan() || **a <= 0.0) {
                return Err(Error::invalid("view-angles", bad, "degrees > 0, or inf for no limit"));
            }
            if !args.orbit_degrees.is_empty() {
                options.orbit_degrees = args.orbit_degrees.clone();
            }
            if !args.view_angles.is_empty() {
                options.view_angles = args.view_angles.clone();
            }
            options.temporal.max_history = args.max_history;
            options.temporal.gradient = args.gradient;
            if args.errors_only {
                options.rounds = 0;
            }
            temporal::run(&Gpu::new()?, &options)
        })?;
        return Ok(());
    }
    if args.in_app {
        run_or_report(&args.out, args.report, || {
            let mut options = if args.quick { in_app::Options::quick() } else { in_app::Options::full() };
            args.scenes_and_size(&mut options.scenes, (&mut options.width, &mut options.height));
            in_app::run(&Gpu::new()?, &options)
        })?;
        return Ok(());
    }
    if args.bent_normals {
        run_or_report(&args.out, args.report, || {
            let cache = args.cache.clone();
            let mut options =
                if args.quick { bent_normals::Options::quick(cache) } else { bent_normals::Options::full(cache) };
            args.scenes_and_size(&mut options.scenes, (&mut options.width, &mut options.height));
            if let Some(n) = args.gt_samples {
                options.gt_samples = n;
            }
            bent_normals::run(&Gpu::new()?, &options)
        })?;
        return Ok(());
    }
    if args.back_faces {
        run_or_report(&args.out, args.report, || {
            let cache = args.cache.clone();
            let mut options =
                if args.quick { back_faces::Options::quick(cache) } else { back_faces::Options::full(cache) };
            args.scenes_and_size(&mut options.scenes, (&mut options.width, &mut options.height));
            if let Some(n) = args.gt_samples {
                options.gt_samples = n;
            }
            back_faces::run(&Gpu::new()?, &options)
        })?;
        return Ok(());
    }
    if args.estimators {
        run_or_report(&args.out, args.report, || {
            let mut options = if args.quick {
                estimators::Options::quick(args.cache.clone())
            } else {
                estimators::Options::full(args.cache.clone())
            };
            args.scenes_and_size(&mut options.scenes, (&mut options.width, &mut options.height));
            if let Some(n) = args.gt_samples {
                options.gt_samples = n;
            }
            (options.floor, options.truth_check) = (args.floor, args.truth_check.clone());
            estimators::run(&Gpu::new()?, &options)
        })?;
        return Ok(());
    }
    run_or_report(&args.out, args.report, || {
        let mut options = if args.quick {
            bench::Options::quick(args.cache.clone())
        } else {
            bench::Options::full(args.cache.clone())
        };
        options.sweep = match (args.filters, args.shaders, args.triangles, args.upsampling) {
            (true, ..) => bench::Sweep::Filters,
            (_, true, ..) => bench::Sweep::Shaders,
            (_, _, true, _) => bench::Sweep::Triangles,
            (.., true) => bench::Sweep::Upsampling,
            _ => bench::Sweep::All,
        };
        args.scenes_and_size(&mut options.scenes, (&mut options.width, &mut options.height));
        if let Some(n) = args.gt_samples {
            options.gt_samples = n;
        }
        options.images = Some(args.out.clone());
        bench::run(&Gpu::new()?, &options)
    })?;
    Ok(())
}

impl BenchArgs {
    /// The scenes asked for: `--scene`, or `--scenes`.
    fn scene_list(&self) -> Option<Vec<String>> {
        self.scene.clone().map(|s| vec![s]).or_else(|| self.scenes.clone())
    }

    /// `--scene` / `--scenes` and `--size` over an experiment's defaults.
    fn scenes_and_size(&self, scenes: &mut Vec<String>, (width, height): (&mut u32, &mut u32)) {
        if let Some(s) = self.scene_list() {
            *scenes = s;
        }
        if let Some((w, h)) = self.size {
            (*width, *height) = (w, h);
        }
    }
}

fn run_tune(args: &TuneArgs) -> Result<(), Error> {
    let results: ssgi_tools::bench::Results = match std::fs::read(&args.results) {
        Ok(bytes) => serde_json::from_slice(&bytes)
            .map_err(|e| Error::Output { path: args.results.clone(), message: format!("not a results.json: {e}") })?,
        Err(_) => {
            eprintln!("{} not found: sweeping {} now", args.results.display(), args.scene);
            let mut options = ssgi_tools::bench::Options::full("bench/cache".into());
            options.scenes = vec![args.scene.clone()];
            ssgi_tools::bench::run(&Gpu::new()?, &options)?
        }
    };
    if !results.records.iter().any(|r| r.scene == args.scene) {
        return Err(Error::UnknownScene(format!("{} (not in {})", args.scene, args.results.display())));
    }
    let Some(best) = ssgi_tools::bench::tune(&results, &args.scene, args.budget_ms) else {
        let fastest = results.records.iter().filter(|r| r.scene == args.scene).map(|r| r.ms).fold(f64::MAX, f64::min);
        return Err(Error::invalid(
            "budget-ms",
            args.budget_ms,
            format!("at least {fastest:.2} ms, the fastest configuration of {} on {}", args.scene, results.device),
        ));
    };
    println!(
        "{}: {} {} samples, scale 1/{}, filter {}, upsample {}: {:.2} ms, RMSE {:.4} (on {})",
        args.scene,
        best.method,
        best.samples,
        best.scale,
        best.filter,
        best.upsample,
        best.ms,
        best.rmse,
        results.device
    );
    let config = ssgi_tools::bench::config_for(best)?;
    println!("{}", ssgi_tools::describe::grid(&config));
    if let Some(dir) = &args.emit {
        // The plan names the variants; no device needed.
        let plan = ssgi::passes::Plan::new(&DEFAULT_VARIANTS, &config)?;
        let variants: Vec<_> = plan.passes().iter().map(|p| p.variant).collect();
        let n = emit(variants.iter().copied(), dir, &Format::ALL)?;
        println!("wrote {n} files ({} variants x 5 formats) to {}", variants.len(), dir.display());
    }
    Ok(())
}

impl ConfigArgs {
    /// The configuration; temporal accumulation is `temporal_default` unless asked.
    fn config(&self, temporal_default: OnOff) -> Result<Config, Error> {
        let samples = match self.samples.as_str() {
            "adaptive" => Samples::Adaptive(Adaptive {
                counts: SampleSet::new(&self.counts)?,
                budget: self.budget,
                ..Adaptive::default()
            }),
            n => Samples::Uniform(
                n.parse().map_err(|_| Error::invalid("samples", n, "10, 20, 30, 40, 50 or `adaptive`"))?,
            ),
        };
        Ok(Config {
            method: self.method,
            samples,
            radius: self.radius.unwrap_or(1.0),
            estimator: self.estimator,
            thickness: self.thickness,
            march_steps: self.march_steps,
            bitmask_steps: self.bitmask_steps,
            back_faces: self.back_faces,
            bias: self.bias,
            scale: self.scale,
            tile_size: self.tile_size,
            filter_kernel: self.filter,
            upsample_kernel: self.upsample,
            filter_2d: self.filter_2d,
            memory_budget: self.memory_budget_mib.map(|m| m << 20),
            shader: self.shader,
            outputs: self.outputs,
            // Unasked, off with an estimator that has no Halton set to take subsets of.
            temporal: match self.temporal.unwrap_or(if self.estimator.uses_halton_set() {
                temporal_default
            } else {
                OnOff::Off
            }) {
                OnOff::On => Some(ssgi::Temporal {
                    max_history: self.max_history,
                    view_angle: self.view_angle,
                    gradient: self.gradient,
                    ..ssgi::Temporal::default()
                }),
                OnOff::Off => None,
            },
            ..Config::default()
        })
    }
}

fn render(args: &RenderArgs) -> Result<(), Error> {
    let (width, height) = args.frame.size;
    let mut config = args.frame.config.config(if args.frames > 1 { OnOff::On } else { OnOff::Off })?;
    if args.frames == 0 {
        return Err(Error::invalid("frames", 0, "at least 1"));
    }
    // Checked before anything is rendered: a NaN orbit would render frames of nothing.
    if !(args.orbit_degrees.is_finite() && args.orbit_degrees.abs() <= 180.0) {
        return Err(Error::invalid(
            "orbit-degrees",
            args.orbit_degrees,
            "a finite turn a frame, in [-180, 180] degrees",
        ));
    }
    let gpu = Gpu::new()?;
    let scene = Scene::load(&args.frame.scene)?;
    config.temporal = config.temporal.map(|t| scene.temporal(t));
    let mut frame =
        SceneFrame::new(&gpu, &DEFAULT_VARIANTS, scene, config, args.frame.config.radius.is_none(), width, height)?;
    // The read-back below holds up to 24 f32s a pixel at once (the G-buffer's
    // depth, distance, normals and direct light, then an output and its EXR
    // copy); on a CPU adapter the device's textures share the host's memory.
    let device_in_host = if ssgi::memory::in_host_memory(&gpu.device) {
        frame.pipeline.allocated_bytes() + ssgi_tools::scenes::GBuffer::bytes(width, height)
    } else {
        0
    };
    let readback = 24 * 4 * u64::from(width) * u64::from(height);
    ssgi::memory::check_host("the render's read-back", (width, height), readback, device_in_host)?;
    // Timing renders the frame too; its first run is the cold one (pipeline compiles).
    let timings = if args.timings {
        let mut raster = |e: &mut wgpu::CommandEncoder| frame.renderer.encode(e, &frame.camera);
        let t = ssgi_tools::timing::time_passes(&gpu, &frame.pipeline, &frame.inputs(), Some(&mut raster), 3, 20)?;
        print!("{t}");
        // The sequence below starts its own history.
        frame.pipeline.reset_history();
        Some(t)
    } else {
        frame.warm_up(&gpu)?;
        None
    };
    let path = args.camera_path.with_degrees(args.orbit_degrees);
    let (figures, sheet) = frame.run_path(&gpu, path, args.frames, (width, height))?;

    let reproduce = (args.camera_path == CameraPath::Static && args.frames == 1).then(|| {
        ssgi_tools::describe::render_args(
            &args.frame.scene,
            frame.pipeline.config(),
            (width, height),
            frame.scene.radius,
        )
    });
    let run = Run { timings, camera_path: path.to_string(), frames: figures, reproduce };
    let summary = ssgi_tools::snapshot::write(&gpu, &frame, &args.out, run)?;
    if args.frames > 1 {
        output::write_contact_sheet(&args.out.join("contact_sheet.png"), &sheet)?;
    }
    println!(
        "rendered {} ({} faces) with {} at {}x{} into {}",
        summary.scene,
        summary.faces,
        summary.variants.join(" + "),
        width,
        height,
        args.out.display()
    );
    Ok(())
}

fn view(args: &ViewArgs) -> Result<(), Error> {
    let config = args.frame.config.config(OnOff::Off)?;
    let options = ssgi_tools::viewer::Options {
        scene: args.frame.scene.clone(),
        config,
        scene_radius: args.frame.config.radius.is_none(),
        size: args.frame.size,
        script: args.script.clone(),
        out: args.out.clone(),
    };
    ssgi_tools::viewer::run(options)
}
