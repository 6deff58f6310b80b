//! `report --bench`: the pipeline's speed in figures. Bake throughput per stage (texture Mpix/s per
//! encoder preset, mesh MB/s), the bake's parallel speedup (1 thread against 2 and all cores), a no-op
//! rebake and a one-texture rebake against the full bake, time to first frame against its physical
//! floor (reading the pack from the page cache, plus creating the device), and per-pass GPU frame times
//! of the demo along a fixed camera path. The "software frame" figures (issue 24): the demo's steady
//! frame from its camera at 256x144 and 1280x720, its per-pass times (wall-clock laps on a CPU
//! adapter, `runtime::timing`), and a cold start in a process of its own with an empty Mesa shader
//! cache, from process start until the first frame's PNG is written.
//!
//! Every bake here is in-process through `bake::bake`, timed by wall clock; the figures land in
//! `report.json`'s `"bench"` object (named figures, among them `noop_rebake_ratio` and
//! `ttff_over_floor`) and a section of REPORT.md.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use bake::{BakeOptions, BakeSummary, Quality};
use runtime::timing::Pass;
use runtime::{Camera, Pack, RenderSettings, Renderer};
use serde_json::json;

fn secs(d: Duration) -> f64 {
    d.as_secs_f64()
}

fn stage(summary: &BakeSummary, name: &str) -> f64 {
    summary
        .stages
        .iter()
        .filter(|(stage, _)| *stage == name)
        .map(|(_, d)| secs(*d))
        .sum()
}

fn timed_bake(input: &Path, output: &Path, options: &BakeOptions) -> Result<(BakeSummary, f64)> {
    let start = Instant::now();
    let summary = bake::bake(input, output, options)
        .with_context(|| format!("baking {}", input.display()))?;
    Ok((summary, secs(start.elapsed())))
}

/// Source texels of a pack's textures (level 0), in millions.
fn megapixels(pack: &Path) -> Result<f64> {
    let pack = Pack::open(pack).with_context(|| format!("opening {}", pack.display()))?;
    Ok(pack
        .manifest()
        .textures
        .iter()
        .map(|t| f64::from(t.width) * f64::from(t.height))
        .sum::<f64>()
        / 1e6)
}

/// A copy of the demo's sources (the rebake figures touch one of its textures).
fn demo_copy(scratch: &Path) -> Result<PathBuf> {
    fn copy(from: &Path, to: &Path) -> std::io::Result<()> {
        std::fs::create_dir_all(to)?;
        for entry in std::fs::read_dir(from)? {
            let entry = entry?;
            let target = to.join(entry.file_name());
            match entry.file_type()?.is_dir() {
                true => copy(&entry.path(), &target)?,
                false => std::fs::copy(entry.path(), &target).map(|_| ())?,
            }
        }
        Ok(())
    }
    let dir = scratch.join("bench-demo");
    let _ = std::fs::remove_dir_all(&dir);
    copy(&scenes::demo::demo_dir(), &dir).context("copying the demo")?;
    Ok(dir.join("scene.json"))
}

/// Changes one pixel of a PNG (a valid image of the same size).
fn touch_png(path: &Path) -> Result<()> {
    let mut image = image::open(path)
        .with_context(|| format!("reading {}", path.display()))?
        .to_rgba8();
    let pixel = image.get_pixel_mut(1, 1);
    pixel.0[1] = pixel.0[1].wrapping_add(61);
    image
        .save(path)
        .with_context(|| format!("writing {}", path.display()))
}

pub struct Bench {
    pub json: serde_json::Value,
    pub markdown: String,
}

