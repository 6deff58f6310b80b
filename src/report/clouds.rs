//! The `clouds` section: the frame the viewer draws against the volumetric path tracer
//! (`cloud_frame`: `radiance_rel_cloudy`, `transmittance_abs_cloudy` over the cloudy pixels, per
//! view-march step count); then the GPU's march alone (its few steps growing with distance, its
//! doubling light steps) against the f64 march of the same model (4096 equal steps, a fine light
//! march), per step count: the transmittance's mean absolute error (`transmittance_mean_abs`) and the
//! radiance's relative error (`radiance_rel_err`) along rays from below, inside and above the layer,
//! a measure of convergence only; and the frame's cloud passes timed per step count and resolution.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use formats::clouds::Clouds as CloudsFile;
use glam::{DVec3, Vec3};
use runtime::clouds::{self, CloudSettings, MeasureLight};
use runtime::{Camera, RenderSettings, Renderer, headless};

use crate::Row;
use crate::cloud_frame;
use crate::output::Section;

const PLANET_RADIUS_M: f64 = 6_360_000.0;
const TIME_S: f64 = 40.0;
/// Frames timed per setting (after two to warm up).
const FRAMES: u32 = 3;

/// The plain light of the measurement: a sun 40 degrees up and a bluish ambient.
fn light() -> (MeasureLight, reference::clouds::Light) {
    let to_sun = Vec3::new(0.3, 0.643, -0.705).normalize();
    let sun = Vec3::splat(100_000.0);
    let ambient = Vec3::new(4000.0, 4500.0, 5500.0);
    (
        MeasureLight {
            to_sun,
            sun_illuminance: sun,
            ambient,
        },
        reference::clouds::Light {
            to_sun: to_sun.as_dvec3(),
            sun_illuminance: sun.as_dvec3(),
            ambient: ambient.as_dvec3(),
        },
    )
}

/// One ray's reference: transmittance and radiance.
struct Reference {
    ray: DVec3,
    transmittance: f64,
    radiance: DVec3,
}

/// Errors of a GPU march against the references: mean |T - T_ref| and mean |L - L_ref| / mean L_ref.
fn errors(gpu_result: &[[f32; 4]], references: &[Reference]) -> (f64, f64) {
    let (mut t, mut l, mut level) = (0.0, 0.0, 0.0);
    for (got, r) in gpu_result.iter().zip(references) {
        t += (f64::from(got[3]) - r.transmittance).abs();
        let g = DVec3::new(f64::from(got[0]), f64::from(got[1]), f64::from(got[2]));
        l += (g - r.radiance).abs().element_sum() / 3.0;
        level += r.radiance.element_sum() / 3.0;
    }
    let n = references.len() as f64;
    (t / n, l / level.max(1e-9))
}

