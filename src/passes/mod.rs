//! The screen-space GI pipeline: the passes a [`Config`] needs, run with the
//! variants the registry generated for it.
//!
//! ```text
//! app G-buffer (full res) ─► downsample (scale > 1) ─► ssao | ssdo ─► filter (kernel > 1)
//!                                                    ─► upsample (scale > 1) ─► composite
//! ```
//! Each pass is a compute shader; passes that a configuration does not need
//! (downsampling and upsampling at full resolution, filtering with kernel 1,
//! the composite when it is off) are neither compiled nor dispatched.

mod bind;
mod uniforms;

pub use bind::{bind_group, compute_pipeline, group_layout, shader_module, Resource};
pub use uniforms::{Camera, FrameUniforms};

use crate::registry::{Registry, Variant};
use crate::variant_key as key;
use crate::{Config, Error, Method};

/// The app's G-buffer, at the pipeline's full resolution.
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
    pub camera: Camera,
}

/// What a WGSL binding of a pass is wired to.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Slot {
    Frame,
    Sampler,
    TileList,
    Depth,
    Normals,
    Albedo,
    DirectLight,
    /// One of the pipeline's own textures.
    Target(Target),
}

/// The textures the pipeline allocates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// Depth at the compute resolution (scale > 1).
    LowDepth,
    /// Normals at the compute resolution (scale > 1).
    LowNormals,
    /// The occlusion pass's output (SSAO visibility, or SSDO's environment term).
    Raw,
    /// SSDO's raw bounce.
    RawBounce,
    /// After the bilateral filter.
    Filtered,
    FilteredBounce,
    /// Full-resolution output of the method (see [`Pipeline::occlusion`]).
    Occlusion,
    /// Full-resolution bounce (SSDO).
    Bounce,
    /// Full-resolution composite.
    Lighting,
}

impl Target {
    pub fn name(self) -> &'static str {
        match self {
            Target::LowDepth => "low_depth",
            Target::LowNormals => "low_normals",
            Target::Raw => "raw",
            Target::RawBounce => "raw_bounce",
            Target::Filtered => "filtered",
            Target::FilteredBounce => "filtered_bounce",
            Target::Occlusion => "occlusion",
            Target::Bounce => "bounce",
            Target::Lighting => "lighting",
        }
    }
}

#[derive(Clone, Copy, Debug)]
enum Extent {
    Full,
    Compute,
}

struct Pass {
    name: &'static str,
    variant: &'static Variant,
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    /// WGSL binding name → what it binds.
    wiring: Vec<(&'static str, Slot)>,
    /// Pixels of the dispatch grid; the occlusion pass instead runs one
    /// workgroup per entry of the tile list.
    extent: Extent,
    tiled: bool,
}

struct Texture {
    target: Target,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
}

/// The SSAO/SSDO pipeline for one configuration and frame size.
pub struct Pipeline {
    device: wgpu::Device,
    queue: wgpu::Queue,
    config: Config,
    full: (u32, u32),
    compute: (u32, u32),
    frame: wgpu::Buffer,
    sampler: wgpu::Sampler,
    tile_list: wgpu::Buffer,
    tile_count: u32,
    passes: Vec<Pass>,
    /// (target, format, extent) of each texture, fixed by the configuration.
    target_specs: Vec<(Target, wgpu::TextureFormat, Extent)>,
    textures: Vec<Texture>,
}

fn ceil_div(a: u32, b: u32) -> u32 {
    a.div_ceil(b)
}

impl Pipeline {
    /// Builds the passes `config` needs from `registry`'s variants, for a
    /// `width` × `height` G-buffer. Fails if the configuration is out of range
    /// or names a variant the registry did not generate.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        registry: &Registry,
        config: Config,
        width: u32,
        height: u32,
    ) -> Result<Self, Error> {
        config.validate(registry)?;
        check_size(device, width, height)?;
        let ssdo = config.method == Method::Ssdo;
        let signal = if ssdo { wgpu::TextureFormat::Rgba16Float } else { wgpu::TextureFormat::R32Float };
        let method = config.method.name();
        let scale = config.scale;

        let mut passes = Vec::new();
        let mut specs: Vec<(Target, wgpu::TextureFormat, Extent)> = Vec::new();
        let mut add =
            |name: &'static str, key: String, wiring: Vec<(&'static str, Slot)>, extent, tiled| -> Result<(), Error> {
                let variant = registry.get(&key)?;
                let (pipeline, layout) = compute_pipeline(device, variant);
                passes.push(Pass { name, variant, pipeline, layout, wiring, extent, tiled });
                Ok(())
            };
        use Slot::{Depth, DirectLight, Frame, Normals, Sampler, Target as T, TileList};
        let common = [("frame", Frame), ("point_sampler", Sampler)];

