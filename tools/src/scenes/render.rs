//! The scene renderer: the G-buffer an app would hand to ssgi. A shadow map
//! from the directional light, then one raster pass writing depth, world
//! normals, albedo and the shadowed direct light; for a scene with a moving
//! part, its vertices moved each frame and a pass of motion vectors; on
//! request, the back-face layer (the depth of the nearest back faces).

use super::{Scene, SceneMotion};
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
    /// A moving scene's motion vectors (rgba32float: uv now minus uv last
    /// frame, last frame's view distance), with their view and the motion
    /// pass's own depth.
    pub motion: Option<(wgpu::Texture, wgpu::TextureView, wgpu::TextureView)>,
    /// The back-face layer (Depth32Float) and its view, where asked for
    /// ([`Renderer::set_back_faces`]).
    pub back_depth: Option<(wgpu::Texture, wgpu::TextureView)>,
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

    /// ... with motion vectors and their depth, if `motion`, and the
    /// back-face layer, if `back_faces`.
    fn bytes_with(width: u32, height: u32, motion: bool, back_faces: bool) -> u64 {
        let bytes = |f| ssgi::memory::texture_bytes(f, width, height);
        let vectors = bytes(wgpu::TextureFormat::Rgba32Float) + bytes(wgpu::TextureFormat::Depth32Float);
        let back = bytes(wgpu::TextureFormat::Depth32Float);
        Self::bytes(width, height) + if motion { vectors } else { 0 } + if back_faces { back } else { 0 }
    }

    fn new(device: &wgpu::Device, width: u32, height: u32, motion: bool, back_faces: bool) -> Self {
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
        let motion = motion.then(|| {
            let vectors = make("gbuffer motion vectors", wgpu::TextureFormat::Rgba32Float);
            let depth = make("motion pass depth", wgpu::TextureFormat::Depth32Float);
            let view = vectors.create_view(&Default::default());
            (vectors, view, depth.create_view(&Default::default()))
        });
        let back_depth = back_faces.then(|| {
            let t = make("gbuffer back-face depth", wgpu::TextureFormat::Depth32Float);
            let view = t.create_view(&Default::default());
            (t, view)
        });
        GBuffer { depth, normals, albedo, direct, views, motion, back_depth }
    }

    /// The G-buffer as ssgi's inputs, seen by `camera` (frame 0; motion
    /// vectors where the scene moves).
    pub fn inputs(&self, camera: Camera) -> ssgi::Inputs<'_> {
        let [depth, normals, albedo, direct] = &self.views;
        ssgi::Inputs {
            depth,
            normals,
            albedo: Some(albedo),
            direct_light: Some(direct),
            motion: self.motion.as_ref().map(|m| &m.1),
            back_depth: self.back_depth.as_ref().map(|b| &b.1),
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
    /// The back-face layer's depth-only pass: the G-buffer's vertex stage
    /// with front faces culled. Drawn when the G-buffer has the layer.
    back_pipeline: wgpu::RenderPipeline,
    back_group: wgpu::BindGroup,
    light_view_proj: Mat4,
    light_dir: Vec3,
    light_color: Vec3,
    /// Whether the shadow map holds this light and the mesh as the vertex
    /// buffer has it: rendered by the first `encode`, and again when the
    /// scene's moving part moved.
    shadow_rendered: std::sync::atomic::AtomicBool,
    motion: Option<MotionPass>,
    pub gbuffer: GBuffer,
}

