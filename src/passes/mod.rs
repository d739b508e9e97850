//! The screen-space GI pipeline: the passes a [`Config`] needs, run with the
//! variants the registry generated for it.
//!
//! ```text
//! app G-buffer ─► downsample (scale > 1) ─► [importance ─► classify] ─► ssao | ssdo per tile list
//!              ─► [[gradient] ─► temporal] ─► filter (kernel > 1) ─┬─► resolve (scale > 1, the lighting alone: upsampling fused into the composite)
//!                                                                  └─► upsample (scale > 1, full-resolution occlusion or bounce asked for) ─► composite
//! ```
//! The occlusion pass always runs over tile lists, one workgroup per tile:
//! with uniform sampling one list holds every tile; with adaptive sampling
//! the GPU sorts tiles into one list per sample count and each list is
//! dispatched indirectly with the variant specialised for its count. Passes
//! a configuration does not need (downsampling and upsampling at full
//! resolution, filtering with kernel 1, the outputs the app did not ask for,
//! the importance map and classification with uniform sampling) are neither
//! compiled nor dispatched.

mod adaptive;
mod ambient;
mod bind;
mod cache;
mod composite;
mod downsample;
mod filter;
mod gradient;
mod occlusion;
mod plan;
mod planner;
mod temporal;
mod uniforms;
mod upsample;

pub use ambient::{AmbientModule, PlannedModule};
pub use bind::{bind_group, compute_pipeline, group_layout, layout_entry, shader_module, Resource};
pub use cache::VariantCache;
pub use uniforms::{
    adaptive_uniforms, frame_uniforms, generic_uniforms, temporal_uniforms, AdaptiveUniforms, Camera, FrameUniforms,
    GenericUniforms, TemporalUniforms,
};

pub use plan::{InputNeeds, Plan, PlannedPass};

/// Each pass's CPU reference, re-exported as [`crate::reference`].
pub(crate) mod references {
    pub use super::adaptive::reference::*;
    pub use super::composite::reference::*;
    pub use super::downsample::reference::*;
    pub use super::filter::reference::*;
    pub use super::gradient::reference::*;
    pub use super::occlusion::reference::*;
    pub use super::temporal::reference::*;
    pub use super::upsample::reference::*;
}

use crate::constants::STRATUM;
use crate::registry::{Registry, Variant};
use crate::{Config, Error, Method, Samples};
use plan::TargetSpec;
use planner::{Planner, StageTargets, OUTPUT};
use temporal::History;

/// The app's G-buffer, at the pipeline's full resolution: every texture the
/// same size (the depth's size is the frame's), each created with
/// `TextureUsages::TEXTURE_BINDING` (the passes only sample them). Which of
/// the optional ones a configuration reads is [`Plan::inputs`];
/// [`Pipeline::new`] and [`Pipeline::encode`] check them.
#[derive(Clone, Copy)]
pub struct Inputs<'a> {
    /// Hardware depth (Depth32Float or R32Float), cleared to the far plane.
    pub depth: &'a wgpu::TextureView,
    /// World-space normals in rgb, in [-1, 1] (any float format).
    pub normals: &'a wgpu::TextureView,
    /// Diffuse albedo in rgb; needed by the composite.
    pub albedo: Option<&'a wgpu::TextureView>,
    /// Outgoing radiance of the direct (shadowed) light in rgb; needed by
    /// SSDO's bounce and by the composite.
    pub direct_light: Option<&'a wgpu::TextureView>,
    /// The back-face layer: hardware depth of the nearest back faces (the
    /// scene drawn again with front faces culled, cleared to the far plane),
    /// in the depth's projection and format. With
    /// [`Config::back_faces`](crate::Config::back_faces), the estimators that
    /// assume a thickness take each occluder's own from it.
    pub back_depth: Option<&'a wgpu::TextureView>,
    /// Per-pixel motion in uv units (this frame's uv minus the previous
    /// frame's, y down) in rg, for moving objects; read by the temporal
    /// accumulation with [`Temporal::motion_vectors`](crate::Temporal::motion_vectors).
    pub motion: Option<&'a wgpu::TextureView>,
    /// The camera the G-buffer was rendered with (its matrices reconstruct
    /// positions from depth).
    pub camera: Camera,
    /// The frame's index: with temporal accumulation, frame `f` takes
    /// subset `f mod 5` of the sample set. Count up by one a frame (it may wrap).
    pub frame: u32,
}

