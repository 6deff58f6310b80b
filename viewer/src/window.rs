//! The windowed viewer: a winit window presenting [`Renderer`] frames through a wgpu surface, a free-fly
//! camera, an egui overlay with frame statistics, and screenshots.
//!
//! [`run`] opens the window and returns when it closes. Where no window can be opened (no X11 or Wayland
//! display) it fails with [`ViewerError::NoDisplay`], so a caller can fall back to headless rendering.
//!
//! Controls (physical key positions, so WASD stays put on other layouts):
//!
//! | key                          | action                                                 |
//! |------------------------------|--------------------------------------------------------|
//! | W A S D                      | fly forward, left, back, right (along the view)        |
//! | E or Space / Q or Ctrl       | fly up / down (world Y)                                |
//! | Shift (held)                 | fly five times faster                                  |
//! | right or left mouse (held)   | look around                                            |
//! | mouse wheel                  | scale the flying speed (x1.25 a notch)                 |
//! | [ / ]                        | lower / raise the sun by 2 degrees                     |
//! | , / .                        | turn the sun by 10 degrees (azimuth)                   |
//! | 1 to 9                       | jump to the pack's named camera, at its time of day    |
//! | F1 or H                      | show / hide the overlay                                |
//! | F6                           | shadow debug views, in turn                            |
//! | F7                           | the sun's bounce light (reflective shadow map) off / on |
//! | F8                           | bloom off / on                                         |
//! | F9                           | auto exposure on / off (off: the EV it had reached)    |
//! | F10                          | the terrain's shadows past the cascades off / on       |
//! | F11                          | anti-aliasing: TAA, FXAA, off, in turn                 |
//! | O                            | ambient occlusion (GTAO) off / on                      |
//! | F12 or P                     | write `screenshot-<unix time>.png` (without overlay)   |
//! | Esc                          | close                                                  |
//!
//! Input that egui wants (a click or drag on the overlay) does not reach the camera.
//!
//! Screenshots render the current view once more into an offscreen texture of the surface's format and
//! read that back, so they never include the overlay and work whatever usages the surface allows.

use std::collections::HashSet;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use anyhow::{Context as _, anyhow};
use glam::Vec3;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::error::EventLoopError;
use winit::event::{
    DeviceEvent, DeviceId, ElementState, KeyEvent, MouseButton, MouseScrollDelta, WindowEvent,
};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Window, WindowId};

use runtime::headless::Launch;
use runtime::renderer::FrameStats;
use runtime::residency::Residency;
use runtime::{Camera, Gpu, Pack, RenderSettings, Renderer, Shot, capture};

/// What [`run`] does besides showing the pack.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// The window title (the pack's name).
    pub title: String,
    /// Close after this many presented frames (scripted runs); `None` runs until closed.
    pub max_frames: Option<u32>,
    /// Write a screenshot once this many frames are presented (scripted runs).
    pub screenshot_after: Option<u32>,
    /// The settings' exposure was chosen by the user (`--ev100`): a named camera's own exposure does
    /// not replace it when the number keys switch to it.
    pub fixed_exposure: bool,
}

/// Why [`run`] failed.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// No window can be opened here (no display server, or it refused the window). Nothing was rendered;
    /// rendering headless may still work.
    #[error("no display: {0}; use --headless")]
    NoDisplay(String),
    /// Anything else: the device, the surface, the pack, a screenshot requested by [`Options`].
    #[error(transparent)]
    Other(#[from] anyhow::Error),
}

/// Opens a window showing `startup.pack` and runs until it is closed (Esc, the window's close button, or
/// [`Options::max_frames`]). The start-up report is printed to stderr once the first frame is presented.
///
/// # Errors
///
/// [`ViewerError::NoDisplay`] when the event loop or the window cannot be created (on Linux: neither
/// `WAYLAND_DISPLAY` nor `DISPLAY` names a display that answers); [`ViewerError::Other`] when the device,
/// the surface or the pack upload fails, or a screenshot asked for by [`Options::screenshot_after`] cannot
/// be written.
pub fn run(startup: Startup) -> Result<(), ViewerError> {
    let event_loop = EventLoop::new().map_err(event_loop_error)?;
    let mut app = App {
        startup: Some(startup),
        viewer: None,
        error: None,
    };
    event_loop
        .run_app(&mut app)
        .context("running the event loop")?;
    app.error.map_or(Ok(()), Err)
}

