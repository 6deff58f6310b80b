//! The sky against the f64 reference (`reference::sky`): the radiance the renderer reads from its
//! sky-view LUT, for a quick subset of the report's sun elevations, altitudes and view directions.

use glam::{DVec3, Vec3};
use runtime::sky::{SkyLuts, SkySettings, SkyView};

use crate::common::{self, Item, material};

/// A unit vector at `elevation` above the horizon and `azimuth` (0 toward -Z, 90 toward -X).
fn direction(elevation_deg: f64, azimuth_deg: f64) -> DVec3 {
    let (e, a) = (elevation_deg.to_radians(), azimuth_deg.to_radians());
    DVec3::new(-a.sin() * e.cos(), e.sin(), -a.cos() * e.cos())
}

/// Views over the sky and below the horizon, every 45 degrees of azimuth from the sun (at azimuth 0).
fn views() -> Vec<DVec3> {
    let mut out = Vec::new();
    for elevation in [-20.0, -2.0, 1.0, 4.0, 10.0, 25.0, 50.0, 89.0] {
        for azimuth in (0..8).map(|k| k as f64 * 45.0 + 10.0) {
            out.push(direction(elevation, azimuth));
        }
    }
    out
}

/// |a - b|_1 / |b|_1 over the three channels, |b|_1 no less than `floor` (as the report measures).
fn relative(gpu: Vec3, reference: DVec3, floor: f64) -> f64 {
    let d = (gpu.as_dvec3() - reference).abs();
    (d.x + d.y + d.z) / (reference.x + reference.y + reference.z).max(floor)
}

/// Reference paths per direction (multiple scattering's standard error falls as 1/sqrt of it): at
/// twilight, looking down, 512 walks leave about 7% per direction, so twilight gets eight times as
/// many.
const PATHS: usize = 512;
const TWILIGHT_PATHS: usize = 4096;

#[test]
fn sky_radiance_matches_the_reference() {
    let Some(gpu) = crate::common::gpu() else {
        return;
    };
    let atmosphere = formats::atmosphere::Atmosphere::default();
    let reference = reference::sky::Sky::new(&atmosphere);
    let views = views();
    let directions: Vec<Vec3> = views.iter().map(|d| d.as_vec3()).collect();
    let mut worst_mean: f64 = 0.0;
    println!(
        "sun  altitude  mean_rel  max_rel  (single scattering alone vs the reference's) (ms share)"
    );
    for (sun_elevation, altitude_km) in [
        (60.0, 0.0),
        (10.0, 0.0),
        (10.0, 10.0),
        (2.0, 1.0),
        (-4.0, 1.0),
    ] {
        let sun = direction(sun_elevation, 0.0);
        let view = SkyView {
            sun_direction: sun.as_vec3(),
            altitude_km: altitude_km as f32,
        };
        let luts = SkyLuts::new(gpu, &atmosphere, SkySettings::default(), &view);
        let rendered = luts.probe(gpu, &directions);
        let single_only = SkySettings {
            multiple_scattering: false,
            ..SkySettings::default()
        };
        let single = SkyLuts::new(gpu, &atmosphere, single_only, &view).probe(gpu, &directions);
        let mut single_errors = Vec::new();
        let mut errors = Vec::new();
        let mut ms_share = 0.0;
        for (k, (&v, &l)) in views.iter().zip(&rendered).enumerate() {
            assert!(l.is_finite() && l.min_element() >= 0.0, "{v}: {l}");
            let paths = if sun_elevation < 0.0 {
                TWILIGHT_PATHS
            } else {
                PATHS
            };
            let r = reference.radiance(altitude_km, v, sun, paths, k as u64);
            // From the ground, views below the horizon meet it at once: no sky there.
            if altitude_km < 0.1 && v.y < 0.0 {
                continue;
            }
            errors.push(relative(l, r.total(), 1e-12));
            single_errors.push(relative(single[k], r.single, 1e-12));
            ms_share += r.multiple.element_sum() / r.total().element_sum().max(1e-12);
            if std::env::var_os("SKY_DETAIL").is_some() {
                println!(
                    "  view {v:.3}: gpu single {:.5} ms {:.5} | reference single {:.5} ms {:.5}",
                    single[k],
                    l - single[k],
                    r.single,
                    r.multiple
                );
            }
        }
        let mean = errors.iter().sum::<f64>() / errors.len() as f64;
        let max = errors.iter().copied().fold(0.0, f64::max);
        let single_mean = single_errors.iter().sum::<f64>() / errors.len() as f64;
        println!(
            "{sun_elevation:>4} {altitude_km:>8} {:>8.2}% {:>7.2}%  single-only {:>6.2}%  ({:.0}%)",
            100.0 * mean,
            100.0 * max,
            100.0 * single_mean,
            100.0 * ms_share / errors.len() as f64
        );
        worst_mean = worst_mean.max(mean);
        let twilight = sun_elevation < 0.0;
        // Single scattering is integrated alike on both sides: the LUT pipeline's own error. At
        // twilight the sunlit air is a thin layer far along the rays, which the sky-view LUT's 30
        // steps sample coarsely (measured 1.9%).
        let single_bound = if twilight { 0.03 } else { 0.005 };
        assert!(
            single_mean < single_bound,
            "single scattering off by {single_mean}"
        );
        // Measured at this commit: by day means 0.9 to 1.3%, maxima 2.6 to 4.2% (with the
        // reference's own Monte Carlo noise, about 1% of the total at 512 walks); Hillaire's
        // isotropic multiple scattering gave 2.7 to 4.8% and up to 14.4%. At twilight (sun 4 degrees
        // down, 4096 walks) 1.4% and 5.7%; before the twilight fixes 3.9% and 19% (the report, 8192
        // walks).
        let (mean_bound, max_bound) = (0.02, 0.10);
        assert!(
            mean < mean_bound && max < max_bound,
            "mean {mean}, max {max}"
        );
    }
    assert!(worst_mean.is_finite());
}

