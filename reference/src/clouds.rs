//! The cloud layer's march in f64: the density field of `formats::clouds` over the baked noise, sampled
//! as the GPU's filtering does (trilinear, tiling, texel centres at `(i + 0.5) / n`), integrated along a
//! ray with many equal steps and a fine light march, under the plain light of
//! `shaders/clouds/plain_light.wgsl` (a sun of fixed illuminance, a uniform ambient). It mirrors
//! `shaders/clouds/common.wgsl` function by function; what differs is only the quadrature: the GPU's
//! few growing steps and doubling light steps against these converged ones.

use formats::clouds::Clouds;
use glam::DVec3;

/// The pack's noise (byte layouts of `formats::pack::CloudLayer`).
#[derive(Clone, Copy, Debug)]
pub struct Noise<'a> {
    pub shape: &'a [u8],
    pub detail: &'a [u8],
    pub weather: &'a [u8],
}

/// The cloud field seen from a camera: settings, noise, and where the camera samples each tile.
#[derive(Clone, Debug)]
pub struct Field<'a> {
    pub clouds: &'a Clouds,
    pub noise: Noise<'a>,
    pub planet_radius_m: f64,
    /// The camera's altitude (m).
    pub camera_altitude_m: f64,
    /// `Clouds::noise_origin` of the shape, detail and weather tiles.
    pub origins: [[f64; 3]; 3],
}

/// The plain light: toward the sun (unit), its illuminance (lux) and a uniform ambient radiance (nits).
#[derive(Clone, Copy, Debug)]
pub struct Light {
    pub to_sun: DVec3,
    pub sun_illuminance: DVec3,
    pub ambient: DVec3,
}

/// A march's result: radiance toward the camera (nits) and transmittance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct March {
    pub radiance: DVec3,
    pub transmittance: f64,
}

/// Where the measurements' rays start, for the default layer (1.5 to 4 km): a name, the camera's
/// altitude (m) and the elevations its rays span (degrees, from above only downward).
pub const VANTAGES: [(&str, f64, f64, f64); 3] = [
    ("below", 300.0, 3.0, 90.0),
    ("inside", 2600.0, -60.0, 60.0),
    ("above", 6000.0, -90.0, -3.0),
];

/// `count` unit directions spread evenly over elevations `lo..hi` degrees, turning by the golden angle
/// in azimuth from one to the next.
pub fn directions(count: usize, lo: f64, hi: f64) -> Vec<DVec3> {
    (0..count)
        .map(|i| {
            let u = (i as f64 + 0.5) / count as f64;
            let elevation = (lo + (hi - lo) * u).to_radians();
            let azimuth = i as f64 * 2.399_963_229_728_653;
            DVec3::new(
                elevation.cos() * azimuth.cos(),
                elevation.sin(),
                elevation.cos() * azimuth.sin(),
            )
        })
        .collect()
}

fn saturate(v: f64) -> f64 {
    v.clamp(0.0, 1.0)
}

fn smoothstep(lo: f64, hi: f64, x: f64) -> f64 {
    let t = saturate((x - lo) / (hi - lo));
    t * t * (3.0 - 2.0 * t)
}

/// Texel `i` of a tile of `n` texels along an axis, wrapped, and the weight of the next one at
/// coordinate `u` (in tiles).
fn taps(u: f64, n: usize) -> (usize, usize, f64) {
    let x = u * n as f64 - 0.5;
    let i = x.floor();
    let f = x - i;
    let i = (i as i64).rem_euclid(n as i64) as usize;
    (i, (i + 1) % n, f)
}

/// Trilinear sample of a cube of `n^3` unorm bytes (x fastest, then y, then z) at `u` (tiles).
fn sample_volume(bytes: &[u8], u: [f64; 3]) -> f64 {
    let n = (bytes.len() as f64).cbrt().round() as usize;
    let (x0, x1, fx) = taps(u[0], n);
    let (y0, y1, fy) = taps(u[1], n);
    let (z0, z1, fz) = taps(u[2], n);
    let at = |x: usize, y: usize, z: usize| f64::from(bytes[(z * n + y) * n + x]) / 255.0;
    let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
    let plane = |z| {
        lerp(
            lerp(at(x0, y0, z), at(x1, y0, z), fx),
            lerp(at(x0, y1, z), at(x1, y1, z), fx),
            fy,
        )
    };
    lerp(plane(z0), plane(z1), fz)
}