/// An event loop that cannot be made for want of a display is [`ViewerError::NoDisplay`].
fn event_loop_error(error: EventLoopError) -> ViewerError {
    match error {
        EventLoopError::Os(error) => no_display(&error),
        EventLoopError::NotSupported(_) => ViewerError::NoDisplay(error.to_string()),
        other => anyhow::Error::new(other)
            .context("creating the event loop")
            .into(),
    }
}

/// winit's OS error without the `os error at FILE:LINE: ` that starts its message.
fn no_display(error: &winit::error::OsError) -> ViewerError {
    let text = error.to_string();
    let message = text
        .strip_prefix("os error at ")
        .and_then(|rest| rest.split_once(": "))
        .map_or(text.as_str(), |(_, message)| message);
    ViewerError::NoDisplay(message.trim_end_matches('.').to_owned())
}

// --------------------------------------------------------------------------------------------------
// The event loop: starts the viewer on the first `resumed` and hands it the events.

/// What [`run`] shows, and how; kept until the event loop can create the window.
pub struct Startup {
    pub pack: Pack<runtime::Mmap>,
    pub settings: RenderSettings,
    /// Where the free-fly camera starts.
    pub camera: Camera,
    /// The time of day it starts at: a named camera's own, else [`Shot::SCENE`].
    pub shot: Shot,
    /// The window's inner size, pixels.
    pub size: (u32, u32),
    /// When the process started, and how long mapping the pack took (for the start-up report).
    pub launch: Instant,
    pub open: Duration,
    pub options: Options,
}

struct App {
    startup: Option<Startup>,
    viewer: Option<Viewer>,
    /// The error that ended the event loop.
    error: Option<ViewerError>,
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, error: ViewerError) {
        self.error = Some(error);
        event_loop.exit();
    }
}

/// Whether the viewer goes on after an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Flow {
    Continue,
    Exit,
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        // Later resumes (mobile platforms) keep the viewer they have.
        let Some(startup) = self.startup.take() else {
            return;
        };
        match Viewer::new(event_loop, startup) {
            Ok(viewer) => self.viewer = Some(viewer),
            Err(error) => self.fail(event_loop, error),
        }
    }

    fn window_event(
        &mut self,
        event_loop: &ActiveEventLoop,
        _window: WindowId,
        event: WindowEvent,
    ) {
        let Some(viewer) = &mut self.viewer else {
            return;
        };
        match viewer.window_event(&event) {
            Ok(Flow::Continue) => {}
            Ok(Flow::Exit) => event_loop.exit(),
            Err(error) => self.fail(event_loop, error.into()),
        }
    }

    fn device_event(
        &mut self,
        _event_loop: &ActiveEventLoop,
        _device: DeviceId,
        event: DeviceEvent,
    ) {
        if let (Some(viewer), DeviceEvent::MouseMotion { delta }) = (&mut self.viewer, event) {
            viewer.controls.look(&mut viewer.camera, delta);
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(viewer) = &self.viewer
            && !viewer.minimised
        {
            viewer.window.request_redraw();
        }
    }
}

// --------------------------------------------------------------------------------------------------
// The viewer: window, surface, device, renderer, overlay and camera.

/// GPU timestamps are read (which waits for the GPU) once per this many frames.
const TIMING_INTERVAL: u32 = 30;

struct Viewer {
    /// Kept mapped: with a GPU budget the renderer streams from it every frame.
    pack: Pack<runtime::Mmap>,
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    gpu: Gpu,
    renderer: Renderer,
    features: Vec<&'static str>,
    overlay: Overlay,
    camera: Camera,
    controls: Controls,
    clock: FrameClock,
    /// The last frame's counts, with the last GPU times read.
    stats: FrameStats,
    presented: u32,
    /// Seconds of frames so far (what moves, the wind in the grass, follows it).
    elapsed_s: f64,
    minimised: bool,
    options: Options,
    /// Start-up times, reported once the first frame is presented.
    launch: Option<Launch>,
}

