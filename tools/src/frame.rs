//! One scene rendered through the public API: the scene renderer makes the
//! G-buffer, a [`Pipeline`] computes GI from it. The CLI, tests and benches
//! share it.

use crate::lighting::{self, Ambient, AppLighting};
use crate::scenes::{Renderer, Scene};
use crate::Error;
use ssgi::glam::{Mat4, Quat, Vec3};
use ssgi::passes::Plan;
use ssgi::variant_key::Key;
use ssgi::{AdaptiveBuffer, Camera, Config, Gpu, Inputs, Pipeline, Registry, Target, VariantCache};
use std::sync::Arc;

/// How the camera moves from frame to frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CameraPath {
    /// The scene's camera every frame.
    Static,
    /// About the vertical axis through the scene's centre (its camera's
    /// target), `degrees` a frame.
    Orbit { degrees: f32 },
}

impl std::str::FromStr for CameraPath {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "static" => Ok(CameraPath::Static),
            "orbit" => Ok(CameraPath::Orbit { degrees: 1.0 }),
            _ => Err(format!("unknown camera path `{s}`: expected static or orbit")),
        }
    }
}

impl std::fmt::Display for CameraPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CameraPath::Static => f.write_str("static"),
            CameraPath::Orbit { degrees } => write!(f, "orbit {degrees} deg/frame"),
        }
    }
}

impl CameraPath {
    /// The orbit at `degrees` a frame (a static path stays static).
    pub fn with_degrees(self, degrees: f32) -> Self {
        match self {
            CameraPath::Static => CameraPath::Static,
            CameraPath::Orbit { .. } => CameraPath::Orbit { degrees },
        }
    }

    /// The camera of frame `index` for `scene` at `width` × `height`.
    pub fn camera(self, scene: &Scene, width: u32, height: u32, index: u32) -> Camera {
        let base = scene.camera(width, height);
        match self {
            CameraPath::Static => base,
            CameraPath::Orbit { degrees } => {
                let turn = Quat::from_rotation_y((degrees * index as f32).to_radians());
                let eye = scene.target + turn * (scene.eye - scene.target);
                Camera { view: Mat4::look_at_rh(eye, scene.target, Vec3::Y), ..base }
            }
        }
    }
}

/// One frame of a camera path, as `ssgi render --frames` reports it.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FrameFigures {
    pub frame: u32,
    /// Wall time of the frame's submission (G-buffer and GI), ms.
    pub ms: f64,
    /// Temporal accumulation: of the pixels that show geometry, the fraction
    /// whose history was rejected (disoccluded or off screen) this frame.
    pub rejected_fraction: Option<f64>,
    /// Temporal accumulation: mean history length over those pixels, frames.
    pub mean_history_frames: Option<f64>,
    /// Whether the contact sheet shows it.
    pub in_contact_sheet: bool,
}

/// A frame's picture for the contact sheet: display-encoded RGB.
pub struct Thumbnail {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<[f32; 3]>,
}

pub struct SceneFrame {
    pub scene: Scene,
    pub camera: Camera,
    /// The frame index the pipeline's inputs carry (temporal accumulation's subset).
    pub frame: u32,
    /// The scene's time in frames: where a moving part is.
    pub time: u32,
    pub renderer: Renderer,
    pub pipeline: Pipeline,
    /// The variants compiled for this frame's pipelines, so that a
    /// [`reconfigure`](Self::reconfigure) back to them compiles nothing
    /// (shared with other frames by [`sharing`](Self::sharing)).
    cache: Arc<VariantCache>,
    /// With the in-app resolve (`Outputs::ambient`): the app's lighting pass
    /// that includes it, run after the pipeline, and its target.
    app: Option<AppLit>,
}

/// The app's lighting pass and the texture it lights.
struct AppLit {
    pass: AppLighting,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
}

impl AppLit {
    /// The lighting pass of `pipeline`'s in-app resolve at its size, if it has one.
    fn of(gpu: &Gpu, pipeline: &Pipeline) -> Option<AppLit> {
        let module = pipeline.ambient()?;
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC;
        let texture = ssgi::gpu::texture_2d(&gpu.device, "app lighting", pipeline.size(), lighting::FORMAT, usage);
        let view = texture.create_view(&Default::default());
        Some(AppLit { pass: AppLighting::new(&gpu.device, Ambient::Gi(module), lighting::FORMAT), texture, view })
    }
}

