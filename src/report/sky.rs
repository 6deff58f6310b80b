//! The sky (technique `sky`): the radiance the renderer draws (its sky-view LUT, read by the probe
//! program as the sky pass reads it) against `reference::sky` (f64 quadrature for single scattering, path
//! tracing for multiple scattering), over sun elevations, observer altitudes and view directions, at the
//! default settings and sweeps of LUT size and sample counts. Metric `mean_rel_radiance`: the mean over
//! cases and directions of |L - L_ref|_1 / max(|L_ref|_1, 1% of the case's mean |L_ref|_1) (RGB; the
//! floor keeps black space seen from 100 km from dividing by zero). From the ground, views below the
//! horizon meet it at once: there the directions cover the upper hemisphere.

use std::time::Instant;

use anyhow::Result;
use formats::atmosphere::Atmosphere;
use glam::{DVec3, Vec3};
use rayon::prelude::*;
use runtime::sky::{SkyLuts, SkySettings, SkyView};

use crate::Row;
use crate::committed::Committed;
use crate::output::Section;

/// A unit vector at `elevation` above the horizon and `azimuth` (0 toward -Z, 90 toward -X).
fn direction(elevation_deg: f64, azimuth_deg: f64) -> DVec3 {
    let (e, a) = (elevation_deg.to_radians(), azimuth_deg.to_radians());
    DVec3::new(-a.sin() * e.cos(), e.sin(), -a.cos() * e.cos())
}

struct Plan {
    suns: Vec<f64>,
    altitudes: Vec<f64>,
    /// Over the whole sphere, for observers above the ground.
    directions: Vec<DVec3>,
    /// As many over the upper hemisphere, for observers on the ground (below the horizon they meet
    /// it at once: no sky there).
    sky_directions: Vec<DVec3>,
    paths: usize,
}

/// Twilight skies are lit by a thin sunlit layer few walks reach: they get this many times the walks.
const TWILIGHT_PATHS: usize = 8;

impl Plan {
    fn paths_at(&self, sun_elevation_deg: f64) -> usize {
        match sun_elevation_deg < 0.0 {
            true => self.paths * TWILIGHT_PATHS,
            false => self.paths,
        }
    }

    /// Every (sun elevation, altitude) case.
    fn cases(&self) -> Vec<(f64, f64)> {
        self.suns
            .iter()
            .flat_map(|&s| self.altitudes.iter().map(move |&a| (s, a)))
            .collect()
    }

    /// Every (case, direction) the reference computes, in order.
    fn jobs(&self) -> Vec<(usize, usize)> {
        self.cases()
            .iter()
            .enumerate()
            .flat_map(|(c, &(_, altitude))| {
                (0..self.directions_at(altitude).len()).map(move |d| (c, d))
            })
            .collect()
    }

    /// The reference at every job, `plan.paths` walks a direction (times [`TWILIGHT_PATHS`] at
    /// twilight).
    fn references(&self, atmosphere: &Atmosphere) -> Vec<reference::sky::Estimate> {
        let sky = reference::sky::Sky::new(atmosphere);
        let cases = self.cases();
        self.jobs()
            .par_iter()
            .map(|&(c, d)| {
                let (sun, altitude) = cases[c];
                let seed = (c * 100_000 + d) as u64;
                let view = self.directions_at(altitude)[d];
                sky.radiance(
                    altitude,
                    view,
                    direction(sun, 0.0),
                    self.paths_at(sun),
                    seed,
                )
            })
            .collect()
    }

    /// A hash of everything the reference's values depend on: the plan, the atmosphere and the
    /// reference's own source.
    fn inputs_hash(&self, atmosphere: &Atmosphere) -> String {
        let mut hasher = blake3::Hasher::new();
        hasher.update(format!("{atmosphere:?}").as_bytes());
        hasher.update(
            format!(
                "{:?} {:?} {:?} {:?} {} {TWILIGHT_PATHS}",
                self.suns, self.altitudes, self.directions, self.sky_directions, self.paths
            )
            .as_bytes(),
        );
        hasher.update(include_str!("../../reference/src/sky.rs").as_bytes());
        hasher.finalize().to_hex().to_string()
    }

    fn directions_at(&self, altitude_km: f64) -> &[DVec3] {
        match altitude_km < 0.1 {
            true => &self.sky_directions,
            false => &self.directions,
        }
    }
}

/// The quick report's reference, computed once with [`COMMITTED_PATHS`] walks a direction and
/// committed, so the quick report (CI's) decides the 2% bound without its own few walks' noise
/// (3.9% at 96 walks, about 0.27% at 20 480); `report --write-sky-reference` regenerates it (about
/// 35 minutes on two cores). A file whose inputs' hash differs from the code's is refused: stale.
const COMMITTED: Committed = Committed {
    file: "src/report/sky_quick_reference.json",
    flag: "--write-sky-reference",
};
const COMMITTED_PATHS: usize = 20_480;