impl Viewer {
    fn new(event_loop: &ActiveEventLoop, startup: Startup) -> Result<Self, ViewerError> {
        let Startup {
            pack,
            settings,
            camera,
            shot,
            size,
            launch,
            open,
            options,
        } = startup;
        let attributes = Window::default_attributes()
            .with_title(&options.title)
            .with_inner_size(PhysicalSize::new(size.0, size.1));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|error| no_display(&error))?,
        );

        let start = Instant::now();
        let instance = instance_with_display(event_loop);
        let surface = instance
            .create_surface(window.clone())
            .context("creating the window surface")?;
        let gpu = Gpu::new(instance, Some(&surface)).context("creating the GPU device")?;
        let device = start.elapsed();

        let size = window.inner_size();
        let config =
            runtime::gpu::surface_config(&surface, &gpu.adapter, (size.width, size.height))
                .with_context(|| {
                    format!(
                        "the window surface offers no 8-bit sRGB format (it offers {:?})",
                        surface.get_capabilities(&gpu.adapter).formats
                    )
                })?;
        surface.configure(&gpu.device, &config);
        let mut renderer = Renderer::new(
            &gpu,
            &pack,
            settings,
            config.format,
            (config.width, config.height),
        )
        .context("uploading the pack")?;
        renderer.set_shot(&gpu, shot);
        let overlay = Overlay::new(&window, &gpu, config.format);
        Ok(Viewer {
            pack,
            features: renderer.features(),
            window,
            surface,
            config,
            gpu,
            renderer,
            overlay,
            camera,
            controls: Controls::default(),
            clock: FrameClock::new(),
            stats: FrameStats::default(),
            presented: 0,
            elapsed_s: 0.0,
            minimised: false,
            options,
            launch: Some(Launch {
                at: launch,
                open,
                device,
            }),
        })
    }

    fn window_event(&mut self, event: &WindowEvent) -> anyhow::Result<Flow> {
        let consumed = self.overlay.on_event(&self.window, event);
        match event {
            WindowEvent::CloseRequested => return Ok(Flow::Exit),
            WindowEvent::RedrawRequested => return self.redraw(),
            WindowEvent::Resized(size) => self.resize(*size),
            WindowEvent::Focused(false) => self.release_all(),
            WindowEvent::KeyboardInput { event, .. } => return Ok(self.key(event, consumed)),
            WindowEvent::MouseInput { state, button, .. } => {
                self.mouse_button(*button, *state, consumed)
            }
            WindowEvent::MouseWheel { delta, .. } if !consumed => self.controls.scroll(*delta),
            _ => {}
        }
        Ok(Flow::Continue)
    }

    fn key(&mut self, event: &KeyEvent, consumed: bool) -> Flow {
        let PhysicalKey::Code(code) = event.physical_key else {
            return Flow::Continue;
        };
        let pressed = event.state.is_pressed() && !consumed;
        self.controls.key(code, pressed);
        if !pressed || event.repeat {
            return Flow::Continue;
        }
        match code {
            KeyCode::Escape => return Flow::Exit,
            KeyCode::F1 | KeyCode::KeyH => self.overlay.visible = !self.overlay.visible,
            KeyCode::BracketLeft | KeyCode::BracketRight | KeyCode::Comma | KeyCode::Period => {
                let mut sun = self.renderer.sun();
                match code {
                    KeyCode::BracketLeft => {
                        sun.elevation_deg = (sun.elevation_deg - 2.0).max(-90.0)
                    }
                    KeyCode::BracketRight => {
                        sun.elevation_deg = (sun.elevation_deg + 2.0).min(90.0)
                    }
                    KeyCode::Comma => sun.azimuth_deg = (sun.azimuth_deg + 350.0) % 360.0,
                    _ => sun.azimuth_deg = (sun.azimuth_deg + 10.0) % 360.0,
                }
                self.renderer.set_sun(sun);
            }
            KeyCode::F6 => {
                let debug = self.renderer.settings().shadows.debug.next();
                self.renderer.set_shadow_debug(debug);
                println!("shadow debug view: {debug:?}");
            }
            KeyCode::F7 => {
                let enabled = !self.renderer.settings().rsm.enabled;
                self.renderer.set_bounce(&self.gpu, enabled);
                let state = match (enabled, self.renderer.rsm.is_some()) {
                    (false, _) => "off",
                    (true, true) => "on",
                    (true, false) => "on, but this scene has no sun casting onto meshes",
                };
                println!("bounce light: {state}");
            }
            KeyCode::F8 => {
                let settings = self.renderer.settings();
                let bloom = runtime::bloom::BloomSettings {
                    enabled: !settings.bloom.enabled,
                    ..settings.bloom
                };
                let auto = settings.auto_exposure;
                self.renderer.set_post(&self.gpu, bloom, auto);
                self.features = self.renderer.features();
                println!("bloom: {}", if bloom.enabled { "on" } else { "off" });
            }
            KeyCode::F11 => {
                // TAA, then FXAA, then none.
                let fxaa = self.renderer.settings().antialias;
                let taa = self.renderer.settings().taa;
                let (to_taa, to_fxaa, state) = match (taa.enabled, fxaa.enabled) {
                    (true, _) => (false, true, "FXAA"),
                    (false, true) => (false, false, "off"),
                    (false, false) => (true, false, "TAA"),
                };
                self.renderer.set_taa(
                    &self.gpu,
                    runtime::taa::TaaSettings {
                        enabled: to_taa,
                        ..taa
                    },
                );
                self.renderer.set_antialias(
                    &self.gpu,
                    runtime::antialias::AntialiasSettings {
                        enabled: to_fxaa,
                        ..fxaa
                    },
                );
                self.features = self.renderer.features();
                println!("anti-aliasing: {state}");
            }
            KeyCode::KeyO => {
                let enabled = !self.renderer.settings().ao.enabled;
                self.renderer.set_ao(&self.gpu, enabled);
                self.features = self.renderer.features();
                let state = match (enabled, self.renderer.ao.is_some()) {
                    (false, _) => "off",
                    (true, true) => "on",
                    (true, false) => "on, but none was made (no meshes)",
                };
                println!("ambient occlusion: {state}");
            }
            KeyCode::F10 => {
                let enabled = !self.renderer.settings().shadows.far.enabled;
                self.renderer.set_far_shadows(enabled);
                let state = match (enabled, self.renderer.has_far_shadows()) {
                    (false, _) => "off",
                    (true, true) => "on",
                    (true, false) => {
                        "on, but none was made (no terrain under a casting sun, or off at start)"
                    }
                };
                println!("far terrain shadows: {state}");
            }
            KeyCode::F9 => {
                let settings = self.renderer.settings();
                let auto = runtime::exposure::AutoExposureSettings {
                    enabled: !settings.auto_exposure.enabled,
                    ..settings.auto_exposure
                };
                let bloom = settings.bloom;
                self.renderer.set_post(&self.gpu, bloom, auto);
                self.features = self.renderer.features();
                println!(
                    "auto exposure: {} (EV100 {:.1})",
                    if auto.enabled { "on" } else { "off" },
                    self.renderer.exposure_ev100()
                );
            }
            KeyCode::Digit1
            | KeyCode::Digit2
            | KeyCode::Digit3
            | KeyCode::Digit4
            | KeyCode::Digit5
            | KeyCode::Digit6
            | KeyCode::Digit7
            | KeyCode::Digit8
            | KeyCode::Digit9 => self.switch_camera(code),
            KeyCode::F12 | KeyCode::KeyP => match self.screenshot() {
                Ok(path) => println!("wrote {}", path.display()),
                Err(error) => eprintln!("screenshot failed: {error:#}"),
            },
            _ => {}
        }
        Flow::Continue
    }

    /// Jumps to the pack's camera that the number key `code` names (1 the first), saying which, and
    /// shows its time of day (the scene's when it has none; `--sun` still wins, and the sun keys go
    /// on from there).
    fn switch_camera(&mut self, code: KeyCode) {
        const DIGITS: [KeyCode; 9] = [
            KeyCode::Digit1,
            KeyCode::Digit2,
            KeyCode::Digit3,
            KeyCode::Digit4,
            KeyCode::Digit5,
            KeyCode::Digit6,
            KeyCode::Digit7,
            KeyCode::Digit8,
            KeyCode::Digit9,
        ];
        let index = DIGITS.iter().position(|&d| d == code).unwrap_or(0);
        let cameras = &self.pack.manifest().cameras;
        let Some(named) = cameras.get(index) else {
            println!(
                "camera {}: the pack has {} named camera(s)",
                index + 1,
                cameras.len()
            );
            return;
        };
        match Camera::named(&self.pack, &named.name) {
            Ok(camera) => {
                let when = match named.sun {
                    Some(_) => " at its own time of day",
                    None => "",
                };
                println!("camera {}: {}{when}", index + 1, named.name);
                self.camera = camera;
                let shot = Shot::of(named);
                let exposure_ev100 = shot.exposure_ev100.filter(|_| !self.options.fixed_exposure);
                let shot = Shot {
                    exposure_ev100,
                    ..shot
                };
                self.renderer.set_shot(&self.gpu, shot);
            }
            Err(error) => eprintln!("camera {}: {error}", index + 1),
        }
    }

    /// Looking around lasts while the button that started it is held; it does not start over the overlay.
    fn mouse_button(&mut self, button: MouseButton, state: ElementState, consumed: bool) {
        let look_button = matches!(button, MouseButton::Left | MouseButton::Right);
        match (state, self.controls.look_button) {
            (ElementState::Pressed, None) if look_button && !consumed => {
                self.controls.look_button = Some(button)
            }
            (ElementState::Released, Some(held)) if held == button => {
                self.controls.look_button = None
            }
            _ => return,
        }
        self.window
            .set_cursor_visible(self.controls.look_button.is_none());
    }

    fn release_all(&mut self) {
        self.controls.release_all();
        self.window.set_cursor_visible(true);
    }

    fn resize(&mut self, size: PhysicalSize<u32>) {
        self.minimised = size.width == 0 || size.height == 0;
        if self.minimised {
            return;
        }
        self.config.width = size.width;
        self.config.height = size.height;
        self.surface.configure(&self.gpu.device, &self.config);
        self.renderer.resize(&self.gpu, (size.width, size.height));
    }

    /// One frame: move the camera, render, draw the overlay on top, present.
    fn redraw(&mut self) -> anyhow::Result<Flow> {
        let dt = self.clock.tick();
        self.controls.fly(&mut self.camera, dt);
        self.elapsed_s += f64::from(dt);
        self.renderer.set_time(self.elapsed_s);
        if self.minimised {
            return Ok(Flow::Continue);
        }
        let Some(frame) = self.acquire()? else {
            return Ok(Flow::Continue);
        };
        let view = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let read_timings = self.presented.is_multiple_of(TIMING_INTERVAL);
        self.renderer
            .stream(&self.gpu, &self.pack, &self.camera)
            .context("streaming the pack")?;
        let mut stats = self
            .renderer
            .render(&self.gpu, &self.camera, &view, read_timings);
        if !read_timings {
            stats.gpu_passes = std::mem::take(&mut self.stats.gpu_passes);
        }
        for (site, count) in stats.non_finite_sites() {
            tracing::warn!("{count} non-finite values at {} this frame", site.label());
        }
        self.stats = stats;
        if self.overlay.visible {
            let hud = Hud {
                frame_ms: self.clock.smoothed_ms,
                stats: &self.stats,
                residency: self.renderer.residency(),
                camera: &self.camera,
                speed: self.controls.speed,
                features: &self.features,
                exposure: (
                    self.renderer.exposure_ev100(),
                    self.renderer.settings().auto_exposure.enabled,
                    self.renderer.measured_log2_nits(),
                ),
            };
            self.overlay.draw(
                &self.window,
                &self.gpu,
                &view,
                (self.config.width, self.config.height),
                &hud,
            );
        }
        self.window.pre_present_notify();
        self.gpu.queue.present(frame);
        self.presented += 1;
        self.after_present()
    }

    /// The next surface texture, or `None` to skip this frame (the surface was reconfigured or is hidden).
    fn acquire(&mut self) -> anyhow::Result<Option<wgpu::SurfaceTexture>> {
        match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(frame)
            | wgpu::CurrentSurfaceTexture::Suboptimal(frame) => Ok(Some(frame)),
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                Ok(None)
            }
            wgpu::CurrentSurfaceTexture::Outdated => {
                self.surface.configure(&self.gpu.device, &self.config);
                Ok(None)
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                self.surface = self
                    .gpu
                    .instance
                    .create_surface(self.window.clone())
                    .context("recreating the lost window surface")?;
                self.surface.configure(&self.gpu.device, &self.config);
                Ok(None)
            }
            wgpu::CurrentSurfaceTexture::Validation => Err(anyhow!(
                "acquiring the next surface texture raised a validation error"
            )),
        }
    }

    /// The start-up report after the first frame, the scripted screenshot, and the frame limit.
    fn after_present(&mut self) -> anyhow::Result<Flow> {
        if let Some(launch) = self.launch.take() {
            eprintln!("{}", launch.report(&self.gpu, &self.renderer));
            eprintln!(
                "surface: {}x{} {:?}, {:?}",
                self.config.width, self.config.height, self.config.format, self.config.present_mode
            );
        }
        if self.options.screenshot_after == Some(self.presented) {
            println!("wrote {}", self.screenshot()?.display());
        }
        let done = self
            .options
            .max_frames
            .is_some_and(|frames| self.presented >= frames);
        Ok(if done { Flow::Exit } else { Flow::Continue })
    }

    /// Renders the current view offscreen (no overlay) and writes it to `screenshot-<unix time>.png`.
    fn screenshot(&mut self) -> anyhow::Result<PathBuf> {
        let (width, height) = self.renderer.size();
        let texture = runtime::gpu::texture_2d(
            &self.gpu.device,
            "window.screenshot",
            (width, height),
            self.config.format,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        self.renderer.render(
            &self.gpu,
            &self.camera,
            &texture.create_view(&wgpu::TextureViewDescriptor::default()),
            false,
        );
        let mut rgba8 = capture::read_texture(&self.gpu, &texture, 4);
        if self.config.format == wgpu::TextureFormat::Bgra8UnormSrgb {
            rgba8.chunks_exact_mut(4).for_each(|texel| texel.swap(0, 2));
        }
        let time = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .context("the system clock is before 1970")?;
        let path = PathBuf::from(format!("screenshot-{}.png", time.as_secs()));
        capture::write_png(&path, width, height, &rgba8)
            .with_context(|| format!("writing {}", path.display()))?;
        Ok(path)
    }
}

