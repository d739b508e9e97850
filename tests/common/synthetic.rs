//! A G-buffer made without a rasteriser: a floor, a sphere resting on it and
//! a box whose front face makes a depth step, ray-cast on the CPU for any
//! camera and uploaded as an app would (R32Float hardware depth, Rgba32Float
//! normals, albedo and direct light).

use glam::{Mat4, Vec3, Vec4};
use ssgi::reference::Image;
use ssgi::{Camera, Config, Gpu, Inputs, Registry};

pub struct Texel {
    pub depth: f32,
    /// World position of the surface (0 on the background).
    pub position: Vec3,
    pub normal: [f32; 4],
    pub albedo: [f32; 4],
    pub direct: [f32; 4],
    /// The back-face layer (`Inputs::back_depth`): the far plane, no back
    /// face anywhere, unless a test sets one.
    pub back_depth: f32,
}

pub struct SyntheticGBuffer {
    pub width: u32,
    pub height: u32,
    pub camera: Camera,
    pub texels: Vec<Texel>,
}

pub fn camera(eye: Vec3, target: Vec3, proj: Mat4) -> Camera {
    Camera { view: Mat4::look_at_rh(eye, target, Vec3::Y), proj }
}

pub fn standard_camera(width: u32, height: u32) -> Camera {
    let aspect = width as f32 / height as f32;
    camera(Vec3::new(0.5, 2.0, 5.0), Vec3::new(0.0, 0.6, 0.0), Mat4::perspective_rh(0.9, aspect, 0.1, 100.0))
}

/// Nearest hit of the ray with the scene, its box moved by `box_shift`
/// along x: (t, normal, albedo).
pub fn hit(eye: Vec3, dir: Vec3, box_shift: f32) -> Option<(f32, Vec3, Vec3)> {
    let mut best: Option<(f32, Vec3, Vec3)> = None;
    let mut take = |t: f32, n: Vec3, a: Vec3| {
        if t > 0.0 && t.is_finite() && best.is_none_or(|b| t < b.0) {
            best = Some((t, n, a));
        }
    };
    // Floor y = 0, within |x|, |z| < 6.
    if dir.y < 0.0 {
        let t = -eye.y / dir.y;
        let p = eye + dir * t;
        if p.x.abs() < 6.0 && p.z.abs() < 6.0 {
            take(t, Vec3::Y, Vec3::splat(0.7));
        }
    }
    // Sphere of radius 0.6 at (-0.8, 0.6, 0).
    let c = Vec3::new(-0.8, 0.6, 0.0);
    let b = dir.dot(eye - c);
    let disc = b * b - (eye - c).length_squared() + 0.36;
    if disc > 0.0 {
        let t = -b - disc.sqrt();
        take(t, (eye + dir * t - c).normalize(), Vec3::new(0.8, 0.3, 0.2));
    }
    // Box [0.3, 1.5] × [0, 1.2] × [-0.6, 0.6] (slab test).
    let shift = Vec3::new(box_shift, 0.0, 0.0);
    let (lo, hi) = (Vec3::new(0.3, 0.0, -0.6) + shift, Vec3::new(1.5, 1.2, 0.6) + shift);
    let inv = dir.recip();
    let (t0, t1) = ((lo - eye) * inv, (hi - eye) * inv);
    let (tmin, tmax) = (t0.min(t1), t0.max(t1));
    let (enter, exit) = (tmin.max_element(), tmax.min_element());
    if enter < exit && enter > 0.0 {
        let axis = if enter == tmin.x {
            0
        } else if enter == tmin.y {
            1
        } else {
            2
        };
        let mut n = Vec3::ZERO;
        n[axis] = -dir[axis].signum();
        take(enter, n, Vec3::new(0.3, 0.6, 0.3));
    }
    best
}

impl SyntheticGBuffer {
    pub fn new(width: u32, height: u32, camera: Camera) -> Self {
        Self::with_box_shift(width, height, camera, 0.0)
    }

