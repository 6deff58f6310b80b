//! One bounce of indirect light from a reflective shadow map (Dachsbacher and Stamminger 2005), in f64:
//! every texel a small Lambertian emitter of the flux it reflects, gathered either from every texel (the
//! brute force the GPU's gather is measured against) or from the paper's importance-sampled pattern.
//!
//! Energy: a texel that saw the light over `A` square metres of the light's view (its footprint
//! perpendicular to the light) receives `E A` of a directional light of illuminance `E`, whatever the
//! surface's tilt, and reflects `Phi = rho E A` (albedo `rho`). As a Lambertian emitter its intensity is
//! `Phi cos(theta_p) / pi`, so it gives a receiver at distance `d` the irradiance
//! `Phi cos(theta_p) cos(theta_x) / (pi d^2)`: integrated over any surface around it, exactly `Phi`
//! (tested). The original's RSM left out the area and the `1 / pi` and scaled the result by 0.4.

use glam::DVec3;

/// What one texel of the map saw: the surface's world position (m), unit normal, and the flux it
/// reflects (per colour channel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Texel {
    pub position: DVec3,
    pub normal: DVec3,
    pub flux: DVec3,
}

/// The flux a texel reflects: illuminance `illuminance` (lux, per channel) over `area_m2` of the
/// light's view, times the surface's albedo.
pub fn texel_flux(illuminance: DVec3, area_m2: f64, albedo: DVec3) -> DVec3 {
    illuminance * area_m2.max(0.0) * albedo
}

/// Irradiance at `x` (unit normal `n`) from one texel, its distance floored at `min_distance` (a
/// texel is not a point: nearer than about its size the point-emitter form diverges).
pub fn irradiance_from(texel: &Texel, x: DVec3, n: DVec3, min_distance: f64) -> DVec3 {
    let to_receiver = x - texel.position;
    let d2 = to_receiver
        .length_squared()
        .max(min_distance * min_distance);
    let d = to_receiver.length();
    if d <= 0.0 {
        return DVec3::ZERO;
    }
    let w = to_receiver / d;
    let cos_p = texel.normal.dot(w).max(0.0);
    let cos_x = n.dot(-w).max(0.0);
    texel.flux * (cos_p * cos_x / (std::f64::consts::PI * d2))
}

/// The brute force: irradiance at `x` (normal `n`) from every texel.
pub fn irradiance_brute(texels: &[Texel], x: DVec3, n: DVec3, min_distance: f64) -> DVec3 {
    texels
        .iter()
        .map(|t| irradiance_from(t, x, n, min_distance))
        .sum()
}

/// One sample of the gather pattern: an offset in the unit disc and its weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PatternSample {
    pub offset: [f64; 2],
    /// The disc area (in units of the radius squared) this sample stands for.
    pub weight: f64,
}

/// Van der Corput's radical inverse in base 2 of `i`.
fn radical_inverse(i: u32) -> f64 {
    f64::from(i.reverse_bits()) / 4_294_967_296.0
}

/// Dachsbacher and Stamminger's pattern of `count` samples: polar coordinates `(xi1, 2 pi xi2)` with
/// `xi1` stratified, so samples crowd the centre (density falling as `1 / r`) and each weighs what it
/// stands for, `2 pi xi1 / count` of the unit disc (the inverse of its density): the weights sum to
/// the disc's area, pi, and the estimate is unbiased for any count. Empty for `count` 0.
pub fn pattern(count: u32) -> Vec<PatternSample> {
    (0..count)
        .map(|i| {
            let xi1 = (f64::from(i) + 0.5) / f64::from(count);
            let angle = std::f64::consts::TAU * radical_inverse(i);
            PatternSample {
                offset: [xi1 * angle.cos(), xi1 * angle.sin()],
                weight: std::f64::consts::TAU * xi1 / f64::from(count),
            }
        })
        .collect()
}

/// A point receiving the bounce: its world position, unit normal, and where it projects into the map
/// (texel coordinates).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Receiver {
    pub position: DVec3,
    pub normal: DVec3,
    pub centre: [f64; 2],
}

/// A map of `width x height` texels, row-major.
#[derive(Clone, Debug)]
pub struct Map {
    pub width: usize,
    pub height: usize,
    pub texels: Vec<Texel>,
}

