//! Shadows on the GPU: acne and contact at a grazing sun, stability under sub-texel camera moves,
//! degenerate suns, a point light's six faces.

use formats::scene::Shape;
use glam::{DVec3, Mat4, Vec3};
use runtime::settings::Lobes;
use runtime::{Camera, RenderSettings};

use crate::common::{self, Item, material};

const SIZE: (u32, u32) = (256, 144);

/// The sun's direction of travel at `elevation_deg` above the horizon, shining toward -Z.
fn sun_travelling(elevation_deg: f32) -> Vec3 {
    let e = elevation_deg.to_radians();
    Vec3::new(0.0, -e.sin(), -e.cos())
}

/// Diffuse light alone at exposure 1 with no ambient: a lit Lambertian pixel reads albedo / pi * E cos.
/// The diffuse lobe of the lights alone: no ambient, and no bounce of the sun (its shadows here are
/// what the sun does not reach; `tests/e2e/bounce.rs` measures the bounce).
fn diffuse_settings() -> RenderSettings {
    let mut settings = RenderSettings {
        lobes: Lobes::DiffuseOnly,
        ..common::unit_exposure(0.0)
    };
    settings.rsm.enabled = false;
    settings
}

/// Where the ray through pixel (x, y) meets the ground y = 0, if it does.
fn ground_hit(camera: &Camera, x: u32, y: u32) -> Option<DVec3> {
    let ray = common::pixel_ray(camera, SIZE, x, y);
    (ray.y < -1e-4).then(|| camera.position + ray * (-camera.position.y / ray.y))
}

/// Whether the ray from `p` toward the sun (`to_sun`) passes through the box `[lo, hi]`.
fn blocked(p: DVec3, to_sun: DVec3, lo: DVec3, hi: DVec3) -> bool {
    let (mut t0, mut t1) = (1e-6f64, f64::INFINITY);
    for axis in 0..3 {
        let (o, d) = (p[axis], to_sun[axis]);
        if d.abs() < 1e-12 {
            if o < lo[axis] || o > hi[axis] {
                return false;
            }
            continue;
        }
        let (a, b) = ((lo[axis] - o) / d, (hi[axis] - o) / d);
        t0 = t0.max(a.min(b));
        t1 = t1.min(a.max(b));
    }
    t0 <= t1
}

/// What a render of the grazing-sun scene shows.
#[derive(Debug, Default)]
struct GrazingCounts {
    plane_pixels: usize,
    /// Plane pixels away from the box's shadow darker than 95% of Lambert's value.
    acne: usize,
    umbra: usize,
    umbra_dark: usize,
    /// Pixels of the strip behind the box's base, and the farthest of them that is lit, metres.
    contact: usize,
    farthest_lit_behind_base: f64,
}

/// A 1 m box on a plane under a sun at 5 degrees, seen from its shadow's side.
fn grazing_sun(gpu: &runtime::Gpu, settings: RenderSettings) -> GrazingCounts {
    let dir = tempfile::tempdir().unwrap();
    let elevation = 5.0f32;
    let albedo = 0.5;
    let plane = Item::new(
        Shape::Plane,
        Mat4::from_scale(Vec3::new(30.0, 1.0, 30.0)),
        material(albedo, 0.0, 1.0),
    );
    let cube = Item::new(
        Shape::Cube,
        // The unit shapes span -1..1: a 1 m box standing on the plane.
        Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0)) * Mat4::from_scale(Vec3::splat(0.5)),
        material(albedo, 0.0, 1.0),
    );
    let pack = common::build_pack(
        dir.path(),
        &[plane, cube],
        &[common::shadowing_sun(sun_travelling(elevation))],
    );
    let camera = Camera::parse("4,2.5,-5,140,-22").unwrap();
    let lit = f64::from(albedo) / std::f64::consts::PI
        * f64::from(settings.sun_illuminance)
        * f64::from(elevation).to_radians().sin();
    let frame = common::render(gpu, &pack, settings, &camera, SIZE);
    let to_sun = -sun_travelling(elevation).as_dvec3();
    let (lo, hi) = (DVec3::new(-0.5, 0.0, -0.5), DVec3::new(0.5, 1.0, 0.5));
    let margin = DVec3::splat(0.15);
    let mut counts = GrazingCounts::default();
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let Some(p) = ground_hit(&camera, x, y) else {
                continue;
            };
            // Ground pixels only: the ray reaches the ground without entering the box.
            let toward_camera = (camera.position - p).normalize();
            if blocked(p, toward_camera, lo, hi) || p.x.abs() > 25.0 || p.z.abs() > 25.0 {
                continue;
            }
            let value = f64::from(frame.hdr[(y * SIZE.0 + x) as usize][1]);
            counts.plane_pixels += 1;
            if !blocked(p, to_sun, lo - margin, hi + margin) {
                counts.acne += usize::from(value < 0.95 * lit);
            } else if blocked(p, to_sun, lo + margin, hi - margin) {
                counts.umbra += 1;
                counts.umbra_dark += usize::from(value < 0.05 * lit);
            }
            // Behind the base (away from the sun), in the shadow's central strip.
            let behind = -0.5 - p.z;
            if p.x.abs() < 0.3 && behind > 0.0 && behind < 1.0 {
                counts.contact += 1;
                if value > 0.5 * lit {
                    counts.farthest_lit_behind_base = counts.farthest_lit_behind_base.max(behind);
                }
            }
        }
    }
    counts
}