/// Everything but the frame times: bakes on the CPU.
fn bake_figures(scratch: &Path, quick: bool) -> Result<serde_json::Value> {
    let scene = demo_copy(scratch)?;
    let pack = scratch.join("bench-demo.pack");
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let options = |quality, threads: Option<usize>, cache: Option<PathBuf>| BakeOptions {
        quality,
        threads,
        cache,
        ..BakeOptions::default()
    };

    // Throughput per stage, per encoder preset (no cache: everything is made).
    let (release, full_s) = timed_bake(&scene, &pack, &options(Quality::Release, None, None))?;
    let texels = megapixels(&pack)?;
    let (fast, _) = timed_bake(&scene, &pack, &options(Quality::Fast, None, None))?;
    let mut presets = serde_json::Map::new();
    for (name, summary) in [("fast", &fast), ("release", &release)] {
        let encode = stage(summary, "encode");
        presets.insert(
            name.into(),
            json!({
                "encode_s": encode,
                "encode_mpix_per_s": texels / encode,
                "stages_s": summary.stages.iter().map(|(s, d)| json!([s, secs(*d)])).collect::<Vec<_>>(),
            }),
        );
    }
    let meshes = mesh_throughput(scratch)?;

    // Parallel speedup: the same bake on 1, 2 and all cores.
    let mut threads = serde_json::Map::new();
    let mut counts = vec![1, 2];
    if cores > 2 && !quick {
        counts.push(cores);
    }
    for &n in &counts {
        let (_, seconds) = timed_bake(&scene, &pack, &options(Quality::Release, Some(n), None))?;
        eprintln!("bench: bake on {n} threads {seconds:.2} s");
        threads.insert(n.to_string(), json!(seconds));
    }
    let one = threads["1"].as_f64().expect("a number");
    let speedup = |n: usize| {
        threads
            .get(&n.to_string())
            .and_then(|t| t.as_f64())
            .map(|t| one / t)
    };

    // Rebakes through a cold cache: full, then nothing changed, then one texture touched.
    let cache = scratch.join("bench-cache");
    let _ = std::fs::remove_dir_all(&cache);
    let cached = options(Quality::Release, None, Some(cache));
    let (_, cold) = timed_bake(&scene, &pack, &cached)?;
    let (noop, noop_s) = timed_bake(&scene, &pack, &cached)?;
    anyhow::ensure!(noop.up_to_date, "the no-op rebake rebuilt something");
    let touched = scene.with_file_name("textures").join("ground_albedo.png");
    touch_png(&touched)?;
    let (one_texture, one_texture_s) = timed_bake(&scene, &pack, &cached)?;
    let (reused, built) = one_texture.reuse_counts();
    eprintln!(
        "bench: full {cold:.2} s, no-op {noop_s:.3} s, one texture {one_texture_s:.2} s ({reused} reused, {built} built)"
    );
    Ok(json!({
        "cores": cores,
        "demo_texture_mpix": texels,
        "full_bake_s": full_s,
        "presets": presets,
        "meshes": meshes,
        "threads_s": threads,
        "speedup_2_threads": speedup(2),
        "speedup_all_cores": speedup(cores),
        "cached_full_bake_s": cold,
        "noop_rebake_s": noop_s,
        "noop_rebake_ratio": noop_s / cold,
        "one_texture_rebake_s": one_texture_s,
        "one_texture_rebake_ratio": one_texture_s / cold,
        "one_texture_rebake_built": built,
    }))
}

/// Mesh import MB/s on the largest model of the test data (FlightHelmet), when it is there.
fn mesh_throughput(scratch: &Path) -> Result<serde_json::Value> {
    let model = scenes::demo::demo_dir()
        .join("../../../shared/testdata/gltf/bevy/assets/models/FlightHelmet/FlightHelmet.gltf");
    if !model.is_file() {
        return Ok(json!(null));
    }
    let out = scratch.join("bench-helmet.pack");
    let options = BakeOptions {
        quality: Quality::Fast,
        ..BakeOptions::default()
    };
    let (summary, _) = timed_bake(&model, &out, &options)?;
    let import = stage(&summary, "import");
    let bytes =
        std::fs::metadata(&model)?.len() + std::fs::metadata(model.with_extension("bin"))?.len();
    Ok(json!({
        "model": "FlightHelmet.gltf",
        "source_mb": bytes as f64 / 1e6,
        "import_s": import,
        "import_mb_per_s": bytes as f64 / 1e6 / import,
    }))
}

