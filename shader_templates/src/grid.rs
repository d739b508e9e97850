//! The grid of a `variants!` invocation: what it asks for, parsed and
//! range-checked by the generator, which makes its variants from it
//! ([`passes`](crate::passes)), and handed to the runtime with the registry,
//! which checks a configuration against it. One type for both, so what one
//! generates and the other accepts cannot drift apart.

use crate::constants::{
    BITMASK_STEPS, FILTER_KERNELS, MARCH_STEPS, SAMPLE_COUNTS, SCALES, TILE_SIZES, UPSAMPLE_KERNELS,
};
use crate::variant_key::{Estimator, Method, Signal};
use std::borrow::Cow;

/// What one `variants!` invocation asked for, each list sorted ascending.
/// `Cow`, so that the generator builds it and the registry holds it as a
/// `static`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Grid {
    /// `method:` the methods (SSAO, SSDO).
    pub methods: Cow<'static, [Method]>,
    /// `estimator:` the occlusion estimators.
    pub estimators: Cow<'static, [Estimator]>,
    /// `march_steps:` the march estimator's steps per radius (2, 4, 8).
    pub march_steps: Cow<'static, [u32]>,
    /// `bitmask_steps:` the bitmask estimator's steps per slice side (2, 3, 6).
    pub bitmask_steps: Cow<'static, [u32]>,
    /// `samples:` uniform sample counts (10 to 50, multiples of 10).
    pub samples: Cow<'static, [u32]>,
    /// `filter_kernel:` bilateral filter kernels (3 to 9, odd); empty: no filter.
    pub filter_kernels: Cow<'static, [u32]>,
    /// `upsample_kernel:` upsampling kernels (2, 3, 5).
    pub upsample_kernels: Cow<'static, [u32]>,
    /// `scale:` resolution scales (1, 2, 4).
    pub scales: Cow<'static, [u32]>,
    /// `tile_size:` tile edges (8, 16).
    pub tile_sizes: Cow<'static, [u32]>,
    /// `adaptive:` the importance map and the tile classification.
    pub adaptive: bool,
    /// `gbuffer:` the scene renderer's raster passes.
    pub gbuffer: bool,
    /// `filter_2d:` the 2D filter beside the separable one, for comparison.
    pub filter_2d: bool,
    /// `generic:` the generic variants (sample count, kernels and scale read
    /// from a uniform at run time), for comparison with the specialised ones.
    pub generic: bool,
    /// `fetch_rate:` the texture fetch rate microbenchmark (for `ssgi bench`).
    pub fetch_rate: bool,
    /// `temporal:` temporal accumulation: the temporal pass, and the
    /// occlusion variants that take one subset of a larger set per frame.
    pub temporal: bool,
    /// `bent_normals:` the occlusion, filter and upsampling variants that
    /// also carry the bent normal ([`Signal::bent`]), for the grid's Halton
    /// estimators (the bitmask has no sample directions to average).
    pub bent_normals: bool,
    /// `back_faces:` the occlusion and downsampling variants that read the
    /// back-face layer, for the grid's estimators that assume a thickness
    /// (thickness, march, bitmask), uniform sampling without temporal
    /// subsets and without bent normals.
    pub back_faces: bool,
}

impl Grid {
    /// Every value each key allows, every switch on: the grid whose variants
    /// set every flag a declaration can set ([`passes::flags`](crate::passes::flags)).
    pub fn widest() -> Grid {
        Grid {
            methods: Cow::Borrowed(&[Method::Ssao, Method::Ssdo]),
            estimators: Cow::Borrowed(&Estimator::ALL),
            march_steps: Cow::Borrowed(&MARCH_STEPS),
            bitmask_steps: Cow::Borrowed(&BITMASK_STEPS),
            samples: Cow::Borrowed(&SAMPLE_COUNTS),
            filter_kernels: Cow::Borrowed(&FILTER_KERNELS),
            upsample_kernels: Cow::Borrowed(&UPSAMPLE_KERNELS),
            scales: Cow::Borrowed(&SCALES),
            tile_sizes: Cow::Borrowed(&TILE_SIZES),
            adaptive: true,
            gbuffer: true,
            filter_2d: true,
            generic: true,
            fetch_rate: true,
            temporal: true,
            bent_normals: true,
            back_faces: true,
        }
    }

    /// The signal layouts of the grid's methods: SSAO's visibility; SSDO's
    /// environment and bounce, separate (for apps that want them at full
    /// resolution) and summed (for the lighting alone).
    pub fn signals(&self) -> Vec<Signal> {
        let mut out = Vec::new();
        for method in self.methods.iter() {
            match method {
                Method::Ssao => out.push(Signal::Ssao),
                Method::Ssdo => out.extend([Signal::Ssdo, Signal::SsdoSummed]),
                Method::None => {}
            }
        }
        out
    }

    /// The signal layouts with the bent normal (none unless the grid asks).
    pub fn bent_signals(&self) -> Vec<Signal> {
        if !self.bent_normals {
            return Vec::new();
        }
        self.methods
            .iter()
            .filter_map(|m| match m {
                Method::Ssao => Some(Signal::SsaoBent),
                Method::Ssdo => Some(Signal::SsdoBent),
                Method::None => None,
            })
            .collect()
    }

    /// The estimators with back-face variants (none unless the grid asks).
    pub fn back_face_estimators(&self) -> Vec<Estimator> {
        if !self.back_faces {
            return Vec::new();
        }
        self.estimators.iter().copied().filter(|e| e.uses_thickness()).collect()
    }

    /// The step counts of `estimator`'s variants: the grid's for march and
    /// the bitmask, 0 (no steps) for the others ([`Estimator::key_steps`]).
    pub fn steps_of(&self, estimator: Estimator) -> Vec<u32> {
        match estimator {
            Estimator::March => self.march_steps.to_vec(),
            Estimator::Bitmask => self.bitmask_steps.to_vec(),
            _ => vec![0],
        }
    }

    /// The scales below full resolution.
    pub fn reduced_scales(&self) -> Vec<u32> {
        self.scales.iter().copied().filter(|&s| s > 1).collect()
    }

    /// Where the passes after the occlusion read their geometry, as the
    /// `guides` flag of their keys: from the depth and normals at full
    /// resolution (false), from the downsampling's packed guides at a
    /// reduced scale (true); each that the grid's scales need.
    pub fn geometry_sources(&self) -> Vec<bool> {
        let mut sources = Vec::new();
        if self.scales.contains(&1) {
            sources.push(false);
        }
        if !self.reduced_scales().is_empty() {
            sources.push(true);
        }
        sources
    }

    /// `values` as specialisations, and `None` (the generic variant, which
    /// reads the value at run time) after them when the grid asks for it.
    pub fn with_generic<T: Copy>(&self, values: &[T]) -> Vec<Option<T>> {
        let mut out: Vec<_> = values.iter().copied().map(Some).collect();
        if self.generic {
            out.push(None);
        }
        out
    }
}