/// A plane lit at 5 degrees: under 0.1% of its pixels away from the box's shadow are darker than 95%
/// of Lambert's value (without the biases, most are: the measure sees acne), the box's umbra is dark,
/// and its shadow starts at the base: no pixel of the strip behind the base is lit more than 2 cm from
/// it (the stated bound).
#[test]
fn a_grazing_sun_gives_no_acne_and_a_contact_shadow() {
    let Some(gpu) = common::gpu() else { return };
    let biased = grazing_sun(gpu, diffuse_settings());
    let mut unbiased_settings = diffuse_settings();
    unbiased_settings.shadows.normal_offset_texels = 0.0;
    unbiased_settings.shadows.slope_bias = 0.0;
    let unbiased = grazing_sun(gpu, unbiased_settings);
    eprintln!("5 degree sun: {biased:?}; without biases: {unbiased:?}");
    let c = &biased;
    assert!(
        c.plane_pixels > 10_000,
        "the plane fills the view ({})",
        c.plane_pixels
    );
    assert!(
        (c.acne as f64) < 0.001 * c.plane_pixels as f64,
        "{} of {} lit plane pixels are darker than 95% of Lambert's value",
        c.acne,
        c.plane_pixels
    );
    assert!(
        unbiased.acne as f64 > 0.1 * unbiased.plane_pixels as f64,
        "without biases the plane should show acne: {unbiased:?}"
    );
    assert!(
        c.umbra > 500 && c.umbra_dark as f64 > 0.99 * c.umbra as f64,
        "umbra {}/{}",
        c.umbra_dark,
        c.umbra
    );
    assert!(
        c.contact > 100,
        "the contact strip is in view ({})",
        c.contact
    );
    assert!(
        c.farthest_lit_behind_base <= 0.02,
        "the shadow starts {:.3} m behind the box's base (stated bound 2 cm)",
        c.farthest_lit_behind_base
    );
}

/// A plane with a row of boxes (the last one forward-shaded) under a sun toward `to_sun`.
fn boxes_pack(dir: &std::path::Path, to_sun: Vec3) -> runtime::Pack<memmap2::Mmap> {
    let mut items = vec![Item::new(
        Shape::Plane,
        Mat4::from_scale(Vec3::new(40.0, 1.0, 40.0)),
        material(0.5, 0.0, 1.0),
    )];
    for k in 0..5 {
        let x = -6.0 + 3.0 * k as f32;
        let height = 0.5 + 0.4 * k as f32;
        items.push(Item {
            // The last box is drawn by the forward pass, which reads the same shadows.
            deferred: k < 4,
            ..Item::new(
                Shape::Cube,
                Mat4::from_translation(Vec3::new(x, height, -4.0 - k as f32))
                    * Mat4::from_scale(Vec3::new(0.5, height, 0.5)),
                material(0.5, 0.0, 1.0),
            )
        });
    }
    common::build_pack(dir, &items, &[common::shadowing_sun(-to_sun)])
}

/// Each pixel's class: shadowed (below half the lit plane's value) or not.
fn shadowed_pixels(frame: &runtime::headless::Frame, lit: f32) -> Vec<bool> {
    frame.hdr.iter().map(|p| p[1] < 0.5 * lit).collect()
}

