//! `ssgi view`: a window on a scene. The mouse orbits, zooms and pans; the
//! keys ([`controls::KEYS`]) switch the method, samples, estimator, scale, kernels,
//! temporal accumulation and the buffer shown; each pass's time is on
//! screen. A switch builds only the variants the new configuration needs
//! and names them on screen the first time they compile; a switch back
//! compiles nothing (the frame's [`VariantCache`](ssgi::VariantCache)).
//!
//! A frame: the G-buffer and each GI pass, timed as `ssgi render --timings`
//! times them ([`timing::time_frame`]), then one display pass into the
//! window's surface texture (the buffer mapped to display values, and the
//! text), then present. `--script` replays input and takes screenshots
//! ([`script`]), then writes every frame's times to `frames.json`.

pub mod controls;
mod display;
mod frames;
mod orbit;
pub mod script;

pub use frames::{Event, FrameRecord, Steady};

use crate::frame::SceneFrame;
use crate::scenes::Scene;
use crate::snapshot::Run;
use crate::timing::{self, median};
use crate::{Error, DEFAULT_VARIANTS};
use controls::{Action, Buffer, Controls};
use display::{Capture, Display};
use orbit::Orbit;
use script::Step;
use ssgi::{Config, Gpu};
use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

/// What `ssgi view` starts with.
pub struct Options {
    /// A scene name or an OBJ path (as `ssgi render --scene`).
    pub scene: String,
    /// The first configuration; its radius is replaced by the scene's when `scene_radius`.
    pub config: Config,
    pub scene_radius: bool,
    /// The window's inner size, physical pixels.
    pub size: (u32, u32),
    /// Input to replay, then exit.
    pub script: Option<PathBuf>,
    /// Where screenshots (and a script's frames.json) go.
    pub out: PathBuf,
}

/// Frames whose pass times the window shows the median of.
const RECENT_FRAMES: usize = 15;
/// Seconds a notice (a compile, a screenshot) stays on screen.
const NOTICE_SECONDS: f64 = 4.0;
/// Frames a script waits for the window to take a requested size.
const RESIZE_FRAMES: u32 = 100;

/// Opens the window and runs until it is closed, `q` or Esc is pressed, or
/// the script ends.
pub fn run(options: Options) -> Result<(), Error> {
    // Everything that can be wrong with the input, before a window opens.
    let script = match &options.script {
        Some(path) => Some(script::load(path)?),
        None => None,
    };
    let (w, h) = options.size;
    if w == 0 || h == 0 {
        return Err(Error::invalid("size", format!("{w}x{h}"), "at least 1x1"));
    }
    let scene = Scene::load(&options.scene)?;
    let event_loop = EventLoop::new().map_err(|e| {
        Error::Window(format!(
            "{e}: no display to open a window on. Set DISPLAY (X11) or WAYLAND_DISPLAY, or run it under \
             a virtual X server: xvfb-run -a ssgi view ... (Debian: apt-get install xvfb xauth)"
        ))
    })?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut app = App { options, scene: Some(scene), script, viewer: None, error: None };
    event_loop.run_app(&mut app).map_err(|e| Error::Window(e.to_string()))?;
    if let Some(e) = app.error {
        return Err(e);
    }
    if let Some(v) = &app.viewer {
        v.finish()?;
    }
    Ok(())
}

