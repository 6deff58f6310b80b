//! The clouds' share of the ambient measured (the report's `cloud_shadows` section and the e2e
//! test): a sunlit ground under the sky and a layer of pure absorbers (albedo 0), which add no light
//! of their own, so all they do to the ambient is hide the sky behind them. The frame's ambient with
//! `clouds.ambient` against the same frame's without it, changed by the reference's account of what
//! the layer hides, compared as the upward irradiance the lighting evaluates from its harmonics.
//!
//! The reference: over 48 x 48 directions of the upper hemisphere (equal solid angles), an f64
//! march of the same density (1024 equal steps, `reference::clouds::Field::density`) gives each
//! direction's transmittance and the mean distance to what it stopped; the sky's radiance there (its
//! sky-view LUT, read through the renderer's probe) is hidden in that share, less the share of the
//! air's own light that lies before the cloud (f64 transmittance of the same atmosphere,
//! `reference::sky`). The change is projected on the lighting's order-2 harmonics as the frame holds
//! its ambient: the projection is the lighting's representation, shared, and the direct cosine
//! integral is given beside it (they differ by up to 15% of the change for broken cloud).

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use formats::clouds::Clouds;
use formats::pack::Material;
use formats::scene::Shape;
use glam::{DVec3, Mat4, Vec3};
use runtime::clouds::CloudSettings;
use runtime::{Camera, Gpu, Pack, RenderSettings, Renderer, headless};

/// The camera: on the ground, looking up a little.
pub const CAMERA: &str = "0,2,0,0,20";

/// The coverages measured: broken cloud and overcast.
pub const COVERAGES: [f64; 2] = [0.45, 0.7];

/// The layer at `coverage`: the clouds' defaults with a 64^3 shape volume, absorbing only.
pub fn layer(coverage: f64) -> Clouds {
    Clouds {
        albedo: 0.0,
        coverage,
        shape_size: 64,
        ..Clouds::default()
    }
}

/// Writes the scene's pack with `clouds` into `scratch` and opens it: a ground 40 km across under the
/// sky (its sun left to the settings) and the layer.
pub fn pack(scratch: &Path, clouds: &Clouds) -> Result<Pack<runtime::Mmap>> {
    let path = scratch.join(format!("cloud-ambient-{}.pack", clouds.coverage));
    let ground = bake::shapes::Item::new(
        Shape::Plane,
        Mat4::from_scale(Vec3::splat(40_000.0)),
        Material {
            base_color_factor: [0.3, 0.3, 0.3, 1.0],
            metallic_factor: 0.0,
            roughness_factor: 0.9,
            ..Material::default()
        },
    );
    let environment = bake::shapes::Environment {
        sky: Some(formats::pack::Sky {
            name: "sky".into(),
            skybox: None,
            sun: None,
            time: None,
        }),
        clouds: Some(clouds.clone()),
        ..Default::default()
    };
    bake::shapes::write_with(&path, &[ground], &[], &environment)?;
    Ok(Pack::open(&path)?)
}

/// One coverage's figures.
#[derive(Clone, Debug)]
pub struct AmbientCheck {
    pub coverage: f64,
    /// The upward irradiance over pi (nits): the frame's without the clouds' share, with it, and the
    /// reference's.
    pub clear: DVec3,
    pub dimmed: DVec3,
    pub expected: DVec3,
    /// The same change by the direct cosine integral (not the harmonics').
    pub cosine_change: DVec3,
    /// max over the channels of |dimmed - expected| / |clear - expected|.
    pub error: f64,
    /// The cosine-weighted share of the sky the layer hides (the reference's).
    pub hidden: f64,
    /// Wall time of the frame with the clouds' share, ms (its pass made once in it).
    pub frame_ms: f64,
}

/// Irradiance over pi on an upward surface from the ambient's harmonics `c` (the lighting's
/// clamped-cosine bands: a uniform ground below adds nothing to it at order 2).
pub fn irradiance_up(c: &[[f32; 4]; 9]) -> DVec3 {
    let at = |k: usize| DVec3::new(f64::from(c[k][0]), f64::from(c[k][1]), f64::from(c[k][2]));
    // The basis at +Y (common/sh.wgsl's order) times each band's factor.
    at(0) * 0.282_095
        + at(1) * (2.0 / 3.0 * 0.488_603)
        + at(6) * (0.25 * -0.315_392)
        + at(8) * (0.25 * -0.546_274)
}

/// The real spherical harmonics of bands 0-2 at unit `d` (common/sh.wgsl's order).
fn sh_basis(d: DVec3) -> [f64; 9] {
    [
        0.282_095,
        0.488_603 * d.y,
        0.488_603 * d.z,
        0.488_603 * d.x,
        1.092_548 * d.x * d.y,
        1.092_548 * d.y * d.z,
        0.315_392 * (3.0 * d.z * d.z - 1.0),
        1.092_548 * d.x * d.z,
        0.546_274 * (d.x * d.x - d.y * d.y),
    ]
}