/// Stiff and extreme cases read back finite and non-negative: Mie g = 0.999, the sun overhead, at the
/// horizon and 18 degrees below, the observer below the ground (raised to it), on it, at the top of the
/// atmosphere and beyond, looking straight up, down and along the horizon.
#[test]
fn extreme_skies_are_finite() {
    let Some(gpu) = crate::common::gpu() else {
        return;
    };
    let directions = [
        Vec3::Y,
        Vec3::NEG_Y,
        Vec3::X,
        Vec3::NEG_Z,
        Vec3::new(0.0, 0.001, 1.0).normalize(),
    ];
    for atmosphere in [
        formats::atmosphere::Atmosphere::default(),
        formats::atmosphere::Atmosphere {
            mie_g: 0.999,
            ..Default::default()
        },
    ] {
        let first = SkyView {
            sun_direction: Vec3::Y,
            altitude_km: 0.0,
        };
        let luts = SkyLuts::new(gpu, &atmosphere, SkySettings::default(), &first);
        for sun_elevation in [90.0, 0.0, -0.27, -18.0] {
            for altitude_km in [-1.0, 0.0, 100.0, 250.0] {
                let view = SkyView {
                    sun_direction: direction(sun_elevation, 30.0).as_vec3(),
                    altitude_km,
                };
                luts.set_view(&gpu.queue, &atmosphere, &view);
                for (d, l) in directions.iter().zip(luts.probe(gpu, &directions)) {
                    assert!(
                        l.is_finite() && l.min_element() >= 0.0,
                        "g {}, sun {sun_elevation}, altitude {altitude_km}, view {d}: {l}",
                        atmosphere.mie_g
                    );
                }
            }
        }
    }
}