/// Moving the camera by fractions of the first cascade's texel changes which pixels are shadowed only
/// within 2 pixels of a shadow edge of the first frame, and leaves the sun's maps (seen through the
/// debug inset) texel for texel as they were: the cascades are snapped to a grid fixed in the world.
/// Not moving at all draws no caster.
#[test]
fn sub_texel_camera_moves_change_shadows_only_at_their_edges() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let to_sun = Vec3::new(0.4, 0.64, 0.3).normalize();
    let pack = boxes_pack(dir.path(), to_sun);
    let mut settings = diffuse_settings();
    // Without the contact cascade: its texels (under a millimetre, for what lies within 0.5 m of the
    // camera, none of it in view here) are finer than f32 light-space matrices hold still under a
    // sub-texel move (about 1e-5 m, the 200 m standoff's precision), so its grid check below would
    // fail on rounding; its snapping is the same code as every cascade's.
    settings.shadows.cascades.contact_depth = 0.0;
    settings.shadows.cascades.count = 4;
    let start = Camera::parse("0.37,6,6.21,0,-40").unwrap();
    let aspect = SIZE.0 as f32 / SIZE.1 as f32;
    let texel = runtime::shadows::cascades::fit_cascades(
        &start,
        aspect,
        to_sun,
        &settings.shadows.cascades,
    )[0]
    .texel_size;
    let lit = 0.5 / std::f32::consts::PI * settings.sun_illuminance * to_sun.y;
    let mut renderer = runtime::Renderer::new(
        gpu,
        &pack,
        settings.clone(),
        runtime::headless::OUTPUT_FORMAT,
        SIZE,
    )
    .unwrap();
    let first = runtime::headless::render(gpu, &mut renderer, &start, 1);
    assert!(first.stats.shadow_draws > 0);
    // The camera and the sun standing still, the cascades are not drawn again, and read the same.
    let again = runtime::headless::render(gpu, &mut renderer, &start, 1);
    assert_eq!(
        again.stats.shadow_draws, 0,
        "caster draws of an unchanged frame"
    );
    assert_eq!(again.hdr, first.hdr, "an unchanged frame renders the same");
    let a = shadowed_pixels(&first, lit);
    let (w, h) = (SIZE.0 as i32, SIZE.1 as i32);
    let edge = |x: i32, y: i32| {
        let here = a[(y * w + x) as usize];
        (-2..=2).any(|dy| {
            (-2..=2).any(|dx| {
                let (u, v) = (x + dx, y + dy);
                u >= 0 && v >= 0 && u < w && v < h && a[(v * w + u) as usize] != here
            })
        })
    };
    let shadowed = a.iter().filter(|&&s| s).count();
    assert!(
        shadowed > 1000,
        "the boxes' shadows are in view ({shadowed} pixels)"
    );
    for step in [0.3f64, 0.45, -0.2] {
        let moved = Camera {
            position: start.position + DVec3::new(step, 0.0, 0.7 * step) * f64::from(texel),
            ..start
        };
        let b = shadowed_pixels(
            &runtime::headless::render(gpu, &mut renderer, &moved, 1),
            lit,
        );
        let (mut changed, mut inside) = (0, 0);
        for y in 0..h {
            for x in 0..w {
                let i = (y * w + x) as usize;
                if a[i] != b[i] {
                    changed += 1;
                    inside += usize::from(!edge(x, y));
                }
            }
        }
        eprintln!(
            "step {step} texel ({texel:.4} m): {changed} pixels changed, {inside} away from edges"
        );
        assert_eq!(
            inside, 0,
            "step {step}: {inside} pixels changed away from shadow edges"
        );
    }

    // The maps themselves: the debug inset along the bottom shows them texel for texel.
    renderer.set_shadow_debug(runtime::shadows::ShadowDebug::SunMaps);
    let inset = |frame: &runtime::headless::Frame| -> Vec<f32> {
        let side = SIZE.1 / 4;
        (SIZE.1 - side..SIZE.1)
            .flat_map(|y| (0..4 * side).map(move |x| (y * SIZE.0 + x) as usize))
            .map(|i| frame.hdr[i][0])
            .collect()
    };
    let before = inset(&runtime::headless::render(gpu, &mut renderer, &start, 1));
    // A move that keeps every cascade on the same texel of the world's grid (a move across a grid line
    // shifts the map by one whole texel, as it should).
    let grid_origins = |camera: &Camera| -> Vec<DVec3> {
        runtime::shadows::cascades::fit_cascades(camera, aspect, to_sun, &settings.shadows.cascades)
            .iter()
            .map(|c| {
                camera.position
                    + c.clip_from_world
                        .as_dmat4()
                        .inverse()
                        .transform_point3(DVec3::ZERO)
            })
            .collect()
    };
    let moved = (1..40)
        .map(|k| Camera {
            position: start.position
                + DVec3::new(0.3, 0.0, 0.2) * f64::from(texel) * (k as f64 / 40.0),
            ..start
        })
        .find(|c| {
            grid_origins(c)
                .iter()
                .zip(grid_origins(&start))
                .all(|(p, q)| {
                    // Across the light; along it the map's depth origin follows the camera.
                    let d = *p - q;
                    let along = to_sun.as_dvec3();
                    (d - along * d.dot(along)).length() < 1e-3 * f64::from(texel)
                })
        })
        .expect("some sub-texel move stays within the texels");
    assert_ne!(moved.position, start.position);
    let after = inset(&runtime::headless::render(gpu, &mut renderer, &moved, 1));
    let differing = before
        .iter()
        .zip(&after)
        .filter(|(p, q)| (*p - *q).abs() > 1e-4)
        .count();
    let distinct = before
        .iter()
        .map(|v| (v * 1000.0) as i32)
        .collect::<std::collections::BTreeSet<_>>();
    assert!(
        distinct.len() > 10,
        "the inset shows the maps ({} distinct values)",
        distinct.len()
    );
    assert_eq!(
        differing, 0,
        "{differing} inset pixels of the sun's maps changed"
    );
}

