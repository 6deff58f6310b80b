//! The bounce-light experiment (issue 10; the report's `rsm` section and `tests/e2e/bounce.rs`): the wall
//! box of [`bake::shapes::WallBox`] rendered with the reflective shadow map, the irradiance its gather
//! and resolve leave at each pixel read back and compared with `reference::rsm`'s brute force, which
//! gathers every texel of the same map (read back too) in f64.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use bake::shapes::WallBox;
use glam::{DVec3, Vec3};
use rayon::prelude::*;
use runtime::rsm::RsmSettings;
use runtime::settings::Lobes;
use runtime::timing::Pass;
use runtime::{Camera, Gpu, Pack, RenderSettings, Renderer, headless};

/// The frame measured.
pub const SIZE: (u32, u32) = (256, 144);
/// The view: from the floor's open side, over it, toward the wall (`x,y,z,yaw,pitch`).
pub const CAMERA: &str = "-3,2,0,-90,-25";
/// The sun's illuminance, lux: with exposure 1 the targets hold lux and nits as they are, well inside
/// half floats.
pub const SUN_LUX: f32 = 1000.0;

/// The experiment's settings: `rsm` for the bounce, the diffuse lobe alone at exposure 1 and no
/// ambient.
pub fn experiment_settings(rsm: RsmSettings) -> RenderSettings {
    RenderSettings {
        exposure_ev100: RenderSettings::ev100_for_exposure(1.0),
        ambient: runtime::settings::Ambient::Uniform([0.0; 3]),
        sun_illuminance: SUN_LUX,
        lobes: Lobes::DiffuseOnly,
        rsm,
        ..RenderSettings::default()
    }
}

/// Writes `scene`'s pack into `scratch` and opens it.
pub fn pack(scratch: &Path, scene: &WallBox) -> Result<Pack<runtime::Mmap>> {
    let path = scratch.join(format!(
        "wall-box-{}{}.pack",
        scene.sun_elevation_deg,
        if scene.occluder { "-occluded" } else { "" }
    ));
    scene.write(&path)?;
    Ok(Pack::open(&path)?)
}

/// One measured pixel: its surface (camera-relative world position, unit normal) and the bounce
/// irradiance there, the GPU's and the brute force's.
#[derive(Clone, Copy, Debug)]
pub struct Receiver {
    pub position: DVec3,
    pub normal: DVec3,
    pub gpu: DVec3,
    pub brute: DVec3,
}

/// One measurement of the bounce against the brute force.
#[derive(Clone, Debug)]
pub struct Measured {
    /// Every `stride`-th pixel of every `stride`-th row that shows a surface.
    pub receivers: Vec<Receiver>,
    /// Sum over the receivers and channels of |GPU - brute force|, over the sum of the brute force.
    pub rel_l1: f64,
    /// Wall time of the gather and resolve passes alone, submitted and waited for, ms.
    pub gather_ms: f64,
    /// Their GPU time, ms, where the adapter has timestamps.
    pub gather_gpu_ms: Option<f64>,
    /// Wall time of the brute force over the receivers, ms (f64 on the CPU, all cores).
    pub brute_ms: f64,
    /// Texels of the map a surface was drawn into (the brute force's emitters).
    pub texels: usize,
    /// The camera the frame was seen from.
    pub camera: Camera,
}

/// Renders `pack` with `settings` from [`CAMERA`] and measures the bounce at every `stride`-th pixel.
pub fn measure(
    gpu: &Gpu,
    pack: &Pack<runtime::Mmap>,
    settings: RenderSettings,
    stride: u32,
) -> Result<Measured> {
    let mut renderer = Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, SIZE)?;
    let camera = Camera::parse(CAMERA).map_err(anyhow::Error::msg)?;
    // Two frames: the second's timestamps see the pipelines warm.
    let stats = headless::render(gpu, &mut renderer, &camera, 2).stats;
    let gather_gpu_ms = stats
        .gpu_passes
        .iter()
        .find(|(pass, _)| *pass == Pass::RsmGather)
        .map(|(_, ms)| f64::from(*ms));
    let rsm = renderer
        .rsm
        .as_ref()
        .context("the wall box has no reflective shadow map")?;
    let indirect = rsm.read_indirect(gpu);
    let surfaces = renderer.read_surfaces(gpu, &camera);
    let map = rsm.read_map(gpu);
    let texels: Vec<reference::rsm::Texel> = map
        .texels
        .iter()
        .map(|t| reference::rsm::Texel {
            position: t.position.as_dvec3(),
            normal: t.normal.as_dvec3(),
            flux: t.flux.as_dvec3(),
        })
        .collect();
    let min_distance = f64::from(map.min_distance_m);
    let stride = stride.max(1);
    let pixels: Vec<usize> = (0..SIZE.1)
        .step_by(stride as usize)
        .flat_map(|y| {
            (0..SIZE.0)
                .step_by(stride as usize)
                .map(move |x| (y * SIZE.0 + x) as usize)
        })
        .filter(|&k| surfaces[k].is_some())
        .collect();
    let start = Instant::now();
    let receivers: Vec<Receiver> = pixels
        .par_iter()
        .map(|&k| {
            let (p, n) = surfaces[k].expect("filtered to surfaces");
            let (position, normal) = (p.as_dvec3(), n.as_dvec3());
            let e = indirect[k];
            Receiver {
                position,
                normal,
                gpu: DVec3::new(f64::from(e[0]), f64::from(e[1]), f64::from(e[2])),
                brute: reference::rsm::irradiance_brute(&texels, position, normal, min_distance),
            }
        })
        .collect();
    let brute_ms = start.elapsed().as_secs_f64() * 1e3;
    let (difference, total) = receivers.iter().fold((0.0, 0.0), |(d, t), r| {
        let diff = (r.gpu - r.brute).abs();
        (
            d + diff.x + diff.y + diff.z,
            t + r.brute.x + r.brute.y + r.brute.z,
        )
    });
    let rel_l1 = if total > 0.0 {
        difference / total
    } else {
        f64::INFINITY
    };
    const TIMED: u32 = 4;
    let start = Instant::now();
    for _ in 0..TIMED {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        rsm.record_gather(&mut encoder, None);
        gpu.queue.submit([encoder.finish()]);
        gpu.device
            .poll(wgpu::PollType::wait_indefinitely())
            .context("waiting for the gather")?;
    }
    Ok(Measured {
        receivers,
        rel_l1,
        gather_ms: start.elapsed().as_secs_f64() * 1e3 / f64::from(TIMED),
        gather_gpu_ms,
        brute_ms,
        texels: texels.len(),
        camera,
    })
}

