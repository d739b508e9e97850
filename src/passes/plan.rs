//! The plan of a frame: from a [`Config`] and a registry to the passes in
//! frame order, each with its variant, its wiring and its dispatch, and the
//! textures they write. Pure: no device is touched, so a plan can be built
//! and tested anywhere, and [`Pipeline::new`](super::Pipeline::new) builds
//! exactly what it lists.
//!
//! [`Plan::new`] reads top to bottom like the frame; each pass's part (its
//! key and its wiring) lives in the pass's own module.

use super::{composite, downsample, filter, occlusion, temporal, upsample};
use super::{AdaptiveBuffer, Dispatch, Extent, FrameSizes, Slot, Target};
use crate::registry::{Key, Registry, Variant};
use crate::variant_key::{Signal, Upsampling};
use crate::{Config, Error, Method, Shader};

/// One pass of a plan.
#[derive(Clone, Debug)]
pub struct PlannedPass {
    /// The pass's name, as [`Pipeline::pass_names`](super::Pipeline::pass_names) reports it.
    pub name: &'static str,
    /// The variant it runs (with temporal accumulation, the occlusion pass's
    /// variant of phase 0; see [`phases`](Self::phases)).
    pub variant: &'static Variant,
    /// With temporal accumulation, the occlusion pass's variant of each
    /// phase: frame `f` runs `phases[f mod 5]`. Empty for every other pass.
    pub phases: Vec<&'static Variant>,
    /// WGSL binding name → what it binds.
    pub(super) wiring: Vec<(&'static str, Slot)>,
    pub(super) dispatch: Dispatch,
    /// Buffers zeroed before the pass (the histogram and list lengths).
    pub(super) clears: Vec<AdaptiveBuffer>,
}

impl PlannedPass {
    /// Every variant the pass can run: its phases, or its one variant.
    pub fn variants(&self) -> Vec<&'static Variant> {
        if self.phases.is_empty() {
            vec![self.variant]
        } else {
            self.phases.clone()
        }
    }
}

/// A texture the plan's passes write.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct TargetSpec {
    pub target: Target,
    pub format: wgpu::TextureFormat,
    pub extent: Extent,
    /// Two textures that swap roles every frame (the temporal history):
    /// [`Slot::Target`] binds this frame's, [`Slot::Previous`] last frame's.
    pub alternating: bool,
}

/// Which of the app's optional inputs a plan reads, each with what reads it
/// first (`None`: not read). Depth and normals are always read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InputNeeds {
    /// [`Inputs::albedo`](super::Inputs::albedo): read by the lighting.
    pub albedo: Option<&'static str>,
    /// [`Inputs::direct_light`](super::Inputs::direct_light): read by SSDO's
    /// bounce and by the lighting.
    pub direct_light: Option<&'static str>,
    /// [`Inputs::motion`](super::Inputs::motion): read by the temporal
    /// accumulation with [`Temporal::motion_vectors`](crate::Temporal::motion_vectors).
    pub motion: Option<&'static str>,
}

/// The passes and textures of one configuration.
#[derive(Clone, Debug)]
pub struct Plan {
    pub(super) config: Config,
    pub(super) passes: Vec<PlannedPass>,
    pub(super) targets: Vec<TargetSpec>,
    /// The last compute-resolution stage's signal and bounce targets.
    pub(super) signal: Option<(Target, Target)>,
}

/// A stage's signal targets: (signal, bounce, extent).
pub(super) type Stage = (Target, Target, Extent);

impl Plan {
    /// The plan of `config` with `registry`'s variants: fails if the
    /// configuration is out of range or needs a variant the registry lacks.
    pub fn new(registry: &Registry, config: &Config) -> Result<Plan, Error> {
        config.validate(registry)?;
        let mut p = Planner { registry, config, plan: Plan::empty(*config) };
        if config.method != Method::None {
            // Compute-resolution geometry: the app's own at scale 1.
            let geometry = if config.scale > 1 { downsample::plan(&mut p)? } else { [Slot::Depth, Slot::Normals] };
            let geometry = [("depth_tex", geometry[0]), ("normal_tex", geometry[1])];
            // Each stage writes a new signal texture; at scale 1 the last one
            // writes the full-resolution outputs.
            let filter = config.filter_kernel > 1;
            let reduced = config.scale > 1;
            let later = filter || reduced;
            let raw = (Target::Raw, Target::RawBounce, Extent::Compute);
            let raw =
                occlusion::plan(&mut p, &geometry, if later || config.temporal.is_some() { raw } else { OUTPUT })?;
            let accumulated = match config.temporal {
                Some(t) => {
                    let to = (Target::Accumulated, Target::AccumulatedBounce, Extent::Compute);
                    temporal::plan(&mut p, &geometry, raw, if later { to } else { OUTPUT }, t.motion_vectors)?
                }
                None => raw,
            };
            let filtered = if filter { filter::plan(&mut p, &geometry, accumulated)? } else { accumulated };
            if reduced {
                upsample::plan(&mut p, &geometry, filtered)?;
            }
            p.plan.signal = Some((filtered.0, filtered.1));
        }
        // The paper's separate composite, from the full-resolution outputs
        // (or, without GI, from the environment alone), unless the resolve made the lighting.
        if config.outputs.lighting && !p.plan.has(Target::Lighting) {
            composite::plan(&mut p)?;
        }
        Ok(p.plan)
    }