/// The sun straight overhead (the light's basis has no up of its own), exactly at the horizon, below
/// it, and with a sky: every frame is finite, and the overhead sun's shadow lies under each box.
#[test]
fn degenerate_suns_give_finite_shadows() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let view = ("boxes", "0,6,6,0,-40");
    for (name, to_sun) in [
        ("overhead", Vec3::Y),
        ("horizon", Vec3::new(0.0, 0.0, 1.0)),
        ("below the horizon", Vec3::new(0.3, -0.2, 1.0).normalize()),
        ("overhead, nearly", Vec3::new(1e-7, 1.0, 0.0).normalize()),
    ] {
        let pack = boxes_pack(dir.path(), to_sun);
        let frame = common::render_finite(gpu, &pack, diffuse_settings(), (name, view.1), SIZE);
        if name == "overhead" {
            let lit = 0.5 / std::f32::consts::PI * diffuse_settings().sun_illuminance;
            let dark = frame.hdr.iter().filter(|p| p[1] < 0.1 * lit).count();
            assert!(dark > 200, "{name}: {dark} shadowed pixels");
        }
    }
    let sky = common::build_pack_with_sky(
        dir.path(),
        &[Item::new(
            Shape::Cube,
            Mat4::IDENTITY,
            material(0.5, 0.0, 0.5),
        )],
        &[],
        Some(common::plain_sky()),
    );
    for (name, elevation) in [
        ("sky, overhead", 90.0),
        ("sky, horizon", 0.0),
        ("sky, night", -30.0),
    ] {
        let settings = RenderSettings {
            sun: Some(formats::time_of_day::SunAngles {
                elevation_deg: elevation,
                azimuth_deg: 30.0,
            }),
            ..RenderSettings::default()
        };
        common::render_finite(gpu, &sky, settings, (name, "0,3,6,0,-20"), SIZE);
    }
}

/// Where the ray from `origin` along unit `dir` enters box `[lo, hi]` within `max_t`, if it does.
fn ray_box(origin: DVec3, dir: DVec3, lo: DVec3, hi: DVec3, max_t: f64) -> Option<f64> {
    let (mut t0, mut t1) = (0.0f64, max_t);
    for axis in 0..3 {
        if dir[axis].abs() < 1e-12 {
            if origin[axis] < lo[axis] || origin[axis] > hi[axis] {
                return None;
            }
            continue;
        }
        let (a, b) = (
            (lo[axis] - origin[axis]) / dir[axis],
            (hi[axis] - origin[axis]) / dir[axis],
        );
        t0 = t0.max(a.min(b));
        t1 = t1.min(a.max(b));
    }
    (t0 <= t1).then_some(t0)
}

