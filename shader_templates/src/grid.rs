//! The grid of a `variants!` invocation: what it asks for, parsed and
//! range-checked by the generator, which makes its variants from it
//! ([`passes`]), and handed to the runtime with the registry,
//! which checks a configuration against it. One type for both, so what one
//! generates and the other accepts cannot drift apart.
//!
//! A grid key is declared here alone: its field, its range and default
//! ([`Grid::set`], [`Grid::get`], [`Grid::empty`]), its place in
//! [`Grid::widest`] and in the `static` the generator emits
//! ([`Grid::to_rust`]). The generator only reads the invocation's tokens and
//! points its errors at them. The runtime writes no check of its own: a
//! variant its plan needs and the registry lacks is named by the key that
//! would make it ([`Grid::lacks`]).

use crate::constants::{
    BITMASK_STEPS, DEFAULT_BITMASK_STEPS, DEFAULT_MARCH_STEPS, FILTER_KERNELS, MARCH_STEPS, SAMPLE_COUNTS, SCALES,
    TILE_SIZE, TILE_SIZES, UPSAMPLE_KERNELS,
};
use crate::passes::{self, Key};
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

/// A grid key's value as an invocation writes it: `[ssao, ssdo]`,
/// `[10, 20]`, `true`, `"dir"`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Value {
    /// A bracketed list of names (and an empty list, `[]`).
    Names(Vec<String>),
    /// A bracketed list of numbers.
    Numbers(Vec<u32>),
    /// `true` or `false`.
    Switch(bool),
    /// A string literal.
    Text(String),
}

/// Why a key's value was refused, and where: at one of its items (the
/// index in its list), or at the key.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct KeyError {
    /// The item the error is about; `None`: the key as a whole.
    pub item: Option<usize>,
    /// What is wrong, and what the key takes.
    pub message: String,
}

/// The key of a grid that lacks a variant ([`Grid::lacks`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Lack {
    /// The grid key, one of [`Grid::KEYS`].
    pub key: &'static str,
    /// The value it would list to make the variant; `None`: a switch to turn on.
    pub value: Option<String>,
    /// What the grid has of that key, in words: `[10, 30]`, or `no generic
    /// variants (`generic: true`)`.
    pub has: String,
}

impl KeyError {
    fn at_key(message: String) -> KeyError {
        KeyError { item: None, message }
    }

    fn at_item(item: usize, message: String) -> KeyError {
        KeyError { item: Some(item), message }
    }
}

/// The names of `all`, each in backquotes.
fn quoted<T>(all: &[(&str, T)]) -> Vec<String> {
    all.iter().map(|(name, _)| format!("`{name}`")).collect()
}

/// `value`, a list of the names in `all`, each once, in the order given.
fn names<T: Copy + PartialEq>(key: &str, value: Value, all: &[(&str, T)]) -> Result<Vec<T>, KeyError> {
    let quoted = quoted(all);
    let Value::Names(items) = value else {
        return Err(KeyError::at_key(format!("`{key}` takes a list of {}", quoted.join(", "))));
    };
    let mut out = Vec::new();
    for (i, item) in items.iter().enumerate() {
        let Some(&(_, v)) = all.iter().find(|(name, _)| name == item) else {
            return Err(KeyError::at_item(i, format!("unknown {key} `{item}`: expected {}", or_list(&quoted))));
        };
        if out.contains(&v) {
            return Err(KeyError::at_item(i, format!("`{key}` lists {item} twice")));
        }
        out.push(v);
    }
    Ok(out)
}

/// `a`, `b` or `c`.
fn or_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} or {last}", rest.join(", ")),
    }
}

/// `value`, a list of numbers in `allowed`, each once, sorted ascending;
/// `rule` says in words what the key takes.
fn numbers(key: &str, value: Value, allowed: &[u32], rule: &str) -> Result<Vec<u32>, KeyError> {
    let Value::Numbers(items) = value else {
        return Err(KeyError::at_key(format!("`{key}` takes a list of numbers: {rule}")));
    };
    let mut out = Vec::new();
    for (i, &v) in items.iter().enumerate() {
        if !allowed.contains(&v) {
            return Err(KeyError::at_item(i, format!("`{key}: {v}` is out of range: {rule}")));
        }
        if out.contains(&v) {
            return Err(KeyError::at_item(i, format!("`{key}` lists {v} twice")));
        }
        out.push(v);
    }
    if out.is_empty() {
        return Err(KeyError::at_key(format!("`{key}` is empty: {rule}")));
    }
    out.sort_unstable();
    Ok(out)
}