/// As the sun sinks to 12 degrees below the horizon the sky from the ground darkens by orders of
/// magnitude, past half floats' normal range (6e-5 of the solar irradiance): every degree darkens the
/// zenith and the few metres of air seen looking down, and neither by a thousandfold (half floats
/// held the air looking down at 0 and the zenith in steps of 6e-8 there).
#[test]
fn the_darkening_twilight_keeps_its_precision() {
    let Some(gpu) = crate::common::gpu() else {
        return;
    };
    let atmosphere = formats::atmosphere::Atmosphere::default();
    let directions = [Vec3::Y, direction(-30.0, 90.0).as_vec3()];
    let first = SkyView {
        sun_direction: Vec3::Y,
        altitude_km: 0.0,
    };
    let luts = SkyLuts::new(gpu, &atmosphere, SkySettings::default(), &first);
    let mut previous: Option<Vec<f32>> = None;
    for step in 1..=12 {
        let sun_elevation = -f64::from(step);
        luts.set_view(
            &gpu.queue,
            &atmosphere,
            &SkyView {
                sun_direction: direction(sun_elevation, 0.0).as_vec3(),
                altitude_km: 0.0,
            },
        );
        let radiance: Vec<f32> = luts
            .probe(gpu, &directions)
            .iter()
            .map(|l| l.element_sum())
            .collect();
        println!(
            "sun {sun_elevation:>4}: zenith {:.3e}, down {:.3e}",
            radiance[0], radiance[1]
        );
        if let Some(previous) = &previous {
            for (now, before) in radiance.iter().zip(previous) {
                assert!(
                    *now > 0.0 && now < before && *now > before * 1e-3,
                    "sun {sun_elevation}: {now:e} after {before:e}"
                );
            }
        }
        previous = Some(radiance);
    }
}

/// Pixels brighter than their four neighbours by more than `margin` (of 255): star points.
fn isolated_points(rgba: &[u8], (width, height): (u32, u32), margin: i32) -> usize {
    let luma = |x: u32, y: u32| {
        let i = ((y * width + x) * 4) as usize;
        rgba[i] as i32 + rgba[i + 1] as i32 + rgba[i + 2] as i32
    };
    let mut count = 0;
    for y in 1..height - 1 {
        for x in 1..width - 1 {
            let c = luma(x, y);
            let around = [
                luma(x - 1, y),
                luma(x + 1, y),
                luma(x, y - 1),
                luma(x, y + 1),
            ];
            if around.iter().all(|&n| c > n + 3 * margin) {
                count += 1;
            }
        }
    }
    count
}

/// The demo's star map shows at night and the day's sky outshines it (no blend factor decides).
#[test]
fn stars_show_only_in_the_dark() {
    let Some(gpu) = crate::common::gpu() else {
        return;
    };
    let pack = crate::common::demo_pack();
    let size = (128, 72);
    let up = runtime::Camera::parse("0,1.7,5,0,70").unwrap();
    let at = |elevation_deg: f32, ev_change: f32| {
        let settings = runtime::RenderSettings {
            sun: Some(formats::time_of_day::SunAngles {
                elevation_deg,
                azimuth_deg: 180.0,
            }),
            exposure_ev100: runtime::RenderSettings::default().exposure_ev100 + ev_change,
            ..runtime::RenderSettings::default()
        };
        let frame = crate::common::render(gpu, &pack, settings, &up, size);
        isolated_points(&frame.rgba8, size, 8)
    };
    let (day, night) = (at(40.0, 0.0), at(-18.0, -18.5));
    assert!(night >= 10, "{night} stars at night");
    assert_eq!(day, 0, "stars by day");
}