/// A point light at the centre of a closed 6 m room, with a 0.4 m box between it and each of the six
/// walls (each off the axis in its own direction, so a face flipped or swapped puts the shadow in the
/// wrong place). Seen from six views, every wall pixel well inside a box's shadow is dark and every one
/// well outside is lit, with at least 100 of each per wall; each face draws only the casters it sees,
/// and only in the first frame.
#[test]
fn a_point_light_in_a_room_shadows_all_six_directions() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let half = 3.0f32;
    let wall = |rotation: Mat4, offset: Vec3| {
        Item::new(
            Shape::Plane,
            Mat4::from_translation(offset)
                * rotation
                * Mat4::from_scale(Vec3::new(half, 1.0, half)),
            material(0.5, 0.0, 1.0),
        )
    };
    use std::f32::consts::FRAC_PI_2;
    let mut items = vec![
        wall(Mat4::IDENTITY, Vec3::new(0.0, -half, 0.0)),
        wall(Mat4::IDENTITY, Vec3::new(0.0, half, 0.0)),
        wall(Mat4::from_rotation_z(FRAC_PI_2), Vec3::new(half, 0.0, 0.0)),
        wall(Mat4::from_rotation_z(FRAC_PI_2), Vec3::new(-half, 0.0, 0.0)),
        wall(Mat4::from_rotation_x(FRAC_PI_2), Vec3::new(0.0, 0.0, half)),
        wall(Mat4::from_rotation_x(FRAC_PI_2), Vec3::new(0.0, 0.0, -half)),
    ];
    // Axis, and the lateral offset of its box.
    let sides = [
        (DVec3::X, DVec3::new(0.0, 0.3, 0.0)),
        (DVec3::NEG_X, DVec3::new(0.0, 0.0, 0.3)),
        (DVec3::Y, DVec3::new(0.3, 0.0, 0.0)),
        (DVec3::NEG_Y, DVec3::new(0.0, 0.0, -0.3)),
        (DVec3::Z, DVec3::new(-0.3, 0.0, 0.0)),
        (DVec3::NEG_Z, DVec3::new(0.0, -0.3, 0.0)),
    ];
    let boxes: Vec<(DVec3, DVec3)> = sides
        .iter()
        .map(|&(axis, offset)| {
            let centre = axis * 1.5 + offset;
            (centre - 0.2, centre + 0.2)
        })
        .collect();
    for (lo, hi) in &boxes {
        let centre = ((*lo + *hi) * 0.5).as_vec3();
        items.push(Item::new(
            Shape::Cube,
            Mat4::from_translation(centre) * Mat4::from_scale(Vec3::splat(0.2)),
            material(0.5, 0.0, 1.0),
        ));
    }
    let light = DVec3::ZERO;
    let pack = common::build_pack(
        dir.path(),
        &items,
        &[common::shadowing_point_light(light.as_vec3())],
    );
    let settings = diffuse_settings();
    let intensity = f64::from(settings.local_light_intensity());
    let mut renderer =
        runtime::Renderer::new(gpu, &pack, settings, runtime::headless::OUTPUT_FORMAT, SIZE)
            .unwrap();
    assert!(renderer.features().contains(&"shadows.local"));
    let room = (
        DVec3::splat(-f64::from(half)),
        DVec3::splat(f64::from(half)),
    );
    let margin = 0.05;

    for (side, &(axis, offset)) in sides.iter().enumerate() {
        // Behind the light and to the other side of the box's offset, looking at the wall.
        let position = light - axis * 1.0 - offset.normalize() * 2.0;
        let (yaw, pitch) = match side {
            0 => (-90.0, 0.0),
            1 => (90.0, 0.0),
            2 => (0.0, 90.0),
            3 => (0.0, -90.0),
            4 => (180.0, 0.0),
            _ => (0.0, 0.0),
        };
        let camera = Camera {
            position,
            yaw,
            pitch,
            fov_y: 90.0,
            near: 0.05,
        };
        let frame = runtime::headless::render(gpu, &mut renderer, &camera, 1);
        // Each face draws the casters in its view alone: five walls (not the one behind it) and its
        // own box, 36 of the 72 draws six faces of all twelve casters would be; and only once, the
        // light and the room standing still.
        let expected_draws = if side == 0 { 36 } else { 0 };
        assert_eq!(
            frame.stats.shadow_draws, expected_draws,
            "side {side}: caster draws"
        );
        let (mut dark, mut dark_ok, mut lit, mut lit_ok) = (0, 0, 0, 0);
        for y in 0..SIZE.1 {
            for x in 0..SIZE.0 {
                let ray = common::pixel_ray(&camera, SIZE, x, y);
                // The wall this pixel sees: where the ray leaves the room, unless a box is in the way.
                let exit = (0..3)
                    .map(|a| {
                        let bound = if ray[a] > 0.0 { room.1[a] } else { room.0[a] };
                        (bound - position[a]) / ray[a]
                    })
                    .filter(|t| t.is_finite() && *t > 0.0)
                    .fold(f64::INFINITY, f64::min);
                if boxes
                    .iter()
                    .any(|(lo, hi)| ray_box(position, ray, *lo, *hi, exit).is_some())
                {
                    continue;
                }
                let p = position + ray * exit;
                let normal = {
                    let a = p.abs();
                    let k = if a.x >= a.y && a.x >= a.z {
                        0
                    } else if a.y >= a.z {
                        1
                    } else {
                        2
                    };
                    let mut n = DVec3::ZERO;
                    n[k] = -p[k].signum();
                    n
                };
                let to_light = light - p;
                let d = to_light.length();
                let unshadowed =
                    0.5 / std::f64::consts::PI * intensity * normal.dot(to_light / d).max(0.0)
                        / (d * d);
                let value = f64::from(frame.hdr[(y * SIZE.0 + x) as usize][1]);
                let seg = to_light / d;
                let hit = |grow: f64| {
                    boxes
                        .iter()
                        .any(|(lo, hi)| ray_box(p, seg, *lo - grow, *hi + grow, d).is_some())
                };
                if hit(-margin) {
                    dark += 1;
                    dark_ok += usize::from(value < 0.02 * unshadowed);
                } else if !hit(margin) && unshadowed > 0.0 {
                    lit += 1;
                    lit_ok += usize::from((value - unshadowed).abs() < 0.05 * unshadowed);
                }
            }
        }
        eprintln!("side {side}: shadowed {dark_ok}/{dark}, lit {lit_ok}/{lit}");
        assert!(
            dark >= 100 && lit >= 100,
            "side {side}: {dark} shadow and {lit} lit pixels in view"
        );
        assert_eq!(
            dark_ok, dark,
            "side {side}: shadow pixels that are not dark"
        );
        assert!(
            lit_ok as f64 >= 0.999 * lit as f64,
            "side {side}: {} of {lit} lit pixels off the unshadowed value",
            lit - lit_ok
        );
    }
}