fn switch(key: &str, value: Value) -> Result<bool, KeyError> {
    match value {
        Value::Switch(on) => Ok(on),
        _ => Err(KeyError::at_key(format!("`{key}` takes `true` or `false`"))),
    }
}

/// What a switch makes when it is on, for error messages.
fn switch_makes(key: &str) -> &'static str {
    match key {
        "adaptive" => "adaptive passes",
        "gbuffer" => "G-buffer passes",
        "filter_2d" => "2D filter",
        "generic" => "generic variants",
        "fetch_rate" => "fetch rate microbenchmark",
        "temporal" => "temporal accumulation",
        "bent_normals" => "bent-normal variants",
        "back_faces" => "back-face variants",
        _ => "variants",
    }
}

/// A list as Rust source: `Cow::Borrowed(&[a, b])`, each item by `item`.
fn rust_list<T>(items: &[T], item: impl Fn(&T) -> String) -> String {
    format!("Cow::Borrowed(&[{}])", items.iter().map(item).collect::<Vec<_>>().join(", "))
}

impl Grid {
    /// The keys an invocation may give, in the order error messages list them.
    pub const KEYS: [&'static str; 17] = [
        "method",
        "estimator",
        "march_steps",
        "bitmask_steps",
        "samples",
        "filter_kernel",
        "upsample_kernel",
        "scale",
        "tile_size",
        "adaptive",
        "gbuffer",
        "filter_2d",
        "generic",
        "fetch_rate",
        "temporal",
        "bent_normals",
        "back_faces",
    ];

    /// What an invocation asks for before its keys: no method and no sample
    /// count (it must give both), march at its default steps (and the
    /// bitmask's default, should it add it), no filter, full resolution only,
    /// the default tile size, every switch off.
    pub fn empty() -> Grid {
        Grid {
            methods: Cow::Borrowed(&[]),
            estimators: Cow::Owned(vec![Estimator::default()]),
            march_steps: Cow::Owned(vec![DEFAULT_MARCH_STEPS]),
            bitmask_steps: Cow::Owned(vec![DEFAULT_BITMASK_STEPS]),
            samples: Cow::Borrowed(&[]),
            filter_kernels: Cow::Borrowed(&[]),
            upsample_kernels: Cow::Borrowed(&[]),
            scales: Cow::Owned(vec![1]),
            tile_sizes: Cow::Owned(vec![TILE_SIZE]),
            adaptive: false,
            gbuffer: false,
            filter_2d: false,
            generic: false,
            fetch_rate: false,
            temporal: false,
            bent_normals: false,
            back_faces: false,
        }
    }

    /// Sets `key` (one of [`Grid::KEYS`]) to `value`, checked against the
    /// values the key allows; lists of numbers sorted ascending.
    pub fn set(&mut self, key: &str, value: Value) -> Result<(), KeyError> {
        let list = |value, allowed: &[u32], rule: &str| numbers(key, value, allowed, rule).map(Cow::Owned);
        match key {
            "method" => {
                self.methods = names(key, value, &[("ssao", Method::Ssao), ("ssdo", Method::Ssdo)])?.into();
            }
            "estimator" => {
                let all = Estimator::ALL.map(|e| (e.name(), e));
                let estimators = names(key, value, &all)?;
                if estimators.is_empty() {
                    return Err(KeyError::at_key(format!("`estimator` is empty: list {}", or_list(&quoted(&all)))));
                }
                self.estimators = estimators.into();
            }
            "march_steps" => {
                self.march_steps = list(value, &MARCH_STEPS, "the march estimator takes 2, 4 or 8 steps per radius")?
            }
            "bitmask_steps" => {
                self.bitmask_steps =
                    list(value, &BITMASK_STEPS, "the bitmask estimator takes 2, 3 or 6 steps per slice side")?
            }
            "samples" => {
                self.samples =
                    list(value, &SAMPLE_COUNTS, "sample counts are multiples of the Halton period 10, from 10 to 50")?
            }
            "filter_kernel" => {
                self.filter_kernels = list(
                    value,
                    &FILTER_KERNELS,
                    "filter kernels are odd, from 3 to 9 (1, no filter, needs no variant)",
                )?
            }
            "upsample_kernel" => {
                self.upsample_kernels =
                    list(value, &UPSAMPLE_KERNELS, "upsampling kernels are 2 (the bilinear footprint), 3 or 5")?
            }
            "scale" => self.scales = list(value, &SCALES, "resolution scales are 1, 2 or 4 (full, 1/2, 1/4)")?,
            "tile_size" => self.tile_sizes = list(value, &TILE_SIZES, "tile sizes are 8 or 16 pixels")?,
            "adaptive" => self.adaptive = switch(key, value)?,
            "gbuffer" => self.gbuffer = switch(key, value)?,
            "filter_2d" => self.filter_2d = switch(key, value)?,
            "generic" => self.generic = switch(key, value)?,
            "fetch_rate" => self.fetch_rate = switch(key, value)?,
            "temporal" => self.temporal = switch(key, value)?,
            "bent_normals" => self.bent_normals = switch(key, value)?,
            "back_faces" => self.back_faces = switch(key, value)?,
            _ => return Err(KeyError::at_key(format!("unknown grid key `{key}`"))),
        }
        Ok(())
    }

