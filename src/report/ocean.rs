//! The `ocean` section: the GPU FFT against the f64 Fourier sum of the same modes (`fft_rel_l2`), and
//! how much of the sea's height the simulated band carries at each FFT size and cascade count against
//! the whole spectrum (`hs_rel_err`), with the simulation's time; and the Pierson-Moskowitz spectrum's
//! full-band integral against its closed form Hs = 0.21 U^2 / g.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use formats::ocean::{self as physics, Ocean as OceanFile, Spectrum};
use runtime::timing::Pass;
use runtime::{Camera, RenderSettings, Renderer, headless, ocean};

use crate::Row;
use crate::output::Section;

/// Simulations timed per setting (after one frame to warm up).
const FRAMES: u32 = 4;
const TIME_S: f64 = 1.7;
/// Late in the hour the phases repeat with (`formats::ocean::REPEAT_S`), where `w t` reaches 1e5 rad:
/// the default setting is measured there too.
const LATE_TIMES_S: [f64; 2] = [600.0, 3599.0];

/// What one setting measured.
struct Measured {
    fft_rel_l2: f64,
    hs_m: f64,
    slope_variance: f64,
    wall_ms: f64,
    gpu_ms: Option<f64>,
}

fn measure_setting(
    gpu: &runtime::Gpu,
    pack: &runtime::Pack<runtime::Mmap>,
    file: &OceanFile,
    n: u32,
    cascades: u32,
    time_s: f64,
) -> Result<Measured> {
    let mut settings = RenderSettings::default();
    settings.ocean.fft_size = n;
    settings.ocean.max_cascades = cascades;
    settings.ocean.grid_quads = 16;
    let size = (32, 18);
    let mut renderer = Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, size)?;
    renderer.set_time(time_s);
    let camera = Camera::parse("0,10,0,0,-20").map_err(anyhow::Error::msg)?;
    let target = runtime::gpu::texture_2d(
        &gpu.device,
        "report.ocean",
        size,
        headless::OUTPUT_FORMAT,
        wgpu::TextureUsages::RENDER_ATTACHMENT,
    );
    let view = target.create_view(&Default::default());
    let stats = renderer.render(gpu, &camera, &view, true);
    let gpu_ms = stats
        .gpu_passes
        .iter()
        .find(|(pass, _)| *pass == Pass::OceanSimulate)
        .map(|(_, ms)| f64::from(*ms));
    let simulated = renderer.ocean.as_ref().expect("the pack has an ocean");
    let fields = simulated.read_fields(gpu);

    // The simulation alone, submitted and waited for.
    let start = Instant::now();
    for _ in 0..FRAMES {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        simulated.record_simulation(&mut encoder, None);
        gpu.queue.submit([encoder.finish()]);
        gpu.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    let wall_ms = start.elapsed().as_secs_f64() * 1e3 / f64::from(FRAMES);

    let size = n as usize;
    let (mut worst, mut variance, mut slopes) = (0.0f64, 0.0, 0.0);
    for (c, cascade) in simulated.cascades.iter().enumerate() {
        let modes = ocean::uploaded_modes(file, c, cascade, n);
        let (reference, _) = reference::ocean::fields(&modes, size, time_s, file.choppiness);
        for f in 0..reference::ocean::FIELDS.len() {
            let error = reference::ocean::relative_l2(
                ocean::field(&fields, size, c, f),
                reference.iter().map(|r| r[f]),
            );
            worst = worst.max(error);
        }
        let spread = |values: Vec<f64>| {
            let mean = values.iter().sum::<f64>() / values.len() as f64;
            values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / values.len() as f64
        };
        variance += spread(ocean::field(&fields, size, c, 1));
        slopes +=
            spread(ocean::field(&fields, size, c, 4)) + spread(ocean::field(&fields, size, c, 5));
    }
    Ok(Measured {
        fft_rel_l2: worst,
        hs_m: 4.0 * variance.sqrt(),
        slope_variance: slopes,
        wall_ms,
        gpu_ms,
    })
}

/// The row of the GPU FFT's error against the f64 Fourier sum.
fn fft_row(setting: String, m: &Measured, details: serde_json::Value) -> Row {
    Row {
        technique: "ocean",
        setting,
        gpu_ms: m.gpu_ms,
        cpu_ms: m.wall_ms,
        error: m.fft_rel_l2,
        metric: "fft_rel_l2",
        reference: "the same modes' fields by a direct f64 Fourier sum (reference::ocean)".into(),
        details,
    }
}

