//! The scene renderer: the G-buffer an app would hand to ssgi. A shadow map
//! from the directional light, then one raster pass writing depth, world
//! normals, albedo and the shadowed direct light.

use super::Scene;
use crate::Error;
use glam::{Mat4, Vec3};
use ssgi::gpu::texture_2d;
use ssgi::passes::{bind_group, group_layout, shader_module, Camera, Resource};
use ssgi::registry::Registry;
use ssgi::variant_key::Key;
use wgpu::util::DeviceExt;

const SHADOW_SIZE: u32 = 2048;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct SceneUniforms {
    view_proj: [[f32; 4]; 4],
    light_view_proj: [[f32; 4]; 4],
    light_dir: [f32; 4],
    light_color: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
    albedo: [f32; 3],
}

/// The G-buffer textures, full resolution.
pub struct GBuffer {
    pub depth: wgpu::Texture,
    pub normals: wgpu::Texture,
    pub albedo: wgpu::Texture,
    pub direct: wgpu::Texture,
    /// Views of the four, made once: the raster pass writes and ssgi reads them every frame.
    views: [wgpu::TextureView; 4],
}

impl GBuffer {
    const FORMATS: [wgpu::TextureFormat; 4] = [
        wgpu::TextureFormat::Depth32Float,
        wgpu::TextureFormat::Rgba16Float,
        wgpu::TextureFormat::Rgba8Unorm,
        wgpu::TextureFormat::Rgba16Float,
    ];

    /// Bytes of a `width` × `height` G-buffer.
    pub fn bytes(width: u32, height: u32) -> u64 {
        Self::FORMATS.iter().map(|&f| ssgi::memory::texture_bytes(f, width, height)).sum()
    }

    fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC;
        let make = |label, format| texture_2d(device, label, (width, height), format, usage);
        let [depth, normals, albedo, direct] = Self::FORMATS;
        let (depth, normals, albedo, direct) = (
            make("gbuffer depth", depth),
            make("gbuffer normals", normals),
            make("gbuffer albedo", albedo),
            make("gbuffer direct light", direct),
        );
        let views = [&depth, &normals, &albedo, &direct].map(|t| t.create_view(&Default::default()));
        GBuffer { depth, normals, albedo, direct, views }
    }

    /// The G-buffer as ssgi's inputs, seen by `camera` (frame 0, no motion vectors).
    pub fn inputs(&self, camera: Camera) -> ssgi::Inputs<'_> {
        let [depth, normals, albedo, direct] = &self.views;
        ssgi::Inputs {
            depth,
            normals,
            albedo: Some(albedo),
            direct_light: Some(direct),
            motion: None,
            camera,
            frame: 0,
        }
    }
}

/// Renders one scene's G-buffer.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    uniforms: wgpu::Buffer,
    shadow_view: wgpu::TextureView,
    shadow_pipeline: wgpu::RenderPipeline,
    shadow_group: wgpu::BindGroup,
    gbuffer_pipeline: wgpu::RenderPipeline,
    gbuffer_group: wgpu::BindGroup,
    light_view_proj: Mat4,
    light_dir: Vec3,
    light_color: Vec3,
    /// Whether the shadow map holds this light and mesh, which never change
    /// for a renderer: it is rendered by the first `encode` only.
    shadow_rendered: std::sync::atomic::AtomicBool,
    pub gbuffer: GBuffer,
}

