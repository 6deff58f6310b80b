//! The cloud layer: its settings (the scene's optional `clouds` file, carried in the pack's manifest with
//! the noise bake made for it).
//!
//! The density field (shared by `shaders/clouds/` and the f64 reference in `reference::clouds`):
//! - The layer lies between `bottom_m` and `top_m` above the planet's ground (world `y = 0` under the
//!   camera), on spheres around the planet's centre, so it curves away toward the horizon. `hf` is the
//!   height fraction, 0 at the bottom and 1 at the top.
//! - Noise coordinates are planar: a world point `p` (metres, plus the wind's offset) samples the shape
//!   volume at `p / shape_scale_m`, the detail volume at `p / detail_scale_m` and the weather map at
//!   `p.xz / weather_scale_m` (all tile, trilinear / bilinear, texel centres at `(i + 0.5) / n`).
//! - From the weather map's coverage `w_c` and type `w_t`: the local coverage `c = sat(w_c + 2 coverage -
//!   1)` and type `t = sat(w_t + 2 cloud_type - 1)`, so `coverage` 0 clears the sky, 1 covers it, and 0.5
//!   takes the map as baked (the same for the type).
//! - The height profile `g(hf, t) = smoothstep(0, 0.08, hf) (1 - smoothstep(0.6 top, top, hf))` with
//!   `top = mix(0.3, 1, t)`: stratus fills the layer's lower 30%, cumulus all of it.
//! - The base density `b = sat((s g - (1 - c)) / c) c` with `s` the shape volume's value, and the final
//!   density `d = sat((b - e) / (1 - e))`, `e = detail_strength x` the detail volume's value: the detail
//!   erodes the edges. The extinction is `extinction_per_m d` (1/m), the scattering `albedo` times it.

use serde::{Deserialize, Serialize};

/// Largest side of a noise volume or the weather map bake makes.
pub const MAX_NOISE_SIZE: u32 = 512;

/// The scene's cloud layer (its `clouds` file).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Clouds {
    pub name: String,
    /// Altitude of the layer's bottom above the ground (m), >= 0.
    pub bottom_m: f64,
    /// Altitude of its top (m), above the bottom.
    pub top_m: f64,
    /// 0 (clear) to 1 (overcast); 0.5 takes the weather map's coverage as baked.
    pub coverage: f64,
    /// 0 (stratus) to 1 (cumulus); 0.5 takes the weather map's type as baked.
    pub cloud_type: f64,
    /// Extinction of density 1 (1/m), > 0.
    pub extinction_per_m: f64,
    /// Single-scattering albedo, 0 to 1.
    pub albedo: f64,
    /// Henyey-Greenstein asymmetry of the forward lobe (0 to 0.99) and of the backward lobe (-0.99 to 0).
    pub phase_forward: f64,
    pub phase_backward: f64,
    /// Weight of the forward lobe, 0 to 1 (the backward one takes the rest).
    pub phase_blend: f64,
    /// Wind speed at the layer (m/s), 0 to 100, and where it blows toward as a yaw in degrees (0 toward
    /// -Z, 90 toward -X, as the camera's).
    pub wind_speed_ms: f64,
    pub wind_direction_deg: f64,
    /// Metres covered by one tile of the shape volume, the detail volume and the weather map, > 0.
    pub shape_scale_m: f64,
    pub detail_scale_m: f64,
    pub weather_scale_m: f64,
    /// How much the detail volume erodes the shape, 0 to 0.9.
    pub detail_strength: f64,
    /// Texels along each side of the shape volume, the detail volume and the weather map (powers of two,
    /// 4 to `MAX_NOISE_SIZE`).
    pub shape_size: u32,
    pub detail_size: u32,
    pub weather_size: u32,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for Clouds {
    /// Scattered cumulus between 1.5 and 4 km: a 128^3 shape volume over 6 km, a 32^3 detail volume over
    /// 600 m, a 256^2 weather map over 40 km; extinction 0.04 / m (a cumulus core's), albedo 0.99.
    fn default() -> Self {
        Clouds {
            name: "clouds".into(),
            bottom_m: 1500.0,
            top_m: 4000.0,
            coverage: 0.5,
            cloud_type: 0.6,
            extinction_per_m: 0.04,
            albedo: 0.99,
            phase_forward: 0.8,
            phase_backward: -0.3,
            phase_blend: 0.7,
            wind_speed_ms: 10.0,
            wind_direction_deg: 60.0,
            shape_scale_m: 6000.0,
            detail_scale_m: 600.0,
            weather_scale_m: 40_000.0,
            detail_strength: 0.35,
            shape_size: 128,
            detail_size: 32,
            weather_size: 256,
            seed: 1,
        }
    }
}

