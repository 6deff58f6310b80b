//! The ocean: its GPU FFT against the f64 Fourier sum, the simulated sea's statistics against its
//! spectrum, calm and storm, every FFT size, folds and foam, and what a pack without one allocates.

use formats::ocean::{self as physics, Ocean as OceanFile, Spectrum};
use formats::scene::Shape;
use glam::Mat4;
use runtime::{Camera, Renderer, headless, ocean};

use crate::common::{self, Item, material};

const VIEW: &str = "0,12,0,0,-25";

fn settings(fft_size: u32) -> runtime::RenderSettings {
    let mut settings = runtime::RenderSettings::default();
    settings.ocean.fft_size = fft_size;
    // The surface's grid is not what these tests are about: keep it small for the software rasteriser.
    settings.ocean.grid_quads = 64;
    settings
}

/// A renderer of `pack` that has drawn one frame at `time_s`.
fn rendered(
    pack: &runtime::Pack<memmap2::Mmap>,
    settings: runtime::RenderSettings,
    time_s: f64,
    size: (u32, u32),
) -> (Renderer, headless::Frame) {
    let gpu = common::gpu().expect("checked by the caller");
    let mut renderer = Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, size).unwrap();
    renderer.set_time(time_s);
    let frame = headless::render(gpu, &mut renderer, &Camera::parse(VIEW).unwrap(), 1);
    assert_eq!(
        frame.first_non_finite(),
        None,
        "non-finite HDR (x, y, channel)"
    );
    (renderer, frame)
}

/// The times the report measures the FFT at: early, and late in the hour the phases wrap at, where
/// `w t` is about 1e5 rad and an f32 product of the two would be off by 0.01 rad.
const FFT_TIMES_S: [f64; 3] = [1.7, 600.0, 3599.0];

#[test]
fn gpu_fft_matches_the_f64_dft() {
    if common::gpu().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let file = OceanFile::default();
    let pack = common::ocean_pack(dir.path(), Some(common::plain_sky()), file.clone());
    for t in FFT_TIMES_S {
        for n in [16u32, 64, 256] {
            let (renderer, _) = rendered(&pack, settings(n), t, (32, 18));
            let simulated = renderer.ocean.as_ref().expect("the pack has an ocean");
            let fields = simulated.read_fields(common::gpu().unwrap());
            let n = n as usize;
            for cascade in 0..simulated.cascades.len() {
                let modes =
                    ocean::uploaded_modes(&file, cascade, &simulated.cascades[cascade], n as u32);
                let (reference, _) = reference::ocean::fields(&modes, n, t, file.choppiness);
                for (f, name) in reference::ocean::FIELDS.iter().enumerate() {
                    let error = reference::ocean::relative_l2(
                        ocean::field(&fields, n, cascade, f),
                        reference.iter().map(|r| r[f]),
                    );
                    eprintln!("t {t} s N {n} cascade {cascade} {name}: relative L2 {error:.2e}");
                    // The report's figure is 1.5e-6 at worst (lavapipe), at every time.
                    assert!(
                        error <= 2e-6,
                        "t {t} s N {n} cascade {cascade} {name}: relative L2 {error:.3e} > 2e-6"
                    );
                }
            }
        }
    }
}

#[test]
fn the_simulated_sea_has_the_height_of_its_spectrum() {
    if common::gpu().is_none() {
        return;
    }
    // One cascade 1024 m across (about 17 peak wavelengths of this sea), N = 512.
    let dir = tempfile::tempdir().unwrap();
    let file = OceanFile {
        patch_sizes_m: vec![1024.0],
        ..OceanFile::default()
    };
    let pack = common::ocean_pack(dir.path(), Some(common::plain_sky()), file.clone());
    let n = 512;
    let (renderer, _) = rendered(&pack, settings(n), 3.0, (32, 18));
    let simulated = renderer.ocean.as_ref().unwrap();
    let fields = simulated.read_fields(common::gpu().unwrap());
    let heights = ocean::field(&fields, n as usize, 0, 1);
    let mean = heights.iter().sum::<f64>() / heights.len() as f64;
    let variance = heights.iter().map(|h| (h - mean).powi(2)).sum::<f64>() / heights.len() as f64;
    let hs = 4.0 * variance.sqrt();
    let expected = 4.0 * physics::band_variance(&file, &simulated.cascades[0], n, 4).sqrt();
    let error = hs / expected - 1.0;
    eprintln!("Hs simulated {hs:.4} m, from the spectrum {expected:.4} m: {error:+.4}");
    assert!(error.abs() < 0.05, "Hs {hs} m against {expected} m");
    assert!(mean.abs() < 1e-3 * hs, "mean level {mean} m");
}