/// The textures the pipeline allocates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// Depth at the compute resolution (scale > 1); with
    /// [`Config::back_faces`](crate::Config::back_faces), Rg32Float with each
    /// texel's thickness in g (at scale 1 too, for the occlusion pass alone).
    LowDepth,
    /// Normals at the compute resolution (scale > 1).
    LowNormals,
    /// The joint bilateral upsampling's guides at the compute resolution
    /// (scale > 1): view distance (0 on the background) and decoded normal,
    /// Rgba32Float, one fetch a neighbour.
    LowGuides,
    /// The importance map, one texel per tile (adaptive; -1 where a tile shows no geometry).
    Importance,
    /// The occlusion pass's output (SSAO visibility, or SSDO's environment
    /// term; alternating with the temporal gradient, which reads last frame's).
    Raw,
    /// SSDO's raw bounce.
    RawBounce,
    /// Between the two passes of the separable filter.
    FilteredX,
    /// The bounce between the two passes of the separable filter.
    FilteredXBounce,
    /// The temporal accumulation's signal (alternating: last frame's is the history).
    Accumulated,
    /// The accumulated bounce (alternating).
    AccumulatedBounce,
    /// The history's geometry: length in frames, view distance, octahedral
    /// normal (Rgba32Float, alternating; 0 where a pixel has no history).
    HistoryGeometry,
    /// The temporal gradient's λ, one texel per stratum (R32Float).
    Gradient,
    /// After the bilateral filter.
    Filtered,
    /// The bounce after the bilateral filter.
    FilteredBounce,
    /// Full-resolution output of the method (see [`Pipeline::occlusion`]).
    Occlusion,
    /// Full-resolution bounce (SSDO).
    Bounce,
    /// SSDO's bent normal from the occlusion pass (SSAO packs its own into [`Target::Raw`]).
    /// At a reduced scale this and the filter's bent normals are kept along
    /// and across each texel's normal: r the component c along it, gba the
    /// tangential part t (the vector is t + n c; the visibility is the signal's a).
    RawBent,
    /// The bent normal between the two passes of the separable filter.
    FilteredXBent,
    /// The bent normal after the bilateral filter.
    FilteredBent,
    /// SSDO's full-resolution bent normal (see [`Pipeline::bent_normals`]).
    BentNormals,
    /// Full-resolution composite (the composite, or the fused resolve).
    Lighting,
}

impl Target {
    /// Lower-case name, as summaries print it.
    pub fn name(self) -> &'static str {
        match self {
            Target::LowDepth => "low_depth",
            Target::LowNormals => "low_normals",
            Target::LowGuides => "low_guides",
            Target::Importance => "importance",
            Target::Raw => "raw",
            Target::RawBounce => "raw_bounce",
            Target::FilteredX => "filtered_x",
            Target::FilteredXBounce => "filtered_x_bounce",
            Target::Accumulated => "accumulated",
            Target::AccumulatedBounce => "accumulated_bounce",
            Target::HistoryGeometry => "history_geometry",
            Target::Gradient => "gradient",
            Target::Filtered => "filtered",
            Target::FilteredBounce => "filtered_bounce",
            Target::Occlusion => "occlusion",
            Target::Bounce => "bounce",
            Target::RawBent => "raw_bent",
            Target::FilteredXBent => "filtered_x_bent",
            Target::FilteredBent => "filtered_bent",
            Target::BentNormals => "bent_normals",
            Target::Lighting => "lighting",
        }
    }
}

/// The adaptive path's buffers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AdaptiveBuffer {
    /// `AdaptiveUniforms`.
    Uniforms,
    /// Importance histogram, `HISTOGRAM_BINS` counts of tiles.
    Histogram,
    /// Level of each histogram bin, for the budget.
    LevelTable,
    /// One tile list per level, `list_stride` words apart.
    TileLists,
    /// Indirect dispatch arguments, 3 words per level.
    DispatchArgs,
}

const HISTOGRAM_BINS: u64 = crate::constants::HISTOGRAM_BINS as u64;

/// What a WGSL binding of a pass is wired to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Slot {
    Frame,
    /// The generic variants' `GenericUniforms`.
    Generic,
    Sampler,
    /// The list of every tile.
    AllTiles,
    /// The tile list of one sample-count level.
    LevelTiles(u32),
    Depth,
    Normals,
    Albedo,
    DirectLight,
    /// The app's motion vectors.
    Motion,
    /// The app's back-face layer.
    BackDepth,
    /// `TemporalUniforms`.
    Temporal,
    /// The temporal gradient's `GenericUniforms`: last frame's subset.
    PreviousSubset,
    /// A target; of an alternating one, this frame's texture.
    Target(Target),
    /// Last frame's texture of an alternating target (the history).
    Previous(Target),
    Buffer(AdaptiveBuffer),
}

/// The size a texture or a dispatch has.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Extent {
    Full,
    Compute,
    /// One texel per tile.
    Tiles,
    /// One texel per stratum of the temporal gradient.
    Strata,
}

/// How a pass is dispatched.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Dispatch {
    /// One invocation per texel of the extent.
    Texels(Extent),
    /// One workgroup per entry of the all-tiles list.
    AllTiles,
    /// The dispatch arguments of one level, written by the GPU.
    Indirect(u32),
    /// One workgroup.
    Once,
}

/// A planned pass with its compute pipeline (one per phase of a temporal
/// occlusion pass, in phase order).
struct Pass {
    plan: PlannedPass,
    pipelines: Vec<(wgpu::ComputePipeline, wgpu::BindGroupLayout)>,
}

struct Texture {
    target: Target,
    /// 0, or for an alternating target which of its two textures.
    side: u32,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
}

struct Buffers {
    all_tiles: wgpu::Buffer,
    adaptive: Vec<(AdaptiveBuffer, wgpu::Buffer)>,
}