impl Clouds {
    /// What is wrong with these settings, if anything (each problem names the setting by its file key).
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let mut within = |key: &str, v: f64, lo: f64, hi: f64| {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                out.push(format!("{key} {v} is not within {lo} to {hi}"));
            }
        };
        within("bottom", self.bottom_m, 0.0, 50_000.0);
        within("top", self.top_m, 0.0, 60_000.0);
        within("coverage", self.coverage, 0.0, 1.0);
        within("cloudType", self.cloud_type, 0.0, 1.0);
        within("extinction", self.extinction_per_m, 1e-6, 10.0);
        within("albedo", self.albedo, 0.0, 1.0);
        within("phaseForward", self.phase_forward, 0.0, 0.99);
        within("phaseBackward", self.phase_backward, -0.99, 0.0);
        within("phaseBlend", self.phase_blend, 0.0, 1.0);
        within("windSpeed", self.wind_speed_ms, 0.0, 100.0);
        within("windDirection", self.wind_direction_deg, -1e6, 1e6);
        within("shapeScale", self.shape_scale_m, 1.0, 1e6);
        within("detailScale", self.detail_scale_m, 1.0, 1e6);
        within("weatherScale", self.weather_scale_m, 1.0, 1e7);
        within("detailStrength", self.detail_strength, 0.0, 0.9);
        if self.top_m.is_finite() && self.bottom_m.is_finite() && self.top_m <= self.bottom_m {
            out.push(format!(
                "top {} is not above bottom {}",
                self.top_m, self.bottom_m
            ));
        }
        for (key, n) in [
            ("shapeSize", self.shape_size),
            ("detailSize", self.detail_size),
            ("weatherSize", self.weather_size),
        ] {
            if !(n.is_power_of_two() && (4..=MAX_NOISE_SIZE).contains(&n)) {
                out.push(format!(
                    "{key} {n} is not a power of two from 4 to {MAX_NOISE_SIZE}"
                ));
            }
        }
        out
    }

    /// The wind's direction as a unit vector in (x, z).
    pub fn wind_direction(&self) -> [f64; 2] {
        let yaw = self.wind_direction_deg.to_radians();
        [-yaw.sin(), -yaw.cos()]
    }

    /// How far the wind has carried the clouds after `t` seconds (x, z metres).
    pub fn wind_offset(&self, t: f64) -> [f64; 2] {
        self.wind_direction().map(|w| w * self.wind_speed_ms * t)
    }

    /// Where a camera at world position `camera` (m) samples a noise tile of `scale_m` metres after
    /// `t` seconds of wind: `(camera - wind offset) / scale_m` wrapped into [0, 1) per axis (the
    /// clouds drift with the wind, so the field they carry is sampled upwind). The GPU adds
    /// `p / scale_m` for a camera-relative point `p`, in f32, to this f64 origin.
    pub fn noise_origin(&self, camera: [f64; 3], t: f64, scale_m: f64) -> [f64; 3] {
        let [wx, wz] = self.wind_offset(t);
        [camera[0] - wx, camera[1], camera[2] - wz].map(|v| (v / scale_m).rem_euclid(1.0))
    }

    /// Bytes of the shape volume, the detail volume and the weather map bake makes for these settings.
    pub fn noise_bytes(&self) -> [u64; 3] {
        [
            u64::from(self.shape_size).pow(3),
            u64::from(self.detail_size).pow(3),
            u64::from(self.weather_size).pow(2) * 2,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_have_no_problems_and_bad_values_are_named() {
        assert!(Clouds::default().problems().is_empty());
        let bad = Clouds {
            top_m: 1000.0,
            coverage: 1.5,
            extinction_per_m: f64::NAN,
            shape_size: 100,
            ..Clouds::default()
        };
        assert_eq!(
            bad.problems(),
            [
                "coverage 1.5 is not within 0 to 1",
                "extinction NaN is not within 0.000001 to 10",
                "top 1000 is not above bottom 1500",
                "shapeSize 100 is not a power of two from 4 to 512",
            ]
        );
    }

    #[test]
    fn wind_blows_along_its_yaw() {
        let c = Clouds {
            wind_direction_deg: 90.0,
            wind_speed_ms: 2.0,
            ..Clouds::default()
        };
        let [x, z] = c.wind_offset(10.0);
        assert!((x + 20.0).abs() < 1e-9 && z.abs() < 1e-9);
        // The field drifts downwind: after 10 s a camera 20 m downwind (at -x) samples where one at
        // the origin sampled at t = 0; the origin wraps into a tile.
        let start = c.noise_origin([0.0, 1.0, 0.0], 0.0, 600.0);
        let later = c.noise_origin([-20.0, 1.0, 0.0], 10.0, 600.0);
        assert!(start.iter().zip(later).all(|(a, b)| (a - b).abs() < 1e-12));
        let far = c.noise_origin([1e9 + 0.25, -7.0, -3e8], 1e6, 1.0);
        assert!(far.iter().all(|v| (0.0..1.0).contains(v)), "{far:?}");
    }
}
