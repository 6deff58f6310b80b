//! The cloud layer: its GPU march against the f64 reference march, every extreme of camera, sun and
//! coverage kept finite, the temporal resolve's convergence and its absence of trails, and what a pack
//! without clouds allocates.

use formats::clouds::Clouds as CloudsFile;
use formats::scene::Shape;
use glam::{DVec3, Mat4, Vec3};
use runtime::clouds::{self, CloudSettings, MeasureLight};
use runtime::{Camera, RenderSettings, Renderer, headless};

use crate::common::{self, Item, material};

/// The planet radius the renderer gives the clouds (the sky's Earth).
const PLANET_RADIUS_M: f64 = 6_360_000.0;

/// Settings of a test pack's cloud layer: the defaults with a 64^3 shape volume (baking the 128^3 one
/// is most of a debug build's bake).
pub fn test_clouds() -> CloudsFile {
    CloudsFile {
        shape_size: 64,
        ..CloudsFile::default()
    }
}

#[test]
fn march_transmittance_matches_the_f64_reference() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let file = CloudsFile::default();
    let pack = common::clouds_pack(dir.path(), Some(common::plain_sky()), file.clone());
    let layer = pack.manifest().clouds.as_ref().unwrap();
    let noise = pack.cloud_noise(layer).unwrap();
    let settings = CloudSettings::default();
    let model = clouds::LayerModel {
        file: file.clone(),
        settings,
        planet_radius_m: PLANET_RADIUS_M,
    };
    let dark = MeasureLight {
        to_sun: Vec3::Y,
        sun_illuminance: Vec3::ZERO,
        ambient: Vec3::ZERO,
    };
    let (time_s, xz) = (40.0, [1234.0, -777.0]);
    let mut errors = Vec::new();
    let mut cloudy = 0;
    let mut worst = (0.0, String::new());
    for (name, altitude, lo, hi) in reference::clouds::VANTAGES {
        let camera = DVec3::new(xz[0], altitude, xz[1]);
        let rays = reference::clouds::directions(48, lo, hi);
        let packed: Vec<[f32; 4]> = rays
            .iter()
            .map(|d| [d.x as f32, d.y as f32, d.z as f32, 1e7])
            .collect();
        let gpu_result = clouds::measure(gpu, &model, &noise, camera, time_s, &dark, &packed);
        let field = common::reference_field(&file, &noise, camera, time_s);
        for (ray, got) in rays.iter().zip(&gpu_result) {
            let reference = field.march(
                *ray,
                f64::INFINITY,
                f64::from(settings.max_distance_m),
                &reference::clouds::Light {
                    to_sun: DVec3::Y,
                    sun_illuminance: DVec3::ZERO,
                    ambient: DVec3::ZERO,
                },
                (f64::from(settings.light_distance_m), 64),
                4096,
            );
            let error = (f64::from(got[3]) - reference.transmittance).abs();
            if reference.transmittance < 0.99 {
                cloudy += 1;
            }
            if error > worst.0 {
                worst = (
                    error,
                    format!(
                        "{name} {ray}: GPU {} reference {}",
                        got[3], reference.transmittance
                    ),
                );
            }
            errors.push(error);
        }
        let from = &errors[errors.len() - rays.len()..];
        eprintln!(
            "{name}: mean |error| {:.4}",
            from.iter().sum::<f64>() / from.len() as f64
        );
    }
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    eprintln!(
        "transmittance: mean |error| {mean:.4} over {} rays ({cloudy} through cloud), max {:.4}",
        errors.len(),
        errors.iter().cloned().fold(0.0, f64::max)
    );
    eprintln!("worst: {}", worst.1);
    let mut sorted = errors.clone();
    sorted.sort_by(f64::total_cmp);
    eprintln!("largest: {:?}", &sorted[sorted.len() - 10..]);
    assert!(worst.0 < 0.25, "worst ray: {}", worst.1);
    assert!(cloudy > errors.len() / 4, "only {cloudy} rays meet a cloud");
    // 1.5 times the 0.70% measured here (the README's figure; 0.79% before an early-stopped ray
    // counted as opaque).
    assert!(mean < 0.0105, "mean |transmittance error| {mean}");
}