/// What a scene with a moving part adds: its vertices moved each frame and
/// the motion-vector pass (motion.wgsl).
struct MotionPass {
    part: SceneMotion,
    /// The moving vertices where the mesh has them (offset 0).
    base: Vec<Vertex>,
    /// The time the vertex buffer holds.
    time: std::sync::atomic::AtomicU32,
    pipeline: wgpu::RenderPipeline,
    /// The fixed part's draw and the moving part's: uniforms and bind groups.
    uniforms: [wgpu::Buffer; 2],
    groups: [wgpu::BindGroup; 2],
    /// The last two distinct (camera, time) drawn: the motion is from the
    /// first to the second (a frame drawn again keeps its motion).
    states: std::sync::Mutex<Option<[(Camera, u32); 2]>>,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct MotionUniforms {
    view_proj: [[f32; 4]; 4],
    previous_view_proj: [[f32; 4]; 4],
    moved: [f32; 4],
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
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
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
                        bias,
                        cull_mode| {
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
        let (shadow_pipeline, shadow_layout) = pipeline("shadow", &[shadow_vs], &[], shadow_bias, cull_mode);
        let targets = [
            Some(wgpu::TextureFormat::Rgba16Float.into()),
            Some(wgpu::TextureFormat::Rgba8Unorm.into()),
            Some(wgpu::TextureFormat::Rgba16Float.into()),
        ];
        let (gbuffer_pipeline, gbuffer_layout) =
            pipeline("gbuffer", &[gbuffer_vs, gbuffer_fs], &targets, Default::default(), cull_mode);
        let (back_pipeline, back_layout) =
            pipeline("back faces", &[gbuffer_vs], &[], Default::default(), Some(wgpu::Face::Front));
        let lookup = |name: &str| match name {
            "scene" => Some(Resource::Buffer(&uniforms)),
            "shadow_map" => Some(Resource::View(&shadow_view)),
            "shadow_sampler" => Some(Resource::Sampler(&shadow_sampler)),
            _ => None,
        };
        let shadow_group = bind_group(device, &shadow_layout, &[shadow_vs], lookup)?;
        let gbuffer_group = bind_group(device, &gbuffer_layout, &[gbuffer_vs, gbuffer_fs], lookup)?;
        let back_group = bind_group(device, &back_layout, &[gbuffer_vs], lookup)?;
        let motion = scene.motion.clone().map(|part| {
            let base = vertex_data[part.first_vertex..].to_vec();
            MotionPass::new(device, part, base, vertex_layout.clone(), cull_mode)
        });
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
            back_pipeline,
            back_group,
            light_view_proj,
            light_dir,
            light_color: scene.light_color,
            shadow_rendered: std::sync::atomic::AtomicBool::new(false),
            gbuffer: ssgi::memory::allocate(
                device,
                "the scene's G-buffer",
                (width, height),
                GBuffer::bytes_with(width, height, motion.is_some(), false),
                || GBuffer::new(device, width, height, motion.is_some(), false),
            )?,
            motion,
        })
    }

    /// Reallocates the G-buffer at `width` × `height` (the shadow map and
    /// the mesh stay). On an error the renderer keeps its previous G-buffer.
    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), Error> {
        self.reallocate(width, height, self.gbuffer.back_depth.is_some())
    }

    /// Draws the back-face layer ([`ssgi::Inputs::back_depth`]) with the
    /// G-buffer from now on, or stops. Returns whether the G-buffer was
    /// reallocated (and so is to be drawn again). On an error the renderer
    /// keeps its previous G-buffer.
    pub fn set_back_faces(&mut self, on: bool) -> Result<bool, Error> {
        if self.gbuffer.back_depth.is_some() == on {
            return Ok(false);
        }
        let (w, h) = (self.gbuffer.depth.width(), self.gbuffer.depth.height());
        self.reallocate(w, h, on)?;
        Ok(true)
    }

    fn reallocate(&mut self, width: u32, height: u32, back_faces: bool) -> Result<(), Error> {
        let moving = self.motion.is_some();
        let bytes = GBuffer::bytes_with(width, height, moving, back_faces);
        ssgi::memory::check(&self.device, "the scene's G-buffer", (width, height), bytes, None, 0)?;
        self.gbuffer = ssgi::memory::allocate(&self.device, "the scene's G-buffer", (width, height), bytes, || {
            GBuffer::new(&self.device, width, height, moving, back_faces)
        })?;
        Ok(())
    }

    /// Encodes the G-buffer for `camera`, and the first time the shadow map
    /// (a moving scene at time 0).
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, camera: &Camera) {
        self.encode_at(encoder, camera, 0);
    }

    /// Encodes the G-buffer for `camera` with the scene at frame `time`:
    /// a moving part moved there (the shadow map again), and its motion
    /// vectors since the last (camera, time) drawn.
    pub fn encode_at(&self, encoder: &mut wgpu::CommandEncoder, camera: &Camera, time: u32) {
        if let Some(m) = &self.motion {
            m.prepare(&self.queue, &self.vertices, camera, time, &self.shadow_rendered);
        }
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
                depth_stencil_attachment: depth_attachment(&self.shadow_view, 1.0, wgpu::StoreOp::Store),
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
            depth_stencil_attachment: depth_attachment(depth_view, camera.far_depth(), wgpu::StoreOp::Store),
            ..Default::default()
        });
        self.draw(&mut pass, &self.gbuffer_pipeline, &self.gbuffer_group);
        drop(pass);
        if let Some((_, back)) = &self.gbuffer.back_depth {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("back faces"),
                color_attachments: &[],
                depth_stencil_attachment: depth_attachment(back, camera.far_depth(), wgpu::StoreOp::Store),
                ..Default::default()
            });
            self.draw(&mut pass, &self.back_pipeline, &self.back_group);
        }
        if let (Some(m), Some((_, vectors, depth))) = (&self.motion, &self.gbuffer.motion) {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("motion vectors"),
                color_attachments: &[color(vectors)],
                depth_stencil_attachment: depth_attachment(depth, camera.far_depth(), wgpu::StoreOp::Discard),
                ..Default::default()
            });
            pass.set_pipeline(&m.pipeline);
            pass.set_vertex_buffer(0, self.vertices.slice(..));
            pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
            let split = m.part.first_index as u32;
            for (group, range) in m.groups.iter().zip([0..split, split..self.index_count]) {
                pass.set_bind_group(0, group, &[]);
                pass.draw_indexed(range, 0, 0..1);
            }
        }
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

