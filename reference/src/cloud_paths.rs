//! The cloud layer's light by volumetric path tracing, in f64: what the GPU's march approximates, with
//! none of its shortcuts.
//!
//! **What is computed.** For a ray from the camera, the radiance the layer scatters toward the camera
//! (nits) and the layer's transmittance along the ray, under the plain light of
//! [`crate::clouds::Light`]: a sun of fixed illuminance (a delta light) and a uniform ambient radiance
//! from every direction. Light that passes the layer unscattered (what lies behind it) is not part of
//! the radiance, as in the GPU's march.
//!
//! **How.** The medium is the layer's density field ([`Field::density`], the same baked noise the GPU
//! samples: that is what is shared) with extinction `extinction_per_m * density` and single-scattering
//! albedo `albedo`. Free flights by delta tracking (the majorant is `extinction_per_m`, the density
//! being at most 1) through every stretch of the spherical shell the ray crosses (a ray that dips under
//! the layer's bottom and comes back meets it again); at every real collision the throughput takes the
//! albedo, the sun is added by next-event estimation with its transmittance by ratio tracking all the
//! way out of the layer (or zero where the planet is in the way), and the next direction is drawn from
//! the dual-lobe Henyey-Greenstein phase exactly (a lobe by its weight, then its cosine), so every
//! scattering order is followed with the phase function alone: no two-stream term, powder term,
//! ambient ramp, light-march length or distance cap. A path that leaves the layer after scattering
//! collects the ambient. Russian roulette after the fourth collision, against the throughput. The
//! transmittance along the camera's ray is a fine midpoint quadrature of the optical depth (2 m steps).
//!
//! Geometry as in [`crate::clouds`]: positions relative to the camera, +Y up, the planet's centre
//! `planet_radius_m + camera_altitude_m` below the camera.

use glam::DVec3;

use crate::clouds::{Field, Light};

/// A pixel's estimate: the mean radiance of its paths, that mean's standard error, and the
/// transmittance along its ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    pub radiance: DVec3,
    pub radiance_se: DVec3,
    pub transmittance: f64,
    pub paths: u32,
}

/// Where a free flight ends.
enum Flight {
    /// A real collision at this point.
    Collision(DVec3),
    /// Out of the layer for good (up into space, or down to the ground).
    Escaped,
    /// At the camera ray's surface (`limit`).
    Surface,
}

/// Step of the transmittance quadrature along the camera's ray (m).
const QUADRATURE_STEP_M: f64 = 2.0;
/// Collisions before Russian roulette starts.
const ROULETTE_AFTER: u32 = 4;
/// Past a stretch's end, where the next one is looked for from (m): a millimetre, so a point on a
/// sphere is not taken as lying on it again.
const NUDGE_M: f64 = 1e-3;