pub fn measure(gpu: &runtime::Gpu, scratch: &Path, quick: bool) -> Result<Section> {
    let file = CloudsFile::default();
    let path = scratch.join("clouds.pack");
    let ground = cloud_frame::ground();
    let environment = bake::shapes::Environment {
        sky: Some(formats::pack::Sky {
            name: "sky".into(),
            skybox: None,
            sun: None,
            time: None,
        }),
        clouds: Some(file.clone()),
        ..Default::default()
    };
    let start = Instant::now();
    bake::shapes::write_with(&path, &[ground], &[], &environment)?;
    let bake_ms = start.elapsed().as_secs_f64() * 1e3;
    let pack = runtime::Pack::open(&path)?;
    let layer = pack
        .manifest()
        .clouds
        .as_ref()
        .expect("written with clouds");
    let noise = pack.cloud_noise(layer)?;
    let (gpu_light, reference_light) = light();
    let defaults = CloudSettings::default();
    let rays_per_vantage = if quick { 12 } else { 32 };
    // The references: every vantage's rays, once (the expensive part, in parallel).
    let start = Instant::now();
    let mut references: Vec<(DVec3, Vec<Reference>)> = Vec::new();
    for (_, altitude, lo, hi) in reference::clouds::VANTAGES {
        let camera = DVec3::new(1234.0, altitude, -777.0);
        let field =
            reference::clouds::Field::seen_from(&file, &noise, PLANET_RADIUS_M, camera, TIME_S);
        use rayon::prelude::*;
        let refs = reference::clouds::directions(rays_per_vantage, lo, hi)
            .into_par_iter()
            .map(|ray| {
                let m = field.march(
                    ray,
                    f64::INFINITY,
                    f64::from(defaults.max_distance_m),
                    &reference_light,
                    (f64::from(defaults.light_distance_m), 256),
                    4096,
                );
                Reference {
                    ray,
                    transmittance: m.transmittance,
                    radiance: m.radiance,
                }
            })
            .collect();
        references.push((camera, refs));
    }
    let reference_ms = start.elapsed().as_secs_f64() * 1e3;
    eprintln!("clouds: references in {:.1} s", reference_ms / 1e3);

    let step_counts: &[u32] = if quick {
        &[16, 48, 96, 192]
    } else {
        &[16, 32, 64, 96, 128, 256]
    };
    let light_counts: &[u32] = if quick { &[6] } else { &[3, 6, 12] };
    let mut rows: Vec<Row> = Vec::new();
    let mut table = String::from(
        "Per view-march steps and light-march steps: the mean absolute transmittance error and the \
         radiance's mean absolute error over its mean, against the f64 march (4096 equal steps, 256 \
         light steps), over every vantage's rays; the frame's cloud passes (march, resolve, \
         composite) at 256x144, half resolution:\n\n\
         | steps | light steps | transmittance error | radiance error | frame ms |\n\
         |---|---|---|---|---|\n",
    );
    for &light_steps in light_counts {
        for &steps in step_counts {
            let settings = CloudSettings {
                steps,
                light_steps,
                ..defaults
            };
            let model = clouds::LayerModel {
                file: file.clone(),
                settings,
                planet_radius_m: PLANET_RADIUS_M,
            };
            let (mut t_sum, mut l_sum) = (0.0, 0.0);
            for (camera, refs) in &references {
                let rays: Vec<[f32; 4]> = refs
                    .iter()
                    .map(|r| [r.ray.x as f32, r.ray.y as f32, r.ray.z as f32, 1e7])
                    .collect();
                let got = clouds::measure(gpu, &model, &noise, *camera, TIME_S, &gpu_light, &rays);
                let (t, l) = errors(&got, refs);
                t_sum += t;
                l_sum += l;
            }
            let vantages = references.len() as f64;
            let (t_error, l_error) = (t_sum / vantages, l_sum / vantages);
            let frame_ms = time_frame(gpu, &pack, &settings, (256, 144))?;
            eprintln!(
                "clouds: {steps} steps, {light_steps} light steps: T {t_error:.4}, L {:.2}%, {frame_ms:.1} ms",
                100.0 * l_error
            );
            table.push_str(&format!(
                "| {steps} | {light_steps} | {t_error:.4} | {:.2}% | {frame_ms:.1} |\n",
                100.0 * l_error
            ));
            let is_default = steps == defaults.steps && light_steps == defaults.light_steps;
            let label = if is_default {
                "default".to_string()
            } else {
                format!("{steps} steps, {light_steps} light")
            };
            let details = serde_json::json!({
                "steps": steps, "light_steps": light_steps, "rays": rays_per_vantage * 3,
                "radiance_rel_err": l_error, "transmittance_mean_abs": t_error,
            });
            // The transmittance does not depend on the light march: one row per view-step count.
            if light_steps == defaults.light_steps {
                rows.push(Row {
                    technique: "clouds",
                    setting: format!("{label}: T"),
                    gpu_ms: None,
                    cpu_ms: frame_ms,
                    error: t_error,
                    metric: "transmittance_mean_abs",
                    reference:
                        "the same field by an f64 march of 4096 equal steps (reference::clouds)"
                            .into(),
                    details: details.clone(),
                });
            }
            rows.push(Row {
                technique: "clouds",
                setting: format!("{label}: L"),
                gpu_ms: None,
                cpu_ms: frame_ms,
                error: l_error,
                metric: "radiance_rel_err",
                reference: "the same field and light by an f64 march of 4096 steps, 256 light steps"
                    .into(),
                details,
            });
        }
    }
    let mut resolution = String::from(
        "The frame's cloud passes at the default steps per resolution divisor (full-resolution \
         pixels per marched pixel along each axis), 256x144:\n\n| divisor | frame ms |\n|---|---|\n",
    );
    for divisor in [1u32, 2, 4] {
        let settings = CloudSettings {
            resolution_divisor: divisor,
            ..defaults
        };
        let ms = time_frame(gpu, &pack, &settings, (256, 144))?;
        resolution.push_str(&format!("| {divisor} | {ms:.1} |\n"));
    }
    let intro = format!(
        "The default layer (coverage {}, type {}, extinction {} /m between {} and {} m, a {}^3 shape \
         volume over {} m, a {}^3 detail volume over {} m; its noise baked in {bake_ms:.0} ms) marched \
         along {} rays from {} m below, inside and above it, lit by a sun 40 degrees up (100 klx) and \
         a uniform ambient, against the f64 march of the same baked noise (filtered as the GPU \
         does) with 4096 equal steps and a 256-step light march ({:.1} s for every reference). The \
         GPU's steps grow with distance and the light march doubles its steps over {} m; each sample \
         sits mid-step here (the frame jitters them and the temporal resolve averages). `frame ms` is \
         the wall time of the march, resolve and composite passes alone, submitted and waited for \
         (the mean of {FRAMES}).",
        file.coverage,
        file.cloud_type,
        file.extinction_per_m,
        file.bottom_m,
        file.top_m,
        file.shape_size,
        file.shape_scale_m,
        file.detail_size,
        file.detail_scale_m,
        rays_per_vantage * 3,
        "300 / 2600 / 6000",
        reference_ms / 1e3,
        defaults.light_distance_m,
    );
    let (frame_rows, frame_table, frame_intro) = frame_rows(gpu, scratch, quick)?;
    rows.splice(0..0, frame_rows);
    Ok(Section {
        technique: "clouds",
        title: "Clouds: ray-marched layer",
        intro: format!("{frame_intro}\n\n{intro}"),
        shares: "The frame rows (`radiance_rel_cloudy`, `transmittance_abs_cloudy`): the baked density \
            field alone (`reference::clouds::Field::density`, the same noise filtered as the GPU filters \
            it) and the light's model (a sun of fixed illuminance, a uniform ambient); the path tracer \
            follows every scattering order with the phase function alone, so the GPU's two-stream \
            multiple scattering, powder term, ambient ramp, light-march length, distance cap, steps, \
            half resolution, jitter, history and upsampling are all inside the error. Not measured: the \
            sky-lit frame (the sun through the atmosphere, the sky's radiance, the air in front of the \
            clouds), which the path tracer does not model. The march rows (`: T`, `: L`) share nearly \
            everything: `reference::clouds` mirrors `shaders/clouds/common.wgsl` function by function, \
            so they measure the march's convergence to its own model, not the clouds' physics.",
        rows,
        tables: vec![frame_table, table, resolution],
    })
}

