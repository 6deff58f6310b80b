//! The sky's specular light measured (the report's `ibl` section and the e2e test): the lighting's
//! ambient specular reflection (`runtime::Renderer::measure_ibl`: the split-sum BRDF over the
//! prefiltered radiance cube, exactly as `shaders/lighting/ambient.wgsl` computes it) against
//! [`reference::ibl`], a Monte Carlo integral of the full GGX BRDF over the sky's radiance read along
//! every sampled direction.
//!
//! What the reference shares: the sky's radiance, read from the same sky-view LUT the cube is made
//! from (`Renderer::probe_sky`; the `sky` section measures the LUT against the f64 atmosphere), the
//! ground's model below the horizon (a Lambertian of the atmosphere's albedo under the sun and the
//! sky, evaluated in f64 here), the BRDF's model (GGX, height-correlated Smith, Schlick) and the
//! energy compensation's form. What it does not: the cube's resolution and its mips' averages, the
//! lighting's few samples of the lobe and the mip each reads, the split sum's table for the
//! compensation's albedo.

use anyhow::{Context, Result};
use formats::time_of_day::SunAngles;
use glam::{DVec3, Vec3};
use runtime::ibl::SpecularCase;
use runtime::timing::Pass;
use runtime::{Camera, Gpu, Pack, RenderSettings, Renderer, headless};

/// Samples of the reference's integral per case.
pub const SAMPLES: usize = 4096;

/// The suns the cases are measured under (elevation, azimuth): a morning sun and a low one.
pub const SUNS: [[f32; 2]; 2] = [[35.0, 140.0], [8.0, 250.0]];

/// One case's figures.
#[derive(Clone, Debug)]
pub struct CaseCheck {
    pub case: SpecularCase,
    pub sun: [f32; 2],
    pub technique: DVec3,
    pub reference: DVec3,
}

impl CaseCheck {
    fn luminance(c: DVec3) -> f64 {
        0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
    }

    /// |technique - reference| / reference, in luminance.
    pub fn relative_error(&self) -> f64 {
        let r = Self::luminance(self.reference);
        (Self::luminance(self.technique) - r).abs() / r.max(1e-9)
    }
}

/// The cases: normals up, tilted toward and away from the sun, level facing it and away, tilted
/// down (seeing the ground); views at n.v 1, 0.5 and 0.15; roughnesses 0.1 to 1; metals of F0 1
/// and 0.04 (Fresnel's share).
pub fn cases(sun_azimuth_deg: f32) -> Vec<SpecularCase> {
    // Toward the sun on the ground plane (azimuth 0 toward -z, 90 toward -x).
    let az = sun_azimuth_deg.to_radians();
    let toward = Vec3::new(-az.sin(), 0.0, -az.cos());
    let side = Vec3::Y.cross(toward).normalize();
    let tilt = |horizontal: Vec3, elevation_deg: f32| {
        let e = elevation_deg.to_radians();
        (horizontal * e.cos() + Vec3::Y * e.sin()).normalize()
    };
    let normals = [
        Vec3::Y,
        tilt(toward, 45.0),
        tilt(-toward, 45.0),
        toward,
        -toward,
        tilt(side, -30.0),
    ];
    let mut out = Vec::new();
    for normal in normals {
        // A tangent across which the view leans.
        let across = normal
            .cross(if normal.y.abs() < 0.9 { Vec3::Y } else { side })
            .normalize();
        for n_dot_v in [1.0f32, 0.5, 0.15] {
            let view = (normal * n_dot_v + across * (1.0 - n_dot_v * n_dot_v).sqrt()).normalize();
            for roughness in [0.1, 0.35, 0.6, 1.0] {
                for f0 in [1.0, 0.04] {
                    out.push(SpecularCase {
                        normal,
                        roughness,
                        view,
                        f0,
                    });
                }
            }
        }
    }
    out
}

/// The deferred lighting pass's time (ms; a GPU timestamp, or a wall-clock lap on a CPU adapter) in
/// the third frame of `camera` of `pack` with `settings` at 256x144, everything the pack has drawn:
/// what the ambient's specular lobe costs, beside the rest of the lighting.
pub fn lighting_ms<B: AsRef<[u8]>>(
    gpu: &Gpu,
    pack: &Pack<B>,
    settings: RenderSettings,
    camera: &Camera,
) -> Result<Option<f64>> {
    let mut renderer = Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, (256, 144))?;
    let stats = headless::render(gpu, &mut renderer, camera, 3).stats;
    Ok(stats
        .gpu_passes
        .iter()
        .find(|(pass, _)| *pass == Pass::LightingDeferred)
        .map(|(_, ms)| f64::from(*ms)))
}

