//! Golden images: views of the demo pack compared with committed references (`tests/golden/*.png`)
//! using NVIDIA FLIP. On a mismatch the actual frame and the FLIP error map are written next to the test
//! output and their paths are printed. `UPDATE_GOLDEN=1` rewrites the references (look at them before
//! committing).

use std::path::{Path, PathBuf};

use runtime::RenderSettings;
use runtime::shadows::ShadowDebug;

use crate::common;

/// The settings of the golden views (`GOLDEN_EV100` overrides the exposure, to see the test fail).
fn settings() -> RenderSettings {
    let ev = std::env::var("GOLDEN_EV100")
        .ok()
        .and_then(|v| v.parse().ok());
    RenderSettings {
        exposure_ev100: ev.unwrap_or(RenderSettings::default().exposure_ev100),
        check_finite: true,
        ..RenderSettings::default()
    }
}

pub const SIZE: (u32, u32) = (256, 144);

/// The views: name and "x,y,z,yaw,pitch".
pub const VIEWS: [(&str, &str); 5] = [
    ("overview", "-1,2.2,7,10,-12"),
    ("gold_sphere", "4.5,1.6,2.5,38.7,-9.6"),
    ("lamp_side", "-5,2,2,-50.2,-17.7"),
    ("top_down", "0,9,1.5,0,-80"),
    ("house_door", "-4.2,1.7,-2.0,60,-10"),
];

/// Sky views: name, camera, the sun's "elevation, azimuth" (over the demo's own time of day) and the
/// exposure change, EV (the night needs 18.5 EV more than the day).
pub const SKY_VIEWS: [(&str, &str, [f32; 2], f32); 4] = [
    ("sky_noon", "-1,2.2,7,10,-5", [65.0, 200.0], 0.0),
    ("sky_sunset", "0,400,0,160,3", [1.5, 160.0], 0.0),
    ("sky_night_stars", "0,1.7,5,180,25", [-18.0, 180.0], -18.5),
    ("sky_from_100km", "0,100000,0,0,-25", [30.0, 90.0], 0.0),
];

/// Terrain views, as the sky views: the meadow beside the house close up (grass), and the hills from
/// 400 m under a low sun (their shadows on each other, LOD into the distance).
pub const TERRAIN_VIEWS: [(&str, &str, [f32; 2], f32); 2] = [
    ("terrain_grass_close", "6,0.9,12,150,-6", [35.0, 200.0], 0.0),
    (
        "terrain_wide_shadows",
        "0,400,0,160,-15",
        [15.0, 120.0],
        0.0,
    ),
];

/// Shadow views: as the sky views, with a shadow debug view. The sun low over the objects (cascades
/// and PCSS), the same with each cascade tinted, and the night lit by the lamps (point and spot maps).
pub const SHADOW_VIEWS: [(&str, &str, [f32; 2], f32, ShadowDebug); 3] = [
    (
        "shadows_sun_low",
        "2.5,2.5,6,20,-18",
        [20.0, 300.0],
        0.0,
        ShadowDebug::Off,
    ),
    (
        "shadows_cascades",
        "-1,6,12,0,-25",
        [40.0, 150.0],
        0.0,
        ShadowDebug::Cascades,
    ),
    (
        "shadows_lamps_night",
        "-5,2,2,-50.2,-17.7",
        [-18.0, 180.0],
        -12.5,
        ShadowDebug::Off,
    ),
];

/// Ocean views of a shore built in code (`common::ocean_pack`): name, camera, the sun's "elevation,
/// azimuth", the wind (m/s at 10 m) and the choppiness. A calm and a rough sea at noon over the shallows,
/// the column and the sea floor rising out of the water; the sun's glint on the sea at sunset.
pub const OCEAN_VIEWS: [(&str, &str, [f32; 2], f64, f64); 3] = [
    ("ocean_calm_noon", "0,4,12,0,-12", [65.0, 200.0], 3.0, 1.0),
    ("ocean_rough_noon", "0,4,12,0,-12", [65.0, 200.0], 16.0, 1.3),
    ("ocean_sunset_glint", "0,6,12,0,-3", [3.0, 0.0], 7.0, 1.0),
];

/// Mean FLIP error allowed against a reference. Identical renders give 0; a different software
/// rasteriser or encoder build moves a few edge pixels (a few thousandths), a broken feature far more.
const FLIP_MEAN_MAX: f32 = 0.01;

fn references() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn failures_dir() -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join("golden")
}

fn rgb(rgba: &[u8]) -> Vec<u8> {
    rgba.chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect()
}

