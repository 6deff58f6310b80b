//! Sky radiance of a [`formats::atmosphere::Atmosphere`], in f64.
//!
//! **What is computed.** The radiance an observer sees looking along `view`, per unit of solar
//! irradiance at the top of the atmosphere: light the air scatters toward the observer along the view
//! ray, up to the top of the atmosphere or the ground. The ground's own radiance and the sun's disk are
//! not included (geometry and the sun are drawn apart), but light the ground reflects does feed the
//! multiple scattering. The sun is a point for scattering.
//!
//! **How.** Single scattering is a quadrature along the view ray ([`SINGLE_STEPS`] steps, each integrated
//! exactly for a constant medium, as `(1 - exp(-sigma_t dt)) / sigma_t`). Transmittance toward the sun
//! comes from a fine table of optical depth to the top of the atmosphere over (altitude, zenith angle), in
//! Bruneton's parametrisation, built by Simpson quadrature and checked against direct marching in the
//! tests (it is a way to integrate, not a shortcut: its error stays below 1e-3, the worst for rays that
//! graze the ground, against the 2% the sky is held to). Multiple scattering is
//! an unbiased path tracer over the same medium: at every vertex, next-event estimation of the sun along
//! the whole next segment, one scattering point drawn in proportion to transmittance times scattering,
//! a direction drawn from the phase functions mixed with a lobe about the sun (or cosine-weighted at the
//! Lambertian ground), and Russian roulette after the third bounce, against the walk's own starting
//! throughput. [`Estimate`] reports the standard error of that part.
//!
//! Geometry: the planet's centre is the origin, the observer stands at `(0, R + altitude, 0)`, so
//! `+Y` is the local zenith; an altitude below the ground is clamped to it.

use formats::atmosphere::Atmosphere;
use glam::DVec3;

/// Quadrature steps of single scattering along the view ray.
pub const SINGLE_STEPS: usize = 2048;
/// Steps per path segment of the multiple-scattering walk.
pub const PATH_STEPS: usize = 192;
/// Transmittance table resolution (altitude x view angle).
const TABLE_R: usize = 128;
const TABLE_MU: usize = 2048;
/// Quadrature steps per table entry.
const TABLE_STEPS: usize = 400;
/// Altitude above the ground an observer is raised to, km (as the runtime does: its f32 positions are
/// planet-centred).
const MIN_ALTITUDE_KM: f64 = 0.01;

use std::f64::consts::PI;

pub fn rayleigh_phase(mu: f64) -> f64 {
    3.0 / (16.0 * PI) * (1.0 + mu * mu)
}

/// Cornette-Shanks, as the atmosphere module specifies.
pub fn mie_phase(mu: f64, g: f64) -> f64 {
    let g2 = g * g;
    let denominator = (2.0 + g2) * (1.0 + g2 - 2.0 * g * mu).max(1e-12).powf(1.5);
    3.0 / (8.0 * PI) * (1.0 - g2) * (1.0 + mu * mu) / denominator
}

fn henyey_greenstein(mu: f64, g: f64) -> f64 {
    let g2 = g * g;
    (1.0 - g2) / (4.0 * PI * (1.0 + g2 - 2.0 * g * mu).max(1e-12).powf(1.5))
}

/// The medium in f64.
#[derive(Clone, Debug)]
struct Medium {
    ground: f64,
    top: f64,
    rayleigh: DVec3,
    rayleigh_height: f64,
    mie_scattering: f64,
    mie_extinction: f64,
    mie_height: f64,
    g: f64,
    ozone: DVec3,
    ozone_center: f64,
    ozone_half_width: f64,
    albedo: DVec3,
}

/// Scattering at a point: Rayleigh (per channel) and Mie (grey), and extinction.
struct Coefficients {
    rayleigh: DVec3,
    mie: f64,
    extinction: DVec3,
}

