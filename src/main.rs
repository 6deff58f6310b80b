//! `demo`: bakes the bundled demo scene when its pack is missing, older than its sources or unreadable
//! by this build, then opens it in the viewer window at its main camera (the number keys jump to its
//! named cameras). Without a display it renders the main camera's view to a PNG instead and says
//! where it is, and beside it every named camera's view at its own time of day
//! (`gallery-<name>.png`). `--gallery DIR` writes the README's gallery (`scenes::gallery`).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use clap::Parser;
use runtime::headless::{self, Capture};
use runtime::{Pack, RenderSettings, Shot};
use viewer::window::{self, ViewerError};

#[derive(Parser)]
#[command(
    name = "demo",
    about = "Bake (if needed) and show the bundled demo scene"
)]
struct Args {
    /// Where the demo pack lives.
    #[arg(long, default_value = "target/demo/demo.pack")]
    pack: PathBuf,
    /// Bake even if the pack looks up to date.
    #[arg(long)]
    rebake: bool,
    /// Render the PNG without trying to open a window.
    #[arg(long)]
    headless: bool,
    /// The PNG written when there is no window.
    #[arg(long, default_value = "target/demo/demo.png")]
    out: PathBuf,
    /// Rewrite the demo's generated textures in assets_src/demo/ and exit.
    #[arg(long)]
    generate_assets: bool,
    /// Write the README's gallery into this folder (every camera as JPEG at 1280x720, and what
    /// each shows in coverage.md) and exit.
    #[arg(long)]
    gallery: Option<PathBuf>,
}

/// The window size, and the size of the PNG rendered without one.
const SIZE: (u32, u32) = (1280, 720);

fn main() -> Result<()> {
    // SAFETY: the first thing `main` does, before any thread or GPU instance exists.
    unsafe { runtime::programs::isolate_mesa_shader_cache() };
    let launch = Instant::now();
    viewer::init_logging();
    let args = Args::parse();
    if args.generate_assets {
        let dir = scenes::demo::demo_dir();
        scenes::demo::write_textures(&dir)
            .with_context(|| format!("writing textures into {}", dir.display()))?;
        println!("wrote the demo textures into {}", dir.display());
        return Ok(());
    }
    let (pack, open) = open_or_bake(&args.pack, args.rebake)?;
    if let Some(dir) = &args.gallery {
        let gpu = runtime::Gpu::headless().context("creating the GPU device")?;
        scenes::gallery::write(&gpu, &pack, dir)?;
        return Ok(());
    }
    // The demo opens at the pack's first camera (the scene's main camera), at its own time of day.
    let main = pack
        .manifest()
        .cameras
        .first()
        .context("the demo pack has no camera")?;
    let (camera, shot) = (
        runtime::Camera::named(&pack, &main.name).map_err(anyhow::Error::msg)?,
        Shot::of(main),
    );
    if !args.headless {
        let options = window::Options {
            title: "scenes demo".into(),
            ..window::Options::default()
        };
        let startup = window::Startup {
            pack,
            settings: RenderSettings::default(),
            camera,
            shot,
            size: SIZE,
            launch,
            open,
            options,
        };
        match window::run(startup) {
            Ok(()) => return Ok(()),
            Err(ViewerError::NoDisplay(why)) => eprintln!(
                "no display ({why}): rendering the demo view to {} instead",
                args.out.display()
            ),
            Err(ViewerError::Other(error)) => return Err(error),
        }
    }
    if let Some(dir) = args.out.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let (pack, open) = open_or_bake(&args.pack, false)?;
    // The gallery: every camera the pack names, at its own time of day, beside the demo frame.
    let gallery_dir = args.out.parent().unwrap_or(Path::new(".")).to_owned();
    let views = scenes::gallery::views(&pack)?
        .into_iter()
        .map(|(name, camera, shot)| headless::View {
            camera,
            shot,
            png: gallery_dir.join(format!("gallery-{}.png", scenes::gallery::file_stem(&name))),
        })
        .collect();
    let request = Capture {
        camera,
        shot,
        size: SIZE,
        frames: 1,
        png: args.out.clone(),
        exr: None,
        views,
    };
    headless::run(&pack, RenderSettings::default(), &request, launch, open)?;
    println!(
        "the demo frame is {}",
        std::fs::canonicalize(&args.out)
            .unwrap_or(args.out)
            .display()
    );
    Ok(())
}

/// Maps the demo pack, baking it first when it is missing, stale or from another pack version.
fn open_or_bake(path: &Path, rebake: bool) -> Result<(Pack<runtime::Mmap>, Duration)> {
    if !rebake && !scenes::demo::needs_bake(path) {
        let start = Instant::now();
        match Pack::open(path) {
            Ok(pack) => return Ok((pack, start.elapsed())),
            Err(error) => eprintln!("{}: {error}; baking it again", path.display()),
        }
    }
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let options = bake::BakeOptions {
        progress: bake::ProgressMode::Auto,
        cache: bake::cache::default_dir(),
        ..bake::BakeOptions::default()
    };
    let summary = bake::bake(&scenes::demo::demo_scene(), path, &options)?;
    eprintln!("{summary}");
    let start = Instant::now();
    let pack = Pack::open(path)
        .with_context(|| format!("opening the pack just baked, {}", path.display()))?;
    Ok((pack, start.elapsed()))
}