/// The demo's night sky as one sky pass alone draws it (nothing in front), seen by `camera` with the
/// sun 18 degrees down, a frame per star-map rotation (`SkyPass::set_stars` between frames, the view
/// unchanged, as a clock moves it): the HDR target's luminance in nits (exposure 1), row by row.
fn night_sky(
    gpu: &runtime::Gpu,
    pack: &runtime::Pack<runtime::Mmap>,
    rotations: &[glam::Mat3],
    camera: &runtime::Camera,
    (width, height): (u32, u32),
) -> Vec<Vec<f32>> {
    use runtime::frame_data::{FiniteSite, Frame};
    let device = &gpu.device;
    let buffer = |label, size, usage| {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage,
            mapped_at_creation: false,
        })
    };
    let storage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
    let frame_uniform = buffer("test.frame", std::mem::size_of::<Frame>() as u64, storage);
    let counters = buffer(
        "test.finite_counters",
        4 * FiniteSite::ALL.len() as u64,
        storage | wgpu::BufferUsages::COPY_SRC,
    );
    let target = |label, format, usage| {
        runtime::gpu::texture_2d(device, label, (width, height), format, usage)
            .create_view(&Default::default())
    };
    let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING;
    let depth = target("test.depth", runtime::gbuffer::DEPTH_FORMAT, attachment);
    let hdr_texture = runtime::gpu::texture_2d(
        device,
        "test.hdr",
        (width, height),
        runtime::gpu::HDR_FORMAT,
        attachment | wgpu::TextureUsages::COPY_SRC,
    );
    let hdr = hdr_texture.create_view(&Default::default());
    let view = SkyView {
        sun_direction: direction(-18.0, 180.0).as_vec3(),
        altitude_km: (camera.position.y / 1000.0) as f32,
    };
    let frame_buffers = runtime::frame::FrameBuffers {
        uniform: &frame_uniform,
        finite_counters: &counters,
    };
    let stars =
        runtime::sky::star_map(gpu, pack, &mut runtime::scene::UploadStats::default()).unwrap();
    let sky = runtime::sky::SkyPass::new(
        gpu,
        formats::atmosphere::Atmosphere::default(),
        SkySettings::default(),
        &view,
        frame_buffers,
        &depth,
        stars,
    );
    let clip_from_world = camera.clip_from_world(width as f32 / height as f32);
    let frame = Frame {
        clip_from_world: clip_from_world.to_cols_array_2d(),
        world_from_clip: clip_from_world.inverse().to_cols_array_2d(),
        viewport: [width as f32, height as f32],
        inv_viewport: [1.0 / width as f32, 1.0 / height as f32],
        exposure: 1.0,
        ..Frame::default()
    };
    gpu.queue
        .write_buffer(&frame_uniform, 0, bytemuck::bytes_of(&frame));
    let row_bytes = width * 8;
    let frame_of = |world_from_stars: glam::Mat3| {
        sky.set_stars(&gpu.queue, world_from_stars);
        let mut encoder = device.create_command_encoder(&Default::default());
        // Depth 0 everywhere: reversed Z's infinity, no surface.
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("test.clear"),
            color_attachments: &[Some(runtime::gpu::attachment(
                &hdr,
                wgpu::LoadOp::Clear(wgpu::Color::BLACK),
            ))],
            depth_stencil_attachment: Some(runtime::gpu::depth_attachment(
                &depth,
                wgpu::LoadOp::Clear(0.0),
            )),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        sky.record_luts(
            gpu,
            &mut encoder,
            &view,
            frame.world_from_clip,
            &frame_uniform,
            Some(std::mem::offset_of!(Frame, ambient) as u64),
            None,
        );
        sky.record_background(&mut encoder, &hdr, None);
        let readback =
            runtime::gpu::readback_buffer(device, "test.readback", u64::from(row_bytes * height));
        encoder.copy_texture_to_buffer(
            hdr_texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row_bytes),
                    rows_per_image: None,
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        let bytes = runtime::gpu::submit_and_read(gpu, encoder, &readback);
        let halves: Vec<f32> = bytemuck::pod_collect_to_vec::<u8, u16>(&bytes)
            .into_iter()
            .map(|bits| half::f16::from_bits(bits).to_f32())
            .collect();
        halves
            .chunks_exact(4)
            .map(|t| 0.2126 * t[0] + 0.7152 * t[1] + 0.0722 * t[2])
            .collect()
    };
    rotations.iter().map(|&m| frame_of(m)).collect()
}