impl Medium {
    fn new(a: &Atmosphere) -> Self {
        let v = |c: [f32; 3]| DVec3::from(c.map(f64::from));
        Medium {
            ground: a.bottom_radius_km.into(),
            top: a.top_radius_km.into(),
            rayleigh: v(a.rayleigh_scattering),
            rayleigh_height: a.rayleigh_scale_height_km.into(),
            mie_scattering: a.mie_scattering.into(),
            mie_extinction: f64::from(a.mie_scattering) + f64::from(a.mie_absorption),
            mie_height: a.mie_scale_height_km.into(),
            g: a.mie_g.into(),
            ozone: v(a.ozone_absorption),
            ozone_center: a.ozone_center_km.into(),
            ozone_half_width: f64::from(a.ozone_width_km) / 2.0,
            albedo: v(a.ground_albedo),
        }
    }

    fn at(&self, radius: f64) -> Coefficients {
        let h = (radius - self.ground).max(0.0);
        let rayleigh = self.rayleigh * (-h / self.rayleigh_height).exp();
        let mie_density = (-h / self.mie_height).exp();
        let ozone = (1.0 - (h - self.ozone_center).abs() / self.ozone_half_width).max(0.0);
        Coefficients {
            rayleigh,
            mie: self.mie_scattering * mie_density,
            extinction: rayleigh
                + DVec3::splat(self.mie_extinction * mie_density)
                + self.ozone * ozone,
        }
    }
}

/// Distances along `p + t d` where it is inside the sphere of `radius`, if it meets it ahead.
fn sphere_span(p: DVec3, d: DVec3, radius: f64) -> Option<(f64, f64)> {
    let b = p.dot(d);
    let c = p.length_squared() - radius * radius;
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let root = disc.sqrt();
    let (near, far) = (-b - root, -b + root);
    (far > 0.0).then_some((near.max(0.0), far))
}

/// Distance to the ground along the ray, if it hits it ahead.
fn ground_hit(p: DVec3, d: DVec3, ground: f64) -> Option<f64> {
    let b = p.dot(d);
    let c = p.length_squared() - ground * ground;
    let disc = b * b - c;
    let t = -b - disc.max(0.0).sqrt();
    (disc >= 0.0 && t > 0.0 && b < 0.0).then_some(t)
}

/// Optical depth to the top of the atmosphere over (radius, cosine of the zenith angle), for rays that
/// do not meet the ground, in Bruneton's parametrisation (uniform in the distance to the top).
struct DepthTable {
    ground: f64,
    top: f64,
    depth: Vec<DVec3>,
}

impl DepthTable {
    fn build(medium: &Medium) -> Self {
        use rayon::prelude::*;
        let mut table = DepthTable {
            ground: medium.ground,
            top: medium.top,
            depth: Vec::new(),
        };
        table.depth = (0..TABLE_R * TABLE_MU)
            .into_par_iter()
            .map(|k| {
                let x_r = (k / TABLE_MU) as f64 / (TABLE_R - 1) as f64;
                let x_mu = (k % TABLE_MU) as f64 / (TABLE_MU - 1) as f64;
                let (r, mu) = table.unmap(x_r, x_mu);
                let p = DVec3::new(0.0, r, 0.0);
                let d = DVec3::new((1.0 - mu * mu).max(0.0).sqrt(), mu, 0.0);
                optical_depth_to_top(medium, p, d, TABLE_STEPS)
            })
            .collect();
        table
    }

    fn horizon(&self) -> f64 {
        (self.top * self.top - self.ground * self.ground).sqrt()
    }

    fn unmap(&self, x_r: f64, x_mu: f64) -> (f64, f64) {
        let h = self.horizon();
        let rho = h * x_r;
        let r = (rho * rho + self.ground * self.ground).sqrt();
        let (d_min, d_max) = (self.top - r, rho + h);
        let d = d_min + x_mu * (d_max - d_min);
        let mu = if d == 0.0 {
            1.0
        } else {
            ((h * h - rho * rho - d * d) / (2.0 * r * d)).clamp(-1.0, 1.0)
        };
        (r, mu)
    }

