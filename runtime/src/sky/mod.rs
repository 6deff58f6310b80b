//! The sky after Hillaire 2020: compute passes fill a transmittance LUT and a multiple-scattering LUT
//! (once per atmosphere, cached per device; the latter holds the multiply scattered light's field as
//! spherical harmonics, see `shaders/sky/multiscattering.wgsl`) and a sky-view LUT (when the sun or
//! the observer's altitude moves), all Rgba32Float (a twilight sky falls below half floats' normal
//! range), per unit of solar irradiance at the top of the atmosphere. The sky-view LUT takes three
//! dispatches: the march, which also writes the light arriving along each view and the gain of the
//! observer's field correction; the correction's residual over a coarser grid; and their sum. The
//! atmosphere is `formats::atmosphere` (kilometres); `SkySettings` holds LUT sizes and sample counts.
//!
//! The shaders are `shaders/sky/`: `atmosphere.wgsl` (medium, phase functions, LUT mappings),
//! `lut_sample.wgsl` (bilinear reads of the LUTs), `lookup.wgsl` (reading transmittance),
//! `multiscattering_lookup.wgsl` (reading the field), `in_scattering.wgsl` (what the air sends toward
//! a viewer), one file per LUT (`skyview_residual.wgsl` and `skyview_resolve.wgsl` for the
//! sky-view's correction), and `probe.wgsl`,
//! which reads the sky-view LUT for a list of directions exactly as the sky is drawn, so tests and the
//! report measure what ships.

pub mod shader;

use formats::atmosphere::Atmosphere;
use glam::{Mat3, Vec3};

use crate::Gpu;
use crate::shaders::Program;

mod pass;
pub use pass::{OVER_BLEND, SkyPass, star_map};

/// LUT sizes and sample counts (transmittance and sky-view defaults are Hillaire's; the
/// multiple-scattering ones were chosen against the report's error).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkySettings {
    pub transmittance_size: (u32, u32),
    pub transmittance_steps: u32,
    /// Multiple-scattering LUT: sun zenith cosines by altitudes.
    pub multiscattering_size: (u32, u32),
    pub multiscattering_steps: u32,
    /// Scattering orders the multiple-scattering LUT propagates (1: light scattered twice at most).
    pub multiscattering_orders: u32,
    pub skyview_size: (u32, u32),
    pub skyview_steps: u32,
    /// The grid of the observer's field correction over the sky-view mapping
    /// (`shaders/sky/skyview_residual.wgsl`).
    pub skyview_residual_size: (u32, u32),
    /// Henyey-Greenstein samples of the arriving light per texel of that grid.
    pub skyview_residual_samples: u32,
    /// Aerial-perspective volume: froxels across, down and in depth.
    pub aerial_size: (u32, u32, u32),
    /// How far the aerial-perspective volume reaches, km (beyond it, its last slice holds).
    pub aerial_distance_km: f32,
    /// The air between the camera and surfaces (off only to measure what it adds).
    pub aerial_perspective: bool,
    /// Hillaire's multiple-scattering term (off only to measure what it adds).
    pub multiple_scattering: bool,
    /// The sun's illuminance at the top of the atmosphere, lux (the solar constant, 1361 W/m^2, at
    /// about 93 lm/W); the sun's light at the ground is this times the transmittance toward it.
    pub sun_illuminance_lux: f32,
    /// Radiance of a star-map texel of 1, nits: 0.1 is about Sirius (1e-5 lux) spread over a texel of a
    /// 128x128 face.
    pub star_radiance_nits: f32,
}

impl Default for SkySettings {
    fn default() -> Self {
        SkySettings {
            transmittance_size: (256, 64),
            transmittance_steps: 40,
            multiscattering_size: (64, 64),
            multiscattering_steps: 20,
            multiscattering_orders: 8,
            skyview_size: (192, 108),
            skyview_steps: 30,
            skyview_residual_size: (64, 36),
            skyview_residual_samples: 256,
            aerial_size: (32, 32, 32),
            aerial_distance_km: 32.0,
            aerial_perspective: true,
            multiple_scattering: true,
            sun_illuminance_lux: 127_000.0,
            star_radiance_nits: 0.1,
        }
    }
}

/// Where the sky is seen from: the sun's direction in the observer's frame (+Y up) and the observer's
/// altitude above the ground in kilometres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkyView {
    pub sun_direction: Vec3,
    pub altitude_km: f32,
}

