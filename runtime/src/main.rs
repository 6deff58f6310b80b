//! `viewer PACK`: a free-fly window, or `--headless` rendering to PNG (and EXR). Argument parsing and
//! start-up reporting only; the work is in the library.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::Parser;
use runtime::{Camera, Gpu, Pack, RenderSettings, Renderer, capture, headless, window};

#[derive(Parser)]
#[command(name = "viewer", version, about = "View a baked pack, in a window or headless")]
struct Args {
    /// The pack to open (see `bake`).
    pack: PathBuf,
    /// Render without a window and write `--out`.
    #[arg(long)]
    headless: bool,
    /// Frame size, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    size: (u32, u32),
    /// "x,y,z,yaw,pitch": metres and degrees; yaw about +Y, 0 toward -Z, 90 toward -X; pitch up.
    #[arg(long, allow_hyphen_values = true)]
    camera: Option<String>,
    /// Tonemapped frame (PNG), headless.
    #[arg(long, default_value = "frame.png")]
    out: PathBuf,
    /// Linear HDR frame before tonemapping (OpenEXR, pre-exposed radiance), headless.
    #[arg(long)]
    hdr_out: Option<PathBuf>,
    /// Frames to render before the capture, headless.
    #[arg(long, default_value_t = 1)]
    frames: u32,
    /// Exposure, EV at ISO 100.
    #[arg(long, allow_hyphen_values = true)]
    ev100: Option<f32>,
}

fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text.split_once('x').ok_or_else(|| format!("size \"{text}\": expected WIDTHxHEIGHT"))?;
    let parse = |v: &str| v.parse::<u32>().ok().filter(|&v| (1..=16384).contains(&v)).ok_or_else(|| format!("size \"{text}\": \"{v}\" is not in 1..=16384"));
    Ok((parse(w)?, parse(h)?))
}

fn main() -> Result<()> {
    let launch = Instant::now();
    let args = Args::parse();
    let camera = match &args.camera {
        None => Camera::default(),
        Some(text) if text.contains(',') => Camera::parse(text).map_err(anyhow::Error::msg)?,
        Some(name) => bail!("camera \"{name}\": packs carry no named cameras yet; give x,y,z,yaw,pitch"),
    };
    let mut settings = RenderSettings::default();
    if let Some(ev) = args.ev100 {
        settings.exposure_ev100 = ev;
    }

    let start = Instant::now();
    let pack = Pack::open(&args.pack)?;
    let open = start.elapsed();
    if !args.headless {
        return window::run(pack, settings, camera, args.size, launch, open);
    }
    let start = Instant::now();
    let gpu = Gpu::headless().context("creating the GPU device")?;
    let device = start.elapsed();
    let mut renderer = Renderer::new(&gpu, &pack, settings, headless::OUTPUT_FORMAT, args.size)?;
    let frame = headless::render(&gpu, &mut renderer, &camera, args.frames);
    eprintln!("device: {}", gpu.describe());
    eprintln!("features: {}", renderer.features().join(", "));
    for warning in &renderer.scene.warnings {
        eprintln!("warning: {warning}");
    }
    eprintln!(
        "first frame after {:.0} ms: open/map {:.1} ms, device {:.0} ms, upload {:.1} ms, pipelines {:.0} ms",
        launch.elapsed().as_secs_f64() * 1e3,
        open.as_secs_f64() * 1e3,
        device.as_secs_f64() * 1e3,
        renderer.startup.upload.as_secs_f64() * 1e3,
        renderer.startup.pipelines.as_secs_f64() * 1e3,
    );
    let passes: Vec<String> = frame.stats.gpu_passes.iter().map(|(label, ms)| format!("{label} {ms:.2} ms")).collect();
    eprintln!("{} draws, {} triangles; GPU: {}", frame.stats.draws, frame.stats.triangles, if passes.is_empty() { "no timestamps".into() } else { passes.join(", ") });
    if let Some((x, y, c)) = frame.first_non_finite() {
        eprintln!("warning: the HDR frame has a non-finite value at pixel ({x}, {y}), channel {c}");
    }
    capture::write_png(&args.out, frame.width, frame.height, frame.rgba8).with_context(|| format!("writing {}", args.out.display()))?;
    println!("wrote {}", args.out.display());
    if let Some(path) = &args.hdr_out {
        capture::write_exr(path, frame.width, frame.height, &frame.hdr).with_context(|| format!("writing {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