    /// Optical depth from radius `r` along zenith cosine `mu` (a ray that misses the ground).
    fn lookup(&self, r: f64, mu: f64) -> DVec3 {
        let h = self.horizon();
        let r = r.clamp(self.ground, self.top);
        let rho = (r * r - self.ground * self.ground).max(0.0).sqrt();
        let disc = r * r * (mu * mu - 1.0) + self.top * self.top;
        let d = (-r * mu + disc.max(0.0).sqrt()).max(0.0);
        let (d_min, d_max) = (self.top - r, rho + h);
        let x_mu = if d_max > d_min {
            (d - d_min) / (d_max - d_min)
        } else {
            0.0
        };
        let fi = (rho / h).clamp(0.0, 1.0) * (TABLE_R - 1) as f64;
        let fj = x_mu.clamp(0.0, 1.0) * (TABLE_MU - 1) as f64;
        let (i, j) = (
            (fi as usize).min(TABLE_R - 2),
            (fj as usize).min(TABLE_MU - 2),
        );
        let (a, b) = (fi - i as f64, fj - j as f64);
        let at = |i: usize, j: usize| self.depth[i * TABLE_MU + j];
        let near = at(i, j) * (1.0 - b) + at(i, j + 1) * b;
        let far = at(i + 1, j) * (1.0 - b) + at(i + 1, j + 1) * b;
        near * (1.0 - a) + far * a
    }
}

/// Optical depth from `p` along `d` to the top of the atmosphere by Simpson's rule over `steps` (even)
/// intervals, ignoring the ground.
fn optical_depth_to_top(medium: &Medium, p: DVec3, d: DVec3, steps: usize) -> DVec3 {
    let Some((t0, t1)) = sphere_span(p, d, medium.top) else {
        return DVec3::ZERO;
    };
    let steps = steps.next_multiple_of(2);
    let dt = (t1 - t0) / steps as f64;
    let sum: DVec3 = (0..=steps)
        .map(|i| {
            let weight = match i {
                0 => 1.0,
                i if i == steps => 1.0,
                i if i % 2 == 1 => 4.0,
                _ => 2.0,
            };
            medium
                .at((p + d * (t0 + i as f64 * dt)).length())
                .extinction
                * weight
        })
        .sum();
    sum * dt / 3.0
}

/// A sky radiance with the multiple-scattering part's Monte Carlo standard error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    pub single: DVec3,
    pub multiple: DVec3,
    /// Standard error of `multiple`.
    pub multiple_error: DVec3,
}

impl Estimate {
    pub fn total(&self) -> DVec3 {
        self.single + self.multiple
    }
}

/// The reference sky of one atmosphere.
pub struct Sky {
    medium: Medium,
    table: DepthTable,
}

/// Where the walk is: a point, the direction it looks along, and whether the segment's ground end
/// counts (not for the view ray: the ground's own radiance is not sky).
struct Segment {
    start: DVec3,
    dir: DVec3,
    t_end: f64,
    hits_ground: bool,
}

impl Sky {
    pub fn new(atmosphere: &Atmosphere) -> Self {
        let medium = Medium::new(atmosphere);
        let table = DepthTable::build(&medium);
        Sky { medium, table }
    }

    /// The observer's position for an altitude in km (clamped to the ground).
    pub fn observer(&self, altitude_km: f64) -> DVec3 {
        DVec3::new(
            0.0,
            self.medium.ground + altitude_km.max(MIN_ALTITUDE_KM),
            0.0,
        )
    }

    /// Transmittance from `p` toward `toward` to space: 0 when the ground is in the way.
    pub fn transmittance_to_space(&self, p: DVec3, toward: DVec3) -> DVec3 {
        if ground_hit(p, toward, self.medium.ground).is_some() {
            return DVec3::ZERO;
        }
        let r = p.length();
        if r >= self.medium.top {
            return DVec3::ONE;
        }
        let mu = (p.dot(toward) / r).clamp(-1.0, 1.0);
        (-self.table.lookup(r, mu)).exp()
    }