/// Bilinear sample of the weather map (`n^2` texels of two bytes, x fastest, then z) at `u` (tiles).
fn sample_weather(bytes: &[u8], u: [f64; 2]) -> [f64; 2] {
    let n = ((bytes.len() / 2) as f64).sqrt().round() as usize;
    let (x0, x1, fx) = taps(u[0], n);
    let (z0, z1, fz) = taps(u[1], n);
    let at = |x: usize, z: usize, c: usize| f64::from(bytes[(z * n + x) * 2 + c]) / 255.0;
    [0, 1].map(|c| {
        let near = at(x0, z0, c) + (at(x1, z0, c) - at(x0, z0, c)) * fx;
        let far = at(x0, z1, c) + (at(x1, z1, c) - at(x0, z1, c)) * fx;
        near + (far - near) * fz
    })
}

/// The GPU's octaves of multiple scattering (`CLOUD_OCTAVE*` in `shaders/clouds/common.wgsl`).
const OCTAVES: usize = 4;
const OCTAVE_EXTINCTION: f64 = 0.35;
const OCTAVE_CONTRIBUTION: f64 = 0.6;
const OCTAVE_ECCENTRICITY: f64 = 0.0;

fn henyey_greenstein(mu: f64, g: f64) -> f64 {
    let g2 = g * g;
    (1.0 - g2) / (4.0 * std::f64::consts::PI * (1.0 + g2 - 2.0 * g * mu).max(1e-6).powf(1.5))
}

impl<'a> Field<'a> {
    /// The layer `clouds` over the pack's `noise` seen from a camera at world `camera` (metres)
    /// after `time_s` seconds of wind: the origins the runtime's uniform gets.
    pub fn seen_from(
        clouds: &'a Clouds,
        noise: &formats::pack::CloudNoise<'a>,
        planet_radius_m: f64,
        camera: DVec3,
        time_s: f64,
    ) -> Self {
        let at = camera.to_array();
        Field {
            clouds,
            noise: Noise {
                shape: noise.shape,
                detail: noise.detail,
                weather: noise.weather,
            },
            planet_radius_m,
            camera_altitude_m: camera.y.max(0.0),
            origins: [
                clouds.shape_scale_m,
                clouds.detail_scale_m,
                clouds.weather_scale_m,
            ]
            .map(|scale| clouds.noise_origin(at, time_s, scale)),
        }
    }

    /// Altitude above the ground of camera-relative point `p` (m).
    pub fn altitude(&self, p: DVec3) -> f64 {
        let c = DVec3::new(0.0, -(self.planet_radius_m + self.camera_altitude_m), 0.0);
        (p - c).length() - self.planet_radius_m
    }

    /// Distances along unit `dir` from the camera to the sphere `h` metres above the ground, nearest
    /// first.
    fn sphere_hits(&self, dir: DVec3, h: f64) -> Option<(f64, f64)> {
        self.sphere_hits_from(DVec3::ZERO, dir, h)
    }

    /// The part of the ray inside the layer (near, far), empty when far <= near.
    pub fn layer_span(&self, dir: DVec3) -> (f64, f64) {
        let a = self.camera_altitude_m;
        let (bottom, top) = (self.clouds.bottom_m, self.clouds.top_m);
        let entered = |hits: Option<(f64, f64)>| hits.filter(|&(n, f)| f > n && n > 0.0);
        let top_hits = self.sphere_hits(dir, top);
        let bottom_hits = self.sphere_hits(dir, bottom);
        let mut span = (0.0, -1.0);
        if a > top {
            if let Some((near, far)) = entered(top_hits) {
                span = (near, entered(bottom_hits).map_or(far, |b| b.0));
            }
        } else if a >= bottom {
            let far = entered(bottom_hits).map_or(top_hits.map_or(-1.0, |t| t.1), |b| b.0);
            span = (0.0, far);
        } else if let (Some(b), Some(t)) = (bottom_hits, top_hits) {
            span = (b.1, t.1);
        }
        if let Some((ground, _)) = entered(self.sphere_hits(dir, 0.0)) {
            span.1 = span.1.min(ground);
        }
        span
    }

