//! The `terrain` section: the quadtree LOD's measured screen-space geometric error against its pixel
//! threshold (on the Puget Sound height map, against its full-resolution surface), the triangles it
//! draws, and how the triangle count grows with the distance in view.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use runtime::terrain::measure::{self, Reference};
use runtime::terrain::{Placement, TerrainSettings};
use runtime::timing::Pass;
use runtime::{Camera, Pack, RenderSettings, Renderer, headless};

use crate::Row;
use crate::output::Section;

const SIZE: (u32, u32) = (256, 144);
/// Frames timed per setting (after one to warm up).
const FRAMES: u32 = 4;

/// Writes a scene of one terrain (`terrain` is its file's JSON, `height_map` its image if any) under
/// `dir` and bakes it.
fn bake_terrain(
    dir: &Path,
    terrain: serde_json::Value,
    height_map: Option<&Path>,
) -> Result<PathBuf> {
    std::fs::create_dir_all(dir.join("heightMap"))?;
    if let Some(source) = height_map {
        std::fs::copy(source, dir.join("heightMap/heightMap.png"))
            .with_context(|| format!("copying {}", source.display()))?;
    }
    std::fs::write(dir.join("terrain.json"), terrain.to_string())?;
    std::fs::write(
        dir.join("scene.json"),
        r#"{"objects": {}, "terrain": "./terrain.json"}"#,
    )?;
    let out = dir.join("terrain.pack");
    bake::bake(&dir.join("scene.json"), &out, &bake::BakeOptions::default())
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(out)
}

/// What one view at one threshold measured.
struct Measured {
    triangles: u64,
    patches: u32,
    errors: Vec<f32>,
    wall_ms: f64,
    gpu_ms: Option<f64>,
}

fn measure_view(
    gpu: &runtime::Gpu,
    pack: &Pack<runtime::Mmap>,
    camera: &Camera,
    pixel_error: f32,
    samples: &[u16],
) -> Result<Measured> {
    let settings = RenderSettings {
        terrain: TerrainSettings {
            pixel_error,
            ..TerrainSettings::default()
        },
        ..RenderSettings::default()
    };
    let mut renderer = Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, SIZE)?;
    let target = runtime::gpu::texture_2d(
        &gpu.device,
        "report.terrain",
        SIZE,
        headless::OUTPUT_FORMAT,
        wgpu::TextureUsages::RENDER_ATTACHMENT,
    );
    let view = target.create_view(&Default::default());
    renderer.render(gpu, camera, &view, true);
    let start = Instant::now();
    let mut gpu_ms = Some(0.0);
    for _ in 0..FRAMES {
        let stats = renderer.render(gpu, camera, &view, true);
        let passes: Vec<f64> = stats
            .gpu_passes
            .iter()
            .filter(|(pass, _)| [Pass::TerrainLod, Pass::GBuffer].contains(pass))
            .map(|(_, ms)| f64::from(*ms))
            .collect();
        gpu_ms = match passes.is_empty() {
            true => None,
            false => gpu_ms.map(|sum| sum + passes.iter().sum::<f64>()),
        };
    }
    let wall_ms = start.elapsed().as_secs_f64() * 1e3 / f64::from(FRAMES);
    let counts = renderer
        .terrain
        .as_ref()
        .expect("a terrain")
        .read_counts(gpu);
    let depth = renderer.read_depth(gpu);
    let terrain = pack.manifest().terrain.as_ref().expect("a terrain");
    let placement = Placement::of(terrain);
    let reference = Reference {
        placement: &placement,
        samples,
    };
    Ok(Measured {
        triangles: counts.triangles,
        patches: counts.visible,
        errors: measure::screen_errors(&depth, SIZE, camera, &reference),
        wall_ms,
        gpu_ms: gpu_ms.map(|ms| ms / f64::from(FRAMES)),
    })
}