    /// The same by direct quadrature (for checking the table).
    pub fn transmittance_to_space_marched(&self, p: DVec3, toward: DVec3, steps: usize) -> DVec3 {
        if ground_hit(p, toward, self.medium.ground).is_some() {
            return DVec3::ZERO;
        }
        (-optical_depth_to_top(&self.medium, p, toward, steps)).exp()
    }

    /// The part of the ray inside the atmosphere: (start point, end distance from it, hits ground).
    fn segment(&self, p: DVec3, dir: DVec3) -> Option<Segment> {
        let (t0, t1) = sphere_span(p, dir, self.medium.top)?;
        let start = p + dir * t0;
        let ground = ground_hit(start, dir, self.medium.ground);
        let t_end = ground.map_or(t1 - t0, |g| g.min(t1 - t0));
        (t_end > 0.0).then_some(Segment {
            start,
            dir,
            t_end,
            hits_ground: ground.is_some(),
        })
    }

    /// Single scattering along `view` from `p` toward the sun at `sun` (unit vectors).
    pub fn single_scattering(&self, p: DVec3, view: DVec3, sun: DVec3, steps: usize) -> DVec3 {
        let Some(seg) = self.segment(p, view) else {
            return DVec3::ZERO;
        };
        self.march(&seg, sun, steps, |_, _, _| {}).0
    }

    /// Marches `seg`: returns the sun's single scattering along it, and the transmittance to its end.
    /// `visit(point, rayleigh, mie)` sees each step with its weights: transmittance from the segment's
    /// start x scattering coefficient x the step's exact length factor.
    fn march(
        &self,
        seg: &Segment,
        sun: DVec3,
        steps: usize,
        mut visit: impl FnMut(DVec3, DVec3, DVec3),
    ) -> (DVec3, DVec3) {
        let mu = seg.dir.dot(sun);
        let (phase_r, phase_m) = (rayleigh_phase(mu), mie_phase(mu, self.medium.g));
        let dt = seg.t_end / steps as f64;
        let mut transmittance = DVec3::ONE;
        let mut radiance = DVec3::ZERO;
        for i in 0..steps {
            let q = seg.start + seg.dir * ((i as f64 + 0.5) * dt);
            let c = self.medium.at(q.length());
            let step = c.extinction * dt;
            // (1 - exp(-sigma_t dt)) / sigma_t, and dt where sigma_t vanishes.
            let length = DVec3::from_array(std::array::from_fn(|k| {
                if step[k] > 1e-9 {
                    -(-step[k]).exp_m1() / c.extinction[k]
                } else {
                    dt
                }
            }));
            let weight = transmittance * length;
            let to_sun = self.transmittance_to_space(q, sun);
            radiance += weight * to_sun * (c.rayleigh * phase_r + DVec3::splat(c.mie * phase_m));
            visit(q, weight * c.rayleigh, weight * c.mie);
            transmittance *= (-step).exp();
        }
        (radiance, transmittance)
    }

    /// Sky radiance seen from altitude `altitude_km` along `view`, the sun toward `sun` (unit vectors
    /// in the observer's frame, +Y up), with `paths` walks for the multiple scattering (0: none).
    pub fn radiance(
        &self,
        altitude_km: f64,
        view: DVec3,
        sun: DVec3,
        paths: usize,
        seed: u64,
    ) -> Estimate {
        self.radiance_to_order(altitude_km, view, sun, paths, seed, usize::MAX)
    }

