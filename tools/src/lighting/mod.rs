//! The app's own full-resolution lighting pass (lighting.wgsl), as an app
//! that embeds ssgi has one: a full-screen fragment pass that reads the
//! G-buffer at each pixel and lights it with direct light plus the ambient
//! term of ssgi's in-app resolve ([`ssgi::AmbientModule`]), appended to its
//! source. `ssgi render --outputs ambient`, the viewer's final image and the
//! bench run it; without GI (the module's unoccluded ambient, or the flat
//! one of flat_ambient.wgsl) it is what the bench measures ssgi's function
//! against.

use crate::Error;
use ssgi::passes::layout_entry;
use ssgi::registry::BindingType;
use ssgi::{AmbientModule, Inputs};
use wgpu::util::DeviceExt;

/// The lighting (`fn app_radiance(pixel: vec2<u32>) -> vec4<f32>`, its
/// G-buffer in group 0), to follow the ambient module (group 1).
pub const SOURCE: &str = include_str!("lighting.wgsl");

/// The layout of the lighting's G-buffer (group 0): depth, normals, albedo, direct light.
pub fn gbuffer_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let visibility = wgpu::ShaderStages::FRAGMENT;
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("app lighting g-buffer"),
        entries: &(0..4).map(|b| layout_entry(b, BindingType::Texture, visibility)).collect::<Vec<_>>(),
    })
}

/// The G-buffer group of `inputs` (albedo and direct light required).
pub fn gbuffer_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    inputs: &Inputs,
) -> Result<wgpu::BindGroup, Error> {
    let missing = |what| Error::invalid("inputs", format!("no {what}"), "albedo and direct light for the lighting");
    let views = [
        inputs.depth,
        inputs.normals,
        inputs.albedo.ok_or_else(|| missing("albedo"))?,
        inputs.direct_light.ok_or_else(|| missing("direct light"))?,
    ];
    let entries: Vec<_> = views
        .iter()
        .enumerate()
        .map(|(b, view)| wgpu::BindGroupEntry { binding: b as u32, resource: wgpu::BindingResource::TextureView(view) })
        .collect();
    Ok(device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("app lighting g-buffer"),
        layout,
        entries: &entries,
    }))
}

/// The lighting's format: the pipeline's own lighting target's.
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// What the lighting pass takes its ambient term from.
pub enum Ambient<'a> {
    /// ssgi's in-app resolve.
    Gi(&'a AmbientModule),
    /// The same module's environment, unoccluded (`ssgi_unoccluded_ambient`):
    /// the app's pass without GI, with its sky and its normal's lighting.
    /// It takes the same bind group as `Gi`, and reads none of its textures.
    Unoccluded(&'a AmbientModule),
    /// A flat ambient irradiance and sky (rgb): the cheapest pass without GI.
    Flat { irradiance: [f32; 3], sky: [f32; 3] },
}

/// The app's lighting pass for one ambient term, into `format`.
pub struct AppLighting {
    pipeline: wgpu::RenderPipeline,
    gbuffer_layout: wgpu::BindGroupLayout,
    /// Without GI: the flat ambient's bind group (group 1).
    flat: Option<wgpu::BindGroup>,
}

impl AppLighting {
    pub fn new(device: &wgpu::Device, ambient: Ambient, format: wgpu::TextureFormat) -> Self {
        let own = format!("{SOURCE}\n{}", include_str!("lighting_pass.wgsl"));
        let visibility = wgpu::ShaderStages::FRAGMENT;
        let gbuffer_layout = gbuffer_layout(device);
        let unoccluded = matches!(ambient, Ambient::Unoccluded(_));
        let (source, ambient_layout, flat) = match ambient {
            // The include step: the module first, its bindings in group 1.
            Ambient::Gi(module) | Ambient::Unoccluded(module) => {
                (format!("{}\n{own}", module.source(1)), module.bind_group_layout().clone(), None)
            }
            Ambient::Flat { irradiance, sky } => {
                let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                    label: Some("app lighting flat ambient"),
                    entries: &[layout_entry(0, BindingType::Uniform, visibility)],
                });
                let values = [irradiance[0], irradiance[1], irradiance[2], 0.0, sky[0], sky[1], sky[2], 0.0];
                let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("app lighting flat ambient"),
                    contents: bytemuck::cast_slice(&values),
                    usage: wgpu::BufferUsages::UNIFORM,
                });
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("app lighting flat ambient"),
                    layout: &layout,
                    entries: &[wgpu::BindGroupEntry { binding: 0, resource: buffer.as_entire_binding() }],
                });
                (format!("{}\n{own}", include_str!("flat_ambient.wgsl")), layout, Some(group))
            }
        };
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("app lighting"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("app lighting"),
            bind_group_layouts: &[Some(&gbuffer_layout), Some(&ambient_layout)],
            immediate_size: 0,
        });
        let constants = [("UNOCCLUDED", if unoccluded { 1.0 } else { 0.0 })];
        let pipeline = full_screen_pipeline_with(device, "app lighting", &layout, &module, format, &constants);
        AppLighting { pipeline, gbuffer_layout, flat }
    }

    /// Encodes the pass over `target` from the G-buffer of `inputs` (albedo
    /// and direct light required), with `ambient` the in-app resolve's bind
    /// group of this frame (`Pipeline::ambient_bind_group`; `None` without GI).
    pub fn encode(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        inputs: &Inputs,
        ambient: Option<&wgpu::BindGroup>,
        target: &wgpu::TextureView,
    ) -> Result<(), Error> {
        let gbuffer = gbuffer_group(device, &self.gbuffer_layout, inputs)?;
        let ambient = ambient.or(self.flat.as_ref()).ok_or_else(|| {
            Error::invalid("ambient", "no bind group", "the in-app resolve's bind group (Pipeline::ambient_bind_group)")
        })?;
        let mut pass = full_screen_pass(encoder, "app lighting", target);
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &gbuffer, &[]);
        pass.set_bind_group(1, ambient, &[]);
        pass.draw(0..3, 0..1);
        Ok(())
    }
}

/// A pipeline of `module`'s `vs_main` (one triangle over the target) and
/// `fs_main` into `format`: the lighting pass's, and the viewer's display passes'.
pub fn full_screen_pipeline(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    full_screen_pipeline_with(device, label, layout, module, format, &[])
}

/// The same, with `fs_main`'s pipeline-overridable constants.
fn full_screen_pipeline_with(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    format: wgpu::TextureFormat,
    constants: &[(&str, f64)],
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_main"),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            targets: &[Some(format.into())],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// A render pass over all of `target`, cleared first.
pub fn full_screen_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    target: &wgpu::TextureView,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: target,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::BLACK), store: wgpu::StoreOp::Store },
        })],
        ..Default::default()
    })
}
