//! The clouds' shadow measured (the report's `cloud_shadows` section and the e2e test): the demo's
//! broken cumulus under a sun 30 degrees up, the renderer's cloud transmittance of the sun's light at
//! every terrain pixel (`runtime::shadows::ShadowDebug::CloudTransmittance`) against an f64 march of
//! the same density along the exact sun ray from that point (`reference::clouds::Field::density`).
//!
//! The reference shares the density field (its noise, coverage and shape); it marches the spherical
//! layer in 2 m steps from the receiver itself, where the renderer reads a map on the layer's flat
//! bottom (23 m a texel by default), marched in few steps and stored in f16.

use std::time::Instant;

use anyhow::{Context, Result};
use formats::time_of_day::SunAngles;
use glam::DVec3;
use rayon::prelude::*;
use runtime::shadows::ShadowDebug;
use runtime::{Camera, Gpu, Pack, RenderSettings, Renderer, capture, headless};

/// The views: a camera ("x,y,z,yaw,pitch") below the layer looking down over the island, the sun
/// 30 degrees up.
pub const VIEWS: [(&str, &str, [f32; 2]); 2] = [
    ("over the meadow", "0,300,200,180,-35", [30.0, 140.0]),
    ("over the hills", "-400,350,600,120,-30", [30.0, 250.0]),
];

/// One view's figures.
#[derive(Clone, Debug)]
pub struct ViewCheck {
    pub name: &'static str,
    /// Terrain pixels compared.
    pub sampled: usize,
    /// Mean |renderer - reference| transmittance, and the largest.
    pub mean_abs: f64,
    pub max_abs: f64,
    /// The reference's mean transmittance (how cloudy the view is) and the share of pixels it puts
    /// under cloud (below 0.9).
    pub mean_reference: f64,
    pub shaded: f64,
    pub reference_ms: f64,
    /// What the renderer made for the pack (`Renderer::features`).
    pub features: Vec<&'static str>,
}

/// The settings of the measure: the clouds' transmittance in place of light, nothing else over the
/// terrain.
pub fn settings(base: RenderSettings, sun: SunAngles) -> RenderSettings {
    let mut s = base;
    s.sun = Some(sun);
    s.shadows.debug = ShadowDebug::CloudTransmittance;
    s.grass.enabled = false;
    s.ocean.enabled = false;
    s.sky.aerial_perspective = false;
    s.bloom.enabled = false;
    s
}

/// The f64 transmittance of the sun's light (unit `to_sun`) from camera-relative `p` through
/// `field`, in steps of `step` metres over the layer.
pub fn reference_transmittance(
    field: &reference::clouds::Field<'_>,
    p: DVec3,
    to_sun: DVec3,
    step: f64,
) -> f64 {
    let c = field.clouds;
    // Far enough to leave the layer's top from the ground at this elevation (and a little more).
    let length = (c.top_m - field.altitude(p).min(c.top_m) + 50.0) / to_sun.y.max(0.05);
    let steps = (length / step).ceil() as usize;
    let ds = length / steps as f64;
    let tau: f64 = (0..steps)
        .map(|k| field.density(p + to_sun * ((k as f64 + 0.5) * ds)))
        .sum::<f64>()
        * ds
        * c.extinction_per_m;
    (-tau).exp()
}

/// Renders each view at `size` with `base` settings and compares every `stride`-th terrain pixel
/// with [`reference_transmittance`].
pub fn measure<B: AsRef<[u8]>>(
    gpu: &Gpu,
    pack: &Pack<B>,
    base: RenderSettings,
    size: (u32, u32),
    stride: usize,
) -> Result<Vec<ViewCheck>> {
    let layer = pack
        .manifest()
        .clouds
        .as_ref()
        .context("the cloud shadows' pack has no cloud layer")?;
    let noise = pack.cloud_noise(layer)?;
    let planet_radius_m =
        f64::from(formats::atmosphere::Atmosphere::default().bottom_radius_km) * 1000.0;
    let mut out = Vec::new();
    for (name, camera, [elevation_deg, azimuth_deg]) in VIEWS {
        let camera = Camera::parse(camera).map_err(anyhow::Error::msg)?;
        let sun = SunAngles {
            elevation_deg,
            azimuth_deg,
        };
        let mut renderer = Renderer::new(
            gpu,
            pack,
            settings(base.clone(), sun),
            headless::OUTPUT_FORMAT,
            size,
        )?;
        headless::render(gpu, &mut renderer, &camera, 1);
        let seen = capture::read_hdr(gpu, renderer.hdr());
        let surfaces = renderer.read_surfaces(gpu, &camera);
        let field = reference::clouds::Field::seen_from(
            &layer.settings,
            &noise,
            planet_radius_m,
            camera.position,
            0.0,
        );
        let to_sun = sun.toward_sun().as_dvec3().normalize();
        let points: Vec<(DVec3, f64)> = surfaces
            .iter()
            .zip(&seen)
            .enumerate()
            .filter(|(k, _)| k % stride == 0)
            .filter_map(|(_, (s, v))| s.map(|(p, _)| (p.as_dvec3(), f64::from(v[0]))))
            .collect();
        let start = Instant::now();
        let pairs: Vec<(f64, f64)> = points
            .par_iter()
            .map(|&(p, gpu_t)| (reference_transmittance(&field, p, to_sun, 2.0), gpu_t))
            .collect();
        let n = pairs.len().max(1) as f64;
        out.push(ViewCheck {
            name,
            sampled: pairs.len(),
            mean_abs: pairs.iter().map(|(r, g)| (r - g).abs()).sum::<f64>() / n,
            max_abs: pairs.iter().map(|(r, g)| (r - g).abs()).fold(0.0, f64::max),
            mean_reference: pairs.iter().map(|(r, _)| r).sum::<f64>() / n,
            shaded: pairs.iter().filter(|(r, _)| *r < 0.9).count() as f64 / n,
            reference_ms: start.elapsed().as_secs_f64() * 1e3,
            features: renderer.features(),
        });
    }
    Ok(out)
}
