//! Bloom and auto exposure measured (the report's `bloom` and `exposure` sections and the e2e tests):
//!
//! - [`bloom_kernel`]: the GPU's chain against its f64 copy ([`reference::bloom`]) on a test image
//!   (a point, a small bright patch, a gradient): how closely the implementation follows the chosen
//!   kernel, and the energy it keeps.
//! - [`bloom_energy`]: a rendered view's total light before bloom ([`runtime::Renderer::hdr`])
//!   against the display's ([`runtime::Renderer::display_hdr`]).
//! - [`exposure_measure`]: auto exposure's binned mean against the exact windowed mean of the same
//!   frame's pixels, and the EV100 it settles at.

use std::time::Instant;

use anyhow::Result;
use half::f16;
use runtime::bloom::{Bloom, BloomSettings};
use runtime::timing::Pass;
use runtime::{Camera, Gpu, Pack, RenderSettings, Renderer, Shot, capture, headless};

/// The chain against its f64 copy.
#[derive(Clone, Debug)]
pub struct KernelCheck {
    /// Sum of |GPU - f64| over the sum of the f64 image, every channel.
    pub rel_l1: f64,
    /// The largest |GPU - f64| over the f64 value, among pixels above 1% of the brightest.
    pub max_rel: f64,
    /// |total out - total in| / total in, on the GPU.
    pub energy_rel: f64,
    /// Wall time of the chain on the GPU, ms (submission to completion).
    pub ms: f64,
}

/// The test image: a gradient from 0.05 to 0.5 across, a point of 5000 at a third of the width, a
/// 3x3 patch of 400 at two thirds, in f16 as the GPU holds it.
fn test_image(size: (u32, u32)) -> reference::bloom::Image {
    let (w, h) = (size.0 as usize, size.1 as usize);
    let mut image = reference::bloom::Image::black(w, h);
    for y in 0..h {
        for x in 0..w {
            let g = 0.05 + 0.45 * x as f64 / w as f64;
            image.pixels[y * w + x] = [g, g * 0.8, g * 0.6];
        }
    }
    image.pixels[(h / 2) * w + w / 3] = [5000.0, 4500.0, 4000.0];
    for dy in 0..3 {
        for dx in 0..3 {
            image.pixels[(h / 3 + dy) * w + 2 * w / 3 + dx] = [400.0, 300.0, 200.0];
        }
    }
    for p in &mut image.pixels {
        for c in p.iter_mut() {
            *c = f16::from_f64(*c).to_f64();
        }
    }
    image
}

fn image_total(pixels: &[[f32; 4]]) -> f64 {
    pixels
        .iter()
        .map(|p| f64::from(p[0]) + f64::from(p[1]) + f64::from(p[2]))
        .sum()
}

/// Runs the chain of `settings` on the GPU over the test image at `size` and compares it with
/// [`reference::bloom::bloom`].
pub fn bloom_kernel(gpu: &Gpu, size: (u32, u32), settings: BloomSettings) -> KernelCheck {
    let image = test_image(size);
    let texture = runtime::gpu::texture_2d(
        &gpu.device,
        "bloom.test",
        size,
        runtime::gpu::HDR_FORMAT,
        wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_DST
            | wgpu::TextureUsages::COPY_SRC,
    );
    let texels: Vec<u16> = image
        .pixels
        .iter()
        .flat_map(|p| [p[0], p[1], p[2], 1.0].map(|v| f16::from_f64(v).to_bits()))
        .collect();
    gpu.queue.write_texture(
        texture.as_image_copy(),
        bytemuck::cast_slice(&texels),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(size.0 * 8),
            rows_per_image: Some(size.1),
        },
        texture.size(),
    );
    let view = texture.create_view(&Default::default());
    let bloom = Bloom::new(gpu, settings, &view, size);
    // Once to build what is built lazily, then timed.
    let mut ms = 0.0;
    for _ in 0..2 {
        let start = Instant::now();
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        bloom.record(&mut encoder, &texture, None);
        gpu.queue.submit([encoder.finish()]);
        let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
        ms = start.elapsed().as_secs_f64() * 1e3;
    }
    let out = capture::read_hdr(gpu, &bloom.display.texture);
    let sizes: Vec<(usize, usize)> = runtime::bloom::level_sizes(size, settings.levels)
        .into_iter()
        .map(|(w, h)| (w as usize, h as usize))
        .collect();
    let expected = reference::bloom::bloom(
        &image,
        &sizes,
        f64::from(settings.strength),
        f64::from(settings.radius),
    );
    let brightest = expected
        .pixels
        .iter()
        .map(|p| p[0].max(p[1]).max(p[2]))
        .fold(0.0, f64::max);
    let (mut diff, mut sum, mut max_rel) = (0.0, 0.0, 0.0f64);
    for (g, e) in out.iter().zip(&expected.pixels) {
        for c in 0..3 {
            let d = (f64::from(g[c]) - e[c]).abs();
            diff += d;
            sum += e[c].abs();
            if e[c] > 0.01 * brightest {
                max_rel = max_rel.max(d / e[c]);
            }
        }
    }
    KernelCheck {
        rel_l1: diff / sum,
        max_rel,
        energy_rel: (image_total(&out) - image.total()).abs() / image.total(),
        ms,
    }
}