    /// [`Sky::radiance`] with the walks cut after scattering order `max_order` (2: light scattered
    /// twice, by the air or the ground; for checking against [`Sky::second_order_quadrature`]).
    pub fn radiance_to_order(
        &self,
        altitude_km: f64,
        view: DVec3,
        sun: DVec3,
        paths: usize,
        seed: u64,
        max_order: usize,
    ) -> Estimate {
        let p = self.observer(altitude_km);
        let single = self.single_scattering(p, view, sun, SINGLE_STEPS);
        let mut rng = fastrand::Rng::with_seed(seed);
        let (mut sum, mut sum_sq) = (DVec3::ZERO, DVec3::ZERO);
        if let (Some(seg), true) = (self.segment(p, view), max_order >= 2) {
            // The view ray is the same for every walk: its candidate vertices are marched once. The
            // walks' first vertex and first direction are stratified (Latin hypercube over vertex,
            // phase cosine and turn), which takes out most of the variance of where along the view
            // ray the light is scattered last.
            let mut candidates = Vec::with_capacity(PATH_STEPS);
            self.march(&seg, sun, PATH_STEPS, |q, r, m| candidates.push((q, r, m)));
            let cumulative: Vec<f64> = candidates
                .iter()
                .scan(0.0, |acc, (_, r, m)| {
                    *acc += mean(*r + *m);
                    Some(*acc)
                })
                .collect();
            let total = cumulative.last().copied().unwrap_or(0.0);
            let strata = |rng: &mut fastrand::Rng| {
                let mut order: Vec<usize> = (0..paths).collect();
                rng.shuffle(&mut order);
                order
            };
            let (mu_strata, phi_strata) = (strata(&mut rng), strata(&mut rng));
            let n = paths as f64;
            for i in 0..paths {
                if total <= 0.0 || !total.is_finite() {
                    break;
                }
                let x = (i as f64 + rng.f64()) / n * total;
                let k = cumulative
                    .partition_point(|&c| c <= x)
                    .min(candidates.len() - 1);
                let (q, rayleigh, mie) = candidates[k];
                let probability = mean(rayleigh + mie) / total;
                let u_mu = (mu_strata[i] as f64 + rng.f64()) / n;
                let u_phi = (phi_strata[i] as f64 + rng.f64()) / n;
                let (dir, phase_ratio) =
                    self.phase_sample(seg.dir, sun, rayleigh, mie, u_mu, u_phi);
                let sample = match self.segment(q, dir) {
                    Some(next) => {
                        self.walk(next, phase_ratio / probability, sun, max_order, &mut rng)
                    }
                    None => DVec3::ZERO,
                };
                sum += sample;
                sum_sq += sample * sample;
            }
        }
        let n = paths.max(1) as f64;
        let average = sum / n;
        let variance = (sum_sq / n - average * average).max(DVec3::ZERO);
        let error = match paths > 1 {
            true => (variance / (n - 1.0)).powf(0.5),
            false => DVec3::ZERO,
        };
        Estimate {
            single,
            multiple: average,
            multiple_error: error,
        }
    }

