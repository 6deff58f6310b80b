//! The ambient's specular reflection in f64: Monte Carlo integration of an environment's radiance
//! against the full single-scattering GGX BRDF (the GGX distribution, the height-correlated Smith
//! term, Schlick's Fresnel, as `shaders/common/brdf.wgsl` defines them for the sun), with the
//! multiple-scattering compensation `1 + F0 (1 / E - 1)` where E is the same BRDF's directional
//! albedo, integrated alongside. No split sum, no prefiltered cube: the radiance is read along every
//! sampled direction. The caller reads the radiance (two steps: [`directions`], then [`combine`]).

use glam::DVec3;

/// Perceptual roughness below this is clamped, as the lighting does (`MIN_ROUGHNESS`).
pub const MIN_ROUGHNESS: f64 = 0.045;

/// A metal of grey reflectance `f0` with unit `normal` and perceptual `roughness`, seen from unit
/// `view` (toward the viewer, above the surface).
#[derive(Clone, Copy, Debug)]
pub struct Case {
    pub normal: DVec3,
    pub view: DVec3,
    pub roughness: f64,
    pub f0: f64,
}

/// One sampled light direction and the estimator's weights: the BRDF's (times cosine over the
/// sample's density) with Fresnel, and with F = 1 (for the albedo E).
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    pub direction: DVec3,
    pub weight: f64,
    pub albedo_weight: f64,
}

fn radical_inverse(mut bits: u32) -> f64 {
    bits = bits.reverse_bits();
    f64::from(bits) / 4_294_967_296.0
}

fn smith_g2(n_dot_v: f64, n_dot_l: f64, a: f64) -> f64 {
    let a2 = a * a;
    let gv = n_dot_l * (n_dot_v * n_dot_v * (1.0 - a2) + a2).sqrt();
    let gl = n_dot_v * (n_dot_l * n_dot_l * (1.0 - a2) + a2).sqrt();
    2.0 * n_dot_l * n_dot_v / (gv + gl)
}

/// `count` directions sampled from GGX's half-vector distribution (a Hammersley set), with their
/// weights; directions below the surface weigh 0.
pub fn directions(case: &Case, count: usize) -> Vec<Sample> {
    let n = case.normal.normalize();
    let v = case.view.normalize();
    let a = case.roughness.max(MIN_ROUGHNESS).powi(2);
    let up = if n.z.abs() < 0.999 {
        DVec3::Z
    } else {
        DVec3::X
    };
    let tx = up.cross(n).normalize();
    let ty = n.cross(tx);
    let n_dot_v = n.dot(v).max(1e-4);
    (0..count)
        .map(|i| {
            let u = (i as f64 + 0.5) / count as f64;
            let w = radical_inverse(i as u32);
            let cos_theta = ((1.0 - u) / (1.0 + (a * a - 1.0) * u)).sqrt();
            let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
            let phi = 2.0 * std::f64::consts::PI * w;
            let h = tx * (phi.cos() * sin_theta) + ty * (phi.sin() * sin_theta) + n * cos_theta;
            let v_dot_h = v.dot(h);
            let l = 2.0 * v_dot_h * h - v;
            let n_dot_l = n.dot(l);
            if n_dot_l <= 0.0 || v_dot_h <= 0.0 {
                return Sample {
                    direction: l,
                    weight: 0.0,
                    albedo_weight: 0.0,
                };
            }
            // f cos / pdf with pdf = D (n.h) / (4 v.h): G2 v.h / (n.v n.h), times Fresnel.
            let base = smith_g2(n_dot_v, n_dot_l, a) * v_dot_h / (n_dot_v * cos_theta);
            let fresnel = case.f0 + (1.0 - case.f0) * (1.0 - v_dot_h).powi(5);
            Sample {
                direction: l,
                weight: base * fresnel,
                albedo_weight: base,
            }
        })
        .collect()
}

/// The reflected radiance from the radiance along each sample's direction.
pub fn combine(case: &Case, samples: &[Sample], radiance: &[DVec3]) -> DVec3 {
    let count = samples.len().max(1) as f64;
    let single: DVec3 = samples
        .iter()
        .zip(radiance)
        .map(|(s, l)| *l * s.weight)
        .sum::<DVec3>()
        / count;
    let albedo = samples.iter().map(|s| s.albedo_weight).sum::<f64>() / count;
    single * (1.0 + case.f0 * (1.0 / albedo.max(1e-3) - 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_white_furnace_reflects_all_it_receives_with_the_compensation() {
        for roughness in [0.1, 0.5, 1.0] {
            for n_dot_v in [1.0f64, 0.5, 0.1] {
                let case = Case {
                    normal: DVec3::Y,
                    view: DVec3::new((1.0 - n_dot_v * n_dot_v).sqrt(), n_dot_v, 0.0),
                    roughness,
                    f0: 1.0,
                };
                let samples = directions(&case, 4096);
                let out = combine(&case, &samples, &vec![DVec3::ONE; samples.len()]);
                assert!((out.x - 1.0).abs() < 1e-9, "{roughness} {n_dot_v}: {out}");
            }
        }
    }
}