/// A spot light straight down over a box on a plane (its one perspective map): ground pixels well
/// inside the box's shadow are dark and those well outside it, inside the cone, match the unshadowed
/// value. Extremes stay finite: a casting point light on the plane itself and a spot pointing straight
/// up (its view has no up of its own).
#[test]
fn a_spot_light_shadows_through_its_map_and_extremes_stay_finite() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let spot = |position: Vec3, direction: Vec3| {
        (
            position,
            formats::pack::Light {
                color: [1.0; 3],
                kind: formats::pack::LightKind::Spot {
                    direction: direction.to_array(),
                    cos_inner: 35f32.to_radians().cos(),
                    cos_outer: 45f32.to_radians().cos(),
                },
                cast_shadows: true,
            },
        )
    };
    let light = DVec3::new(0.0, 3.0, 0.0);
    let (lo, hi) = (DVec3::new(0.2, 1.0, -0.2), DVec3::new(0.6, 1.4, 0.2));
    let items = [
        Item::new(
            Shape::Plane,
            Mat4::from_scale(Vec3::new(10.0, 1.0, 10.0)),
            material(0.5, 0.0, 1.0),
        ),
        Item::new(
            Shape::Cube,
            Mat4::from_translation(((lo + hi) * 0.5).as_vec3())
                * Mat4::from_scale(Vec3::splat(0.2)),
            material(0.5, 0.0, 1.0),
        ),
    ];
    let pack = common::build_pack(dir.path(), &items, &[spot(light.as_vec3(), Vec3::NEG_Y)]);
    let settings = diffuse_settings();
    let intensity = f64::from(settings.local_light_intensity());
    let camera = Camera::parse("-1.5,2.2,1.5,-40,-50").unwrap();
    let frame = common::render(gpu, &pack, settings.clone(), &camera, SIZE);
    let (mut dark, mut dark_ok, mut lit, mut lit_ok) = (0, 0, 0, 0);
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let Some(p) = ground_hit(&camera, x, y) else {
                continue;
            };
            let ray = (p - camera.position).normalize();
            if ray_box(camera.position, ray, lo, hi, (p - camera.position).length()).is_some() {
                continue;
            }
            let to_light = light - p;
            let d = to_light.length();
            let l = to_light / d;
            // Inside the inner cone only (the edge's smooth falloff is the cone's, not the shadow's).
            if l.y < 34f64.to_radians().cos() {
                continue;
            }
            let unshadowed = 0.5 / std::f64::consts::PI * intensity * l.y / (d * d);
            let value = f64::from(frame.hdr[(y * SIZE.0 + x) as usize][1]);
            let hit = |grow: f64| ray_box(p, l, lo - grow, hi + grow, d).is_some();
            if hit(-0.03) {
                dark += 1;
                dark_ok += usize::from(value < 0.02 * unshadowed);
            } else if !hit(0.03) {
                lit += 1;
                lit_ok += usize::from((value - unshadowed).abs() < 0.05 * unshadowed);
            }
        }
    }
    eprintln!("spot: shadowed {dark_ok}/{dark}, lit {lit_ok}/{lit}");
    assert!(
        dark >= 100 && lit >= 1000,
        "{dark} shadow and {lit} lit pixels in view"
    );
    assert_eq!(dark_ok, dark, "shadow pixels that are not dark");
    assert!(
        lit_ok as f64 >= 0.999 * lit as f64,
        "{} lit pixels off",
        lit - lit_ok
    );

    let extremes = common::build_pack(
        dir.path(),
        &items,
        &[
            common::shadowing_point_light(Vec3::new(-1.0, 0.0, 0.5)),
            spot(Vec3::new(1.0, 0.5, 1.0), Vec3::Y),
            spot(Vec3::new(-1.0, 1.0, -1.0), Vec3::new(0.0, -1.0, 1e-7)),
        ],
    );
    common::render_finite(
        gpu,
        &extremes,
        settings,
        ("extreme lights", "-1.5,2.2,1.5,-40,-50"),
        SIZE,
    );
}