    fn empty(config: Config) -> Plan {
        Plan { config, passes: Vec::new(), targets: Vec::new(), signal: None }
    }

    /// The passes in frame order.
    pub fn passes(&self) -> &[PlannedPass] {
        &self.passes
    }

    /// The optional inputs the passes read, and what reads each first.
    pub fn inputs(&self) -> InputNeeds {
        let reader = |slot: Slot| {
            let pass = self.passes.iter().find(|p| p.wiring.iter().any(|&(_, s)| s == slot))?;
            Some(match pass.variant.key.pass() {
                crate::registry::PassKind::Ssdo => "SSDO's bounce",
                crate::registry::PassKind::Temporal => "the temporal accumulation (Temporal::motion_vectors)",
                _ => "the lighting (Config::outputs.lighting)",
            })
        };
        InputNeeds {
            albedo: reader(Slot::Albedo),
            direct_light: reader(Slot::DirectLight),
            motion: reader(Slot::Motion),
        }
    }

    /// Bytes of GPU memory the plan's textures, buffers and uniforms take at
    /// `width` × `height` on a device with `limits` (the app's G-buffer not included).
    pub fn bytes(&self, width: u32, height: u32, limits: &wgpu::Limits) -> u64 {
        FrameSizes::new(&self.config, width, height, limits).bytes(&self.config, &self.targets)
    }

    fn has(&self, target: Target) -> bool {
        self.targets.iter().any(|t| t.target == target)
    }
}

/// The full-resolution outputs.
pub(super) const OUTPUT: Stage = (Target::Occlusion, Target::Bounce, Extent::Full);

/// A plan under construction, handed to each pass's `plan` in turn.
pub(super) struct Planner<'a> {
    registry: &'a Registry,
    pub config: &'a Config,
    pub plan: Plan,
}

