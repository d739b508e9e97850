//! Pipelines and bind groups built from what a variant's reflection says it
//! binds, so a template and its Rust side cannot drift apart.

use crate::registry::{BindingType, Stage, Variant};
use crate::Error;

/// The layout entry of a binding of type `ty`, as ssgi binds it (textures
/// unfilterable, samplers non-filtering), visible to `visibility`.
pub fn layout_entry(binding: u32, ty: BindingType, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    let ty = match ty {
        BindingType::Uniform => wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        BindingType::Storage { read_only } => wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        BindingType::Texture => wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        BindingType::DepthTexture => wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Depth,
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        BindingType::StorageTexture { format } => wgpu::BindingType::StorageTexture {
            access: wgpu::StorageTextureAccess::WriteOnly,
            format,
            view_dimension: wgpu::TextureViewDimension::D2,
        },
        BindingType::Sampler => wgpu::BindingType::Sampler(wgpu::SamplerBindingType::NonFiltering),
        BindingType::ComparisonSampler => wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
    };
    wgpu::BindGroupLayoutEntry { binding, visibility, ty, count: None }
}

fn visibility(stage: Stage) -> wgpu::ShaderStages {
    match stage {
        Stage::Vertex => wgpu::ShaderStages::VERTEX,
        Stage::Fragment => wgpu::ShaderStages::FRAGMENT,
        Stage::Compute => wgpu::ShaderStages::COMPUTE,
        // The app's pass that includes it: a fragment or a compute shader.
        Stage::Module => wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::COMPUTE,
    }
}

/// The group-0 layout of the union of `variants`' bindings (one variant for
/// a compute pass; vertex and fragment for a render pass).
pub fn group_layout(device: &wgpu::Device, label: &str, variants: &[&Variant]) -> wgpu::BindGroupLayout {
    let mut entries: Vec<wgpu::BindGroupLayoutEntry> = Vec::new();
    for v in variants {
        for b in v.bindings.iter().filter(|b| b.group == 0) {
            match entries.iter_mut().find(|e| e.binding == b.binding) {
                Some(e) => e.visibility |= visibility(v.stage),
                None => entries.push(layout_entry(b.binding, b.ty, visibility(v.stage))),
            }
        }
    }
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries: &entries })
}

/// The shader module of `variant`'s WGSL.
pub fn shader_module(device: &wgpu::Device, variant: &Variant) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(variant.name),
        source: wgpu::ShaderSource::Wgsl(variant.wgsl.into()),
    })
}

/// A compute pipeline and its group-0 layout for `variant`.
pub fn compute_pipeline(device: &wgpu::Device, variant: &Variant) -> (wgpu::ComputePipeline, wgpu::BindGroupLayout) {
    let layout = group_layout(device, variant.name, &[variant]);
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(variant.name),
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let module = shader_module(device, variant);
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(variant.name),
        layout: Some(&pipeline_layout),
        module: &module,
        entry_point: Some(variant.entry_point),
        compilation_options: Default::default(),
        cache: None,
    });
    (pipeline, layout)
}

/// A resource that can be bound by name.
pub enum Resource<'a> {
    /// A whole buffer.
    Buffer(&'a wgpu::Buffer),
    /// A buffer from `offset`, `size` bytes.
    BufferRange(&'a wgpu::Buffer, u64, u64),
    /// A texture view.
    View(&'a wgpu::TextureView),
    /// A sampler.
    Sampler(&'a wgpu::Sampler),
}

/// A bind group for every group-0 binding of `variants`, looked up by name.
pub fn bind_group<'a>(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    variants: &[&'static Variant],
    lookup: impl Fn(&str) -> Option<Resource<'a>>,
) -> Result<wgpu::BindGroup, Error> {
    let mut entries: Vec<wgpu::BindGroupEntry> = Vec::new();
    for v in variants {
        for b in v.bindings.iter().filter(|b| b.group == 0) {
            if entries.iter().any(|e| e.binding == b.binding) {
                continue;
            }
            let resource = match lookup(b.name).ok_or(Error::UnboundResource { key: v.name, name: b.name })? {
                Resource::Buffer(buf) => buf.as_entire_binding(),
                Resource::BufferRange(buf, offset, size) => wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: buf,
                    offset,
                    size: wgpu::BufferSize::new(size),
                }),
                Resource::View(view) => wgpu::BindingResource::TextureView(view),
                Resource::Sampler(s) => wgpu::BindingResource::Sampler(s),
            };
            entries.push(wgpu::BindGroupEntry { binding: b.binding, resource });
        }
    }
    Ok(device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(variants[0].name),
        layout,
        entries: &entries,
    }))
}