/// Renders `camera` of `pack` (which has a sky) once under each of [`SUNS`] with `settings` (its
/// terrain, ocean and clouds left out: the cube holds the atmosphere alone) and measures every case
/// of [`cases`].
pub fn measure<B: AsRef<[u8]>>(
    gpu: &Gpu,
    pack: &Pack<B>,
    settings: RenderSettings,
    camera: &Camera,
) -> Result<Vec<CaseCheck>> {
    let atmosphere = formats::atmosphere::Atmosphere::default();
    let mut out = Vec::new();
    for [elevation_deg, azimuth_deg] in SUNS {
        let sun = SunAngles {
            elevation_deg,
            azimuth_deg,
        };
        let mut s = settings.clone();
        s.sun = Some(sun);
        // The sky alone matters here: nothing else is made.
        s.terrain.enabled = false;
        s.ocean.enabled = false;
        s.clouds.enabled = false;
        let mut renderer = Renderer::new(gpu, pack, s, headless::OUTPUT_FORMAT, (64, 36))?;
        headless::render(gpu, &mut renderer, camera, 1);
        let cases = cases(azimuth_deg);
        let technique = renderer
            .measure_ibl(gpu, &cases)
            .context("the pack's renderer has no radiance cube")?;
        // The ground's radiance: the sun through the air and the sky's irradiance from above.
        let rings = 64;
        let mut up_dirs = Vec::new();
        for i in 0..rings {
            for j in 0..rings {
                let c = 1.0 - (i as f64 + 0.5) / rings as f64;
                let s = (1.0 - c * c).sqrt();
                let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / rings as f64;
                up_dirs.push(Vec3::new(
                    (phi.cos() * s) as f32,
                    c as f32,
                    (phi.sin() * s) as f32,
                ));
            }
        }
        let up = renderer.probe_sky(gpu, &up_dirs).context("no sky")?;
        let d_omega = 2.0 * std::f64::consts::PI / (rings * rings) as f64;
        let sky_up: DVec3 = up
            .iter()
            .zip(&up_dirs)
            .map(|(l, d)| l.as_dvec3() * f64::from(d.y) * d_omega)
            .sum();
        let to_sun = sun.toward_sun();
        let altitude_km = (camera.position.y / 1000.0).max(0.0) as f32;
        let transmittance =
            runtime::sky::sun_transmittance(&atmosphere, altitude_km, to_sun).as_dvec3();
        let e_sun = f64::from(RenderSettings::default().sky.sun_illuminance_lux);
        let sun_on_ground = transmittance * e_sun * f64::from(to_sun.y.max(0.0));
        let albedo = DVec3::from(atmosphere.ground_albedo.map(f64::from));
        let ground = albedo / std::f64::consts::PI * (sun_on_ground + sky_up);
        // Every case's samples read in one probe.
        let refs: Vec<(reference::ibl::Case, Vec<reference::ibl::Sample>)> = cases
            .iter()
            .map(|case| {
                let rc = reference::ibl::Case {
                    normal: case.normal.as_dvec3(),
                    view: case.view.as_dvec3(),
                    roughness: f64::from(case.roughness),
                    f0: f64::from(case.f0),
                };
                let samples = reference::ibl::directions(&rc, SAMPLES);
                (rc, samples)
            })
            .collect();
        let dirs: Vec<Vec3> = refs
            .iter()
            .flat_map(|(_, samples)| samples.iter().map(|s| s.direction.normalize().as_vec3()))
            .collect();
        let air = renderer.probe_sky(gpu, &dirs).context("no sky")?;
        let radiance: Vec<DVec3> = air
            .iter()
            .zip(&dirs)
            .map(|(l, d)| l.as_dvec3() + if d.y < 0.0 { ground } else { DVec3::ZERO })
            .collect();
        for ((case, t), ((rc, samples), radiance)) in cases
            .iter()
            .zip(technique)
            .zip(refs.iter().zip(radiance.chunks(SAMPLES)))
        {
            out.push(CaseCheck {
                case: *case,
                sun: [elevation_deg, azimuth_deg],
                technique: t.as_dvec3(),
                reference: reference::ibl::combine(rc, samples, radiance),
            });
        }
    }
    Ok(out)
}
