//! What the window shows: one render pass into the surface texture that
//! maps the chosen buffer to display values (display.wgsl) and draws the
//! text over it. No copy besides that pass: the buffers are read where the
//! pipeline and the G-buffer left them. The final image is lit in that pass
//! itself (display_final.wgsl): the app's lighting with ssgi's in-app
//! resolve, so ssgi stops at the compute resolution.

use super::controls::Buffer;
use crate::frame::SceneFrame;
use crate::output::{self, PREVIEW_EXPOSURE as EXPOSURE};
use crate::Error;
use ssgi::{Gpu, Method, Target};
use wgpu_text::glyph_brush::ab_glyph::FontRef;
use wgpu_text::glyph_brush::{Section, Text};
use wgpu_text::{BrushBuilder, TextBrush};

const SHADER: &str = concat!(include_str!("display_common.wgsl"), include_str!("display.wgsl"));
/// The final image's pass, after the ambient module and the app's lighting.
const FINAL_SHADER: &str = concat!(include_str!("display_common.wgsl"), include_str!("display_final.wgsl"));
// Monospaced, so that the table of pass times lines up.
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSansMono.ttf");
/// Text height in pixels.
const TEXT_SIZE: f32 = 14.0;

/// `View` of display.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Default, bytemuck::Pod, bytemuck::Zeroable)]
struct ViewUniforms {
    mode: u32,
    channel: u32,
    exposure: f32,
    srgb_target: u32,
    linearization: [f32; 2],
    distance_range: [f32; 2],
    far_depth: f32,
    texel_size: f32,
    motion_scale: f32,
    _pad: f32,
}

const TONEMAP: u32 = 0;
const GRAY: u32 = 1;
const NORMALS: u32 = 2;
const DISTANCE: u32 = 3;
const NOTHING: u32 = 4;
const DIRECTIONS: u32 = 5;
const MOTION: u32 = 6;

pub struct Display {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    uniforms: wgpu::Buffer,
    srgb_target: bool,
    brush: TextBrush<FontRef<'static>>,
    /// The tile map's sample counts (a fraction of the largest), one texel
    /// a tile, written from the tile lists when the tiles are shown.
    tile_map: Option<wgpu::Texture>,
    /// A 1×1 texture for buffers the configuration does not have.
    empty: wgpu::Texture,
    /// The final image's pass, for the in-app resolve it was built with.
    lit: Option<LitDisplay>,
    format: wgpu::TextureFormat,
}

/// The display pass that lights the final image with one ambient module.
struct LitDisplay {
    /// The module's variant name: a new one (a new configuration) rebuilds it.
    module: &'static str,
    pipeline: wgpu::RenderPipeline,
    gbuffer_layout: wgpu::BindGroupLayout,
    view_layout: wgpu::BindGroupLayout,
}

impl LitDisplay {
    fn new(device: &wgpu::Device, ambient: &ssgi::AmbientModule, format: wgpu::TextureFormat) -> Self {
        let source = format!("{}\n{}\n{FINAL_SHADER}", ambient.source(1), crate::lighting::SOURCE);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("viewer final display"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let gbuffer_layout = crate::lighting::gbuffer_layout(device);
        let uniform = ssgi::registry::BindingType::Uniform;
        let view_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("viewer final display"),
            entries: &[ssgi::passes::layout_entry(0, uniform, wgpu::ShaderStages::FRAGMENT)],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("viewer final display"),
            bind_group_layouts: &[Some(&gbuffer_layout), Some(ambient.bind_group_layout()), Some(&view_layout)],
            immediate_size: 0,
        });
        let pipeline = crate::lighting::full_screen_pipeline(device, "viewer final display", &layout, &module, format);
        LitDisplay { module: ambient.name(), pipeline, gbuffer_layout, view_layout }
    }
}