/// Time to first frame of the demo pack against the floor, then frame times along a path.
fn runtime_figures(pack: &Path, quick: bool) -> Result<serde_json::Value> {
    let size = if quick { (256, 144) } else { (1280, 720) };
    // The floor: the pack read whole from the page cache (read once before, to be there), and a device.
    std::fs::read(pack).context("reading the pack")?;
    let read_start = Instant::now();
    let bytes = std::fs::read(pack).context("reading the pack")?;
    let read = secs(read_start.elapsed());
    drop(bytes);

    let mut runs = Vec::new();
    let mut last = None;
    // Twice: the first run also fills the driver's shader caches; the second is what a user sees.
    for _ in 0..2 {
        let start = Instant::now();
        let gpu = runtime::Gpu::headless().context("no GPU adapter")?;
        let device = secs(start.elapsed());
        let opened = Instant::now();
        let mapped = Pack::open(pack).context("opening the pack")?;
        let open = secs(opened.elapsed());
        let made = Instant::now();
        let mut renderer = Renderer::new(
            &gpu,
            &mapped,
            RenderSettings::default(),
            runtime::headless::OUTPUT_FORMAT,
            size,
        )
        .context("creating the renderer")?;
        let renderer_s = secs(made.elapsed());
        let framed = Instant::now();
        runtime::headless::render(&gpu, &mut renderer, &scenes::demo::camera(), 1);
        let frame = secs(framed.elapsed());
        let ttff = secs(start.elapsed());
        runs.push(json!({
            "ttff_s": ttff, "device_s": device, "open_s": open, "renderer_s": renderer_s,
            "upload_s": secs(renderer.startup.upload), "pipelines_s": secs(renderer.startup.pipelines),
            "first_frame_s": frame,
        }));
        eprintln!(
            "bench: first frame after {ttff:.2} s (device {device:.2}, open {open:.3}, renderer {renderer_s:.2}, frame {frame:.2})"
        );
        last = Some((gpu, renderer));
    }
    let warm = &runs[1];
    let floor = read + warm["device_s"].as_f64().expect("a number");
    let ttff = warm["ttff_s"].as_f64().expect("a number");

    // Frame times along a fixed path (a slow turn around the demo's opening view), on the last run's
    // renderer.
    let (gpu, mut renderer) = last.expect("two runs");
    let frames = if quick { 4 } else { 32 };
    let mut passes: Vec<(Pass, f64)> = Vec::new();
    let mut wall = 0.0;
    let base = scenes::demo::camera();
    for i in 0..frames {
        let camera = Camera {
            yaw: base.yaw + 90.0 * i as f32 / frames as f32,
            ..base
        };
        renderer.set_time(f64::from(i) * FRAME_S);
        let start = Instant::now();
        let frame = runtime::headless::render(&gpu, &mut renderer, &camera, 1);
        // The first frame of the path warms the pipelines' variants; it is not averaged.
        if i == 0 {
            continue;
        }
        wall += secs(start.elapsed());
        for (pass, ms) in frame.stats.gpu_passes {
            match passes.iter_mut().find(|(p, _)| *p == pass) {
                Some(entry) => entry.1 += f64::from(ms),
                None => passes.push((pass, f64::from(ms))),
            }
        }
    }
    let averaged = (frames - 1) as f64;
    Ok(json!({
        "size": [size.0, size.1],
        "pack_read_s": read,
        "device_s": warm["device_s"],
        "floor_s": floor,
        "ttff_s": ttff,
        "ttff_over_floor": ttff / floor,
        "runs": runs,
        "frames": averaged,
        "frame_wall_ms": 1e3 * wall / averaged,
        "gpu_pass_ms": passes.iter().map(|(p, ms)| json!([p.label(), ms / averaged])).collect::<Vec<_>>(),
        "adapter": gpu.describe(),
    }))
}

/// Seconds between the bench's frames (60 Hz): each frame's time moves, as in the viewer, so the
/// simulation and the cloud shadow, which a still capture keeps, are made every frame.
const FRAME_S: f64 = 1.0 / 60.0;

/// Frames timed for the steady frame, after two untimed ones (pipelines' variants, history).
const STEADY_FRAMES: u32 = 4;

/// The demo's steady frame from its camera at `size`: the mean wall time of [`STEADY_FRAMES`] frames
/// (each waited for, no per-pass timing), then one frame's per-pass times.
fn steady_frame<B: AsRef<[u8]>>(
    gpu: &runtime::Gpu,
    pack: &Pack<B>,
    size: (u32, u32),
) -> Result<serde_json::Value> {
    let mut renderer = Renderer::new(
        gpu,
        pack,
        RenderSettings::default(),
        runtime::headless::OUTPUT_FORMAT,
        size,
    )
    .context("creating the renderer")?;
    let target = runtime::gpu::texture_2d(
        &gpu.device,
        "bench.output",
        size,
        runtime::headless::OUTPUT_FORMAT,
        wgpu::TextureUsages::RENDER_ATTACHMENT,
    );
    let view = target.create_view(&Default::default());
    let camera = scenes::demo::camera();
    // Time moves as in the viewer (the waves, the wind), so each frame does what a live one does.
    let mut time_s = 0.0;
    let mut frame = |timed: bool| {
        time_s += FRAME_S;
        renderer.set_time(time_s);
        let stats = renderer.render(gpu, &camera, &view, timed);
        let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
        stats
    };
    frame(false);
    frame(false);
    let start = Instant::now();
    for _ in 0..STEADY_FRAMES {
        frame(false);
    }
    let wall_ms = 1e3 * secs(start.elapsed()) / f64::from(STEADY_FRAMES);
    let passes = frame(true).gpu_passes;
    eprintln!("bench: steady frame {}x{} {wall_ms:.0} ms", size.0, size.1);
    Ok(json!({
        "size": [size.0, size.1],
        "frame_wall_ms": wall_ms,
        "pass_ms": passes.iter().map(|(p, ms)| json!([p.label(), ms])).collect::<Vec<_>>(),
    }))
}