/// The triangles of `items`' meshes (the shapes a pack of them holds) in world space, each with its
/// material's base colour as its albedo, for `reference::bounce`.
pub fn triangles(items: &[bake::shapes::Item]) -> Vec<reference::bounce::Triangle> {
    let mut triangles = Vec::new();
    for item in items {
        let Some(mesh) = bake::mesh::shapes::primitive(item.shape) else {
            continue;
        };
        let [r, g, b, _] = item.material.base_color_factor;
        let albedo = DVec3::new(f64::from(r), f64::from(g), f64::from(b));
        let world = item.world_from_object.as_dmat4();
        let corner =
            |i: u32| world.transform_point3(Vec3::from(mesh.positions[i as usize]).as_dvec3());
        for t in mesh.indices.chunks_exact(3) {
            triangles.push(reference::bounce::Triangle::new(
                corner(t[0]),
                corner(t[1]),
                corner(t[2]),
                albedo,
            ));
        }
    }
    triangles
}

/// `scene`'s own triangles (the meshes its pack holds, in world space) under its sun, for
/// `reference::bounce`.
pub fn traced_scene(scene: &WallBox) -> reference::bounce::Scene {
    reference::bounce::Scene {
        triangles: triangles(&scene.items()),
        to_sun: scene.to_sun().as_dvec3(),
        sun_illuminance: DVec3::splat(f64::from(SUN_LUX)),
    }
}

/// The bounce light measured against the path tracer.
#[derive(Clone, Debug)]
pub struct Traced {
    /// Sum over the receivers and channels of |GPU - traced|, over the sum of the traced.
    pub rel_l1: f64,
    /// The figure's own uncertainty: the receivers' standard errors summed over the traced sum (the
    /// noise-free `rel_l1` lies within it at one standard error a receiver, errors all one way).
    pub rel_uncertainty: f64,
    /// The brute force's own relative L1 against the traced (what the map itself misses: texel
    /// discretisation, distance clamp, no visibility), to set against `rel_l1`.
    pub brute_rel_l1: f64,
    /// Per receiver: the traced irradiance and its standard error.
    pub values: Vec<(DVec3, DVec3)>,
    /// Wall time of the tracing, ms (f64 on the CPU, all cores).
    pub ms: f64,
}

/// Path-traces one bounce at each of `m`'s receivers over `scene`'s triangles (`samples` rays each)
/// and measures the GPU's bounce (and the brute force's) against it.
pub fn trace(m: &Measured, scene: &WallBox, samples: u32) -> Traced {
    let traced = traced_scene(scene);
    let origin = m.camera.position;
    let start = Instant::now();
    let values: Vec<(DVec3, DVec3)> = m
        .receivers
        .par_iter()
        .enumerate()
        .map(|(i, r)| traced.one_bounce(r.position + origin, r.normal, samples, i as u64))
        .collect();
    let ms = start.elapsed().as_secs_f64() * 1e3;
    let sum = |v: DVec3| v.x + v.y + v.z;
    let total: f64 = values.iter().map(|(e, _)| sum(*e)).sum();
    let l1 = |of: &dyn Fn(&Receiver) -> DVec3| -> f64 {
        m.receivers
            .iter()
            .zip(&values)
            .map(|(r, (e, _))| sum((of(r) - *e).abs()))
            .sum::<f64>()
            / total
    };
    Traced {
        rel_l1: l1(&|r| r.gpu),
        rel_uncertainty: values.iter().map(|(_, s)| sum(*s)).sum::<f64>() / total,
        brute_rel_l1: l1(&|r| r.brute),
        values,
        ms,
    }
}