impl Renderer {
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        registry: &Registry,
        scene: &Scene,
        width: u32,
        height: u32,
    ) -> Result<Self, Error> {
        let mesh = &scene.mesh;
        let vertex_data: Vec<Vertex> = (0..mesh.positions.len())
            .map(|i| Vertex { position: mesh.positions[i], normal: mesh.normals[i], albedo: mesh.albedo[i] })
            .collect();
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("scene vertices"),
            contents: bytemuck::cast_slice(&vertex_data),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("scene indices"),
            contents: bytemuck::cast_slice(&mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("scene uniforms"),
            size: std::mem::size_of::<SceneUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let shadow_map = texture_2d(
            device,
            "shadow map",
            (SHADOW_SIZE, SHADOW_SIZE),
            wgpu::TextureFormat::Depth32Float,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let shadow_view = shadow_map.create_view(&Default::default());
        let shadow_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow sampler"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });

        // Orthographic light frustum around the scene's bounding sphere.
        let (lo, hi) = mesh.bounds();
        let center = (lo + hi) * 0.5;
        let r = 0.5 * (hi - lo).length();
        let light_dir = scene.light_dir.normalize();
        let up = if light_dir.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
        let light_view_proj =
            Mat4::orthographic_rh(-r, r, -r, r, 0.0, 2.0 * r) * Mat4::look_at_rh(center + light_dir * r, center, up);

        let cull_mode = scene.cull_back_faces.then_some(wgpu::Face::Back);
        let vertex_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3],
        };
        let shadow_vs = registry.get(Key::ShadowVertex)?;
        let gbuffer_vs = registry.get(Key::GbufferVertex)?;
        let gbuffer_fs = registry.get(Key::GbufferFragment)?;
        let pipeline = |label: &str,
                        variants: &[&'static ssgi::registry::Variant],
                        targets: &[Option<wgpu::ColorTargetState>],
                        bias| {
            let layout = group_layout(device, label, variants);
            let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
            let vs = shader_module(device, variants[0]);
            let fs = variants.get(1).map(|v| shader_module(device, v));
            let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &vs,
                    entry_point: Some(variants[0].entry_point),
                    compilation_options: Default::default(),
                    buffers: &[Some(vertex_layout.clone())],
                },
                primitive: wgpu::PrimitiveState { cull_mode, ..Default::default() },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: wgpu::TextureFormat::Depth32Float,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias,
                }),
                multisample: Default::default(),
                fragment: fs.as_ref().map(|module| wgpu::FragmentState {
                    module,
                    entry_point: Some(variants[1].entry_point),
                    compilation_options: Default::default(),
                    targets,
                }),
                multiview_mask: None,
                cache: None,
            });
            (pipeline, layout)
        };
        let shadow_bias = wgpu::DepthBiasState { constant: 2, slope_scale: 2.0, clamp: 0.0 };
        let (shadow_pipeline, shadow_layout) = pipeline("shadow", &[shadow_vs], &[], shadow_bias);
        let targets = [
            Some(wgpu::TextureFormat::Rgba16Float.into()),
            Some(wgpu::TextureFormat::Rgba8Unorm.into()),
            Some(wgpu::TextureFormat::Rgba16Float.into()),
        ];
        let (gbuffer_pipeline, gbuffer_layout) =
            pipeline("gbuffer", &[gbuffer_vs, gbuffer_fs], &targets, Default::default());
        let lookup = |name: &str| match name {
            "scene" => Some(Resource::Buffer(&uniforms)),
            "shadow_map" => Some(Resource::View(&shadow_view)),
            "shadow_sampler" => Some(Resource::Sampler(&shadow_sampler)),
            _ => None,
        };
        let shadow_group = bind_group(device, &shadow_layout, &[shadow_vs], lookup)?;
        let gbuffer_group = bind_group(device, &gbuffer_layout, &[gbuffer_vs, gbuffer_fs], lookup)?;
        Ok(Renderer {
            device: device.clone(),
            queue: queue.clone(),
            vertices,
            indices,
            index_count: mesh.indices.len() as u32,
            uniforms,
            shadow_view,
            shadow_pipeline,
            shadow_group,
            gbuffer_pipeline,
            gbuffer_group,
            light_view_proj,
            light_dir,
            light_color: scene.light_color,
            shadow_rendered: std::sync::atomic::AtomicBool::new(false),
            gbuffer: ssgi::memory::allocate(
                device,
                "the scene's G-buffer",
                (width, height),
                GBuffer::bytes(width, height),
                || GBuffer::new(device, width, height),
            )?,
        })
    }

    /// Reallocates the G-buffer at `width` × `height` (the shadow map and
    /// the mesh stay). On an error the renderer keeps its previous G-buffer.
    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), Error> {
        let bytes = GBuffer::bytes(width, height);
        ssgi::memory::check(&self.device, "the scene's G-buffer", (width, height), bytes, None, 0)?;
        self.gbuffer = ssgi::memory::allocate(&self.device, "the scene's G-buffer", (width, height), bytes, || {
            GBuffer::new(&self.device, width, height)
        })?;
        Ok(())
    }

    /// Encodes the G-buffer for `camera`, and the first time the shadow map.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, camera: &Camera) {
        let u = SceneUniforms {
            view_proj: (camera.proj * camera.view).to_cols_array_2d(),
            light_view_proj: self.light_view_proj.to_cols_array_2d(),
            light_dir: [self.light_dir.x, self.light_dir.y, self.light_dir.z, 0.0005],
            light_color: [self.light_color.x, self.light_color.y, self.light_color.z, 0.0],
        };
        self.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        // The light and the mesh are static: the shadow map (32 ms of the
        // dragon on lavapipe) is rendered once, with the first frame.
        if !self.shadow_rendered.swap(true, std::sync::atomic::Ordering::Relaxed) {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("shadow"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.shadow_view,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                    stencil_ops: None,
                }),
                ..Default::default()
            });
            self.draw(&mut pass, &self.shadow_pipeline, &self.shadow_group);
        }
        let [depth_view, normals, albedo, direct] = &self.gbuffer.views;
        let color = |view| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("gbuffer"),
            color_attachments: &[color(normals), color(albedo), color(direct)],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(camera.far_depth()),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            ..Default::default()
        });
        self.draw(&mut pass, &self.gbuffer_pipeline, &self.gbuffer_group);
    }

    /// Draws the mesh in `pass` with `pipeline` and its bind group.
    fn draw(&self, pass: &mut wgpu::RenderPass, pipeline: &wgpu::RenderPipeline, group: &wgpu::BindGroup) {
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, group, &[]);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.index_count, 0, 0..1);
    }

    /// Renders the G-buffer and waits for it.
    pub fn render(&self, camera: &Camera) {
        let mut encoder = self.device.create_command_encoder(&Default::default());
        self.encode(&mut encoder, camera);
        self.queue.submit([encoder.finish()]);
    }
}
