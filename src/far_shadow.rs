//! The terrain's shadow past the cascades measured (the report's `far_shadows` section and the e2e
//! test): the demo's hills under a low sun (10 to 20 degrees), the renderer's sun visibility at every
//! terrain pixel farther than the cascades reach (`runtime::shadows::ShadowDebug::SunVisibility`)
//! against an f64 march of the full-resolution height field toward the sun from the same point.
//!
//! The reference shares the height samples only: it marches the surface the bake's errors are taken
//! against (`runtime::terrain::measure::Reference`, every sample a vertex) in steps of half a sample,
//! from the point lifted onto that surface, along the exact sun direction; the renderer reads a
//! 20 m map of shadow heights marched in growing steps, and its receivers are the drawn LOD mesh.

use std::time::Instant;

use anyhow::{Context, Result};
use formats::time_of_day::SunAngles;
use glam::DVec3;
use rayon::prelude::*;
use runtime::shadows::ShadowDebug;
use runtime::terrain::Placement;
use runtime::terrain::measure::Reference;
use runtime::{Camera, Gpu, Pack, RenderSettings, Renderer, capture, headless};

/// The views: a camera ("x,y,z,yaw,pitch") and the sun (elevation, azimuth), low over the hills.
pub const VIEWS: [(&str, &str, [f32; 2]); 3] = [
    (
        "over the hills, sun 15 deg",
        "0,400,0,180,-15",
        [15.0, 300.0],
    ),
    (
        "toward the massif, sun 10 deg",
        "0,250,800,200,-12",
        [10.0, 250.0],
    ),
    (
        "along the hills, sun 20 deg",
        "-600,300,600,120,-14",
        [20.0, 60.0],
    ),
];

/// Pixels at a view depth under this are the cascades' (their default reach is 300 m).
pub const PAST_M: f64 = 300.0;

/// One view's figures.
#[derive(Clone, Debug)]
pub struct ViewCheck {
    pub name: &'static str,
    /// Terrain pixels past [`PAST_M`] compared.
    pub sampled: usize,
    /// Of those, where the renderer's lit / shadowed (visibility 0.5) differs from the reference's.
    pub wrong: usize,
    /// Of those, shadowed by the reference.
    pub shadowed: usize,
    /// Of the wrong ones, those the renderer shadows and the reference lights.
    pub false_shadow: usize,
    /// Wall time of the reference's march, ms.
    pub reference_ms: f64,
    /// What the renderer made for the pack (`Renderer::features`).
    pub features: Vec<&'static str>,
}

impl ViewCheck {
    pub fn wrong_fraction(&self) -> f64 {
        self.wrong as f64 / self.sampled.max(1) as f64
    }
}

/// The settings of the measure: the sun's visibility in place of light, and nothing over the terrain
/// that would hide it (no grass, ocean, clouds or air).
pub fn settings(base: RenderSettings, sun: SunAngles) -> RenderSettings {
    let mut s = base;
    s.sun = Some(sun);
    s.shadows.debug = ShadowDebug::SunVisibility;
    s.grass.enabled = false;
    s.ocean.enabled = false;
    s.clouds.enabled = false;
    s.sky.aerial_perspective = false;
    s.bloom.enabled = false;
    s
}

/// Whether the full-resolution surface hides the sun (unit `to_sun`) from world `point`: an f64
/// march in steps of `step` metres until the ray is above the highest sample or off the map.
pub fn reference_shadowed(
    reference: &Reference<'_>,
    point: DVec3,
    to_sun: DVec3,
    top: f64,
    step: f64,
) -> bool {
    let p = reference.placement;
    let extent = (
        f64::from(p.size.0 - 1) * p.spacing_m,
        f64::from(p.size.1 - 1) * p.spacing_m,
    );
    let start = DVec3::new(point.x, reference.height(point.x, point.z) + 0.05, point.z);
    // The surface's own normal there: a slope facing away from the sun is in its own shadow.
    let e = p.spacing_m;
    let normal = DVec3::new(
        reference.height(point.x - e, point.z) - reference.height(point.x + e, point.z),
        2.0 * e,
        reference.height(point.x, point.z - e) - reference.height(point.x, point.z + e),
    )
    .normalize();
    if normal.dot(to_sun) <= 0.0 {
        return true;
    }
    let mut t = step;
    loop {
        let q = start + to_sun * t;
        if q.y > top {
            return false;
        }
        let (lx, lz) = (q.x - p.origin_m.0, q.z - p.origin_m.1);
        if lx < 0.0 || lz < 0.0 || lx > extent.0 || lz > extent.1 {
            return false;
        }
        if reference.height(q.x, q.z) > q.y {
            return true;
        }
        t += step;
    }
}

/// Renders each view at `size` with `base` settings (their far-shadow settings measured) and compares
/// every `stride`-th terrain pixel past [`PAST_M`] with [`reference_shadowed`].
pub fn measure<B: AsRef<[u8]>>(
    gpu: &Gpu,
    pack: &Pack<B>,
    base: RenderSettings,
    size: (u32, u32),
    stride: usize,
) -> Result<Vec<ViewCheck>> {
    let terrain = pack
        .manifest()
        .terrain
        .as_ref()
        .context("the far shadows' pack has no terrain")?;
    let placement = Placement::of(terrain);
    let samples = pack.height_samples(terrain)?;
    let reference = Reference {
        placement: &placement,
        samples: &samples,
    };
    let top = f64::from(terrain.height_offset_m)
        + f64::from(terrain.height_scale_m) * f64::from(*samples.iter().max().unwrap_or(&0));
    let step = 0.5 * placement.spacing_m;
    let mut out = Vec::new();
    for (name, camera, [elevation_deg, azimuth_deg]) in VIEWS {
        let camera = Camera::parse(camera).map_err(anyhow::Error::msg)?;
        let sun = SunAngles {
            elevation_deg,
            azimuth_deg,
        };
        let settings = settings(base.clone(), sun);
        let mut renderer = Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, size)?;
        headless::render(gpu, &mut renderer, &camera, 1);
        let visibility = capture::read_hdr(gpu, renderer.hdr());
        let surfaces = renderer.read_surfaces(gpu, &camera);
        let to_sun = sun.toward_sun().as_dvec3().normalize();
        let forward = camera.forward().as_dvec3();
        let points: Vec<(DVec3, f32)> = surfaces
            .iter()
            .zip(&visibility)
            .enumerate()
            .filter(|(k, _)| k % stride == 0)
            .filter_map(|(_, (surface, v))| {
                let (position, _) = (*surface)?;
                let position = position.as_dvec3();
                (position.dot(forward) > PAST_M).then(|| (camera.position + position, v[0]))
            })
            .collect();
        let start = Instant::now();
        let judged: Vec<(bool, bool)> = points
            .par_iter()
            .map(|&(point, v)| {
                let shadowed = reference_shadowed(&reference, point, to_sun, top, step);
                (shadowed, (v < 0.5) != shadowed)
            })
            .collect();
        out.push(ViewCheck {
            name,
            sampled: judged.len(),
            wrong: judged.iter().filter(|j| j.1).count(),
            shadowed: judged.iter().filter(|j| j.0).count(),
            false_shadow: judged.iter().filter(|j| j.1 && !j.0).count(),
            reference_ms: start.elapsed().as_secs_f64() * 1e3,
            features: renderer.features(),
        });
    }
    Ok(out)
}
