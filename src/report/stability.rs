//! The `stability` section: the demo world from a sweep of views (the house, inside an object, grazing
//! the ground, above the hills, high over the sea, at the top of the atmosphere and beyond it; four
//! headings, five pitches; the sun from high noon through sunset to night) rendered in the checking
//! mode. Per view: the non-finite values every place that clamps to the HDR ceiling met (its counter,
//! `runtime::frame_data::FiniteSite`, read by the bits, before the clamp hides them), any non-finite
//! HDR value, and the pixels at the ceiling away from the sun's disk (legitimate values reach the
//! ceiling only there: the disk at noon is about 7.5e4 after exposure).

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use glam::Vec3;
use runtime::frame_data::FiniteSite;
use runtime::{Camera, RenderSettings, Renderer, headless};

use crate::Row;
use crate::output::Section;

/// Where the sweep stands (metres, the demo's frame).
const POSITIONS: [(&str, [f64; 3]); 6] = [
    ("house", [0.0, 1.7, 6.0]),
    ("inside the gold sphere", [2.5, 1.0, 0.0]),
    ("grazing the ground", [0.0, 0.02, 6.0]),
    ("above the hills", [0.0, 300.0, 300.0]),
    ("over the sea", [0.0, 25_000.0, 0.0]),
    ("beyond the atmosphere", [0.0, 400_000.0, 0.0]),
];
const HEADINGS_DEG: [f32; 4] = [0.0, 90.0, 180.0, 270.0];
const PITCHES_DEG: [f32; 5] = [-89.0, -30.0, 0.0, 30.0, 89.0];
/// The sun's elevation, taken in turn view after view.
const SUN_ELEVATIONS_DEG: [f32; 5] = [60.0, 5.0, 0.0, -0.27, -18.0];
/// The HDR target's ceiling (`HDR_MAX` in `shaders/common/frame.wgsl`, exact in f16).
const CEILING: f32 = 64000.0;
/// The sun's angular radius, degrees (the atmosphere's default).
const SUN_RADIUS_DEG: f32 = 0.27;

/// What one view showed.
struct Seen {
    non_finite: Vec<(FiniteSite, u32)>,
    hdr_non_finite: usize,
    ceiling_off_sun: usize,
}

/// The unit world-space direction of pixel (`x`, `y`)'s centre.
fn pixel_ray(camera: &Camera, size: (u32, u32), x: u32, y: u32) -> Vec3 {
    let aspect = size.0 as f32 / size.1 as f32;
    let half = (camera.fov_y.to_radians() / 2.0).tan();
    let ndc_x = (x as f32 + 0.5) / size.0 as f32 * 2.0 - 1.0;
    let ndc_y = 1.0 - (y as f32 + 0.5) / size.1 as f32 * 2.0;
    let view = Vec3::new(ndc_x * half * aspect, ndc_y * half, -1.0);
    camera.world_from_view().transform_vector3(view).normalize()
}

fn look(renderer: &mut Renderer, gpu: &runtime::Gpu, camera: &Camera, sun: Vec3) -> Seen {
    let frame = headless::render(gpu, renderer, camera, 1);
    let size = (frame.width, frame.height);
    // A pixel's footprint, so a pixel the disk only partly covers counts as the disk's.
    let pixel_deg = camera.fov_y / size.1 as f32 * std::f32::consts::SQRT_2;
    let cos_disk = (SUN_RADIUS_DEG + pixel_deg).to_radians().cos();
    let mut ceiling_off_sun = 0;
    let mut hdr_non_finite = 0;
    for (i, px) in frame.hdr.iter().enumerate() {
        let rgb = &px[..3];
        if rgb.iter().any(|v| !v.is_finite()) {
            hdr_non_finite += 1;
            continue;
        }
        if rgb.iter().any(|&v| v >= CEILING) {
            let (x, y) = (i as u32 % size.0, i as u32 / size.0);
            if pixel_ray(camera, size, x, y).dot(sun) < cos_disk {
                ceiling_off_sun += 1;
            }
        }
    }
    Seen {
        non_finite: frame.stats.non_finite_sites(),
        hdr_non_finite,
        ceiling_off_sun,
    }
}

