//! The plan of a frame: from a [`Config`] and a registry to the passes in
//! frame order, each with its variant, its wiring and its dispatch, and the
//! textures they write. Pure: no device is touched, so a plan can be built
//! and tested anywhere, and [`Pipeline::new`](super::Pipeline::new) builds
//! exactly what it lists.
//!
//! [`Plan::new`] (in the passes' `mod.rs`, beside the modules it calls)
//! reads top to bottom like the frame; each pass's part (its key and its
//! wiring) lives in the pass's own module.

use super::ambient::PlannedModule;
use super::{AdaptiveBuffer, Dispatch, Extent, FrameSizes, Slot, Target};
use crate::registry::{BindingType, Variant};
use crate::{Config, Error};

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
    /// [`Inputs::back_depth`](super::Inputs::back_depth): read with
    /// [`Config::back_faces`](crate::Config::back_faces).
    pub back_depth: Option<&'static str>,
}

/// The passes and textures of one configuration.
#[derive(Clone, Debug)]
pub struct Plan {
    pub(super) config: Config,
    pub(super) passes: Vec<PlannedPass>,
    pub(super) targets: Vec<TargetSpec>,
    /// The last compute-resolution stage's signal and bounce targets.
    pub(super) signal: Option<(Target, Target)>,
    /// The in-app resolve ([`Outputs::ambient`](crate::Outputs::ambient)).
    pub(super) ambient: Option<PlannedModule>,
}

impl Plan {
    /// Every group-0 binding of every variant a pass runs (and of the in-app
    /// resolve's module) has a slot in the pass's wiring that can bind it: a uniform or storage buffer, a
    /// sampler, a texture the plan allocates (a storage texture in the
    /// target's own format) or one of the app's inputs. A template and its
    /// pass module out of step fail here, when the plan is made, not on a
    /// device at the first encode. Slots that a variant does not bind (the
    /// generic uniforms of a specialised variant) are allowed.
    pub fn check_wiring(&self) -> Result<(), Error> {
        let passes = self.passes.iter().flat_map(|p| p.variants().into_iter().map(move |v| (v, &p.wiring)));
        let module = self.ambient.iter().map(|m| (m.variant, &m.wiring));
        for (variant, wiring) in passes.chain(module) {
            for b in variant.bindings.iter().filter(|b| b.group == 0) {
                let slot = wiring.iter().find(|(n, _)| *n == b.name).map(|&(_, s)| s);
                let slot = slot.ok_or(Error::UnboundResource { key: variant.name, name: b.name })?;
                if let Some(expected) = self.slot_mismatch(slot, b.ty) {
                    return Err(Error::MiswiredResource { key: variant.name, name: b.name, expected });
                }
            }
        }
        Ok(())
    }