/// The quick plan with the committed reference's walks.
fn committed_plan() -> Plan {
    Plan {
        paths: COMMITTED_PATHS,
        ..plan(true)
    }
}

/// Computes the quick report's reference and writes it to the committed file.
pub fn write_committed_reference() -> Result<()> {
    let atmosphere = Atmosphere::default();
    let plan = committed_plan();
    let start = Instant::now();
    let estimates = plan.references(&atmosphere);
    let values: Vec<[f64; 9]> = estimates
        .iter()
        .map(|e| {
            let (s, m, x) = (e.single, e.multiple, e.multiple_error);
            [s.x, s.y, s.z, m.x, m.y, m.z, x.x, x.y, x.z]
        })
        .collect();
    let seconds = start.elapsed().as_secs_f64();
    COMMITTED.write(
        &plan.inputs_hash(&atmosphere),
        serde_json::json!({ "paths": COMMITTED_PATHS, "seconds": seconds, "estimates": values }),
    )?;
    eprintln!("the sky's reference took {seconds:.0} s");
    Ok(())
}

/// The committed reference, checked against the code's inputs.
fn committed_reference() -> Result<Vec<reference::sky::Estimate>> {
    let atmosphere = Atmosphere::default();
    let plan = committed_plan();
    let json = COMMITTED.read(
        &plan.inputs_hash(&atmosphere),
        "the plan, the atmosphere or reference/src/sky.rs",
    )?;
    let estimates: Vec<[f64; 9]> = COMMITTED.field(&json, "estimates")?;
    if estimates.len() != plan.jobs().len() {
        return Err(COMMITTED.mismatch(&format!(
            "{} estimates for {} directions",
            estimates.len(),
            plan.jobs().len()
        )));
    }
    Ok(estimates
        .iter()
        .map(|v| reference::sky::Estimate {
            single: DVec3::new(v[0], v[1], v[2]),
            multiple: DVec3::new(v[3], v[4], v[5]),
            multiple_error: DVec3::new(v[6], v[7], v[8]),
        })
        .collect())
}

fn plan(quick: bool) -> Plan {
    let (suns, altitudes, rings, sectors, paths) = match quick {
        true => (vec![-4.0, 10.0, 60.0], vec![0.0, 10.0], 8, 8, 96),
        false => (
            vec![-4.0, 0.0, 2.0, 10.0, 30.0, 60.0, 90.0],
            vec![0.0, 1.0, 10.0, 100.0],
            25,
            20,
            1024,
        ),
    };
    // Rings uniform in sin(elevation) (equal solid angle) from `low` to 0.98, sectors offset so no
    // view hits the sun.
    let rings_from = |low: f64| {
        let mut directions = Vec::new();
        for i in 0..rings {
            let s = low + (0.98 - low) * (i as f64 + 0.5) / rings as f64;
            for j in 0..sectors {
                let azimuth = (j as f64 + 0.37) / sectors as f64 * 360.0;
                directions.push(direction(s.asin().to_degrees(), azimuth));
            }
        }
        directions
    };
    Plan {
        suns,
        altitudes,
        directions: rings_from(-0.98),
        sky_directions: rings_from(0.0),
        paths,
    }
}

/// The settings swept, by name; the first is the shipped default.
fn settings() -> Vec<(String, SkySettings)> {
    let d = SkySettings::default();
    vec![
        ("default".into(), d),
        (
            "sky-view 96x54".into(),
            SkySettings {
                skyview_size: (96, 54),
                ..d
            },
        ),
        (
            "sky-view 384x216".into(),
            SkySettings {
                skyview_size: (384, 216),
                ..d
            },
        ),
        (
            "sky-view 10 steps".into(),
            SkySettings {
                skyview_steps: 10,
                ..d
            },
        ),
        (
            "sky-view 60 steps".into(),
            SkySettings {
                skyview_steps: 60,
                ..d
            },
        ),
        (
            "transmittance 64x16, 10 steps".into(),
            SkySettings {
                transmittance_size: (64, 16),
                transmittance_steps: 10,
                ..d
            },
        ),
        (
            "multiple-scattering LUT 32x32".into(),
            SkySettings {
                multiscattering_size: (32, 32),
                ..d
            },
        ),
        (
            "multiple scattering to order 4".into(),
            SkySettings {
                multiscattering_orders: 3,
                ..d
            },
        ),
        (
            "multiple scattering off".into(),
            SkySettings {
                multiple_scattering: false,
                ..d
            },
        ),
    ]
}