impl SceneFrame {
    /// `config.radius` is replaced by the scene's radius when `use_scene_radius`.
    pub fn new(
        gpu: &Gpu,
        registry: &Registry,
        scene: Scene,
        mut config: Config,
        use_scene_radius: bool,
        width: u32,
        height: u32,
    ) -> Result<Self, Error> {
        if use_scene_radius {
            config.radius = scene.radius;
        }
        Self::build(gpu, registry, scene, config, (width, height), Arc::default())
    }

    /// A frame of `scene` with the default grid and the scene's radius, as
    /// the benches make them, whose pipelines take their compiled variants
    /// from `cache` (and add theirs to it): the many frames of a sweep then
    /// compile each variant once. What a frame times is unchanged: every
    /// frame is timed after its warm-up.
    pub fn sharing(
        gpu: &Gpu,
        scene: Scene,
        config: Config,
        size: (u32, u32),
        cache: &Arc<VariantCache>,
    ) -> Result<Self, Error> {
        let config = Config { radius: scene.radius, ..config };
        Self::build(gpu, &crate::DEFAULT_VARIANTS, scene, config, size, cache.clone())
    }

    fn build(
        gpu: &Gpu,
        registry: &Registry,
        scene: Scene,
        mut config: Config,
        (width, height): (u32, u32),
        cache: Arc<VariantCache>,
    ) -> Result<Self, Error> {
        config.environment = scene.environment;
        let plan = Self::checked_plan(gpu, registry, &config, (width, height))?;
        let mut renderer = Renderer::new(&gpu.device, &gpu.queue, registry, &scene, width, height)?;
        renderer.set_back_faces(config.back_faces)?;
        let camera = scene.camera(width, height);
        let pipeline = Pipeline::with_cache(&gpu.device, &gpu.queue, plan, &renderer.gbuffer.inputs(camera), &cache)?;
        let app = AppLit::of(gpu, &pipeline);
        Ok(SceneFrame { scene, camera, frame: 0, time: 0, renderer, pipeline, cache, app })
    }

    /// With the in-app resolve: the app's lighting pass's result (Rgba16Float,
    /// linear), the same image as [`Pipeline::lighting`]'s.
    pub fn app_lighting(&self) -> Option<&wgpu::Texture> {
        self.app.as_ref().map(|a| &a.texture)
    }

    /// The cache of compiled variants this frame's pipelines share.
    pub fn cache(&self) -> &Arc<VariantCache> {
        &self.cache
    }

    /// `config`'s plan, once both memory checks pass before anything is
    /// allocated: the pipeline's (as its plan counts it), then the
    /// G-buffer's beside it.
    fn checked_plan(gpu: &Gpu, registry: &Registry, config: &Config, size: (u32, u32)) -> Result<Plan, Error> {
        let plan = Plan::new(registry, config)?;
        let pipeline_bytes = plan.bytes(size.0, size.1, &gpu.device.limits());
        ssgi::memory::check(&gpu.device, "the GI pipeline", size, pipeline_bytes, config.memory_budget, 0)?;
        let gbuffer = crate::scenes::GBuffer::bytes(size.0, size.1);
        ssgi::memory::check(&gpu.device, "the scene's G-buffer", size, gbuffer, None, pipeline_bytes)?;
        Ok(plan)
    }

