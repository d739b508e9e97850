//! Embedding ssgi in an app that has its own renderer: this example makes its
//! own device and its own G-buffer (a sphere on a floor, ray-cast on the CPU
//! and uploaded), generates only the variants it needs, runs SSDO at half
//! resolution and writes the composite to `out/embed.ppm`.
//!
//! cargo run --release --manifest-path examples/embed/Cargo.toml

use ssgi::glam::{Mat4, Vec3, Vec4};
use ssgi::wgpu;

// Only what this app runs: SSDO, 10 samples, 5x5 filter, 3x3 upsampling from 1/2.
static VARIANTS: ssgi::Registry = ssgi::variants! {
    method: [ssdo],
    samples: [10],
    filter_kernel: [5],
    upsample_kernel: [3],
    scale: [2],
};

const W: u32 = 320;
const H: u32 = 240;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The app's device.
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle().with_env());
    let adapter = pollster::block_on(instance.request_adapter(&Default::default()))
        .map_err(|e| format!("no adapter ({e}); install mesa-vulkan-drivers for software Vulkan"))?;
    let (device, queue) = pollster::block_on(adapter.request_device(&Default::default()))?;

    // The app's G-buffer: hardware depth (R32Float), world normals, albedo, direct light.
    let camera = ssgi::Camera {
        view: Mat4::look_at_rh(Vec3::new(0.0, 1.6, 4.5), Vec3::new(0.0, 0.7, 0.0), Vec3::Y),
        proj: Mat4::perspective_rh(50f32.to_radians(), W as f32 / H as f32, 0.1, 50.0),
    };
    let gbuffer = ray_cast(&camera);
    let texture = |label, format, bytes: &[u8], bytes_per_texel: u32| {
        let t = device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d { width: W, height: H, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        queue.write_texture(
            t.as_image_copy(),
            bytes,
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(W * bytes_per_texel), rows_per_image: None },
            t.size(),
        );
        t.create_view(&Default::default())
    };
    let rgba = wgpu::TextureFormat::Rgba32Float;
    let depth = texture("depth", wgpu::TextureFormat::R32Float, bytemuck::cast_slice(&gbuffer.depth), 4);
    let normals = texture("normals", rgba, bytemuck::cast_slice(&gbuffer.normals), 16);
    let albedo = texture("albedo", rgba, bytemuck::cast_slice(&gbuffer.albedo), 16);
    let direct = texture("direct", rgba, bytemuck::cast_slice(&gbuffer.direct), 16);

    // ssgi: the lit composite out, alone (the fused resolve: the fewest passes and bytes).
    // The grid's one configuration (SSDO, 10 samples, 5x5, 3x3 from 1/2).
    let config = ssgi::Config { radius: 0.6, outputs: ssgi::Outputs::LIGHTING, ..VARIANTS.config() };
    let inputs = ssgi::Inputs {
        depth: &depth,
        normals: &normals,
        albedo: Some(&albedo),
        direct_light: Some(&direct),
        motion: None,
        camera,
        frame: 0,
    };
    let pipeline = ssgi::Pipeline::new(&device, &queue, &VARIANTS, config, &inputs)?;
    let mut encoder = device.create_command_encoder(&Default::default());
    pipeline.encode(&mut encoder, &inputs)?;
    queue.submit([encoder.finish()]);

    let lighting = pipeline.lighting().ok_or("the lighting was asked for")?;
    let pixels = read_rgba16f(&device, &queue, lighting)?;
    // A binary PPM: the app's own image writer, tone-mapped and sRGB-encoded.
    let mut ppm = format!("P6\n{W} {H}\n255\n").into_bytes();
    ppm.extend(pixels.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).map(|v| (tonemap(v) * 255.0 + 0.5) as u8));
    std::fs::create_dir_all("out")?;
    std::fs::write("out/embed.ppm", ppm)?;
    println!("passes {:?}; wrote out/embed.ppm", pipeline.pass_names());
    Ok(())
}

/// ACES (Narkowicz) at exposure 1.5, then the sRGB curve.
fn tonemap(v: f32) -> f32 {
    let x = (v * 1.5).max(0.0);
    let c = ((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

struct GBuffer {
    depth: Vec<f32>,
    normals: Vec<[f32; 4]>,
    albedo: Vec<[f32; 4]>,
    direct: Vec<[f32; 4]>,
}

/// A unit sphere at (0, 1, 0) on the floor y = 0, lit by a sun (no shadows).
fn ray_cast(camera: &ssgi::Camera) -> GBuffer {
    let inv = (camera.proj * camera.view).inverse();
    let eye = camera.view.inverse().w_axis.truncate();
    let sun = Vec3::new(0.5, 0.8, 0.3).normalize();
    let n = (W * H) as usize;
    let mut g = GBuffer {
        depth: vec![1.0; n],
        normals: vec![[0.0; 4]; n],
        albedo: vec![[0.0; 4]; n],
        direct: vec![[0.0; 4]; n],
    };
    for y in 0..H {
        for x in 0..W {
            let ndc = |z| {
                let p = inv
                    * Vec4::new(
                        (x as f32 + 0.5) / W as f32 * 2.0 - 1.0,
                        1.0 - (y as f32 + 0.5) / H as f32 * 2.0,
                        z,
                        1.0,
                    );
                p.truncate() / p.w
            };
            let dir = (ndc(1.0) - eye).normalize();
            let center = Vec3::Y;
            let b = dir.dot(eye - center);
            let disc = b * b - (eye - center).length_squared() + 1.0;
            let t_sphere = if disc > 0.0 { -b - disc.sqrt() } else { f32::INFINITY };
            let t_floor = if dir.y < 0.0 { -eye.y / dir.y } else { f32::INFINITY };
            let (t, normal, albedo) = if t_sphere < t_floor {
                let p = eye + dir * t_sphere;
                (t_sphere, (p - center).normalize(), Vec3::new(0.8, 0.3, 0.2))
            } else if t_floor.is_finite() && t_floor < 40.0 {
                (t_floor, Vec3::Y, Vec3::splat(0.75))
            } else {
                continue;
            };
            let i = (y * W + x) as usize;
            let clip = camera.proj * camera.view * (eye + dir * t).extend(1.0);
            g.depth[i] = clip.z / clip.w;
            g.normals[i] = normal.extend(0.0).to_array();
            g.albedo[i] = albedo.extend(1.0).to_array();
            g.direct[i] = (albedo * 0.8 * normal.dot(sun).max(0.0)).extend(1.0).to_array();
        }
    }
    g
}

fn read_rgba16f(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<Vec<f32>, Box<dyn std::error::Error>> {
    let row = W * 8;
    let padded = row.div_ceil(256) * 256;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: u64::from(padded * H),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(padded), rows_per_image: None },
        },
        texture.size(),
    );
    queue.submit([encoder.finish()]);
    buffer.map_async(wgpu::MapMode::Read, .., |_| {});
    device.poll(wgpu::PollType::wait_indefinitely())?;
    let data = buffer.get_mapped_range(..)?;
    Ok((0..H as usize)
        .flat_map(|y| {
            data[y * padded as usize..][..row as usize]
                .chunks_exact(2)
                .map(|c| half::f16::from_le_bytes([c[0], c[1]]).to_f32())
                .collect::<Vec<_>>()
        })
        .collect())
}