impl Display {
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, (width, height): (u32, u32)) -> Result<Self, Error> {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("viewer display"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty,
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("viewer display"),
            entries: &[
                entry(
                    0,
                    wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                ),
                entry(
                    1,
                    wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                ),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("viewer display"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline =
            crate::lighting::full_screen_pipeline(device, "viewer display", &pipeline_layout, &module, format);
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("viewer display uniforms"),
            size: std::mem::size_of::<ViewUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let brush = BrushBuilder::using_font_bytes(FONT)
            .map_err(|e| Error::Window(format!("the bundled font: {e}")))?
            .build(device, width, height, format);
        let empty = ssgi::gpu::texture_2d(
            device,
            "viewer empty buffer",
            (1, 1),
            wgpu::TextureFormat::R32Float,
            wgpu::TextureUsages::TEXTURE_BINDING,
        );
        Ok(Display {
            pipeline,
            layout,
            uniforms,
            srgb_target: format.is_srgb(),
            brush,
            tile_map: None,
            empty,
            lit: None,
            format,
        })
    }

    /// The text's projection for a window of `width` × `height`.
    pub fn resize(&self, queue: &wgpu::Queue, (width, height): (u32, u32)) {
        self.brush.resize_view(width as f32, height as f32, queue);
    }

    /// Encodes the pass that draws `buffer` of `frame`, and `lines` of text
    /// over it, into `target`. Where the configuration has no such buffer
    /// the window shows a dark gray, and the text says why.
    pub fn encode(
        &mut self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        frame: &SceneFrame,
        buffer: Buffer,
        lines: &[String],
    ) -> Result<(), Error> {
        // The final image with the in-app resolve: lit in this pass.
        let lit_groups = match (buffer, frame.pipeline.ambient()) {
            (Buffer::Final, Some(ambient)) => Some(self.lit_groups(gpu, frame, ambient)?),
            _ => None,
        };
        let (texture, mut view, note) = match lit_groups {
            Some(_) => (self.empty.clone(), ViewUniforms { exposure: EXPOSURE, ..Default::default() }, None),
            None => self.source(gpu, frame, buffer)?,
        };
        view.srgb_target = u32::from(self.srgb_target);
        gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&view));
        let source = texture.create_view(&Default::default());
        let group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("viewer display"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.uniforms.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&source) },
            ],
        });
        // The text twice: a dark copy a pixel down and right, so it reads on any buffer.
        let mut text = lines.join("\n");
        if let (Some(why), false) = (note, lines.is_empty()) {
            text = format!("{text}\n{why}");
        }
        let shadow = Section::default()
            .add_text(Text::new(&text).with_scale(TEXT_SIZE).with_color([0.0, 0.0, 0.0, 1.0]))
            .with_screen_position((9.0, 9.0));
        let light = Section::default()
            .add_text(Text::new(&text).with_scale(TEXT_SIZE).with_color([1.0, 1.0, 0.85, 1.0]))
            .with_screen_position((8.0, 8.0));
        self.brush
            .queue(&gpu.device, &gpu.queue, [&shadow, &light])
            .map_err(|e| Error::Window(format!("laying out the text: {e}")))?;
        let mut pass = crate::lighting::full_screen_pass(encoder, "viewer display", target);
        match (&lit_groups, &self.lit) {
            (Some(groups), Some(lit)) => {
                pass.set_pipeline(&lit.pipeline);
                for (i, g) in groups.iter().enumerate() {
                    pass.set_bind_group(i as u32, g, &[]);
                }
            }
            _ => {
                pass.set_pipeline(&self.pipeline);
                pass.set_bind_group(0, &group, &[]);
            }
        }
        pass.draw(0..3, 0..1);
        self.brush.draw(&mut pass);
        Ok(())
    }

    /// The final image's pass for `frame`'s in-app resolve (built when its
    /// module changes), and its three bind groups: the G-buffer, this
    /// frame's ambient group, the view.
    fn lit_groups(
        &mut self,
        gpu: &Gpu,
        frame: &SceneFrame,
        ambient: &ssgi::AmbientModule,
    ) -> Result<[wgpu::BindGroup; 3], Error> {
        if self.lit.as_ref().is_none_or(|l| l.module != ambient.name()) {
            self.lit = Some(LitDisplay::new(&gpu.device, ambient, self.format));
        }
        let Some(lit) = &self.lit else { return Err(Error::gpu("the final display pass was not built")) };
        let gbuffer = crate::lighting::gbuffer_group(&gpu.device, &lit.gbuffer_layout, &frame.inputs())?;
        let view = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("viewer final display"),
            layout: &lit.view_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: self.uniforms.as_entire_binding() }],
        });
        Ok([gbuffer, frame.pipeline.ambient_bind_group()?, view])
    }

    /// The texture that holds `buffer`, how to show it, and a note when
    /// there is none.
    fn source(
        &mut self,
        gpu: &Gpu,
        frame: &SceneFrame,
        buffer: Buffer,
    ) -> Result<(wgpu::Texture, ViewUniforms, Option<String>), Error> {
        let p = &frame.pipeline;
        let g = &frame.renderer.gbuffer;
        let config = p.config();
        let base = ViewUniforms { texel_size: 1.0, exposure: EXPOSURE, ..Default::default() };
        let shown = |texture: &wgpu::Texture, view: ViewUniforms| Ok((texture.clone(), view, None));
        let empty = self.empty.clone();
        let none = |why: &str| Ok((empty.clone(), ViewUniforms { mode: NOTHING, ..base }, Some(why.to_string())));
        let tile_pixels = (config.scale * config.tile_size) as f32;
        match buffer {
            Buffer::Final => match p.lighting() {
                Some(t) => shown(t, ViewUniforms { mode: TONEMAP, ..base }),
                None => none("no lighting: --outputs does not list final"),
            },
            Buffer::Occlusion => match p.occlusion() {
                // SSAO: the visibility (r, also when packed with its bent
                // normal); SSDO: the open fraction (a).
                Some(t) => {
                    let channel = if config.method == Method::Ssao { 0 } else { 3 };
                    shown(t, ViewUniforms { mode: GRAY, channel, ..base })
                }
                None if config.method == Method::None => none("no occlusion: method none (press m)"),
                None => none("no full-resolution occlusion: --outputs does not list occlusion"),
            },
            Buffer::Bounce => match p.bounce() {
                Some(t) => shown(t, ViewUniforms { mode: TONEMAP, exposure: 4.0 * EXPOSURE, ..base }),
                None => none("no bounce: SSDO only, with occlusion or bounce in --outputs"),
            },
            Buffer::Normals => shown(&g.normals, ViewUniforms { mode: NORMALS, ..base }),
            Buffer::BentNormals => match p.bent_normals() {
                Some(t) => shown(t, ViewUniforms { mode: DIRECTIONS, ..base }),
                None if config.method == Method::None => none("no bent normals: method none (press m)"),
                None if config.temporal.is_some() => none("no bent normals with temporal accumulation (press t)"),
                None => none("no bent normals with the bitmask estimator (press e)"),
            },
            Buffer::Depth => {
                let (x, y) = frame.camera.depth_linearization();
                let eye = frame.camera.view.inverse().w_axis.truncate();
                let (lo, hi) = frame.scene.mesh.bounds();
                let (centre, reach) = ((lo + hi) * 0.5, 0.5 * (hi - lo).length());
                let d = (eye - centre).length();
                let range = [(d - reach).max(0.0), d + reach];
                let far_depth = frame.camera.far_depth();
                shown(
                    &g.depth,
                    ViewUniforms { mode: DISTANCE, linearization: [x, y], distance_range: range, far_depth, ..base },
                )
            }
            Buffer::Motion => match &g.motion {
                Some((vectors, _, _)) => {
                    shown(vectors, ViewUniforms { mode: MOTION, motion_scale: output::MOTION_SCALE, ..base })
                }
                None => none("no motion vectors: a still scene (the moving one: --scene cornell-moving)"),
            },
            Buffer::Importance => match p.target(Target::Importance) {
                Some(t) => shown(t, ViewUniforms { mode: GRAY, texel_size: tile_pixels, ..base }),
                None => none("no importance map: adaptive sampling only (press a)"),
            },
            Buffer::Tiles => match p.target(Target::Importance) {
                Some(_) => {
                    let map = self.tile_map(gpu, frame)?;
                    shown(&map, ViewUniforms { mode: GRAY, texel_size: tile_pixels, ..base })
                }
                None => none("no tile lists: adaptive sampling only (press a)"),
            },
        }
    }

    /// The tile map of the frame's adaptive pass, read back from its tile
    /// lists (as tiles.png is): a read-back a frame while it is shown.
    fn tile_map(&mut self, gpu: &Gpu, frame: &SceneFrame) -> Result<wgpu::Texture, Error> {
        let adaptive = crate::frame::read_adaptive(gpu, &frame.pipeline)?;
        let (tx, ty) = frame.pipeline.tiles();
        let counts = frame.pipeline.config().samples.counts();
        let max = *counts.last().unwrap_or(&50) as f32;
        let values: Vec<f32> = adaptive
            .importance
            .iter()
            .zip(&adaptive.level_of)
            .map(|(&i, &l)| if i < 0.0 { 0.0 } else { counts[l] as f32 / max })
            .collect();
        let fits = self.tile_map.as_ref().is_some_and(|t| (t.width(), t.height()) == (tx, ty));
        if !fits {
            self.tile_map = Some(ssgi::gpu::texture_2d(
                &gpu.device,
                "viewer tile map",
                (tx, ty),
                wgpu::TextureFormat::R32Float,
                wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            ));
        }
        let map = self.tile_map.clone().ok_or_else(|| Error::gpu("the tile map texture"))?;
        gpu.queue.write_texture(
            map.as_image_copy(),
            bytemuck::cast_slice(&values),
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * tx), rows_per_image: None },
            map.size(),
        );
        Ok(map)
    }
}