pub fn measure(gpu: &runtime::Gpu, scratch: &Path, quick: bool) -> Result<Section> {
    let file = OceanFile::default();
    let path = scratch.join("ocean.pack");
    bake::shapes::write_with_ocean(&path, &[], &[], None, Some(file.clone()))?;
    let pack = runtime::Pack::open(&path)?;
    let full_hs = 4.0 * physics::full_band_variance(&file).sqrt();
    let sizes: &[u32] = if quick {
        &[16, 64, 256]
    } else {
        &[16, 32, 64, 128, 256, 512]
    };
    let cascade_counts: &[u32] = if quick { &[1, 3] } else { &[1, 2, 3] };
    let defaults = runtime::ocean::OceanSettings::default();
    let mut rows = Vec::new();
    let mut table = String::from(
        "Per FFT size and cascade count: the largest relative L2 error of the eight fields against \
         the f64 sum, the simulated significant wave height 4 sigma(h) and the mean square slope (of \
         the summed cascades), and the simulation's time (spectrum + two FFT passes):\n\n\
         | N | cascades | FFT rel. L2 | Hs (m) | Hs error vs full band | mean square slope | wall ms |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for &n in sizes {
        for &cascades in cascade_counts {
            let m = measure_setting(gpu, &pack, &file, n, cascades, TIME_S)?;
            let hs_error = (m.hs_m / full_hs - 1.0).abs();
            eprintln!(
                "ocean: N {n} x{cascades}: FFT {:.2e}, Hs {:.3} m ({:+.1}%), {:.1} ms",
                m.fft_rel_l2,
                m.hs_m,
                100.0 * (m.hs_m / full_hs - 1.0),
                m.wall_ms
            );
            table.push_str(&format!(
                "| {n} | {cascades} | {:.2e} | {:.3} | {:.2}% | {:.4} | {:.1} |\n",
                m.fft_rel_l2,
                m.hs_m,
                100.0 * hs_error,
                m.slope_variance,
                m.wall_ms
            ));
            let is_default =
                n == defaults.fft_size && cascades as usize == file.patch_sizes_m.len();
            let label = if is_default {
                "default".to_string()
            } else {
                format!("N {n} x{cascades}")
            };
            let details = serde_json::json!({
                "fft_size": n, "cascades": cascades, "hs_m": m.hs_m, "full_band_hs_m": full_hs,
                "mean_square_slope": m.slope_variance,
            });
            rows.push(fft_row(format!("{label}: FFT"), &m, details.clone()));
            rows.push(Row {
                technique: "ocean",
                setting: format!("{label}: Hs"),
                gpu_ms: m.gpu_ms,
                cpu_ms: m.wall_ms,
                error: hs_error,
                metric: "hs_rel_err",
                reference: "4 sqrt of the spectrum's integral over every wavenumber".into(),
                details,
            });
        }
    }
    for time_s in LATE_TIMES_S {
        let cascades = file.patch_sizes_m.len() as u32;
        let m = measure_setting(gpu, &pack, &file, defaults.fft_size, cascades, time_s)?;
        eprintln!("ocean: default at t {time_s} s: FFT {:.2e}", m.fft_rel_l2);
        let details = serde_json::json!({
            "fft_size": defaults.fft_size, "cascades": cascades, "time_s": time_s,
        });
        rows.push(fft_row(format!("default t {time_s} s: FFT"), &m, details));
    }
    // JONSWAP, the default spectrum, against an independent fetch-limited growth law: its full-band
    // Hs and its peak period against the Coastal Engineering Manual's curves.
    for (u10, fetch) in [
        (10.0, 100_000.0),
        (10.0, 10_000.0),
        (20.0, 100_000.0),
        (60.0, 100_000.0),
    ] {
        let start = Instant::now();
        let sea = OceanFile {
            wind_speed_ms: u10,
            spectrum: Spectrum::Jonswap {
                fetch_m: fetch,
                gamma: 3.3,
            },
            ..OceanFile::default()
        };
        let hs = 4.0 * physics::full_band_variance(&sea).sqrt();
        let tp = std::f64::consts::TAU / physics::jonswap_peak(u10, fetch);
        let (cem_hs, cem_tp) = reference::ocean::fetch_limited_cem(u10, fetch);
        // JONSWAP's own energy growth law (Hasselmann et al. 1973: g^2 E / U^4 = 1.6e-7 g X / U^2),
        // which its shape fits do not integrate to.
        let energy_law_hs =
            4.0 * (1.6e-7 * physics::G * fetch / (u10 * u10)).sqrt() * u10 * u10 / physics::G;
        rows.push(Row {
            technique: "ocean",
            setting: format!("JONSWAP {u10} m/s {} km", fetch / 1000.0),
            gpu_ms: None,
            cpu_ms: start.elapsed().as_secs_f64() * 1e3,
            error: (hs / cem_hs - 1.0).abs(),
            metric: "jonswap_hs_rel",
            reference: "the Coastal Engineering Manual's fetch-limited growth curves (Hm0, Tp)"
                .into(),
            details: serde_json::json!({
                "u10_ms": u10, "fetch_m": fetch, "hs_m": hs, "cem_hs_m": cem_hs,
                "tp_s": tp, "cem_tp_s": cem_tp, "tp_rel": (tp / cem_tp - 1.0).abs(),
                "jonswap_energy_law_hs_m": energy_law_hs,
            }),
        });
    }
    // The spectrum itself: the Pierson-Moskowitz integral against its closed form.
    for u195 in [10.0, 20.0] {
        let start = Instant::now();
        let sea = OceanFile {
            spectrum: Spectrum::PiersonMoskowitz,
            wind_speed_ms: u195 / physics::wind_at_height(1.0, 19.5),
            depth_m: 10_000.0,
            ..OceanFile::default()
        };
        let hs = 4.0 * physics::full_band_variance(&sea).sqrt();
        let expected = 0.21 * u195 * u195 / physics::G;
        rows.push(Row {
            technique: "ocean",
            setting: format!("Pierson-Moskowitz {u195} m/s"),
            gpu_ms: None,
            cpu_ms: start.elapsed().as_secs_f64() * 1e3,
            error: (hs / expected - 1.0).abs(),
            metric: "hs_rel_err",
            reference: "Hs = 0.21 U19.5^2 / g (a fully developed sea)".into(),
            details: serde_json::json!({"u195_ms": u195, "hs_m": hs, "expected_m": expected}),
        });
    }
    let intro = format!(
        "The default sea (JONSWAP, 10 m/s, 100 km fetch, cascades of {:?} m) simulated on the GPU at \
         t = {TIME_S} s, and the default setting also at t = {LATE_TIMES_S:?} s, late in the hour \
         every mode repeats with (the GPU counts each mode's phase in whole cycles, exactly, so it \
         stays as precise at 3599 s as at 1.7 s). `FFT` rows: the largest relative L2 error of the eight fields (displacement, \
         height, slopes, Jacobian terms) of every cascade against a direct f64 Fourier sum of the \
         same modes. `Hs` rows: the simulated significant wave height against the whole spectrum's \
         ({full_hs:.3} m): what the simulated band leaves out (one cascade misses the short waves, a \
         small N the middle of the band), within the spread of one random realization (a few \
         percent; the tests compare a realization with the integral over its own band instead). \
         The mean square slope (table below) shows what the finer cascades add: the short waves \
         carry little height but most of the slope. The `JONSWAP` rows set the default spectrum \
         (Hasselmann et al. 1973's shape: alpha and the peak from the fetch, gamma 3.3) against an \
         independent law, the Coastal Engineering Manual's fetch-limited growth curves (scaled by \
         the friction velocity): the spectrum's full-band Hs against the curves' Hm0, and in the \
         details its peak period against theirs and the Hs of JONSWAP's own energy growth law \
         (g^2 E / U^4 = 1.6e-7 g X / U^2). The spectrum's shape fits integrate to 1.1 to 1.3 \
         times the energy law's height (JONSWAP's fits of alpha and of the peak are not mutually \
         consistent: the difference lies there, not in their transcription); the manual's curves \
         match the energy law at 10 m/s (1.59 against 1.62 m over 100 km) and, with a drag that \
         grows with the wind, exceed both in storms (14.2 m at 60 m/s against the spectrum's 10.5 m). \
         The peak periods are 15-30% longer than the manual's. The Pierson-Moskowitz rows check the \
         spectrum's own integral. `wall ms` is the simulation alone (the mean of {FRAMES}).",
        file.patch_sizes_m
    );
    Ok(Section {
        technique: "ocean",
        title: "Ocean: FFT waves",
        intro,
        shares: "For the `FFT` rows, everything but the transform: the same modes (spectrum, spreading, random \
            draws, dispersion rounded to whole cycles per hour), so the error is the GPU's f32 FFT and \
            phase arithmetic alone. The `Hs` rows compare a realisation with its own spectrum's integral. \
            The `JONSWAP` rows share nothing: the Coastal Engineering Manual's growth curves are an \
            independent empirical law.",
        rows,
        tables: vec![table],
    })
}