/// The frame, pass by pass. Written here, beside the modules it calls, so
/// that a new pass is registered in this one file: its module, the textures
/// it writes ([`Target`]) and its place in the frame.
impl Plan {
    /// The plan of `config` with `registry`'s variants: fails if the
    /// configuration is out of range or needs a variant the registry lacks.
    pub fn new(registry: &Registry, config: &Config) -> Result<Plan, Error> {
        config.check_ranges()?;
        let mut p = Planner { registry, config, plan: Plan::empty(*config) };
        if config.method != Method::None {
            // Compute-resolution geometry: the app's own at scale 1.
            let geometry = if config.scale > 1 { downsample::plan(&mut p)? } else { [Slot::Depth, Slot::Normals] };
            let geometry = [("depth_tex", geometry[0]), ("normal_tex", geometry[1])];
            // With the back-face layer the occlusion pass reads each texel's
            // thickness beside its depth: at full resolution, packed for it alone.
            let occlusion_geometry = if config.back_faces && config.scale == 1 {
                [("depth_tex", downsample::plan_layer(&mut p)?), geometry[1]]
            } else {
                geometry
            };
            // Each stage writes a new signal texture; at scale 1 the last one
            // writes the full-resolution outputs.
            let filter = config.filter_kernel > 1;
            let reduced = config.scale > 1;
            let later = filter || reduced;
            let raw = StageTargets {
                signal: Target::Raw,
                bounce: Target::RawBounce,
                bent: Target::RawBent,
                extent: Extent::Compute,
            };
            let raw = occlusion::plan(
                &mut p,
                &occlusion_geometry,
                if later || config.temporal.is_some() { raw } else { OUTPUT },
            )?;
            let accumulated = match config.temporal {
                Some(t) => {
                    // Config::check_ranges: no bent normal with temporal accumulation.
                    let to = StageTargets { signal: Target::Accumulated, bounce: Target::AccumulatedBounce, ..raw };
                    let gradient = config.runs_gradient();
                    if gradient {
                        gradient::plan(&mut p, &occlusion_geometry, raw, t.motion_vectors)?;
                    }
                    let to = if later { to } else { OUTPUT };
                    temporal::plan(&mut p, &geometry, raw, to, t.motion_vectors, gradient)?
                }
                None => raw,
            };
            let filtered = if filter { filter::plan(&mut p, &geometry, accumulated)? } else { accumulated };
            if reduced {
                upsample::plan(&mut p, &geometry, filtered)?;
            }
            if config.outputs.ambient {
                ambient::plan(&mut p, &geometry, filtered)?;
            }
            p.plan.signal = Some((filtered.signal, filtered.bounce));
        }
        // The paper's separate composite, from the full-resolution outputs
        // (or, without GI, from the environment alone), unless the resolve made the lighting.
        if config.outputs.lighting && !p.plan.has(Target::Lighting) {
            composite::plan(&mut p)?;
        }
        p.plan.check_wiring()?;
        Ok(p.plan)
    }
}

/// The SSAO/SSDO pipeline for one configuration and frame size.
pub struct Pipeline {
    device: wgpu::Device,
    queue: wgpu::Queue,
    config: Config,
    /// The frame's sizes, as allocated.
    sizes: FrameSizes,
    frame: wgpu::Buffer,
    /// `GenericUniforms`, with the generic shader.
    generic: Option<wgpu::Buffer>,
    /// With temporal accumulation.
    history: Option<History>,
    sampler: wgpu::Sampler,
    passes: Vec<Pass>,
    /// The last compute-resolution stage's signal and bounce targets.
    signal: Option<(Target, Target)>,
    /// The textures, fixed by the configuration.
    targets: Vec<TargetSpec>,
    /// The inputs the passes read.
    needs: InputNeeds,
    /// The in-app resolve, with `Outputs::ambient`.
    ambient: Option<AmbientModule>,
    textures: Vec<Texture>,
    buffers: Buffers,
}

fn ceil_div(a: u32, b: u32) -> u32 {
    a.div_ceil(b)
}

/// The sizes that follow from a configuration and a frame size: what
/// [`Pipeline::resize`] allocates, known before it allocates anything.
#[derive(Default)]
struct FrameSizes {
    full: (u32, u32),
    compute: (u32, u32),
    tiles: (u32, u32),
    /// The temporal gradient's strata.
    strata: (u32, u32),
    /// Words from one level's tile list to the next (adaptive; lists start
    /// on the storage offset alignment, so each binds at an offset).
    list_stride: u32,
}

impl FrameSizes {
    fn new(config: &Config, width: u32, height: u32, limits: &wgpu::Limits) -> Self {
        let compute = (ceil_div(width, config.scale), ceil_div(height, config.scale));
        let tiles = (ceil_div(compute.0, config.tile_size), ceil_div(compute.1, config.tile_size));
        let strata = (ceil_div(compute.0, STRATUM), ceil_div(compute.1, STRATUM));
        let align = limits.min_storage_buffer_offset_alignment.max(4) / 4;
        let list_stride = (tiles.0 * tiles.1 + 1).div_ceil(align) * align;
        FrameSizes { full: (width, height), compute, tiles, strata, list_stride }
    }

    fn extent(&self, extent: Extent) -> (u32, u32) {
        match extent {
            Extent::Full => self.full,
            Extent::Compute => self.compute,
            Extent::Tiles => self.tiles,
            Extent::Strata => self.strata,
        }
    }

    fn tile_count(&self) -> u32 {
        self.tiles.0 * self.tiles.1
    }

