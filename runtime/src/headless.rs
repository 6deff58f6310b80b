//! Rendering without a window: into an sRGB texture, then read back (PNG, EXR, tests).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};

use crate::camera::{Camera, Shot};
use crate::renderer::{FrameStats, Renderer};
use crate::settings::RenderSettings;
use crate::{Gpu, Pack, capture};

/// The output format of headless frames (and of the golden images).
pub const OUTPUT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

pub struct Frame {
    pub width: u32,
    pub height: u32,
    /// Tonemapped, sRGB-encoded RGBA8, row-major.
    pub rgba8: Vec<u8>,
    /// Pre-exposed linear radiance before tonemapping, RGBA.
    pub hdr: Vec<[f32; 4]>,
    pub stats: FrameStats,
}

impl Frame {
    /// The first non-finite HDR value, as (x, y, channel).
    pub fn first_non_finite(&self) -> Option<(u32, u32, usize)> {
        self.hdr.iter().enumerate().find_map(|(i, px)| {
            let c = px.iter().position(|v| !v.is_finite())?;
            Some((i as u32 % self.width, i as u32 / self.width, c))
        })
    }

    /// What the frame shows of non-finite values, if any: the first non-finite HDR value and, in the
    /// checking mode ([`RenderSettings::check_finite`]), every place that met one before clamping it
    /// (a clamp hides a NaN from the frame itself, so outside the checking mode most go unseen).
    pub fn non_finite(&self) -> Option<String> {
        let sites = self.stats.non_finite_sites();
        let texel = self.first_non_finite();
        if sites.is_empty() && texel.is_none() {
            return None;
        }
        let mut parts: Vec<String> = sites
            .iter()
            .map(|(site, count)| format!("{} met {count}", site.label()))
            .collect();
        if let Some((x, y, c)) = texel {
            parts.push(format!("HDR pixel ({x}, {y}) channel {c}"));
        }
        Some(parts.join(", "))
    }
}

/// Renders `frames` frames from `camera` (the last is read back) at the renderer's size. A renderer
/// with a GPU budget draws only what is resident: see [`render_streamed`].
pub fn render(gpu: &Gpu, renderer: &mut Renderer, camera: &Camera, frames: u32) -> Frame {
    render_with(gpu, renderer, camera, frames, |_| Ok(())).expect("nothing streamed")
}

/// [`render`], streaming the pack's content from `pack` before each frame ([`Renderer::stream`]; what
/// a renderer with a GPU budget needs, a no-op without one).
pub fn render_streamed<B: AsRef<[u8]>>(
    gpu: &Gpu,
    renderer: &mut Renderer,
    pack: &Pack<B>,
    camera: &Camera,
    frames: u32,
) -> Result<Frame, formats::pack::PackError> {
    render_with(gpu, renderer, camera, frames, |renderer| {
        renderer.stream(gpu, pack, camera)
    })
}

fn render_with(
    gpu: &Gpu,
    renderer: &mut Renderer,
    camera: &Camera,
    frames: u32,
    mut before: impl FnMut(&mut Renderer) -> Result<(), formats::pack::PackError>,
) -> Result<Frame, formats::pack::PackError> {
    let (width, height) = renderer.size();
    let target = crate::gpu::texture_2d(
        &gpu.device,
        "headless.output",
        (width, height),
        OUTPUT_FORMAT,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    );
    let view = target.create_view(&Default::default());
    let mut stats = FrameStats::default();
    for frame in 0..frames.max(1) {
        before(renderer)?;
        stats = renderer.render(gpu, camera, &view, frame + 1 == frames.max(1));
    }
    Ok(Frame {
        width,
        height,
        rgba8: capture::read_texture(gpu, &target, 4),
        hdr: capture::read_hdr(gpu, renderer.hdr()),
        stats,
    })
}

/// What to capture, and where.
pub struct Capture {
    pub camera: Camera,
    /// The time of day the capture shows: a named camera's own, else [`Shot::SCENE`].
    pub shot: Shot,
    pub size: (u32, u32),
    /// Frames rendered before the read-back (at least 1).
    pub frames: u32,
    /// The tonemapped frame.
    pub png: PathBuf,
    /// The linear HDR frame (pre-exposed radiance), OpenEXR.
    pub exr: Option<PathBuf>,
    /// More views, each rendered as the first (`frames` frames) by the same renderer after it, at its
    /// own time of day, and written as a PNG: a gallery.
    pub views: Vec<View>,
}