/// The backends of [`runtime::gpu::new_instance`], connected to the event loop's display (wgpu wants it
/// at instance creation where presenting needs it; Vulkan, Metal and DX12 ignore it).
fn instance_with_display(event_loop: &ActiveEventLoop) -> wgpu::Instance {
    let backends = runtime::gpu::instance_backends();
    let display = Box::new(event_loop.owned_display_handle());
    wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends,
        ..wgpu::InstanceDescriptor::new_with_display_handle(display)
    })
}

/// Frame time, smoothed for display.
struct FrameClock {
    last: Instant,
    /// Exponential moving average of the frame time, milliseconds.
    smoothed_ms: f32,
}

impl FrameClock {
    /// Weight of the newest frame in the average.
    const SMOOTHING: f32 = 0.1;
    /// Longest step the camera takes at once, seconds (a stall does not fling it away).
    const MAX_STEP: f32 = 0.1;

    fn new() -> Self {
        FrameClock {
            last: Instant::now(),
            smoothed_ms: 0.0,
        }
    }

    /// Seconds since the last tick, at most [`FrameClock::MAX_STEP`].
    fn tick(&mut self) -> f32 {
        let now = Instant::now();
        let dt = now.duration_since(self.last).as_secs_f32();
        self.last = now;
        let ms = dt * 1e3;
        self.smoothed_ms = if self.smoothed_ms == 0.0 {
            ms
        } else {
            self.smoothed_ms + (ms - self.smoothed_ms) * Self::SMOOTHING
        };
        dt.min(Self::MAX_STEP)
    }
}