/// A copy of the window's texture, made in the frame's own submission
/// before it is presented: what the window showed.
pub struct Capture {
    buffer: wgpu::Buffer,
    width: u32,
    height: u32,
    padded: u32,
    /// Blue first (Bgra8): swap to RGB.
    bgra: bool,
}

impl Capture {
    pub fn encode(device: &wgpu::Device, encoder: &mut wgpu::CommandEncoder, texture: &wgpu::Texture) -> Self {
        let (width, height) = (texture.width(), texture.height());
        let padded = (4 * width).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("viewer screen capture"),
            size: u64::from(padded) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(height),
                },
            },
            texture.size(),
        );
        let bgra = matches!(texture.format(), wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb);
        Capture { buffer, width, height, padded, bgra }
    }

    /// Waits for the copy and writes it as an RGB PNG.
    pub fn write_png(&self, gpu: &Gpu, path: &std::path::Path) -> Result<(), Error> {
        let (tx, rx) = std::sync::mpsc::channel();
        self.buffer.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        gpu.finish()?;
        rx.recv()
            .map_err(|e| Error::gpu(e.to_string()))?
            .map_err(|e| Error::gpu(format!("mapping the screen capture: {e}")))?;
        let mut image = image::RgbImage::new(self.width, self.height);
        {
            let data = self.buffer.get_mapped_range(..).map_err(|e| Error::gpu(e.to_string()))?;
            for (y, row) in data.chunks_exact(self.padded as usize).enumerate() {
                for (x, p) in row[..4 * self.width as usize].chunks_exact(4).enumerate() {
                    let rgb = if self.bgra { [p[2], p[1], p[0]] } else { [p[0], p[1], p[2]] };
                    image.put_pixel(x as u32, y as u32, image::Rgb(rgb));
                }
            }
        }
        self.buffer.unmap();
        crate::output::write_atomic(path, |tmp| {
            image.save_with_format(tmp, image::ImageFormat::Png).map_err(|e| e.to_string())
        })
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_display_shader_validates() {
        let module = match naga::front::wgsl::parse_str(super::SHADER) {
            Ok(m) => m,
            Err(e) => panic!("{}", e.emit_to_string(super::SHADER)),
        };
        let mut validator =
            naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty());
        if let Err(e) = validator.validate(&module) {
            panic!("{e:?}");
        }
    }
}