impl Map {
    /// The sampled gather at `receiver`: `pattern` scaled to `radius` texels around its projection and
    /// turned by `rotation` radians, each sample the nearest texel (outside the map: nothing), weighted
    /// by the area it stands for in texels.
    pub fn irradiance_sampled(
        &self,
        receiver: &Receiver,
        radius: f64,
        pattern: &[PatternSample],
        rotation: f64,
        min_distance: f64,
    ) -> DVec3 {
        let Receiver {
            position: x,
            normal: n,
            centre,
        } = *receiver;
        let (s, c) = rotation.sin_cos();
        let mut sum = DVec3::ZERO;
        for sample in pattern {
            let [ox, oy] = sample.offset;
            let u = centre[0] + radius * (c * ox - s * oy);
            let v = centre[1] + radius * (s * ox + c * oy);
            let (i, j) = (u.floor(), v.floor());
            if i < 0.0 || j < 0.0 || i >= self.width as f64 || j >= self.height as f64 {
                continue;
            }
            let texel = &self.texels[j as usize * self.width + i as usize];
            sum += irradiance_from(texel, x, n, min_distance) * (sample.weight * radius * radius);
        }
        sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pattern_weighs_the_whole_disc_and_crowds_its_centre() {
        for count in [1u32, 16, 64, 400] {
            let p = pattern(count);
            let total: f64 = p.iter().map(|s| s.weight).sum();
            assert!(
                (total - std::f64::consts::PI).abs() < 1e-12,
                "{count}: {total}"
            );
            assert!(p.iter().all(|s| s.offset[0].hypot(s.offset[1]) < 1.0));
        }
        let p = pattern(400);
        let inner = p
            .iter()
            .filter(|s| s.offset[0].hypot(s.offset[1]) < 0.5)
            .count();
        // Half the samples within half the radius (a quarter of the area): density falls outward.
        assert_eq!(inner, 200);
        assert!(pattern(0).is_empty());
    }

    #[test]
    fn a_texel_gives_away_exactly_its_flux() {
        // Receivers on a sphere around the texel, facing it: their irradiance integrated over the
        // sphere is the flux the texel reflects (Lambertian into its hemisphere, 1 / pi).
        let texel = Texel {
            position: DVec3::ZERO,
            normal: DVec3::new(0.3, 0.9, -0.2).normalize(),
            flux: DVec3::new(2.0, 1.0, 0.5),
        };
        let radius = 3.0;
        let (rings, sectors) = (400, 800);
        let mut total = DVec3::ZERO;
        for a in 0..rings {
            let theta = std::f64::consts::PI * (a as f64 + 0.5) / rings as f64;
            for b in 0..sectors {
                let phi = std::f64::consts::TAU * (b as f64 + 0.5) / sectors as f64;
                let w = DVec3::new(
                    theta.sin() * phi.cos(),
                    theta.cos(),
                    theta.sin() * phi.sin(),
                );
                let area = radius
                    * radius
                    * theta.sin()
                    * (std::f64::consts::PI / rings as f64)
                    * (std::f64::consts::TAU / sectors as f64);
                total += irradiance_from(&texel, w * radius, -w, 1e-6) * area;
            }
        }
        assert!(
            (total - texel.flux).abs().max_element() < 1e-4,
            "{total} of {}",
            texel.flux
        );
    }

    #[test]
    fn the_sampled_gather_converges_to_the_brute_force() {
        // A lit floor seen by the light from straight above (1 m texels), a receiver on a wall standing
        // on it, facing -x: every sample's cosines are positive.
        let size = 64;
        let mut texels = Vec::new();
        for j in 0..size {
            for i in 0..size {
                texels.push(Texel {
                    position: DVec3::new(i as f64 + 0.5 - 32.0, 0.0, j as f64 + 0.5 - 32.0),
                    normal: DVec3::Y,
                    flux: texel_flux(DVec3::splat(1000.0), 1.0, DVec3::new(0.8, 0.2, 0.2)),
                });
            }
        }
        let map = Map {
            width: size,
            height: size,
            texels,
        };
        let (x, n) = (DVec3::new(0.0, 1.0, 0.0), DVec3::new(-1.0, 0.0, 0.0));
        // Everything within 24 texels of the receiver's projection, by brute force.
        let within: Vec<Texel> = map
            .texels
            .iter()
            .filter(|t| (t.position.x - x.x).hypot(t.position.z - x.z) < 24.0)
            .copied()
            .collect();
        let brute = irradiance_brute(&within, x, n, 0.5);
        let receiver = Receiver {
            position: x,
            normal: n,
            centre: [32.0, 32.0],
        };
        let mut errors = Vec::new();
        for count in [16, 64, 256, 4096] {
            let sampled = map.irradiance_sampled(&receiver, 24.0, &pattern(count), 0.7, 0.5);
            errors.push(((sampled - brute).length() / brute.length(), count));
        }
        assert!(errors[3].0 < 0.03, "{errors:?}");
        assert!(errors[3].0 < errors[0].0, "{errors:?}");
        // Zero samples give nothing, not NaN.
        let none = map.irradiance_sampled(&receiver, 24.0, &[], 0.0, 0.5);
        assert_eq!(none, DVec3::ZERO);
        // A texel of no area reflects nothing; a grazing receiver gets nothing from behind it.
        assert_eq!(texel_flux(DVec3::ONE, 0.0, DVec3::ONE), DVec3::ZERO);
        let t = map.texels[0];
        assert_eq!(irradiance_from(&t, t.position, DVec3::Y, 0.0), DVec3::ZERO);
    }
}