    /// Replaces the pipeline with one for `config` (taken as it is: radius
    /// and environment included) at the same size. Returns the variants it
    /// compiled, none of them where earlier pipelines of this frame had
    /// them. On an error the frame keeps its pipeline.
    pub fn reconfigure(&mut self, gpu: &Gpu, registry: &Registry, config: Config) -> Result<Vec<&'static str>, Error> {
        let plan = Self::checked_plan(gpu, registry, &config, self.pipeline.size())?;
        let new: Vec<&'static str> = plan
            .passes()
            .iter()
            .flat_map(|p| p.variants())
            .filter(|v| !self.cache.contains(v))
            .map(|v| v.name)
            .collect();
        if self.renderer.set_back_faces(config.back_faces)? {
            // A new G-buffer: drawn again, for a caller that runs the GI alone.
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            self.renderer.encode_at(&mut encoder, &self.camera, self.time);
            gpu.queue.submit([encoder.finish()]);
        }
        let pipeline = Pipeline::with_cache(&gpu.device, &gpu.queue, plan, &self.inputs(), &self.cache)?;
        self.app = AppLit::of(gpu, &pipeline);
        self.pipeline = pipeline;
        Ok(new)
    }

    /// Names of the GI variants compiled for this frame's pipelines so far.
    pub fn compiled(&self) -> Vec<&'static str> {
        self.cache.names()
    }

    /// Reallocates the G-buffer and the pipeline at `width` × `height`.
    pub fn resize(&mut self, gpu: &Gpu, registry: &Registry, width: u32, height: u32) -> Result<(), Error> {
        Self::checked_plan(gpu, registry, self.pipeline.config(), (width, height))?;
        self.renderer.resize(width, height)?;
        self.pipeline.resize(width, height)?;
        self.app = AppLit::of(gpu, &self.pipeline);
        Ok(())
    }

    pub fn inputs(&self) -> Inputs<'_> {
        Inputs { frame: self.frame, ..self.renderer.gbuffer.inputs(self.camera) }
    }

    /// Renders one frame in which every pipeline runs (see
    /// [`Pipeline::encode_warm_up`]): pipeline compiles happen here, at start-up.
    pub fn warm_up(&self, gpu: &Gpu) -> Result<(), Error> {
        self.submit(gpu, Pipeline::encode_warm_up)
    }

    /// Renders the G-buffer, then GI, and waits.
    pub fn render(&self, gpu: &Gpu) -> Result<(), Error> {
        self.submit(gpu, Pipeline::encode)
    }

    /// Renders `frames` frames along `path` (frame indices 0, 1, …); returns
    /// each frame's figures and the thumbnails of up to six of them, evenly
    /// spaced from the first to the last. The pipeline holds the last frame.
    pub fn run_path(
        &mut self,
        gpu: &Gpu,
        path: CameraPath,
        frames: u32,
        (width, height): (u32, u32),
    ) -> Result<(Vec<FrameFigures>, Vec<Thumbnail>), Error> {
        let shown: Vec<u32> =
            if frames <= 6 { (0..frames).collect() } else { (0..6).map(|k| (k * (frames - 1) + 2) / 5).collect() };
        let (mut figures, mut sheet) = (Vec::new(), Vec::new());
        for index in 0..frames {
            self.camera = path.camera(&self.scene, width, height, index);
            (self.frame, self.time) = (index, index);
            let start = std::time::Instant::now();
            self.render(gpu)?;
            let ms = start.elapsed().as_secs_f64() * 1e3;
            let history = match self.pipeline.target(Target::HistoryGeometry) {
                Some(t) => Some(history_figures(&gpu.read_texture(t)?)),
                None => None,
            };
            if frames > 1 {
                eprintln!("frame {}/{frames}: {ms:.1} ms", index + 1);
            }
            let in_sheet = shown.contains(&index);
            if in_sheet {
                sheet.push(self.thumbnail(gpu, width, height)?);
            }
            figures.push(FrameFigures {
                frame: index,
                ms,
                rejected_fraction: history.map(|h| h.0),
                mean_history_frames: history.map(|h| h.1),
                in_contact_sheet: in_sheet,
            });
        }
        Ok((figures, sheet))
    }

    /// The frame's lighting (or, without it, its occlusion), a quarter of
    /// the frame's size at most 256 wide.
    fn thumbnail(&self, gpu: &Gpu, width: u32, height: u32) -> Result<Thumbnail, Error> {
        let p = &self.pipeline;
        let (texture, lit) = match (p.lighting().or(self.app_lighting()), p.occlusion()) {
            (Some(t), _) => (t, true),
            (None, Some(t)) => (t, false),
            (None, None) => return Err(Error::invalid("outputs", "none", "final or occlusion for a contact sheet")),
        };
        let data = gpu.read_texture(texture)?;
        let channels = data.len() / (width * height) as usize;
        let step = width.div_ceil(256).max(1);
        let (tw, th) = (width / step, height / step);
        let mut rgb = Vec::with_capacity((tw * th) as usize);
        for y in 0..th {
            for x in 0..tw {
                let mut sum = [0.0f32; 3];
                for dy in 0..step {
                    for dx in 0..step {
                        let i = ((y * step + dy) * width + x * step + dx) as usize * channels;
                        for (c, s) in sum.iter_mut().enumerate() {
                            *s += match (lit, channels) {
                                (true, _) => crate::output::tonemap(data[i + c], crate::output::PREVIEW_EXPOSURE),
                                (false, 1) => data[i],
                                (false, _) => data[i + 3],
                            };
                        }
                    }
                }
                rgb.push(sum.map(|s| s / (step * step) as f32));
            }
        }
        Ok(Thumbnail { width: tw, height: th, rgb })
    }

    /// The G-buffer, then `gi` of the pipeline, in one submission; waits.
    fn submit(
        &self,
        gpu: &Gpu,
        gi: fn(&Pipeline, &mut wgpu::CommandEncoder, &Inputs) -> Result<(), ssgi::Error>,
    ) -> Result<(), Error> {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        self.renderer.encode_at(&mut encoder, &self.camera, self.time);
        gi(&self.pipeline, &mut encoder, &self.inputs())?;
        self.encode_app_lighting(gpu, &mut encoder)?;
        gpu.queue.submit([encoder.finish()]);
        Ok(gpu.finish()?)
    }
}

