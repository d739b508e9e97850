//! Device set-up and read-back helpers for headless use (the CLI, the tests
//! and the benches). Apps that embed ssgi bring their own device.

use crate::Error;
use std::sync::{Arc, Mutex};

/// A `width` × `height` 2D texture of one mip level and one sample.
pub fn texture_2d(
    device: &wgpu::Device,
    label: &str,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

/// A headless device, with wgpu errors collected rather than panicking.
pub struct Gpu {
    /// The adapter the device was opened on.
    pub adapter: wgpu::Adapter,
    /// The device every ssgi resource is made on.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    errors: Arc<Mutex<Vec<String>>>,
    lost: Arc<Mutex<Option<String>>>,
}

impl Gpu {
    /// Opens the first adapter of the backends in `WGPU_BACKEND` (default:
    /// Vulkan, then GL), with the adapter's full limits.
    pub fn new() -> Result<Self, Error> {
        Self::open(&Self::instance(None), None)
    }

    /// The instance [`new`](Self::new) searches: the backends in
    /// `WGPU_BACKEND` (default Vulkan, then GL), with the display of the
    /// windows it will present to, if any.
    pub fn instance(display: Option<Box<dyn wgpu::wgt::WgpuHasDisplayHandle>>) -> wgpu::Instance {
        let mut desc = match display {
            Some(d) => wgpu::InstanceDescriptor::new_with_display_handle(d),
            None => wgpu::InstanceDescriptor::new_without_display_handle(),
        };
        desc.backends = wgpu::Backends::VULKAN | wgpu::Backends::GL;
        wgpu::Instance::new(desc.with_env())
    }

    /// Opens the first adapter of `instance` (one that can present to
    /// `surface`, if given), with the adapter's full limits.
    pub fn open(instance: &wgpu::Instance, surface: Option<&wgpu::Surface>) -> Result<Self, Error> {
        let backends =
            std::env::var("WGPU_BACKEND").map_or_else(|_| "Vulkan | GL".to_string(), |b| format!("WGPU_BACKEND={b}"));
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: surface,
            ..Default::default()
        }))
        .map_err(|_| Error::NoAdapter {
            backends: if surface.is_some() { format!("{backends}, presenting to the window") } else { backends },
        })?;
        let wanted = wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("ssgi"),
            required_features: adapter.features() & wanted,
            required_limits: adapter.limits(),
            memory_hints: wgpu::MemoryHints::Performance,
            ..Default::default()
        }))
        .map_err(|e| Error::RequestDevice(e.to_string()))?;
        let errors = Arc::new(Mutex::new(Vec::new()));
        let sink = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            // The message with the causes it does not print itself.
            let mut message = e.to_string();
            let mut source = std::error::Error::source(&e);
            while let Some(cause) = source {
                let text = cause.to_string();
                if !message.contains(&text) {
                    message = format!("{message}: {text}");
                }
                source = cause.source();
            }
            if let Ok(mut v) = sink.lock() {
                v.push(message);
            }
        }));
        let lost = Arc::new(Mutex::new(None));
        let lost_sink = lost.clone();
        device.set_device_lost_callback(move |reason, message| {
            if let Ok(mut l) = lost_sink.lock() {
                *l = Some(format!("{reason:?}: {message}"));
            }
        });
        Ok(Self { adapter, device, queue, errors, lost })
    }

    /// "name (backend, driver)" of the adapter.
    pub fn describe(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({:?}, {} {})", info.name, info.backend, info.driver, info.driver_info)
    }

    /// Waits for the queue, then fails if the device was lost or wgpu
    /// reported any error so far.
    pub fn finish(&self) -> Result<(), Error> {
        let poll = self.device.poll(wgpu::PollType::wait_indefinitely());
        if let Some(reason) = self.lost.lock().ok().and_then(|l| l.clone()) {
            return Err(Error::DeviceLost(reason));
        }
        poll.map_err(|e| Error::Gpu(format!("waiting for the GPU: {e}")))?;
        let errors = self.errors.lock().map(|mut v| std::mem::take(&mut *v)).unwrap_or_default();
        if errors.is_empty() {
            Ok(())
        } else {
            Err(Error::Gpu(errors.join("; ")))
        }
    }

    /// Reads a 2D texture back as f32 channels (`channels` per texel):
    /// R32Float, Rg32Float, Rgba16Float, Rgba32Float, Rgba8Unorm and Depth32Float are supported.
    pub fn read_texture(&self, texture: &wgpu::Texture) -> Result<Vec<f32>, Error> {
        let format = texture.format();
        let (bytes_per_texel, channels, aspect) = match format {
            wgpu::TextureFormat::R32Float => (4, 1, wgpu::TextureAspect::All),
            wgpu::TextureFormat::Rg32Float => (8, 2, wgpu::TextureAspect::All),
            wgpu::TextureFormat::Rgba8Unorm => (4, 4, wgpu::TextureAspect::All),
            wgpu::TextureFormat::Depth32Float => (4, 1, wgpu::TextureAspect::DepthOnly),
            wgpu::TextureFormat::Rgba16Float => (8, 4, wgpu::TextureAspect::All),
            wgpu::TextureFormat::Rgba32Float => (16, 4, wgpu::TextureAspect::All),
            other => return Err(Error::Gpu(format!("read-back of {other:?} is not supported"))),
        };
        // WebGL-level adapters (wgpu's GL backend on llvmpipe, say) cannot
        // copy depth: say so before the copy fails validation.
        let depth_copies = wgpu::DownlevelFlags::DEPTH_TEXTURE_AND_BUFFER_COPIES;
        if aspect == wgpu::TextureAspect::DepthOnly
            && !self.adapter.get_downlevel_capabilities().flags.contains(depth_copies)
        {
            let info = self.adapter.get_info();
            return Err(Error::Gpu(format!(
                "reading back a depth texture needs depth-to-buffer copies, which {} ({:?}) lacks: use a Vulkan adapter \
                 (on Debian, install mesa-vulkan-drivers for lavapipe, or run scripts/setup.sh)",
                info.name, info.backend
            )));
        }
        let (w, h) = (texture.width(), texture.height());
        let row = w * bytes_per_texel;
        let padded = row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        // In strips of rows, so that a large texture fits the adapter's largest buffer.
        let max_rows = (self.device.limits().max_buffer_size / u64::from(padded)).clamp(1, u64::from(h)) as u32;
        let mut out = Vec::with_capacity(w as usize * h as usize * channels);
        for y0 in (0..h).step_by(max_rows as usize) {
            let rows = max_rows.min(h - y0);
            let data = self.read_back(u64::from(padded) * u64::from(rows), |encoder, buffer| {
                encoder.copy_texture_to_buffer(
                    wgpu::TexelCopyTextureInfo {
                        texture,
                        mip_level: 0,
                        origin: wgpu::Origin3d { x: 0, y: y0, z: 0 },
                        aspect,
                    },
                    wgpu::TexelCopyBufferInfo {
                        buffer,
                        layout: wgpu::TexelCopyBufferLayout {
                            offset: 0,
                            bytes_per_row: Some(padded),
                            rows_per_image: Some(rows),
                        },
                    },
                    wgpu::Extent3d { width: w, height: rows, depth_or_array_layers: 1 },
                );
            })?;
            for line in data.chunks_exact(padded as usize).map(|l| &l[..row as usize]) {
                match format {
                    wgpu::TextureFormat::Rgba16Float => {
                        out.extend(line.chunks_exact(2).map(|c| half::f16::from_le_bytes([c[0], c[1]]).to_f32()))
                    }
                    wgpu::TextureFormat::Rgba8Unorm => out.extend(line.iter().map(|&b| f32::from(b) / 255.0)),
                    _ => out.extend(line.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))),
                }
            }
        }
        Ok(out)
    }

    /// Reads a buffer (with COPY_SRC usage) back as u32 words.
    pub fn read_buffer(&self, source: &wgpu::Buffer) -> Result<Vec<u32>, Error> {
        let data = self.read_back(source.size(), |encoder, buffer| {
            encoder.copy_buffer_to_buffer(source, 0, buffer, 0, source.size())
        })?;
        Ok(data.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect())
    }

    /// The `size` bytes that `copy` writes into a mappable buffer, once the GPU is done.
    fn read_back(
        &self,
        size: u64,
        copy: impl FnOnce(&mut wgpu::CommandEncoder, &wgpu::Buffer),
    ) -> Result<Vec<u8>, Error> {
        let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = self.device.create_command_encoder(&Default::default());
        copy(&mut encoder, &buffer);
        self.queue.submit([encoder.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        buffer.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        self.finish()?;
        rx.recv()
            .map_err(|e| Error::Gpu(e.to_string()))?
            .map_err(|e| Error::Gpu(format!("mapping the read-back buffer: {e}")))?;
        let data = buffer.get_mapped_range(..).map_err(|e| Error::Gpu(e.to_string()))?.to_vec();
        buffer.unmap();
        Ok(data)
    }
}