    fn at(&self, which: usize, p: DVec3, inverse_scale: f64) -> [f64; 3] {
        let o = self.origins[which];
        [
            o[0] + p.x * inverse_scale,
            o[1] + p.y * inverse_scale,
            o[2] + p.z * inverse_scale,
        ]
    }

    /// The density at camera-relative `p` (formats::clouds documents the field).
    pub fn density(&self, p: DVec3) -> f64 {
        let c = self.clouds;
        let hf = (self.altitude(p) - c.bottom_m) / (c.top_m - c.bottom_m);
        if hf <= 0.0 || hf >= 1.0 {
            return 0.0;
        }
        let w = self.at(2, p, 1.0 / c.weather_scale_m);
        let [wc, wt] = sample_weather(self.noise.weather, [w[0], w[2]]);
        let coverage = saturate(wc + 2.0 * c.coverage - 1.0);
        if coverage <= 0.0 {
            return 0.0;
        }
        let t = saturate(wt + 2.0 * c.cloud_type - 1.0);
        let top = 0.3 + 0.7 * t;
        let g = smoothstep(0.0, 0.08, hf) * (1.0 - smoothstep(0.6 * top, top, hf));
        let s = sample_volume(self.noise.shape, self.at(0, p, 1.0 / c.shape_scale_m));
        let b = saturate((s * g - (1.0 - coverage)) / coverage) * coverage;
        if b <= 0.0 {
            return 0.0;
        }
        let e = c.detail_strength
            * sample_volume(self.noise.detail, self.at(1, p, 1.0 / c.detail_scale_m));
        saturate((b - e) / (1.0 - e))
    }

    /// The dual-lobe phase.
    pub(crate) fn phase(&self, mu: f64) -> f64 {
        self.phase_scaled(mu, 1.0)
    }

    /// The dual-lobe phase with both eccentricities scaled by `eccentricity`.
    fn phase_scaled(&self, mu: f64, eccentricity: f64) -> f64 {
        let c = self.clouds;
        let forward = henyey_greenstein(mu, c.phase_forward * eccentricity);
        let backward = henyey_greenstein(mu, c.phase_backward * eccentricity);
        backward + (forward - backward) * c.phase_blend
    }

    /// The sun's light scattered per unit scattering coefficient and illuminance at optical depth
    /// `tau` from it, by the GPU's octaves (`cloud_sun_scattering`).
    fn sun_scattering(&self, tau: f64, mu: f64) -> f64 {
        let (mut extinction, mut contribution, mut eccentricity) = (1.0, 1.0, 1.0);
        let mut sum = 0.0;
        for _ in 0..OCTAVES {
            sum += contribution * self.phase_scaled(mu, eccentricity) * (-extinction * tau).exp();
            extinction *= OCTAVE_EXTINCTION;
            contribution *= OCTAVE_CONTRIBUTION;
            eccentricity *= OCTAVE_ECCENTRICITY;
        }
        sum
    }

    /// Optical depth from `p` toward the sun over `length` metres, `steps` equal midpoint steps.
    fn light_optical_depth(&self, p: DVec3, to_sun: DVec3, length: f64, steps: usize) -> f64 {
        let ds = length / steps as f64;
        let sum: f64 = (0..steps)
            .map(|j| self.density(p + to_sun * ((j as f64 + 0.5) * ds)))
            .sum();
        sum * ds * self.clouds.extinction_per_m
    }

    /// Radiance scattered at `p` toward the camera per unit scattering coefficient: the sun by
    /// octaves over the light march's optical depth, and the ambient (uniform here, so the GPU's
    /// blend from the light below to the light above is the ambient itself; `cloud_in_scattering`
    /// in `shaders/clouds/common.wgsl`).
    fn in_scattering(&self, p: DVec3, mu: f64, light: &Light, light_march: (f64, usize)) -> DVec3 {
        let mut direct = DVec3::ZERO;
        if light.sun_illuminance.max_element() > 0.0 {
            let tau = self.light_optical_depth(p, light.to_sun, light_march.0, light_march.1);
            direct = light.sun_illuminance * self.sun_scattering(tau, mu);
        }
        direct + light.ambient
    }