/// |L - L_ref|_1 over |L_ref|_1, the latter no less than `floor` (where the reference is black, e.g.
/// space seen from the top of the atmosphere, errors count against a dim sky instead of 0).
fn relative(gpu: Vec3, reference: DVec3, floor: f64) -> f64 {
    let d = (gpu.as_dvec3() - reference).abs();
    (d.x + d.y + d.z) / (reference.x + reference.y + reference.z).max(floor)
}

/// 1% of the case's mean reference radiance (|.|_1): the floor of [`relative`].
fn floor_of(references: &[DVec3]) -> f64 {
    let mean = references.iter().map(|r| r.x + r.y + r.z).sum::<f64>() / references.len() as f64;
    (0.01 * mean).max(1e-12)
}

/// GPU and wall time of one sky-view LUT update, ms, the median of 7.
fn time_skyview(gpu: &runtime::Gpu, luts: &SkyLuts) -> (Option<f64>, f64) {
    let device = &gpu.device;
    let queries = gpu.timestamps.then(|| {
        device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("report.sky"),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        })
    });
    let buffer = |usage| {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("report.sky.timestamps"),
            size: 16,
            usage,
            mapped_at_creation: false,
        })
    };
    let resolve = buffer(wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC);
    let readback = buffer(wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST);
    let (mut gpu_ms, mut cpu_ms) = (Vec::new(), Vec::new());
    for _ in 0..7 {
        let start = Instant::now();
        let mut encoder = device.create_command_encoder(&Default::default());
        let writes = queries.as_ref().map(|q| wgpu::ComputePassTimestampWrites {
            query_set: q,
            beginning_of_pass_write_index: Some(0),
            end_of_pass_write_index: Some(1),
        });
        luts.record_skyview(&mut encoder, writes);
        if let Some(q) = &queries {
            encoder.resolve_query_set(q, 0..2, &resolve, 0);
            encoder.copy_buffer_to_buffer(&resolve, 0, &readback, 0, 16);
        }
        gpu.queue.submit([encoder.finish()]);
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .expect("the device is alive");
        cpu_ms.push(start.elapsed().as_secs_f64() * 1e3);
        if queries.is_some() {
            let slice = readback.slice(..);
            slice.map_async(wgpu::MapMode::Read, |_| {});
            device
                .poll(wgpu::PollType::wait_indefinitely())
                .expect("the device is alive");
            let ticks: Vec<u64> =
                bytemuck::pod_collect_to_vec(&slice.get_mapped_range().expect("mapped above"));
            readback.unmap();
            let period = f64::from(gpu.queue.get_timestamp_period());
            gpu_ms.push(ticks[1].saturating_sub(ticks[0]) as f64 * period / 1e6);
        }
    }
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let gpu = (!gpu_ms.is_empty()).then(|| median(gpu_ms));
    (gpu, median(cpu_ms))
}