/// With a budget of one point light, the map goes to the light nearer the camera, is drawn again when
/// the camera moves to the other, and shades each light's own shadow there.
#[test]
fn the_budget_gives_the_map_to_the_nearer_light() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let mut items = vec![Item::new(
        Shape::Plane,
        Mat4::from_scale(Vec3::new(60.0, 1.0, 60.0)),
        material(0.5, 0.0, 1.0),
    )];
    let lights = [Vec3::new(-20.0, 2.0, 0.0), Vec3::new(20.0, 2.0, 0.0)];
    for light in lights {
        items.push(Item::new(
            Shape::Cube,
            Mat4::from_translation(light - Vec3::new(0.0, 1.0, 0.0))
                * Mat4::from_scale(Vec3::splat(0.3)),
            material(0.5, 0.0, 1.0),
        ));
    }
    let pack = common::build_pack(
        dir.path(),
        &items,
        &lights.map(common::shadowing_point_light),
    );
    let mut settings = diffuse_settings();
    settings.shadows.max_point_lights = 1;
    let mut renderer =
        runtime::Renderer::new(gpu, &pack, settings, runtime::headless::OUTPUT_FORMAT, SIZE)
            .unwrap();
    // Looking down past each light's box: the ground right under the box is in its shadow.
    let near = |x: f64| Camera::parse(&format!("{x},4,3,0,-55")).unwrap();
    let under =
        |frame: &runtime::headless::Frame, camera: &Camera, light: Vec3| -> (usize, usize) {
            let (mut shadowed, mut seen) = (0, 0);
            for y in 0..SIZE.1 {
                for x in 0..SIZE.0 {
                    let Some(p) = ground_hit(camera, x, y) else {
                        continue;
                    };
                    let d = p - light.as_dvec3();
                    if d.x.abs() < 0.15 && d.z.abs() < 0.15 {
                        seen += 1;
                        shadowed += usize::from(frame.hdr[(y * SIZE.0 + x) as usize][1] < 1e-3);
                    }
                }
            }
            (shadowed, seen)
        };
    let mut draws = Vec::new();
    for (step, &x) in [-20.0, -20.0, 20.0, -20.0].iter().enumerate() {
        let camera = near(x);
        let frame = runtime::headless::render(gpu, &mut renderer, &camera, 1);
        draws.push(frame.stats.shadow_draws);
        let light = if x < 0.0 { lights[0] } else { lights[1] };
        let (shadowed, seen) = under(&frame, &camera, light);
        assert!(
            seen > 20 && shadowed == seen,
            "step {step}: {shadowed} of {seen} pixels under the box dark"
        );
    }
    // Drawn, kept, drawn for the other light, drawn again for the first.
    assert!(
        draws[0] > 0 && draws[1] == 0 && draws[2] > 0 && draws[3] > 0,
        "caster draws {draws:?}"
    );
}