/// Pixels brighter than their eight neighbours and than `floor` nits: the stars' peaks.
fn star_peaks(luminance: &[f32], (width, height): (u32, u32), floor: f32) -> Vec<(i32, i32)> {
    let at = |x: i32, y: i32| luminance[(y * width as i32 + x) as usize];
    let mut peaks = Vec::new();
    for y in 1..height as i32 - 1 {
        for x in 1..width as i32 - 1 {
            let c = at(x, y);
            let around = (-1..=1).flat_map(|dy| (-1..=1).map(move |dx| (dx, dy)));
            if c > floor
                && around
                    .filter(|&d| d != (0, 0))
                    .all(|(dx, dy)| c > at(x + dx, y + dy))
            {
                peaks.push((x, y));
            }
        }
    }
    peaks
}

/// Checks that the stars of `frames[1]` are those of `frames[0]` carried from the time `before` to
/// `after` (each a luminance frame of `size` seen by `camera`): of the first frame's star peaks that
/// stay in view, at least 80% have a peak within 2 px of where the CPU rotation takes them, and
/// fewer than 20% have one where they were.
fn assert_stars_carried(
    frames: &[Vec<f32>],
    [before, after]: [formats::time_of_day::SkyTime; 2],
    camera: &runtime::Camera,
    size: (u32, u32),
) {
    // About 25 times the night sky's median (4e-5 nits at exposure 1): a star.
    let median = {
        let mut sorted = frames[0].clone();
        sorted.sort_by(f32::total_cmp);
        sorted[sorted.len() / 2]
    };
    // The second frame's at half that: a star sampled between the map's texels dims.
    let first = star_peaks(&frames[0], size, 25.0 * median);
    let second = star_peaks(&frames[1], size, 12.5 * median);
    // Pixel centre -> view direction -> star map -> the later time -> pixel.
    let clip_from_world = camera.clip_from_world(size.0 as f32 / size.1 as f32);
    let world_from_clip = clip_from_world.inverse();
    let moved = after.world_from_stars() * before.world_from_stars().transpose();
    let to_pixel = |(x, y): (i32, i32)| {
        let ndc = Vec3::new(
            (x as f32 + 0.5) / size.0 as f32 * 2.0 - 1.0,
            1.0 - (y as f32 + 0.5) / size.1 as f32 * 2.0,
            1.0,
        );
        let view = world_from_clip.project_point3(ndc).normalize();
        let clip = clip_from_world * (moved * view).extend(0.0);
        (
            (clip.x / clip.w + 1.0) * 0.5 * size.0 as f32,
            (1.0 - clip.y / clip.w) * 0.5 * size.1 as f32,
        )
    };
    let near = |peaks: &[(i32, i32)], (px, py): (f32, f32), radius: f32| {
        peaks.iter().any(|&(x, y)| {
            let (dx, dy) = (x as f32 + 0.5 - px, y as f32 + 0.5 - py);
            dx * dx + dy * dy <= radius * radius
        })
    };
    let inside = |(px, py): (f32, f32)| {
        px > 2.0 && py > 2.0 && px < size.0 as f32 - 2.0 && py < size.1 as f32 - 2.0
    };
    let predicted: Vec<(f32, f32)> = first
        .iter()
        .map(|&p| to_pixel(p))
        .filter(|&p| inside(p))
        .collect();
    let found = predicted.iter().filter(|&&p| near(&second, p, 2.0)).count();
    let stayed = first
        .iter()
        .filter(|&&(x, y)| near(&second, (x as f32 + 0.5, y as f32 + 0.5), 2.0))
        .count();
    println!(
        "{} stars, then {}; {found} of {} where the rotation carries them, {stayed} where they were",
        first.len(),
        second.len(),
        predicted.len()
    );
    assert!(predicted.len() >= 10, "{} stars to follow", predicted.len());
    assert!(
        found as f32 >= 0.8 * predicted.len() as f32,
        "{found} of {} stars where the rotation carries them",
        predicted.len()
    );
    assert!(
        (stayed as f32) < 0.2 * first.len() as f32,
        "{stayed} of {} stars stayed put",
        first.len()
    );
}

/// The time of day 22:00 and twenty minutes later at latitude 45 (5 degrees about the pole).
fn evening() -> [formats::time_of_day::SkyTime; 2] {
    [22.0, 22.0 + 1.0 / 3.0].map(|hour| formats::time_of_day::SkyTime {
        hour,
        day_of_year: 300.0,
        latitude_deg: 45.0,
    })
}