    /// The rules between keys, once every key is set.
    pub fn check(&self) -> Result<(), String> {
        let fail = |message: &str| Err(message.to_string());
        if self.methods.is_empty() {
            return fail("the grid needs `method: [ssao, ssdo]` (one or both)");
        }
        if self.samples.is_empty() {
            return fail("the grid needs `samples: [...]` (10 to 50, multiples of 10)");
        }
        if !self.reduced_scales().is_empty() && self.upsample_kernels.is_empty() {
            return fail("a scale below full resolution needs `upsample_kernel: [3]` or `[3, 5]`");
        }
        if self.adaptive && self.samples.len() < 2 {
            return fail("`adaptive: true` needs at least two sample counts");
        }
        if *self.march_steps != [DEFAULT_MARCH_STEPS] && !self.estimators.contains(&Estimator::March) {
            return fail("`march_steps` needs `march` in `estimator`");
        }
        if *self.bitmask_steps != [DEFAULT_BITMASK_STEPS] && !self.estimators.contains(&Estimator::Bitmask) {
            return fail("`bitmask_steps` needs `bitmask` in `estimator`");
        }
        Ok(())
    }

    /// Key `key`'s value (one of [`Grid::KEYS`]) as an invocation writes
    /// it; `None` for any other name.
    pub fn get(&self, key: &str) -> Option<Value> {
        let numbers = |list: &[u32]| Some(Value::Numbers(list.to_vec()));
        match key {
            "method" => Some(Value::Names(self.methods.iter().map(|m| m.name().to_string()).collect())),
            "estimator" => Some(Value::Names(self.estimators.iter().map(|e| e.name().to_string()).collect())),
            "march_steps" => numbers(&self.march_steps),
            "bitmask_steps" => numbers(&self.bitmask_steps),
            "samples" => numbers(&self.samples),
            "filter_kernel" => numbers(&self.filter_kernels),
            "upsample_kernel" => numbers(&self.upsample_kernels),
            "scale" => numbers(&self.scales),
            "tile_size" => numbers(&self.tile_sizes),
            "adaptive" => Some(Value::Switch(self.adaptive)),
            "gbuffer" => Some(Value::Switch(self.gbuffer)),
            "filter_2d" => Some(Value::Switch(self.filter_2d)),
            "generic" => Some(Value::Switch(self.generic)),
            "fetch_rate" => Some(Value::Switch(self.fetch_rate)),
            "temporal" => Some(Value::Switch(self.temporal)),
            "bent_normals" => Some(Value::Switch(self.bent_normals)),
            "back_faces" => Some(Value::Switch(self.back_faces)),
            _ => None,
        }
    }

    /// Which of this grid's keys lacks `variant`: the first in
    /// [`Grid::KEYS`] that makes it with one value more (or its switch on);
    /// else, where it takes more than one key, the first that makes it once
    /// the keys before it list every value. Found from the passes'
    /// declarations alone ([`passes::variants`]), so that what a
    /// configuration needs of a grid is written nowhere else. `None`: no
    /// grid makes it.
    pub fn lacks(&self, variant: Key) -> Option<Lack> {
        let widest = Grid::widest();
        let makes = |grid: &Grid| passes::variants(grid).iter().any(|spec| spec.key == variant);
        if !makes(&widest) {
            return None;
        }
        let lack = |grid: &Grid, key| {
            let (value, _) = grid.one_more(key, &widest).into_iter().find(|(_, wider)| makes(wider))?;
            Some(Lack { key, value, has: self.has(key) })
        };
        if let Some(lack) = Grid::KEYS.into_iter().find_map(|key| lack(self, key)) {
            return Some(lack);
        }
        let mut wider = self.clone();
        for key in Grid::KEYS {
            if let Some(lack) = lack(&wider, key) {
                return Some(lack);
            }
            wider = widest.get(key).and_then(|every| wider.with(key, every)).unwrap_or(wider);
        }
        None
    }