    fn all_tiles_bytes(&self) -> u64 {
        (u64::from(self.tile_count()) + 1) * 4
    }

    fn tile_lists_bytes(&self, levels: u64) -> u64 {
        levels * u64::from(self.list_stride) * 4
    }

    /// Bytes of the textures `targets`, and of the buffers and uniforms of
    /// `config`, at these sizes.
    fn bytes(&self, config: &Config, targets: &[TargetSpec]) -> u64 {
        let textures: u64 = targets
            .iter()
            .map(|t| {
                let (w, h) = self.extent(t.extent);
                crate::memory::texture_bytes(t.format, w, h) * if t.alternating { 2 } else { 1 }
            })
            .sum();
        let adaptive = match config.samples {
            Samples::Adaptive(a) => {
                let levels = a.counts.counts().len() as u64;
                std::mem::size_of::<AdaptiveUniforms>() as u64
                    + 2 * HISTOGRAM_BINS * 4
                    + self.tile_lists_bytes(levels)
                    + levels * 12
            }
            Samples::Uniform(_) => 0,
        };
        textures + self.all_tiles_bytes() + adaptive + uniform_bytes(config)
    }
}

/// Bytes of the frame uniforms, and of the generic variants' uniforms.
fn uniform_bytes(config: &Config) -> u64 {
    let generic = match config.samples {
        Samples::Uniform(_) if config.shader == crate::Shader::Generic => std::mem::size_of::<GenericUniforms>(),
        _ => 0,
    };
    let temporal = if config.temporal.is_some() { std::mem::size_of::<TemporalUniforms>() } else { 0 };
    // The temporal gradient's subset.
    let gradient = if config.runs_gradient() { std::mem::size_of::<GenericUniforms>() } else { 0 };
    (std::mem::size_of::<FrameUniforms>() + generic + temporal + gradient) as u64
}