pub fn measure(gpu: &runtime::Gpu, quick: bool) -> Result<Section> {
    let atmosphere = Atmosphere::default();
    let plan = match quick {
        true => committed_plan(),
        false => plan(false),
    };
    let cases = plan.cases();
    let jobs = plan.jobs();
    let start = Instant::now();
    let flat = match quick {
        true => {
            eprintln!(
                "sky: the committed reference ({}), {COMMITTED_PATHS} paths each",
                COMMITTED.file
            );
            committed_reference()?
        }
        false => {
            eprintln!(
                "sky: reference for {} cases x {} directions, {} paths each",
                cases.len(),
                plan.directions.len(),
                plan.paths
            );
            plan.references(&atmosphere)
        }
    };
    // The reference's own noise: the mean over every direction of its multiple scattering's standard
    // error relative to its radiance (|.|_1, floored as the errors are), which the measured mean
    // relative error carries on top of the LUT's.
    let noise = {
        let relative_noise: Vec<f64> = flat
            .iter()
            .map(|e| {
                let sum = |v: DVec3| v.x + v.y + v.z;
                sum(e.multiple_error) / sum(e.total()).max(1e-12)
            })
            .collect();
        relative_noise.iter().sum::<f64>() / relative_noise.len() as f64
    };
    eprintln!("sky: reference noise {:.3}%", 100.0 * noise);
    // Per case, in direction order.
    let mut references: Vec<Vec<DVec3>> = vec![Vec::new(); cases.len()];
    for (&(c, _), r) in jobs.iter().zip(flat) {
        references[c].push(r.total());
    }
    let reference_s = start.elapsed().as_secs_f64();
    eprintln!("sky: reference took {reference_s:.1} s");

    let mut rows = Vec::new();
    let mut case_table = String::new();
    for (name, setting) in settings() {
        let view = |(sun, altitude): (f64, f64)| SkyView {
            sun_direction: direction(sun, 0.0).as_vec3(),
            altitude_km: altitude as f32,
        };
        let luts = SkyLuts::new(gpu, &atmosphere, setting, &view(cases[0]));
        let (mut sum, mut count, mut max) = (0.0, 0usize, 0.0f64);
        let mut per_case = Vec::new();
        for (c, &case) in cases.iter().enumerate() {
            luts.set_view(&gpu.queue, &atmosphere, &view(case));
            let directions: Vec<Vec3> = plan
                .directions_at(case.1)
                .iter()
                .map(|d| d.as_vec3())
                .collect();
            let rendered = luts.probe(gpu, &directions);
            let case_references = &references[c];
            let floor = floor_of(case_references);
            let errors: Vec<f64> = rendered
                .iter()
                .zip(case_references)
                .map(|(l, r)| match l.is_finite() {
                    true => relative(*l, *r, floor),
                    false => f64::INFINITY,
                })
                .collect();
            let case_mean = errors.iter().sum::<f64>() / errors.len() as f64;
            let case_max = errors.iter().copied().fold(0.0, f64::max);
            sum += errors.iter().sum::<f64>();
            count += errors.len();
            max = max.max(case_max);
            per_case.push(serde_json::json!({
                "sun_elevation_deg": case.0, "altitude_km": case.1,
                "mean_rel_radiance": case_mean, "max_rel_radiance": case_max,
                "directions": errors.len(),
            }));
            if name == "default" {
                case_table.push_str(&format!(
                    "| {} | {} | {:.2}% | {:.2}% | {} |\n",
                    case.0,
                    case.1,
                    100.0 * case_mean,
                    100.0 * case_max,
                    errors.len()
                ));
            }
        }
        luts.set_view(&gpu.queue, &atmosphere, &view(cases[0]));
        let (gpu_ms, cpu_ms) = time_skyview(gpu, &luts);
        let error = sum / count as f64;
        eprintln!(
            "sky: {name}: mean {:.2}%, max {:.2}%, {}",
            100.0 * error,
            100.0 * max,
            gpu_ms.map_or("no GPU timestamps".into(), |ms| format!("{ms:.3} ms GPU"))
        );
        let mut details = serde_json::json!({
            "reference_rel_noise": noise,
            "max_rel_radiance": max,
            "skyview_size": [setting.skyview_size.0, setting.skyview_size.1],
            "skyview_steps": setting.skyview_steps,
            "transmittance_size": [setting.transmittance_size.0, setting.transmittance_size.1],
            "transmittance_steps": setting.transmittance_steps,
            "multiple_scattering": setting.multiple_scattering,
        });
        if name == "default" {
            details["cases"] = serde_json::Value::Array(per_case);
        }
        rows.push(Row {
            technique: "sky",
            setting: name,
            gpu_ms,
            cpu_ms,
            error,
            metric: "mean_rel_radiance",
            reference: format!(
                "reference::sky (f64; {} path-traced walks per direction for multiple scattering, \
                 {} with the sun below the horizon)",
                plan.paths,
                plan.paths * TWILIGHT_PATHS
            ),
            details,
        });
    }
    let intro = format!(
        "The sky's radiance as drawn (sky-view LUT) against `reference::sky`, over {} sun \
         elevations x {} observer altitudes x {} view directions (over the sphere; on the ground over \
         the upper hemisphere, as below the horizon the ground is met at once). `gpu_ms` is one sky-view LUT update (per frame); the transmittance and \
         multiple-scattering LUTs are built once per atmosphere. {} The reference's own noise (the \
         mean over the directions of its multiple scattering's standard error, relative) is \
         {:.2}% (`reference_rel_noise` in the details).",
        plan.suns.len(),
        plan.altitudes.len(),
        plan.directions.len(),
        match quick {
            true => format!(
                "The quick report reads the reference from {}, computed with \
                 {COMMITTED_PATHS} walks a direction and checked against the code by a hash of its \
                 inputs.",
                COMMITTED.file
            ),
            false => format!("The reference took {reference_s:.0} s."),
        },
        100.0 * noise
    );
    let table = format!(
        "At the default settings, per case:\n\n| sun elevation (deg) | altitude (km) | mean | max | \
         directions |\n|---|---|---|---|---|\n{case_table}"
    );
    Ok(Section {
        technique: "sky",
        title: "Sky (after Hillaire 2020)",
        intro,
        shares: "The atmosphere model (the Earth's and the atmosphere's radii, the density profiles, the \
            Rayleigh, Mie and ozone coefficients, the phase functions, the ground's albedo) and a point \
            sun for scattering. Not the LUTs, their parametrisations, the multiple-scattering field's \
            approximation or the march's steps: the reference integrates single scattering along the ray \
            and higher orders by its own quadrature.",
        rows,
        tables: vec![table],
    })
}
