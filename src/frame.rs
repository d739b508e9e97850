//! One scene rendered through the public API: the scene renderer makes the
//! G-buffer, a [`Pipeline`] computes GI from it. The CLI, tests and benches
//! share it.

use crate::scenes::{Renderer, Scene};
use crate::{Camera, Config, Error, Gpu, Inputs, Pipeline, Registry};

pub struct SceneFrame {
    pub scene: Scene,
    pub camera: Camera,
    pub renderer: Renderer,
    pub pipeline: Pipeline,
    depth: wgpu::TextureView,
    normals: wgpu::TextureView,
    albedo: wgpu::TextureView,
    direct: wgpu::TextureView,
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
        let pipeline = Pipeline::new(&gpu.device, &gpu.queue, registry, config, width, height)?;
        let renderer = Renderer::new(&gpu.device, &gpu.queue, registry, &scene, width, height)?;
        let camera = scene.camera(width, height);
        let view = |t: &wgpu::Texture| t.create_view(&Default::default());
        let g = &renderer.gbuffer;
        Ok(SceneFrame {
            depth: view(&g.depth),
            normals: view(&g.normals),
            albedo: view(&g.albedo),
            direct: view(&g.direct),
            scene,
            camera,
            renderer,
            pipeline,
        })
    }

    pub fn inputs(&self) -> Inputs<'_> {
        Inputs {
            depth: &self.depth,
            normals: &self.normals,
            albedo: Some(&self.albedo),
            direct_light: Some(&self.direct),
            camera: self.camera,
        }
    }

    /// Renders one frame in which every pipeline runs (see
    /// [`Pipeline::encode_warm_up`]): pipeline compiles happen here, at start-up.
    pub fn warm_up(&self, gpu: &Gpu) -> Result<(), Error> {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        self.renderer.encode(&mut encoder, &self.camera);
        self.pipeline.encode_warm_up(&mut encoder, &self.inputs())?;
        gpu.queue.submit([encoder.finish()]);
        gpu.finish()
    }

    /// Renders the G-buffer, then GI, and waits.
    pub fn render(&self, gpu: &Gpu) -> Result<(), Error> {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        self.renderer.encode(&mut encoder, &self.camera);
        self.pipeline.encode(&mut encoder, &self.inputs())?;
        gpu.queue.submit([encoder.finish()]);
        gpu.finish()
    }
}