/// Mean FLIP error of `test` against `reference` (both RGB8), and the error map in the magma palette.
fn flip(reference: &[u8], test: &[u8], (width, height): (u32, u32)) -> (f32, Vec<u8>) {
    let reference = nv_flip::FlipImageRgb8::with_data(width, height, reference);
    let test = nv_flip::FlipImageRgb8::with_data(width, height, test);
    let error = nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mean = nv_flip::FlipPool::from_image(&error).mean();
    (mean, error.apply_color_lut(&nv_flip::magma_lut()).to_vec())
}

fn save_rgb(path: &Path, (width, height): (u32, u32), rgb: Vec<u8>) {
    image::RgbImage::from_raw(width, height, rgb)
        .unwrap()
        .save(path)
        .unwrap_or_else(|e| panic!("writing {}: {e}", path.display()));
}

#[test]
fn demo_views_match_their_references() {
    let Some(gpu) = common::gpu() else { return };
    let pack = common::demo_pack();
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    let mut failures = Vec::new();
    let views = VIEWS
        .iter()
        .map(|&(name, camera)| (name, camera, None, 0.0, ShadowDebug::Off));
    let sky_views = SKY_VIEWS.iter().chain(&TERRAIN_VIEWS).map(
        |&(name, camera, [elevation_deg, azimuth_deg], ev)| {
            let sun = formats::time_of_day::SunAngles {
                elevation_deg,
                azimuth_deg,
            };
            (name, camera, Some(sun), ev, ShadowDebug::Off)
        },
    );
    let shadow_views =
        SHADOW_VIEWS
            .iter()
            .map(|&(name, camera, [elevation_deg, azimuth_deg], ev, debug)| {
                let sun = formats::time_of_day::SunAngles {
                    elevation_deg,
                    azimuth_deg,
                };
                (name, camera, Some(sun), ev, debug)
            });
    for (name, camera, sun, ev, debug) in views.chain(sky_views).chain(shadow_views) {
        let base = settings();
        let mut settings = RenderSettings {
            sun,
            exposure_ev100: base.exposure_ev100 + ev,
            ..base
        };
        settings.shadows.debug = debug;
        let frame = common::render_finite(gpu, &pack, settings, (name, camera), SIZE);
        compare(name, &frame, update, &mut failures);
    }
    assert!(
        failures.is_empty(),
        "golden images differ:\n{}",
        failures.join("\n")
    );
}

/// Every camera the demo names (the README's gallery), at its own time of day and exposure:
/// `camera_<name>.png`. Frames as the gallery renders them, a few so the clouds' history settles.
#[test]
fn demo_cameras_match_their_references() {
    let Some(gpu) = common::gpu() else { return };
    let pack = common::demo_pack();
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    let mut failures = Vec::new();
    let format = runtime::headless::OUTPUT_FORMAT;
    let mut renderer = runtime::Renderer::new(gpu, &pack, settings(), format, SIZE).unwrap();
    for named in &pack.manifest().cameras {
        let camera = runtime::Camera::named(&pack, &named.name).unwrap();
        renderer.set_shot(gpu, runtime::Shot::of(named));
        let frame = runtime::headless::render(gpu, &mut renderer, &camera, 4);
        if let Some(what) = frame.non_finite() {
            panic!("camera {}: non-finite values: {what}", named.name);
        }
        let name = format!("camera_{}", named.name.to_ascii_lowercase());
        compare(&name, &frame, update, &mut failures);
    }
    assert!(
        failures.is_empty(),
        "golden images differ:\n{}",
        failures.join("\n")
    );
}

/// Compares `frame` with the reference `name` (or rewrites it with `update`), adding a line to
/// `failures` when they differ.
fn compare(name: &str, frame: &runtime::headless::Frame, update: bool, failures: &mut Vec<String>) {
    let actual = rgb(&frame.rgba8);
    let reference_path = references().join(format!("{name}.png"));
    if update {
        std::fs::create_dir_all(references()).unwrap();
        save_rgb(&reference_path, SIZE, actual);
        eprintln!("wrote {}", reference_path.display());
        return;
    }
    let reference = image::open(&reference_path)
        .unwrap_or_else(|e| {
            panic!(
                "reading {} (UPDATE_GOLDEN=1 writes it): {e}",
                reference_path.display()
            )
        })
        .to_rgb8();
    assert_eq!(
        reference.dimensions(),
        SIZE,
        "{}: wrong size",
        reference_path.display()
    );
    let (mean, diff) = flip(reference.as_raw(), &actual, SIZE);
    eprintln!("{name}: FLIP mean {mean:.5}");
    if mean > FLIP_MEAN_MAX {
        std::fs::create_dir_all(failures_dir()).unwrap();
        let actual_path = failures_dir().join(format!("{name}-actual.png"));
        let diff_path = failures_dir().join(format!("{name}-diff.png"));
        save_rgb(&actual_path, SIZE, actual);
        save_rgb(&diff_path, SIZE, diff);
        failures.push(format!(
            "{name}: FLIP mean {mean:.4} > {FLIP_MEAN_MAX} (see {} and {})",
            actual_path.display(),
            diff_path.display()
        ));
    }
}