/// A depth attachment cleared to `clear`.
fn depth_attachment(
    view: &wgpu::TextureView,
    clear: f32,
    store: wgpu::StoreOp,
) -> Option<wgpu::RenderPassDepthStencilAttachment<'_>> {
    let depth_ops = Some(wgpu::Operations { load: wgpu::LoadOp::Clear(clear), store });
    Some(wgpu::RenderPassDepthStencilAttachment { view, depth_ops, stencil_ops: None })
}

impl MotionPass {
    fn new(
        device: &wgpu::Device,
        part: SceneMotion,
        base: Vec<Vertex>,
        vertex_layout: wgpu::VertexBufferLayout<'_>,
        cull_mode: Option<wgpu::Face>,
    ) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("motion vectors"),
            source: wgpu::ShaderSource::Wgsl(include_str!("motion.wgsl").into()),
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("motion vectors"),
            layout: None,
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_motion"),
                compilation_options: Default::default(),
                buffers: &[Some(vertex_layout)],
            },
            primitive: wgpu::PrimitiveState { cull_mode, ..Default::default() },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: wgpu::TextureFormat::Depth32Float,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_motion"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::TextureFormat::Rgba32Float.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        let layout = pipeline.get_bind_group_layout(0);
        let uniforms = ["fixed", "moving"].map(|part| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(&format!("motion uniforms, {part} part")),
                size: std::mem::size_of::<MotionUniforms>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        });
        let groups = std::array::from_fn(|k| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("motion vectors"),
                layout: &layout,
                entries: &[wgpu::BindGroupEntry { binding: 0, resource: uniforms[k].as_entire_binding() }],
            })
        });
        MotionPass {
            part,
            base,
            time: std::sync::atomic::AtomicU32::new(0),
            pipeline,
            uniforms,
            groups,
            states: std::sync::Mutex::new(None),
        }
    }

    /// Moves the part to `time` (and asks for the shadow map again) and
    /// writes the uniforms of the motion since the last (camera, time) drawn.
    fn prepare(
        &self,
        queue: &wgpu::Queue,
        vertices: &wgpu::Buffer,
        camera: &Camera,
        time: u32,
        shadow_rendered: &std::sync::atomic::AtomicBool,
    ) {
        use std::sync::atomic::Ordering;
        if self.time.swap(time, Ordering::Relaxed) != time {
            let offset = self.part.offset(time);
            let moved: Vec<Vertex> = self
                .base
                .iter()
                .map(|v| Vertex { position: (Vec3::from(v.position) + offset).to_array(), ..*v })
                .collect();
            let at = (self.part.first_vertex * std::mem::size_of::<Vertex>()) as u64;
            queue.write_buffer(vertices, at, bytemuck::cast_slice(&moved));
            shadow_rendered.store(false, Ordering::Relaxed);
        }
        let mut states = self.states.lock().unwrap_or_else(|e| e.into_inner());
        let now = (*camera, time);
        let s = states.get_or_insert([now, now]);
        if s[1] != now {
            *s = [s[1], now];
        }
        let (previous, then) = s[0];
        let moved = self.part.offset(time) - self.part.offset(then);
        for (k, buffer) in self.uniforms.iter().enumerate() {
            let u = MotionUniforms {
                view_proj: (camera.proj * camera.view).to_cols_array_2d(),
                previous_view_proj: (previous.proj * previous.view).to_cols_array_2d(),
                moved: if k == 1 { [moved.x, moved.y, moved.z, 0.0] } else { [0.0; 4] },
            };
            queue.write_buffer(buffer, 0, bytemuck::bytes_of(&u));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Vec2, Vec4};

    /// The moving scene's motion vectors, against the motion computed from
    /// the G-buffer's depth, the two cameras and the part's offsets: the
    /// sliding block moves by its offset, everything else by the camera.
    #[test]
    fn motion_vectors_follow_the_moving_part_and_the_camera() {
        let gpu = ssgi::Gpu::new().unwrap_or_else(|e| panic!("{e}"));
        let scene = Scene::load(super::super::MOVING).unwrap_or_else(|e| panic!("{e}"));
        let part = scene.motion.clone().unwrap_or_else(|| panic!("the moving scene has no moving part"));
        let (w, h) = (160u32, 120u32);
        let renderer = Renderer::new(&gpu.device, &gpu.queue, &crate::DEFAULT_VARIANTS, &scene, w, h)
            .unwrap_or_else(|e| panic!("{e}"));
        let then = scene.camera(w, h);
        let turn = glam::Quat::from_rotation_y(2f32.to_radians());
        let eye = scene.target + turn * (scene.eye - scene.target);
        let now = Camera { view: Mat4::look_at_rh(eye, scene.target, Vec3::Y), ..then };
        for (camera, time) in [(then, 0u32), (now, 4)] {
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            renderer.encode_at(&mut encoder, &camera, time);
            gpu.queue.submit([encoder.finish()]);
        }
        let depth = gpu.read_texture(&renderer.gbuffer.depth).unwrap_or_else(|e| panic!("{e}"));
        let motion = renderer.gbuffer.motion.as_ref().unwrap_or_else(|| panic!("no motion vectors"));
        let motion = gpu.read_texture(&motion.0).unwrap_or_else(|e| panic!("{e}"));
        let moved = part.offset(4) - part.offset(0);
        let moved_part = scene.at(4).mesh.positions[part.first_vertex..].to_vec();
        let (lo, hi) =
            moved_part.iter().fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| (lo.min((*p).into()), hi.max((*p).into())));
        let inverse = (now.proj * now.view).inverse();
        let (mut on_part, mut agree, mut covered) = (0usize, 0usize, 0usize);
        for i in 0..(w * h) as usize {
            if depth[i] == now.far_depth() {
                continue;
            }
            covered += 1;
            let uv = (Vec2::new((i as u32 % w) as f32, (i as u32 / w) as f32) + 0.5) / Vec2::new(w as f32, h as f32);
            let p = inverse * Vec4::new(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, depth[i], 1.0);
            let p = p.truncate() / p.w;
            // Inside the moved block's bounds (a little inset, off its faces' neighbours).
            let inside =
                p.cmpgt(lo + 1.0).all() && p.cmplt(hi - 1.0).all() || (p.y - hi.y).abs() < 1.0 && p.cmpgt(lo).all();
            let earlier = if inside { p - moved } else { p };
            let clip = then.proj * then.view * earlier.extend(1.0);
            let expected = uv - Vec2::new(0.5 + 0.5 * clip.x / clip.w, 0.5 - 0.5 * clip.y / clip.w);
            let got = Vec2::new(motion[4 * i], motion[4 * i + 1]);
            on_part += usize::from(inside);
            agree += usize::from(
                (got - expected).abs().max_element() < 1e-4 && (motion[4 * i + 2] - clip.w).abs() < 1e-3 * clip.w,
            );
        }
        assert!(on_part * 50 > covered, "only {on_part} of {covered} pixels show the block");
        // The rest lie on the block's silhouette, where either side may be drawn.
        assert!(agree * 100 > covered * 97, "{agree} of {covered} pixels have the expected motion");
    }
}
