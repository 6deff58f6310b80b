//! The analytic-penumbra experiment (issue 6's acceptance 1, the report's `shadows` section): a thin
//! square occluder at height `h` over a plane, lit straight from above by a disk light of angular radius
//! `a`. The visible fraction of the disk across the occluder's straight edge is known in closed form
//! ([`runtime::shadows::pcss::disk_visible_fraction`]); the render's profile across the edge (the lit
//! fraction per column, averaged along the edge) is measured where it crosses 10% and 90%, and that
//! width is compared with the analytic one.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use formats::pack::{Light, LightKind, Material, Pack};
use formats::scene::Shape;
use glam::{DVec3, Mat4, Vec3};
use runtime::settings::Lobes;
use runtime::shadows::pcss::disk_visible_fraction;
use runtime::timing::Pass;
use runtime::{Camera, Gpu, RenderSettings, Renderer, headless};

/// The frame the profile is measured on.
pub const SIZE: (u32, u32) = (256, 144);
/// The camera's height above the plane, metres (under the occluder, looking straight down): 0.3, or
/// 60% of the occluder's height below that, or lower still where a pixel would span more than a
/// quarter of the analytic 10%-90% width under a disk of `angular_radius` radians (the sun's own
/// penumbrae, a few millimetres wide).
fn camera_height(occluder: f64, angular_radius: f64) -> f64 {
    let distance = occluder - f64::from(THICKNESS) / 2.0;
    let fov_y = f64::from(Camera::default().fov_y).to_radians();
    let view_width_per_height = 2.0 * (fov_y / 2.0).tan() * f64::from(SIZE.0) / f64::from(SIZE.1);
    let quarter_width = analytic_width(distance, angular_radius) / 4.0;
    let close_enough = quarter_width * f64::from(SIZE.0) / view_width_per_height;
    (0.6 * occluder).min(0.3).min(close_enough)
}
/// The occluder's thickness, metres.
const THICKNESS: f32 = 0.01;
const ALBEDO: f32 = 0.5;

/// One measured penumbra.
#[derive(Clone, Debug)]
pub struct Penumbra {
    /// The receiver's distance below the occluder's lower face, metres.
    pub distance: f64,
    /// Width between the 10% and 90% crossings, metres.
    pub measured: f64,
    pub analytic: f64,
    /// Root-mean-square difference of each pixel's lit fraction from the analytic fraction, over the
    /// pixels within 1.5 penumbra half-widths of the edge: the filter's noise and bias, pixel by pixel.
    pub rms_fraction_error: f64,
    /// Wall time of one frame with its cascades drawn (submission to read-back), ms.
    pub frame_ms: f64,
    /// The shadow and lighting passes' GPU time, ms, where the adapter has timestamps.
    pub gpu_ms: Option<f64>,
}

impl Penumbra {
    pub fn relative_error(&self) -> f64 {
        (self.measured - self.analytic).abs() / self.analytic
    }
}