pub fn measure(gpu: &runtime::Gpu, scratch: &Path, quick: bool) -> Result<Section> {
    let pack = crate::demo_pack(scratch).context("the demo for the stability sweep")?;
    let size = if quick { (32, 18) } else { (96, 54) };
    let settings = RenderSettings {
        check_finite: true,
        ..RenderSettings::default()
    };
    let mut renderer = Renderer::new(gpu, &pack, settings, headless::OUTPUT_FORMAT, size)?;
    let (mut views, mut non_finite, mut hdr_non_finite, mut ceiling) = (0, 0u64, 0, 0);
    let mut by_site = vec![0u64; FiniteSite::ALL.len()];
    let mut failing = Vec::new();
    let mut worst_ceiling = (0, String::new());
    let start = Instant::now();
    for (place, position) in POSITIONS {
        for yaw in HEADINGS_DEG {
            for pitch in PITCHES_DEG {
                let elevation_deg = SUN_ELEVATIONS_DEG[views % SUN_ELEVATIONS_DEG.len()];
                let sun = formats::time_of_day::SunAngles {
                    elevation_deg,
                    azimuth_deg: 180.0,
                };
                renderer.set_sun(sun);
                let camera = Camera {
                    position: position.into(),
                    yaw,
                    pitch,
                    ..Camera::default()
                };
                let seen = look(&mut renderer, gpu, &camera, sun.toward_sun());
                views += 1;
                let name = format!("{place}, heading {yaw}, pitch {pitch}, sun at {elevation_deg}");
                for &(site, count) in &seen.non_finite {
                    by_site[site.index() as usize] += u64::from(count);
                    non_finite += u64::from(count);
                }
                if !seen.non_finite.is_empty() || seen.hdr_non_finite > 0 {
                    failing.push(name.clone());
                }
                hdr_non_finite += seen.hdr_non_finite;
                ceiling += seen.ceiling_off_sun;
                if seen.ceiling_off_sun > worst_ceiling.0 {
                    worst_ceiling = (seen.ceiling_off_sun, name);
                }
            }
        }
    }
    let ms_per_view = start.elapsed().as_secs_f64() * 1e3 / views as f64;
    eprintln!(
        "stability: {views} views, {non_finite} non-finite values met, {hdr_non_finite} non-finite \
         HDR pixels, {ceiling} pixels at the ceiling off the sun, {ms_per_view:.0} ms a view"
    );
    let sites: serde_json::Map<String, serde_json::Value> = FiniteSite::ALL
        .iter()
        .map(|s| (s.label().to_owned(), by_site[s.index() as usize].into()))
        .collect();
    let details = serde_json::json!({
        "views": views, "size": [size.0, size.1], "by_site": sites,
        "hdr_non_finite_pixels": hdr_non_finite, "failing_views": failing,
    });
    let pixels = views as f64 * f64::from(size.0) * f64::from(size.1);
    let rows = vec![
        Row {
            technique: "stability",
            setting: "default".into(),
            gpu_ms: None,
            cpu_ms: ms_per_view,
            error: (non_finite + hdr_non_finite as u64) as f64,
            metric: "non_finite",
            reference:
                "the counters of every place that clamps to the HDR ceiling, read by the bits"
                    .into(),
            details,
        },
        Row {
            technique: "stability",
            setting: "ceiling off the sun".into(),
            gpu_ms: None,
            cpu_ms: ms_per_view,
            error: ceiling as f64 / pixels,
            metric: "ceiling_fraction",
            reference: "pixels at the HDR ceiling farther from the sun than its disk and a pixel"
                .into(),
            details: serde_json::json!({
                "pixels": ceiling, "of": pixels, "worst_view": worst_ceiling.1,
                "worst_view_pixels": worst_ceiling.0,
            }),
        },
    ];
    let intro = format!(
        "The demo world from {views} views at {}x{} in the checking mode \
         (`RenderSettings::check_finite`): {} positions (the house, inside the gold sphere, grazing \
         the ground, above the hills, 25 km over the sea, 400 km up), headings {HEADINGS_DEG:?}, \
         pitches {PITCHES_DEG:?}, the sun's elevation taken in turn from {SUN_ELEVATIONS_DEG:?} \
         degrees. `non_finite`: the NaNs and infinities every place that clamps to the HDR ceiling \
         met (one counter each, read by the bits before the clamp, which would turn a NaN into the \
         ceiling and hide it from the frame) plus any non-finite HDR pixel; its details list them by \
         place. The tests show the counters see a NaN made at each place, in frames whose HDR values \
         are all finite. `ceiling_fraction`: the share of pixels at the ceiling ({CEILING}) farther \
         from the sun than its disk and a pixel (a frame's only legitimate values there). The \
         reference shares nothing with the techniques: it is a count.",
        size.0,
        size.1,
        POSITIONS.len()
    );
    Ok(Section {
        technique: "stability",
        title: "Stability: no NaN, no infinity, no ceiling off the sun",
        intro,
        shares: "Nothing: it is a count of what the checks saw.",
        rows,
        tables: Vec::new(),
    })
}