    /// The rest of a walk that left its first (view-ray) vertex along `seg` with `throughput`: the
    /// light of order 2 and up it gathers, through order `max_order`.
    fn walk(
        &self,
        mut seg: Segment,
        mut throughput: DVec3,
        sun: DVec3,
        max_order: usize,
        rng: &mut fastrand::Rng,
    ) -> DVec3 {
        let mut total = DVec3::ZERO;
        // Russian roulette weighs the throughput against the walk's own start (a short view ray
        // starts it small; against 1, most walks would die early and the survivors turn into spikes).
        let start = mean(throughput).max(1e-300);
        let mut candidates: Vec<(DVec3, DVec3, DVec3)> = Vec::with_capacity(PATH_STEPS);
        for bounce in 1.. {
            // Next-event estimation along the segment, and the candidates for the next vertex.
            candidates.clear();
            let (single, transmittance) =
                self.march(&seg, sun, PATH_STEPS, |q, r, m| candidates.push((q, r, m)));
            total += throughput * single;
            let ground_end = seg.start + seg.dir * seg.t_end;
            let ground_weight = match seg.hits_ground {
                true => transmittance * self.medium.albedo,
                false => DVec3::ZERO,
            };
            if seg.hits_ground {
                let n = ground_end.normalize();
                let lit = n.dot(sun).max(0.0) / PI;
                total +=
                    throughput * ground_weight * lit * self.transmittance_to_space(ground_end, sun);
            }
            // Segment `bounce` carries light of order bounce + 1.
            if bounce + 2 > max_order {
                break;
            }
            // Pick the next vertex in proportion to the mean of the channels' weights.
            let weights: Vec<f64> = candidates.iter().map(|(_, r, m)| mean(*r + *m)).collect();
            let ground_pick = mean(ground_weight);
            let sum: f64 = weights.iter().sum::<f64>() + ground_pick;
            if sum <= 0.0 || !sum.is_finite() {
                break;
            }
            let mut x = rng.f64() * sum;
            let pick = weights.iter().position(|&w| {
                x -= w;
                x < 0.0
            });
            let (origin, dir, factor) = match pick {
                Some(i) => {
                    let (q, rayleigh, mie) = candidates[i];
                    let probability = weights[i] / sum;
                    let (dir, phase_ratio) =
                        self.phase_sample(seg.dir, sun, rayleigh, mie, rng.f64(), rng.f64());
                    (q, dir, phase_ratio / probability)
                }
                None => {
                    let probability = ground_pick / sum;
                    let n = ground_end.normalize();
                    let dir = cosine_hemisphere(n, rng);
                    (ground_end + n * 1e-7, dir, ground_weight / probability)
                }
            };
            throughput *= factor;
            if bounce >= 3 {
                let survive = (mean(throughput) / start).clamp(0.05, 1.0);
                if rng.f64() >= survive {
                    break;
                }
                throughput /= survive;
            }
            match self.segment(origin, dir) {
                Some(next) => seg = next,
                None => break,
            }
        }
        total
    }

    /// Light scattered exactly twice toward the observer (air-air and ground-air), by deterministic
    /// quadrature: `view_steps` points on the view ray, at each a grid of `theta_steps` x `phi_steps`
    /// directions around the view direction (the Mie peak is narrow there), the sun's single scattering
    /// along each by [`PATH_STEPS`] steps, plus the sunlit ground where the direction meets it.
    pub fn second_order_quadrature(
        &self,
        altitude_km: f64,
        view: DVec3,
        sun: DVec3,
        view_steps: usize,
        theta_steps: usize,
        phi_steps: usize,
    ) -> DVec3 {
        let p = self.observer(altitude_km);
        let Some(seg) = self.segment(p, view) else {
            return DVec3::ZERO;
        };
        let mut points = Vec::new();
        self.march(&seg, sun, view_steps, |q, r, m| points.push((q, r, m)));
        let (t, b) = view.any_orthonormal_pair();
        let mut total = DVec3::ZERO;
        for j in 0..theta_steps {
            let theta = (j as f64 + 0.5) / theta_steps as f64 * PI;
            let solid = theta.sin() * (PI / theta_steps as f64) * (2.0 * PI / phi_steps as f64);
            let mu = theta.cos();
            let phase_r = rayleigh_phase(mu);
            let phase_m = mie_phase(mu, self.medium.g);
            for k in 0..phi_steps {
                let phi = (k as f64 + 0.5) / phi_steps as f64 * 2.0 * PI;
                let dir = view * mu + (t * phi.cos() + b * phi.sin()) * theta.sin();
                for &(q, rayleigh, mie) in &points {
                    let Some(next) = self.segment(q, dir) else {
                        continue;
                    };
                    let (single, transmittance) = self.march(&next, sun, PATH_STEPS, |_, _, _| {});
                    let mut incoming = single;
                    if next.hits_ground {
                        let g = next.start + next.dir * next.t_end;
                        let n = g.normalize();
                        incoming += transmittance * self.medium.albedo * n.dot(sun).max(0.0) / PI
                            * self.transmittance_to_space(g, sun);
                    }
                    total += (rayleigh * phase_r + mie * phase_m) * incoming * solid;
                }
            }
        }
        total
    }