    /// The scene with its box moved by `box_shift` along x (a moving object).
    pub fn with_box_shift(width: u32, height: u32, camera: Camera, box_shift: f32) -> Self {
        let view_proj = camera.proj * camera.view;
        let inv = view_proj.inverse();
        let eye = camera.view.inverse().w_axis.truncate();
        let far = camera.far_depth();
        let sun = Vec3::new(0.4, 0.8, 0.45).normalize();
        let mut texels = Vec::with_capacity((width * height) as usize);
        for y in 0..height {
            for x in 0..width {
                let ndc = Vec4::new(
                    (x as f32 + 0.5) / width as f32 * 2.0 - 1.0,
                    1.0 - (y as f32 + 0.5) / height as f32 * 2.0,
                    0.5,
                    1.0,
                );
                let p = inv * ndc;
                let dir = (p.truncate() / p.w - eye).normalize();
                texels.push(match hit(eye, dir, box_shift) {
                    Some((t, n, a)) => {
                        let clip = view_proj * (eye + dir * t).extend(1.0);
                        Texel {
                            depth: clip.z / clip.w,
                            position: eye + dir * t,
                            normal: n.extend(0.0).to_array(),
                            albedo: a.extend(1.0).to_array(),
                            direct: (a * 0.6 * n.dot(sun).max(0.0)).extend(1.0).to_array(),
                            back_depth: far,
                        }
                    }
                    None => {
                        let black = [0.0; 4];
                        Texel {
                            depth: far,
                            position: Vec3::ZERO,
                            normal: black,
                            albedo: black,
                            direct: black,
                            back_depth: far,
                        }
                    }
                });
            }
        }
        SyntheticGBuffer { width, height, camera, texels }
    }

    pub fn is_background(&self, i: usize) -> bool {
        self.texels[i].depth == self.camera.far_depth()
    }
}

/// What a run produced, read back.
pub struct Outputs {
    pub occlusion: Option<Image>,
    pub bounce: Option<Image>,
    pub lighting: Option<Image>,
    /// With the in-app resolve: the app's lighting pass (tools/src/lighting) with the module.
    pub app_lighting: Option<Image>,
    pub raw: Option<Image>,
    pub filtered: Option<Image>,
    pub bent_normals: Option<Image>,
}

fn upload(gpu: &Gpu, w: u32, h: u32, format: wgpu::TextureFormat, bytes: &[u8], texel: u32) -> wgpu::TextureView {
    let usage = wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST;
    let t = ssgi::gpu::texture_2d(&gpu.device, "synthetic g-buffer", (w, h), format, usage);
    gpu.queue.write_texture(
        t.as_image_copy(),
        bytes,
        wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(w * texel), rows_per_image: None },
        t.size(),
    );
    t.create_view(&Default::default())
}

/// The G-buffer's textures on the GPU.
pub struct Uploaded {
    depth: wgpu::TextureView,
    normals: wgpu::TextureView,
    albedo: wgpu::TextureView,
    direct: wgpu::TextureView,
    back_depth: wgpu::TextureView,
}

impl Uploaded {
    pub fn inputs(&self, camera: Camera) -> Inputs<'_> {
        Inputs {
            depth: &self.depth,
            normals: &self.normals,
            albedo: Some(&self.albedo),
            direct_light: Some(&self.direct),
            motion: None,
            back_depth: Some(&self.back_depth),
            camera,
            frame: 0,
        }
    }
}

impl SyntheticGBuffer {
    pub fn upload(&self, gpu: &Gpu) -> Uploaded {
        let (w, h) = (self.width, self.height);
        let depth: Vec<f32> = self.texels.iter().map(|t| t.depth).collect();
        let back_depth: Vec<f32> = self.texels.iter().map(|t| t.back_depth).collect();
        let rgba = |f: fn(&Texel) -> [f32; 4]| self.texels.iter().flat_map(f).collect::<Vec<f32>>();
        let f32x4 = wgpu::TextureFormat::Rgba32Float;
        Uploaded {
            depth: upload(gpu, w, h, wgpu::TextureFormat::R32Float, bytemuck::cast_slice(&depth), 4),
            normals: upload(gpu, w, h, f32x4, bytemuck::cast_slice(&rgba(|t| t.normal)), 16),
            albedo: upload(gpu, w, h, f32x4, bytemuck::cast_slice(&rgba(|t| t.albedo)), 16),
            direct: upload(gpu, w, h, f32x4, bytemuck::cast_slice(&rgba(|t| t.direct)), 16),
            back_depth: upload(gpu, w, h, wgpu::TextureFormat::R32Float, bytemuck::cast_slice(&back_depth), 4),
        }
    }
}

