//! The static registry that `ssgi::variants!` expands to: variant key →
//! WGSL source, entry point, workgroup size and the bindings it expects.

use crate::{Error, Method};

/// Which pass a variant implements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PassKind {
    /// Scene renderer: shadow map.
    Shadow,
    /// Scene renderer: G-buffer raster.
    Gbuffer,
    /// Depth and normals to the compute resolution.
    Downsample,
    /// The importance map (the paper's preprocessing step).
    Importance,
    /// Tile classification and indirect arguments.
    Classify,
    /// Screen-space ambient occlusion.
    Ssao,
    /// Screen-space directional occlusion with one bounce.
    Ssdo,
    /// Geometry-aware bilateral filter.
    Filter,
    /// Joint bilateral upsampling.
    Upsample,
    /// Final lighting from the full-resolution outputs.
    Composite,
    /// Joint bilateral upsampling fused with the final lighting.
    Resolve,
    /// The texture fetch rate microbenchmark (bench only).
    FetchRate,
}

impl PassKind {
    /// Lower-case name, as `ssgi variants list` prints it.
    pub fn name(self) -> &'static str {
        match self {
            PassKind::Shadow => "shadow",
            PassKind::Gbuffer => "gbuffer",
            PassKind::Downsample => "downsample",
            PassKind::Importance => "importance",
            PassKind::Classify => "classify",
            PassKind::Ssao => "ssao",
            PassKind::Ssdo => "ssdo",
            PassKind::Filter => "filter",
            PassKind::Upsample => "upsample",
            PassKind::Composite => "composite",
            PassKind::Resolve => "resolve",
            PassKind::FetchRate => "fetch_rate",
        }
    }
}

/// Shader stage of a variant's entry point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Vertex,
    Fragment,
    Compute,
}

impl Stage {
    pub fn naga(self) -> naga::ShaderStage {
        match self {
            Stage::Vertex => naga::ShaderStage::Vertex,
            Stage::Fragment => naga::ShaderStage::Fragment,
            Stage::Compute => naga::ShaderStage::Compute,
        }
    }
}

/// What a binding holds, as reflected from the validated module.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BindingType {
    Uniform,
    Storage {
        read_only: bool,
    },
    /// `texture_2d<f32>`, bound as unfilterable float (depth included).
    Texture,
    /// `texture_depth_2d`.
    DepthTexture,
    /// Write-only storage texture.
    StorageTexture {
        format: wgpu::TextureFormat,
    },
    /// Non-filtering sampler.
    Sampler,
    ComparisonSampler,
}

/// One binding a variant expects.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Binding {
    pub group: u32,
    pub binding: u32,
    /// The WGSL variable's name; the runtime binds resources by it.
    pub name: &'static str,
    pub ty: BindingType,
}

/// One generated, validated shader variant.
#[derive(Clone, Copy, Debug)]
pub struct Variant {
    pub key: &'static str,
    pub pass: PassKind,
    /// The template file it was generated from.
    pub template: &'static str,
    pub wgsl: &'static str,
    pub entry_point: &'static str,
    pub stage: Stage,
    pub workgroup_size: [u32; 3],
    /// Bindings its entry point uses, sorted by (group, binding).
    pub bindings: &'static [Binding],
}

/// The grid a registry was generated from.
#[derive(Clone, Copy, Debug)]
pub struct Grid {
    pub methods: &'static [Method],
    pub samples: &'static [u32],
    pub filter_kernels: &'static [u32],
    pub upsample_kernels: &'static [u32],
    pub scales: &'static [u32],
    pub tile_sizes: &'static [u32],
    pub adaptive: bool,
    pub gbuffer: bool,
    pub filter_2d: bool,
    /// Whether the generic variants were generated (`generic: true`).
    pub generic: bool,
}

/// The variants one `ssgi::variants!` invocation generated.
#[derive(Clone, Copy, Debug)]
pub struct Registry {
    pub grid: Grid,
    pub variants: &'static [Variant],
}

impl Registry {
    /// The variant of `key`, or an error listing the keys that were generated.
    pub fn get(&self, key: &str) -> Result<&'static Variant, Error> {
        self.variants.iter().find(|v| v.key == key).ok_or_else(|| Error::VariantNotGenerated {
            key: key.to_string(),
            generated: self.variants.iter().map(|v| v.key).collect::<Vec<_>>().join(", "),
        })
    }

    pub fn keys(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.variants.iter().map(|v| v.key)
    }
}