pub fn measure(gpu: &runtime::Gpu, scratch: &Path, quick: bool) -> Result<Section> {
    let puget = Path::new(env!("CARGO_MANIFEST_DIR")).join(
        "../shared/testdata/terrain/Tutorials/Tutorial08_Tessellation/assets/ps_height_1k.png",
    );
    let terrain = serde_json::json!({
        "name": "puget_sound", "heightMap": "./heightMap/", "sampleSpacing": 160.0, "heightScale": 0.1
    });
    let pack_path = bake_terrain(&scratch.join("puget"), terrain, Some(&puget))?;
    let pack = Pack::open(&pack_path)?;
    let samples = pack.height_samples(pack.manifest().terrain.as_ref().expect("a terrain"))?;
    let terrain = pack.manifest().terrain.as_ref().expect("a terrain");
    let placement = Placement::of(terrain);
    let reference = Reference {
        placement: &placement,
        samples: &samples,
    };
    // Over a mountain flank (the tests' screen-error view), and the sound from 2 km up.
    let views = [
        (
            "flank",
            reference.camera_over((30_000.0, -20_000.0), 300.0, 200.0, -10.0),
        ),
        (
            "sound",
            reference.camera_over((-20_000.0, 30_000.0), 2000.0, 135.0, -20.0),
        ),
    ];
    let thresholds: &[f32] = if quick {
        &[1.0, 4.0]
    } else {
        &[0.5, 1.0, 2.0, 4.0, 8.0]
    };
    let mut rows = Vec::new();
    let mut table = String::from(
        "Per view and threshold: triangles and patches drawn, the measured screen-space error \
         (pixels; the largest and the 99th percentile over the terrain's pixels), and the frame:\n\n\
         | view | threshold (px) | triangles | patches | max error (px) | p99 (px) | wall ms |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for &threshold in thresholds {
        let mut worst = 0.0f32;
        let (mut wall, mut gpu_sum, mut triangles) = (0.0, Some(0.0), 0);
        let mut per_view = Vec::new();
        for (name, camera) in &views {
            let m = measure_view(gpu, &pack, camera, threshold, &samples)?;
            let max = measure::quantile(&m.errors, 1.0);
            let p99 = measure::quantile(&m.errors, 0.99);
            eprintln!(
                "terrain: {name} at {threshold} px: {} triangles, max error {max:.3} px",
                m.triangles
            );
            table.push_str(&format!(
                "| {name} | {threshold} | {} | {} | {max:.3} | {p99:.3} | {:.1} |\n",
                m.triangles, m.patches, m.wall_ms
            ));
            worst = worst.max(max);
            wall += m.wall_ms / views.len() as f64;
            gpu_sum = gpu_sum
                .zip(m.gpu_ms)
                .map(|(a, b)| a + b / views.len() as f64);
            triangles += m.triangles;
            per_view.push(serde_json::json!({
                "view": name, "triangles": m.triangles, "max_px": max, "p99_px": p99
            }));
        }
        rows.push(Row {
            technique: "terrain",
            setting: format!("threshold {threshold} px"),
            gpu_ms: gpu_sum,
            cpu_ms: wall,
            error: f64::from(worst),
            metric: "screen_error_px",
            reference: "the full-resolution height map (every sample a vertex), per pixel: the \
                        drawn point and the surface above or below it, apart on the screen"
                .into(),
            details: serde_json::json!({
                "threshold_px": threshold, "triangles": triangles, "views": per_view
            }),
        });
    }
    let distance_table = view_distances(gpu, scratch)?;
    let intro = format!(
        "The Puget Sound height map (1025 x 1025 samples 160 m apart, heights to 4379.8 m) drawn \
         through the GPU quadtree at each pixel threshold, {}x{} frames; the error is the largest \
         screen-space distance between a drawn pixel's point and the full-resolution surface \
         straight above or below it, over two views, to be at most the threshold. `GPU ms` is the \
         LOD selection and G-buffer passes where the adapter has timestamps; `wall ms` a whole frame \
         (the mean of {FRAMES}).",
        SIZE.0, SIZE.1
    );
    Ok(Section {
        technique: "terrain",
        title: "Terrain: quadtree LOD",
        intro,
        shares: "The height map: the reference is the full-resolution surface of the same samples, so the \
            error is the LOD's geometric simplification alone (the sampling of the height map is shared).",
        rows,
        tables: vec![table, distance_table],
    })
}

/// Triangles drawn at the default threshold for the same view over procedural maps 1, 5 and 10 km
/// wide: bounded as the distance in view grows (distant nodes stay coarse).
fn view_distances(gpu: &runtime::Gpu, scratch: &Path) -> Result<String> {
    let mut table = String::from(
        "Triangles at the default threshold as the distance in view grows: the demo's procedural \
         recipe at 1, 5 and 10 km wide, seen from 30 m over its centre toward the horizon:\n\n\
         | map width (km) | samples | triangles | patches | wall ms |\n|---|---|---|---|---|\n",
    );
    for (samples, spacing) in [(257u32, 4.0f32), (1025, 5.0), (2049, 5.0)] {
        let terrain = serde_json::json!({
            "name": "recipe", "procedural": {"seed": 1, "samples": samples},
            "sampleSpacing": spacing
        });
        let path = bake_terrain(&scratch.join(format!("recipe-{samples}")), terrain, None)?;
        let pack = Pack::open(&path)?;
        let heights = pack.height_samples(pack.manifest().terrain.as_ref().expect("a terrain"))?;
        let camera = Camera::parse("0,30,0,200,-3").map_err(anyhow::Error::msg)?;
        let m = measure_view(gpu, &pack, &camera, 1.0, &heights)?;
        let width_km = f64::from(samples - 1) * f64::from(spacing) / 1000.0;
        eprintln!("terrain: {width_km:.1} km: {} triangles", m.triangles);
        table.push_str(&format!(
            "| {width_km:.1} | {samples} | {} | {} | {:.1} |\n",
            m.triangles, m.patches, m.wall_ms
        ));
    }
    Ok(table)
}
