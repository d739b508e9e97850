//! The static registry that `ssgi::variants!` expands to: variant key →
//! WGSL source, entry point, workgroup size and the bindings it expects.

use crate::{Config, Error, Samples};
use std::collections::HashMap;
use std::sync::OnceLock;

pub use crate::variant_key::{Key, PassKind};
/// The grid a registry was generated from (`Registry::grid`), and the
/// stage of a variant's entry point: the generator's own types.
pub use ssgi_templates::{grid::Grid, passes::Stage};

/// What a binding holds, as reflected from the validated module.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BindingType {
    /// A uniform buffer.
    Uniform,
    /// A storage buffer.
    Storage {
        /// Whether the shader only reads it.
        read_only: bool,
    },
    /// `texture_2d<f32>`, bound as unfilterable float (depth included).
    Texture,
    /// `texture_depth_2d`.
    DepthTexture,
    /// Write-only storage texture.
    StorageTexture {
        /// Its texel format.
        format: wgpu::TextureFormat,
    },
    /// Non-filtering sampler.
    Sampler,
    /// Comparison sampler (the scene renderer's shadow map).
    ComparisonSampler,
}

/// One binding a variant expects.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Binding {
    /// Bind group index.
    pub group: u32,
    /// Binding index in the group.
    pub binding: u32,
    /// The WGSL variable's name; the runtime binds resources by it.
    pub name: &'static str,
    /// What it holds.
    pub ty: BindingType,
}

/// One generated, validated shader variant.
#[derive(Clone, Copy, Debug)]
pub struct Variant {
    /// What it is: the pass and the values it is specialised on.
    pub key: Key,
    /// The key's name (`ssao_s10`), as `ssgi variants list` prints it.
    pub name: &'static str,
    /// The template file it was generated from.
    pub template: &'static str,
    /// The specialised WGSL, as naga validated it.
    pub wgsl: &'static str,
    /// Its entry point's name.
    pub entry_point: &'static str,
    /// Its entry point's stage.
    pub stage: Stage,
    /// `@workgroup_size` of a compute entry point (`[0, 0, 0]` otherwise).
    pub workgroup_size: [u32; 3],
    /// Bindings its entry point uses, sorted by (group, binding).
    pub bindings: &'static [Binding],
}

/// The variants one `ssgi::variants!` invocation generated.
#[derive(Clone, Debug)]
pub struct Registry {
    /// What the invocation asked for.
    pub grid: Grid,
    /// Every variant, validated.
    pub variants: &'static [Variant],
    /// Each key's place in `variants`, made at the first lookup: a plan looks
    /// up a dozen keys, and a scan of the default grid's 1,736 for each was
    /// most of planning's time.
    index: OnceLock<HashMap<Key, usize>>,
}

impl Registry {
    /// The registry of `variants`, generated from `grid`: what
    /// `ssgi::variants!` expands to.
    pub const fn new(grid: Grid, variants: &'static [Variant]) -> Registry {
        Registry { grid, variants, index: OnceLock::new() }
    }

    /// The registry's first configuration: the first method, sample count,
    /// filter kernel (no filter if the grid has none), upsampling kernel,
    /// scale (the smallest above 1, if any: the paper's reduced resolution)
    /// and tile size of its grid, with [`Config::default`]'s other values
    /// (every output). [`Pipeline::new`](crate::Pipeline::new) accepts it.
    pub fn config(&self) -> Config {
        let g = &self.grid;
        let first = |list: &[u32], otherwise: u32| list.first().copied().unwrap_or(otherwise);
        let defaults = Config::default();
        Config {
            method: g.methods.first().copied().unwrap_or(defaults.method),
            samples: Samples::Uniform(first(&g.samples, 10)),
            filter_kernel: first(&g.filter_kernels, 1),
            upsample_kernel: first(&g.upsample_kernels, defaults.upsample_kernel),
            scale: g.scales.iter().copied().find(|&s| s > 1).unwrap_or(1),
            tile_size: first(&g.tile_sizes, defaults.tile_size),
            ..defaults
        }
    }

    /// The variant of `key`, or an error listing the variants that were generated.
    pub fn get(&self, key: Key) -> Result<&'static Variant, Error> {
        let index = self.index.get_or_init(|| {
            let mut index = HashMap::new();
            for (i, v) in self.variants.iter().enumerate() {
                index.entry(v.key).or_insert(i);
            }
            index
        });
        index.get(&key).map(|&i| &self.variants[i]).ok_or_else(|| self.not_generated(key.to_string()))
    }

    /// The variant named `name` (`ssao_s10`), as [`Variant::name`] and
    /// `ssgi variants list` spell it.
    pub fn find(&self, name: &str) -> Result<&'static Variant, Error> {
        self.variants.iter().find(|v| v.name == name).ok_or_else(|| self.not_generated(name.to_string()))
    }

    fn not_generated(&self, key: String) -> Error {
        Error::VariantNotGenerated { key, generated: self.names().collect::<Vec<_>>().join(", ") }
    }

    /// The names of every variant, in generation order.
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.variants.iter().map(|v| v.name)
    }
}