/// A rendered view's energy through bloom.
#[derive(Clone, Debug)]
pub struct EnergyCheck {
    /// |total of the display's HDR target - total of the HDR target| / the latter.
    pub energy_rel: f64,
    /// Bloom's pass time, ms (a GPU timestamp, or a wall-clock lap on a CPU adapter).
    pub bloom_ms: Option<f64>,
}

/// Renders `camera` at its shot with `settings` (bloom on) for `frames` frames at `size` and
/// compares the totals before and after bloom.
pub fn bloom_energy<B: AsRef<[u8]>>(
    gpu: &Gpu,
    pack: &Pack<B>,
    settings: RenderSettings,
    (camera, shot): (&Camera, Shot),
    size: (u32, u32),
    frames: u32,
) -> Result<EnergyCheck> {
    let mut renderer = Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, size)?;
    renderer.set_shot(gpu, shot);
    let frame = headless::render(gpu, &mut renderer, camera, frames);
    let before = image_total(&capture::read_hdr(gpu, renderer.hdr()));
    let after = image_total(&capture::read_hdr(gpu, renderer.display_hdr()));
    let bloom_ms = frame
        .stats
        .gpu_passes
        .iter()
        .find(|(pass, _)| *pass == Pass::Bloom)
        .map(|(_, ms)| f64::from(*ms));
    Ok(EnergyCheck {
        energy_rel: (after - before).abs() / before,
        bloom_ms,
    })
}

/// Auto exposure on a view.
#[derive(Clone, Debug)]
pub struct ExposureCheck {
    /// The GPU's binned mean, log2 nits.
    pub measured_log2: f64,
    /// The exact mean over the same window of the same frame's pixels, log2 nits.
    pub exact_log2: f64,
    /// The EV100 the exposure settled at.
    pub ev100: f64,
    /// Auto exposure's pass time, ms.
    pub exposure_ms: Option<f64>,
}

/// The exact windowed mean log2 luminance (nits) of pre-exposed `pixels` drawn with `exposure`:
/// the pixels between the `low` and `high` fractions by brightness, black ones counted as the
/// histogram's floor.
pub fn exact_mean_log2(pixels: &[[f32; 4]], exposure: f64, low: f64, high: f64) -> f64 {
    let floor = f64::from(runtime::exposure::MIN_LOG2_NITS);
    let top =
        floor + f64::from(runtime::exposure::BIN_LOG2) * f64::from(runtime::exposure::shader::BINS);
    let mut logs: Vec<f64> = pixels
        .iter()
        .map(|p| {
            let y = 0.2126 * f64::from(p[0].max(0.0))
                + 0.7152 * f64::from(p[1].max(0.0))
                + 0.0722 * f64::from(p[2].max(0.0));
            let nits = y / exposure;
            match nits > 0.0 {
                true => nits.log2().clamp(floor, top),
                false => floor,
            }
        })
        .collect();
    logs.sort_by(f64::total_cmp);
    let n = logs.len() as f64;
    let (from, to) = (
        (n * low) as usize,
        ((n * high) as usize).max((n * low) as usize + 1),
    );
    let window = &logs[from..to.min(logs.len())];
    window.iter().sum::<f64>() / window.len() as f64
}

/// Renders `camera` with auto exposure on (a still clock: it goes to its target at once) for
/// `frames` frames, each read back, and compares its last measure with the exact mean of the
/// frame it measured.
pub fn exposure_measure<B: AsRef<[u8]>>(
    gpu: &Gpu,
    pack: &Pack<B>,
    mut settings: RenderSettings,
    (camera, shot): (&Camera, Shot),
    size: (u32, u32),
    frames: u32,
) -> Result<ExposureCheck> {
    settings.auto_exposure.enabled = true;
    let auto = settings.auto_exposure;
    let mut renderer = Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, size)?;
    renderer.set_shot(gpu, shot);
    let mut exposure_ms = None;
    let mut last = None;
    for _ in 0..frames.max(3) {
        // The exposure this frame is drawn with, and what the frame then measures.
        let drawn = RenderSettings {
            exposure_ev100: renderer.exposure_ev100(),
            ..RenderSettings::default()
        }
        .exposure();
        let frame = headless::render(gpu, &mut renderer, camera, 1);
        exposure_ms = frame
            .stats
            .gpu_passes
            .iter()
            .find(|(pass, _)| *pass == Pass::Exposure)
            .map(|(_, ms)| f64::from(*ms));
        let pixels = capture::read_hdr(gpu, renderer.display_hdr());
        last = Some(exact_mean_log2(
            &pixels,
            f64::from(drawn),
            f64::from(auto.low),
            f64::from(auto.high),
        ));
    }
    // One more frame takes the last frame's measure in.
    let _ = headless::render(gpu, &mut renderer, camera, 1);
    let measured = renderer
        .measured_log2_nits()
        .ok_or_else(|| anyhow::anyhow!("auto exposure's measure never came back"))?;
    Ok(ExposureCheck {
        measured_log2: f64::from(measured),
        exact_log2: last.expect("at least one frame"),
        ev100: f64::from(renderer.exposure_ev100()),
        exposure_ms,
    })
}