// --------------------------------------------------------------------------------------------------
// The free-fly camera controls.

/// Held keys and buttons, and the flying speed.
struct Controls {
    held: HashSet<KeyCode>,
    /// The mouse button held for looking around.
    look_button: Option<MouseButton>,
    /// Base flying speed, metres per second.
    speed: f32,
}

impl Default for Controls {
    fn default() -> Self {
        Controls {
            held: HashSet::new(),
            look_button: None,
            speed: 4.0,
        }
    }
}

impl Controls {
    /// Degrees per pixel of mouse motion.
    const LOOK_SENSITIVITY: f64 = 0.15;
    /// Speed factor per mouse-wheel notch.
    const SPEED_STEP: f32 = 1.25;
    const SPEED_RANGE: (f32, f32) = (0.05, 5000.0);
    /// Speed factor while Shift is held.
    const BOOST: f32 = 5.0;
    /// Pixels of a touchpad scroll counted as one notch.
    const PIXELS_PER_NOTCH: f64 = 40.0;

    fn key(&mut self, code: KeyCode, pressed: bool) {
        if pressed {
            self.held.insert(code);
        } else {
            self.held.remove(&code);
        }
    }

    fn release_all(&mut self) {
        self.held.clear();
        self.look_button = None;
    }

    /// Turns the camera by a mouse motion while a look button is held; right and up turn right and up.
    fn look(&self, camera: &mut Camera, (dx, dy): (f64, f64)) {
        if self.look_button.is_none() {
            return;
        }
        camera.yaw = (f64::from(camera.yaw) - dx * Self::LOOK_SENSITIVITY).rem_euclid(360.0) as f32;
        camera.pitch =
            (f64::from(camera.pitch) - dy * Self::LOOK_SENSITIVITY).clamp(-90.0, 90.0) as f32;
    }