    /// This grid with `key` set to `value`, if that is in range.
    fn with(&self, key: &str, value: Value) -> Option<Grid> {
        let mut grid = self.clone();
        grid.set(key, value).ok().map(|()| grid)
    }

    /// Each grid that lists one of `all`'s values of `key` more than this
    /// one, with that value; or, for a switch that is off, the grid with it on.
    fn one_more(&self, key: &str, all: &Grid) -> Vec<(Option<String>, Grid)> {
        let mut out = Vec::new();
        let mut grow = |value, name| out.extend(self.with(key, value).map(|grid| (name, grid)));
        match (self.get(key), all.get(key)) {
            (Some(Value::Switch(false)), _) => grow(Value::Switch(true), None),
            (Some(Value::Names(have)), Some(Value::Names(every))) => {
                for v in every.into_iter().filter(|v| !have.contains(v)) {
                    grow(Value::Names([&have[..], std::slice::from_ref(&v)].concat()), Some(v));
                }
            }
            (Some(Value::Numbers(have)), Some(Value::Numbers(every))) => {
                for v in every.into_iter().filter(|v| !have.contains(v)) {
                    grow(Value::Numbers([&have[..], &[v]].concat()), Some(v.to_string()));
                }
            }
            _ => {}
        }
        out
    }

    /// What the grid has of `key`, in words: its list (`[10, 30]`, `none`),
    /// or for a switch what turning it on makes.
    fn has(&self, key: &str) -> String {
        let list = |items: Vec<String>| {
            if items.is_empty() {
                "none".to_string()
            } else {
                format!("[{}]", items.join(", "))
            }
        };
        match self.get(key) {
            Some(Value::Names(names)) => list(names),
            // A kernel of 1, no filter, needs no variant.
            Some(Value::Numbers(n)) if key == "filter_kernel" => {
                format!("{} and 1 (off)", list(n.iter().map(u32::to_string).collect()))
            }
            Some(Value::Numbers(n)) => list(n.iter().map(u32::to_string).collect()),
            Some(Value::Switch(_)) => format!("no {} (`{key}: true`)", switch_makes(key)),
            // No grid key holds text; not a key: nothing.
            Some(Value::Text(_)) | None => String::new(),
        }
    }

    /// The grid as a Rust expression, for the generator to emit in the
    /// registry's `static`: `Grid`, `Cow`, `Method` and `Estimator` in scope.
    pub fn to_rust(&self) -> String {
        // Destructured whole, so that a new field fails to compile here
        // until it is emitted.
        let Grid {
            methods,
            estimators,
            march_steps,
            bitmask_steps,
            samples,
            filter_kernels,
            upsample_kernels,
            scales,
            tile_sizes,
            adaptive,
            gbuffer,
            filter_2d,
            generic,
            fetch_rate,
            temporal,
            bent_normals,
            back_faces,
        } = self;
        let number = |n: &u32| n.to_string();
        format!(
            "Grid {{ methods: {}, estimators: {}, march_steps: {}, bitmask_steps: {}, samples: {}, \
             filter_kernels: {}, upsample_kernels: {}, scales: {}, tile_sizes: {}, adaptive: {adaptive}, \
             gbuffer: {gbuffer}, filter_2d: {filter_2d}, generic: {generic}, fetch_rate: {fetch_rate}, \
             temporal: {temporal}, bent_normals: {bent_normals}, back_faces: {back_faces} }}",
            rust_list(methods, |m| format!("Method::{m:?}")),
            rust_list(estimators, |e| format!("Estimator::{e:?}")),
            rust_list(march_steps, number),
            rust_list(bitmask_steps, number),
            rust_list(samples, number),
            rust_list(filter_kernels, number),
            rust_list(upsample_kernels, number),
            rust_list(scales, number),
            rust_list(tile_sizes, number),
        )
    }

    /// Every value each key allows, every switch on: the grid whose variants
    /// set every flag a declaration can set ([`passes::flags`]).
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
