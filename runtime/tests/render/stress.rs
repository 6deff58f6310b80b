//! Numerical stability at the extremes: no NaN or Inf in the HDR target wherever the camera is, and
//! camera-relative rendering keeps full precision 100 km from the origin.

use formats::scene::Shape;
use glam::{DVec3, Mat4, Vec3};
use runtime::frame_data::FiniteSite;
use runtime::{Camera, RenderSettings};

use crate::common::{self, Item, material};

const SIZE: (u32, u32) = (128, 72);

#[test]
fn demo_hdr_stays_finite_in_stress_views() {
    let Some(gpu) = common::gpu() else { return };
    let pack = common::demo_pack();
    let views = [
        ("inside the gold sphere", "2.5,1,0,0,0"),
        ("inside the brick cube", "0,1,-2,45,10"),
        ("straight up", "0,1.7,5,0,90"),
        ("straight down", "0,1.7,5,0,-90"),
        ("on the ground plane, grazing", "0,0,6,0,0"),
        ("at the lamp", "-1,2.5,1.5,30,-45"),
        ("100 km away, looking back", "100000,500,100000,45,0"),
    ];
    for (name, camera) in views {
        common::render_finite(gpu, &pack, RenderSettings::default(), (name, camera), SIZE);
    }
}

/// A NaN made at each place that clamps to the HDR ceiling (the test switch `inject_nan`) is counted
/// there, while the frame itself comes out finite: the clamp turns it into the ceiling, which is why
/// every stability check reads the counters and not only the HDR values.
#[test]
fn an_injected_nan_is_counted_where_it_is_made() {
    let Some(gpu) = common::gpu() else { return };
    let pack = common::demo_pack();
    // The house with its forward-drawn glass and the sky and clouds; the sea from high above. Each
    // site is rendered in the view that has it (the ocean's in the sea, every other in the house).
    let views = [("house", "0,1.7,6,0,5"), ("sea", "0,25000,0,0,-89")];
    let mut hidden = 0;
    for site in FiniteSite::ALL {
        let mut settings = RenderSettings {
            check_finite: true,
            inject_nan: Some(site),
            ..RenderSettings::default()
        };
        // TAA's resolve clamps only where it is made.
        settings.taa.enabled = site == FiniteSite::Taa;
        let (_, view) = views[usize::from(site == FiniteSite::OceanSurface)];
        let frame = common::render(gpu, &pack, settings, &Camera::parse(view).unwrap(), SIZE);
        let sites = frame.stats.non_finite_sites();
        assert!(
            sites.iter().all(|&(s, _)| s == site),
            "a NaN made at {} was counted at {sites:?}",
            site.label()
        );
        let counted = sites.iter().map(|&(_, n)| n).sum::<u32>();
        hidden += u32::from(frame.first_non_finite().is_none());
        assert!(
            counted > 0,
            "a NaN made at {} was not counted",
            site.label()
        );
    }
    eprintln!(
        "{hidden} of {} frames with a NaN made in them had no non-finite HDR value",
        FiniteSite::ALL.len()
    );
    // Without the switch nothing is counted.
    let settings = RenderSettings {
        check_finite: true,
        ..RenderSettings::default()
    };
    for (name, view) in views {
        common::render_finite(gpu, &pack, settings.clone(), (name, view), SIZE);
    }
}

/// A sky with the sun overhead, at the horizon, just set and at night, seen from the ground (straight up
/// into the sun too), from below it, from the top of the atmosphere and from above it.
#[test]
fn skies_stay_finite_at_the_extremes() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let sky = common::plain_sky();
    let ball = Item::new(Shape::Sphere, Mat4::IDENTITY, material(0.8, 0.0, 0.5));
    let pack = common::build_pack_with_sky(dir.path(), &[ball], &[], Some(sky));
    let cameras = [
        ("ground", "0,1.7,5,0,2"),
        ("up", "0,1.7,5,0,90"),
        ("below ground", "0,-50,5,0,0"),
        ("top of the atmosphere", "0,100000,0,0,-30"),
        ("beyond", "0,400000,0,0,-90"),
    ];
    for elevation_deg in [90.0, 0.0, -0.27, -18.0] {
        let sun = formats::time_of_day::SunAngles {
            elevation_deg,
            azimuth_deg: 180.0,
        };
        let settings = RenderSettings {
            sun: Some(sun),
            ..RenderSettings::default()
        };
        for (name, camera) in cameras {
            let name = format!("{name}, sun at {elevation_deg}");
            common::render_finite(gpu, &pack, settings.clone(), (&name, camera), SIZE);
        }
    }
}

