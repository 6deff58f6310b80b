//! `report`: every technique measured against its reference, error against run time.
//!
//! ```text
//! cargo run --release --bin report -- [--quick] --out DIR
//! ```
//! writes `DIR/report.json` (`{"rows": [...]}`: `technique`, `setting`, `gpu_ms`, `cpu_ms`, `error`,
//! `metric`, `reference`, and per technique its own details; the rows at the shipped defaults have
//! `setting` = `"default"`), `DIR/REPORT.md` (a table per technique) and a plot of error against GPU
//! time per technique (`DIR/<technique>.png`). `--quick` measures fewer cases, for CI; `--only
//! shadows` (a comma-separated list) measures only those techniques. `--bench` adds the pipeline's
//! speed (`"bench"` in report.json, see `bench.rs`); `--only bench` measures that alone.

mod antialias;
mod ao;
mod bench;
mod cloud_frame;
mod cloud_shadows;
mod clouds;
mod committed;
mod far_shadows;
mod frame;
mod ibl;
mod ocean;
mod output;
mod post;
mod rsm;
mod shadows;
mod sky;
mod stability;
mod taa;
mod terrain;

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Parser;

#[derive(Parser)]
#[command(
    version,
    about = "Measure each technique against its reference: error against run time"
)]
struct Args {
    /// Fewer cases and samples (a few minutes on a CPU rasteriser).
    #[arg(long)]
    quick: bool,
    /// Folder for report.json, REPORT.md and the plots.
    #[arg(long, required_unless_present_any = ["write_sky_reference", "write_cloud_reference"])]
    out: Option<PathBuf>,
    /// Measure only these techniques (`sky`, `ibl`, `shadows`, `far_shadows`, `terrain`, `ocean`, `clouds`, `cloud_shadows`, `rsm`,
    /// `ao`, `bloom`,
    /// `exposure`, `antialias`, `taa`, `stability`, `frame` and `bench`), e.g. while working on one.
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// Also measure the pipeline's speed: bake throughput and speedup, rebakes, time to first frame,
    /// frame times.
    #[arg(long)]
    bench: bool,
    /// Compute the quick report's sky reference with many walks and write it to
    /// `src/report/sky_quick_reference.json` (about half an hour on two cores), then stop.
    #[arg(long)]
    write_sky_reference: bool,
    /// Path-trace the clouds' reference for the frame and write it to
    /// `src/report/cloud_frame_reference.json`, then stop.
    #[arg(long)]
    write_cloud_reference: bool,
}

/// One measurement: a technique at one setting against its reference.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Row {
    pub technique: &'static str,
    pub setting: String,
    /// GPU time of the technique's per-frame work, ms (None without timestamp queries).
    pub gpu_ms: Option<f64>,
    /// Wall time of the same work, submission to completion, ms.
    pub cpu_ms: f64,
    pub error: f64,
    pub metric: &'static str,
    pub reference: String,
    /// The technique's own figures (e.g. the largest error, per-case tables).
    pub details: serde_json::Value,
}

/// The techniques measured, in the report's order.
const TECHNIQUES: [&str; 16] = [
    "sky",
    "ibl",
    "shadows",
    "far_shadows",
    "terrain",
    "ocean",
    "clouds",
    "cloud_shadows",
    "rsm",
    "ao",
    "bloom",
    "exposure",
    "antialias",
    "taa",
    "stability",
    "frame",
];

/// The demo baked once into `scratch` (fast quality) for the sections that render its views.
pub fn demo_pack(scratch: &std::path::Path) -> Result<runtime::Pack<runtime::Mmap>> {
    let path = scratch.join("demo.pack");
    if !path.exists() {
        let options = bake::BakeOptions {
            quality: bake::Quality::Fast,
            ..Default::default()
        };
        bake::bake(
            &scenes::demo::demo_dir().join("scene.json"),
            &path,
            &options,
        )
        .context("baking the demo")?;
    }
    Ok(runtime::Pack::open(&path)?)
}

/// Runs one section, printing how long it took (so a slow report says where its time went).
fn timed(name: &str, measure: impl FnOnce() -> Result<output::Section>) -> Result<output::Section> {
    let start = Instant::now();
    let section = measure()?;
    eprintln!(
        "== section {name} done in {:.0} s",
        start.elapsed().as_secs_f64()
    );
    Ok(section)
}

