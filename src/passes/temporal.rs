//! Temporal accumulation (temporal.wgsl): this frame's signal averaged into
//! the reprojected history, at the compute resolution, before the filter.
//! What it writes alternates between two textures from frame to frame
//! ([`TargetSpec::alternating`](super::plan::TargetSpec)): this frame's side
//! is what the next passes read, last frame's side is the history.

use super::planner::{Planner, StageTargets, COMMON, GUIDES};
use super::uniforms::{temporal_uniforms, Camera, GenericUniforms, TemporalUniforms};
use super::{Dispatch, Extent, Slot, Target};
use crate::registry::Key;
use crate::{Error, Temporal};
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::Mutex;

/// Plans the accumulation of stage `from` into stage `to`; returns `to`.
pub(super) fn plan(
    p: &mut Planner,
    geometry: &[(&'static str, Slot); 2],
    from: StageTargets,
    to: StageTargets,
    motion_vectors: bool,
    gradient: bool,
) -> Result<StageTargets, Error> {
    // 32-bit float: a running average's small updates survive.
    let format = if p.config.method == crate::Method::Ssao {
        wgpu::TextureFormat::R32Float
    } else {
        wgpu::TextureFormat::Rgba32Float
    };
    p.alternating(to.signal, format, to.extent);
    p.alternating(Target::HistoryGeometry, wgpu::TextureFormat::Rgba32Float, to.extent);
    let mut wiring: Vec<_> = COMMON.iter().chain(geometry).copied().collect();
    wiring.extend([
        ("temporal", Slot::Temporal),
        ("signal_in", Slot::Target(from.signal)),
        ("signal_out", Slot::Target(to.signal)),
        ("history_in", Slot::Previous(to.signal)),
        ("geometry_in", Slot::Previous(Target::HistoryGeometry)),
        ("geometry_out", Slot::Target(Target::HistoryGeometry)),
    ]);
    if p.separate_bounce() {
        p.alternating(to.bounce, wgpu::TextureFormat::Rgba32Float, to.extent);
        wiring.extend([
            ("bounce_in", Slot::Target(from.bounce)),
            ("bounce_out", Slot::Target(to.bounce)),
            ("bounce_history_in", Slot::Previous(to.bounce)),
        ]);
    }
    if motion_vectors {
        wiring.push(("motion_tex", Slot::Motion));
    }
    if gradient {
        wiring.push(("gradient_tex", Slot::Target(Target::Gradient)));
    }
    // At a reduced scale the geometry comes from the downsampling's packed guides.
    let guides = p.config.scale > 1;
    if guides {
        wiring.push(GUIDES);
    }
    let key = Key::Temporal { signal: p.signal(), motion: motion_vectors, gradient, guides };
    p.pass(Some("temporal"), key, wiring, Dispatch::Texels(Extent::Compute))?;
    Ok(to)
}

/// What the accumulation carries from frame to frame: its uniforms, which
/// side of each alternating target is this frame's, and the camera to
/// reproject from.
pub(super) struct History {
    /// `TemporalUniforms`.
    uniforms: wgpu::Buffer,
    /// With the temporal gradient: `GenericUniforms` of last frame's subset.
    previous_subset: Option<wgpu::Buffer>,
    /// Frames prepared: its parity is this frame's side of each alternating target.
    frames: AtomicU32,
    /// Whether last frame's side holds a whole frame at this size.
    written: AtomicBool,
    /// The camera of that frame.
    camera: Mutex<Option<Camera>>,
}

impl History {
    pub(super) fn new(device: &wgpu::Device, gradient: bool) -> Self {
        let uniform = |label, size: usize| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        History {
            uniforms: uniform("ssgi temporal uniforms", std::mem::size_of::<TemporalUniforms>()),
            previous_subset: gradient
                .then(|| uniform("ssgi temporal gradient subset", std::mem::size_of::<GenericUniforms>())),
            frames: AtomicU32::new(0),
            written: AtomicBool::new(false),
            camera: Mutex::new(None),
        }
    }

    pub(super) fn uniforms(&self) -> &wgpu::Buffer {
        &self.uniforms
    }

    pub(super) fn previous_subset(&self) -> Option<&wgpu::Buffer> {
        self.previous_subset.as_ref()
    }

    /// Bytes of its uniforms.
    pub(super) fn bytes(&self) -> u64 {
        self.uniforms.size() + self.previous_subset.as_ref().map_or(0, wgpu::Buffer::size)
    }

    /// This frame's side of an alternating target, or (`previous`) last frame's.
    pub(super) fn side(&self, previous: bool) -> u32 {
        (self.frames.load(Ordering::Relaxed) & 1) ^ u32::from(previous)
    }

    /// The next frame reads no history (new textures, a camera cut).
    pub(super) fn reset(&self) {
        self.written.store(false, Ordering::Relaxed);
    }

    /// Starts a frame seen by `camera`: the sides swap, and its uniforms
    /// reproject from the last prepared frame's camera when that frame wrote
    /// a whole history (else it starts afresh).
    pub(super) fn next_frame(&self, queue: &wgpu::Queue, temporal: &Temporal, camera: Camera) {
        self.frames.fetch_add(1, Ordering::Relaxed);
        let mut last = self.camera.lock().unwrap_or_else(|e| e.into_inner());
        let previous = if self.written.swap(true, Ordering::Relaxed) { last.as_ref() } else { None };
        let values = temporal_uniforms(temporal, previous, &camera);
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&values));
        *last = Some(camera);
    }
}
