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
fn diffuse_settings() -> RenderSettings {
    RenderSettings {
        lobes: Lobes::DiffuseOnly,
        ..common::unit_exposure(0.0)
    }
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