fn main() -> Result<()> {
    // SAFETY: the first thing `main` does, before any thread or GPU instance exists.
    unsafe { runtime::programs::isolate_mesa_shader_cache() };
    viewer::init_logging();
    // The bench's cold-start probe runs this binary again in a process of its own.
    let raw: Vec<std::ffi::OsString> = std::env::args_os().collect();
    if let [_, flag, pack, png] = &raw[..]
        && flag == bench::FIRST_FRAME_PROBE
    {
        return bench::first_frame_probe(pack.as_ref(), png.as_ref());
    }
    let args = Args::parse();
    if args.write_sky_reference {
        return sky::write_committed_reference();
    }
    if args.write_cloud_reference {
        let scratch = std::env::temp_dir().join(format!("report-clouds-{}", std::process::id()));
        std::fs::create_dir_all(&scratch)
            .with_context(|| format!("creating {}", scratch.display()))?;
        let written = cloud_frame::write_committed_reference(&scratch);
        std::fs::remove_dir_all(&scratch).ok();
        return written;
    }
    let out = args.out.clone().expect("clap requires --out");
    let known = |o: &String| TECHNIQUES.contains(&o.as_str()) || o == "bench";
    if let Some(unknown) = args.only.iter().find(|o| !known(o)) {
        anyhow::bail!(
            "--only {unknown}: no such technique ({})",
            TECHNIQUES.join(", ")
        );
    }
    let wanted = |technique: &str| args.only.is_empty() || args.only.iter().any(|o| o == technique);
    let start = Instant::now();
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let gpu = runtime::Gpu::headless().context("no GPU adapter for the report")?;
    let info = gpu.adapter.get_info();
    let adapter = format!("{} ({:?})", info.name, info.backend);
    eprintln!("report on {adapter}");
    // Later techniques add their sections here.
    let scratch = out.join("scratch");
    std::fs::create_dir_all(&scratch).with_context(|| format!("creating {}", scratch.display()))?;
    let mut sections = Vec::new();
    if wanted("sky") {
        sections.push(timed("sky", || sky::measure(&gpu, args.quick))?);
    }
    if wanted("ibl") {
        sections.push(timed("ibl", || ibl::measure(&gpu, &scratch, args.quick))?);
    }
    if wanted("shadows") {
        sections.push(timed("shadows", || {
            shadows::measure(&gpu, &scratch, args.quick)
        })?);
    }
    if wanted("far_shadows") {
        sections.push(timed("far_shadows", || {
            far_shadows::measure(&gpu, &scratch, args.quick)
        })?);
    }
    if wanted("terrain") {
        sections.push(timed("terrain", || {
            terrain::measure(&gpu, &scratch, args.quick)
        })?);
    }
    if wanted("ocean") {
        sections.push(timed("ocean", || {
            ocean::measure(&gpu, &scratch, args.quick)
        })?);
    }
    if wanted("clouds") {
        sections.push(timed("clouds", || {
            clouds::measure(&gpu, &scratch, args.quick)
        })?);
    }
    if wanted("cloud_shadows") {
        sections.push(timed("cloud_shadows", || {
            cloud_shadows::measure(&gpu, &scratch, args.quick)
        })?);
    }
    if wanted("rsm") {
        sections.push(timed("rsm", || rsm::measure(&gpu, &scratch, args.quick))?);
    }
    if wanted("ao") {
        sections.push(timed("ao", || ao::measure(&gpu, &scratch, args.quick))?);
    }
    if wanted("bloom") {
        sections.push(timed("bloom", || {
            post::measure_bloom(&gpu, &scratch, args.quick)
        })?);
    }
    if wanted("exposure") {
        sections.push(timed("exposure", || {
            post::measure_exposure(&gpu, &scratch, args.quick)
        })?);
    }
    if wanted("antialias") {
        sections.push(timed("antialias", || {
            antialias::measure(&gpu, &scratch, args.quick)
        })?);
    }
    if wanted("taa") {
        sections.push(timed("taa", || taa::measure(&gpu, &scratch, args.quick))?);
    }
    if wanted("stability") {
        sections.push(timed("stability", || {
            stability::measure(&gpu, &scratch, args.quick)
        })?);
    }
    if wanted("frame") {
        sections.push(timed("frame", || frame::measure(&gpu, &scratch, &out))?);
    }
    let bench = match args.bench || args.only.iter().any(|o| o == "bench") {
        true => Some(bench::measure(&scratch, args.quick)?),
        false => None,
    };
    std::fs::remove_dir_all(&scratch).with_context(|| format!("removing {}", scratch.display()))?;
    // On a CPU rasteriser a pass's time is a wall-clock lap (`runtime::timing`), the same kind of
    // figure as `cpu_ms`: keep it in the details (`pass_ms`), out of the table and plots.
    let cpu_adapter = info.device_type == wgpu::DeviceType::Cpu;
    if cpu_adapter {
        for row in sections.iter_mut().flat_map(|s| &mut s.rows) {
            if let Some(ms) = row.gpu_ms.take() {
                row.details["pass_ms"] = serde_json::json!(ms);
            }
        }
    }
    output::write(
        &out,
        &sections,
        bench.as_ref(),
        &adapter,
        args.quick,
        cpu_adapter,
    )?;
    eprintln!(
        "wrote {} in {:.0} s",
        out.join("REPORT.md").display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
