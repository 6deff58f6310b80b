//! The terrain: no cracks from any view (LOD boundaries seen at grazing angles, far from the origin), the
//! LOD's screen-space error within its threshold, and extreme settings and maps that stay finite.

use runtime::terrain::measure::{self, Reference};
use runtime::terrain::{Placement, TerrainSettings};
use runtime::{Camera, RenderSettings, Renderer, headless};

use crate::common::{self, TerrainScene};

const SIZE: (u32, u32) = (256, 144);

/// The Puget Sound terrain, baked once per test binary.
fn puget_pack() -> runtime::Pack<memmap2::Mmap> {
    static BAKED: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();
    let path = BAKED.get_or_init(|| {
        let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("puget");
        let heights = common::puget_sound();
        common::terrain_pack_file(
            &dir,
            &TerrainScene {
                heights: &heights,
                spacing: 160.0,
                height_scale: 0.1,
                grass: false,
                sun_and_sky: false,
            },
        )
    });
    runtime::Pack::open(path).unwrap()
}

/// The pack's terrain placement and its samples.
fn reference_of(pack: &runtime::Pack<memmap2::Mmap>) -> (Placement, Vec<u16>) {
    let terrain = pack.manifest().terrain.as_ref().expect("a terrain");
    (
        Placement::of(terrain),
        pack.height_samples(terrain).unwrap(),
    )
}

/// Renders `camera` and returns the G-buffer depth.
fn depth_of(
    gpu: &runtime::Gpu,
    pack: &runtime::Pack<memmap2::Mmap>,
    settings: RenderSettings,
    camera: &Camera,
) -> (Vec<f32>, Renderer) {
    let mut renderer = Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, SIZE).unwrap();
    let frame = headless::render(gpu, &mut renderer, camera, 1);
    assert_eq!(frame.first_non_finite(), None, "a non-finite HDR value");
    (renderer.read_depth(gpu), renderer)
}

/// Pixels whose ray must meet the terrain but found nothing: rays going down from above every sample
/// that reach the map's lowest height inside the map (the surface is at or above it there, so the ray
/// crosses it on the way). Returns (holes, pixels checked).
fn holes(depth: &[f32], camera: &Camera, reference: &Reference<'_>, lowest: f64) -> (usize, usize) {
    let (lo, hi) = reference.extent();
    let margin = 2.0 * reference.placement.spacing_m;
    let (mut holes, mut checked) = (0, 0);
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let ray = common::pixel_ray(camera, SIZE, x, y);
            if ray.y >= -1e-3 {
                continue;
            }
            let hit = camera.position + ray * ((lowest - camera.position.y) / ray.y);
            let inside = hit.x > lo[0] + margin
                && hit.z > lo[1] + margin
                && hit.x < hi[0] - margin
                && hit.z < hi[1] - margin;
            if !inside {
                continue;
            }
            checked += 1;
            if depth[(y * SIZE.0 + x) as usize] <= 0.0 {
                holes += 1;
            }
        }
    }
    (holes, checked)
}

fn settings(terrain: TerrainSettings) -> RenderSettings {
    RenderSettings {
        terrain,
        ..common::unit_exposure(1.0)
    }
}

#[test]
fn no_cracks_from_grazing_high_and_distant_views() {
    let Some(gpu) = common::gpu() else { return };
    let pack = puget_pack();
    let (placement, samples) = reference_of(&pack);
    let reference = Reference {
        placement: &placement,
        samples: &samples,
    };
    let lowest = f64::from(*samples.iter().min().unwrap()) * 0.1;
    // The map spans about +-82 km around the origin.
    let views = [
        ("grazing, low", (0.0, 0.0), 40.0, 0.0, -4.0),
        (
            "grazing, across the sound",
            (-20_000.0, 30_000.0),
            60.0,
            135.0,
            -2.0,
        ),
        (
            "grazing, at a mountain",
            (30_000.0, -20_000.0),
            80.0,
            200.0,
            -6.0,
        ),
        (
            "steep, looking down",
            (10_000.0, 10_000.0),
            1500.0,
            45.0,
            -70.0,
        ),
        ("high, to the horizon", (0.0, 0.0), 4000.0, 300.0, -12.0),
        (
            "far from the origin",
            (75_000.0, 75_000.0),
            100.0,
            225.0,
            -8.0,
        ),
    ];
    for (name, at, above, yaw, pitch) in views {
        let camera = reference.camera_over(at, above, yaw, pitch);
        let (depth, renderer) = depth_of(gpu, &pack, settings(TerrainSettings::default()), &camera);
        let (holes, checked) = holes(&depth, &camera, &reference, lowest);
        let counts = renderer.terrain.as_ref().unwrap().read_counts(gpu);
        assert!(
            checked > (SIZE.0 * SIZE.1 / 5) as usize,
            "view {name}: only {checked} pixels must show terrain; the view misses the test"
        );
        assert_eq!(
            holes, 0,
            "view {name}: {holes} of {checked} pixels show no terrain ({counts:?})"
        );
        assert!(counts.nodes > 1, "view {name}: the root alone was drawn");
    }
}