#[test]
fn extreme_packs_render_finite() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let camera = Camera {
        position: DVec3::new(0.0, 1.0, 4.0),
        ..Camera::default()
    };
    let empty = common::build_pack(dir.path(), &[], &[]);
    let zero_scale = Item::new(
        Shape::Sphere,
        Mat4::from_scale(Vec3::ZERO),
        material(1.0, 0.0, 0.0),
    );
    let mirrored = Item::new(
        Shape::Cube,
        Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)),
        material(0.0, 1.0, 0.0),
    );
    let lights = [
        common::sun(Vec3::new(0.0, -1.0, 0.0)),
        common::point_light(Vec3::new(0.0, 1.0, 0.0)),
    ];
    // The point light sits on the cube's top face (distance zero) and the sun is straight overhead.
    let degenerate = common::build_pack(dir.path(), &[zero_scale, mirrored], &lights);
    for (name, pack) in [
        ("empty pack", &empty),
        ("zero scale, mirrored, light on a surface", &degenerate),
    ] {
        let settings = RenderSettings {
            check_finite: true,
            ..RenderSettings::default()
        };
        let frame = common::render(gpu, pack, settings, &camera, SIZE);
        assert_eq!(frame.non_finite(), None, "{name}: non-finite values");
    }
}

/// The same sphere, plane and lights, once at the origin and once 100 km away (camera moved along):
/// camera-relative transforms make the two frames agree to the HDR target's precision.
#[test]
fn precision_holds_100_km_from_the_origin() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let scene_at = |offset: Vec3| {
        let items = [
            Item::new(
                Shape::Sphere,
                Mat4::from_translation(offset + Vec3::Y),
                material(0.8, 0.0, 0.3),
            ),
            Item::new(
                Shape::Plane,
                Mat4::from_translation(offset) * Mat4::from_scale(Vec3::splat(5.0)),
                material(0.5, 0.0, 0.8),
            ),
        ];
        let lights = [
            common::sun(Vec3::new(-0.3, -1.0, -0.4)),
            common::point_light(offset + Vec3::new(1.5, 2.0, 1.0)),
        ];
        common::build_pack(dir.path(), &items, &lights)
    };
    let offset = Vec3::new(100_000.0, 0.0, -100_000.0);
    let camera = Camera {
        position: DVec3::new(0.3, 1.4, 3.5),
        pitch: -8.0,
        ..Camera::default()
    };
    let far_camera = Camera {
        position: camera.position + offset.as_dvec3(),
        ..camera
    };
    let near = common::render(
        gpu,
        &scene_at(Vec3::ZERO),
        RenderSettings::default(),
        &camera,
        SIZE,
    );
    let far = common::render(
        gpu,
        &scene_at(offset),
        RenderSettings::default(),
        &far_camera,
        SIZE,
    );
    assert_eq!(far.first_non_finite(), None);
    let worst = near
        .hdr
        .iter()
        .zip(&far.hdr)
        .flat_map(|(a, b)| (0..3).map(move |c| (a[c] - b[c]).abs() / a[c].abs().max(1e-3)))
        .fold(0f32, f32::max);
    eprintln!("100 km from the origin: worst relative HDR difference {worst:.2e}");
    assert!(
        worst < 1e-2,
        "the frame 100 km away differs from the one at the origin by {worst}"
    );
}

/// A mirroring transform swaps the rasteriser's front and back faces: a sphere scaled by (-1, 1, 1) is
/// the same sphere and must shade the same (not inside out) in the deferred and the forward pass.
#[test]
fn mirrored_transforms_shade_like_plain_ones() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let camera = Camera {
        position: DVec3::new(0.0, 0.0, 3.0),
        ..Camera::default()
    };
    let lights = [common::sun(Vec3::new(-0.5, -0.6, -0.6))];
    for deferred in [true, false] {
        let sphere = |scale: Vec3| Item {
            deferred,
            ..Item::new(
                Shape::Sphere,
                Mat4::from_scale(scale),
                material(0.7, 0.0, 0.4),
            )
        };
        let plain = common::render(
            gpu,
            &common::build_pack(dir.path(), &[sphere(Vec3::ONE)], &lights),
            RenderSettings::default(),
            &camera,
            SIZE,
        );
        let mirrored = common::render(
            gpu,
            &common::build_pack(dir.path(), &[sphere(Vec3::new(-1.0, 1.0, 1.0))], &lights),
            RenderSettings::default(),
            &camera,
            SIZE,
        );
        let worst = plain
            .hdr
            .iter()
            .zip(&mirrored.hdr)
            .flat_map(|(a, b)| (0..3).map(move |c| (a[c] - b[c]).abs() / a[c].abs().max(1e-2)))
            .fold(0f32, f32::max);
        assert!(
            worst < 0.02,
            "deferred {deferred}: the mirrored sphere differs by {worst} (relative)"
        );
    }
}
