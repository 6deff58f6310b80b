//! The clouds in the frame the viewer draws (half resolution, jittered, resolved over the frames its
//! history needs, upsampled and blended by the composite) against the volumetric path tracer
//! (`reference::cloud_paths`: every scattering order, the phase function alone) over the same baked
//! density field, under the light a scene without a sky gives them (its sun, unattenuated, and a
//! uniform ambient), which the path tracer evaluates exactly.
//!
//! Metrics over the cloudy pixels (reference transmittance below 0.9) of two views, from below the
//! layer and from above it: `radiance_rel_cloudy`, the sum over pixels and channels of |L - L_ref|
//! over the sum of L_ref, and `transmittance_abs_cloudy`, the mean |T - T_ref|. The frame's L and T
//! come from its composite drawn over black and over white (`CloudLayerPass::read_composite`).
//!
//! The path tracer's run (tens of minutes on two cores) is committed beside this file, its inputs
//! hashed, and `report --write-cloud-reference` regenerates it; both the quick and the full report
//! compare with it.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use formats::clouds::Clouds as CloudsFile;
use glam::{DVec3, Vec3, Vec4};
use rayon::prelude::*;
use runtime::clouds::CloudSettings;
use runtime::{Camera, RenderSettings, Renderer, headless};

use crate::committed::Committed;

/// The frame's size, and every `STRIDE`-th pixel along each axis (from `STRIDE / 2`) the reference
/// traces.
pub const SIZE: (u32, u32) = (640, 360);
pub const STRIDE: u32 = 20;
/// Paths a reference pixel.
pub const PATHS: u32 = 8192;
const TIME_S: f64 = 40.0;
/// Reference pixels whose transmittance lies below this are the cloudy ones.
pub const CLOUDY_BELOW: f64 = 0.9;
/// The views: a name and the camera (`x,y,z,yaw,pitch`).
pub const VIEWS: [(&str, &str); 2] = [
    ("below", "1234,300,-777,20,40"),
    ("above", "1234,6000,-777,200,-45"),
];

const COMMITTED: Committed = Committed {
    file: "src/report/cloud_frame_reference.json",
    flag: "--write-cloud-reference",
};

/// The sun (toward it, lux) and the ambient (nits) of the measurement.
fn light() -> reference::clouds::Light {
    reference::clouds::Light {
        to_sun: DVec3::new(0.3, 0.643, -0.705).normalize(),
        sun_illuminance: DVec3::splat(f64::from(formats::limits::DIRECTIONAL_LUX_PER_UNIT)),
        ambient: DVec3::from(runtime::settings::DEFAULT_AMBIENT_NITS.map(f64::from)),
    }
}

/// A grey ground 40 km across, under the clouds' packs.
pub fn ground() -> bake::shapes::Item {
    bake::shapes::Item::new(
        formats::scene::Shape::Plane,
        glam::Mat4::from_scale(Vec3::splat(40_000.0)),
        formats::pack::Material {
            base_color_factor: [0.3, 0.3, 0.3, 1.0],
            ..Default::default()
        },
    )
}

/// The frame's pack: a ground 40 km across, the default layer, the sun; no sky.
fn pack(scratch: &Path) -> Result<runtime::Pack<runtime::Mmap>> {
    let ground = ground();
    let to_sun = light().to_sun.as_vec3();
    let sun = formats::pack::Light {
        color: [1.0; 3],
        kind: formats::pack::LightKind::Directional {
            direction: (-to_sun).to_array(),
        },
        cast_shadows: false,
    };
    let environment = bake::shapes::Environment {
        clouds: Some(CloudsFile::default()),
        ..Default::default()
    };
    let path = scratch.join("cloud-frame.pack");
    bake::shapes::write_with(&path, &[ground], &[(Vec3::ZERO, sun)], &environment)?;
    Ok(runtime::Pack::open(&path)?)
}

/// The pixels the reference traces, row by row.
fn pixels() -> Vec<(u32, u32)> {
    let (w, h) = SIZE;
    (STRIDE / 2..h)
        .step_by(STRIDE as usize)
        .flat_map(|y| {
            (STRIDE / 2..w)
                .step_by(STRIDE as usize)
                .map(move |x| (x, y))
        })
        .collect()
}

/// The camera-relative unit direction through pixel `(x, y)`'s centre, as the clouds' passes form it.
fn pixel_direction(camera: &Camera, (x, y): (u32, u32)) -> DVec3 {
    let (w, h) = SIZE;
    let world_from_clip = camera.clip_from_world(w as f32 / h as f32).inverse();
    let ndc = (
        (x as f32 + 0.5) / w as f32 * 2.0 - 1.0,
        1.0 - (y as f32 + 0.5) / h as f32 * 2.0,
    );
    let p = world_from_clip * Vec4::new(ndc.0, ndc.1, 1.0, 1.0);
    (p.truncate() / p.w).normalize().as_dvec3()
}

