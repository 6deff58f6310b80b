//! The `bake` command line: argument parsing only; the work is in the library.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use bake::{BakeOptions, ProgressMode, Quality};
use clap::{Parser, Subcommand, ValueEnum};

#[derive(Parser)]
#[command(
    name = "bake",
    version,
    about = "Bake a scene (the original project's JSON) or a glTF model into one pack"
)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    bake: BakeArgs,
}

#[derive(clap::Args)]
struct BakeArgs {
    /// Scene file (.json) or model (.gltf, .glb).
    #[arg(required = true)]
    input: Option<PathBuf>,
    /// Output pack; replaced only when the bake succeeds.
    #[arg(short, long, required = true)]
    output: Option<PathBuf>,
    #[command(flatten)]
    root: RootArg,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// BC7 encoder effort.
    #[arg(long, value_enum, default_value_t = QualityArg::Release)]
    quality: QualityArg,
    /// Bake despite missing files: a missing model becomes a 1 m placeholder box, a missing albedo
    /// texture a checker (other missing textures are left out); the summary lists them.
    #[arg(long)]
    allow_missing: bool,
    /// Content-addressed cache folder, shared by every scene (default: $SCENES_BAKE_CACHE, else
    /// $XDG_CACHE_HOME/scenes/bake, else ~/.cache/scenes/bake).
    #[arg(long, value_name = "DIR", conflicts_with = "no_cache")]
    cache: Option<PathBuf>,
    /// Build every product and store nothing.
    #[arg(long)]
    no_cache: bool,
    /// Estimated working memory of the textures encoded at once, MiB (peak RSS adds the meshes,
    /// terrain and the process itself).
    #[arg(long, value_name = "MIB", default_value_t = bake::DEFAULT_MEMORY_BUDGET >> 20)]
    memory_budget: u64,
    /// Print, per product, whether it was reused from the cache or rebuilt, and why.
    #[arg(long)]
    explain: bool,
    /// The ambient light the pack asks for: `none`, `sky` (the scene's sky, or the default one
    /// where it has none), or a uniform radiance in nits, `L` or `R,G,B` (default: the scene's sky,
    /// else the viewer's 5 knits). glTF has no word for it.
    #[arg(long, value_name = "none|sky|NITS|R,G,B")]
    ambient: Option<formats::ambient::AmbientChoice>,
}

#[derive(clap::Args)]
struct RootArg {
    /// Folder that every path in the scene is relative to and must stay inside (default: the input's folder).
    #[arg(long)]
    root: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum)]
enum QualityArg {
    Fast,
    Release,
}

#[derive(Subcommand)]
enum Command {
    /// Print a pack's manifest as stable, sorted text (or JSON).
    Dump {
        pack: PathBuf,
        #[arg(long)]
        json: bool,
        /// Also print the source name of every mesh and texture.
        #[arg(long)]
        sources: bool,
    },
    /// Parse a scene and report every missing or unreadable file it references (exit 1 if any).
    Check {
        scene: PathBuf,
        #[command(flatten)]
        root: RootArg,
    },
}

fn run() -> Result<ExitCode> {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Dump {
            pack,
            json,
            sources,
        }) => {
            let pack = formats::pack::Pack::open(&pack)?;
            pack.verify_contents().context("pack contents")?;
            match json {
                true => println!(
                    "{}",
                    serde_json::to_string_pretty(&bake::dump::to_json(&pack, sources))?
                ),
                false => print!("{}", bake::dump::to_text(&pack, sources)),
            }
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Check { scene, root }) => {
            let root = bake::resolve_root(&scene, root.root.as_deref())?;
            let report = bake::check::check(&scene, &root)?;
            for warning in &report.warnings {
                eprintln!("warning: {warning}");
            }
            println!("{report}");
            Ok(if report.is_ok() {
                ExitCode::SUCCESS
            } else {
                ExitCode::FAILURE
            })
        }
        None => {
            let args = cli.bake;
            let (input, output) = (
                args.input.expect("required"),
                args.output.expect("required"),
            );
            let options = BakeOptions {
                root: args.root.root,
                threads: args.threads,
                quality: match args.quality {
                    QualityArg::Fast => Quality::Fast,
                    QualityArg::Release => Quality::Release,
                },
                progress: ProgressMode::Auto,
                allow_missing: args.allow_missing,
                cache: match (args.no_cache, args.cache) {
                    (true, _) => None,
                    (false, Some(dir)) => Some(dir),
                    (false, None) => default_cache(),
                },
                memory_budget: args.memory_budget.saturating_mul(1 << 20),
                ambient: args.ambient,
            };
            let summary = bake::bake(&input, &output, &options)?;
            if args.explain {
                if summary.up_to_date {
                    println!("up to date {}", output.display());
                }
                for product in &summary.explained {
                    println!("{product}");
                }
            }
            eprintln!("{summary}");
            match summary.up_to_date {
                true => eprintln!("kept {}", output.display()),
                false => eprintln!("wrote {}", output.display()),
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// The default cache folder, when it can be made (a read-only home bakes without a cache, with a
/// warning; a folder given with `--cache` that cannot be made is an error).
fn default_cache() -> Option<PathBuf> {
    let dir = bake::cache::default_dir()?;
    match std::fs::create_dir_all(&dir) {
        Ok(()) => Some(dir),
        Err(e) => {
            eprintln!(
                "warning: no bake cache ({}: {e}); everything is built",
                dir.display()
            );
            None
        }
    }
}

/// Logs to stderr through `tracing`, filtered by `RUST_LOG` (default: warnings and errors); the stages
/// at `RUST_LOG=bake=info`.
fn init_logging() {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn"));
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .init();
}

fn main() -> ExitCode {
    init_logging();
    match run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