    /// The next direction to look along from a scattering point reached looking along `dir`: drawn from
    /// a mixture of a uniform lobe (for Rayleigh), a Henyey-Greenstein one about `dir` (for
    /// Cornette-Shanks) and a Henyey-Greenstein one about the sun (the next segment's own Mie peak in
    /// its single scattering, which the first two find only by chance: rare, bright walks), from two
    /// uniforms (`u_mu` picks the lobe and then its cosine, `u_phi` the turn about its axis); with the
    /// per-channel `(rayleigh P_R + mie P_M) / pdf`. The mixture's pdf bounds the ratio (Cornette-Shanks
    /// is at most 1.5 times Henyey-Greenstein of the same g).
    fn phase_sample(
        &self,
        dir: DVec3,
        sun: DVec3,
        rayleigh: DVec3,
        mie: DVec3,
        u_mu: f64,
        u_phi: f64,
    ) -> (DVec3, DVec3) {
        let g = self.medium.g;
        let air = mean(rayleigh) / (mean(rayleigh) + mean(mie));
        let shares = [
            air * (1.0 - SUN_LOBE),
            (1.0 - air) * (1.0 - SUN_LOBE),
            SUN_LOBE,
        ];
        let uniform = |u: f64| 2.0 * u - 1.0;
        let new_dir = if u_mu < shares[0] {
            around(dir, uniform(u_mu / shares[0]), 2.0 * PI * u_phi)
        } else if u_mu < shares[0] + shares[1] {
            let u = ((u_mu - shares[0]) / shares[1]).min(1.0);
            around(dir, sample_henyey_greenstein(g, u), 2.0 * PI * u_phi)
        } else {
            let u = ((u_mu - shares[0] - shares[1]) / shares[2]).min(1.0);
            around(sun, sample_henyey_greenstein(g, u), 2.0 * PI * u_phi)
        };
        let mu = new_dir.dot(dir).clamp(-1.0, 1.0);
        let pdf = shares[0] / (4.0 * PI)
            + shares[1] * henyey_greenstein(mu, g)
            + shares[2] * henyey_greenstein(new_dir.dot(sun).clamp(-1.0, 1.0), g);
        let f = rayleigh * rayleigh_phase(mu) + mie * mie_phase(mu, g);
        (new_dir, f / pdf)
    }
}

/// The share of the phase samples drawn about the sun (see [`Sky::phase_sample`]).
const SUN_LOBE: f64 = 0.25;

/// The mean of the three channels.
fn mean(v: DVec3) -> f64 {
    (v.x + v.y + v.z) / 3.0
}

/// `cos theta` of a Henyey-Greenstein lobe from a uniform `u`.
fn sample_henyey_greenstein(g: f64, u: f64) -> f64 {
    if g.abs() < 1e-4 {
        return 2.0 * u - 1.0;
    }
    let s = (1.0 - g * g) / (1.0 - g + 2.0 * g * u);
    ((1.0 + g * g - s * s) / (2.0 * g)).clamp(-1.0, 1.0)
}

/// The unit vector at angle `acos(mu)` from `axis`, turned by `phi` about it.
fn around(axis: DVec3, mu: f64, phi: f64) -> DVec3 {
    let (t, b) = axis.any_orthonormal_pair();
    let sin = (1.0 - mu * mu).max(0.0).sqrt();
    (axis * mu + (t * phi.cos() + b * phi.sin()) * sin).normalize()
}

fn cosine_hemisphere(n: DVec3, rng: &mut fastrand::Rng) -> DVec3 {
    let mu = rng.f64().sqrt();
    around(n, mu, 2.0 * PI * rng.f64())
}

#[cfg(test)]
mod tests;
