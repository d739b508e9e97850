//! One scene rendered through the public API: the scene renderer makes the
//! G-buffer, a [`Pipeline`] computes GI from it. The CLI, tests and benches
//! share it.

use crate::scenes::{Renderer, Scene};
use crate::Error;
use ssgi::passes::Plan;
use ssgi::variant_key::Key;
use ssgi::{AdaptiveBuffer, Camera, Config, Gpu, Inputs, Pipeline, Registry, Target};

pub struct SceneFrame {
    pub scene: Scene,
    pub camera: Camera,
    /// The frame index the pipeline's inputs carry (temporal accumulation's subset).
    pub frame: u32,
    pub renderer: Renderer,
    pub pipeline: Pipeline,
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
        config.environment = scene.environment;
        // Both memory checks before anything is allocated: the pipeline's
        // (as its plan counts it), then the G-buffer's beside it.
        let plan = Plan::new(registry, &config)?;
        let pipeline_bytes = plan.bytes(width, height, &gpu.device.limits());
        let size = (width, height);
        ssgi::memory::check(&gpu.device, "the GI pipeline", size, pipeline_bytes, config.memory_budget, 0)?;
        let gbuffer = crate::scenes::GBuffer::bytes(width, height);
        ssgi::memory::check(&gpu.device, "the scene's G-buffer", size, gbuffer, None, pipeline_bytes)?;
        let renderer = Renderer::new(&gpu.device, &gpu.queue, registry, &scene, width, height)?;
        let camera = scene.camera(width, height);
        let pipeline = Pipeline::with_plan(&gpu.device, &gpu.queue, plan, &renderer.gbuffer.inputs(camera))?;
        Ok(SceneFrame { scene, camera, frame: 0, renderer, pipeline })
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

    /// The G-buffer, then `gi` of the pipeline, in one submission; waits.
    fn submit(
        &self,
        gpu: &Gpu,
        gi: fn(&Pipeline, &mut wgpu::CommandEncoder, &Inputs) -> Result<(), ssgi::Error>,
    ) -> Result<(), Error> {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        self.renderer.encode(&mut encoder, &self.camera);
        gi(&self.pipeline, &mut encoder, &self.inputs())?;
        gpu.queue.submit([encoder.finish()]);
        Ok(gpu.finish()?)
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
