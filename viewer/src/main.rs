//! `viewer PACK`: a free-fly window ([`viewer::window`]), or `--headless` rendering to PNG (and EXR,
//! [`runtime::headless`]). Argument parsing only; the work, start-up report included, is in the library.
//! Without a display the window fails with a message naming `--headless` and a non-zero exit; this binary
//! does not fall back by itself.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Result, anyhow, bail};
use clap::Parser;
use runtime::shadows::ShadowDebug;
use runtime::{Camera, Pack, RenderSettings, Shot, headless};
use viewer::window::{self, ViewerError};

#[derive(Parser)]
#[command(
    name = "viewer",
    version,
    about = "View a baked pack, in a window or headless"
)]
struct Args {
    /// The pack to open (see `bake`).
    pack: PathBuf,
    /// Render without a window and write `--out`.
    #[arg(long)]
    headless: bool,
    /// Frame size, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    size: (u32, u32),
    /// "x,y,z,yaw,pitch" (metres and degrees; yaw about +Y, 0 toward -Z, 90 toward -X; pitch up), or the
    /// name of one of the pack's cameras (shown at its own time of day, when it has one).
    #[arg(long, allow_hyphen_values = true)]
    camera: Option<String>,
    /// Tonemapped frame (PNG), headless.
    #[arg(long, default_value = "frame.png")]
    out: PathBuf,
    /// Linear HDR frame before tonemapping (OpenEXR, pre-exposed radiance), headless.
    #[arg(long)]
    hdr_out: Option<PathBuf>,
    /// Frames to render: headless, before the capture (default 1); in a window, close after this many.
    #[arg(long)]
    frames: Option<u32>,
    /// In a window, write `screenshot-<unix time>.png` once this many frames are presented.
    #[arg(long, conflicts_with = "headless")]
    screenshot_after: Option<u32>,
    /// Exposure, EV at ISO 100 (fixed: no auto exposure).
    #[arg(long, allow_hyphen_values = true)]
    ev100: Option<f32>,
    /// `auto`: measured from the frame and adapted (the window's default); `fixed`: the camera's or
    /// the default EV100 14.5 (headless's default, so frames reproduce). `--ev100` fixes it.
    #[arg(long, value_enum, conflicts_with = "ev100")]
    exposure: Option<ExposureMode>,
    /// Leave out bloom (the window's F8).
    #[arg(long)]
    no_bloom: bool,
    /// The anti-aliasing (the window's F11 goes through them): `taa` (temporal: jittered frames
    /// blended into a history; the window's default, and headless it needs `--frames` to converge,
    /// 16 or more), `fxaa` (one frame's edges; headless's default) or `none`.
    #[arg(long, value_enum)]
    aa: Option<AaMode>,
    /// Leave out the anti-aliasing (`--aa none`).
    #[arg(long, conflicts_with = "aa")]
    no_aa: bool,
    /// Leave out the ambient occlusion, GTAO (the window's O).
    #[arg(long)]
    no_ao: bool,
    /// The ambient light, over the pack's: `none`, `sky` (the pack's sky; refused without one), or a
    /// uniform radiance in nits, `L` or `R,G,B`. Default: the pack's sky, else the ambient it was
    /// baked with (`bake --ambient`), else 5 knits.
    #[arg(long, value_name = "none|sky|NITS|R,G,B")]
    ambient: Option<formats::ambient::AmbientChoice>,
    /// "elevation,azimuth" of the sun in degrees (azimuth 0 toward -Z, 90 toward -X), over the scene's
    /// and the cameras' time of day.
    #[arg(long, allow_hyphen_values = true, value_parser = parse_sun)]
    sun: Option<formats::time_of_day::SunAngles>,
    /// A shadow debug view (the window's F6): `cascades` (each cascade tinted), `sun-maps` or
    /// `local-maps` (the maps inset along the bottom), `sun-visibility` (the sun's visibility through the
    /// scene, unexposed: white where lit; with `--no-bloom` as it is) or `cloud-transmittance`.
    #[arg(long, value_parser = parse_shadow_debug)]
    shadow_debug: Option<ShadowDebug>,
    /// Leave out the sun's bounce light (the reflective shadow map), to compare with it.
    #[arg(long)]
    no_rsm: bool,
    /// Count the NaNs and infinities every place that clamps to the HDR ceiling meets (read each
    /// frame, which waits for the GPU) and warn about them; headless, the last frame's are printed.
    #[arg(long)]
    check_finite: bool,
    /// GPU memory for the pack's textures and meshes, MiB: they are then uploaded as the view needs
    /// them (see `runtime::residency`). Without it, everything drawn is uploaded at start.
    #[arg(long, value_parser = parse_budget)]
    gpu_budget: Option<u64>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum AaMode {
    Taa,
    Fxaa,
    None,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum ExposureMode {
    Auto,
    Fixed,
}

/// Bytes of a budget given in MiB (fractions allowed, 0 included).
fn parse_budget(text: &str) -> Result<u64, String> {
    let mib: f64 = text
        .trim()
        .parse()
        .map_err(|e| format!("GPU budget \"{text}\": {e}"))?;
    if !mib.is_finite() || mib < 0.0 {
        return Err(format!(
            "GPU budget \"{text}\": expected a finite number of MiB, 0 or more"
        ));
    }
    // Saturates at u64::MAX bytes for absurd sizes.
    Ok((mib * 1024.0 * 1024.0) as u64)
}

fn parse_shadow_debug(text: &str) -> Result<ShadowDebug, String> {
    match text {
        "cascades" => Ok(ShadowDebug::Cascades),
        "sun-maps" => Ok(ShadowDebug::SunMaps),
        "local-maps" => Ok(ShadowDebug::LocalMaps),
        "sun-visibility" => Ok(ShadowDebug::SunVisibility),
        "cloud-transmittance" => Ok(ShadowDebug::CloudTransmittance),
        "off" => Ok(ShadowDebug::Off),
        _ => Err(format!(
            "shadow debug view \"{text}\": expected cascades, sun-maps, local-maps, sun-visibility, cloud-transmittance or off"
        )),
    }
}

fn parse_sun(text: &str) -> Result<formats::time_of_day::SunAngles, String> {
    let values: Vec<f32> = text
        .split(',')
        .map(|v| v.trim().parse::<f32>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("sun \"{text}\": {e}"))?;
    let [elevation_deg, azimuth_deg] = values[..] else {
        return Err(format!(
            "sun \"{text}\": expected elevation,azimuth (2 numbers)"
        ));
    };
    let setting = formats::time_of_day::SunSetting::Angles {
        elevation_deg,
        azimuth_deg,
    };
    match setting.problem() {
        Some(problem) => Err(format!("sun \"{text}\": {problem}")),
        None => Ok(setting.angles()),
    }
}

fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text
        .split_once('x')
        .ok_or_else(|| format!("size \"{text}\": expected WIDTHxHEIGHT"))?;
    let parse = |v: &str| {
        v.parse::<u32>()
            .ok()
            .filter(|&v| (1..=16384).contains(&v))
            .ok_or_else(|| format!("size \"{text}\": \"{v}\" is not in 1..=16384"))
    };
    Ok((parse(w)?, parse(h)?))
}

fn main() -> Result<()> {
    // SAFETY: the first thing `main` does, before any thread or GPU instance exists.
    unsafe { runtime::programs::isolate_mesa_shader_cache() };
    let launch = Instant::now();
    viewer::init_logging();
    let args = Args::parse();
    let mut settings = RenderSettings::default();
    if let Some(ev) = args.ev100 {
        settings.exposure_ev100 = ev;
    }
    settings.sun = args.sun;
    if let Some(debug) = args.shadow_debug {
        settings.shadows.debug = debug;
    }
    settings.rsm.enabled = !args.no_rsm;
    settings.bloom.enabled = !args.no_bloom;
    let aa = match (args.no_aa, args.aa, args.headless) {
        (true, _, _) => AaMode::None,
        (false, Some(mode), _) => mode,
        (false, None, true) => AaMode::Fxaa,
        (false, None, false) => AaMode::Taa,
    };
    settings.antialias.enabled = aa == AaMode::Fxaa;
    settings.taa.enabled = aa == AaMode::Taa;
    settings.ao.enabled = !args.no_ao;
    let default_mode = match args.headless || args.ev100.is_some() {
        true => ExposureMode::Fixed,
        false => ExposureMode::Auto,
    };
    settings.auto_exposure.enabled = args.exposure.unwrap_or(default_mode) == ExposureMode::Auto;
    settings.check_finite = args.check_finite;
    settings.gpu_budget = args.gpu_budget;

    let start = Instant::now();
    let pack = Pack::open(&args.pack)?;
    let open = start.elapsed();
    if let Some(ambient) = args.ambient {
        if ambient == formats::ambient::AmbientChoice::Sky && pack.manifest().sky.is_none() {
            bail!(
                "--ambient sky: {} has no sky (bake it with --ambient sky)",
                args.pack.display()
            );
        }
        settings.ambient = ambient.into();
    }
    // Without --camera: the pack's first named camera, if it has one.
    let first_named = pack.manifest().cameras.first().map(|c| c.name.clone());
    let (camera, shot) = match args.camera.as_deref().or(first_named.as_deref()) {
        None => (Camera::default(), Shot::SCENE),
        Some(text) => (
            Camera::from_arg(&pack, text).map_err(anyhow::Error::msg)?,
            Shot::from_arg(&pack, text),
        ),
    };
    // An explicit --ev beats the camera's exposure, as --sun beats its time of day.
    let shot = Shot {
        exposure_ev100: shot.exposure_ev100.filter(|_| args.ev100.is_none()),
        ..shot
    };
    if !args.headless {
        let name = args.pack.file_name().map_or_else(
            || args.pack.display().to_string(),
            |name| name.to_string_lossy().into_owned(),
        );
        let options = window::Options {
            title: format!("{name} - viewer"),
            max_frames: args.frames,
            screenshot_after: args.screenshot_after,
            fixed_exposure: args.ev100.is_some(),
        };
        let startup = window::Startup {
            pack,
            settings,
            camera,
            shot,
            size: args.size,
            launch,
            open,
            options,
        };
        return window::run(startup).map_err(|error| match error {
            ViewerError::NoDisplay(_) => anyhow!("{error}"),
            ViewerError::Other(error) => error,
        });
    }
    let frames = args.frames.unwrap_or(1);
    if settings.taa.enabled && frames < runtime::taa::TaaSettings::default().phases {
        eprintln!(
            "warning: --aa taa over {frames} frame(s): TAA converges over its jitter's {} positions and more (--frames 16)",
            runtime::taa::TaaSettings::default().phases
        );
    }
    let capture = headless::Capture {
        camera,
        shot,
        size: args.size,
        frames,
        png: args.out,
        exr: args.hdr_out,
        views: Vec::new(),
    };
    headless::run(&pack, settings, &capture, launch, open)?;
    Ok(())
}
