//! `demo`: bakes the bundled demo scene when its pack is missing or older than its sources, then opens
//! the pack with the runtime and reports what a frame will draw.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Parser;

#[derive(Parser)]
#[command(
    name = "demo",
    about = "Bake (if needed) and open the bundled demo scene"
)]
struct Args {
    /// Where the demo pack lives.
    #[arg(long, default_value = "target/demo/demo.pack")]
    pack: PathBuf,
    /// Bake even if the pack looks up to date.
    #[arg(long)]
    rebake: bool,
    /// Rewrite the demo's generated textures in assets_src/demo/ and exit.
    #[arg(long)]
    generate_assets: bool,
}

fn main() -> Result<()> {
    let args = Args::parse();
    if args.generate_assets {
        let dir = scenes::demo::demo_dir();
        scenes::demo::write_textures(&dir)
            .with_context(|| format!("writing textures into {}", dir.display()))?;
        println!("wrote the demo textures into {}", dir.display());
        return Ok(());
    }
    if args.rebake || scenes::demo::needs_bake(&args.pack) {
        if let Some(dir) = args.pack.parent() {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        let options = bake::BakeOptions {
            progress: bake::ProgressMode::Auto,
            ..bake::BakeOptions::default()
        };
        let summary = bake::bake(&scenes::demo::demo_scene(), &args.pack, &options)?;
        eprintln!("{summary}");
    }
    let pack = runtime::Pack::open(&args.pack)?;
    println!(
        "{}: {}",
        args.pack.display(),
        runtime::SceneStats::of(&pack)
    );
    println!(
        "The renderer (viewer window and headless PNG capture) is not built yet; this demo stops at the pack."
    );
    Ok(())
}
