//! The plan under construction: what each pass module's `plan` is handed
//! to append its pass, allocate its textures and wire its bindings, and the
//! wiring most passes share. [`Plan::new`](super::Plan::new) calls the pass
//! modules in frame order; they know only this module, not the plan's.

use super::plan::{Plan, PlannedPass, TargetSpec};
use super::{Dispatch, Extent, Slot, Target};
use crate::config::not_in_grid;
use crate::registry::{Key, Registry, Variant};
use crate::variant_key::{Signal, Upsampling};
use crate::{Config, Error, Method, Shader};

/// A stage's signal targets: what a pass between the occlusion and the
/// lighting reads or writes. Only those the configuration's signal layout
/// carries are allocated and wired.
#[derive(Clone, Copy, Debug)]
pub(super) struct StageTargets {
    pub signal: Target,
    /// SSDO's separate bounce.
    pub bounce: Target,
    /// SSDO's bent normal ([`Outputs::bent_normals`](crate::Outputs::bent_normals));
    /// SSAO packs its own into the signal.
    pub bent: Target,
    pub extent: Extent,
}

/// The full-resolution outputs.
pub(super) const OUTPUT: StageTargets =
    StageTargets { signal: Target::Occlusion, bounce: Target::Bounce, bent: Target::BentNormals, extent: Extent::Full };

/// A plan under construction, handed to each pass's `plan` in turn.
pub(super) struct Planner<'a> {
    pub registry: &'a Registry,
    pub config: &'a Config,
    pub plan: Plan,
}

impl Planner<'_> {
    /// The variant of `key`; if the grid did not generate it, an error that
    /// names the configuration's field whose value the grid lacks.
    pub fn variant(&self, key: Key) -> Result<&'static Variant, Error> {
        self.registry.get(key).map_err(|e| self.registry.grid.lacks(key).map_or(e, not_in_grid))
    }

    /// Appends a pass running the variant of `key`.
    pub fn pass(
        &mut self,
        name: Option<&'static str>,
        key: Key,
        wiring: Vec<(&'static str, Slot)>,
        dispatch: Dispatch,
    ) -> Result<&mut PlannedPass, Error> {
        let variant = self.variant(key)?;
        let name = name.unwrap_or(variant.name);
        let index = self.plan.passes.len();
        self.plan.passes.push(PlannedPass { name, variant, phases: Vec::new(), wiring, dispatch, clears: Vec::new() });
        Ok(&mut self.plan.passes[index])
    }

    /// Appends a pass that runs the variant of `keys[f mod keys.len()]` in
    /// frame `f` (one key: [`pass`](Self::pass)).
    pub fn phased_pass(
        &mut self,
        name: Option<&'static str>,
        keys: &[Key],
        wiring: Vec<(&'static str, Slot)>,
        dispatch: Dispatch,
    ) -> Result<&mut PlannedPass, Error> {
        let phases = if keys.len() > 1 {
            keys.iter().map(|&k| self.variant(k)).collect::<Result<Vec<_>, _>>()?
        } else {
            Vec::new()
        };
        let pass = self.pass(name, keys[0], wiring, dispatch)?;
        pass.phases = phases;
        Ok(pass)
    }

    /// Allocates `target` in `format` at `extent`.
    pub fn texture(&mut self, target: Target, format: wgpu::TextureFormat, extent: Extent) {
        self.plan.targets.push(TargetSpec { target, format, extent, alternating: false });
    }

    /// Allocates `target` as two textures that swap roles every frame.
    pub fn alternating(&mut self, target: Target, format: wgpu::TextureFormat, extent: Extent) {
        self.plan.targets.push(TargetSpec { target, format, extent, alternating: true });
    }

    /// Makes the allocated `target` alternating: last frame's texture is
    /// kept for [`Slot::Previous`].
    pub fn alternate(&mut self, target: Target) {
        for spec in self.plan.targets.iter_mut().filter(|s| s.target == target) {
            spec.alternating = true;
        }
    }

    /// Allocates a stage's signal (and SSDO's separate bounce and bent normal).
    pub fn stage(&mut self, stage: StageTargets) {
        // SSAO's visibility alone is one channel; packed with its bent normal, four.
        let format = if self.config.method == Method::Ssdo || self.signal().bent() {
            wgpu::TextureFormat::Rgba16Float
        } else {
            wgpu::TextureFormat::R32Float
        };
        self.texture(stage.signal, format, stage.extent);
        if self.separate_bounce() {
            self.texture(stage.bounce, wgpu::TextureFormat::Rgba16Float, stage.extent);
        }
        if self.signal().bent_texture() {
            self.texture(stage.bent, wgpu::TextureFormat::Rgba16Float, stage.extent);
        }
    }

    /// SSDO's bounce as a signal of its own (not summed, see [`Config::ssdo_summed`]).
    pub fn separate_bounce(&self) -> bool {
        self.config.method == Method::Ssdo && !self.config.ssdo_summed()
    }

    /// The signal layout in the keys.
    pub fn signal(&self) -> Signal {
        let bent = self.config.outputs.bent_normals;
        match self.config.method {
            Method::Ssao if bent => Signal::SsaoBent,
            Method::Ssao => Signal::Ssao,
            _ if bent => Signal::SsdoBent,
            _ if self.config.ssdo_summed() => Signal::SsdoSummed,
            _ => Signal::Ssdo,
        }
    }

    /// `value` for a specialised variant, `None` for the generic one.
    pub fn specialised<T>(&self, value: T) -> Option<T> {
        (self.config.shader == Shader::Specialised).then_some(value)
    }

    /// The joint bilateral upsampling's specialisation (jbu.wgsl).
    pub fn upsampling(&self) -> Option<Upsampling> {
        self.specialised(Upsampling { kernel: self.config.upsample_kernel, scale: self.config.scale })
    }
}

/// The uniforms and sampler that most passes bind.
pub(super) const COMMON: [(&str, Slot); 3] =
    [("frame", Slot::Frame), ("point_sampler", Slot::Sampler), ("generic", Slot::Generic)];

/// The full-resolution geometry, as the upsampling and the composite bind it.
pub(super) const FULL_GEOMETRY: [(&str, Slot); 2] =
    [("full_depth_tex", Slot::Depth), ("full_normal_tex", Slot::Normals)];

/// The joint bilateral upsampling's packed guides (written by the downsampling).
pub(super) const GUIDES: (&str, Slot) = ("guides_tex", Slot::Target(Target::LowGuides));

/// A pass that reads stage `from` and writes stage `to`: the common
/// bindings, the geometry, `extra`, and the signals in and out.
pub(super) fn stage_wiring(
    p: &Planner,
    geometry: &[(&'static str, Slot)],
    from: StageTargets,
    to: StageTargets,
    extra: &[(&'static str, Slot)],
) -> Vec<(&'static str, Slot)> {
    let mut wiring: Vec<_> = COMMON.iter().chain(geometry).chain(extra).copied().collect();
    wiring.extend([("signal_in", Slot::Target(from.signal)), ("signal_out", Slot::Target(to.signal))]);
    if p.separate_bounce() {
        wiring.extend([("bounce_in", Slot::Target(from.bounce)), ("bounce_out", Slot::Target(to.bounce))]);
    }
    if p.signal().bent_texture() {
        wiring.extend([("bent_in", Slot::Target(from.bent)), ("bent_out", Slot::Target(to.bent))]);
    }
    wiring
}