pub struct SkyLuts {
    settings: SkySettings,
    /// The star map's rotation into the world (the time of day's; identity until set).
    world_from_stars: std::cell::Cell<Mat3>,
    pub uniform: wgpu::Buffer,
    pub sampler: wgpu::Sampler,
    transmittance: wgpu::TextureView,
    multiscattering: wgpu::TextureView,
    pub skyview: wgpu::TextureView,
    skyview_pipeline: wgpu::ComputePipeline,
    skyview_group: wgpu::BindGroup,
    residual_pipeline: wgpu::ComputePipeline,
    residual_group: wgpu::BindGroup,
    resolve_pipeline: wgpu::ComputePipeline,
    resolve_group: wgpu::BindGroup,
}

const USAGE: wgpu::TextureUsages =
    wgpu::TextureUsages::STORAGE_BINDING.union(wgpu::TextureUsages::TEXTURE_BINDING);

fn lut(device: &wgpu::Device, label: &str, size: (u32, u32)) -> wgpu::TextureView {
    crate::gpu::texture_2d(device, label, size, wgpu::TextureFormat::Rgba32Float, USAGE)
        .create_view(&Default::default())
}

fn groups_of(size: (u32, u32), workgroup: u32) -> (u32, u32) {
    (size.0.div_ceil(workgroup), size.1.div_ceil(workgroup))
}

/// Legendre moments 1 to 3, `2 pi * integral of p(mu) P_l(mu) dmu`, of the Cornette-Shanks phase of
/// asymmetry `g` (`shaders/sky/atmosphere.wgsl`), by Simpson's rule in an angle that crowds the
/// samples toward the forward peak (its width is about 1 - g radians).
fn mie_legendre_moments(g: f32) -> [f32; 3] {
    let g = f64::from(g);
    let phase = |mu: f64| {
        let g2 = g * g;
        let denominator = (2.0 + g2) * (1.0 + g2 - 2.0 * g * mu).max(1e-12).powf(1.5);
        3.0 / (8.0 * std::f64::consts::PI) * (1.0 - g2) * (1.0 + mu * mu) / denominator
    };
    let n = 20_000;
    let mut moments = [0.0f64; 4];
    for i in 0..=n {
        let t = i as f64 / n as f64;
        // theta = pi t^3, d(mu) = sin(theta) dtheta.
        let theta = std::f64::consts::PI * t * t * t;
        let jacobian = theta.sin() * 3.0 * std::f64::consts::PI * t * t / n as f64;
        let weight = match i {
            0 => 1.0,
            i if i == n => 1.0,
            i if i % 2 == 1 => 4.0,
            _ => 2.0,
        } / 3.0;
        let mu = theta.cos();
        let p = 2.0 * std::f64::consts::PI * phase(mu) * jacobian * weight;
        // P_0 to P_3 by Bonnet's recursion.
        let (mut previous, mut current) = (1.0, mu);
        moments[0] += p;
        moments[1] += p * mu;
        for l in 1..3 {
            let l_f = l as f64;
            let next = ((2.0 * l_f + 1.0) * mu * current - l_f * previous) / (l_f + 1.0);
            (previous, current) = (current, next);
            moments[l + 1] += p * current;
        }
    }
    // moments[0] is 1 up to the quadrature; dividing keeps the moments those of a normalised lobe.
    std::array::from_fn(|l| (moments[l + 1] / moments[0]) as f32)
}

/// WGSL's `mat3x3<f32>` of `m`: its columns, each padded to 16 bytes.
fn wgsl_mat3(m: Mat3) -> [[f32; 4]; 3] {
    [m.x_axis, m.y_axis, m.z_axis].map(|c| c.extend(0.0).to_array())
}