/// Where `fraction` of the disk is visible, metres from the geometric edge (bisection: the fraction
/// rises monotonically across the penumbra).
fn analytic_crossing(fraction: f64, distance: f64, angular_radius: f64) -> f64 {
    let half = distance * angular_radius.tan() * 1.01;
    let (mut lo, mut hi) = (-half, half);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let f = f64::from(disk_visible_fraction(
            mid as f32,
            distance as f32,
            angular_radius as f32,
        ));
        if f < fraction {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The analytic 10%-90% width of the penumbra at `distance` under a disk of `angular_radius` radians.
pub fn analytic_width(distance: f64, angular_radius: f64) -> f64 {
    analytic_crossing(0.9, distance, angular_radius)
        - analytic_crossing(0.1, distance, angular_radius)
}

/// The first place, scanning `profile` ((x, fraction) in increasing x), where it rises through
/// `level`, linearly interpolated.
fn crossing(profile: &[(f64, f64)], level: f64) -> Option<f64> {
    profile.windows(2).find_map(|w| {
        let ((x0, f0), (x1, f1)) = (w[0], w[1]);
        (f0 < level && f1 >= level).then(|| x0 + (level - f0) / (f1 - f0) * (x1 - x0))
    })
}

/// Writes the scene's pack: the plane, the occluder (2 m square, covering x < 0, its lower face
/// `height - THICKNESS / 2` up) and a casting directional light straight down.
fn pack(scratch: &Path, height: f64) -> Result<Pack<runtime::Mmap>> {
    let material = Material {
        base_color_factor: [ALBEDO, ALBEDO, ALBEDO, 1.0],
        metallic_factor: 0.0,
        roughness_factor: 1.0,
        ..Material::default()
    };
    let items = [
        bake::shapes::Item::new(
            Shape::Plane,
            Mat4::from_scale(Vec3::new(20.0, 1.0, 20.0)),
            material.clone(),
        ),
        bake::shapes::Item::new(
            Shape::Cube,
            Mat4::from_translation(Vec3::new(-1.0, height as f32, 0.0))
                * Mat4::from_scale(Vec3::new(1.0, THICKNESS / 2.0, 1.0)),
            material,
        ),
    ];
    let sun = Light {
        color: [1.0; 3],
        kind: LightKind::Directional {
            direction: [0.0, -1.0, 0.0],
        },
        cast_shadows: true,
    };
    let path = scratch.join(format!("penumbra-{height}.pack"));
    bake::shapes::write(&path, &items, &[(Vec3::ZERO, sun)], None)?;
    Ok(Pack::open(&path)?)
}

/// Settings of the experiment: `settings` with the light's angular radius, diffuse light alone at
/// exposure 1, no ambient and no bounce, so a pixel reads its visible fraction times the lit value.
pub fn experiment_settings(
    mut settings: RenderSettings,
    angular_radius_deg: f32,
) -> RenderSettings {
    settings.shadows.sun_angular_radius_deg = Some(angular_radius_deg);
    settings.lobes = Lobes::DiffuseOnly;
    settings.exposure_ev100 = RenderSettings::ev100_for_exposure(1.0);
    settings.ambient = runtime::settings::Ambient::Uniform([0.0; 3]);
    settings.rsm.enabled = false;
    settings
}

/// The sun's angular radius `settings` draw its shadows with, radians.
fn sun_angular_radius(settings: &RenderSettings) -> f64 {
    let degrees = settings
        .shadows
        .sun_angular_radius_deg
        .unwrap_or(formats::atmosphere::Atmosphere::default().sun_angular_radius_deg);
    f64::from(degrees).to_radians()
}

/// Renders and measures the penumbra under an occluder at `height` metres with `settings` (see
/// [`experiment_settings`]); the pack is written to `scratch`.
pub fn measure(
    gpu: &Gpu,
    scratch: &Path,
    height: f64,
    settings: &RenderSettings,
) -> Result<Penumbra> {
    let pack = pack(scratch, height)?;
    let angular_radius = sun_angular_radius(settings);
    let lit = f64::from(ALBEDO) / std::f64::consts::PI * f64::from(settings.sun_illuminance);
    let mut renderer = Renderer::new(gpu, &pack, settings.clone(), headless::OUTPUT_FORMAT, SIZE)?;
    let above = camera_height(height, angular_radius);
    let camera = Camera {
        position: DVec3::new(0.0, above, 0.0),
        pitch: -90.0,
        // A close camera's near plane comes closer too, so the receiver stays in view.
        near: Camera::default().near.min(0.25 * above as f32),
        ..Camera::default()
    };
    // A warm-up frame, then the measured one; then the timed ones, the camera moving by half a
    // millimetre each time so the cascades are drawn again (a still camera would reuse them).
    headless::render(gpu, &mut renderer, &camera, 1);
    let frame = headless::render(gpu, &mut renderer, &camera, 1);
    const TIMED: u32 = 4;
    let start = Instant::now();
    let mut timed = None;
    for k in 0..TIMED {
        let moved = Camera {
            position: camera.position + DVec3::new(0.0005 * f64::from(k % 2 + 1), 0.0, 0.0),
            ..camera
        };
        timed = Some(headless::render(gpu, &mut renderer, &moved, 1).stats);
    }
    let frame_ms = start.elapsed().as_secs_f64() * 1e3 / f64::from(TIMED);
    let gpu_ms = {
        let passes: Vec<f64> = timed
            .expect("timed frames")
            .gpu_passes
            .iter()
            .filter(|(pass, _)| matches!(*pass, Pass::Shadows | Pass::LightingDeferred))
            .map(|(_, ms)| f64::from(*ms))
            .collect();
        (!passes.is_empty()).then(|| passes.iter().sum())
    };

    // Straight down with yaw 0: image x is world x, the occluder's edge runs along the image's columns.
    let tan_half = (f64::from(camera.fov_y).to_radians() / 2.0).tan();
    let aspect = f64::from(SIZE.0) / f64::from(SIZE.1);
    let profile: Vec<(f64, f64)> = (0..SIZE.0)
        .map(|x| {
            let ndc = (f64::from(x) + 0.5) / f64::from(SIZE.0) * 2.0 - 1.0;
            let world_x = ndc * tan_half * aspect * above;
            let mean = (0..SIZE.1)
                .map(|y| f64::from(frame.hdr[(y * SIZE.0 + x) as usize][1]))
                .sum::<f64>()
                / f64::from(SIZE.1);
            (world_x, mean / lit)
        })
        .collect();
    let distance = height - f64::from(THICKNESS) / 2.0;
    let reach = 1.5 * distance * angular_radius.tan();
    let (mut sum, mut count) = (0.0, 0usize);
    for (x, &(world_x, _)) in profile.iter().enumerate() {
        if world_x.abs() > reach {
            continue;
        }
        let expected = f64::from(disk_visible_fraction(
            world_x as f32,
            distance as f32,
            angular_radius as f32,
        ));
        for y in 0..SIZE.1 {
            let fraction = f64::from(frame.hdr[(y * SIZE.0 + x as u32) as usize][1]) / lit;
            sum += (fraction - expected).powi(2);
            count += 1;
        }
    }
    let rms_fraction_error = if count > 0 {
        (sum / count as f64).sqrt()
    } else {
        f64::INFINITY
    };
    let measured = match (crossing(&profile, 0.1), crossing(&profile, 0.9)) {
        (Some(a), Some(b)) => b - a,
        // No crossing in view: as wrong as a penumbra can be.
        _ => f64::INFINITY,
    };
    Ok(Penumbra {
        distance,
        measured,
        analytic: analytic_width(distance, angular_radius),
        rms_fraction_error,
        frame_ms,
        gpu_ms,
    })
}

/// A soft-shadow case PCSS approximates (issue 26): blockers at heights of their own, an oblique sun,
/// a tilted receiver, against [`reference::bounce::visible_fraction`]'s ray-traced disk.
#[derive(Clone, Debug)]
pub struct HardCase {
    pub name: &'static str,
    /// The sun's elevation and azimuth (from +x toward +z), degrees.
    pub sun_elevation_deg: f32,
    pub sun_azimuth_deg: f32,
    /// Each blocker: a box's centre and half extents, metres.
    pub blockers: Vec<(Vec3, Vec3)>,
    /// The receiving plane's tilt about z, degrees (it passes through the origin).
    pub receiver_tilt_deg: f32,
}

/// The cases measured: the easy one (to compare with), an oblique sun, two overlapping blockers at
/// different heights, a tilted receiver; each has an edge of shadow through the view.
pub fn hard_cases() -> Vec<HardCase> {
    let slab = |centre: [f32; 3], half: [f32; 3]| (Vec3::from(centre), Vec3::from(half));
    vec![
        HardCase {
            name: "the easy case: sun straight down, blocker 1 m up",
            sun_elevation_deg: 90.0,
            sun_azimuth_deg: 0.0,
            blockers: vec![slab([-1.0, 1.0, 0.0], [1.0, 0.005, 1.0])],
            receiver_tilt_deg: 0.0,
        },
        HardCase {
            name: "oblique sun (45 deg), blocker 1 m up",
            sun_elevation_deg: 45.0,
            sun_azimuth_deg: 0.0,
            // Covers x in [-1, 1] at 1 m; its shadow's edge falls at x = 0.
            blockers: vec![slab([0.0, 1.0, 0.0], [1.0, 0.005, 1.0])],
            receiver_tilt_deg: 0.0,
        },
        HardCase {
            name: "two blockers, 0.6 and 2 m up, crossing",
            sun_elevation_deg: 90.0,
            sun_azimuth_deg: 0.0,
            blockers: vec![
                slab([-1.0, 0.6, 0.0], [1.0, 0.005, 2.0]),
                slab([0.0, 2.0, -1.0], [2.0, 0.005, 1.0]),
            ],
            receiver_tilt_deg: 0.0,
        },
        HardCase {
            name: "tilted receiver (30 deg), blocker 1 m up",
            sun_elevation_deg: 90.0,
            sun_azimuth_deg: 0.0,
            blockers: vec![slab([-1.0, 1.0, 0.0], [1.0, 0.005, 1.0])],
            receiver_tilt_deg: 30.0,
        },
    ]
}

impl HardCase {
    fn to_sun(&self) -> Vec3 {
        let (e, a) = (
            self.sun_elevation_deg.to_radians(),
            self.sun_azimuth_deg.to_radians(),
        );
        Vec3::new(e.cos() * a.cos(), e.sin(), e.cos() * a.sin())
    }

    fn receiver_normal(&self) -> Vec3 {
        Mat4::from_rotation_z(self.receiver_tilt_deg.to_radians()).transform_vector3(Vec3::Y)
    }

    fn items(&self) -> Vec<bake::shapes::Item> {
        let material = Material {
            base_color_factor: [ALBEDO, ALBEDO, ALBEDO, 1.0],
            metallic_factor: 0.0,
            roughness_factor: 1.0,
            ..Material::default()
        };
        let receiver = bake::shapes::Item::new(
            Shape::Plane,
            Mat4::from_rotation_z(self.receiver_tilt_deg.to_radians())
                * Mat4::from_scale(Vec3::new(20.0, 1.0, 20.0)),
            material.clone(),
        );
        std::iter::once(receiver)
            .chain(self.blockers.iter().map(|&(centre, half)| {
                bake::shapes::Item::new(
                    Shape::Cube,
                    Mat4::from_translation(centre) * Mat4::from_scale(half),
                    material.clone(),
                )
            }))
            .collect()
    }
}

/// A hard case measured: the lit fraction pixel by pixel against the ray-traced one.
#[derive(Clone, Debug)]
pub struct HardMeasured {
    /// Mean |GPU - traced| lit fraction over the penumbra's pixels (traced between 2% and 98%).
    pub penumbra_fraction_err: f64,
    /// The same over the pixels the traced disk sees whole or not at all (acne, leaks, overreach).
    pub outside_fraction_err: f64,
    pub penumbra_pixels: usize,
    /// Mean GPU - traced lit fraction over the penumbra's pixels: above 0, the GPU's shadow is lighter
    /// there (too narrow or shifted toward the umbra), below, darker.
    pub penumbra_signed_err: f64,
    /// Wall time of the frame, ms.
    pub frame_ms: f64,
}

/// Renders `case` with `settings` (see [`experiment_settings`]) and measures its lit fraction at
/// every second pixel of every second row of the receiver against the ray-traced disk.
pub fn measure_hard(
    gpu: &Gpu,
    scratch: &Path,
    case: &HardCase,
    settings: &RenderSettings,
) -> Result<HardMeasured> {
    use rayon::prelude::*;
    let to_sun = case.to_sun();
    let sun = Light {
        color: [1.0; 3],
        kind: LightKind::Directional {
            direction: (-to_sun).to_array(),
        },
        cast_shadows: true,
    };
    let file: String = case
        .name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect();
    let path = scratch.join(format!("penumbra-hard-{file}.pack"));
    bake::shapes::write(&path, &case.items(), &[(Vec3::ZERO, sun)], None)?;
    let pack = Pack::open(&path)?;
    let angular_radius = sun_angular_radius(settings);
    let mut renderer = Renderer::new(gpu, &pack, settings.clone(), headless::OUTPUT_FORMAT, SIZE)?;
    let camera = Camera {
        position: DVec3::new(0.0, 0.4, 0.0),
        pitch: -90.0,
        ..Camera::default()
    };
    headless::render(gpu, &mut renderer, &camera, 1);
    let start = Instant::now();
    let frame = headless::render(gpu, &mut renderer, &camera, 1);
    let frame_ms = start.elapsed().as_secs_f64() * 1e3;
    let surfaces = renderer.read_surfaces(gpu, &camera);
    // The blockers' triangles, for the reference (the receiver cannot shadow itself: a plane).
    let triangles = crate::bounce::triangles(&case.items()[1..]);
    let normal = case.receiver_normal();
    let lit = f64::from(ALBEDO) / std::f64::consts::PI
        * f64::from(settings.sun_illuminance)
        * f64::from(normal.dot(to_sun).max(0.0));
    let pixels: Vec<usize> = (0..SIZE.1)
        .step_by(2)
        .flat_map(|y| {
            (0..SIZE.0)
                .step_by(2)
                .map(move |x| (y * SIZE.0 + x) as usize)
        })
        .filter(|&k| {
            surfaces[k].is_some_and(|(p, n)| {
                let world = p.as_dvec3() + camera.position;
                n.dot(normal) > 0.99 && world.dot(normal.as_dvec3()).abs() < 1e-3
            })
        })
        .collect();
    let pairs: Vec<(f64, f64)> = pixels
        .par_iter()
        .map(|&k| {
            let (p, _) = surfaces[k].expect("filtered");
            let world = p.as_dvec3() + camera.position + normal.as_dvec3() * 1e-4;
            let traced = reference::bounce::visible_fraction(
                &triangles,
                world,
                to_sun.as_dvec3(),
                angular_radius,
                1024,
            );
            (f64::from(frame.hdr[k][1]) / lit, traced)
        })
        .collect();
    let (mut penumbra, mut outside) = ((0.0, 0usize), (0.0, 0usize));
    let mut signed = 0.0;
    for &(gpu, traced) in &pairs {
        if traced > 0.02 && traced < 0.98 {
            signed += gpu - traced;
        }
        let slot = match traced > 0.02 && traced < 0.98 {
            true => &mut penumbra,
            false => &mut outside,
        };
        slot.0 += (gpu - traced).abs();
        slot.1 += 1;
    }
    Ok(HardMeasured {
        penumbra_fraction_err: penumbra.0 / penumbra.1.max(1) as f64,
        outside_fraction_err: outside.0 / outside.1.max(1) as f64,
        penumbra_pixels: penumbra.1,
        penumbra_signed_err: signed / penumbra.1.max(1) as f64,
        frame_ms,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_analytic_width_is_most_of_the_full_penumbra() {
        let a = 2f64.to_radians();
        for d in [0.5, 1.0, 4.0] {
            let full = 2.0 * d * a.tan();
            let w = analytic_width(d, a);
            // A disk's 10-90 chord band is about 0.61 of its diameter.
            assert!(w > 0.55 * full && w < 0.7 * full, "{d}: {w} of {full}");
        }
        let profile = [(0.0, 0.0), (1.0, 0.2), (2.0, 1.0)];
        assert_eq!(crossing(&profile, 0.1), Some(0.5));
        assert_eq!(crossing(&profile, 0.6), Some(1.5));
        assert_eq!(crossing(&profile, 1.1), None);
    }
}
