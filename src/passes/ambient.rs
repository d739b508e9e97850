//! The in-app resolve (ambient.wgsl): not a pass of ssgi's but a WGSL
//! module that the app includes in its own full-resolution pass, with the
//! bind group that feeds it. Its functions upsample the compute-resolution
//! signals at the app's pixel with the standalone resolve's arithmetic, so
//! the app pays for the neighbourhood alone: the pixel's own reads and its
//! store are the app pass's, already paid.

use super::planner::{Planner, StageTargets, GUIDES};
use super::{Resource, Slot};
use crate::registry::{Key, Variant};
use crate::variant_key::Upsampling;
use crate::Error;

/// The in-app resolve of a plan: its module and what each binding binds.
#[derive(Clone, Debug)]
pub struct PlannedModule {
    /// The module's variant ([`Stage::Module`](crate::registry::Stage::Module)).
    pub variant: &'static Variant,
    pub(super) wiring: Vec<(&'static str, Slot)>,
}

/// Plans the in-app resolve of stage `signal`, the last compute-resolution
/// stage, read through `geometry` (the compute-resolution depth and normals).
pub(super) fn plan(p: &mut Planner, geometry: &[(&'static str, Slot); 2], signal: StageTargets) -> Result<(), Error> {
    let config = p.config;
    // Always specialised: the module is compiled into the app's own pipeline.
    let upsampling = (config.scale > 1).then_some(Upsampling { kernel: config.upsample_kernel, scale: config.scale });
    // The bent normal, if asked for too, is the upsampling's output, not the module's.
    let variant = p.variant(Key::Ambient { signal: p.signal().without_bent(), upsampling })?;
    // The module's names carry the `ssgi_` prefix (see ambient.wgsl).
    let mut wiring = vec![
        ("ssgi_frame", Slot::Frame),
        ("ssgi_point_sampler", Slot::Sampler),
        ("ssgi_depth_tex", geometry[0].1),
        ("ssgi_normal_tex", geometry[1].1),
        ("ssgi_guides_tex", GUIDES.1),
        ("ssgi_signal_in", Slot::Target(signal.signal)),
    ];
    if p.separate_bounce() {
        wiring.push(("ssgi_bounce_in", Slot::Target(signal.bounce)));
    }
    p.plan.ambient = Some(PlannedModule { variant, wiring });
    Ok(())
}

/// What the app's pass needs to run the in-app resolve
/// ([`Outputs::ambient`](crate::Outputs::ambient)): the module to include in
/// its shader and the layout of the bind group that feeds it
/// ([`Pipeline::ambient_bind_group`](super::Pipeline::ambient_bind_group)).
///
/// The module declares, all named with an `ssgi_` prefix:
///
/// - `fn ssgi_ambient(pixel: vec2<u32>, depth: f32, normal: vec3<f32>, albedo: vec3<f32>) -> vec3<f32>`:
///   the lit ambient, albedo / π · the ambient irradiance, which the app
///   adds to its direct light (as ssgi's own composite does);
/// - `fn ssgi_irradiance(pixel: vec2<u32>, depth: f32, normal: vec3<f32>) -> vec3<f32>`:
///   that irradiance, the environment through the open directions (SSAO:
///   scaled by the visibility) plus SSDO's bounce;
/// - `fn ssgi_signal(pixel: vec2<u32>, depth: f32, normal: vec3<f32>) -> SsgiSignal`:
///   the signals themselves, `occlusion` and `bounce` as
///   [`Pipeline::occlusion`](super::Pipeline::occlusion) and
///   [`Pipeline::bounce`](super::Pipeline::bounce) hold them;
/// - `fn ssgi_unoccluded_ambient(normal: vec3<f32>, albedo: vec3<f32>) -> vec3<f32>`:
///   the lit ambient without GI, the same environment unoccluded, reading
///   none of ssgi's textures (a GI toggle that keeps the app's lighting);
/// - `fn ssgi_is_sky(depth: f32) -> bool` and `fn ssgi_sky(pixel: vec2<u32>) -> vec3<f32>`:
///   whether a depth is the background, and the environment seen there.
///
/// `pixel` is the full-resolution pixel (`vec2<u32>(position.xy)` in a
/// fragment shader), `depth` the app's hardware depth there and `normal` its
/// world-space G-buffer normal, as [`Inputs`](super::Inputs) gives them to ssgi.
#[derive(Debug)]
pub struct AmbientModule {
    variant: &'static Variant,
    layout: wgpu::BindGroupLayout,
    wiring: Vec<(&'static str, Slot)>,
}

impl AmbientModule {
    pub(super) fn new(device: &wgpu::Device, planned: PlannedModule) -> Self {
        let layout = super::group_layout(device, planned.variant.name, &[planned.variant]);
        AmbientModule { variant: planned.variant, layout, wiring: planned.wiring }
    }

    /// The variant's name (`ambient_ssao_k3_x2`).
    pub fn name(&self) -> &'static str {
        self.variant.name
    }

    /// The variant itself: its group-0 WGSL, as naga validated it, and its bindings.
    pub fn variant(&self) -> &'static Variant {
        self.variant
    }

    /// The module's WGSL with its bindings in bind group `group`: append the
    /// app's own shader source to it, create the app's pipeline with
    /// [`bind_group_layout`](Self::bind_group_layout) at index `group` of its
    /// layout, and bind [`Pipeline::ambient_bind_group`](super::Pipeline::ambient_bind_group) there.
    pub fn source(&self, group: u32) -> String {
        Self::source_at(self.variant, group)
    }

    /// [`source`](Self::source) of a module variant of a registry, before
    /// any pipeline exists (to validate it in the app's CI, say).
    pub fn source_at(variant: &Variant, group: u32) -> String {
        // Every binding of the generated module is in group 0 (the generator
        // checks), and nothing else in naga's WGSL is spelled `@group(`.
        variant.wgsl.replace("@group(0)", &format!("@group({group})"))
    }

    /// The layout of the module's bind group.
    pub fn bind_group_layout(&self) -> &wgpu::BindGroupLayout {
        &self.layout
    }

    /// A bind group of the layout, each binding looked up by `resource`.
    pub(super) fn bind_group<'a>(
        &self,
        device: &wgpu::Device,
        resource: impl Fn(Slot) -> Option<Resource<'a>>,
    ) -> Result<wgpu::BindGroup, Error> {
        let lookup = |name: &str| resource(self.wiring.iter().find(|(n, _)| *n == name)?.1);
        super::bind_group(device, &self.layout, &[self.variant], lookup)
    }
}