fn camera(view: &str) -> Camera {
    Camera::parse(view).expect("the views parse")
}

/// The field the path tracer samples for a camera at world `position`.
fn field<'a>(
    file: &'a CloudsFile,
    noise: &formats::pack::CloudNoise<'a>,
    position: DVec3,
) -> reference::clouds::Field<'a> {
    let planet_radius_m =
        f64::from(formats::atmosphere::Atmosphere::default().bottom_radius_km) * 1000.0;
    reference::clouds::Field::seen_from(file, noise, planet_radius_m, position, TIME_S)
}

/// A hash of everything the reference depends on: the plan, the layer, the light, the baked noise
/// and the path tracer's and the field's source.
fn inputs_hash(noise: &formats::pack::CloudNoise<'_>) -> String {
    let mut hasher = blake3::Hasher::new();
    hasher.update(
        format!(
            "{SIZE:?} {STRIDE} {PATHS} {TIME_S} {VIEWS:?} {:?} {:?}",
            CloudsFile::default(),
            light()
        )
        .as_bytes(),
    );
    for bytes in [noise.shape, noise.detail, noise.weather] {
        hasher.update(bytes);
    }
    hasher.update(include_str!("../../reference/src/cloud_paths.rs").as_bytes());
    hasher.update(include_str!("../../reference/src/clouds.rs").as_bytes());
    hasher.finalize().to_hex().to_string()
}

/// Every view's reference pixels, by the path tracer (the slow part, in parallel).
fn trace(noise: &formats::pack::CloudNoise<'_>) -> Vec<reference::cloud_paths::Estimate> {
    let file = CloudsFile::default();
    let light = light();
    let pixels = pixels();
    VIEWS
        .iter()
        .enumerate()
        .flat_map(|(v, (name, view))| {
            let camera = camera(view);
            let field = field(&file, noise, camera.position);
            let start = Instant::now();
            let estimates: Vec<_> = pixels
                .par_iter()
                .enumerate()
                .map(|(i, &pixel)| {
                    let dir = pixel_direction(&camera, pixel);
                    let seed = (v * pixels.len() + i) as u64;
                    field.path_trace(dir, f64::INFINITY, &light, PATHS, seed)
                })
                .collect();
            eprintln!(
                "clouds: the path tracer's {name} view in {:.0} s",
                start.elapsed().as_secs_f64()
            );
            estimates
        })
        .collect()
}

fn noise_of(pack: &runtime::Pack<runtime::Mmap>) -> Result<formats::pack::CloudNoise<'_>> {
    let layer = pack.manifest().clouds.as_ref().context("no clouds")?;
    Ok(pack.cloud_noise(layer)?)
}

/// Runs the path tracer and commits its result (`report --write-cloud-reference`).
pub fn write_committed_reference(scratch: &Path) -> Result<()> {
    let pack = pack(scratch)?;
    let noise = noise_of(&pack)?;
    let start = Instant::now();
    let estimates: Vec<[f64; 7]> = trace(&noise)
        .iter()
        .map(|e| {
            let (l, s) = (e.radiance, e.radiance_se);
            [l.x, l.y, l.z, s.x, s.y, s.z, e.transmittance]
        })
        .collect();
    let seconds = start.elapsed().as_secs_f64();
    COMMITTED.write(
        &inputs_hash(&noise),
        serde_json::json!({ "paths": PATHS, "seconds": seconds, "estimates": estimates }),
    )?;
    eprintln!("the clouds' reference took {seconds:.0} s");
    Ok(())
}

/// The committed reference and the seconds it took.
fn committed(
    noise: &formats::pack::CloudNoise<'_>,
) -> Result<(Vec<reference::cloud_paths::Estimate>, f64)> {
    let json = COMMITTED.read(
        &inputs_hash(noise),
        "the plan, the layer, the baked noise or reference/src/cloud_paths.rs or clouds.rs",
    )?;
    let estimates: Vec<[f64; 7]> = COMMITTED.field(&json, "estimates")?;
    let expected = VIEWS.len() * pixels().len();
    if estimates.len() != expected {
        return Err(COMMITTED.mismatch(&format!(
            "{} estimates for {expected} pixels",
            estimates.len()
        )));
    }
    let seconds: f64 = COMMITTED.field(&json, "seconds")?;
    let pixels = estimates
        .iter()
        .map(|v| reference::cloud_paths::Estimate {
            radiance: DVec3::new(v[0], v[1], v[2]),
            radiance_se: DVec3::new(v[3], v[4], v[5]),
            transmittance: v[6],
            paths: PATHS,
        })
        .collect();
    Ok((pixels, seconds))
}

