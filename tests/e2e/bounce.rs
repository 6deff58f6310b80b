//! Issue 10: the reflective shadow map's bounce in the wall box (a white floor, a red wall, a sun shining
//! on the wall): against the brute force over every texel of the same map, against the wall's radiosity
//! times the analytic view factor, against a path tracer over the box's triangles with and without a
//! panel between the wall and the floor (issue 26), and at its extremes.

use bake::shapes::WallBox;
use glam::DVec3;
use runtime::rsm::RsmSettings;
use runtime::{Camera, Gpu, Renderer, headless};
use scenes::bounce::{self, Receiver};

/// The wall box's floor receivers in front of the wall: (receiver, distance from the wall, z).
fn floor_in_front(
    scene: &WallBox,
    camera: &Camera,
    receivers: &[Receiver],
) -> Vec<(Receiver, f64, f64)> {
    receivers
        .iter()
        .filter_map(|r| {
            let world = r.position + camera.position;
            let on_floor = r.normal.y > 0.99 && world.y.abs() < 0.01;
            let distance = f64::from(scene.wall_x) - world.x;
            (on_floor && distance > 0.0).then_some((*r, distance, world.z))
        })
        .collect()
}

#[test]
fn the_bounce_is_within_a_tenth_of_the_brute_force_at_defaults() {
    let Some(gpu) = Gpu::for_tests() else { return };
    let scratch = tempfile::tempdir().unwrap();
    let pack = bounce::pack(scratch.path(), &WallBox::default()).unwrap();
    let settings = bounce::experiment_settings(RsmSettings::default());
    let m = bounce::measure(gpu, &pack, settings, 2).unwrap();
    eprintln!(
        "relative L1 {:.4} over {} receivers from {} texels (gather {:.1} ms, brute force {:.0} ms)",
        m.rel_l1,
        m.receivers.len(),
        m.texels,
        m.gather_ms,
        m.brute_ms
    );
    assert!(
        m.receivers.len() > 2000 && m.texels > 10_000,
        "too little measured"
    );
    assert!(
        // 1.5 times the report's 4.0%.
        m.rel_l1 < 0.06,
        "relative L1 {:.4} against the brute force",
        m.rel_l1
    );
}

#[test]
fn the_floor_before_the_red_wall_turns_red_by_the_view_factor_and_no_more() {
    let Some(gpu) = Gpu::for_tests() else { return };
    let scratch = tempfile::tempdir().unwrap();
    let scene = WallBox::default();
    let pack = bounce::pack(scratch.path(), &scene).unwrap();
    let settings = bounce::experiment_settings(RsmSettings::default());
    let m = bounce::measure(gpu, &pack, settings, 1).unwrap();
    // The wall's face is lit at the sun's elevation from its normal's side: its radiosity.
    let lux = f64::from(bounce::SUN_LUX);
    let cos_wall = f64::from(scene.sun_elevation_deg).to_radians().cos();
    let wall = DVec3::from_array(scene.wall_albedo.map(f64::from)) * lux * cos_wall;
    let floor = floor_in_front(&scene, &m.camera, &m.receivers);

    // Near the wall, the floor receives the wall's radiosity times the view factor.
    let near: Vec<&(Receiver, f64, f64)> = floor
        .iter()
        .filter(|(_, s, z)| (0.3..1.2).contains(s) && z.abs() < 1.0)
        .collect();
    assert!(
        near.len() > 100,
        "{} floor pixels near the wall",
        near.len()
    );
    let mean = |f: &dyn Fn(&(Receiver, f64, f64)) -> f64| {
        near.iter().map(|r| f(r)).sum::<f64>() / near.len() as f64
    };
    let gpu_red = mean(&|(r, _, _)| r.gpu.x);
    let gpu_green = mean(&|(r, _, _)| r.gpu.y);
    let analytic_red = mean(&|(_, s, z)| wall.x * scene.wall_view_factor(*s, *z));
    eprintln!(
        "near the wall: red {gpu_red:.1} lux (analytic {analytic_red:.1}), green {gpu_green:.2} lux"
    );
    assert!(
        // 1.5 times the measured 4.5%.
        (gpu_red - analytic_red).abs() < 0.0675 * analytic_red,
        "red {gpu_red:.1} lux against {analytic_red:.1} from the view factor"
    );
    assert!(
        gpu_red > 8.0 * gpu_green,
        "not red: {gpu_red:.1} / {gpu_green:.2}"
    );

    // Nowhere more than the brightest reflector's radiosity filling the hemisphere; on the floor no
    // more than the wall's radiosity over the half of the hemisphere it can fill.
    let brightest = scene
        .floor_albedo
        .iter()
        .zip(&scene.wall_albedo)
        .map(|(a, b)| f64::from(a.max(*b)) * lux)
        .fold(0.0, f64::max);
    for r in &m.receivers {
        assert!(r.gpu.max_element() <= 1.02 * brightest, "{:?}", r);
    }
    for (r, s, _) in &floor {
        assert!(
            r.gpu.x <= 1.05 * 0.5 * wall.x,
            "{s} m from the wall: {}",
            r.gpu
        );
    }
}