/// The stars turn with the time of day: twenty minutes later, looking south, each star of the demo's
/// night sky is where the CPU rotation (`formats::time_of_day::SkyTime::world_from_stars`) carries
/// it, not where it was (`SkyPass::set_stars` between two frames of one sky pass).
#[test]
fn the_stars_turn_with_the_time_of_day() {
    let Some(gpu) = crate::common::gpu() else {
        return;
    };
    let pack = crate::common::demo_pack();
    let size = (160, 90);
    let camera = runtime::Camera::parse("0,1.7,0,180,35").unwrap();
    let times = evening();
    let rotations = times.map(|t| t.world_from_stars());
    let frames = night_sky(gpu, &pack, &rotations, &camera, size);
    assert_stars_carried(&frames, times, &camera, size);
}

/// Through a pack: a sky file's `time` turns the renderer's stars. The demo's star map baked with the
/// evening's two times, rendered by the renderer under the sun the time places (below the horizon).
#[test]
fn a_sky_files_time_turns_the_frames_stars() {
    let Some(gpu) = crate::common::gpu() else {
        return;
    };
    let size = (160, 90);
    let camera = runtime::Camera::parse("0,1.7,0,180,35").unwrap();
    let stars = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets_src/demo/stars");
    let times = evening();
    let frames: Vec<Vec<f32>> = times
        .iter()
        .map(|t| {
            let dir = tempfile::tempdir().unwrap();
            std::fs::create_dir(dir.path().join("stars")).unwrap();
            for face in std::fs::read_dir(&stars).unwrap() {
                let face = face.unwrap().path();
                std::fs::copy(&face, dir.path().join("stars").join(face.file_name().unwrap()))
                    .unwrap();
            }
            std::fs::write(
                dir.path().join("sky.json"),
                format!(
                    r#"{{"name":"sky","skybox":"./stars/","time":{{"hour":{},"dayOfYear":{},"latitude":{}}}}}"#,
                    t.hour, t.day_of_year, t.latitude_deg
                ),
            )
            .unwrap();
            let scene = dir.path().join("scene.json");
            std::fs::write(&scene, r#"{"objects":{},"sky":"sky.json"}"#).unwrap();
            let out = dir.path().join("stars.pack");
            let options = bake::BakeOptions {
                quality: bake::Quality::Fast,
                ..Default::default()
            };
            bake::bake(&scene, &out, &options).unwrap();
            let pack = runtime::Pack::open(&out).unwrap();
            assert_eq!(pack.manifest().sky.as_ref().unwrap().time, Some(*t));
            let settings = runtime::RenderSettings {
                exposure_ev100: runtime::RenderSettings::default().exposure_ev100 - 18.5,
                ..runtime::RenderSettings::default()
            };
            let frame = common::render(gpu, &pack, settings, &camera, size);
            frame
                .hdr
                .iter()
                .map(|t| 0.2126 * t[0] + 0.7152 * t[1] + 0.0722 * t[2])
                .collect()
        })
        .collect();
    assert_stars_carried(&frames, times, &camera, size);
}

/// Aerial perspective: a black plane 200 m below the camera reaching 20 km hazes toward the sky's
/// brightness with distance. Down the image's centre column, the light the air adds (the frame with
/// aerial perspective less the frame without) grows with the ground's distance, the ground 8 km away
/// gets many times what the ground 500 m away gets, and no ground outshines the sky just above the
/// horizon.
#[test]
fn aerial_perspective_hazes_distant_surfaces() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let sky = common::plain_sky();
    let plane = Item::new(
        formats::scene::Shape::Plane,
        glam::Mat4::from_scale(Vec3::new(40_000.0, 1.0, 40_000.0)),
        material(0.0, 0.0, 1.0),
    );
    let pack = common::build_pack_with_sky(dir.path(), &[plane], &[], Some(sky));
    let with = runtime::RenderSettings {
        sun: Some(formats::time_of_day::SunAngles {
            elevation_deg: 30.0,
            azimuth_deg: 90.0,
        }),
        ..runtime::RenderSettings::default()
    };
    let without = runtime::RenderSettings {
        sky: SkySettings {
            aerial_perspective: false,
            ..SkySettings::default()
        },
        ..with.clone()
    };
    let size = (96, 96);
    let view = ("aerial", "0,200,0,0,-10");
    let camera = runtime::Camera::parse(view.1).unwrap();
    let hazy = common::render_finite(gpu, &pack, with, view, size);
    let clear = common::render_finite(gpu, &pack, without, view, size);
    let x = size.0 / 2;
    let luminance = |l: [f32; 4]| 0.2126 * l[0] + 0.7152 * l[1] + 0.0722 * l[2];
    let mut ground = Vec::new();
    let mut horizon_sky: f32 = 0.0;
    for y in 0..size.1 {
        let ray = common::pixel_ray(&camera, size, x, y);
        let i = (y * size.0 + x) as usize;
        if ray.y > 0.0 && ray.y < 0.05 {
            horizon_sky = horizon_sky.max(luminance(hazy.hdr[i]));
        } else if ray.y < -(1.0f64.to_radians().sin()) {
            let added = luminance(hazy.hdr[i]) - luminance(clear.hdr[i]);
            ground.push((200.0 / -ray.y / 1000.0, added, luminance(hazy.hdr[i])));
        }
    }
    ground.sort_by(|a, b| a.0.total_cmp(&b.0));
    for pair in ground.windows(2) {
        assert!(
            pair[1].1 >= pair[0].1 * 0.98,
            "farther ground hazed less: {pair:?}"
        );
    }
    let at = |km: f64| {
        ground
            .iter()
            .min_by(|a, b| (a.0 - km).abs().total_cmp(&(b.0 - km).abs()))
            .unwrap()
            .1
    };
    assert!(at(0.5) > 0.0, "no haze at 500 m");
    assert!(
        at(8.0) > 5.0 * at(0.5),
        "8 km {} vs 0.5 km {}",
        at(8.0),
        at(0.5)
    );
    for &(km, _, total) in &ground {
        assert!(
            total <= horizon_sky,
            "ground at {km} km ({total}) outshines the horizon sky ({horizon_sky})"
        );
    }
}