/// A sunlit ground 40 km across under the sky and `clouds`.
pub fn scene(dir: &std::path::Path, clouds: CloudsFile) -> runtime::Pack<memmap2::Mmap> {
    let ground = Item::new(
        Shape::Plane,
        Mat4::from_scale(Vec3::splat(40_000.0)),
        material(0.3, 0.0, 0.9),
    );
    common::clouds_pack_with(dir, &[ground], Some(common::plain_sky()), clouds)
}

fn sun(elevation_deg: f32, azimuth_deg: f32) -> Option<formats::time_of_day::SunAngles> {
    Some(formats::time_of_day::SunAngles {
        elevation_deg,
        azimuth_deg,
    })
}

#[test]
fn every_vantage_sun_and_coverage_stays_finite() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let size = (64, 36);
    for coverage in [0.0, 0.5, 1.0] {
        let pack = scene(
            dir.path(),
            CloudsFile {
                coverage,
                ..test_clouds()
            },
        );
        // One renderer per coverage, moved from vantage to vantage and sun to sun: each cut also
        // resolves against the history of a view far away.
        let mut renderer = Renderer::new(
            gpu,
            &pack,
            RenderSettings::default(),
            headless::OUTPUT_FORMAT,
            size,
        )
        .unwrap();
        for (name, view) in [
            ("below", "0,50,0,0,25"),
            ("horizon", "0,2,0,30,0"),
            ("inside", "0,2600,0,0,0"),
            ("inside down", "0,2600,0,0,-89"),
            ("above", "0,8000,0,0,-20"),
            ("straight down", "0,8000,0,0,-90"),
            ("space", "0,100000,0,0,-30"),
        ] {
            for (elevation, azimuth) in [(60.0, 200.0), (0.5, 90.0), (-12.0, 180.0)] {
                renderer.set_sun(sun(elevation, azimuth).unwrap());
                // Two frames: the second resolves against the first's history.
                let frame = headless::render(gpu, &mut renderer, &Camera::parse(view).unwrap(), 2);
                assert_eq!(
                    frame.first_non_finite(),
                    None,
                    "coverage {coverage}, {name}, sun {elevation}: non-finite HDR (x, y, channel)"
                );
            }
        }
    }
}

/// Mean absolute difference of two HDR frames' colour over the mean of the first's.
fn relative_difference(a: &[[f32; 4]], b: &[[f32; 4]]) -> (f64, f64) {
    let mut diffs: Vec<f64> = a
        .iter()
        .zip(b)
        .map(|(p, q)| (0..3).map(|c| f64::from((p[c] - q[c]).abs())).sum::<f64>() / 3.0)
        .collect();
    let level = a
        .iter()
        .map(|p| (0..3).map(|c| f64::from(p[c])).sum::<f64>() / 3.0)
        .sum::<f64>()
        / a.len() as f64;
    let mean = diffs.iter().sum::<f64>() / diffs.len() as f64;
    diffs.sort_by(f64::total_cmp);
    let p99 = diffs[diffs.len() * 99 / 100];
    (mean / level, p99 / level)
}

const TEMPORAL_SIZE: (u32, u32) = (256, 144);
/// Looking up at scattered cumulus from the ground.
const TEMPORAL_VIEW: &str = "0,20,0,20,18";

/// A renderer of `pack` at `TEMPORAL_SIZE`, the sun 40 degrees up.
fn temporal_renderer(pack: &runtime::Pack<memmap2::Mmap>) -> Renderer {
    let gpu = common::gpu().expect("checked by the caller");
    let settings = RenderSettings {
        sun: sun(40.0, 150.0),
        ..RenderSettings::default()
    };
    Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, TEMPORAL_SIZE).unwrap()
}

