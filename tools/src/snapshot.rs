//! The files of one rendered frame, as `ssgi render` writes them and the
//! viewer's screenshot key writes them: the G-buffer's and the GI's images
//! (PNG, the occlusion also EXR), the adaptive maps, and summary.json.

use crate::frame::{read_adaptive, AdaptiveFrame, FrameFigures, SceneFrame};
use crate::output::{self, Stats, PREVIEW_EXPOSURE as EXPOSURE};
use crate::timing::PassTimes;
use crate::Error;
use ssgi::{Config, Gpu, Pipeline, Samples};
use std::path::Path;

/// What the run that rendered the frame adds to its summary.
#[derive(Default)]
pub struct Run {
    pub timings: Option<PassTimes>,
    pub camera_path: String,
    /// Every frame's figures, in order (the files are the last frame's).
    pub frames: Vec<FrameFigures>,
    /// The `ssgi render` command that renders the same frame (none where
    /// the camera is not the scene's).
    pub reproduce: Option<String>,
}

/// summary.json.
#[derive(serde::Serialize)]
pub struct Summary {
    pub scene: String,
    pub faces: usize,
    pub object_faces: usize,
    pub mesh: crate::scenes::LoadReport,
    pub size: [u32; 2],
    pub compute_size: [u32; 2],
    pub device: String,
    pub config: Config,
    /// What `--outputs` asked for.
    pub outputs: Vec<&'static str>,
    pub passes: Vec<&'static str>,
    pub variants: Vec<&'static str>,
    pub adaptive: Option<AdaptiveFrame>,
    pub gpu_bytes_allocated: u64,
    pub buffers: Vec<(&'static str, Stats)>,
    pub timings: Option<PassTimes>,
    pub camera_path: String,
    pub frames: Vec<FrameFigures>,
    pub reproduce: Option<String>,
}

/// Reads `frame`'s buffers back and writes its files and summary.json into `out`.
pub fn write(gpu: &Gpu, frame: &SceneFrame, out: &Path, run: Run) -> Result<Summary, Error> {
    std::fs::create_dir_all(out).map_err(|source| Error::Io { path: out.to_path_buf(), source })?;
    let g = &frame.renderer.gbuffer;
    let pipeline = &frame.pipeline;
    let (width, height) = pipeline.size();
    let n = (width * height) as usize;
    let mut buffers = Vec::new();

    let depth = gpu.read_texture(&g.depth)?;
    let normals = gpu.read_texture(&g.normals)?;
    let direct = gpu.read_texture(&g.direct)?;
    buffers.push(("depth", Stats::of(&depth)));
    buffers.push(("normals", Stats::of(&normals)));
    buffers.push(("direct", Stats::of(&direct)));

    let far = frame.camera.far_depth();
    let (lx, ly) = frame.camera.depth_linearization();
    let dist: Vec<f32> = depth.iter().map(|&d| if d == far { f32::NAN } else { 1.0 / (lx * d + ly) }).collect();
    let covered = Stats::of(&dist);
    let range = (covered.max - covered.min).max(1e-12);
    output::write_png_gray(&out.join("depth.png"), width, height, |i| {
        if dist[i].is_nan() {
            1.0
        } else {
            (dist[i] - covered.min) / range
        }
    })?;
    output::write_png_rgb(&out.join("normals.png"), width, height, |i| {
        std::array::from_fn(|c| normals[4 * i + c] * 0.5 + 0.5)
    })?;
    output::write_png_rgb(&out.join("direct.png"), width, height, |i| {
        std::array::from_fn(|c| output::tonemap(direct[4 * i + c], EXPOSURE))
    })?;

    if let Some((vectors, _, _)) = &g.motion {
        // rg: uv now minus uv last frame (b: the view distance then).
        let data = gpu.read_texture(vectors)?;
        let uv: Vec<f32> = data.chunks_exact(4).flat_map(|v| [v[0], v[1]]).collect();
        buffers.push(("motion", Stats::of(&uv)));
        output::write_png_rgb(&out.join("motion.png"), width, height, |i| {
            output::motion_colour([uv[2 * i], uv[2 * i + 1]])
        })?;
    }
    if let Some(occlusion) = pipeline.occlusion() {
        let data = gpu.read_texture(occlusion)?;
        buffers.push(("occlusion", Stats::of(&data)));
        let channels = data.len() / n;
        // SSAO: the visibility (r; packed with the bent normal, rgba); SSDO:
        // the open fraction of directions (alpha).
        let ssao = pipeline.config().method == ssgi::Method::Ssao;
        let visibility = |i: usize| if ssao { data[channels * i] } else { data[4 * i + 3] };
        output::write_png_gray(&out.join("occlusion.png"), width, height, visibility)?;
        let rgba: Vec<f32> = if ssao {
            (0..n).flat_map(|i| [visibility(i), visibility(i), visibility(i), 1.0]).collect()
        } else {
            data.clone()
        };
        output::write_exr(&out.join("occlusion.exr"), width, height, rgba)?;
    }
    if let Some(bounce) = pipeline.bounce() {
        let data = gpu.read_texture(bounce)?;
        buffers.push(("bounce", Stats::of(&data)));
        output::write_png_rgb(&out.join("bounce.png"), width, height, |i| {
            std::array::from_fn(|c| output::tonemap(data[4 * i + c], 4.0 * EXPOSURE))
        })?;
    }
    if let Some(bent) = pipeline.bent_normals() {
        let data = gpu.read_texture(bent)?;
        buffers.push(("bent_normals", Stats::of(&data)));
        // The PNG shows the direction as normals.png shows normals (grey
        // where it is 0: the background, and wherever every sample is
        // blocked), as the viewer does; the EXR holds the mean vector in rgb.
        output::write_png_rgb(&out.join("bent_normals.png"), width, height, |i| {
            bent_direction(bent_vector(&data, i), [0.0; 3]).map(|c| c * 0.5 + 0.5)
        })?;
        let rgba = (0..n).flat_map(|i| bent_vector(&data, i).into_iter().chain([1.0])).collect();
        output::write_exr(&out.join("bent_normals.exr"), width, height, rgba)?;
    }
    if let Some(lighting) = pipeline.lighting() {
        let data = gpu.read_texture(lighting)?;
        buffers.push(("lighting", Stats::of(&data)));
        output::write_png_rgb(&out.join("final.png"), width, height, |i| {
            std::array::from_fn(|c| output::tonemap(data[4 * i + c], EXPOSURE))
        })?;
    }

    // The in-app resolve's image: the app's own lighting pass (tools/src/lighting),
    // run here for a frame whose owner (the viewer) lights in its display pass.
    // It is final.png, unless ssgi's own lighting was asked for beside it.
    if let Some(lighting) = frame.app_lighting() {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        frame.encode_app_lighting(gpu, &mut encoder)?;
        gpu.queue.submit([encoder.finish()]);
        let data = gpu.read_texture(lighting)?;
        buffers.push(("app_lighting", Stats::of(&data)));
        let name = if pipeline.lighting().is_some() { "final_app.png" } else { "final.png" };
        output::write_png_rgb(&out.join(name), width, height, |i| {
            std::array::from_fn(|c| output::tonemap(data[4 * i + c], EXPOSURE))
        })?;
    }

    let adaptive = match pipeline.config().samples {
        Samples::Adaptive(_) => Some(write_adaptive_maps(gpu, pipeline, out)?),
        Samples::Uniform(_) => None,
    };

    let summary = Summary {
        scene: frame.scene.name.clone(),
        faces: frame.scene.mesh.triangle_count(),
        object_faces: frame.scene.object_faces,
        mesh: frame.scene.mesh.report.clone(),
        size: [width, height],
        compute_size: pipeline.compute_size().into(),
        device: gpu.describe(),
        config: *pipeline.config(),
        outputs: pipeline.config().outputs.names(),
        passes: pipeline.pass_names(),
        variants: pipeline.variants().iter().map(|v| v.name).collect(),
        adaptive,
        gpu_bytes_allocated: pipeline.allocated_bytes(),
        buffers,
        timings: run.timings,
        camera_path: run.camera_path,
        frames: run.frames,
        reproduce: run.reproduce,
    };
    let json = serde_json::to_string_pretty(&summary)
        .map_err(|e| Error::Output { path: out.join("summary.json"), message: e.to_string() })?;
    output::write_atomic(&out.join("summary.json"), |tmp| std::fs::write(tmp, json).map_err(|e| e.to_string()))?;
    Ok(summary)
}

/// Texel `i`'s mean open direction in [`Pipeline::bent_normals`]'s
/// read-back (Rgba16Float: r the visibility, gba the direction).
pub fn bent_vector(data: &[f32], i: usize) -> [f32; 3] {
    [data[4 * i + 1], data[4 * i + 2], data[4 * i + 3]]
}

/// The unit direction of a mean open direction `bent`, or `fallback` where
/// it is (near) 0: what an app does with [`Pipeline::bent_normals`], falling
/// back to the surface normal.
pub fn bent_direction(bent: [f32; 3], fallback: [f32; 3]) -> [f32; 3] {
    let b = glam::Vec3::from(bent);
    if b.is_finite() && b.length_squared() > 1e-12 {
        b.normalize().to_array()
    } else {
        fallback
    }
}

/// Writes importance.png and tiles.png (the tile map, lighter where a tile
/// took more samples, as in the paper's Figure 2(a)) of an adaptive frame.
fn write_adaptive_maps(gpu: &Gpu, pipeline: &Pipeline, out: &Path) -> Result<AdaptiveFrame, Error> {
    let frame = read_adaptive(gpu, pipeline)?;
    let (width, height) = pipeline.size();
    let (importance, level_of) = (&frame.importance, &frame.level_of);
    let counts = pipeline.config().samples.counts();
    let (tx, ty) = pipeline.tiles();
    let tile = pipeline.tile_size();
    // Frame pixel (x, y) → its tile.
    let scale = pipeline.config().scale;
    let tile_of = |i: usize| {
        let (x, y) = (i as u32 % width / scale / tile, i as u32 / width / scale / tile);
        (y.min(ty - 1) * tx + x.min(tx - 1)) as usize
    };
    output::write_png_gray(&out.join("importance.png"), width, height, |i| importance[tile_of(i)].max(0.0))?;
    let max = *counts.last().unwrap_or(&50) as f32;
    output::write_png_gray(&out.join("tiles.png"), width, height, |i| {
        let t = tile_of(i);
        if importance[t] < 0.0 {
            0.0
        } else {
            counts[level_of[t]] as f32 / max
        }
    })?;
    Ok(frame)
}