/// The uniform for `atmosphere` seen as `view` with `settings`, the star map turned by
/// `world_from_stars`.
fn uniform_data(
    atmosphere: &Atmosphere,
    settings: &SkySettings,
    view: &SkyView,
    world_from_stars: Mat3,
) -> shader::Sky {
    let g = atmosphere.mie_g.clamp(
        -formats::atmosphere::MAX_MIE_G,
        formats::atmosphere::MAX_MIE_G,
    );
    let sun = view.sun_direction.try_normalize().unwrap_or(Vec3::Y);
    let mie = mie_legendre_moments(g);
    shader::Sky {
        rayleigh_scattering: atmosphere.rayleigh_scattering,
        bottom_radius: atmosphere.bottom_radius_km,
        ozone_absorption: atmosphere.ozone_absorption,
        top_radius: atmosphere.top_radius_km,
        ground_albedo: atmosphere.ground_albedo,
        mie_scattering: atmosphere.mie_scattering,
        mie_absorption: atmosphere.mie_absorption,
        mie_g: g,
        rayleigh_scale_height: atmosphere.rayleigh_scale_height_km,
        mie_scale_height: atmosphere.mie_scale_height_km,
        ozone_center: atmosphere.ozone_center_km,
        ozone_half_width: atmosphere.ozone_width_km / 2.0,
        observer_altitude: view.altitude_km.max(0.0),
        transmittance_steps: settings.transmittance_steps,
        sun_direction: sun.to_array(),
        multiscattering_steps: settings.multiscattering_steps,
        skyview_steps: settings.skyview_steps,
        multiscattering_enabled: settings.multiple_scattering.into(),
        sun_illuminance: settings.sun_illuminance_lux,
        sun_angular_radius: atmosphere.sun_angular_radius_deg.to_radians(),
        star_radiance: settings.star_radiance_nits,
        mie_k1: mie[0],
        mie_k2: mie[1],
        mie_forward: mie[2],
        skyview_residual_samples: settings.skyview_residual_samples,
        _pad: [0; 2],
        // A rotation's inverse is its transpose.
        stars_from_world: wgsl_mat3(world_from_stars.transpose()),
        // 0 switches the aerial perspective off (background.wgsl).
        aerial_distance_km: match settings.aerial_perspective {
            true => settings.aerial_distance_km.max(1e-3),
            false => 0.0,
        },
    }
}

/// What the static LUTs depend on: the atmosphere and their sizes and sample counts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct StaticKey {
    atmosphere: Atmosphere,
    transmittance: ((u32, u32), u32),
    multiscattering: ((u32, u32), u32, u32),
}

/// Transmittance and multiple-scattering LUTs already built on a device, by what they depend on: they
/// never change once built, so renderers on one device share them (the multiple-scattering LUT is
/// the costly one, about 7 s on a CPU rasteriser).
#[derive(Default)]
pub(crate) struct StaticCache {
    entries: std::sync::Mutex<Vec<(StaticKey, wgpu::TextureView, wgpu::TextureView)>>,
}

/// At most this many atmospheres' LUTs are kept.
const STATIC_CACHE_LIMIT: usize = 8;

/// The transmittance and multiple-scattering LUTs of `atmosphere` at `settings`, from the device's
/// cache or built (in compute, submitted at once; `uniform` holds `atmosphere`).
fn static_luts(
    gpu: &Gpu,
    atmosphere: &Atmosphere,
    settings: &SkySettings,
    uniform: &wgpu::Buffer,
) -> (wgpu::TextureView, wgpu::TextureView) {
    let key = StaticKey {
        atmosphere: *atmosphere,
        transmittance: (settings.transmittance_size, settings.transmittance_steps),
        multiscattering: (
            settings.multiscattering_size,
            settings.multiscattering_steps,
            settings.multiscattering_orders,
        ),
    };
    let cache = gpu.cached::<StaticCache>();
    let mut entries = cache
        .entries
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some((_, t, m)) = entries.iter().find(|(k, _, _)| *k == key) {
        return (t.clone(), m.clone());
    }
    let device = &gpu.device;
    let (suns, altitudes) = settings.multiscattering_size;
    let transmittance = lut(device, "sky.transmittance", settings.transmittance_size);
    // Orders ping-pong between two pairs (this order, the sum so far); the last sum is the LUT.
    // FIELD_TERMS coefficients side by side (multiscattering_lookup.wgsl).
    let field = (shader::FIELD_TERMS * suns, altitudes);
    let orders = [0, 1].map(|i| lut(device, &format!("sky.multiscattering_order{i}"), field));
    let sums = [0, 1].map(|i| lut(device, &format!("sky.multiscattering_sum{i}"), field));
    let order_count = settings.multiscattering_orders.max(1) as usize;
    let multiscattering = sums[(order_count - 1) % 2].clone();

    let (transmittance_pipeline, transmittance_group) = Program::sky_transmittance().compute_stage(
        device,
        "cs_transmittance",
        &[
            uniform.as_entire_binding(),
            wgpu::BindingResource::TextureView(&transmittance),
        ],
    );
    // Group i writes pair i % 2 and reads the other.
    let order_resources = |i: usize| {
        vec![
            uniform.as_entire_binding(),
            wgpu::BindingResource::TextureView(&transmittance),
            wgpu::BindingResource::TextureView(&orders[1 - i]),
            wgpu::BindingResource::TextureView(&sums[1 - i]),
            wgpu::BindingResource::TextureView(&orders[i]),
            wgpu::BindingResource::TextureView(&sums[i]),
        ]
    };
    let (sets, program) = (
        [order_resources(0), order_resources(1)],
        Program::sky_multiscattering(),
    );
    let sets: Vec<&[wgpu::BindingResource]> = sets.iter().map(Vec::as_slice).collect();
    let (first_pipeline, first_groups) =
        program.compute_stage_groups(device, "cs_first_order", &sets[..1]);
    let (next_pipeline, next_groups) = program.compute_stage_groups(device, "cs_next_order", &sets);
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("sky.static_luts"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&transmittance_pipeline);
        pass.set_bind_group(0, &transmittance_group, &[]);
        let (x, y) = groups_of(settings.transmittance_size, 8);
        pass.dispatch_workgroups(x, y, 1);
        let (x, y) = groups_of((suns, altitudes), 8);
        pass.set_pipeline(&first_pipeline);
        pass.set_bind_group(0, &first_groups[0], &[]);
        pass.dispatch_workgroups(x, y, 1);
        pass.set_pipeline(&next_pipeline);
        for order in 1..order_count {
            pass.set_bind_group(0, &next_groups[order % 2], &[]);
            pass.dispatch_workgroups(x, y, 1);
        }
    }
    gpu.queue.submit([encoder.finish()]);
    if entries.len() >= STATIC_CACHE_LIMIT {
        entries.remove(0);
    }
    entries.push((key, transmittance.clone(), multiscattering.clone()));
    (transmittance, multiscattering)
}