/// The argument that makes `report` a cold-start probe: open `PACK`, render one frame at 256x144 from
/// the demo's camera, write it to `PNG`, exit.
pub const FIRST_FRAME_PROBE: &str = "--first-frame-probe";

/// The cold-start probe's work (see [`FIRST_FRAME_PROBE`]).
pub fn first_frame_probe(pack: &Path, png: &Path) -> Result<()> {
    let gpu = runtime::Gpu::headless().context("no GPU adapter")?;
    let mapped = Pack::open(pack).context("opening the pack")?;
    let mut renderer = Renderer::new(
        &gpu,
        &mapped,
        RenderSettings::default(),
        runtime::headless::OUTPUT_FORMAT,
        (256, 144),
    )
    .context("creating the renderer")?;
    let frame = runtime::headless::render(&gpu, &mut renderer, &scenes::demo::camera(), 1);
    image::save_buffer(
        png,
        &frame.rgba8,
        frame.width,
        frame.height,
        image::ColorType::Rgba8,
    )
    .with_context(|| format!("writing {}", png.display()))
}

/// Seconds from starting the probe process to its exit, the PNG written, with the Mesa shader cache
/// in `cache` (a new folder: empty; the same again: warm).
fn first_frame_process(pack: &Path, scratch: &Path, cache: &Path) -> Result<f64> {
    let png = scratch.join("bench-first-frame.png");
    let exe = std::env::current_exe().context("finding the report binary")?;
    let start = Instant::now();
    let status = std::process::Command::new(exe)
        .args([
            FIRST_FRAME_PROBE.as_ref(),
            pack.as_os_str(),
            png.as_os_str(),
        ])
        .env("MESA_SHADER_CACHE_DIR", cache)
        .status()
        .context("starting the first-frame probe")?;
    let elapsed = secs(start.elapsed());
    anyhow::ensure!(status.success(), "the first-frame probe failed: {status}");
    anyhow::ensure!(
        png.exists(),
        "the first-frame probe wrote no {}",
        png.display()
    );
    Ok(elapsed)
}

/// The software-frame figures: steady frames at both sizes, and the cold and warm first frame.
fn software_frame(pack: &Path, scratch: &Path) -> Result<serde_json::Value> {
    let cache = scratch.join("bench-mesa-cache");
    if cache.exists() {
        std::fs::remove_dir_all(&cache).with_context(|| format!("emptying {}", cache.display()))?;
    }
    let cold = first_frame_process(pack, scratch, &cache)?;
    let warm = first_frame_process(pack, scratch, &cache)?;
    eprintln!(
        "bench: first frame written {cold:.2} s after start (empty shader cache), {warm:.2} s (warm)"
    );
    let gpu = runtime::Gpu::headless().context("no GPU adapter")?;
    let mapped = Pack::open(pack).context("opening the pack")?;
    Ok(json!({
        "first_frame_cold_s": cold,
        "first_frame_warm_s": warm,
        "small": steady_frame(&gpu, &mapped, (256, 144))?,
        "large": steady_frame(&gpu, &mapped, (1280, 720))?,
        "software": gpu.adapter.get_info().device_type == wgpu::DeviceType::Cpu,
    }))
}

pub fn measure(scratch: &Path, quick: bool) -> Result<Bench> {
    let bake = bake_figures(scratch, quick)?;
    let pack = scratch.join("bench-demo.pack");
    let run = runtime_figures(&pack, quick)?;
    let frame = software_frame(&pack, scratch)?;
    let json = json!({
        "noop_rebake_ratio": bake["noop_rebake_ratio"],
        "ttff_over_floor": run["ttff_over_floor"],
        "speedup_2_threads": bake["speedup_2_threads"],
        "steady_frame_ms_256x144": frame["small"]["frame_wall_ms"],
        "first_frame_cold_s": frame["first_frame_cold_s"],
        "bake": bake,
        "runtime": run,
        "frame": frame,
    });
    let markdown = markdown(&json);
    Ok(Bench { json, markdown })
}