    fn scroll(&mut self, delta: MouseScrollDelta) {
        let notches = match delta {
            MouseScrollDelta::LineDelta(_, y) => y,
            MouseScrollDelta::PixelDelta(position) => (position.y / Self::PIXELS_PER_NOTCH) as f32,
        };
        let (min, max) = Self::SPEED_RANGE;
        self.speed = (self.speed * Self::SPEED_STEP.powf(notches)).clamp(min, max);
    }

    /// Moves the camera for `dt` seconds of the held keys.
    fn fly(&self, camera: &mut Camera, dt: f32) {
        let held = |codes: &[KeyCode]| codes.iter().any(|code| self.held.contains(code));
        let axis = |plus: &[KeyCode], minus: &[KeyCode]| {
            f32::from(u8::from(held(plus))) - f32::from(u8::from(held(minus)))
        };
        let direction = camera.forward() * axis(&[KeyCode::KeyW], &[KeyCode::KeyS])
            + camera.right() * axis(&[KeyCode::KeyD], &[KeyCode::KeyA])
            + Vec3::Y
                * axis(
                    &[KeyCode::KeyE, KeyCode::Space],
                    &[KeyCode::KeyQ, KeyCode::ControlLeft, KeyCode::ControlRight],
                );
        let boost = if held(&[KeyCode::ShiftLeft, KeyCode::ShiftRight]) {
            Self::BOOST
        } else {
            1.0
        };
        camera.position += (direction.normalize_or_zero() * self.speed * boost * dt).as_dvec3();
    }
}