impl SkyLuts {
    /// Creates the LUTs and fills the transmittance and multiple-scattering ones for `atmosphere`.
    pub fn new(gpu: &Gpu, atmosphere: &Atmosphere, settings: SkySettings, view: &SkyView) -> Self {
        let device = &gpu.device;
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("sky.uniform"),
            size: std::mem::size_of::<shader::Sky>() as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        gpu.queue.write_buffer(
            &uniform,
            0,
            bytemuck::bytes_of(&uniform_data(atmosphere, &settings, view, Mat3::IDENTITY)),
        );
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("sky.lut_sampler"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let (transmittance, multiscattering) = static_luts(gpu, atmosphere, &settings, &uniform);
        // The march (radiance and the correction's gain), the observer's residual over a coarser
        // grid, and their sum: skyview_lut, skyview_residual and skyview_resolve.wgsl.
        let marched = lut(device, "sky.skyview_marched", settings.skyview_size);
        let gain = lut(device, "sky.skyview_gain", settings.skyview_size);
        let arriving = lut(device, "sky.skyview_arriving", settings.skyview_size);
        let residual = lut(
            device,
            "sky.skyview_residual",
            settings.skyview_residual_size,
        );
        let skyview = lut(device, "sky.skyview", settings.skyview_size);
        let (skyview_pipeline, skyview_group) = Program::sky_view().compute_stage(
            device,
            "cs_skyview",
            &[
                uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(&transmittance),
                wgpu::BindingResource::TextureView(&multiscattering),
                wgpu::BindingResource::TextureView(&marched),
                wgpu::BindingResource::TextureView(&gain),
                wgpu::BindingResource::TextureView(&arriving),
            ],
        );
        let (residual_pipeline, residual_group) = Program::sky_view_residual().compute_stage(
            device,
            "cs_observer_residual",
            &[
                uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(&transmittance),
                wgpu::BindingResource::TextureView(&multiscattering),
                wgpu::BindingResource::TextureView(&arriving),
                wgpu::BindingResource::TextureView(&residual),
            ],
        );
        let (resolve_pipeline, resolve_group) = Program::sky_view_resolve().compute_stage(
            device,
            "cs_skyview_resolve",
            &[
                wgpu::BindingResource::TextureView(&marched),
                wgpu::BindingResource::TextureView(&gain),
                wgpu::BindingResource::TextureView(&residual),
                wgpu::BindingResource::TextureView(&skyview),
            ],
        );

        SkyLuts {
            settings,
            world_from_stars: std::cell::Cell::new(Mat3::IDENTITY),
            uniform,
            sampler,
            transmittance,
            multiscattering,
            skyview,
            skyview_pipeline,
            skyview_group,
            residual_pipeline,
            residual_group,
            resolve_pipeline,
            resolve_group,
        }
    }

    /// Writes the uniform for a new view (the sky-view LUT follows at the next `record_skyview`).
    pub fn set_view(&self, queue: &wgpu::Queue, atmosphere: &Atmosphere, view: &SkyView) {
        let data = uniform_data(
            atmosphere,
            &self.settings,
            view,
            self.world_from_stars.get(),
        );
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&data));
    }

    /// Turns the star map: `world_from_stars` is a rotation, the time of day's
    /// (`formats::time_of_day::SkyTime::world_from_stars`). Only the uniform's rotation is written;
    /// no LUT depends on it.
    pub fn set_stars(&self, queue: &wgpu::Queue, world_from_stars: Mat3) {
        self.world_from_stars.set(world_from_stars);
        let field = wgsl_mat3(world_from_stars.transpose());
        let offset = std::mem::offset_of!(shader::Sky, stars_from_world) as u64;
        queue.write_buffer(&self.uniform, offset, bytemuck::bytes_of(&field));
    }

    /// Recomputes the sky-view LUT.
    pub fn record_skyview(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("sky.skyview"),
            timestamp_writes: timestamps,
        });
        self.dispatch_skyview(&mut pass);
    }

    /// Recomputes the sky-view LUT within `pass`.
    pub fn dispatch_skyview(&self, pass: &mut wgpu::ComputePass<'_>) {
        let (x, y) = groups_of(self.settings.skyview_size, 8);
        pass.set_pipeline(&self.skyview_pipeline);
        pass.set_bind_group(0, &self.skyview_group, &[]);
        pass.dispatch_workgroups(x, y, 1);
        pass.set_pipeline(&self.residual_pipeline);
        pass.set_bind_group(0, &self.residual_group, &[]);
        let (rx, ry) = groups_of(self.settings.skyview_residual_size, 8);
        pass.dispatch_workgroups(rx, ry, 1);
        pass.set_pipeline(&self.resolve_pipeline);
        pass.set_bind_group(0, &self.resolve_group, &[]);
        pass.dispatch_workgroups(x, y, 1);
    }

    /// The sky radiance the renderer shows for each direction (observer frame, +Y up), per unit solar
    /// irradiance, after recomputing the sky-view LUT: for tests and the report.
    pub fn probe(&self, gpu: &Gpu, directions: &[Vec3]) -> Vec<Vec3> {
        let device = &gpu.device;
        let input: Vec<[f32; 4]> = directions
            .iter()
            .map(|d| d.extend(0.0).to_array())
            .collect();
        let bytes = (input.len().max(1) * 16) as u64;
        let storage = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: bytes,
                usage,
                mapped_at_creation: false,
            })
        };
        let directions_buffer = storage(
            "sky.probe_directions",
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        );
        gpu.queue
            .write_buffer(&directions_buffer, 0, bytemuck::cast_slice(&input));
        let output = storage(
            "sky.probe_radiance",
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        );
        let readback = storage(
            "sky.probe_readback",
            wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        );
        let (pipeline, group) = Program::sky_probe().compute_stage(
            device,
            "cs_probe",
            &[
                self.uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(&self.skyview),
                directions_buffer.as_entire_binding(),
                output.as_entire_binding(),
            ],
        );
        let mut encoder = device.create_command_encoder(&Default::default());
        self.record_skyview(&mut encoder, None);
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &group, &[]);
            pass.dispatch_workgroups((input.len() as u32).div_ceil(64), 1, 1);
        }
        encoder.copy_buffer_to_buffer(&output, 0, &readback, 0, bytes);
        let mapped = crate::gpu::submit_and_read(gpu, encoder, &readback);
        let values: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&mapped);
        values
            .iter()
            .take(directions.len())
            .map(|v| Vec3::new(v[0], v[1], v[2]))
            .collect()
    }

    pub fn transmittance(&self) -> &wgpu::TextureView {
        &self.transmittance
    }

    pub fn multiscattering(&self) -> &wgpu::TextureView {
        &self.multiscattering
    }
}

