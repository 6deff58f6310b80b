//! Energy and units: a white furnace (nothing gained or lost under uniform light) and a point light on a
//! Lambertian plane against the analytic radiance.

use formats::scene::Shape;
use glam::{DVec3, Mat4, Vec3};
use runtime::settings::Lobes;
use runtime::{Camera, RenderSettings};

use crate::common::{self, Item, material};

const SIZE: (u32, u32) = (128, 96);

/// Under a uniform ambient radiance of 1 nit, with exposure 1, a sphere of albedo 1 reflects exactly 1
/// nit, metal or dielectric, smooth or rough (the split-sum ambient with multiple-scattering
/// compensation conserves energy). The background also reads 1, so the sphere's pixels are found from a
/// second render of a grey sphere.
#[test]
fn white_furnace_reflects_what_it_receives() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let camera = Camera {
        position: DVec3::new(0.0, 0.0, 3.0),
        ..Camera::default()
    };
    let sphere = |m| {
        common::build_pack(
            dir.path(),
            &[Item::new(Shape::Sphere, Mat4::IDENTITY, m)],
            &[],
        )
    };
    let settings = common::unit_exposure(1.0);

    let grey = common::render(
        gpu,
        &sphere(material(0.25, 0.0, 0.5)),
        settings.clone(),
        &camera,
        SIZE,
    );
    let inside: Vec<usize> = (0..grey.hdr.len())
        .filter(|&i| grey.hdr[i][1] < 0.5)
        .collect();
    // The sphere's silhouette (radius asin(1/3) at 60 degrees field of view) covers about 19% of the frame.
    assert!(
        inside.len() > grey.hdr.len() / 8,
        "the sphere covers only {} pixels",
        inside.len()
    );

    const TOLERANCE: f32 = 0.01;
    let mut worst: (f32, f32, f32) = (0.0, 0.0, 0.0);
    for metallic in [0.0, 1.0] {
        for roughness in [0.0, 0.25, 0.5, 0.75, 1.0] {
            let frame = common::render(
                gpu,
                &sphere(material(1.0, metallic, roughness)),
                settings.clone(),
                &camera,
                SIZE,
            );
            for &i in &inside {
                for &value in &frame.hdr[i][..3] {
                    let error = (value - 1.0).abs();
                    assert!(
                        error <= TOLERANCE,
                        "metallic {metallic}, roughness {roughness}: pixel {i} reads {value}, not 1 within {TOLERANCE}"
                    );
                    if error > worst.0 {
                        worst = (error, metallic, roughness);
                    }
                }
            }
        }
    }
    eprintln!(
        "white furnace: worst deviation {:.2e} (metallic {}, roughness {})",
        worst.0, worst.1, worst.2
    );
}

/// The BRDF of `shaders/common/brdf.wgsl` in f64: Lambert diffuse and GGX / height-correlated Smith /
/// Schlick specular, times the light's cosine; (diffuse, specular) for a grey base colour.
fn brdf_cos_f64(
    base: f64,
    metallic: f64,
    roughness: f64,
    n: DVec3,
    v: DVec3,
    l: DVec3,
) -> (f64, f64) {
    let n_dot_l = n.dot(l).clamp(0.0, 1.0);
    let h = (v + l).normalize();
    let n_dot_v = n.dot(v).max(1e-4);
    let n_dot_h = n.dot(h).clamp(0.0, 1.0);
    let v_dot_h = v.dot(h).clamp(0.0, 1.0);
    let a = roughness.max(0.045).powi(2);
    let a2 = a * a;
    let d = a2 / (std::f64::consts::PI * (n_dot_h * n_dot_h * (a2 - 1.0) + 1.0).powi(2));
    let gv = n_dot_l * (n_dot_v * n_dot_v * (1.0 - a2) + a2).sqrt();
    let gl = n_dot_v * (n_dot_l * n_dot_l * (1.0 - a2) + a2).sqrt();
    let vis = 0.5 / (gv + gl);
    let f0 = 0.04 * (1.0 - metallic) + base * metallic;
    let f = f0 + (1.0 - f0) * (1.0 - v_dot_h).powi(5);
    (
        base * (1.0 - metallic) / std::f64::consts::PI * n_dot_l,
        d * vis * f * n_dot_l,
    )
}

/// A plane of albedo 1 lit by one point light of intensity I: the diffuse lobe alone reads
/// (albedo / pi) I cos(theta) / d^2 (Lambert's law, inverse square) and the full BRDF reads the f64
/// evaluation of the same model, both within 2%, wherever the light's range window is above 0.999.
#[test]
fn point_light_on_a_lambertian_plane_matches_the_analytic_radiance() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let light_position = Vec3::new(0.5, 2.0, -0.5);
    let plane = Item::new(
        Shape::Plane,
        Mat4::from_scale(Vec3::new(20.0, 1.0, 20.0)),
        material(1.0, 0.0, 1.0),
    );
    let pack = common::build_pack(dir.path(), &[plane], &[common::point_light(light_position)]);
    let camera = Camera {
        position: DVec3::new(0.0, 3.0, 2.0),
        pitch: -60.0,
        ..Camera::default()
    };
    let settings = common::unit_exposure(0.0);
    let intensity = f64::from(settings.local_light_intensity());
    let range = f64::from(runtime::scene::local_light_range(
        settings.local_light_intensity(),
    ));

    let diffuse = common::render(
        gpu,
        &pack,
        RenderSettings {
            lobes: Lobes::DiffuseOnly,
            ..settings.clone()
        },
        &camera,
        SIZE,
    );
    let full = common::render(gpu, &pack, settings, &camera, SIZE);

    let (mut checked, mut worst_diffuse, mut worst_full, mut lambert_vs_full) =
        (0, 0f64, 0f64, 0f64);
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let ray = common::pixel_ray(&camera, SIZE, x, y);
            if ray.y >= -1e-3 {
                continue;
            }
            let hit = camera.position + ray * (-camera.position.y / ray.y);
            let to_light = light_position.as_dvec3() - hit;
            let d = to_light.length();
            if (1.0 - (d / range).powi(4)).powi(2) < 0.999 {
                continue;
            }
            let (l, n, v) = (to_light / d, DVec3::Y, -ray);
            let (lambert, specular) = brdf_cos_f64(1.0, 0.0, 1.0, n, v, l);
            let irradiance_scale = intensity / (d * d);
            let i = (y * SIZE.0 + x) as usize;
            let rel =
                |measured: f32, expected: f64| (f64::from(measured) - expected).abs() / expected;
            worst_diffuse = worst_diffuse.max(rel(diffuse.hdr[i][1], lambert * irradiance_scale));
            worst_full =
                worst_full.max(rel(full.hdr[i][1], (lambert + specular) * irradiance_scale));
            lambert_vs_full = lambert_vs_full.max(rel(full.hdr[i][1], lambert * irradiance_scale));
            checked += 1;
        }
    }
    eprintln!(
        "point light over {checked} pixels: diffuse lobe vs Lambert {:.3}%, full BRDF vs f64 {:.3}%, full BRDF vs Lambert alone {:.1}%",
        worst_diffuse * 100.0,
        worst_full * 100.0,
        lambert_vs_full * 100.0
    );
    assert!(
        checked > (SIZE.0 * SIZE.1 / 2) as usize,
        "only {checked} pixels see the plane"
    );
    assert!(
        worst_diffuse < 0.02,
        "diffuse lobe off Lambert's law by {:.2}%",
        worst_diffuse * 100.0
    );
    assert!(
        worst_full < 0.02,
        "full BRDF off its f64 evaluation by {:.2}%",
        worst_full * 100.0
    );
}