// --------------------------------------------------------------------------------------------------
// The egui overlay.

/// The key help shown in the overlay (the table in the module documentation).
const KEY_HELP: [&str; 18] = [
    "W A S D: fly",
    "E / Space, Q / Ctrl: up, down",
    "Shift: x5 speed",
    "right or left mouse: look",
    "wheel: speed",
    "[ / ]: sun lower, higher",
    ", / .: sun azimuth",
    "1 to 9: named cameras",
    "F1 / H: overlay",
    "F6: shadow debug views",
    "F7: bounce light off / on",
    "F8: bloom off / on",
    "F9: auto exposure on / off",
    "F10: far terrain shadows off / on",
    "F11: anti-aliasing TAA, FXAA, off",
    "O: ambient occlusion off / on",
    "F12 / P: screenshot",
    "Esc: close",
];

/// System monospace fonts for the overlay, the first that exists wins: egui 0.38 ships fonts only with its
/// `default_fonts` feature, whose crate (`epaint_default_fonts` 0.38) the registry here lacks.
pub const FONT_PATHS: [&str; 7] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf",
    "/usr/share/fonts/TTF/DejaVuSansMono.ttf",
    "/usr/share/fonts/dejavu-sans-mono-fonts/DejaVuSansMono.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationMono-Regular.ttf",
    "/usr/share/fonts/truetype/noto/NotoSansMono-Regular.ttf",
    "/System/Library/Fonts/Menlo.ttc",
    "C:\\Windows\\Fonts\\consola.ttf",
];

/// Gives `ctx` the first of [`FONT_PATHS`] for all its text, or warns that the overlay will show no text.
fn install_font(ctx: &egui::Context) {
    let Some((path, bytes)) = FONT_PATHS
        .iter()
        .find_map(|path| Some((path, std::fs::read(path).ok()?)))
    else {
        eprintln!(
            "warning: the overlay found none of its fonts ({}), so it shows no text",
            FONT_PATHS.join(", ")
        );
        return;
    };
    let families = [egui::FontFamily::Proportional, egui::FontFamily::Monospace].map(|family| {
        egui::InsertFontFamily {
            family,
            priority: egui::FontPriority::Highest,
        }
    });
    ctx.add_font(egui::FontInsert::new(
        path,
        egui::FontData::from_owned(bytes),
        families.to_vec(),
    ));
}

/// egui drawn over the frame, into the same surface texture.
struct Overlay {
    visible: bool,
    state: egui_winit::State,
    renderer: egui_wgpu::Renderer,
}

/// What the overlay shows.
struct Hud<'a> {
    frame_ms: f32,
    stats: &'a FrameStats,
    /// The pack's content on the GPU against its budget.
    residency: Residency,
    camera: &'a Camera,
    speed: f32,
    features: &'a [&'static str],
    /// The exposure (EV100), whether it is measured, and the last measure (log2 nits).
    exposure: (f32, bool, Option<f32>),
}

impl Overlay {
    fn new(window: &Window, gpu: &Gpu, format: wgpu::TextureFormat) -> Self {
        let ctx = egui::Context::default();
        install_font(&ctx);
        let max_texture_side = gpu.device.limits().max_texture_dimension_2d as usize;
        let state = egui_winit::State::new(
            ctx,
            egui::ViewportId::ROOT,
            window,
            Some(window.scale_factor() as f32),
            window.theme(),
            Some(max_texture_side),
        );
        let renderer =
            egui_wgpu::Renderer::new(&gpu.device, format, egui_wgpu::RendererOptions::default());
        Overlay {
            visible: true,
            state,
            renderer,
        }
    }

    /// Passes `event` to egui while the overlay is shown; true when egui wants it for itself.
    fn on_event(&mut self, window: &Window, event: &WindowEvent) -> bool {
        self.visible && self.state.on_window_event(window, event).consumed
    }