/// The sky-view LUT and the aerial-perspective volume are recomputed only when the view or the camera
/// moves: a renderer that rendered the sun at 30 degrees and then moves it to 5 draws exactly what a
/// fresh renderer with the sun at 5 draws, and a second frame with nothing moved draws the same.
#[test]
fn view_luts_follow_the_sun_and_camera() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let sky = common::plain_sky();
    let ball = Item::new(
        formats::scene::Shape::Sphere,
        glam::Mat4::IDENTITY,
        material(0.8, 0.0, 0.5),
    );
    let pack = common::build_pack_with_sky(dir.path(), &[ball], &[], Some(sky));
    let at = |elevation_deg| formats::time_of_day::SunAngles {
        elevation_deg,
        azimuth_deg: 150.0,
    };
    let settings = |elevation| runtime::RenderSettings {
        sun: Some(at(elevation)),
        ..runtime::RenderSettings::default()
    };
    let size = (64, 36);
    let (near, far) = (
        runtime::Camera::parse("0,1,4,0,5").unwrap(),
        runtime::Camera::parse("0,1,6,20,5").unwrap(),
    );
    let mut renderer = runtime::Renderer::new(
        gpu,
        &pack,
        settings(30.0),
        runtime::headless::OUTPUT_FORMAT,
        size,
    )
    .unwrap();
    let first = runtime::headless::render(gpu, &mut renderer, &near, 1).hdr;
    let again = runtime::headless::render(gpu, &mut renderer, &near, 1).hdr;
    assert_eq!(first, again, "a frame with nothing moved differs");
    renderer.set_sun(at(5.0));
    let moved = runtime::headless::render(gpu, &mut renderer, &far, 1).hdr;
    let fresh = common::render(gpu, &pack, settings(5.0), &far, size).hdr;
    assert_ne!(first, moved);
    assert_eq!(moved, fresh, "the moved sun or camera left stale LUTs");
}

