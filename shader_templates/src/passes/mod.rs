//! One declaration per pass: which variants a grid makes of it, and how each
//! specialises its template (entry point, stage, flags, parameters, baked
//! samples). The generator (`ssgi-macros`) loops over [`PASSES`] and
//! validates what each declares; the runtime plans a pass in `ssgi`'s module
//! of the same name (`src/passes/filter.rs` beside `filter.rs` here).
//!
//! A new pass is its template, its declaration here (a module and one line
//! in [`PASSES`]), its [`Key`] variant, and its plan in the runtime. The
//! flags its templates test need no list of their own: they are those its
//! declaration sets ([`flags`]).

mod adaptive;
mod ambient;
mod composite;
mod downsample;
mod fetch_rate;
mod filter;
mod gbuffer;
mod gradient;
mod occlusion;
mod temporal;
mod upsample;

use crate::grid::Grid;
use crate::variant_key::Key;
use std::collections::{BTreeMap, BTreeSet};

/// Shader stage of a variant's entry point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// A vertex shader (the scene renderer's raster passes).
    Vertex,
    /// A fragment shader.
    Fragment,
    /// A compute shader (every GI pass).
    Compute,
    /// No entry point: functions and bindings for the app to include in a
    /// shader of its own (the in-app resolve). The generator validates it
    /// through its fragment entry point, then removes that.
    Module,
}

/// A pass's declaration: its name and the variants a grid makes of it.
pub struct Pass {
    /// The pass's name (its module's).
    pub name: &'static str,
    /// The variants `grid` asks for, each with its specialisation.
    pub variants: fn(&Grid) -> Vec<Spec>,
}

/// Every pass, in frame order: the scene renderer's raster passes, then the
/// GI's, then the bench's.
pub const PASSES: [Pass; 11] = [
    gbuffer::PASS,
    downsample::PASS,
    adaptive::PASS,
    occlusion::PASS,
    gradient::PASS,
    temporal::PASS,
    filter::PASS,
    upsample::PASS,
    ambient::PASS,
    composite::PASS,
    fetch_rate::PASS,
];

/// Every variant the grid asks for, pass by pass in frame order.
pub fn variants(grid: &Grid) -> Vec<Spec> {
    PASSES.iter().flat_map(|pass| (pass.variants)(grid)).collect()
}

/// Every `//#if` flag some declaration sets: those of the variants of the
/// [widest grid](Grid::widest). The generator takes a template's test of any
/// other flag for a typo, and fails.
pub fn flags() -> BTreeSet<&'static str> {
    variants(&Grid::widest()).into_iter().flat_map(|spec| spec.flags).collect()
}

/// How one variant specialises its template.
#[derive(Clone, Debug)]
pub struct Spec {
    /// The variant's key.
    pub key: Key,
    /// The template file it is generated from.
    pub template: &'static str,
    /// Its entry point (of a [`Stage::Module`], the one it is validated through).
    pub entry_point: &'static str,
    /// Its entry point's stage.
    pub stage: Stage,
    /// The `//#if` flags it sets.
    pub flags: Vec<&'static str>,
    /// The `//#param` constants it sets, by name, as WGSL literals.
    pub params: BTreeMap<&'static str, String>,
    /// The literal of each sample, for `//#unroll`.
    pub samples: Vec<String>,
}

impl Spec {
    /// A compute variant of `key` from `template`, entry point `main`, with
    /// the flag `generic` if the key is generic.
    pub fn compute(key: Key, template: &'static str) -> Spec {
        Spec {
            key,
            template,
            entry_point: "main",
            stage: Stage::Compute,
            flags: if key.is_generic() { vec!["generic"] } else { Vec::new() },
            params: BTreeMap::new(),
            samples: Vec::new(),
        }
    }

    /// Sets `//#param` constant `name` to the WGSL literal `value`.
    pub fn param(mut self, name: &'static str, value: impl std::fmt::Display) -> Spec {
        self.params.insert(name, value.to_string());
        self
    }

    /// Sets the `//#if` flags `flags`.
    pub fn flags(mut self, flags: &[&'static str]) -> Spec {
        self.flags.extend(flags);
        self
    }

    /// Sets the entry point and its stage.
    pub fn entry(mut self, entry_point: &'static str, stage: Stage) -> Spec {
        (self.entry_point, self.stage) = (entry_point, stage);
        self
    }
}