impl SceneFrame {
    /// The app's lighting pass, with the in-app resolve (after the pipeline's passes).
    pub fn encode_app_lighting(&self, gpu: &Gpu, encoder: &mut wgpu::CommandEncoder) -> Result<(), Error> {
        if let Some(app) = &self.app {
            let group = self.pipeline.ambient_bind_group()?;
            app.pass.encode(&gpu.device, encoder, &self.inputs(), Some(&group), &app.view)?;
        }
        Ok(())
    }
}

/// One sample-count level of an adaptive frame.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Level {
    pub samples: u32,
    pub variant: String,
    pub tiles: usize,
    /// Covered pixels at the compute resolution.
    pub pixels: u64,
}

/// What an adaptive frame's classification did, read back from the GPU.
#[derive(Clone, Debug, serde::Serialize)]
pub struct AdaptiveFrame {
    /// Samples per pixel: how many pixels (compute resolution) took each count.
    pub levels: Vec<Level>,
    /// Tiles that show no geometry (in the first list; their pixels take no samples).
    pub empty_tiles: usize,
    pub mean_samples_per_covered_pixel: f64,
    /// Variants the frame dispatched (levels whose list is not empty).
    pub variants_used: Vec<String>,
    /// Importance per tile (-1 without geometry), row-major.
    #[serde(skip)]
    pub importance: Vec<f32>,
    /// Level index per tile, row-major.
    #[serde(skip)]
    pub level_of: Vec<usize>,
}

/// Reads back the importance map and tile lists of `pipeline`'s last
/// adaptive frame and tallies them.
pub fn read_adaptive(gpu: &Gpu, pipeline: &Pipeline) -> Result<AdaptiveFrame, Error> {
    let missing = |what: &str| Error::gpu(format!("adaptive frame without its {what}"));
    let importance = gpu.read_texture(pipeline.target(Target::Importance).ok_or_else(|| missing("importance map"))?)?;
    let words =
        gpu.read_buffer(pipeline.adaptive_buffer(AdaptiveBuffer::TileLists).ok_or_else(|| missing("tile lists"))?)?;
    let counts = pipeline.config().samples.counts();
    let (tx, ty) = pipeline.tiles();
    let (cw, ch) = pipeline.compute_size();
    let tile = pipeline.tile_size();
    let mut level_of = vec![0usize; (tx * ty) as usize];
    let mut levels = Vec::new();
    let (mut covered_pixels, mut covered_samples, mut empty_tiles) = (0u64, 0u64, 0usize);
    for (l, list) in pipeline.decode_tile_lists(&words).iter().enumerate() {
        let mut pixels = 0u64;
        for &t in list {
            let (x, y) = (t & 0xffff, t >> 16);
            let i = (y * tx + x) as usize;
            level_of[i] = l;
            if importance[i] < 0.0 {
                empty_tiles += 1;
            } else {
                let area = u64::from((cw - x * tile).min(tile)) * u64::from((ch - y * tile).min(tile));
                pixels += area;
                covered_samples += area * u64::from(counts[l]);
            }
        }
        covered_pixels += pixels;
        // The variant the level ran: the occlusion pass specialised on its count.
        let variant = pipeline
            .variants()
            .iter()
            .find(|v| matches!(v.key, Key::Occlusion { samples: Some(n), .. } if n == counts[l]))
            .map_or_else(String::new, |v| v.name.to_string());
        levels.push(Level { samples: counts[l], variant, tiles: list.len(), pixels });
    }
    Ok(AdaptiveFrame {
        variants_used: levels.iter().filter(|l| l.tiles > 0).map(|l| l.variant.clone()).collect(),
        levels,
        empty_tiles,
        mean_samples_per_covered_pixel: if covered_pixels > 0 {
            covered_samples as f64 / covered_pixels as f64
        } else {
            0.0
        },
        importance,
        level_of,
    })
}

/// (Rejected fraction, mean history length) over the pixels of a history
/// geometry read-back (length, distance, normal) that show geometry.
fn history_figures(geometry: &[f32]) -> (f64, f64) {
    let lengths: Vec<f32> = geometry.chunks_exact(4).map(|g| g[0]).filter(|&l| l > 0.0).collect();
    let n = lengths.len().max(1) as f64;
    let rejected = lengths.iter().filter(|&&l| l <= 1.0).count() as f64 / n;
    (rejected, lengths.iter().map(|&l| f64::from(l)).sum::<f64>() / n)
}
