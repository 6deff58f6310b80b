//! The atmosphere the sky is rendered from, after Hillaire 2020 ("A Scalable and Production Ready Sky
//! and Atmosphere Rendering Technique") and Bruneton 2017, with their Earth values as defaults.
//!
//! **Units.** Lengths in kilometres, coefficients per kilometre, angles in degrees. The planet is a
//! sphere of `bottom_radius_km` centred below the observer; the atmosphere ends at `top_radius_km`.
//!
//! **Media.** At altitude `h` above the ground: Rayleigh density `exp(-h / rayleigh_scale_height_km)`,
//! Mie density `exp(-h / mie_scale_height_km)`, ozone density `max(0, 1 - |h - ozone_center_km| /
//! (ozone_width_km / 2))` (a tent). Scattering is Rayleigh + Mie; extinction adds Mie absorption and
//! ozone absorption. The Rayleigh phase function is `3 / (16 pi) (1 + mu^2)`; Mie's is Cornette-Shanks
//! with `mie_g` in (-1, 1) (kept to |g| <= 0.999, where it stays finite).
//!
//! The ground is Lambertian with `ground_albedo`. The sun is a disk of `sun_angular_radius_deg`; its
//! irradiance at the top of the atmosphere is the unit that sky radiance is expressed in.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Atmosphere {
    pub bottom_radius_km: f32,
    pub top_radius_km: f32,
    /// Per km, linear RGB, at the ground.
    pub rayleigh_scattering: [f32; 3],
    pub rayleigh_scale_height_km: f32,
    /// Per km, at the ground (grey).
    pub mie_scattering: f32,
    pub mie_absorption: f32,
    pub mie_scale_height_km: f32,
    /// Cornette-Shanks asymmetry.
    pub mie_g: f32,
    /// Per km, linear RGB, at the tent's peak.
    pub ozone_absorption: [f32; 3],
    pub ozone_center_km: f32,
    pub ozone_width_km: f32,
    /// Linear RGB in [0, 1].
    pub ground_albedo: [f32; 3],
    /// Half the sun's angular diameter.
    pub sun_angular_radius_deg: f32,
}

/// The largest |g| the Mie phase function takes.
pub const MAX_MIE_G: f32 = 0.999;

impl Default for Atmosphere {
    /// Earth: the original's (and Hillaire's) coefficients; Mie absorption 0.444e-3 / km (extinction
    /// 4.44e-3 / km), scale heights 8 and 1.2 km, ozone between 10 and 40 km, ground albedo 0.3, the
    /// sun 0.533 degrees across.
    fn default() -> Self {
        Atmosphere {
            bottom_radius_km: 6360.0,
            top_radius_km: 6460.0,
            rayleigh_scattering: [5.802e-3, 13.558e-3, 33.1e-3],
            rayleigh_scale_height_km: 8.0,
            mie_scattering: 3.996e-3,
            mie_absorption: 0.444e-3,
            mie_scale_height_km: 1.2,
            mie_g: 0.8,
            ozone_absorption: [0.650e-3, 1.881e-3, 0.085e-3],
            ozone_center_km: 25.0,
            ozone_width_km: 30.0,
            ground_albedo: [0.3; 3],
            sun_angular_radius_deg: 0.2666,
        }
    }
}

impl Atmosphere {
    /// What makes the atmosphere unusable, if anything.
    pub fn problem(&self) -> Option<String> {
        let finite = [
            self.bottom_radius_km,
            self.top_radius_km,
            self.rayleigh_scale_height_km,
            self.mie_scattering,
            self.mie_absorption,
            self.mie_scale_height_km,
            self.mie_g,
            self.ozone_center_km,
            self.ozone_width_km,
            self.sun_angular_radius_deg,
        ]
        .iter()
        .chain(&self.rayleigh_scattering)
        .chain(&self.ozone_absorption)
        .chain(&self.ground_albedo)
        .all(|v| v.is_finite());
        if !finite {
            return Some("a value is not finite".into());
        }
        let non_negative = [self.mie_scattering, self.mie_absorption]
            .iter()
            .chain(&self.rayleigh_scattering)
            .chain(&self.ozone_absorption)
            .all(|&v| v >= 0.0);
        if !(self.bottom_radius_km > 0.0 && self.top_radius_km > self.bottom_radius_km) {
            Some("the top radius must exceed the ground radius, and both be positive".into())
        } else if !non_negative {
            Some("scattering and absorption coefficients must not be negative".into())
        } else if !(self.rayleigh_scale_height_km > 0.0 && self.mie_scale_height_km > 0.0) {
            Some("scale heights must be positive".into())
        } else if self.mie_g.abs() > MAX_MIE_G {
            Some(format!(
                "Mie g {} is outside [-{MAX_MIE_G}, {MAX_MIE_G}]",
                self.mie_g
            ))
        } else if !self.ground_albedo.iter().all(|a| (0.0..=1.0).contains(a)) {
            Some("ground albedo must be in [0, 1]".into())
        } else if self.ozone_width_km <= 0.0 {
            Some("the ozone layer's width must be positive".into())
        } else if !(self.sun_angular_radius_deg > 0.0 && self.sun_angular_radius_deg < 10.0) {
            Some("the sun's angular radius must be in (0, 10) degrees".into())
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn earth_is_valid_and_extremes_are_caught() {
        assert_eq!(Atmosphere::default().problem(), None);
        let g = Atmosphere {
            mie_g: 1.0,
            ..Atmosphere::default()
        };
        assert!(g.problem().unwrap().contains("Mie g"));
        let thin = Atmosphere {
            top_radius_km: 6000.0,
            ..Atmosphere::default()
        };
        assert!(thin.problem().is_some());
        let nan = Atmosphere {
            ground_albedo: [f32::NAN, 0.0, 0.0],
            ..Atmosphere::default()
        };
        assert!(nan.problem().unwrap().contains("finite"));
    }
}