struct App {
    options: Options,
    /// Until the window opens.
    scene: Option<Scene>,
    script: Option<Vec<(usize, Step)>>,
    viewer: Option<Viewer>,
    error: Option<Error>,
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        let Some(scene) = self.scene.take() else { return };
        match Viewer::open(event_loop, &self.options, scene, self.script.take()) {
            Ok(v) => self.viewer = Some(v),
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let Some(viewer) = self.viewer.as_mut() else { return };
        match viewer.handle(event) {
            Ok(Flow::Continue) => {}
            Ok(Flow::Exit) => event_loop.exit(),
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let Some(v) = &self.viewer else { return };
        // Frame after frame while shown; a minimised window waits for its next event.
        if v.minimized {
            event_loop.set_control_flow(ControlFlow::Wait);
        } else {
            event_loop.set_control_flow(ControlFlow::Poll);
            v.window.request_redraw();
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Flow {
    Continue,
    Exit,
}

/// A script being replayed.
struct Player {
    steps: VecDeque<(usize, Step)>,
    /// Frames left to wait.
    wait: u32,
    /// A size asked of the window, and the frames waited for it.
    resize: Option<((u32, u32), u32)>,
    path: PathBuf,
}

#[derive(Default)]
struct Mouse {
    left: bool,
    right: bool,
    shift: bool,
    at: Option<(f64, f64)>,
}

struct Viewer {
    window: Arc<Window>,
    instance: wgpu::Instance,
    surface: wgpu::Surface<'static>,
    surface_config: wgpu::SurfaceConfiguration,
    /// Whether the surface texture can be copied (screen.png).
    can_capture: bool,
    /// The last texture was suboptimal: configure the surface after presenting it.
    suboptimal: bool,
    gpu: Gpu,
    scene_name: String,
    frame: SceneFrame,
    controls: Controls,
    orbit: Orbit,
    display: Display,
    mouse: Mouse,
    minimized: bool,
    out: PathBuf,
    /// The last frames of this configuration: (frame ms, per-pass ms with the G-buffer first).
    recent: VecDeque<(f64, Vec<f64>)>,
    notices: Vec<(Instant, String)>,
    /// The folder the next frame's screenshot goes to.
    screenshot: Option<PathBuf>,
    screenshots_taken: u32,
    /// Variants compiled since the last frame.
    compiled: usize,
    last_start: Option<Instant>,
    records: Vec<FrameRecord>,
    events: Vec<Event>,
    player: Option<Player>,
}

impl Viewer {
    fn open(
        event_loop: &ActiveEventLoop,
        options: &Options,
        scene: Scene,
        script: Option<Vec<(usize, Step)>>,
    ) -> Result<Self, Error> {
        let (w, h) = options.size;
        let attributes = Window::default_attributes()
            .with_title(format!("ssgi view: {}", scene.name))
            .with_inner_size(PhysicalSize::new(w, h));
        let window = Arc::new(event_loop.create_window(attributes).map_err(|e| Error::Window(e.to_string()))?);
        let instance = Gpu::instance(Some(Box::new(event_loop.owned_display_handle())));
        let surface = instance.create_surface(window.clone()).map_err(|e| Error::Window(e.to_string()))?;
        let gpu = Gpu::open(&instance, Some(&surface))?;
        let caps = surface.get_capabilities(&gpu.adapter);
        // A format without sRGB encoding: the display shader writes display values itself.
        let format =
            caps.formats.iter().copied().find(|f| !f.is_srgb()).or(caps.formats.first().copied()).ok_or_else(|| {
                Error::Window(format!("the adapter ({}) cannot present to this window", gpu.describe()))
            })?;
        let can_capture = caps.usages.contains(wgpu::TextureUsages::COPY_SRC);
        let size = window.inner_size();
        let (width, height) = if size.width > 0 && size.height > 0 { (size.width, size.height) } else { (w, h) };
        let surface_config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | if can_capture { wgpu::TextureUsages::COPY_SRC } else { wgpu::TextureUsages::empty() },
            format,
            width,
            height,
            // Not capped by the display's refresh: the frame time is the work's.
            present_mode: wgpu::PresentMode::AutoNoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes.first().copied().unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&gpu.device, &surface_config);
        let orbit = Orbit::new(scene.eye, scene.target);
        let scene_name = options.scene.clone();
        let start = Instant::now();
        // The pipeline computes what the buffer shown needs: the final image first.
        let outputs = controls::outputs_for(Buffer::Final, &options.config);
        let temporal = options.config.temporal.map(|t| scene.temporal(t));
        let config = Config { outputs, temporal, ..options.config };
        let frame = SceneFrame::new(&gpu, &DEFAULT_VARIANTS, scene, config, options.scene_radius, width, height)?;
        frame.warm_up(&gpu)?;
        let display = Display::new(&gpu.device, format, (width, height))?;
        let mut controls = Controls::new(*frame.pipeline.config());
        controls.temporal = frame.scene.temporal(controls.temporal);
        let variants = frame.compiled();
        let ms = start.elapsed().as_secs_f64() * 1e3;
        println!(
            "ssgi view: {} at {width}x{height} on {} ({format:?}{}); compiled {} variants at start-up in {ms:.0} ms",
            frame.scene.name,
            gpu.describe(),
            if can_capture { "" } else { ", no screen capture" },
            variants.len(),
        );
        let player = script.map(|steps| Player {
            steps: steps.into(),
            wait: 0,
            resize: None,
            path: options.script.clone().unwrap_or_default(),
        });
        let mut viewer = Viewer {
            window,
            instance,
            surface,
            surface_config,
            can_capture,
            suboptimal: false,
            gpu,
            scene_name,
            frame,
            controls,
            orbit,
            display,
            mouse: Mouse::default(),
            minimized: false,
            out: options.out.clone(),
            recent: VecDeque::new(),
            notices: Vec::new(),
            screenshot: None,
            screenshots_taken: 0,
            compiled: variants.len(),
            last_start: None,
            records: Vec::new(),
            events: Vec::new(),
            player,
        };
        viewer.event("compiled", "start-up".into(), variants, Some(ms));
        Ok(viewer)
    }

    fn event(&mut self, kind: &'static str, detail: String, variants: Vec<&'static str>, ms: Option<f64>) {
        let frame = self.records.len() as u32;
        self.events.push(Event { frame, kind, detail, variants, ms });
    }

    fn notice(&mut self, text: String) {
        println!("{text}");
        self.notices.push((Instant::now(), text));
    }

    fn handle(&mut self, event: WindowEvent) -> Result<Flow, Error> {
        match event {
            WindowEvent::CloseRequested => return Ok(Flow::Exit),
            WindowEvent::Resized(size) => self.resize(size.width, size.height)?,
            WindowEvent::Occluded(hidden) => self.minimized = hidden,
            WindowEvent::RedrawRequested => return self.redraw(),
            WindowEvent::ModifiersChanged(m) => self.mouse.shift = m.state().shift_key(),
            WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed => {
                let name = match &event.logical_key {
                    Key::Character(c) => c.to_lowercase(),
                    Key::Named(NamedKey::Tab) => "Tab".into(),
                    Key::Named(NamedKey::Escape) => "Escape".into(),
                    Key::Named(n) => format!("{n:?}"),
                    _ => return Ok(Flow::Continue),
                };
                if let Some(action) = Action::for_key(&name, self.mouse.shift) {
                    return self.apply(action);
                }
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let down = state == ElementState::Pressed;
                match button {
                    MouseButton::Left => self.mouse.left = down,
                    MouseButton::Right | MouseButton::Middle => self.mouse.right = down,
                    _ => {}
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                if let Some((x, y)) = self.mouse.at {
                    let (dx, dy) = ((position.x - x) as f32, (position.y - y) as f32);
                    let height = self.surface_config.height.max(1) as f32;
                    if self.mouse.right || (self.mouse.left && self.mouse.shift) {
                        self.orbit.pan(-dx / height, dy / height);
                    } else if self.mouse.left {
                        self.orbit.orbit(0.3 * dx, 0.3 * dy);
                    }
                }
                self.mouse.at = Some((position.x, position.y));
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let lines = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                self.orbit.zoom(0.9f32.powf(lines));
            }
            _ => {}
        }
        Ok(Flow::Continue)
    }

    fn apply(&mut self, action: Action) -> Result<Flow, Error> {
        match action {
            Action::Quit => return Ok(Flow::Exit),
            Action::Screenshot => {
                self.screenshots_taken += 1;
                self.screenshot = Some(self.out.join(format!("shot-{:03}", self.screenshots_taken)));
            }
            Action::PrintConfig => self.print_config(),
            Action::ResetCamera => self.orbit.reset(),
            _ => {
                let config = self.controls.configured(action);
                if config != *self.frame.pipeline.config() {
                    self.reconfigure(config)?;
                }
            }
        }
        Ok(Flow::Continue)
    }

    /// Switches to `config`: builds its pipeline from the frame's compiled
    /// variants and compiles (and warms up) only the ones it lacks. A
    /// configuration that cannot run is named on screen; the frame keeps its own.
    fn reconfigure(&mut self, config: Config) -> Result<(), Error> {
        let start = Instant::now();
        let new = match self.frame.reconfigure(&self.gpu, &DEFAULT_VARIANTS, config) {
            Ok(new) => new,
            Err(Error::Ssgi(ssgi::Error::DeviceLost(m))) => return Err(Error::Ssgi(ssgi::Error::DeviceLost(m))),
            Err(e) => {
                self.controls.config = *self.frame.pipeline.config();
                self.notice(format!("cannot switch to {}: {e}", controls::summary(&config)));
                return Ok(());
            }
        };
        self.controls.config = config;
        self.recent.clear();
        let described = controls::summary(&config);
        if new.is_empty() {
            self.event("compiled", described, new, None);
            return Ok(());
        }
        // Lavapipe compiles at the first dispatch: the warm-up frame is where the compile shows.
        self.frame.camera = self.camera();
        let frame = &self.frame;
        timing::time_submission(&self.gpu, |e| {
            frame.renderer.encode_at(e, &frame.camera, frame.time);
            frame.pipeline.encode_warm_up(e, &frame.inputs())
        })?;
        let ms = start.elapsed().as_secs_f64() * 1e3;
        self.compiled += new.len();
        self.notice(format!("compiled {} in {ms:.0} ms", new.join(", ")));
        self.event("compiled", described, new, Some(ms));
        Ok(())
    }

    fn camera(&self) -> ssgi::Camera {
        let (w, h) = self.frame.pipeline.size();
        self.frame.scene.camera_at(self.orbit.eye, self.orbit.target, w, h)
    }

    fn resize(&mut self, width: u32, height: u32) -> Result<(), Error> {
        self.minimized = width == 0 || height == 0;
        if self.minimized || (width, height) == self.frame.pipeline.size() {
            return Ok(());
        }
        self.surface_config.width = width;
        self.surface_config.height = height;
        self.surface.configure(&self.gpu.device, &self.surface_config);
        self.frame.resize(&self.gpu, &DEFAULT_VARIANTS, width, height)?;
        self.display.resize(&self.gpu.queue, (width, height));
        self.recent.clear();
        self.event("resized", format!("{width}x{height}"), Vec::new(), None);
        Ok(())
    }

    fn redraw(&mut self) -> Result<Flow, Error> {
        if self.minimized {
            return Ok(Flow::Continue);
        }
        let start = Instant::now();
        if let (Some(last), Some(r)) = (self.last_start, self.records.last_mut()) {
            r.interval_ms = Some((start - last).as_secs_f64() * 1e3);
        }
        self.last_start = Some(start);
        self.frame.camera = self.camera();
        self.frame.frame = self.frame.frame.wrapping_add(1);
        self.frame.time = self.frame.time.wrapping_add(1); // a moving part moves a step

        let times = {
            let frame = &self.frame;
            let mut raster = |e: &mut wgpu::CommandEncoder| frame.renderer.encode_at(e, &frame.camera, frame.time);
            timing::time_frame(&self.gpu, &frame.pipeline, &frame.inputs(), &mut Some(&mut raster))?
        };
        let display_start = Instant::now();
        let Some(texture) = self.acquire()? else {
            return Ok(Flow::Continue);
        };
        let lines = if self.controls.text { self.text(&times) } else { Vec::new() };
        let target = texture.texture.create_view(&Default::default());
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        self.display.encode(&self.gpu, &mut encoder, &target, &self.frame, self.controls.buffer, &lines)?;
        let capture = match &self.screenshot {
            Some(_) if self.can_capture => Some(Capture::encode(&self.gpu.device, &mut encoder, &texture.texture)),
            _ => None,
        };
        self.gpu.queue.submit([encoder.finish()]);
        self.window.pre_present_notify();
        self.gpu.queue.present(texture);
        if std::mem::take(&mut self.suboptimal) {
            self.surface.configure(&self.gpu.device, &self.surface_config);
        }
        self.gpu.finish()?;
        let end = Instant::now();

        let gbuffer_ms = times[0];
        self.records.push(FrameRecord {
            frame: self.records.len() as u32,
            frame_ms: (end - start).as_secs_f64() * 1e3,
            interval_ms: None,
            gbuffer_ms,
            gi_ms: times[1..].iter().sum(),
            display_ms: (end - display_start).as_secs_f64() * 1e3,
            buffer: self.controls.buffer.name(),
            passes: self.frame.pipeline.pass_names(),
            compiled: std::mem::take(&mut self.compiled),
            config: controls::summary(self.frame.pipeline.config()),
        });
        self.recent.push_back(((end - start).as_secs_f64() * 1e3, times));
        if self.recent.len() > RECENT_FRAMES {
            self.recent.pop_front();
        }
        if let Some(dir) = self.screenshot.take() {
            self.write_screenshot(&dir, capture)?;
        }
        self.advance_script()
    }

    /// This frame's surface texture; `None` to skip the frame (the surface
    /// was reconfigured or recreated, or is not shown).
    fn acquire(&mut self) -> Result<Option<wgpu::SurfaceTexture>, Error> {
        use wgpu::CurrentSurfaceTexture as S;
        match self.surface.get_current_texture() {
            S::Success(t) => Ok(Some(t)),
            S::Suboptimal(t) => {
                // This frame still presents; the surface is configured again after it.
                self.suboptimal = true;
                Ok(Some(t))
            }
            S::Timeout | S::Occluded => Ok(None),
            S::Outdated => {
                self.surface.configure(&self.gpu.device, &self.surface_config);
                Ok(None)
            }
            S::Lost => {
                self.surface =
                    self.instance.create_surface(self.window.clone()).map_err(|e| Error::Window(e.to_string()))?;
                self.surface.configure(&self.gpu.device, &self.surface_config);
                self.event("surface", "lost and recreated".into(), Vec::new(), None);
                Ok(None)
            }
            S::Validation => Err(Error::Window(
                "acquiring the window's texture failed validation (see the error above); restart ssgi view".into(),
            )),
        }
    }

    /// The text over the frame: what runs, its times, notices, the key table.
    fn text(&mut self, times: &[f64]) -> Vec<String> {
        let (w, h) = self.frame.pipeline.size();
        let info = self.gpu.adapter.get_info();
        let mut lines = vec![
            format!("{}  {w}x{h}  {} ({:?})", self.frame.scene.name, info.name, info.backend),
            controls::summary(self.frame.pipeline.config()),
            format!("showing {} (Tab, F1-F9)   h: keys", self.controls.buffer.name()),
        ];
        let frame_ms: Vec<f64> = self.recent.iter().map(|(ms, _)| *ms).collect();
        let medians: Vec<f64> = (0..times.len())
            .map(|i| {
                let mut v: Vec<f64> = self.recent.iter().filter_map(|(_, t)| t.get(i).copied()).collect();
                v.push(times[i]);
                median(&v)
            })
            .collect();
        let work: f64 = medians.iter().sum();
        lines.push(format!(
            "frame {:.1} ms   G-buffer + GI {work:.1} ms   ({} clock, median of {} frames)",
            median(&frame_ms),
            timing::clock(&self.gpu),
            self.recent.len() + 1,
        ));
        let names = std::iter::once("gbuffer").chain(self.frame.pipeline.pass_names());
        for (name, ms) in names.zip(&medians) {
            lines.push(format!("    {name:<22} {ms:>8.2} ms"));
        }
        self.notices.retain(|(t, _)| t.elapsed().as_secs_f64() < NOTICE_SECONDS);
        lines.extend(self.notices.iter().map(|(_, n)| n.clone()));
        if self.controls.help {
            lines.push(String::new());
            lines.extend(controls::KEYS.iter().map(|(k, what)| format!("{k:<12} {what}")));
        }
        lines
    }

    /// The `ssgi render` command of the current configuration and size (at the scene's camera).
    fn render_args(&self) -> String {
        let p = &self.frame.pipeline;
        crate::describe::render_args(&self.scene_name, p.config(), p.size(), self.frame.scene.radius)
    }

    fn print_config(&self) {
        let camera = if self.orbit.at_home() { "" } else { " (with the scene's camera; the viewer's has moved)" };
        println!("# as ssgi render arguments{camera}:\n{}", self.render_args());
        println!("# as a variants! grid:\n{}", crate::describe::grid(self.frame.pipeline.config()));
    }

    /// Writes the files of `ssgi render` for the frame just presented, and
    /// what the window showed (screen.png).
    fn write_screenshot(&mut self, dir: &std::path::Path, capture: Option<Capture>) -> Result<(), Error> {
        let reproducible = self.orbit.at_home() && self.frame.pipeline.config().temporal.is_none();
        let reproduce = reproducible.then(|| self.render_args());
        let run = Run { camera_path: "viewer".into(), reproduce, ..Run::default() };
        crate::snapshot::write(&self.gpu, &self.frame, dir, run)?;
        let screen = match capture {
            Some(c) => {
                c.write_png(&self.gpu, &dir.join("screen.png"))?;
                "and screen.png"
            }
            None => "(this surface cannot be copied: no screen.png)",
        };
        self.notice(format!("screenshot: {} {screen}", dir.display()));
        self.event("screenshot", dir.display().to_string(), Vec::new(), None);
        Ok(())
    }

    /// Runs the script's steps up to the next that needs frames.
    fn advance_script(&mut self) -> Result<Flow, Error> {
        loop {
            let Some(player) = self.player.as_mut() else { return Ok(Flow::Continue) };
            if player.wait > 0 {
                player.wait -= 1;
                return Ok(Flow::Continue);
            }
            if let Some((size, waited)) = player.resize {
                if self.frame.pipeline.size() != size {
                    if waited >= RESIZE_FRAMES {
                        return Err(Error::Window(format!(
                            "the window did not take the size {}x{} in {RESIZE_FRAMES} frames (it is {}x{})",
                            size.0,
                            size.1,
                            self.frame.pipeline.size().0,
                            self.frame.pipeline.size().1
                        )));
                    }
                    player.resize = Some((size, waited + 1));
                    return Ok(Flow::Continue);
                }
                player.resize = None;
            }
            let Some((line, step)) = player.steps.pop_front() else {
                return Ok(Flow::Exit);
            };
            match step {
                Step::Key { name, shift } => {
                    let action = Action::for_key(&name, shift).ok_or_else(|| Error::Script {
                        path: player.path.clone(),
                        line,
                        message: format!("unknown key `{name}`"),
                    })?;
                    if self.apply(action)? == Flow::Exit {
                        return Ok(Flow::Exit);
                    }
                    if self.screenshot.is_some() {
                        return Ok(Flow::Continue);
                    }
                }
                Step::Orbit { yaw, pitch } => self.orbit.orbit(yaw, pitch),
                Step::Zoom(f) => self.orbit.zoom(f),
                Step::Pan { right, up } => self.orbit.pan(right, up),
                Step::Resize(w, h) => {
                    player.resize = Some(((w, h), 0));
                    // The window's answer is a Resized event; a size it already has sends none.
                    if let Some(size) = self.window.request_inner_size(PhysicalSize::new(w, h)) {
                        self.resize(size.width, size.height)?;
                    }
                    return Ok(Flow::Continue);
                }
                Step::Wait(n) => {
                    player.wait = n.saturating_sub(1);
                    if n > 0 {
                        return Ok(Flow::Continue);
                    }
                }
                Step::Screenshot(name) => {
                    self.screenshot = Some(self.out.join(name));
                    return Ok(Flow::Continue);
                }
                Step::Print => self.print_config(),
            }
        }
    }

    /// After the window closed: a script's frames.json and its summary line.
    fn finish(&self) -> Result<(), Error> {
        if self.player.is_none() {
            return Ok(());
        }
        // Frames of a configuration after its first (the first compiles).
        let steady: Vec<&FrameRecord> = self.records.iter().filter(|r| r.compiled == 0).collect();
        let overall = Steady::of(&steady, "all");
        let mut by_config: Vec<Steady> = Vec::new();
        for r in &steady {
            if !by_config.iter().any(|s| s.config == r.config) {
                let same: Vec<&FrameRecord> = steady.iter().copied().filter(|s| s.config == r.config).collect();
                by_config.push(Steady::of(&same, &r.config));
            }
        }
        #[derive(serde::Serialize)]
        struct Report<'a> {
            device: String,
            clock: &'static str,
            overall: &'a Steady,
            by_config: &'a [Steady],
            frames: &'a [FrameRecord],
            events: &'a [Event],
        }
        let report = Report {
            device: self.gpu.describe(),
            clock: timing::clock(&self.gpu),
            overall: &overall,
            by_config: &by_config,
            frames: &self.records,
            events: &self.events,
        };
        std::fs::create_dir_all(&self.out).map_err(|source| Error::Io { path: self.out.clone(), source })?;
        let path = self.out.join("frames.json");
        let json = serde_json::to_string_pretty(&report)
            .map_err(|e| Error::Output { path: path.clone(), message: e.to_string() })?;
        crate::output::write_atomic(&path, |tmp| std::fs::write(tmp, json).map_err(|e| e.to_string()))?;
        println!("{:<72} {:>6} {:>24} {:>10}", "configuration", "frames", "frame / (G-buffer + GI)", "display ms");
        for s in by_config.iter().chain([&overall]) {
            let [q1, m, q3] = s.frame_over_work;
            println!("{:<72} {:>6} {m:>9.3} ({q1:.3} to {q3:.3}) {:>10.2}", s.config, s.frames, s.display_ms[1]);
        }
        println!("wrote {}", path.display());
        Ok(())
    }
}