#[test]
fn ocean_views_match_their_references() {
    let Some(gpu) = common::gpu() else { return };
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    let dir = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    for (name, camera, [elevation_deg, azimuth_deg], wind, choppiness) in OCEAN_VIEWS {
        let ocean = formats::ocean::Ocean {
            wind_speed_ms: wind,
            choppiness,
            ..formats::ocean::Ocean::default()
        };
        let pack = common::ocean_pack(dir.path(), Some(common::plain_sky()), ocean);
        let settings = RenderSettings {
            sun: Some(formats::time_of_day::SunAngles {
                elevation_deg,
                azimuth_deg,
            }),
            ..settings()
        };
        let frame = common::render_finite(gpu, &pack, settings, (name, camera), SIZE);
        compare(name, &frame, update, &mut failures);
    }
    assert!(
        failures.is_empty(),
        "golden images differ:\n{}",
        failures.join("\n")
    );
}

/// Cloud views: (name, camera, sun [elevation, azimuth], coverage, cloud type). Each renders
/// `CLOUD_FRAMES` frames of a still camera, so the temporal resolve has converged.
pub const CLOUD_VIEWS: [(&str, &str, [f32; 2], f64, f64); 3] = [
    (
        "clouds_cumulus_noon",
        "0,20,0,20,25",
        [65.0, 200.0],
        0.5,
        0.6,
    ),
    ("clouds_overcast", "0,20,0,20,10", [50.0, 200.0], 1.0, 0.2),
    (
        "clouds_sunset_above",
        "0,6500,0,160,-6",
        [2.0, 160.0],
        0.5,
        0.6,
    ),
];
const CLOUD_FRAMES: u32 = 8;

#[test]
fn cloud_views_match_their_references() {
    let Some(gpu) = common::gpu() else { return };
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    let dir = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    for (name, camera, [elevation_deg, azimuth_deg], coverage, cloud_type) in CLOUD_VIEWS {
        let clouds = formats::clouds::Clouds {
            coverage,
            cloud_type,
            ..crate::clouds::test_clouds()
        };
        let pack = crate::clouds::scene(dir.path(), clouds);
        let settings = RenderSettings {
            sun: Some(formats::time_of_day::SunAngles {
                elevation_deg,
                azimuth_deg,
            }),
            ..settings()
        };
        let mut renderer =
            runtime::Renderer::new(gpu, &pack, settings, runtime::headless::OUTPUT_FORMAT, SIZE)
                .unwrap();
        let view = runtime::Camera::parse(camera).unwrap();
        let frame = runtime::headless::render(gpu, &mut renderer, &view, CLOUD_FRAMES);
        assert_eq!(frame.non_finite(), None, "{name}: non-finite values");
        compare(name, &frame, update, &mut failures);
    }
    assert!(
        failures.is_empty(),
        "golden images differ:\n{}",
        failures.join("\n")
    );
}

/// The wall box (`bake::shapes::WallBox`: a white floor, a red wall, the sun 20 degrees up on the wall)
/// looking into the corner from 2 m, with the bounce light on and off: (name, bounce). A dim ambient
/// (a tenth of the default) leaves the bounce in view.
pub const BOUNCE_VIEWS: [(&str, bool); 2] = [("rsm_box_on", true), ("rsm_box_off", false)];

#[test]
fn bounce_views_match_their_references() {
    let Some(gpu) = common::gpu() else { return };
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("wall-box.pack");
    let scene = bake::shapes::WallBox {
        sun_elevation_deg: 20.0,
        ..Default::default()
    };
    scene.write(&path).unwrap();
    let pack = runtime::Pack::open(&path).unwrap();
    let mut failures = Vec::new();
    let mut frames = Vec::new();
    for (name, bounce) in BOUNCE_VIEWS {
        let mut settings = settings();
        settings.rsm.enabled = bounce;
        settings.ambient = runtime::settings::Ambient::Uniform(
            runtime::settings::DEFAULT_AMBIENT_NITS.map(|c| 0.1 * c),
        );
        let frame = common::render_finite(gpu, &pack, settings, (name, "0,1.3,1.2,-110,-22"), SIZE);
        compare(name, &frame, update, &mut failures);
        frames.push(rgb(&frame.rgba8));
    }
    // The two differ by more than a golden tolerates: a lost bounce fails `rsm_box_on`.
    let (apart, _) = flip(&frames[1], &frames[0], SIZE);
    assert!(apart > FLIP_MEAN_MAX, "on and off only {apart:.4} apart");
    assert!(
        failures.is_empty(),
        "golden images differ:\n{}",
        failures.join("\n")
    );
}