/// Shadow settings at their extremes render finite frames: one cascade and eight, one tap and the most,
/// 16-texel maps, pure uniform and pure logarithmic splits, shadows ending before the near plane, no
/// blocker search range, a point sun and a 30-degree one, no biases at all.
#[test]
fn extreme_shadow_settings_stay_finite() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let pack = boxes_pack(dir.path(), Vec3::new(0.4, 0.64, 0.3).normalize());
    type Change = fn(&mut runtime::shadows::ShadowSettings);
    let cases: [(&str, Change); 10] = [
        ("one cascade", |s| s.cascades.count = 1),
        ("eight cascades, 16 texels", |s| {
            s.cascades.count = 8;
            s.cascades.resolution = 16;
        }),
        ("one tap", |s| {
            s.blocker_taps = 1;
            s.filter_taps = 1;
            s.local_taps = 1;
        }),
        ("most taps", |s| {
            s.blocker_taps = 1000;
            s.filter_taps = 1000;
            s.local_taps = 1000;
        }),
        ("uniform splits", |s| s.cascades.lambda = 0.0),
        ("logarithmic splits, no blend", |s| {
            s.cascades.lambda = 1.0;
            s.cascades.blend = 0.0;
        }),
        ("shadows end before the near plane", |s| {
            s.cascades.max_distance = 0.01
        }),
        ("no search range, a point sun", |s| {
            s.blocker_range = 0.0;
            s.sun_angular_radius_deg = Some(0.0);
        }),
        ("a 30 degree sun", |s| s.sun_angular_radius_deg = Some(30.0)),
        ("no biases", |s| {
            s.normal_offset_texels = 0.0;
            s.slope_bias = 0.0;
            s.min_filter_texels = 0.0;
            s.cascades.caster_margin = 0.0;
        }),
    ];
    for (name, change) in cases {
        let mut settings = diffuse_settings();
        change(&mut settings.shadows);
        common::render_finite(gpu, &pack, settings, (name, "0.37,6,6.21,0,-40"), SIZE);
    }
}

/// Alpha-masked casters go through the masked caster pass: a box whose alpha is under its cutoff casts
/// nothing (it is cut away whole, as it is from the view), one above it casts like an opaque box, and a
/// blended box casts nothing.
#[test]
fn masked_casters_cut_and_blended_ones_cast_nothing() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let to_sun = Vec3::Y;
    let box_with = |alpha: f32, alpha_mode: formats::pack::AlphaMode| {
        let plane = Item::new(
            Shape::Plane,
            Mat4::from_scale(Vec3::new(20.0, 1.0, 20.0)),
            material(0.5, 0.0, 1.0),
        );
        let mut m = material(0.5, 0.0, 1.0);
        m.base_color_factor[3] = alpha;
        m.alpha_mode = alpha_mode;
        let cube = Item::new(
            Shape::Cube,
            Mat4::from_translation(Vec3::new(0.0, 2.0, 0.0)) * Mat4::from_scale(Vec3::splat(0.5)),
            m,
        );
        common::build_pack(
            dir.path(),
            &[plane, cube],
            &[common::shadowing_sun(-to_sun)],
        )
    };
    // From below the box, looking down at the ground under it.
    let camera = Camera::parse("0,1,0.8,0,-70").unwrap();
    let lit = 0.5 / std::f32::consts::PI * diffuse_settings().sun_illuminance;
    let dark_under_box = |pack| {
        let frame = common::render(gpu, &pack, diffuse_settings(), &camera, SIZE);
        let (mut dark, mut seen) = (0, 0);
        for y in 0..SIZE.1 {
            for x in 0..SIZE.0 {
                let Some(p) = ground_hit(&camera, x, y) else {
                    continue;
                };
                if p.x.abs() < 0.3 && p.z.abs() < 0.3 {
                    seen += 1;
                    dark += usize::from(frame.hdr[(y * SIZE.0 + x) as usize][1] < 0.05 * lit);
                }
            }
        }
        assert!(seen > 200, "{seen} pixels under the box");
        dark as f64 / seen as f64
    };
    use formats::pack::AlphaMode;
    let mask = AlphaMode::Mask { cutoff: 0.5 };
    let kept = dark_under_box(box_with(0.8, mask));
    let cut = dark_under_box(box_with(0.3, mask));
    let blended = dark_under_box(box_with(0.8, AlphaMode::Blend));
    eprintln!("dark under the box: mask kept {kept:.3}, mask cut {cut:.3}, blended {blended:.3}");
    assert!(kept > 0.99, "a masked box above its cutoff casts ({kept})");
    assert!(
        cut < 0.01,
        "a masked box under its cutoff casts nothing ({cut})"
    );
    assert!(blended < 0.01, "a blended box casts nothing ({blended})");
}