/// Runs `config` on the G-buffer and reads every output back; panics with the
/// error on any failure, wgpu validation errors included.
pub fn run(gpu: &super::TestGpu, registry: &Registry, config: Config, g: &SyntheticGBuffer) -> Outputs {
    let (w, h) = (g.width, g.height);
    let textures = g.upload(gpu);
    let inputs = textures.inputs(g.camera);
    let pipeline = gpu.pipeline(registry, config, &inputs).unwrap_or_else(|e| panic!("{e}"));
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    pipeline.encode(&mut encoder, &inputs).unwrap_or_else(|e| panic!("{e}"));
    // The in-app resolve: the app's own lighting pass, after ssgi's.
    let app_target = pipeline.ambient().map(|module| {
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
        let target = ssgi::gpu::texture_2d(&gpu.device, "app lighting", (w, h), ssgi_tools::lighting::FORMAT, usage);
        let group = pipeline.ambient_bind_group().unwrap_or_else(|e| panic!("{e}"));
        let view = target.create_view(&Default::default());
        let lighting = gpu.app_lighting(module);
        lighting.encode(&gpu.device, &mut encoder, &inputs, Some(&group), &view).unwrap_or_else(|e| panic!("{e}"));
        target
    });
    gpu.queue.submit([encoder.finish()]);
    gpu.finish().unwrap_or_else(|e| panic!("{config:?} at {w}x{h}: {e}"));
    let read = |t: Option<&wgpu::Texture>| t.map(|t| super::read(gpu, t));
    Outputs {
        occlusion: read(pipeline.occlusion()),
        bounce: read(pipeline.bounce()),
        lighting: read(pipeline.lighting()),
        app_lighting: read(app_target.as_ref()),
        raw: read(pipeline.target(ssgi::Target::Raw)),
        filtered: read(pipeline.target(ssgi::Target::Filtered)),
        bent_normals: read(pipeline.bent_normals()),
    }
}

/// The stability invariants: every value finite, occlusion in [0, 1],
/// lighting and bounce ≥ 0.
pub fn assert_defined(out: &Outputs, what: &str) {
    let check = |img: &Option<Image>, name: &str, lo: f32, hi: f32, channels: &[usize]| {
        if let Some(img) = img {
            for (i, texel) in img.data.chunks_exact(img.channels).enumerate() {
                for &c in channels.iter().filter(|&&c| c < img.channels) {
                    let v = texel[c];
                    assert!(
                        v.is_finite() && v >= lo && v <= hi,
                        "{what}: {name}[{i}].{c} = {v}, expected in [{lo}, {hi}]"
                    );
                }
                for (c, v) in texel.iter().enumerate() {
                    assert!(v.is_finite(), "{what}: {name}[{i}].{c} = {v} is not finite");
                }
            }
        }
    };
    let occlusion_channel: &[usize] = match out.occlusion.as_ref().map(|o| o.channels) {
        Some(1) => &[0],
        _ => &[3],
    };
    check(&out.occlusion, "occlusion", 0.0, 1.0, occlusion_channel);
    check(&out.occlusion, "occlusion (irradiance)", 0.0, f32::MAX, &[0, 1, 2]);
    check(&out.bounce, "bounce", 0.0, f32::MAX, &[0, 1, 2]);
    check(&out.lighting, "lighting", 0.0, f32::MAX, &[0, 1, 2]);
    check(&out.app_lighting, "the app's lighting with the in-app resolve", 0.0, f32::MAX, &[0, 1, 2]);
}