/// `[[pass, ms], ...]` as "pass ms, pass ms".
fn pass_list(passes: &serde_json::Value) -> String {
    let list: Vec<String> = passes
        .as_array()
        .into_iter()
        .flatten()
        .map(|p| {
            let ms = p[1].as_f64().unwrap_or(f64::NAN);
            format!("{} {ms:.1}", p[0].as_str().unwrap_or("?"))
        })
        .collect();
    list.join(", ")
}

fn markdown(b: &serde_json::Value) -> String {
    let f = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
    let bake = &b["bake"];
    let run = &b["runtime"];
    let mut md = String::from("\n## Bench: the pipeline's speed\n\n");
    md.push_str(&format!(
        "The demo ({:.2} Mpix of textures) on {} cores; every bake in-process, wall clock.\n\n",
        f(&bake["demo_texture_mpix"]),
        bake["cores"]
    ));
    md.push_str("| figure | value |\n|---|---|\n");
    let mut row = |name: &str, value: String| md.push_str(&format!("| {name} | {value} |\n"));
    row(
        "full bake (release, no cache)",
        format!("{:.2} s", f(&bake["full_bake_s"])),
    );
    for preset in ["fast", "release"] {
        let p = &bake["presets"][preset];
        row(
            &format!("texture encode, {preset}"),
            format!(
                "{:.1} Mpix/s ({:.2} s)",
                f(&p["encode_mpix_per_s"]),
                f(&p["encode_s"])
            ),
        );
    }
    if bake["meshes"].is_object() {
        row(
            "mesh import (FlightHelmet)",
            format!(
                "{:.1} MB/s ({:.1} MB in {:.2} s)",
                f(&bake["meshes"]["import_mb_per_s"]),
                f(&bake["meshes"]["source_mb"]),
                f(&bake["meshes"]["import_s"])
            ),
        );
    }
    if let Some(threads) = bake["threads_s"].as_object() {
        for (n, s) in threads {
            row(&format!("bake on {n} threads"), format!("{:.2} s", f(s)));
        }
    }
    row(
        "speedup, 2 threads",
        format!("{:.2}x", f(&bake["speedup_2_threads"])),
    );
    row(
        "speedup, all cores",
        format!("{:.2}x", f(&bake["speedup_all_cores"])),
    );
    row(
        "no-op rebake / full bake (`noop_rebake_ratio`)",
        format!(
            "{:.4} ({:.3} s / {:.2} s)",
            f(&bake["noop_rebake_ratio"]),
            f(&bake["noop_rebake_s"]),
            f(&bake["cached_full_bake_s"])
        ),
    );
    row(
        "one touched texture / full bake",
        format!(
            "{:.3} ({:.2} s, {} product rebuilt)",
            f(&bake["one_texture_rebake_ratio"]),
            f(&bake["one_texture_rebake_s"]),
            bake["one_texture_rebake_built"]
        ),
    );
    row(
        "time to first frame / floor (`ttff_over_floor`)",
        format!(
            "{:.2} ({:.2} s / ({:.3} s pack read + {:.2} s device))",
            f(&run["ttff_over_floor"]),
            f(&run["ttff_s"]),
            f(&run["pack_read_s"]),
            f(&run["device_s"])
        ),
    );
    row(
        &format!("frame, wall ({}x{})", run["size"][0], run["size"][1]),
        format!("{:.1} ms", f(&run["frame_wall_ms"])),
    );
    if run["gpu_pass_ms"].is_array() {
        row("GPU ms per pass", pass_list(&run["gpu_pass_ms"]));
    }
    let frame = &b["frame"];
    let name = match frame["software"].as_bool() {
        Some(true) => "software frame",
        _ => "frame",
    };
    row(
        &format!("{name}, first written after start (256x144, empty / warm shader cache)"),
        format!(
            "{:.2} s / {:.2} s",
            f(&frame["first_frame_cold_s"]),
            f(&frame["first_frame_warm_s"])
        ),
    );
    for size in ["small", "large"] {
        let s = &frame[size];
        row(
            &format!("{name}, steady ({}x{})", s["size"][0], s["size"][1]),
            format!(
                "{:.0} ms; per pass (ms): {}",
                f(&s["frame_wall_ms"]),
                pass_list(&s["pass_ms"])
            ),
        );
    }
    md.push_str(&format!(
        "\nFrames on {}.\n",
        run["adapter"].as_str().unwrap_or("?")
    ));
    md
}