/// Transmittance from `altitude_km` toward `to_sun` to space, by quadrature of the same atmosphere
/// the LUTs hold (256 steps in f64): the sun's colour and illuminance at the observer. 0 when the
/// ground is in the way.
pub fn sun_transmittance(atmosphere: &Atmosphere, altitude_km: f32, to_sun: Vec3) -> Vec3 {
    use glam::DVec3;
    let ground = f64::from(atmosphere.bottom_radius_km);
    let top = f64::from(atmosphere.top_radius_km);
    let r = ground + f64::from(altitude_km.max(0.01));
    let d = to_sun.as_dvec3().normalize_or(DVec3::Y);
    let p = DVec3::new(0.0, r, 0.0);
    // The ground blocks the sun when the ray's closest approach lies ahead and below the ground.
    let b = p.dot(d);
    if b < 0.0 && r * r - b * b < ground * ground {
        return Vec3::ZERO;
    }
    let disc = b * b - (r * r - top * top);
    let t_end = if disc > 0.0 { -b + disc.sqrt() } else { 0.0 };
    if r >= top || t_end <= 0.0 {
        return Vec3::ONE;
    }
    let v = |c: [f32; 3]| DVec3::from(c.map(f64::from));
    let steps = 256;
    let dt = t_end / steps as f64;
    let mut depth = DVec3::ZERO;
    for i in 0..steps {
        let h = (p + d * ((i as f64 + 0.5) * dt)).length() - ground;
        let rayleigh = (-h / f64::from(atmosphere.rayleigh_scale_height_km)).exp();
        let mie = (-h / f64::from(atmosphere.mie_scale_height_km)).exp();
        let half_width = f64::from(atmosphere.ozone_width_km) / 2.0;
        let ozone = (1.0 - (h - f64::from(atmosphere.ozone_center_km)).abs() / half_width).max(0.0);
        let mie_extinction = f64::from(atmosphere.mie_scattering + atmosphere.mie_absorption);
        depth += (v(atmosphere.rayleigh_scattering) * rayleigh
            + DVec3::splat(mie_extinction * mie)
            + v(atmosphere.ozone_absorption) * ozone)
            * dt;
    }
    (-depth).exp().as_vec3()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toward(elevation_deg: f32) -> Vec3 {
        let e = elevation_deg.to_radians();
        Vec3::new(0.0, e.sin(), -e.cos())
    }

    /// The Mie moments against closed forms: isotropic-like at g = 0 (Cornette-Shanks is then
    /// Rayleigh-shaped: k1 = k3 = 0, k2 = 1/10), near Henyey-Greenstein's g^l otherwise, and finite at
    /// the stiff g = 0.999.
    #[test]
    fn mie_legendre_moments_match_known_values() {
        let k = mie_legendre_moments(0.0);
        let rayleigh = [0.0, 0.1, 0.0];
        assert!(
            k.iter().zip(rayleigh).all(|(a, b)| (a - b).abs() < 1e-5),
            "{k:?}"
        );
        let k = mie_legendre_moments(0.8);
        assert!(
            (1..=3).all(|l| (k[l - 1] - 0.8f32.powi(l as i32)).abs() < 0.1),
            "{k:?}"
        );
        let k = mie_legendre_moments(0.999);
        assert!(
            k.iter().all(|k| k.is_finite() && *k <= 1.0) && k[2] > 0.98,
            "{k:?}"
        );
    }

    /// The sun's light is redder at sunset than at noon and gone once the sun is below the horizon.
    #[test]
    fn sunset_light_is_redder_and_the_sun_can_set() {
        let atmosphere = Atmosphere::default();
        let at = |elevation| sun_transmittance(&atmosphere, 0.0, toward(elevation));
        let (noon, sunset) = (at(60.0), at(2.0));
        let redness = |t: Vec3| t.x / t.z;
        assert!(
            redness(sunset) > 3.0 * redness(noon),
            "noon {noon}, sunset {sunset}"
        );
        assert!(
            noon.min_element() > 0.5 && noon.max_element() < 1.0,
            "{noon}"
        );
        assert_eq!(at(-1.0), Vec3::ZERO);
        assert_eq!(at(-90.0), Vec3::ZERO);
        // From above the atmosphere nothing is in the way.
        assert_eq!(
            sun_transmittance(&atmosphere, 150.0, toward(10.0)),
            Vec3::ONE
        );
        // Straight up from 10 km, less air than from the ground.
        let high = sun_transmittance(&atmosphere, 10.0, Vec3::Y);
        assert!(high.z > sun_transmittance(&atmosphere, 0.0, Vec3::Y).z);
    }
}