    /// What a binding of type `ty` needs, if `slot` is not it.
    fn slot_mismatch(&self, slot: Slot, ty: BindingType) -> Option<&'static str> {
        use BindingType as B;
        let target_format = |t: Target| self.targets.iter().find(|s| s.target == t).map(|s| s.format);
        let ok = match slot {
            Slot::Frame | Slot::Generic | Slot::Temporal | Slot::PreviousSubset => ty == B::Uniform,
            Slot::Buffer(_) => matches!(ty, B::Uniform | B::Storage { .. }),
            Slot::AllTiles | Slot::LevelTiles(_) => matches!(ty, B::Storage { .. }),
            Slot::Sampler => ty == B::Sampler,
            Slot::Depth | Slot::BackDepth => matches!(ty, B::Texture | B::DepthTexture),
            Slot::Normals | Slot::Albedo | Slot::DirectLight | Slot::Motion => ty == B::Texture,
            Slot::Previous(t) => ty == B::Texture && target_format(t).is_some(),
            Slot::Target(t) => match (ty, target_format(t)) {
                (B::Texture, Some(_)) => true,
                (B::StorageTexture { format }, Some(f)) => format == f,
                _ => false,
            },
        };
        (!ok).then_some(match slot {
            Slot::Target(_) | Slot::Previous(_) => "a texture the plan allocates, in the binding's format",
            Slot::Sampler => "a sampler",
            Slot::Frame
            | Slot::Generic
            | Slot::Temporal
            | Slot::PreviousSubset
            | Slot::Buffer(_)
            | Slot::AllTiles
            | Slot::LevelTiles(_) => "a buffer of the binding's kind",
            Slot::Depth | Slot::BackDepth | Slot::Normals | Slot::Albedo | Slot::DirectLight | Slot::Motion => {
                "a sampled texture"
            }
        })
    }

    pub(super) fn empty(config: Config) -> Plan {
        Plan { config, passes: Vec::new(), targets: Vec::new(), signal: None, ambient: None }
    }

    /// The passes in frame order.
    pub fn passes(&self) -> &[PlannedPass] {
        &self.passes
    }

    /// The in-app resolve's module, with [`Outputs::ambient`](crate::Outputs::ambient).
    pub fn ambient(&self) -> Option<&'static Variant> {
        self.ambient.as_ref().map(|m| m.variant)
    }

    /// The optional inputs the passes read, and what reads each first.
    pub fn inputs(&self) -> InputNeeds {
        let reader = |slot: Slot| {
            let pass = self.passes.iter().find(|p| p.wiring.iter().any(|&(_, s)| s == slot))?;
            Some(match pass.variant.key.pass() {
                _ if slot == Slot::BackDepth => "the occlusion estimator (Config::back_faces)",
                crate::registry::PassKind::Ssdo => "SSDO's bounce",
                crate::registry::PassKind::Temporal => "the temporal accumulation (Temporal::motion_vectors)",
                _ => "the lighting (Config::outputs.lighting)",
            })
        };
        InputNeeds {
            albedo: reader(Slot::Albedo),
            direct_light: reader(Slot::DirectLight),
            motion: reader(Slot::Motion),
            back_depth: reader(Slot::BackDepth),
        }
    }

    /// Bytes of GPU memory the plan's textures, buffers and uniforms take at
    /// `width` × `height` on a device with `limits` (the app's G-buffer not included).
    pub fn bytes(&self, width: u32, height: u32, limits: &wgpu::Limits) -> u64 {
        FrameSizes::new(&self.config, width, height, limits).bytes(&self.config, &self.targets)
    }

    pub(super) fn has(&self, target: Target) -> bool {
        self.targets.iter().any(|t| t.target == target)
    }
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
    use crate::{Method, Outputs, Registry};

    static GRID: Registry = crate::variants! {
        method: [ssao, ssdo],
        samples: [10, 20],
        filter_kernel: [5],
        upsample_kernel: [3],
        scale: [1, 2],
        adaptive: true,
        bent_normals: true,
        back_faces: true,
    };

    fn plan(config: Config) -> String {
        Plan::new(&GRID, &config).map(|p| p.to_string()).unwrap_or_else(|e| e.to_string())
    }

    #[test]
    fn the_lighting_alone_at_half_resolution_is_five_passes_with_the_summed_ssdo_signal() {
        let config = Config { outputs: Outputs::LIGHTING, ..GRID.config() };
        assert_eq!(
            plan(Config { method: Method::Ssdo, ..config }),
            "downsample: downsample_x2, ssdo: ssdo_ambient_s10, filter_x: filter_ssdo_ambient_k5_x_guides, \
             filter_y: filter_ssdo_ambient_k5_y_guides, resolve: resolve_ssdo_ambient_k3_x2"
        );
    }

    #[test]
    fn every_output_is_the_papers_upsampling_then_composite() {
        let config = Config { method: Method::Ssao, outputs: Outputs::ALL, ..GRID.config() };
        assert_eq!(
            plan(config),
            "downsample: downsample_x2, ssao: ssao_s10, filter_x: filter_ssao_k5_x_guides, filter_y: filter_ssao_k5_y_guides, \
             upsample: upsample_ssao_k3_x2, composite: composite_ssao"
        );
    }

    #[test]
    fn full_resolution_without_a_filter_writes_the_outputs_directly() {
        let config =
            Config { method: Method::Ssao, scale: 1, filter_kernel: 1, outputs: Outputs::OCCLUSION, ..GRID.config() };
        let p = Plan::new(&GRID, &config).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(p.to_string(), "ssao: ssao_s10");
        assert_eq!(p.inputs(), InputNeeds { albedo: None, direct_light: None, motion: None, back_depth: None });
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
             filter_x: filter_ssao_k5_x_guides, filter_y: filter_ssao_k5_y_guides"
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
        let none = InputNeeds { albedo: None, direct_light: None, motion: None, back_depth: None };
        assert_eq!(needs(Method::Ssao, Outputs::OCCLUSION), none);
        assert_eq!(needs(Method::Ssdo, Outputs::OCCLUSION), InputNeeds { direct_light: Some("SSDO's bounce"), ..none });
        assert_eq!(
            needs(Method::Ssao, Outputs::LIGHTING),
            InputNeeds { albedo: lighting, direct_light: lighting, ..none }
        );
    }

    #[test]
    fn bent_normals_ride_the_occlusions_passes_and_leave_the_lighting_as_it_is() {
        let bent = Outputs { bent_normals: true, ..Outputs::OCCLUSION };
        assert_eq!(
            plan(Config { method: Method::Ssao, outputs: bent, ..GRID.config() }),
            "downsample: downsample_x2, ssao: ssao_bent_s10, filter_x: filter_ssao_bent_k5_x_guides, \
             filter_y: filter_ssao_bent_k5_y_guides, upsample: upsample_ssao_bent_k3_x2"
        );
        // With the lighting: SSDO keeps its bounce apart, and the composite is the one without them.
        let config = Config { method: Method::Ssdo, outputs: Outputs { lighting: true, ..bent }, ..GRID.config() };
        let p = Plan::new(&GRID, &config).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            p.to_string(),
            "downsample: downsample_x2, ssdo: ssdo_bent_s10, filter_x: filter_ssdo_bent_k5_x_guides, \
             filter_y: filter_ssdo_bent_k5_y_guides, upsample: upsample_ssdo_bent_k3_x2, composite: composite_ssdo"
        );
        let bent_targets = [Target::RawBent, Target::FilteredXBent, Target::FilteredBent, Target::BentNormals];
        assert!(bent_targets.iter().all(|&t| p.has(t)), "{:?}", p.targets);
        // At full resolution the filter writes them.
        let full = Config { method: Method::Ssao, scale: 1, outputs: bent, ..GRID.config() };
        assert_eq!(plan(full), "ssao: ssao_bent_s10, filter_x: filter_ssao_bent_k5_x, filter_y: filter_ssao_bent_k5_y");
    }

    #[test]
    fn bent_normals_need_a_halton_estimator_no_temporal_accumulation_and_a_grid_with_them() {
        let bent = Config { outputs: Outputs { bent_normals: true, ..Outputs::OCCLUSION }, ..GRID.config() };
        let message = plan(Config { estimator: crate::Estimator::Bitmask, ..bent });
        assert!(message.contains("outputs.bent_normals") && message.contains("bitmask"), "{message}");
        let message = plan(Config { temporal: Some(crate::Temporal::default()), ..bent });
        assert!(message.contains("outputs.bent_normals") && message.contains("temporal"), "{message}");
        static WITHOUT: Registry = crate::variants! { method: [ssao], samples: [10] };
        let config = Config { scale: 1, filter_kernel: 1, ..bent };
        let message = Plan::new(&WITHOUT, &config).map(|p| p.to_string()).unwrap_or_else(|e| e.to_string());
        assert!(message.contains("bent_normals: true"), "{message}");
    }

    #[test]
    fn the_back_face_layer_becomes_a_thickness_beside_the_depth() {
        let config = Config { method: Method::Ssao, back_faces: true, outputs: Outputs::OCCLUSION, ..GRID.config() };
        let p = Plan::new(&GRID, &config).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            p.to_string(),
            "downsample: downsample_x2_back, ssao: ssao_s10_back, filter_x: filter_ssao_k5_x_guides, \
             filter_y: filter_ssao_k5_y_guides, upsample: upsample_ssao_k3_x2"
        );
        let depth = |p: &Plan| p.targets.iter().find(|t| t.target == Target::LowDepth).map(|t| t.format);
        assert_eq!(depth(&p), Some(wgpu::TextureFormat::Rg32Float), "the thickness beside the depth");
        let reads = Some("the occlusion estimator (Config::back_faces)");
        assert_eq!(p.inputs().back_depth, reads);
        // At full resolution the layer is packed for the occlusion pass alone.
        let full = Config { scale: 1, filter_kernel: 1, ..config };
        let p = Plan::new(&GRID, &full).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(p.to_string(), "back_faces: downsample_x1_back, ssao: ssao_s10_back");
        assert_eq!((p.inputs().back_depth, depth(&p)), (reads, Some(wgpu::TextureFormat::Rg32Float)));
    }

    #[test]
    fn a_variant_the_grid_lacks_is_an_error_naming_it() {
        let message = plan(Config { filter_kernel: 7, ..GRID.config() });
        assert!(message.contains("filter_kernel") && message.contains('7'), "{message}");
    }
}