/// One view of a gallery ([`Capture::views`]).
pub struct View {
    pub camera: Camera,
    /// A named camera's own time of day, else [`Shot::SCENE`].
    pub shot: Shot,
    /// Where its tonemapped frame goes.
    pub png: PathBuf,
}

/// Wall time of the start-up steps before the renderer exists, for the start-up report.
#[derive(Clone, Copy, Debug)]
pub struct Launch {
    /// When the process started.
    pub at: Instant,
    /// Opening and mapping the pack.
    pub open: Duration,
    /// Creating the GPU device.
    pub device: Duration,
}

impl Launch {
    /// The start-up report printed once the first frame is done: device, features, warnings and the
    /// time from launch to first frame, split into its steps.
    pub fn report(&self, gpu: &Gpu, renderer: &Renderer) -> String {
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        let mut lines = vec![
            format!("device: {}", gpu.describe()),
            format!("features: {}", renderer.features().join(", ")),
        ];
        lines.extend(
            renderer
                .scene
                .warnings
                .iter()
                .map(|w| format!("warning: {w}")),
        );
        lines.push(format!(
            "first frame after {:.0} ms: open/map {:.1} ms, device {:.0} ms, upload {:.1} ms, pipelines {:.0} ms",
            ms(self.at.elapsed()),
            ms(self.open),
            ms(self.device),
            ms(renderer.startup.upload),
            ms(renderer.startup.pipelines),
        ));
        lines.join("\n")
    }
}

/// Renders `pack` headless and writes the capture's files, reporting start-up, counts and GPU pass
/// times on stderr and each file written on stdout. `launch` holds the steps already taken.
pub fn run<B: AsRef<[u8]>>(
    pack: &Pack<B>,
    settings: RenderSettings,
    request: &Capture,
    launch: Instant,
    open: Duration,
) -> Result<Frame> {
    let start = Instant::now();
    let gpu = Gpu::headless().context("creating the GPU device")?;
    let launch = Launch {
        at: launch,
        open,
        device: start.elapsed(),
    };
    let mut renderer = Renderer::new(&gpu, pack, settings, OUTPUT_FORMAT, request.size)
        .context("uploading the pack")?;
    renderer.set_shot(&gpu, request.shot);
    // The first frame alone, so the report times it; then the rest, the last of which is kept.
    let mut frame = render_streamed(&gpu, &mut renderer, pack, &request.camera, 1)
        .context("streaming the pack")?;
    eprintln!("{}", launch.report(&gpu, &renderer));
    if request.frames > 1 {
        frame = render_streamed(
            &gpu,
            &mut renderer,
            pack,
            &request.camera,
            request.frames - 1,
        )
        .context("streaming the pack")?;
    }
    eprintln!("{}", frame.stats);
    eprintln!("{}", renderer.residency());
    eprintln!(
        "exposure: EV100 {:.2}, {}",
        renderer.exposure_ev100(),
        match renderer.measured_log2_nits() {
            Some(log2) => format!("auto (frame mean {:.1} nits)", 2f32.powf(log2)),
            None if renderer.settings().auto_exposure.enabled => "auto (no measure yet)".into(),
            None => "fixed".into(),
        }
    );
    if let Some(what) = frame.non_finite() {
        eprintln!("warning: non-finite values in the frame: {what}");
    }
    capture::write_png(&request.png, frame.width, frame.height, &frame.rgba8)
        .with_context(|| format!("writing {}", request.png.display()))?;
    println!("wrote {}", request.png.display());
    if let Some(path) = &request.exr {
        capture::write_exr(path, frame.width, frame.height, &frame.hdr)
            .with_context(|| format!("writing {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    for View { camera, shot, png } in &request.views {
        renderer.set_shot(&gpu, *shot);
        let view = render_streamed(&gpu, &mut renderer, pack, camera, request.frames.max(1))
            .context("streaming the pack")?;
        if let Some(what) = view.non_finite() {
            eprintln!("warning: non-finite values in {}: {what}", png.display());
        }
        capture::write_png(png, view.width, view.height, &view.rgba8)
            .with_context(|| format!("writing {}", png.display()))?;
        println!("wrote {}", png.display());
    }
    Ok(frame)
}