/// The frame against the volumetric path tracer (`cloud_frame`), per view-march step count: rows,
/// a table and the paragraph introducing them.
fn frame_rows(
    gpu: &runtime::Gpu,
    scratch: &Path,
    quick: bool,
) -> Result<(Vec<Row>, String, String)> {
    let defaults = CloudSettings::default();
    let steps: &[u32] = if quick {
        &[32, 96]
    } else {
        &[16, 32, 64, 96, 128, 256]
    };
    let settings: Vec<CloudSettings> = steps
        .iter()
        .map(|&steps| CloudSettings { steps, ..defaults })
        .collect();
    let measured = cloud_frame::measure(gpu, scratch, &settings)?;
    let mut rows = Vec::new();
    let mut table = String::from(
        "The frame against the volumetric path tracer over the cloudy pixels, per view-march steps \
         (light steps at the default): the radiance's relative L1 error, its bias in the mean (the \
         reference's standard error of it after the sign), the transmittance's mean absolute error, \
         and the wall time of the cloud passes at 256x144:\n\n\
         | steps | radiance error | radiance bias | transmittance error | frame ms |\n\
         |---|---|---|---|---|\n",
    );
    for (clouds, e) in &measured.errors {
        eprintln!(
            "clouds: the frame at {} steps: L {:.1}% (bias {:+.1}%, reference noise {:.1}%), T {:.4}, {:.1} ms",
            clouds.steps,
            100.0 * e.radiance_rel,
            100.0 * e.radiance_bias,
            100.0 * e.reference_rel_noise,
            e.transmittance_abs,
            e.frame_ms
        );
        table.push_str(&format!(
            "| {} | {:.1}% | {:+.1}% +- {:.1}% | {:.4} | {:.1} |\n",
            clouds.steps,
            100.0 * e.radiance_rel,
            100.0 * e.radiance_bias,
            100.0 * e.bias_se,
            e.transmittance_abs,
            e.frame_ms
        ));
        let details = serde_json::json!({
            "steps": clouds.steps, "light_steps": clouds.light_steps,
            "radiance_rel_cloudy": e.radiance_rel, "transmittance_abs_cloudy": e.transmittance_abs,
            "radiance_bias": e.radiance_bias, "reference_rel_noise": e.reference_rel_noise,
            "reference_bias_se": e.bias_se, "cloudy_pixels": e.cloudy_pixels,
            "reference_paths": cloud_frame::PATHS, "views": cloud_frame::VIEWS.map(|v| v.0),
        });
        let setting = match clouds.steps == defaults.steps {
            true => "default".to_string(),
            false => format!("frame, {} steps", clouds.steps),
        };
        let reference = format!(
            "the volumetric path tracer (reference::cloud_paths), {} paths a pixel",
            cloud_frame::PATHS
        );
        for (metric, error) in [
            ("radiance_rel_cloudy", e.radiance_rel),
            ("transmittance_abs_cloudy", e.transmittance_abs),
        ] {
            rows.push(Row {
                technique: "clouds",
                setting: setting.clone(),
                gpu_ms: None,
                cpu_ms: e.frame_ms,
                error,
                metric,
                reference: reference.clone(),
                details: details.clone(),
            });
        }
    }
    let (w, h) = cloud_frame::SIZE;
    let intro = format!(
        "**The frame.** The default layer in the frame the viewer draws ({w}x{h}, the march at half \
         resolution, jittered and resolved over {} frames, upsampled and blended by the composite; \
         its light and transmittance read from the composite drawn over black and over white), from \
         below the layer (300 m, looking 40 degrees up) and above it (6 km, 45 degrees down), under \
         a scene without a sky's light (the sun 40 degrees up, 100 klx, unattenuated; a uniform \
         ambient), against a volumetric path tracer of the same density field: delta tracking, every \
         scattering order, the dual-lobe phase alone, the sun by next-event estimation with ratio-tracked \
         transmittance out of the layer, the ambient where paths leave it. Every {}th pixel along each \
         axis ({} in all) with {} paths each (the committed run took {:.0} s on two cores); the cloudy \
         pixels are those whose reference transmittance is below {}. `reference_rel_noise` in the \
         details is the most the reference's own noise adds to the radiance error.",
        defaults.history_frames + 2,
        cloud_frame::STRIDE,
        measured.pixels,
        cloud_frame::PATHS,
        measured.reference_s,
        cloud_frame::CLOUDY_BELOW,
    );
    Ok((rows, table, intro))
}