#[test]
fn the_bounce_stays_finite_at_grazing_sun_no_samples_and_texels_of_no_area() {
    let Some(gpu) = Gpu::for_tests() else { return };
    let scratch = tempfile::tempdir().unwrap();
    let camera = Camera::parse(bounce::CAMERA).unwrap();
    let cases = [
        ("grazing sun", 0.2, RsmSettings::default()),
        ("sun straight up", 90.0, RsmSettings::default()),
        (
            "no samples",
            40.0,
            RsmSettings {
                samples: 0,
                ..RsmSettings::default()
            },
        ),
        (
            // The extent is held at a millimetre: texels of 4e-12 m^2, their flux a denormal's worth.
            "texels of (almost) no area",
            40.0,
            RsmSettings {
                extent_m: 0.0,
                radius_m: 0.0,
                ..RsmSettings::default()
            },
        ),
        (
            "a 16-texel map, every sample, an eighth of the resolution",
            40.0,
            RsmSettings {
                resolution: 1,
                samples: 100_000,
                radius_m: 1e4,
                resolution_divisor: 100,
                ..RsmSettings::default()
            },
        ),
    ];
    for (name, elevation, rsm) in cases {
        let scene = WallBox {
            sun_elevation_deg: elevation,
            ..WallBox::default()
        };
        let pack = bounce::pack(scratch.path(), &scene).unwrap();
        let settings = bounce::experiment_settings(rsm);
        let mut renderer =
            Renderer::new(gpu, &pack, settings, headless::OUTPUT_FORMAT, (128, 72)).unwrap();
        let frame = headless::render(gpu, &mut renderer, &camera, 1);
        assert_eq!(frame.first_non_finite(), None, "{name}: non-finite HDR");
        let indirect = renderer.rsm.as_ref().unwrap().read_indirect(gpu);
        assert!(
            indirect
                .iter()
                .flatten()
                .all(|v| v.is_finite() && *v >= 0.0),
            "{name}: non-finite or negative bounce"
        );
        if rsm.samples == 0 {
            assert!(
                indirect.iter().all(|e| e[..3] == [0.0; 3]),
                "{name}: light from nothing"
            );
        }
    }
}

/// The bounce against `reference::bounce`'s path tracer over the box's own triangles (visibility on
/// both legs), in the plain box and with a panel between the wall and the floor.
#[test]
fn the_bounce_against_the_path_tracer_with_and_without_an_occluder() {
    let Some(gpu) = Gpu::for_tests() else { return };
    let scratch = tempfile::tempdir().unwrap();
    let mut errors = Vec::new();
    for occluder in [false, true] {
        let scene = WallBox {
            occluder,
            ..WallBox::default()
        };
        let pack = bounce::pack(scratch.path(), &scene).unwrap();
        let settings = bounce::experiment_settings(RsmSettings::default());
        let m = bounce::measure(gpu, &pack, settings, 4).unwrap();
        let t = bounce::trace(&m, &scene, 4096);
        eprintln!(
            "occluder {occluder}: GPU relative L1 {:.4} (+- {:.4}), brute force {:.4}, over {} receivers ({:.0} ms)",
            t.rel_l1,
            t.rel_uncertainty,
            t.brute_rel_l1,
            m.receivers.len(),
            t.ms
        );
        errors.push(t.rel_l1);
    }
    // 1.5 times what is measured here (3.98% and 17.7%; the renders and the seeds are fixed).
    assert!(errors[0] < 0.06, "plain box: relative L1 {:.4}", errors[0]);
    assert!(
        errors[1] < 0.265,
        "occluded box: relative L1 {:.4}",
        errors[1]
    );
    // The map's bounce has no visibility: the panel it cannot see is where its error comes from.
    assert!(
        errors[1] > 3.0 * errors[0],
        "the occluder changed nothing: {errors:?}"
    );
}