impl Pipeline {
    /// Builds the passes `config` needs from `registry`'s variants for the
    /// app's G-buffer `inputs`, at their size. Fails, before allocating
    /// anything, if the configuration is out of range, names a variant the
    /// registry did not generate, lacks an input it reads, or does not fit
    /// the memory there is.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        registry: &Registry,
        config: Config,
        inputs: &Inputs,
    ) -> Result<Self, Error> {
        Self::with_plan(device, queue, Plan::new(registry, &config)?, inputs)
    }

    /// [`new`](Self::new) with a plan the app already made (to count its
    /// memory, or list its variants, first): checks the inputs and the
    /// memory, then builds the plan's pipelines, uniforms, textures and buffers.
    pub fn with_plan(device: &wgpu::Device, queue: &wgpu::Queue, plan: Plan, inputs: &Inputs) -> Result<Self, Error> {
        Self::with_cache(device, queue, plan, inputs, &VariantCache::new())
    }

    /// [`with_plan`](Self::with_plan), taking each variant's compute
    /// pipeline from `cache` (and compiling into it the ones it lacks), so
    /// that pipelines of several configurations share what they have in common.
    pub fn with_cache(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        plan: Plan,
        inputs: &Inputs,
        cache: &VariantCache,
    ) -> Result<Self, Error> {
        let (width, height) = (inputs.depth.texture().width(), inputs.depth.texture().height());
        check_size(device, width, height)?;
        check_inputs(inputs, plan.inputs(), (width, height))?;
        // The memory check before the first pipeline is compiled.
        let sizes = FrameSizes::new(&plan.config, width, height, &device.limits());
        let needed = sizes.bytes(&plan.config, &plan.targets);
        crate::memory::check(device, "the GI pipeline", sizes.full, needed, plan.config.memory_budget, 0)?;
        let config = plan.config;
        let needs = plan.inputs();
        let ambient = plan.ambient.map(|m| AmbientModule::new(device, m));
        let passes = plan
            .passes
            .into_iter()
            .map(|planned| {
                let pipelines = planned.variants().into_iter().map(|v| cache.get(device, v)).collect();
                Pass { plan: planned, pipelines }
            })
            .collect();
        let frame = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("ssgi frame uniforms"),
            size: std::mem::size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let generic = match config.samples {
            Samples::Uniform(n) if config.shader == crate::Shader::Generic => {
                let values = generic_uniforms(&config, n, 0);
                let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("ssgi generic uniforms"),
                    size: std::mem::size_of::<GenericUniforms>() as u64,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                queue.write_buffer(&buffer, 0, bytemuck::bytes_of(&values));
                Some(buffer)
            }
            _ => None,
        };
        let history = config.temporal.map(|_| History::new(device, config.runs_gradient()));
        // Nearest, clamped: textureSampleLevel through it is exact and faster
        // than textureLoad on llvmpipe, and off-frame reads clamp to the edge.
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("ssgi point sampler"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            ..Default::default()
        });
        let placeholder = |label| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: 16,
                usage: wgpu::BufferUsages::STORAGE,
                mapped_at_creation: false,
            })
        };
        let mut pipeline = Pipeline {
            device: device.clone(),
            queue: queue.clone(),
            config,
            sizes: FrameSizes::default(),
            frame,
            generic,
            history,
            sampler,
            passes,
            signal: plan.signal,
            targets: plan.targets,
            needs,
            ambient,
            textures: Vec::new(),
            buffers: Buffers { all_tiles: placeholder("ssgi tile list"), adaptive: Vec::new() },
        };
        pipeline.allocate_at(sizes, needed)?;
        Ok(pipeline)
    }

    /// Reallocates the pipeline's textures and buffers for a new frame size.
    /// On an error the pipeline keeps its previous size and resources.
    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), Error> {
        check_size(&self.device, width, height)?;
        let sizes = FrameSizes::new(&self.config, width, height, &self.device.limits());
        let needed = sizes.bytes(&self.config, &self.targets);
        crate::memory::check(&self.device, "the GI pipeline", sizes.full, needed, self.config.memory_budget, 0)?;
        self.allocate_at(sizes, needed)
    }

    /// Allocates the textures and buffers of `sizes` (`needed` bytes, checked).
    fn allocate_at(&mut self, sizes: FrameSizes, needed: u64) -> Result<(), Error> {
        let (textures, buffers) =
            crate::memory::allocate(&self.device, "the GI pipeline", sizes.full, needed, || self.allocate(&sizes))?;
        self.sizes = sizes;
        self.textures = textures;
        self.buffers = buffers;
        // New textures hold no history.
        self.reset_history();
        Ok(())
    }

    /// Starts the temporal history afresh: the next frame reads none (after
    /// a camera cut; a resize does it itself). Nothing without temporal accumulation.
    pub fn reset_history(&self) {
        if let Some(h) = &self.history {
            h.reset();
        }
    }

    fn allocate(&self, sizes: &FrameSizes) -> (Vec<Texture>, Buffers) {
        let textures = self
            .targets
            .iter()
            .flat_map(|&TargetSpec { target, format, extent, alternating }| {
                let (w, h) = sizes.extent(extent);
                let usage = wgpu::TextureUsages::STORAGE_BINDING
                    | wgpu::TextureUsages::TEXTURE_BINDING
                    | wgpu::TextureUsages::COPY_SRC;
                (0..if alternating { 2 } else { 1 }).map(move |side| {
                    let texture = crate::gpu::texture_2d(&self.device, target.name(), (w, h), format, usage);
                    let view = texture.create_view(&Default::default());
                    Texture { target, side, texture, view }
                })
            })
            .collect();

        // The list of every tile (uniform sampling, and the warm-up).
        let (tiles_x, tiles_y) = sizes.tiles;
        let mut words = Vec::with_capacity(sizes.tile_count() as usize + 1);
        words.push(sizes.tile_count());
        for y in 0..tiles_y {
            words.extend((0..tiles_x).map(|x| x | (y << 16)));
        }
        let buffer = |label, size: u64, usage| {
            self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        let storage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC;
        let all_tiles = buffer("ssgi tile list (all tiles)", sizes.all_tiles_bytes(), storage);
        self.queue.write_buffer(&all_tiles, 0, bytemuck::cast_slice(&words));

        let mut adaptive = Vec::new();
        if let Samples::Adaptive(a) = self.config.samples {
            let uniforms = buffer(
                "ssgi adaptive uniforms",
                std::mem::size_of::<AdaptiveUniforms>() as u64,
                wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            );
            let values = adaptive_uniforms(&a, sizes.tiles, sizes.list_stride);
            self.queue.write_buffer(&uniforms, 0, bytemuck::bytes_of(&values));
            let levels = a.counts.counts().len() as u64;
            adaptive = vec![
                (AdaptiveBuffer::Uniforms, uniforms),
                (AdaptiveBuffer::Histogram, buffer("ssgi importance histogram", HISTOGRAM_BINS * 4, storage)),
                (AdaptiveBuffer::LevelTable, buffer("ssgi level table", HISTOGRAM_BINS * 4, storage)),
                (AdaptiveBuffer::TileLists, buffer("ssgi tile lists", sizes.tile_lists_bytes(levels), storage)),
                (
                    AdaptiveBuffer::DispatchArgs,
                    buffer("ssgi dispatch args", levels * 12, storage | wgpu::BufferUsages::INDIRECT),
                ),
            ];
        }
        (textures, Buffers { all_tiles, adaptive })
    }

    /// The configuration it runs.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// Full resolution (width, height).
    pub fn size(&self) -> (u32, u32) {
        self.sizes.full
    }

    /// Compute resolution: the full resolution divided by the scale, rounded up.
    pub fn compute_size(&self) -> (u32, u32) {
        self.sizes.compute
    }

    /// Tile edge in pixels at the compute resolution.
    pub fn tile_size(&self) -> u32 {
        self.config.tile_size
    }

    /// Tiles across and down at the compute resolution.
    pub fn tiles(&self) -> (u32, u32) {
        self.sizes.tiles
    }

    /// Names of the passes this configuration runs, in order (an adaptive
    /// frame has one occlusion pass per sample count, named by its variant).
    pub fn pass_names(&self) -> Vec<&'static str> {
        self.passes.iter().map(|p| p.plan.name).collect()
    }

    /// The variants this configuration can run, in pass order (a temporal
    /// occlusion pass by its phase 0; [`PlannedPass::phases`] has every phase).
    pub fn variants(&self) -> Vec<&'static Variant> {
        self.passes.iter().map(|p| p.plan.variant).collect()
    }

    /// A texture the pipeline allocated, if this configuration has it (of
    /// an alternating one, the side the last prepared frame writes).
    pub fn target(&self, target: Target) -> Option<&wgpu::Texture> {
        self.texture(target, false).map(|t| &t.texture)
    }

    /// Last frame's side of an alternating target (the history the last
    /// prepared frame reads); `None` for any other.
    pub fn previous_target(&self, target: Target) -> Option<&wgpu::Texture> {
        self.texture(target, true).map(|t| &t.texture)
    }

    /// This frame's (or, `previous`, last frame's) texture of `target`.
    fn texture(&self, target: Target, previous: bool) -> Option<&Texture> {
        let alternating = self.targets.iter().any(|t| t.target == target && t.alternating);
        if previous && !alternating {
            return None;
        }
        let side = match &self.history {
            Some(h) if alternating => h.side(previous),
            _ => 0,
        };
        self.textures.iter().find(|t| t.target == target && t.side == side)
    }

    /// A buffer of the adaptive path, if this configuration has it.
    pub fn adaptive_buffer(&self, which: AdaptiveBuffer) -> Option<&wgpu::Buffer> {
        self.buffers.adaptive.iter().find(|(b, _)| *b == which).map(|(_, buf)| buf)
    }

    /// Splits the words of [`AdaptiveBuffer::TileLists`] into one list of
    /// tile entries (x | y << 16) per level.
    pub fn decode_tile_lists(&self, words: &[u32]) -> Vec<Vec<u32>> {
        let levels = self.config.samples.counts().len();
        let stride = self.sizes.list_stride as usize;
        (0..levels)
            .map(|l| {
                let list = &words[l * stride..(l + 1) * stride];
                let count = (list[0] as usize).min(stride - 1);
                list[1..1 + count].to_vec()
            })
            .collect()
    }

    /// Full-resolution result of the method. SSAO: R32Float visibility in
    /// [0, 1] (with [`Outputs::bent_normals`](crate::Outputs::bent_normals),
    /// Rgba16Float: r the visibility, gba the bent normal). SSDO: Rgba16Float,
    /// rgb the environment irradiance through open directions, a the open fraction. Background pixels hold 1 (visibility
    /// or open fraction). `None` for method `None`, and unless the app asked
    /// for a full-resolution signal ([`Outputs`](crate::Outputs)).
    pub fn occlusion(&self) -> Option<&wgpu::Texture> {
        self.target(Target::Occlusion).filter(|_| self.config.outputs.signals())
    }

    /// The method's signal at the compute resolution after the last
    /// compute-resolution stage (the filter, or the occlusion pass without
    /// it), in the formats of [`occlusion`](Self::occlusion): what an app that
    /// asks for no full-resolution output ([`Outputs::NONE`](crate::Outputs::NONE))
    /// reads. With the lighting alone asked for, SSDO's signal is its
    /// environment and bounce summed (rgb; the filter carries no open
    /// fraction) and there is no separate bounce. `None` for method `None`.
    pub fn signal(&self) -> Option<&wgpu::Texture> {
        self.target(self.signal?.0)
    }

    /// SSDO's bounce at the compute resolution (see [`signal`](Self::signal)).
    pub fn signal_bounce(&self) -> Option<&wgpu::Texture> {
        self.target(self.signal?.1)
    }

    /// The in-app resolve's module and bind group layout, with
    /// [`Outputs::ambient`](crate::Outputs::ambient): the app's own
    /// full-resolution pass includes [`AmbientModule::source`] and binds
    /// [`ambient_bind_group`](Self::ambient_bind_group).
    pub fn ambient(&self) -> Option<&AmbientModule> {
        self.ambient.as_ref()
    }

    /// This frame's bind group of the in-app resolve (the frame uniforms,
    /// the compute-resolution depth, normals and signals). Make it after
    /// [`encode`](Self::encode) or [`prepare`](Self::prepare) each frame:
    /// with temporal accumulation the signal it reads alternates between two
    /// textures. Fails without [`Outputs::ambient`](crate::Outputs::ambient).
    pub fn ambient_bind_group(&self) -> Result<wgpu::BindGroup, Error> {
        let module = self.ambient.as_ref().ok_or(Error::InvalidConfig {
            field: "outputs.ambient",
            value: "false".into(),
            expected: "true, for the in-app resolve's bind group".into(),
        })?;
        module.bind_group(&self.device, |slot| self.resource(slot, None, false))
    }

    /// Full-resolution irradiance of SSDO's bounce (Rgba16Float, rgb).
    pub fn bounce(&self) -> Option<&wgpu::Texture> {
        self.target(Target::Bounce).filter(|_| self.config.outputs.signals())
    }

    /// Full-resolution bent normal, with [`Outputs::bent_normals`](crate::Outputs::bent_normals)
    /// (Rgba16Float): r the visibility (SSDO: the open fraction), gba the
    /// cosine-weighted mean of the open sample directions, world space,
    /// filtered and upsampled relative to each texel's normal. Its direction
    /// is the bent normal; its length is at most the visibility (0 where
    /// every sample is blocked, and on the background), so normalise it
    /// where it is used, falling back to the surface normal where it is 0.
    /// SSAO packs it with its visibility: then it is the
    /// [`occlusion`](Self::occlusion) texture itself.
    pub fn bent_normals(&self) -> Option<&wgpu::Texture> {
        if !self.config.outputs.bent_normals {
            return None;
        }
        self.target(Target::BentNormals).or_else(|| self.target(Target::Occlusion))
    }

    /// Full-resolution outgoing radiance of the composite (Rgba16Float, linear).
    pub fn lighting(&self) -> Option<&wgpu::Texture> {
        self.target(Target::Lighting)
    }

    /// Bytes of GPU memory the pipeline allocated: its textures, buffers and
    /// uniforms (not the app's G-buffer).
    pub fn allocated_bytes(&self) -> u64 {
        let textures: u64 = self
            .textures
            .iter()
            .map(|t| crate::memory::texture_bytes(t.texture.format(), t.texture.width(), t.texture.height()))
            .sum();
        let buffers: u64 = self.buffers.adaptive.iter().map(|(_, b)| b.size()).sum();
        textures
            + buffers
            + self.buffers.all_tiles.size()
            + self.frame.size()
            + self.generic.as_ref().map_or(0, |b| b.size())
            + self.history.as_ref().map_or(0, History::bytes)
    }

    /// The uniforms every pass reads for a frame seen by `camera`.
    pub fn frame_uniforms(&self, camera: &Camera) -> FrameUniforms {
        frame_uniforms(&self.config, camera, self.sizes.full, self.sizes.compute)
    }

    /// Writes the frame's uniforms and encodes every pass.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, inputs: &Inputs) -> Result<(), Error> {
        self.prepare(inputs)?;
        for i in 0..self.passes.len() {
            self.encode_pass(encoder, inputs, i)?;
        }
        Ok(())
    }

    /// Encodes one frame in which every pipeline runs at least one workgroup
    /// (each adaptive level on the first tile), so that drivers that compile
    /// at the first dispatch (lavapipe: 30 to 330 ms a pipeline) do it now,
    /// at start-up, not in the middle of a frame. The next frame overwrites
    /// what it writes.
    pub fn encode_warm_up(&self, encoder: &mut wgpu::CommandEncoder, inputs: &Inputs) -> Result<(), Error> {
        self.prepare(inputs)?;
        for i in 0..self.passes.len() {
            // Every phase's pipeline, so that each compiles now.
            for phase in 0..self.passes[i].pipelines.len() as u32 {
                self.encode_one(encoder, &Inputs { frame: phase, ..*inputs }, i, true)?;
            }
        }
        // Part of a frame: no history for the next.
        self.reset_history();
        Ok(())
    }

    /// Checks the inputs and writes the frame's uniforms (done by
    /// [`encode`](Self::encode); call it once before [`encode_pass`](Self::encode_pass)).
    ///
    /// With temporal accumulation it also starts a new frame: the
    /// alternating targets swap sides, and this frame's history is the last
    /// prepared frame's (so prepare once a frame).
    pub fn prepare(&self, inputs: &Inputs) -> Result<(), Error> {
        check_inputs(inputs, self.needs, self.sizes.full)?;
        let uniforms = self.frame_uniforms(&inputs.camera);
        self.queue.write_buffer(&self.frame, 0, bytemuck::bytes_of(&uniforms));
        if let (Some(h), Some(t)) = (&self.history, &self.config.temporal) {
            h.next_frame(&self.queue, t, inputs.camera);
            // The generic shader reads its frame's subset from its uniform,
            // and the temporal gradient last frame's.
            if let Samples::Uniform(n) = self.config.samples {
                if let Some(buffer) = &self.generic {
                    let values = generic_uniforms(&self.config, n, inputs.frame);
                    self.queue.write_buffer(buffer, 0, bytemuck::bytes_of(&values));
                }
                if let Some(buffer) = h.previous_subset() {
                    let values = generic_uniforms(&self.config, n, inputs.frame.wrapping_sub(1));
                    self.queue.write_buffer(buffer, 0, bytemuck::bytes_of(&values));
                }
            }
        }
        Ok(())
    }

    /// Encodes pass `index` of [`pass_names`](Self::pass_names) in its own
    /// compute pass (for per-pass timing).
    pub fn encode_pass(&self, encoder: &mut wgpu::CommandEncoder, inputs: &Inputs, index: usize) -> Result<(), Error> {
        self.encode_one(encoder, inputs, index, false)
    }

    fn encode_one(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        inputs: &Inputs,
        index: usize,
        warm_up: bool,
    ) -> Result<(), Error> {
        let Some(Pass { plan: pass, pipelines }) = self.passes.get(index) else {
            return Err(Error::Gpu(format!("pass index {index} out of range ({} passes)", self.passes.len())));
        };
        // A temporal occlusion pass runs its frame's phase.
        let (pipeline, group_layout) = &pipelines[inputs.frame as usize % pipelines.len()];
        let variant = pass.phases.get(inputs.frame as usize % pipelines.len()).copied().unwrap_or(pass.variant);
        // The warm-up runs each level's variant directly on the first tile.
        let warm_level = warm_up && matches!(pass.dispatch, Dispatch::Indirect(_));
        let adaptive = |b| self.adaptive_buffer(b);
        let lookup =
            |name: &str| self.resource(pass.wiring.iter().find(|(n, _)| *n == name)?.1, Some(inputs), warm_level);
        let group = bind_group(&self.device, group_layout, &[variant], lookup)?;
        for &b in &pass.clears {
            if let Some(buffer) = adaptive(b) {
                encoder.clear_buffer(buffer, 0, None);
            }
        }
        let mut cpass =
            encoder.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some(pass.name), timestamp_writes: None });
        cpass.set_pipeline(pipeline);
        cpass.set_bind_group(0, &group, &[]);
        match pass.dispatch {
            _ if warm_level => cpass.dispatch_workgroups(1, 1, 1),
            Dispatch::Texels(extent) => {
                let (w, h) = self.sizes.extent(extent);
                let [gx, gy, _] = pass.variant.workgroup_size;
                cpass.dispatch_workgroups(ceil_div(w, gx), ceil_div(h, gy), 1);
            }
            Dispatch::AllTiles => {
                let (x, y) = tile_dispatch(self.sizes.tile_count());
                cpass.dispatch_workgroups(x, y, 1);
            }
            Dispatch::Indirect(level) => {
                let args = adaptive(AdaptiveBuffer::DispatchArgs)
                    .ok_or_else(|| Error::Gpu("adaptive dispatch without its arguments buffer".into()))?;
                cpass.dispatch_workgroups_indirect(args, u64::from(level) * 12);
            }
            Dispatch::Once => cpass.dispatch_workgroups(1, 1, 1),
        }
        Ok(())
    }
}