/// Wall time (ms) of the cloud passes of one frame of `pack` at `settings` and `size`, looking up at
/// the layer from the ground.
fn time_frame(
    gpu: &runtime::Gpu,
    pack: &runtime::Pack<runtime::Mmap>,
    clouds: &CloudSettings,
    size: (u32, u32),
) -> Result<f64> {
    let settings = RenderSettings {
        clouds: *clouds,
        sun: Some(formats::time_of_day::SunAngles {
            elevation_deg: 40.0,
            azimuth_deg: 150.0,
        }),
        ..RenderSettings::default()
    };
    let mut renderer = Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, size)?;
    renderer.set_time(TIME_S);
    let camera = Camera::parse("0,20,0,20,18").map_err(anyhow::Error::msg)?;
    headless::render(gpu, &mut renderer, &camera, 2);
    time_cloud_passes(gpu, &renderer)
}

/// Wall time (ms) of the cloud passes (march, resolve, composite) of `renderer`'s next frame from
/// its last camera, submitted and waited for: the mean of [`FRAMES`].
pub fn time_cloud_passes(gpu: &runtime::Gpu, renderer: &Renderer) -> Result<f64> {
    let hdr = renderer.hdr().create_view(&Default::default());
    let layer = renderer.clouds.as_ref().expect("the pack has clouds");
    let start = Instant::now();
    for _ in 0..FRAMES {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        layer.record_march(&mut encoder, None);
        layer.record_composite(&mut encoder, &hdr, None);
        gpu.queue.submit([encoder.finish()]);
        gpu.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    Ok(start.elapsed().as_secs_f64() * 1e3 / f64::from(FRAMES))
}
