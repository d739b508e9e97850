//! Embedding ssgi in an app that has its own renderer: this example makes its
//! own device and its own G-buffer (a sphere on a floor, ray-cast on the CPU
//! and uploaded), generates only the variants it needs, runs SSDO at half
//! resolution up to the compute resolution, and resolves the GI inside its
//! own full-screen lighting pass with ssgi's in-app resolve (no
//! full-resolution pass of ssgi's). It writes the lit image to `out/embed.ppm`.
//!
//! cargo run --release --manifest-path examples/embed/Cargo.toml

use ssgi::glam::{Mat4, Vec3, Vec4};
use ssgi::wgpu;

// Only what this app runs: SSDO, 10 samples, 5x5 filter, 3x3 upsampling from
// 1/2, and the in-app resolve's module of that configuration.
static VARIANTS: ssgi::Registry = ssgi::variants! {
    method: [ssdo],
    samples: [10],
    filter_kernel: [5],
    upsample_kernel: [3],
    scale: [2],
};

/// The app's own lighting pass: its G-buffer in group 0, ssgi's module (in
/// group 1) appended before it, which declares `ssgi_ambient`, `ssgi_is_sky`
/// and `ssgi_sky`.
const LIGHTING: &str = r#"
@group(0) @binding(0) var depth_tex: texture_2d<f32>;
@group(0) @binding(1) var normal_tex: texture_2d<f32>;
@group(0) @binding(2) var albedo_tex: texture_2d<f32>;
@group(0) @binding(3) var direct_tex: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let pixel = vec2<u32>(position.xy);
    let depth = textureLoad(depth_tex, pixel, 0).r;
    if (ssgi_is_sky(depth)) {
        return vec4<f32>(ssgi_sky(pixel), 1.0);
    }
    let normal = textureLoad(normal_tex, pixel, 0).xyz;
    let albedo = textureLoad(albedo_tex, pixel, 0).rgb;
    let direct = textureLoad(direct_tex, pixel, 0).rgb;
    return vec4<f32>(direct + ssgi_ambient(pixel, depth, normal, albedo), 1.0);
}
"#;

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

    // ssgi up to the compute resolution, and its in-app resolve for the app's
    // own pass. The grid's one configuration (SSDO, 10 samples, 5x5, 3x3 from 1/2).
    let config = ssgi::Config { radius: 0.6, outputs: ssgi::Outputs::AMBIENT, ..VARIANTS.config() };
    let inputs = ssgi::Inputs {
        depth: &depth,
        normals: &normals,
        albedo: None,
        direct_light: Some(&direct), // SSDO's bounce reads it
        motion: None,
        back_depth: None,
        camera,
        frame: 0,
    };
    let pipeline = ssgi::Pipeline::new(&device, &queue, &VARIANTS, config, &inputs)?;
    let ambient = pipeline.ambient().ok_or("the in-app resolve was asked for")?;

    // The include step: ssgi's module with its bindings in group 1, then the
    // app's shader; the module's layout at index 1 of the app's pipeline layout.
    let source = format!("{}\n{LIGHTING}", ambient.source(1));
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("app lighting"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let texture_entry = |binding| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    };
    let gbuffer_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("app g-buffer"),
        entries: &[texture_entry(0), texture_entry(1), texture_entry(2), texture_entry(3)],
    });
    let gbuffer_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("app g-buffer"),
        layout: &gbuffer_layout,
        entries: &[&depth, &normals, &albedo, &direct]
            .iter()
            .enumerate()
            .map(|(i, view)| wgpu::BindGroupEntry {
                binding: i as u32,
                resource: wgpu::BindingResource::TextureView(view),
            })
            .collect::<Vec<_>>(),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("app lighting"),
        bind_group_layouts: &[Some(&gbuffer_layout), Some(ambient.bind_group_layout())],
        immediate_size: 0,
    });
    let format = wgpu::TextureFormat::Rgba16Float;
    let app_lighting = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("app lighting"),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(format.into())],
        }),
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    });
    let lit = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("lit"),
        size: wgpu::Extent3d { width: W, height: H, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let lit_view = lit.create_view(&Default::default());

    // One frame: ssgi's passes, then the app's lighting with this frame's bind group.
    let mut encoder = device.create_command_encoder(&Default::default());
    pipeline.encode(&mut encoder, &inputs)?;
    let ambient_group = pipeline.ambient_bind_group()?;
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("app lighting"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &lit_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::BLACK), store: wgpu::StoreOp::Store },
            })],
            ..Default::default()
        });
        pass.set_pipeline(&app_lighting);
        pass.set_bind_group(0, &gbuffer_group, &[]);
        pass.set_bind_group(1, &ambient_group, &[]);
        pass.draw(0..3, 0..1);
    }
    queue.submit([encoder.finish()]);

    let pixels = read_rgba16f(&device, &queue, &lit)?;
    // A binary PPM: the app's own image writer, tone-mapped and sRGB-encoded.
    let mut ppm = format!("P6\n{W} {H}\n255\n").into_bytes();
    ppm.extend(pixels.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).map(|v| (tonemap(v) * 255.0 + 0.5) as u8));
    std::fs::create_dir_all("out")?;
    std::fs::write("out/embed.ppm", ppm)?;
    println!(
        "ssgi passes {:?}, then the app's lighting with {}; wrote out/embed.ppm",
        pipeline.pass_names(),
        ambient.name()
    );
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