impl Pipeline {
    /// What `slot` binds this frame; the app's inputs from `inputs`. The
    /// warm-up (`warm_level`) binds every level's tile list to the list of
    /// every tile.
    fn resource<'a>(&'a self, slot: Slot, inputs: Option<&Inputs<'a>>, warm_level: bool) -> Option<Resource<'a>> {
        let adaptive = |b| self.adaptive_buffer(b);
        Some(match slot {
            Slot::Frame => Resource::Buffer(&self.frame),
            Slot::Generic => Resource::Buffer(self.generic.as_ref()?),
            Slot::Sampler => Resource::Sampler(&self.sampler),
            Slot::AllTiles => Resource::Buffer(&self.buffers.all_tiles),
            Slot::LevelTiles(_) if warm_level => Resource::Buffer(&self.buffers.all_tiles),
            Slot::LevelTiles(level) => {
                let bytes = u64::from(self.sizes.list_stride) * 4;
                Resource::BufferRange(adaptive(AdaptiveBuffer::TileLists)?, u64::from(level) * bytes, bytes)
            }
            Slot::Depth => Resource::View(inputs?.depth),
            Slot::Normals => Resource::View(inputs?.normals),
            Slot::Albedo => Resource::View(inputs?.albedo?),
            Slot::DirectLight => Resource::View(inputs?.direct_light?),
            Slot::Motion => Resource::View(inputs?.motion?),
            Slot::BackDepth => Resource::View(inputs?.back_depth?),
            Slot::Temporal => Resource::Buffer(self.history.as_ref()?.uniforms()),
            Slot::PreviousSubset => Resource::Buffer(self.history.as_ref()?.previous_subset()?),
            Slot::Target(t) => Resource::View(&self.texture(t, false)?.view),
            Slot::Previous(t) => Resource::View(&self.texture(t, true)?.view),
            Slot::Buffer(b) => Resource::Buffer(adaptive(b)?),
        })
    }
}