        if config.method != Method::None {
            // Compute-resolution geometry: the app's own at scale 1.
            let (depth, normals) = if scale > 1 {
                specs.push((Target::LowDepth, wgpu::TextureFormat::R32Float, Extent::Compute));
                specs.push((Target::LowNormals, wgpu::TextureFormat::Rgba16Float, Extent::Compute));
                add(
                    "downsample",
                    key::downsample(scale),
                    vec![
                        ("frame", Frame),
                        ("full_depth_tex", Depth),
                        ("full_normal_tex", Normals),
                        ("depth_out", T(Target::LowDepth)),
                        ("normal_out", T(Target::LowNormals)),
                    ],
                    Extent::Compute,
                    false,
                )?;
                (T(Target::LowDepth), T(Target::LowNormals))
            } else {
                (Depth, Normals)
            };
            let geometry = [("depth_tex", depth), ("normal_tex", normals)];

            // Each stage writes a new signal texture; the last one writes the outputs.
            let filter = config.filter_kernel > 1;
            let upsample = scale > 1;
            let output = (Target::Occlusion, Target::Bounce, Extent::Full);
            let raw = if filter || upsample { (Target::Raw, Target::RawBounce, Extent::Compute) } else { output };
            let filtered = if upsample { (Target::Filtered, Target::FilteredBounce, Extent::Compute) } else { output };
            let mut allocate = |(s, b, extent): (Target, Target, Extent)| {
                specs.push((s, signal, extent));
                if ssdo {
                    specs.push((b, wgpu::TextureFormat::Rgba16Float, extent));
                }
            };

            allocate(raw);
            let mut wiring: Vec<_> = common.iter().chain(&geometry).copied().collect();
            wiring.push(("tile_list", TileList));
            if ssdo {
                wiring.extend([("visibility_out", T(raw.0)), ("bounce_out", T(raw.1)), ("direct_tex", DirectLight)]);
            } else {
                wiring.push(("occlusion_out", T(raw.0)));
            }
            add(method, key::occlusion(method, config.samples), wiring, Extent::Compute, true)?;

            // Filter and upsampling read the previous stage and write the next.
            let stage_wiring =
                |from: (Target, Target, Extent), to: (Target, Target, Extent), extra: &[(&'static str, Slot)]| {
                    let mut wiring: Vec<_> = common.iter().chain(&geometry).chain(extra).copied().collect();
                    wiring.extend([("signal_in", T(from.0)), ("signal_out", T(to.0))]);
                    if ssdo {
                        wiring.extend([("bounce_in", T(from.1)), ("bounce_out", T(to.1))]);
                    }
                    wiring
                };
            let mut previous = raw;
            if filter {
                allocate(filtered);
                let wiring = stage_wiring(previous, filtered, &[]);
                add("filter", key::filter(method, config.filter_kernel), wiring, filtered.2, false)?;
                previous = filtered;
            }
            if upsample {
                allocate(output);
                let wiring = stage_wiring(previous, output, &[("full_depth_tex", Depth), ("full_normal_tex", Normals)]);
                add("upsample", key::upsample(method, config.upsample_kernel, scale), wiring, Extent::Full, false)?;
            }
        }

        if config.composite {
            specs.push((Target::Lighting, wgpu::TextureFormat::Rgba16Float, Extent::Full));
            let mut wiring = vec![
                ("frame", Frame),
                ("point_sampler", Sampler),
                ("full_depth_tex", Depth),
                ("full_normal_tex", Normals),
                ("albedo_tex", Slot::Albedo),
                ("direct_tex", DirectLight),
                ("occlusion_tex", T(Target::Occlusion)),
                ("lighting_out", T(Target::Lighting)),
            ];
            if ssdo {
                wiring.push(("bounce_tex", T(Target::Bounce)));
            }
            let composite_method = if config.method == Method::None { "none" } else { method };
            add("composite", key::composite(composite_method), wiring, Extent::Full, false)?;
        }

        let frame = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("ssgi frame uniforms"),
            size: std::mem::size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        // Nearest, clamped: textureSampleLevel through it is exact and faster
        // than textureLoad on llvmpipe, and off-frame reads clamp to the edge.
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("ssgi point sampler"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            ..Default::default()
        });
        let placeholder = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("ssgi tile list"),
            size: 8,
            usage: wgpu::BufferUsages::STORAGE,
            mapped_at_creation: false,
        });
        let mut pipeline = Pipeline {
            device: device.clone(),
            queue: queue.clone(),
            config,
            full: (width, height),
            compute: (ceil_div(width, scale), ceil_div(height, scale)),
            frame,
            sampler,
            tile_list: placeholder,
            tile_count: 0,
            passes,
            target_specs: specs,
            textures: Vec::new(),
        };
        pipeline.resize(width, height)?;
        Ok(pipeline)
    }

    /// Reallocates the pipeline's textures and tile list for a new frame size.
    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), Error> {
        check_size(&self.device, width, height)?;
        let scale = self.config.scale;
        self.full = (width, height);
        self.compute = (ceil_div(width, scale), ceil_div(height, scale));
        self.textures = self
            .target_specs
            .iter()
            .map(|&(target, format, extent)| {
                let (w, h) = match extent {
                    Extent::Full => self.full,
                    Extent::Compute => self.compute,
                };
                let texture = self.device.create_texture(&wgpu::TextureDescriptor {
                    label: Some(target.name()),
                    size: wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::STORAGE_BINDING
                        | wgpu::TextureUsages::TEXTURE_BINDING
                        | wgpu::TextureUsages::COPY_SRC,
                    view_formats: &[],
                });
                let view = texture.create_view(&Default::default());
                Texture { target, texture, view }
            })
            .collect();

        // The uniform path's tile list holds every tile of the compute frame.
        let tiles = (ceil_div(self.compute.0, key::TILE_SIZE), ceil_div(self.compute.1, key::TILE_SIZE));
        self.tile_count = tiles.0 * tiles.1;
        let mut words = Vec::with_capacity(self.tile_count as usize + 1);
        words.push(self.tile_count);
        for y in 0..tiles.1 {
            words.extend((0..tiles.0).map(|x| x | (y << 16)));
        }
        self.tile_list = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("ssgi tile list (all tiles)"),
            size: (words.len() * 4) as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        self.queue.write_buffer(&self.tile_list, 0, bytemuck::cast_slice(&words));
        Ok(())
    }

    pub fn config(&self) -> &Config {
        &self.config
    }

    /// Full resolution (width, height).
    pub fn size(&self) -> (u32, u32) {
        self.full
    }

    /// Compute resolution: the full resolution divided by the scale, rounded up.
    pub fn compute_size(&self) -> (u32, u32) {
        self.compute
    }

    /// Names of the passes this configuration runs, in order.
    pub fn pass_names(&self) -> Vec<&'static str> {
        self.passes.iter().map(|p| p.name).collect()
    }

    /// The variants this configuration runs, in pass order.
    pub fn variants(&self) -> Vec<&'static Variant> {
        self.passes.iter().map(|p| p.variant).collect()
    }

    /// A texture the pipeline allocated, if this configuration has it.
    pub fn target(&self, target: Target) -> Option<&wgpu::Texture> {
        self.textures.iter().find(|t| t.target == target).map(|t| &t.texture)
    }

    /// Full-resolution result of the method. SSAO: R32Float visibility in
    /// [0, 1]. SSDO: Rgba16Float, rgb the environment irradiance through open
    /// directions, a the open fraction. Background pixels hold 1 (visibility
    /// or open fraction). `None` for method `None`.
    pub fn occlusion(&self) -> Option<&wgpu::Texture> {
        self.target(Target::Occlusion)
    }

    /// Full-resolution irradiance of SSDO's bounce (Rgba16Float, rgb).
    pub fn bounce(&self) -> Option<&wgpu::Texture> {
        self.target(Target::Bounce)
    }

    /// Full-resolution outgoing radiance of the composite (Rgba16Float, linear).
    pub fn lighting(&self) -> Option<&wgpu::Texture> {
        self.target(Target::Lighting)
    }

    /// Bytes of GPU memory the pipeline allocated: its textures, tile list and
    /// uniforms (not the app's G-buffer).
    pub fn allocated_bytes(&self) -> u64 {
        let textures: u64 = self
            .textures
            .iter()
            .map(|t| {
                let bytes = t.texture.format().block_copy_size(None).unwrap_or(4);
                u64::from(t.texture.width()) * u64::from(t.texture.height()) * u64::from(bytes)
            })
            .sum();
        textures + self.tile_list.size() + self.frame.size()
    }

    /// The uniforms every pass reads for a frame seen by `camera`.
    pub fn frame_uniforms(&self, camera: &Camera) -> FrameUniforms {
        FrameUniforms::new(&self.config, camera, self.full, self.compute)
    }

    /// Writes the frame's uniforms and encodes every pass.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, inputs: &Inputs) -> Result<(), Error> {
        self.prepare(inputs)?;
        for i in 0..self.passes.len() {
            self.encode_pass(encoder, inputs, i)?;
        }
        Ok(())
    }

    /// Checks the inputs and writes the frame's uniforms (done by
    /// [`encode`](Self::encode); call it once before [`encode_pass`](Self::encode_pass)).
    pub fn prepare(&self, inputs: &Inputs) -> Result<(), Error> {
        let check = |input: &'static str, view: &wgpu::TextureView| {
            let t = view.texture();
            if (t.width(), t.height()) != self.full {
                return Err(Error::InputMismatch {
                    input,
                    got: format!("{}x{}", t.width(), t.height()),
                    expected: format!("{}x{} (the pipeline's size; call resize)", self.full.0, self.full.1),
                });
            }
            Ok(())
        };
        check("depth", inputs.depth)?;
        check("normals", inputs.normals)?;
        for (name, view, needed) in [
            ("albedo", inputs.albedo, self.config.composite),
            ("direct_light", inputs.direct_light, self.config.composite || self.config.method == Method::Ssdo),
        ] {
            match view {
                Some(v) => check(name, v)?,
                None if needed => {
                    let needed_by =
                        if self.config.composite { "the composite (Config::composite)" } else { "SSDO's bounce" };
                    return Err(Error::MissingInput { input: name, needed_by });
                }
                None => {}
            }
        }
        let uniforms = self.frame_uniforms(&inputs.camera);
        self.queue.write_buffer(&self.frame, 0, bytemuck::bytes_of(&uniforms));
        Ok(())
    }

    /// Encodes pass `index` of [`pass_names`](Self::pass_names) in its own
    /// compute pass (for per-pass timing).
    pub fn encode_pass(&self, encoder: &mut wgpu::CommandEncoder, inputs: &Inputs, index: usize) -> Result<(), Error> {
        let Some(pass) = self.passes.get(index) else {
            return Err(Error::Gpu(format!("pass index {index} out of range ({} passes)", self.passes.len())));
        };
        let lookup = |name: &str| {
            let slot = pass.wiring.iter().find(|(n, _)| *n == name)?.1;
            Some(match slot {
                Slot::Frame => Resource::Buffer(&self.frame),
                Slot::Sampler => Resource::Sampler(&self.sampler),
                Slot::TileList => Resource::Buffer(&self.tile_list),
                Slot::Depth => Resource::View(inputs.depth),
                Slot::Normals => Resource::View(inputs.normals),
                Slot::Albedo => Resource::View(inputs.albedo?),
                Slot::DirectLight => Resource::View(inputs.direct_light?),
                Slot::Target(t) => Resource::View(&self.textures.iter().find(|x| x.target == t)?.view),
            })
        };
        let group = bind_group(&self.device, &pass.layout, &[pass.variant], lookup)?;
        let mut cpass =
            encoder.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some(pass.name), timestamp_writes: None });
        cpass.set_pipeline(&pass.pipeline);
        cpass.set_bind_group(0, &group, &[]);
        if pass.tiled {
            let (x, y) = tile_dispatch(self.tile_count);
            cpass.dispatch_workgroups(x, y, 1);
        } else {
            let (w, h) = match pass.extent {
                Extent::Full => self.full,
                Extent::Compute => self.compute,
            };
            let [gx, gy, _] = pass.variant.workgroup_size;
            cpass.dispatch_workgroups(ceil_div(w, gx), ceil_div(h, gy), 1);
        }
        Ok(())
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