impl Field<'_> {
    fn centre(&self) -> DVec3 {
        DVec3::new(0.0, -(self.planet_radius_m + self.camera_altitude_m), 0.0)
    }

    /// Both distances (nearest first) along unit `w` from camera-relative `x` to the sphere `h`
    /// metres above the ground, or None when the line misses it.
    pub(crate) fn sphere_hits_from(&self, x: DVec3, w: DVec3, h: f64) -> Option<(f64, f64)> {
        let r = self.planet_radius_m;
        let p = x - self.centre();
        let altitude = p.length() - r;
        let b = p.dot(w);
        // |p|^2 - (r + h)^2 as a product, so points near the sphere keep their precision.
        let c = (altitude - h) * (2.0 * r + altitude + h);
        let disc = b * b - c;
        if disc < 0.0 {
            return None;
        }
        let s = disc.sqrt();
        let q = if b >= 0.0 { -b - s } else { -b + s };
        if q == 0.0 {
            return Some((0.0, 0.0));
        }
        let (t0, t1) = (q, c / q);
        Some((t0.min(t1), t0.max(t1)))
    }

    /// Whether the ray from `x` along `w` meets the ground ahead.
    fn meets_ground(&self, x: DVec3, w: DVec3) -> bool {
        self.sphere_hits_from(x, w, 0.0)
            .is_some_and(|(near, far)| far > 0.0 && near > 0.0)
    }

    /// The next stretch `(near, far)` of the ray from `x` along unit `w` inside the layer and before
    /// the ground, or None when it never enters the layer again.
    fn next_span(&self, x: DVec3, w: DVec3) -> Option<(f64, f64)> {
        let (near, far) = self.sphere_hits_from(x, w, self.clouds.top_m)?;
        if far <= 0.0 {
            return None;
        }
        let (mut near, mut far) = (near.max(0.0), far);
        if let Some((ground, _)) = self
            .sphere_hits_from(x, w, 0.0)
            .filter(|&(near, far)| far > 0.0 && near > 0.0)
        {
            far = far.min(ground);
        }
        if let Some((enter, exit)) = self.sphere_hits_from(x, w, self.clouds.bottom_m) {
            if enter <= near && exit > near {
                near = exit;
            } else if enter > near && enter < far {
                far = enter;
            }
        }
        (far > near).then_some((near, far))
    }

    /// A free flight by delta tracking from `x` along `w`, ending at `limit` metres at most.
    fn free_flight(&self, x: DVec3, w: DVec3, limit: f64, rng: &mut fastrand::Rng) -> Flight {
        let majorant = self.clouds.extinction_per_m;
        let (mut x, mut travelled) = (x, 0.0);
        loop {
            let Some((near, far)) = self.next_span(x, w) else {
                return Flight::Escaped;
            };
            let far = far.min(limit - travelled);
            if far <= near {
                return Flight::Surface;
            }
            let mut t = near;
            loop {
                t -= (1.0 - rng.f64()).ln() / majorant;
                if t >= far {
                    break;
                }
                let p = x + w * t;
                if rng.f64() < self.density(p) {
                    return Flight::Collision(p);
                }
            }
            if travelled + far >= limit {
                return Flight::Surface;
            }
            travelled += far + NUDGE_M;
            x += w * (far + NUDGE_M);
        }
    }

    /// Transmittance of the layer from `x` along `w` out of it, by ratio tracking with Russian
    /// roulette below 0.1 (zero where the ground is in the way).
    fn transmittance_out(&self, x: DVec3, w: DVec3, rng: &mut fastrand::Rng) -> f64 {
        if self.meets_ground(x, w) {
            return 0.0;
        }
        let majorant = self.clouds.extinction_per_m;
        let mut x = x;
        let mut transmittance = 1.0;
        while let Some((near, far)) = self.next_span(x, w) {
            let mut t = near;
            loop {
                t -= (1.0 - rng.f64()).ln() / majorant;
                if t >= far {
                    break;
                }
                transmittance *= 1.0 - self.density(x + w * t);
                if transmittance < 0.1 {
                    if rng.f64() < 0.5 {
                        return 0.0;
                    }
                    transmittance *= 2.0;
                }
            }
            x += w * (far + NUDGE_M);
        }
        transmittance
    }

    /// A direction drawn from the dual-lobe phase about the direction of travel `w`.
    fn sample_phase(&self, w: DVec3, rng: &mut fastrand::Rng) -> DVec3 {
        let c = self.clouds;
        let g = if rng.f64() < c.phase_blend {
            c.phase_forward
        } else {
            c.phase_backward
        };
        let u = rng.f64();
        let cos = if g.abs() < 1e-4 {
            1.0 - 2.0 * u
        } else {
            let s = (1.0 - g * g) / (1.0 - g + 2.0 * g * u);
            ((1.0 + g * g - s * s) / (2.0 * g)).clamp(-1.0, 1.0)
        };
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        let phi = std::f64::consts::TAU * rng.f64();
        let (a, b) = w.any_orthonormal_pair();
        (w * cos + (a * phi.cos() + b * phi.sin()) * sin).normalize()
    }

    /// One path's radiance toward the camera along unit `dir` (camera at the origin), its first
    /// flight ending at `limit` metres.
    pub fn path_radiance(
        &self,
        dir: DVec3,
        limit: f64,
        light: &Light,
        rng: &mut fastrand::Rng,
    ) -> DVec3 {
        let albedo = self.clouds.albedo;
        let (mut x, mut w, mut limit) = (DVec3::ZERO, dir, limit);
        let mut throughput = 1.0;
        let mut radiance = DVec3::ZERO;
        for collisions in 0.. {
            match self.free_flight(x, w, limit, rng) {
                Flight::Surface => break,
                // Unscattered light from behind the layer is the background's, not the clouds'.
                Flight::Escaped if collisions == 0 => break,
                Flight::Escaped => {
                    radiance += throughput * light.ambient;
                    break;
                }
                Flight::Collision(p) => {
                    throughput *= albedo;
                    if light.sun_illuminance.max_element() > 0.0 {
                        let sun = self.transmittance_out(p, light.to_sun, rng);
                        if sun > 0.0 {
                            radiance += light.sun_illuminance
                                * (throughput * self.phase(w.dot(light.to_sun)) * sun);
                        }
                    }
                    if collisions >= ROULETTE_AFTER {
                        let survive = throughput.clamp(0.05, 1.0);
                        if rng.f64() >= survive {
                            break;
                        }
                        throughput /= survive;
                    }
                    x = p;
                    w = self.sample_phase(w, rng);
                    limit = f64::INFINITY;
                }
            }
        }
        radiance
    }

    /// Optical depth of the layer along unit `dir` from the camera up to `limit` metres, by the
    /// midpoint rule in steps of at most [`QUADRATURE_STEP_M`].
    pub fn optical_depth(&self, dir: DVec3, limit: f64) -> f64 {
        let (mut x, mut travelled, mut tau) = (DVec3::ZERO, 0.0, 0.0);
        while let Some((near, far)) = self.next_span(x, dir) {
            let far = far.min(limit - travelled);
            if far <= near {
                break;
            }
            let steps = ((far - near) / QUADRATURE_STEP_M).ceil().max(1.0);
            let dt = (far - near) / steps;
            let mut sum = 0.0;
            for k in 0..steps as usize {
                sum += self.density(x + dir * (near + (k as f64 + 0.5) * dt));
            }
            tau += sum * dt * self.clouds.extinction_per_m;
            travelled += far + NUDGE_M;
            x += dir * (far + NUDGE_M);
        }
        tau
    }

    /// A pixel's estimate along unit `dir` up to `limit` metres from `paths` paths seeded by `seed`.
    pub fn path_trace(
        &self,
        dir: DVec3,
        limit: f64,
        light: &Light,
        paths: u32,
        seed: u64,
    ) -> Estimate {
        let transmittance = (-self.optical_depth(dir, limit)).exp();
        let mut rng = fastrand::Rng::with_seed(seed);
        let (mut sum, mut squares) = (DVec3::ZERO, DVec3::ZERO);
        if transmittance < 1.0 {
            for _ in 0..paths {
                let l = self.path_radiance(dir, limit, light, &mut rng);
                sum += l;
                squares += l * l;
            }
        }
        let n = f64::from(paths.max(1));
        let mean = sum / n;
        let variance = (squares / n - mean * mean).max(DVec3::ZERO) * (n / (n - 1.0).max(1.0));
        Estimate {
            radiance: mean,
            radiance_se: (variance / n).map(f64::sqrt),
            transmittance,
            paths,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clouds::Noise;
    use formats::clouds::Clouds;

    const ONES: [u8; 64] = [255; 64];
    const WEATHER: [u8; 32] = [255; 32];

    /// A layer of density g(height) alone (every texel full), `extinction` per metre.
    fn slab(extinction: f64, albedo: f64) -> Clouds {
        Clouds {
            coverage: 1.0,
            cloud_type: 1.0,
            detail_strength: 0.0,
            extinction_per_m: extinction,
            albedo,
            ..Clouds::default()
        }
    }

    fn field(clouds: &Clouds, altitude: f64) -> Field<'_> {
        Field {
            clouds,
            noise: Noise {
                shape: &ONES,
                detail: &ONES,
                weather: &WEATHER,
            },
            planet_radius_m: 6_360_000.0,
            camera_altitude_m: altitude,
            origins: [[0.0; 3]; 3],
        }
    }

    #[test]
    fn ratio_tracking_agrees_with_the_quadrature() {
        let clouds = slab(0.0005, 1.0);
        let f = field(&clouds, 300.0);
        let dir = DVec3::new(0.3, 0.8, -0.2).normalize();
        let expected = (-f.optical_depth(dir, f64::INFINITY)).exp();
        assert!(expected > 0.2 && expected < 0.8, "{expected}");
        let mut rng = fastrand::Rng::with_seed(7);
        let n = 20_000;
        let mean = (0..n)
            .map(|_| f.transmittance_out(DVec3::ZERO, dir, &mut rng))
            .sum::<f64>()
            / f64::from(n);
        // Each estimate lies in [0, 1]: the standard error is at most 0.5 / sqrt(n) = 0.0035.
        assert!((mean - expected).abs() < 0.012, "{mean} vs {expected}");
    }

    #[test]
    fn a_lossless_layer_under_a_uniform_sky_sends_back_what_it_hides() {
        // Without absorption a uniform radiance field is the transport's solution: what the layer
        // scatters toward the camera is the ambient it hides, (1 - T) L_a, whatever the orders.
        let clouds = slab(0.004, 1.0);
        let light = Light {
            to_sun: DVec3::Y,
            sun_illuminance: DVec3::ZERO,
            ambient: DVec3::splat(1000.0),
        };
        for (altitude, dir) in [
            (300.0, DVec3::new(0.2, 0.9, 0.1)),
            (2600.0, DVec3::new(1.0, 0.05, 0.0)),
            (6000.0, DVec3::new(0.1, -0.7, 0.4)),
        ] {
            let f = field(&clouds, altitude);
            let e = f.path_trace(dir.normalize(), f64::INFINITY, &light, 4000, 11);
            let expected = (1.0 - e.transmittance) * 1000.0;
            let error = (e.radiance.x - expected).abs();
            assert!(
                error < 4.0 * e.radiance_se.x + 1.0,
                "from {altitude} m: {} +- {} vs {expected}",
                e.radiance.x,
                e.radiance_se.x
            );
        }
    }

    #[test]
    fn a_black_layer_sends_nothing_and_a_thin_one_scatters_the_sun_once() {
        let light = Light {
            to_sun: DVec3::new(0.0, 0.6, 0.8),
            sun_illuminance: DVec3::splat(1e5),
            ambient: DVec3::ZERO,
        };
        let dir = DVec3::new(0.0, 0.8, 0.6);
        let black = slab(0.004, 0.0);
        let f = field(&black, 300.0);
        assert_eq!(
            f.path_trace(dir, f64::INFINITY, &light, 200, 3).radiance,
            DVec3::ZERO
        );
        // Optically thin: single scattering, E p(mu) albedo (1 - T) with the sun's path nearly clear.
        let thin = slab(1e-6, 0.9);
        let f = field(&thin, 300.0);
        let e = f.path_trace(dir, f64::INFINITY, &light, 200_000, 5);
        let expected = 1e5 * f.phase(dir.dot(light.to_sun)) * 0.9 * (1.0 - e.transmittance);
        assert!(
            (e.radiance.x - expected).abs() < 4.0 * e.radiance_se.x + 0.01 * expected,
            "{} +- {} vs {expected}",
            e.radiance.x,
            e.radiance_se.x
        );
    }
}