/// The frame's errors at one setting over the cloudy reference pixels.
pub struct FrameErrors {
    pub radiance_rel: f64,
    pub transmittance_abs: f64,
    /// (sum L - sum L_ref) / sum L_ref: the frame's bias in the mean.
    pub radiance_bias: f64,
    /// The most the reference's noise adds to `radiance_rel`: sqrt(2 / pi) times the sum of its
    /// standard errors over the sum of L_ref.
    pub reference_rel_noise: f64,
    /// The standard error of `radiance_bias` from the reference's noise.
    pub bias_se: f64,
    pub cloudy_pixels: usize,
    /// Wall time of the frame's cloud passes (march, resolve, composite), ms.
    pub frame_ms: f64,
}

/// The frame rows' measurements: one per cloud setting.
pub struct Measured {
    pub errors: Vec<(CloudSettings, FrameErrors)>,
    pub reference_s: f64,
    pub pixels: usize,
}

/// Renders each view at each of `settings` and compares its clouds with the committed reference.
pub fn measure(gpu: &runtime::Gpu, scratch: &Path, settings: &[CloudSettings]) -> Result<Measured> {
    let pack = pack(scratch)?;
    let noise = noise_of(&pack)?;
    let (reference, reference_s) = committed(&noise)?;
    let pixels = pixels();
    let mut errors = Vec::new();
    for clouds in settings {
        let render = RenderSettings {
            clouds: *clouds,
            check_finite: true,
            ..RenderSettings::default()
        };
        let exposure = f64::from(render.exposure());
        let (mut diff, mut level, mut bias, mut noise_sum, mut variance) =
            (0.0, 0.0, 0.0, 0.0, 0.0);
        let (mut t_sum, mut cloudy) = (0.0, 0usize);
        let mut frame_ms = 0.0;
        for (v, (name, view)) in VIEWS.iter().enumerate() {
            let camera = camera(view);
            let mut renderer =
                Renderer::new(gpu, &pack, render.clone(), headless::OUTPUT_FORMAT, SIZE)?;
            renderer.set_time(TIME_S);
            let frame = headless::render(gpu, &mut renderer, &camera, clouds.history_frames + 2);
            if let Some(problem) = frame.non_finite() {
                anyhow::bail!("clouds: the {name} view's frame is not finite: {problem}");
            }
            let layer = renderer.clouds.as_ref().context("the pack has clouds")?;
            let over_black = layer.read_composite(gpu, SIZE, 0.0);
            let over_white = layer.read_composite(gpu, SIZE, 1.0);
            frame_ms += crate::clouds::time_cloud_passes(gpu, &renderer)? / VIEWS.len() as f64;
            for (i, &(x, y)) in pixels.iter().enumerate() {
                let r = &reference[v * pixels.len() + i];
                if r.transmittance >= CLOUDY_BELOW {
                    continue;
                }
                let at = (y * SIZE.0 + x) as usize;
                let (black, white) = (over_black[at], over_white[at]);
                let l = DVec3::new(black[0].into(), black[1].into(), black[2].into()) / exposure;
                let t = (0..3).map(|c| f64::from(white[c] - black[c])).sum::<f64>() / 3.0;
                diff += (l - r.radiance).abs().element_sum();
                level += r.radiance.element_sum();
                bias += (l - r.radiance).element_sum();
                noise_sum += r.radiance_se.element_sum();
                variance += (r.radiance_se * r.radiance_se).element_sum();
                t_sum += (t - r.transmittance).abs();
                cloudy += 1;
            }
        }
        anyhow::ensure!(cloudy > 0, "clouds: no cloudy pixel in the views");
        let level = level.max(1e-9);
        errors.push((
            *clouds,
            FrameErrors {
                radiance_rel: diff / level,
                transmittance_abs: t_sum / cloudy as f64,
                radiance_bias: bias / level,
                reference_rel_noise: (2.0 / std::f64::consts::PI).sqrt() * noise_sum / level,
                bias_se: variance.sqrt() / level,
                cloudy_pixels: cloudy,
                frame_ms,
            },
        ));
    }
    Ok(Measured {
        errors,
        reference_s,
        pixels: VIEWS.len() * pixels.len(),
    })
}