/// Workgroups (x, y) for a tile list of `count` entries: one per entry, with
/// y folding in lists longer than the 65535 limit of one dimension.
pub fn tile_dispatch(count: u32) -> (u32, u32) {
    if count <= 65535 {
        (count, 1)
    } else {
        (65535, count.div_ceil(65535))
    }
}

/// Checks that `inputs` has what `needs` asks for, each input `size`.
fn check_inputs(inputs: &Inputs, needs: InputNeeds, size: (u32, u32)) -> Result<(), Error> {
    let check = |input: &'static str, view: &wgpu::TextureView| {
        let t = view.texture();
        if (t.width(), t.height()) != size {
            return Err(Error::InputMismatch {
                input,
                got: format!("{}x{}", t.width(), t.height()),
                expected: format!("{}x{} (the depth's size, the pipeline's; call resize)", size.0, size.1),
            });
        }
        Ok(())
    };
    check("depth", inputs.depth)?;
    check("normals", inputs.normals)?;
    for (input, view, needed_by) in [
        ("albedo", inputs.albedo, needs.albedo),
        ("direct_light", inputs.direct_light, needs.direct_light),
        ("motion", inputs.motion, needs.motion),
        ("back_depth", inputs.back_depth, needs.back_depth),
    ] {
        match (view, needed_by) {
            (Some(v), _) => check(input, v)?,
            (None, Some(needed_by)) => return Err(Error::MissingInput { input, needed_by }),
            (None, None) => {}
        }
    }
    Ok(())
}

fn check_size(device: &wgpu::Device, width: u32, height: u32) -> Result<(), Error> {
    let max = device.limits().max_texture_dimension_2d;
    if width == 0 || height == 0 {
        return Err(Error::FrameSize { width, height, reason: "both sides must be at least 1 pixel".into() });
    }
    if width > max || height > max {
        return Err(Error::FrameSize { width, height, reason: format!("the adapter allows at most {max} per side") });
    }
    Ok(())
}