impl Planner<'_> {
    /// Appends a pass running the variant of `key`.
    pub fn pass(
        &mut self,
        name: Option<&'static str>,
        key: Key,
        wiring: Vec<(&'static str, Slot)>,
        dispatch: Dispatch,
    ) -> Result<&mut PlannedPass, Error> {
        let variant = self.registry.get(key)?;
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
            keys.iter().map(|&k| self.registry.get(k)).collect::<Result<Vec<_>, _>>()?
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

    /// Allocates a stage's signal (and SSDO's separate bounce).
    pub fn stage(&mut self, (signal, bounce, extent): Stage) {
        let format = if self.config.method == Method::Ssdo {
            wgpu::TextureFormat::Rgba16Float
        } else {
            wgpu::TextureFormat::R32Float
        };
        self.texture(signal, format, extent);
        if self.separate_bounce() {
            self.texture(bounce, wgpu::TextureFormat::Rgba16Float, extent);
        }
    }

    /// SSDO's bounce as a signal of its own (not summed, see [`Config::ssdo_summed`]).
    pub fn separate_bounce(&self) -> bool {
        self.config.method == Method::Ssdo && !self.config.ssdo_summed()
    }

    /// The signal layout in the keys.
    pub fn signal(&self) -> Signal {
        match self.config.method {
            Method::Ssao => Signal::Ssao,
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

/// A pass that reads stage `from` and writes stage `to`: the common
/// bindings, the geometry, `extra`, and the signals in and out.
pub(super) fn stage_wiring(
    p: &Planner,
    geometry: &[(&'static str, Slot)],
    from: Stage,
    to: Stage,
    extra: &[(&'static str, Slot)],
) -> Vec<(&'static str, Slot)> {
    let mut wiring: Vec<_> = COMMON.iter().chain(geometry).chain(extra).copied().collect();
    wiring.extend([("signal_in", Slot::Target(from.0)), ("signal_out", Slot::Target(to.0))]);
    if p.separate_bounce() {
        wiring.extend([("bounce_in", Slot::Target(from.1)), ("bounce_out", Slot::Target(to.1))]);
    }
    wiring
}

/// The plan as `(pass name, variant name)` pairs, for tests and summaries.
impl std::fmt::Display for Plan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let passes: Vec<String> = self.passes.iter().map(|p| format!("{}: {}", p.name, p.variant.name)).collect();
        f.write_str(&passes.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Outputs;

    static GRID: Registry = crate::variants! {
        method: [ssao, ssdo],
        samples: [10, 20],
        filter_kernel: [5],
        upsample_kernel: [3],
        scale: [1, 2],
        adaptive: true,
    };

    fn plan(config: Config) -> String {
        Plan::new(&GRID, &config).map(|p| p.to_string()).unwrap_or_else(|e| e.to_string())
    }

    #[test]
    fn the_lighting_alone_at_half_resolution_is_five_passes_with_the_summed_ssdo_signal() {
        let config = Config { outputs: Outputs::LIGHTING, ..GRID.config() };
        assert_eq!(
            plan(Config { method: Method::Ssdo, ..config }),
            "downsample: downsample_x2, ssdo: ssdo_ambient_s10, filter_x: filter_ssdo_ambient_k5_x, \
             filter_y: filter_ssdo_ambient_k5_y, resolve: resolve_ssdo_ambient_k3_x2"
        );
    }

    #[test]
    fn every_output_is_the_papers_upsampling_then_composite() {
        let config = Config { method: Method::Ssao, outputs: Outputs::ALL, ..GRID.config() };
        assert_eq!(
            plan(config),
            "downsample: downsample_x2, ssao: ssao_s10, filter_x: filter_ssao_k5_x, filter_y: filter_ssao_k5_y, \
             upsample: upsample_ssao_k3_x2, composite: composite_ssao"
        );
    }

    #[test]
    fn full_resolution_without_a_filter_writes_the_outputs_directly() {
        let config =
            Config { method: Method::Ssao, scale: 1, filter_kernel: 1, outputs: Outputs::OCCLUSION, ..GRID.config() };
        let p = Plan::new(&GRID, &config).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(p.to_string(), "ssao: ssao_s10");
        assert_eq!(p.inputs(), InputNeeds { albedo: None, direct_light: None, motion: None });
        assert_eq!(p.targets.iter().map(|t| t.target).collect::<Vec<_>>(), [Target::Occlusion]);
    }

    #[test]
    fn adaptive_sampling_adds_the_importance_map_classification_and_one_pass_per_count() {
        let config = Config {
            method: Method::Ssao,
            samples: crate::Samples::Adaptive(crate::Adaptive {
                counts: crate::SampleSet::new(&[10, 20]).unwrap_or_else(|e| panic!("{e}")),
                budget: 15.0,
                ..Default::default()
            }),
            outputs: Outputs::NONE,
            ..GRID.config()
        };
        assert_eq!(
            plan(config),
            "downsample: downsample_x2, importance: importance, classify_levels: classify_levels, \
             classify: classify, classify_args: classify_args, ssao_s10: ssao_s10, ssao_s20: ssao_s20, \
             filter_x: filter_ssao_k5_x, filter_y: filter_ssao_k5_y"
        );
    }

    #[test]
    fn the_inputs_a_plan_reads_follow_from_its_wiring() {
        let needs = |method, outputs| {
            Plan::new(&GRID, &Config { method, outputs, ..GRID.config() })
                .map(|p| p.inputs())
                .unwrap_or_else(|e| panic!("{e}"))
        };
        let lighting = Some("the lighting (Config::outputs.lighting)");
        let none = InputNeeds { albedo: None, direct_light: None, motion: None };
        assert_eq!(needs(Method::Ssao, Outputs::OCCLUSION), none);
        assert_eq!(needs(Method::Ssdo, Outputs::OCCLUSION), InputNeeds { direct_light: Some("SSDO's bounce"), ..none });
        assert_eq!(
            needs(Method::Ssao, Outputs::LIGHTING),
            InputNeeds { albedo: lighting, direct_light: lighting, ..none }
        );
    }

    #[test]
    fn a_variant_the_grid_lacks_is_an_error_naming_it() {
        let message = plan(Config { filter_kernel: 7, ..GRID.config() });
        assert!(message.contains("filter_kernel") && message.contains('7'), "{message}");
    }
}