#[test]
fn a_static_view_converges() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let pack = scene(dir.path(), test_clouds());
    let mut renderer = temporal_renderer(&pack);
    let camera = Camera::parse(TEMPORAL_VIEW).unwrap();
    let first = headless::render(gpu, &mut renderer, &camera, 1);
    let n = headless::render(gpu, &mut renderer, &camera, 15);
    let n8 = headless::render(gpu, &mut renderer, &camera, 8);
    let (early, _) = relative_difference(&first.hdr, &n.hdr);
    let (mean, p99) = relative_difference(&n.hdr, &n8.hdr);
    eprintln!(
        "frame 1 vs 16: {early:.4}; frame 16 vs 24: mean {mean:.4}, 99th percentile {p99:.4}"
    );
    // The jittered march alone differs from the converged one; the resolve then holds still.
    assert!(mean < 0.01, "frames 16 and 24 differ by {mean} of the mean");
    assert!(p99 < 0.05, "99th percentile {p99}");
    assert!(mean < early / 2.0, "no convergence: {early} then {mean}");
}

#[test]
fn a_moving_camera_leaves_no_trails() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let pack = scene(dir.path(), test_clouds());
    let make = || temporal_renderer(&pack);
    // Turning 2 degrees a frame and climbing 20 m a frame for 16 frames.
    let mut moving = make();
    let view =
        |k: f32| Camera::parse(&format!("0,{},0,{},18", 20.0 + 20.0 * k, 20.0 + 2.0 * k)).unwrap();
    let mut last = None;
    for k in 0..16 {
        last = Some(headless::render(gpu, &mut moving, &view(k as f32), 1));
    }
    let last = last.unwrap();
    let mut still = make();
    let settled = headless::render(gpu, &mut still, &view(15.0), 16);
    let (mean, p99) = relative_difference(&settled.hdr, &last.hdr);
    let mut fresh_renderer = make();
    let fresh = headless::render(gpu, &mut fresh_renderer, &view(15.0), 1);
    let (fresh_mean, fresh_p99) = relative_difference(&settled.hdr, &fresh.hdr);
    eprintln!("fresh vs settled: mean {fresh_mean:.4}, 99th percentile {fresh_p99:.4}");
    eprintln!("moving vs settled at the same view: mean {mean:.4}, 99th percentile {p99:.4}");
    // A trail is history the camera left behind: it would put the moving frame farther from the
    // settled one than a frame with no history at all is (whose difference is the jitter's noise).
    assert!(
        mean < 0.03,
        "the moving camera's frame differs by {mean} of the mean"
    );
    // The bound has room above the measured 0.168 (octave multiple scattering brightened the dim
    // bases, where relative differences are largest); the comparison with a fresh frame below is the
    // trail's test proper.
    assert!(p99 < 0.2, "99th percentile {p99}: a trail");
    assert!(
        mean < 3.0 * fresh_mean && p99 < 2.0 * fresh_p99,
        "moving {mean} / {p99} against a fresh frame's {fresh_mean} / {fresh_p99}"
    );
}

#[test]
fn only_a_pack_with_clouds_marches_them() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let make = |pack: &runtime::Pack<memmap2::Mmap>, settings| {
        Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, (32, 18)).unwrap()
    };
    let with = scene(dir.path(), test_clouds());
    let renderer = make(&with, RenderSettings::default());
    assert!(renderer.features().contains(&"clouds"));
    let bytes = renderer.clouds.as_ref().unwrap().gpu_bytes();
    assert!(bytes > 64 * 64 * 64, "{bytes} bytes");

    let mut off = RenderSettings::default();
    off.clouds.enabled = false;
    let renderer = make(&with, off);
    assert!(!renderer.features().contains(&"clouds") && renderer.clouds.is_none());

    let sphere = Item::new(Shape::Sphere, Mat4::IDENTITY, material(0.5, 0.0, 0.5));
    let without =
        common::build_pack_with_sky(dir.path(), &[sphere], &[], Some(common::plain_sky()));
    assert!(without.manifest().clouds.is_none());
    let renderer = make(&without, RenderSettings::default());
    assert!(!renderer.features().contains(&"clouds") && renderer.clouds.is_none());
}