/// The layer's transmittance along unit `dir` and the transmittance-weighted mean distance to what
/// it stopped (m), by an f64 march of `steps` equal steps through the same density.
fn absorbed_along(
    field: &reference::clouds::Field<'_>,
    dir: DVec3,
    max_distance: f64,
    steps: usize,
) -> (f64, f64) {
    let (near, far) = field.layer_span(dir);
    let far = far.min(near + max_distance);
    if far <= near {
        return (1.0, 0.0);
    }
    let dt = (far - near) / steps as f64;
    let extinction = field.clouds.extinction_per_m;
    let (mut t, mut lost) = (1.0f64, 0.0f64);
    for k in 0..steps {
        let s = near + (k as f64 + 0.5) * dt;
        let d = field.density(dir * s);
        if d > 0.0 {
            let step = (-extinction * d * dt).exp();
            lost += t * (1.0 - step) * s;
            t *= step;
        }
    }
    (t, if t < 1.0 { lost / (1.0 - t) } else { 0.0 })
}

/// Renders the scene of `clouds` with and without the clouds' share of the ambient and measures the
/// change against the reference (see the module's documentation).
pub fn measure(gpu: &Gpu, scratch: &Path, clouds: &Clouds) -> Result<AmbientCheck> {
    let pack = pack(scratch, clouds)?;
    let camera = Camera::parse(CAMERA).map_err(anyhow::Error::msg)?;
    let rendered = |dims: bool| -> Result<(Renderer, f64)> {
        let mut settings = RenderSettings::default();
        settings.clouds.ambient = dims;
        let mut renderer = Renderer::new(gpu, &pack, settings, headless::OUTPUT_FORMAT, (64, 36))?;
        anyhow::ensure!(
            renderer.features().contains(&"clouds.ambient") == dims,
            "clouds.ambient {dims}: {:?}",
            renderer.features()
        );
        let start = Instant::now();
        let frame = headless::render(gpu, &mut renderer, &camera, 2);
        let ms = start.elapsed().as_secs_f64() * 1e3 / 2.0;
        anyhow::ensure!(
            frame.first_non_finite().is_none(),
            "a non-finite value at coverage {}",
            clouds.coverage
        );
        Ok((renderer, ms))
    };
    let (clear, _) = rendered(false)?;
    let (dimmed, frame_ms) = rendered(true)?;
    let e_clear = irradiance_up(&clear.read_ambient(gpu));
    let e_dimmed = irradiance_up(&dimmed.read_ambient(gpu));

    let layer = pack.manifest().clouds.as_ref().context("no cloud layer")?;
    let noise = pack.cloud_noise(layer)?;
    let field = reference::clouds::Field::seen_from(
        &layer.settings,
        &noise,
        6_360_000.0,
        camera.position,
        0.0,
    );
    let air = reference::sky::Sky::new(&formats::atmosphere::Atmosphere::default());
    let origin = air.observer(camera.position.y * 1e-3);
    let (rings, sectors) = (48, 48);
    let mut directions = Vec::with_capacity(rings * sectors);
    for i in 0..rings {
        let c = 1.0 - (i as f64 + 0.5) / rings as f64;
        let s = (1.0 - c * c).sqrt();
        for j in 0..sectors {
            let phi = (j as f64 + 0.5) * std::f64::consts::TAU / sectors as f64;
            directions.push(DVec3::new(phi.cos() * s, c, phi.sin() * s));
        }
    }
    let probed: Vec<Vec3> = directions.iter().map(|d| d.as_vec3()).collect();
    let sky = clear
        .probe_sky(gpu, &probed)
        .context("the scene has a sky")?;
    let d_omega = std::f64::consts::TAU / directions.len() as f64;
    let max_distance = f64::from(CloudSettings::default().max_distance_m);
    let mut change_sh = [DVec3::ZERO; 9];
    let mut cosine_change = DVec3::ZERO;
    let mut hidden = 0.0;
    for (d, l) in directions.iter().zip(&sky) {
        let (t, depth) = absorbed_along(&field, *d, max_distance, 1024);
        if t >= 1.0 {
            continue;
        }
        hidden += (1.0 - t) * d.y * d_omega / std::f64::consts::PI;
        let whole = air.transmittance_to_space(origin, *d);
        let near = whole / air.transmittance_to_space(origin + *d * depth * 1e-3, *d);
        let before = (DVec3::ONE - near) / (DVec3::ONE - whole).max(DVec3::splat(1e-4));
        let lost = (1.0 - t) * l.as_dvec3() * (DVec3::ONE - before.min(DVec3::ONE)) * d_omega;
        cosine_change -= lost * d.y / std::f64::consts::PI;
        for (k, y) in sh_basis(*d).iter().enumerate() {
            change_sh[k] -= lost * *y;
        }
    }
    let as_coefficients = change_sh.map(|c| [c.x as f32, c.y as f32, c.z as f32, 0.0]);
    let expected = e_clear + irradiance_up(&as_coefficients);
    let error = ((e_dimmed - expected) / (e_clear - expected))
        .abs()
        .max_element();
    Ok(AmbientCheck {
        coverage: clouds.coverage,
        clear: e_clear,
        dimmed: e_dimmed,
        expected,
        cosine_change,
        error,
        hidden,
        frame_ms,
    })
}