/// The sky's ambient is directional (spherical harmonics of the sky and the ground below it): with the
/// sun just set, so only the sky lights the scene, a white floor seen from above returns the sky's
/// irradiance on it (the cosine integral of the sky-view LUT over the upper hemisphere, as probed) and
/// a white ceiling seen from below returns about the ground's share, the albedo's 0.3 of it.
#[test]
fn ambient_follows_the_sky_and_the_ground() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let sky = common::plain_sky();
    let floor = Item::new(
        formats::scene::Shape::Plane,
        glam::Mat4::from_scale(Vec3::splat(20.0)),
        material(1.0, 0.0, 1.0),
    );
    let ceiling = Item::new(
        formats::scene::Shape::Plane,
        glam::Mat4::from_translation(Vec3::new(0.0, 3.0, 0.0))
            * glam::Mat4::from_rotation_x(std::f32::consts::PI)
            * glam::Mat4::from_scale(Vec3::splat(20.0)),
        material(1.0, 0.0, 1.0),
    );
    let pack = common::build_pack_with_sky(dir.path(), &[floor, ceiling], &[], Some(sky));
    let sun = formats::time_of_day::SunAngles {
        elevation_deg: -1.0,
        azimuth_deg: 120.0,
    };
    let settings = runtime::RenderSettings {
        sun: Some(sun),
        lobes: runtime::settings::Lobes::DiffuseOnly,
        ambient: runtime::settings::Ambient::Sky,
        ..common::unit_exposure(0.0)
    };
    let size = (32, 32);
    let centre = |view: &str| {
        let frame = common::render_finite(gpu, &pack, settings.clone(), ("ambient", view), size);
        let l = frame.hdr[((size.1 / 2) * size.0 + size.0 / 2) as usize];
        Vec3::new(l[0], l[1], l[2])
    };
    let floor_light = centre("0,1.5,0,0,-89.9");
    let ceiling_light = centre("0,1.5,0,0,89.9");

    // The sky's irradiance on a floor, over pi, from the sky the renderer draws.
    let atmosphere = formats::atmosphere::Atmosphere::default();
    let view = SkyView {
        sun_direction: sun.toward_sun(),
        altitude_km: 0.0015,
    };
    let luts = SkyLuts::new(gpu, &atmosphere, SkySettings::default(), &view);
    let (rings, sectors) = (24, 48);
    let mut directions = Vec::new();
    for i in 0..rings {
        let c = 1.0 - (i as f32 + 0.5) / rings as f32;
        for j in 0..sectors {
            let phi = (j as f32 + 0.5) / sectors as f32 * std::f32::consts::TAU;
            let s = (1.0 - c * c).sqrt();
            directions.push(Vec3::new(phi.cos() * s, c, phi.sin() * s));
        }
    }
    let cell = std::f32::consts::TAU / (rings * sectors) as f32;
    let irradiance: Vec3 = luts
        .probe(gpu, &directions)
        .iter()
        .zip(&directions)
        .map(|(l, d)| *l * d.y * cell)
        .sum();
    let expected = irradiance * SkySettings::default().sun_illuminance_lux / std::f32::consts::PI;
    println!("floor {floor_light}, ceiling {ceiling_light}, sky irradiance / pi {expected}");
    // The diffuse lobe keeps 1 - F of the light (a few % go to the specular lobe at F0 0.04), and
    // order-2 harmonics hold a twilight sky's irradiance to a few % (its bright horizon over a dark
    // ground is the hard case): measured 0.98 to 1.05 per channel.
    let floor_ratio = floor_light / expected;
    assert!(
        floor_ratio.min_element() > 0.9 && floor_ratio.max_element() < 1.1,
        "floor {floor_light} against {expected}"
    );
    let ceiling_ratio = ceiling_light.element_sum() / floor_light.element_sum();
    assert!(
        (0.25..0.45).contains(&ceiling_ratio),
        "ceiling over floor {ceiling_ratio}"
    );
}