#[test]
fn screen_error_stays_within_the_threshold() {
    let Some(gpu) = common::gpu() else { return };
    let pack = puget_pack();
    let (placement, samples) = reference_of(&pack);
    let reference = Reference {
        placement: &placement,
        samples: &samples,
    };
    for threshold in [1.0, 4.0] {
        let camera = reference.camera_over((30_000.0, -20_000.0), 300.0, 200.0, -10.0);
        let terrain = TerrainSettings {
            pixel_error: threshold,
            ..TerrainSettings::default()
        };
        let (depth, _) = depth_of(gpu, &pack, settings(terrain), &camera);
        let errors = measure::screen_errors(&depth, SIZE, &camera, &reference);
        assert!(
            errors.len() > 10_000,
            "only {} terrain pixels",
            errors.len()
        );
        let max = measure::quantile(&errors, 1.0);
        assert!(
            max <= threshold,
            "threshold {threshold} px: the largest measured error is {max} px (99th percentile {})",
            measure::quantile(&errors, 0.99)
        );
    }
}

#[test]
fn overflowing_lists_and_extreme_thresholds_leave_no_hole() {
    let Some(gpu) = common::gpu() else { return };
    let pack = puget_pack();
    let (placement, samples) = reference_of(&pack);
    let reference = Reference {
        placement: &placement,
        samples: &samples,
    };
    let camera = reference.camera_over((0.0, 0.0), 40.0, 30.0, -5.0);
    for (name, pixel_error, list_capacity) in [
        ("lists overflow", 0.01, 64),
        ("root alone", 1e9, 4096),
        ("tiny threshold", 1e-6, 4096),
    ] {
        let terrain = TerrainSettings {
            pixel_error,
            list_capacity,
            ..TerrainSettings::default()
        };
        let (depth, _) = depth_of(gpu, &pack, settings(terrain), &camera);
        // With the root alone the surface is far from the samples; only lists that overflow and tiny
        // thresholds are held to the no-hole rule (the root's patch can pass under the camera).
        if pixel_error < 1.0 {
            let (holes, checked) = holes(&depth, &camera, &reference, 0.0);
            assert_eq!(
                holes, 0,
                "{name}: {holes} of {checked} pixels show no terrain"
            );
        }
    }
}

/// Height maps at the edges of what a terrain can be: 2 x 2, flat, one full-range spike, a wall.
#[test]
fn degenerate_and_stiff_maps_render_finite() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let spike = image::ImageBuffer::from_fn(65, 65, |x, y| {
        image::Luma([if (x, y) == (32, 32) { u16::MAX } else { 0 }])
    });
    let wall = image::ImageBuffer::from_fn(40, 23, |x, _| {
        image::Luma([if x >= 20 { u16::MAX } else { 0 }])
    });
    let maps = [
        (
            "2x2",
            image::ImageBuffer::from_pixel(2, 2, image::Luma([1000u16])),
        ),
        (
            "flat",
            image::ImageBuffer::from_pixel(129, 129, image::Luma([0u16])),
        ),
        ("spike", spike),
        ("wall, odd size", wall),
    ];
    for (name, heights) in &maps {
        let pack = common::terrain_pack(
            dir.path(),
            &TerrainScene {
                heights,
                spacing: 1.0,
                height_scale: 0.01,
                grass: false,
                sun_and_sky: true,
            },
        );
        for view in [
            "0,30,60,0,-20",
            "20,0.5,20,45,0",
            "0,1000,0,0,-90",
            "-50,-5,0,90,10",
        ] {
            common::render_finite(
                gpu,
                &pack,
                RenderSettings::default(),
                (&format!("{name} {view}"), view),
                (96, 54),
            );
        }
    }
}

/// A terrain brings its passes; grass only where the terrain grows it (and the settings allow), with
/// blades generated near the camera; a pack without a terrain has neither (`features.rs`).
#[test]
fn terrain_and_grass_resources_follow_the_pack() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let meadow = image::ImageBuffer::from_fn(129, 129, |x, y| {
        image::Luma([10_000 + ((x * 7 + y * 3) % 50) as u16])
    });
    let camera = Camera::parse("0,102,0,0,-20").unwrap();
    for grass in [false, true] {
        let pack = common::terrain_pack(
            dir.path(),
            &TerrainScene {
                heights: &meadow,
                spacing: 1.0,
                height_scale: 0.01,
                grass,
                sun_and_sky: false,
            },
        );
        for enabled in [true, false] {
            let mut settings = settings(TerrainSettings::default());
            settings.grass.enabled = enabled;
            let mut renderer =
                Renderer::new(gpu, &pack, settings, headless::OUTPUT_FORMAT, SIZE).unwrap();
            let features = renderer.features();
            assert!(features.contains(&"terrain"), "{features:?}");
            assert_eq!(
                features.contains(&"grass"),
                grass && enabled,
                "grass {grass}, enabled {enabled}: {features:?}"
            );
            let frame = headless::render(gpu, &mut renderer, &camera, 1);
            assert_eq!(frame.first_non_finite(), None);
            if let Some(grass) = &renderer.grass {
                let blades = grass.read_blade_count(gpu);
                assert!(blades > 1000, "only {blades} blades near the camera");
                assert!(blades <= grass.settings().max_blades);
            }
        }
    }
}