#[test]
fn calm_and_storm_stay_finite_at_every_fft_size() {
    if common::gpu().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let calm = common::ocean_pack(
        dir.path(),
        Some(common::plain_sky()),
        OceanFile {
            wind_speed_ms: 0.0,
            ..OceanFile::default()
        },
    );
    let (renderer, _) = rendered(&calm, settings(64), 5.0, (64, 36));
    let fields = renderer
        .ocean
        .as_ref()
        .unwrap()
        .read_fields(common::gpu().unwrap());
    assert!(
        fields.iter().flatten().all(|&v| v == 0.0),
        "wind 0 leaves a flat sea"
    );

    // Every FFT size under the schema's strongest wind (60 m/s); the other spectra at one size.
    let storm = |spectrum| {
        common::ocean_pack(
            dir.path(),
            Some(common::plain_sky()),
            OceanFile {
                spectrum,
                wind_speed_ms: 60.0,
                choppiness: 2.0,
                ..OceanFile::default()
            },
        )
    };
    let cases = [16, 32, 64, 128, 256, 512]
        .map(|n| (storm(OceanFile::default().spectrum), n))
        .into_iter()
        .chain([
            (storm(Spectrum::Phillips { amplitude: 1.75e-3 }), 64),
            (storm(Spectrum::PiersonMoskowitz), 64),
        ]);
    let gpu = common::gpu().unwrap();
    for (pack, n) in cases {
        if n == 64 {
            // Under the water looking up, and from space.
            for view in [
                ("under water", "0,-3,0,0,30"),
                ("space", "0,100000,0,0,-30"),
            ] {
                common::render_finite(gpu, &pack, settings(n), view, (64, 36));
            }
        }
        let (renderer, _) = rendered(&pack, settings(n), 1e5, (64, 36));
        let fields = renderer
            .ocean
            .as_ref()
            .unwrap()
            .read_fields(common::gpu().unwrap());
        let spectrum = pack.manifest().ocean.as_ref().unwrap().spectrum;
        assert!(
            fields.iter().flatten().all(|v| v.is_finite()),
            "{spectrum:?} N {n}: a non-finite field"
        );
    }
}

#[test]
fn folds_keep_sound_normals_and_foam_marks_compression() {
    if common::gpu().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    // No sky: its aerial perspective would lie over the debug view's values.
    let pack = common::ocean_pack(
        dir.path(),
        None,
        OceanFile {
            wind_speed_ms: 25.0,
            choppiness: 2.5,
            ..OceanFile::default()
        },
    );
    let mut settings = settings(128);
    settings.ocean.debug_jacobian = true;
    let size = (128, 72);
    let (_, frame) = rendered(&pack, settings, 2.0, size);
    let (mut water, mut compressed, mut folded) = (0, 0, 0);
    for (i, px) in frame.hdr.iter().enumerate() {
        let (x, y) = (i as u32 % size.0, i as u32 / size.0);
        // The debug view marks the sea's pixels with alpha 2.
        if px[3] != 2.0 {
            continue;
        }
        let [foam, jacobian, normal, _] = *px;
        water += 1;
        assert!(
            (normal - 1.0).abs() < 2e-3,
            "pixel ({x}, {y}): normal length {normal}"
        );
        if jacobian < 0.95 {
            compressed += 1;
            assert!(foam > 0.0, "pixel ({x}, {y}): J {jacobian} but no foam");
        } else if jacobian >= 1.0 {
            assert_eq!(foam, 0.0, "pixel ({x}, {y}): J {jacobian} with foam {foam}");
        }
        if jacobian < 0.0 {
            folded += 1;
        }
    }
    eprintln!("{water} sea pixels, {compressed} compressed, {folded} folded");
    assert!(water > 2000, "only {water} sea pixels");
    assert!(
        compressed > water / 10,
        "{compressed} compressed of {water}"
    );
    assert!(folded > 0, "a storm at choppiness 2.5 folds somewhere");
}

#[test]
fn only_a_pack_with_an_ocean_simulates_one() {
    if common::gpu().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let gpu = common::gpu().unwrap();
    let make = |pack: &runtime::Pack<memmap2::Mmap>, settings| {
        Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, (32, 18)).unwrap()
    };
    let with = common::ocean_pack(dir.path(), Some(common::plain_sky()), OceanFile::default());
    let renderer = make(&with, settings(64));
    assert!(renderer.features().contains(&"ocean"));
    let bytes = renderer.ocean.as_ref().unwrap().gpu_bytes;
    assert!(bytes > 64 * 64 * 16, "{bytes} bytes");

    let mut off = settings(64);
    off.ocean.enabled = false;
    let renderer = make(&with, off);
    assert!(!renderer.features().contains(&"ocean") && renderer.ocean.is_none());

    let sphere = Item::new(Shape::Sphere, Mat4::IDENTITY, material(0.5, 0.0, 0.5));
    let without =
        common::build_pack_with_sky(dir.path(), &[sphere], &[], Some(common::plain_sky()));
    let renderer = make(&without, settings(64));
    assert!(!renderer.features().contains(&"ocean") && renderer.ocean.is_none());
}
