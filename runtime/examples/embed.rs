//! The runtime inside an application that owns its window, its device and its submissions: the app
//! makes the instance, adapter, device and queue (asking for the features the runtime needs), hands
//! them over with [`Gpu::from_parts`], and each frame records the renderer into its own encoder and
//! surface texture with [`Renderer::record`], submits, and presents. Nothing here comes from the
//! `viewer` crate: winit is this example's own dependency.
//!
//! `cargo run --release -p runtime --example embed -- PACK` opens a window (Esc closes it);
//! `-- PACK --headless OUT.png` renders one frame offscreen the same way, without a window.

use std::path::Path;
use std::sync::Arc;

use anyhow::{Context, Result, anyhow};
use runtime::{Camera, Gpu, Mmap, Pack, RenderSettings, Renderer};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, KeyEvent, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Window, WindowId};

/// The application's own adapter, device and queue on `instance`, with the runtime's features and
/// limits.
pub fn own_device(
    instance: &wgpu::Instance,
    surface: Option<&wgpu::Surface<'_>>,
) -> Result<(wgpu::Adapter, wgpu::Device, wgpu::Queue)> {
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        compatible_surface: surface,
        ..Default::default()
    }))
    .context("no adapter")?;
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("app.device"),
        required_features: Gpu::features_for(&adapter),
        required_limits: Gpu::limits_for(&adapter),
        ..Default::default()
    }))?;
    Ok((adapter, device, queue))
}

/// One frame of `pack` from `camera` at `size`, rendered on a device of the app's own, into a
/// texture of its own, by an encoder it submits itself; the frame as sRGB RGBA8.
pub fn render_offscreen<B: AsRef<[u8]>>(
    pack: &Pack<B>,
    camera: &Camera,
    size: (u32, u32),
) -> Result<Vec<u8>> {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::VULKAN | wgpu::Backends::METAL | wgpu::Backends::DX12,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let (adapter, device, queue) = own_device(&instance, None)?;
    let gpu = Gpu::from_parts(instance, adapter, device, queue)?;
    let format = wgpu::TextureFormat::Rgba8UnormSrgb;
    let target = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("app.target"),
        size: wgpu::Extent3d {
            width: size.0,
            height: size.1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let mut renderer = Renderer::new(&gpu, pack, RenderSettings::default(), format, size)?;
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    let recorded = renderer.record(
        &gpu,
        camera,
        &mut encoder,
        &target.create_view(&Default::default()),
    );
    // The app's own work would be recorded here, into the same encoder.
    gpu.queue.submit([encoder.finish()]);
    let stats = renderer.submitted(&gpu, recorded, false);
    eprintln!("{stats}");
    Ok(runtime::capture::read_texture(&gpu, &target, 4))
}

/// The window, its surface and the renderer, once the event loop runs.
struct Running {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    gpu: Gpu,
    renderer: Renderer,
}

struct App {
    pack: Pack<Mmap>,
    camera: Camera,
    running: Option<Running>,
    error: Option<anyhow::Error>,
}

impl App {
    fn start(&self, event_loop: &ActiveEventLoop) -> Result<Running> {
        let window = Arc::new(event_loop.create_window(
            Window::default_attributes().with_title("runtime embedded in a winit app"),
        )?);
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle(
            Box::new(event_loop.owned_display_handle()),
        ));
        let surface = instance.create_surface(window.clone())?;
        let (adapter, device, queue) = own_device(&instance, Some(&surface))?;
        let size = window.inner_size();
        let config = runtime::gpu::surface_config(&surface, &adapter, (size.width, size.height))
            .ok_or_else(|| anyhow!("the surface offers no 8-bit sRGB format"))?;
        surface.configure(&device, &config);
        let gpu = Gpu::from_parts(instance, adapter, device, queue)?;
        let renderer = Renderer::new(
            &gpu,
            &self.pack,
            RenderSettings::default(),
            config.format,
            (config.width, config.height),
        )?;
        Ok(Running {
            window,
            surface,
            config,
            gpu,
            renderer,
        })
    }
}

impl Running {
    fn redraw(&mut self, camera: &Camera) {
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(frame)
            | wgpu::CurrentSurfaceTexture::Suboptimal(frame) => frame,
            _ => {
                self.surface.configure(&self.gpu.device, &self.config);
                return;
            }
        };
        let view = frame.texture.create_view(&Default::default());
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        let recorded = self.renderer.record(&self.gpu, camera, &mut encoder, &view);
        self.gpu.queue.submit([encoder.finish()]);
        let _ = self.renderer.submitted(&self.gpu, recorded, false);
        self.window.pre_present_notify();
        self.gpu.queue.present(frame);
        self.window.request_redraw();
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_none() {
            match self.start(event_loop) {
                Ok(running) => self.running = Some(running),
                Err(error) => {
                    self.error = Some(error);
                    event_loop.exit();
                }
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let Some(running) = &mut self.running else {
            return;
        };
        match event {
            WindowEvent::CloseRequested
            | WindowEvent::KeyboardInput {
                event:
                    KeyEvent {
                        physical_key: PhysicalKey::Code(KeyCode::Escape),
                        state: ElementState::Pressed,
                        ..
                    },
                ..
            } => event_loop.exit(),
            WindowEvent::Resized(size) if size.width > 0 && size.height > 0 => {
                running.config.width = size.width;
                running.config.height = size.height;
                running
                    .surface
                    .configure(&running.gpu.device, &running.config);
                running
                    .renderer
                    .resize(&running.gpu, (size.width, size.height));
            }
            WindowEvent::RedrawRequested => running.redraw(&self.camera),
            _ => {}
        }
    }
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (pack_path, headless) = match &args[..] {
        [pack] => (pack, None),
        [pack, flag, out] if flag == "--headless" => (pack, Some(out)),
        _ => return Err(anyhow!("usage: embed PACK [--headless OUT.png]")),
    };
    let pack = Pack::open(Path::new(pack_path))?;
    let camera = match pack.manifest().cameras.first() {
        Some(named) => Camera::from_arg(&pack, &named.name).map_err(anyhow::Error::msg)?,
        None => Camera::default(),
    };
    if let Some(out) = headless {
        let size = (640, 360);
        let rgba8 = render_offscreen(&pack, &camera, size)?;
        runtime::capture::write_png(Path::new(out), size.0, size.1, &rgba8)?;
        println!("wrote {out}");
        return Ok(());
    }
    let mut app = App {
        pack,
        camera,
        running: None,
        error: None,
    };
    EventLoop::new()?.run_app(&mut app)?;
    app.error.map_or(Ok(()), Err)
}