    /// Runs the overlay UI and draws it over `target` (which holds the frame) with its own encoder.
    fn draw(
        &mut self,
        window: &Window,
        gpu: &Gpu,
        target: &wgpu::TextureView,
        (width, height): (u32, u32),
        hud: &Hud<'_>,
    ) {
        let input = self.state.take_egui_input(window);
        let ctx = self.state.egui_ctx().clone();
        let mut output = ctx.run_pass(input, |ctx| hud.show(ctx));
        self.state
            .handle_platform_output(window, output.platform_output);
        let jobs = ctx.tessellate(output.shapes, output.pixels_per_point);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [width, height],
            pixels_per_point: output.pixels_per_point,
        };
        // egui 0.38 panics (in debug builds) when a `TexturesDelta` is dropped with deltas left in it.
        for (id, deltas) in output.textures_delta.set.drain() {
            for delta in deltas {
                self.renderer
                    .update_texture(&gpu.device, &gpu.queue, id, &delta);
            }
        }
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("overlay"),
            });
        let commands =
            self.renderer
                .update_buffers(&gpu.device, &gpu.queue, &mut encoder, &jobs, &screen);
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("overlay"),
                color_attachments: &[Some(runtime::gpu::attachment(target, wgpu::LoadOp::Load))],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            })
            .forget_lifetime();
        self.renderer.render(&mut pass, &jobs, &screen);
        drop(pass);
        gpu.queue
            .submit(commands.into_iter().chain([encoder.finish()]));
        for id in output.textures_delta.free.drain() {
            self.renderer.free_texture(&id);
        }
    }
}

impl Hud<'_> {
    /// Points; longer lines wrap.
    const WIDTH: f32 = 230.0;

    fn show(&self, ctx: &egui::Context) {
        egui::Window::new("viewer")
            .default_pos([8.0, 8.0])
            .default_width(Self::WIDTH)
            .resizable(false)
            .show(ctx, |ui| {
                let fps = if self.frame_ms > 0.0 {
                    1e3 / self.frame_ms
                } else {
                    0.0
                };
                ui.label(format!("frame {:.2} ms ({fps:.0} FPS)", self.frame_ms));
                ui.label(format!(
                    "{} draws, {} triangles",
                    self.stats.draws, self.stats.triangles
                ));
                let r = &self.residency;
                let mib = |b: u64| b as f64 / (1024.0 * 1024.0);
                ui.label(format!(
                    "GPU pack data {:.1} / {:.1} MiB, budget {}",
                    mib(r.resident_bytes),
                    mib(r.total_bytes),
                    r.budget
                        .map_or_else(|| "none".to_owned(), |b| format!("{:.1} MiB", mib(b)))
                ));
                ui.label(format!(
                    "textures {} / {} ({} full), meshes {} / {}",
                    r.resident_textures, r.textures, r.full_textures, r.resident_meshes, r.meshes
                ));
                ui.separator();
                if self.stats.gpu_passes.is_empty() {
                    ui.label("GPU: no timestamps");
                }
                for (pass, ms) in &self.stats.gpu_passes {
                    ui.label(format!("GPU {pass}: {ms:.2} ms"));
                }
                if self.stats.non_finite.is_some() {
                    let sites = self.stats.non_finite_sites();
                    ui.label(match sites.is_empty() {
                        true => "non-finite values: none".to_owned(),
                        false => format!("non-finite values: {sites:?}"),
                    });
                }
                ui.separator();
                let p = self.camera.position;
                ui.label(format!("position {:.2}, {:.2}, {:.2} m", p.x, p.y, p.z));
                ui.label(format!(
                    "yaw {:.1}°, pitch {:.1}°",
                    self.camera.yaw, self.camera.pitch
                ));
                ui.label(format!("speed {:.2} m/s", self.speed));
                let (ev, auto, measured) = self.exposure;
                ui.label(match (auto, measured) {
                    (true, Some(log2)) => format!(
                        "exposure EV100 {ev:.1}, auto (frame mean {:.0} nits)",
                        2f32.powf(log2)
                    ),
                    (true, None) => format!("exposure EV100 {ev:.1}, auto"),
                    (false, _) => format!("exposure EV100 {ev:.1}, fixed"),
                });
                ui.separator();
                ui.label(format!("features: {}", self.features.join(", ")));
                egui::CollapsingHeader::new("keys").show(ui, |ui| {
                    for line in KEY_HELP {
                        ui.label(line);
                    }
                });
            });
    }
}
