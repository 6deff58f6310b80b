//! Ambient occlusion measured (the report's `ao` section and `tests/e2e/ao.rs`): the wall box of
//! [`bake::shapes::WallBox`] with its panel, seen from [`crate::bounce::CAMERA`], rendered with the
//! runtime's GTAO; the visibility it leaves at sampled pixels read back and compared with
//! `reference::ao`'s ray tracing of the box's own triangles from the same surface points, with the
//! same radius and fade.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use bake::shapes::WallBox;
use rayon::prelude::*;
use runtime::ao::AoSettings;
use runtime::timing::Pass;
use runtime::{Camera, Gpu, Pack, RenderSettings, Renderer, headless};

/// The scene: the wall box with its panel (creases at the wall's and the panel's feet).
pub fn scene() -> WallBox {
    WallBox {
        occluder: true,
        ..WallBox::default()
    }
}

/// Writes the scene's pack into `scratch` and opens it.
pub fn pack(scratch: &Path) -> Result<Pack<runtime::Mmap>> {
    crate::bounce::pack(scratch, &scene())
}

/// A reference occlusion above this marks a pixel as occluded (the threshold).
pub const OCCLUDED: f64 = 0.1;

/// One measurement of the occlusion against the ray tracing.
#[derive(Clone, Debug)]
pub struct AoCheck {
    pub settings: AoSettings,
    /// Mean |GPU - traced| visibility over the pixels the reference finds occluded
    /// ([`OCCLUDED`]), and over every sampled pixel.
    pub abs_mean: f64,
    pub abs_mean_all: f64,
    /// The same over the occluded pixels before the spatial filter.
    pub raw_abs_mean: f64,
    /// The reference's own mean standard error over the occluded pixels.
    pub reference_error: f64,
    /// Occluded pixels, and every sampled pixel.
    pub occluded: usize,
    pub pixels: usize,
    /// The mean traced and GPU occlusion (1 - visibility) over the occluded pixels.
    pub traced_occlusion: f64,
    pub gpu_occlusion: f64,
    /// The occlusion's passes' time, ms (a GPU timestamp, or a wall-clock lap on a CPU adapter).
    pub gpu_ms: Option<f64>,
    /// Wall time of the ray tracing, ms.
    pub trace_ms: f64,
}

/// Renders `pack` (the [`scene`]) with `ao` at `size` (2 frames; with `temporal_frames`, that
/// many with TAA on, so the occlusion's temporal filter runs) and measures every `stride`-th pixel
/// of every `stride`-th row that shows a surface against `samples` traced rays each.
pub fn measure(
    gpu: &Gpu,
    pack: &Pack<runtime::Mmap>,
    ao: AoSettings,
    size: (u32, u32),
    (stride, samples): (u32, u32),
    temporal_frames: Option<u32>,
) -> Result<AoCheck> {
    let mut settings = RenderSettings {
        ao,
        ..RenderSettings::default()
    };
    settings.taa.enabled = temporal_frames.is_some();
    let mut renderer = Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, size)?;
    let camera = Camera::parse(crate::bounce::CAMERA).map_err(anyhow::Error::msg)?;
    let frames = temporal_frames.unwrap_or(2);
    let stats = headless::render(gpu, &mut renderer, &camera, frames).stats;
    let gpu_ms = stats
        .gpu_passes
        .iter()
        .find(|(pass, _)| *pass == Pass::Ao)
        .map(|(_, ms)| f64::from(*ms));
    let pass = renderer
        .ao
        .as_ref()
        .context("the wall box has no ambient occlusion pass")?;
    let used = *pass.settings();
    let filtered = pass.read_visibility(gpu);
    let raw = pass.read_raw(gpu);
    let surfaces = renderer.read_surfaces(gpu, &camera);
    let triangles = crate::bounce::triangles(&scene().items());
    let stride = stride.max(1) as usize;
    let pixels: Vec<usize> = (0..size.1 as usize)
        .step_by(stride)
        .flat_map(|y| {
            (0..size.0 as usize)
                .step_by(stride)
                .map(move |x| y * size.0 as usize + x)
        })
        .filter(|&k| surfaces[k].is_some())
        .collect();
    let origin = camera.position;
    let start = Instant::now();
    let traced: Vec<(f64, f64)> = pixels
        .par_iter()
        .map(|&k| {
            let (p, n) = surfaces[k].expect("filtered to surfaces");
            reference::ao::visibility(
                &triangles,
                p.as_dvec3() + origin,
                n.as_dvec3(),
                f64::from(used.radius_m),
                f64::from(used.fade),
                samples,
                k as u64,
            )
        })
        .collect();
    let trace_ms = start.elapsed().as_secs_f64() * 1e3;
    let occluded: Vec<usize> = (0..pixels.len())
        .filter(|&i| 1.0 - traced[i].0 > OCCLUDED)
        .collect();
    let mean = |over: &[usize], f: &dyn Fn(usize) -> f64| -> f64 {
        over.iter().map(|&i| f(i)).sum::<f64>() / over.len().max(1) as f64
    };
    let all: Vec<usize> = (0..pixels.len()).collect();
    let gpu_at = |i: usize| f64::from(filtered[pixels[i]]);
    let raw_at = |i: usize| f64::from(raw[pixels[i]]);
    Ok(AoCheck {
        settings: used,
        abs_mean: mean(&occluded, &|i| (gpu_at(i) - traced[i].0).abs()),
        abs_mean_all: mean(&all, &|i| (gpu_at(i) - traced[i].0).abs()),
        raw_abs_mean: mean(&occluded, &|i| (raw_at(i) - traced[i].0).abs()),
        reference_error: mean(&occluded, &|i| traced[i].1),
        occluded: occluded.len(),
        pixels: pixels.len(),
        traced_occlusion: mean(&occluded, &|i| 1.0 - traced[i].0),
        gpu_occlusion: mean(&occluded, &|i| 1.0 - gpu_at(i)),
        gpu_ms,
        trace_ms,
    })
}