    /// The march along unit `dir` up to `limit` metres and `max_distance` past the layer's entry,
    /// `steps` equal steps
    /// sampled mid-step, the light march (length in metres, steps) toward the sun from each.
    pub fn march(
        &self,
        dir: DVec3,
        limit: f64,
        max_distance: f64,
        light: &Light,
        light_march: (f64, usize),
        steps: usize,
    ) -> March {
        let mut m = March {
            radiance: DVec3::ZERO,
            transmittance: 1.0,
        };
        let (near, far) = self.layer_span(dir);
        let far = far.min(limit).min(near + max_distance);
        if far <= near {
            return m;
        }
        let mu = dir.dot(light.to_sun);
        let dt = (far - near) / steps as f64;
        let c = self.clouds;
        for k in 0..steps {
            let p = dir * (near + (k as f64 + 0.5) * dt);
            let d = self.density(p);
            if d > 0.0 {
                let step_t = (-c.extinction_per_m * d * dt).exp();
                let absorbed = m.transmittance * (1.0 - step_t);
                m.radiance += absorbed * c.albedo * self.in_scattering(p, mu, light, light_march);
                m.transmittance *= step_t;
                if m.transmittance < 1e-7 {
                    break;
                }
            }
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field<'a>(clouds: &'a Clouds, noise: Noise<'a>, altitude: f64) -> Field<'a> {
        Field {
            clouds,
            noise,
            planet_radius_m: 6_360_000.0,
            camera_altitude_m: altitude,
            origins: [[0.0; 3]; 3],
        }
    }

    #[test]
    fn a_uniform_slab_transmits_by_beer_lambert() {
        // Every texel 255: coverage 1 and type 1 give density g(hf) (the height profile) times 1,
        // less the detail's erosion e = strength: d = (g - e) / (1 - e) where positive.
        let clouds = Clouds {
            coverage: 1.0,
            cloud_type: 1.0,
            detail_strength: 0.0,
            extinction_per_m: 0.001,
            ..Clouds::default()
        };
        let ones = vec![255u8; 64];
        let weather = vec![255u8; 32];
        let f = field(
            &clouds,
            Noise {
                shape: &ones,
                detail: &ones,
                weather: &weather,
            },
            0.0,
        );
        let light = Light {
            to_sun: DVec3::Y,
            sun_illuminance: DVec3::ZERO,
            ambient: DVec3::ZERO,
        };
        let m = f.march(DVec3::Y, f64::INFINITY, 1e9, &light, (1000.0, 64), 4096);
        // Straight up the optical depth is the extinction times the integral of g over the layer.
        let (h0, h1) = (clouds.bottom_m, clouds.top_m);
        let n = 100_000;
        let integral: f64 = (0..n)
            .map(|i| {
                let hf = (i as f64 + 0.5) / n as f64;
                smoothstep(0.0, 0.08, hf) * (1.0 - smoothstep(0.6, 1.0, hf))
            })
            .sum::<f64>()
            * (h1 - h0)
            / n as f64;
        let expected = (-clouds.extinction_per_m * integral).exp();
        assert!(
            (m.transmittance - expected).abs() < 1e-4,
            "{} vs {expected}",
            m.transmittance
        );
    }

    #[test]
    fn spans_from_below_inside_and_above() {
        let clouds = Clouds::default();
        let empty = Noise {
            shape: &[0; 64],
            detail: &[0; 64],
            weather: &[0; 32],
        };
        let below = field(&clouds, empty, 10.0);
        let (near, far) = below.layer_span(DVec3::Y);
        assert!((near - 1490.0).abs() < 1e-6 && (far - 3990.0).abs() < 1e-6);
        // Looking down from below: the ground is in the way.
        let (near, far) = below.layer_span(-DVec3::Y);
        assert!(far <= near);
        let inside = field(&clouds, empty, 2000.0);
        let (near, far) = inside.layer_span(-DVec3::Y);
        assert!(near == 0.0 && (far - 500.0).abs() < 1e-6);
        let above = field(&clouds, empty, 10_000.0);
        let (near, far) = above.layer_span(-DVec3::Y);
        assert!((near - 6000.0).abs() < 1e-6 && (far - 8500.0).abs() < 1e-6);
        // Near the horizon from below the ray runs a long way through the layer.
        let (near, far) = below.layer_span(DVec3::new(1.0, 0.0, 0.0));
        assert!(near > 130_000.0 && far > near + 50_000.0, "{near} {far}");
    }
}
