//! The ocean: its settings (the scene's optional `ocean` file, carried in the pack's manifest) and the
//! physics of its waves, in f64: the dispersion relation, the wave spectra (Phillips, JONSWAP,
//! Pierson-Moskowitz), directional spreading, and the initial amplitudes `h0(k)` of a patch of the sea.
//!
//! Conventions (shared with `shaders/ocean/` and the f64 reference in `reference::ocean`):
//! - A patch of side `L` metres holds `N x N` samples at `x = i L / N`, `z = j L / N`; mode `(n, m)` has the
//!   wavevector `k = 2 pi (n, m) / L` with `n, m` in `[-N/2, N/2)`, stored at index `n mod N`, `m mod N`
//!   (the FFT's order), so a field is `f(x) = sum_k f^(k) exp(i k.x)` (an inverse DFT without `1/N`).
//! - Heights evolve as `h^(k, t) = h0(k) exp(-i w t) + conj(h0(-k)) exp(i w t)`: mode `k` carries a wave
//!   travelling along `+k`, and `h^(-k) = conj(h^(k))`, so the surface is real. The Nyquist row and
//!   column and `k = 0` are zero (they have no partner).
//! - `E|h0(k)|^2 = Psi(k) dk^2 / 2` with `Psi` the directional wavenumber spectrum (m^4) and
//!   `dk = 2 pi / L`, so the expected height variance is the integral of `Psi` over the simulated modes.
//! - Choppy displacement `D^(k) = i lambda (k / |k|) h^(k)` moves points toward the crests (Gerstner's
//!   sign), so the Jacobian of `x -> x + D` falls below 1 on crests and below 0 where the surface folds.

use serde::{Deserialize, Serialize};

/// Standard gravity (m/s^2).
pub const G: f64 = 9.81;
/// The period (s) the ocean repeats with: every angular frequency is rounded down to a multiple of
/// `2 pi / REPEAT_S`, so the phase `w t` can use `t mod REPEAT_S` and stays precise in f32 for ever.
pub const REPEAT_S: f64 = 3600.0;
/// The largest FFT size the runtime's shaders take (one row in a workgroup's memory).
pub const MAX_FFT_SIZE: u32 = 512;
/// A finer cascade represents its band from this many of its fundamental wavenumbers upward (when the
/// coarser cascade resolves that far).
pub const CASCADE_OVERLAP_HARMONICS: f64 = 6.0;

/// The spectrum of the sea's waves.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Spectrum {
    /// Tessendorf's Phillips spectrum `A exp(-1/(k Lw)^2) / k^4 |k^.w^|^2 exp(-(k l)^2)` with
    /// `Lw = U^2 / g` and the small-wave cut `l = Lw / 1000`; `amplitude` is the dimensionless `A`.
    Phillips { amplitude: f64 },
    /// The fetch-limited JONSWAP spectrum (Hasselmann et al. 1973) with peak enhancement `gamma`.
    Jonswap { fetch_m: f64, gamma: f64 },
    /// The fully developed Pierson-Moskowitz spectrum (1964), in its wind at 19.5 m.
    PiersonMoskowitz,
}

/// The scene's ocean (its `ocean` file).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ocean {
    pub name: String,
    pub spectrum: Spectrum,
    /// Wind speed 10 m above the sea (m/s), 0 to 60.
    pub wind_speed_ms: f64,
    /// Where the wind blows toward, as a yaw in degrees (0 toward -Z, 90 toward -X, as the camera's).
    pub wind_direction_deg: f64,
    /// Water depth for the dispersion relation (m), > 0; the sea floor drawn is the scene's own.
    pub depth_m: f64,
    /// Scale of the choppy horizontal displacement (0 = none, 1 = Tessendorf's lambda 1).
    pub choppiness: f64,
    /// Height of the mean sea surface (world y, metres).
    pub sea_level_m: f64,
    /// Side of each cascade's patch (m), largest first, each smaller than the last.
    pub patch_sizes_m: Vec<f64>,
    /// Seed of the random amplitudes.
    pub seed: u64,
    /// Absorption coefficient of the water per colour channel (1/m), for what is seen through it.
    pub absorption_per_m: [f64; 3],
    /// Scattering coefficient per channel (1/m): the water's own colour, lit by the sun and the sky.
    pub scattering_per_m: [f64; 3],
}

impl Default for Ocean {
    /// A 10 m/s sea over 200 m of water: JONSWAP at 100 km fetch, three cascades, clear coastal water
    /// (pure water's absorption with a little more in blue-green; scattering that makes it blue-green).
    fn default() -> Self {
        Ocean {
            name: "ocean".into(),
            spectrum: Spectrum::Jonswap {
                fetch_m: 100_000.0,
                gamma: 3.3,
            },
            wind_speed_ms: 10.0,
            wind_direction_deg: 30.0,
            depth_m: 200.0,
            choppiness: 1.0,
            sea_level_m: 0.0,
            patch_sizes_m: vec![256.0, 41.0, 7.3],
            seed: 1,
            absorption_per_m: [0.45, 0.065, 0.05],
            scattering_per_m: [0.0008, 0.0025, 0.0025],
        }
    }
}

impl Ocean {
    /// What is wrong with these settings, if anything (each problem names the setting).
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let finite = |v: f64| v.is_finite();
        if !(finite(self.wind_speed_ms) && (0.0..=60.0).contains(&self.wind_speed_ms)) {
            out.push(format!(
                "windSpeed {} is not within 0 to 60 m/s",
                self.wind_speed_ms
            ));
        }
        if !finite(self.wind_direction_deg) {
            out.push("windDirection is not a number".into());
        }
        if !(finite(self.depth_m) && self.depth_m > 0.0) {
            out.push(format!("depth {} is not a positive number", self.depth_m));
        }
        if !(finite(self.choppiness) && (0.0..=4.0).contains(&self.choppiness)) {
            out.push(format!(
                "choppiness {} is not within 0 to 4",
                self.choppiness
            ));
        }
        if !finite(self.sea_level_m) {
            out.push("seaLevel is not a number".into());
        }
        match self.spectrum {
            Spectrum::Phillips { amplitude } if !(finite(amplitude) && amplitude >= 0.0) => {
                out.push(format!("amplitude {amplitude} is not a number >= 0"))
            }
            Spectrum::Jonswap { fetch_m, gamma } => {
                if !(finite(fetch_m) && fetch_m > 0.0) {
                    out.push(format!("fetch {fetch_m} is not a positive number"));
                }
                if !(finite(gamma) && (1.0..=10.0).contains(&gamma)) {
                    out.push(format!("gamma {gamma} is not within 1 to 10"));
                }
            }
            _ => {}
        }
        if self.patch_sizes_m.is_empty() || self.patch_sizes_m.len() > 4 {
            out.push(format!(
                "patchSizes has {} entries, not 1 to 4",
                self.patch_sizes_m.len()
            ));
        }
        if self.patch_sizes_m.iter().any(|&l| !(finite(l) && l > 0.0))
            || self.patch_sizes_m.windows(2).any(|w| w[1] >= w[0])
        {
            out.push(format!(
                "patchSizes {:?} are not positive and decreasing",
                self.patch_sizes_m
            ));
        }
        for (key, v) in [
            ("absorption", self.absorption_per_m),
            ("scattering", self.scattering_per_m),
        ] {
            if v.iter().any(|&c| !(finite(c) && c >= 0.0)) {
                out.push(format!("{key} {v:?} is not three numbers >= 0"));
            }
        }
        out
    }

    /// The wind's direction as a unit vector in (x, z).
    pub fn wind_direction(&self) -> [f64; 2] {
        let yaw = self.wind_direction_deg.to_radians();
        [-yaw.sin(), -yaw.cos()]
    }

    /// The directional wavenumber spectrum `Psi(kx, kz)` (m^4) of these settings: integrated over the
    /// wavenumber plane it gives the height variance.
    pub fn psi(&self, k: [f64; 2]) -> f64 {
        let kl = (k[0] * k[0] + k[1] * k[1]).sqrt();
        if kl <= 0.0 || self.wind_speed_ms <= 0.0 {
            return 0.0;
        }
        let w = self.wind_direction();
        let cos_theta = (k[0] * w[0] + k[1] * w[1]) / kl;
        let u = self.wind_speed_ms;
        match self.spectrum {
            Spectrum::Phillips { amplitude } => phillips(amplitude, u, kl, cos_theta),
            Spectrum::Jonswap { fetch_m, gamma } => {
                let peak = jonswap_peak(u, fetch_m);
                let s = |omega| jonswap(u, fetch_m, gamma, omega);
                polar_spectrum(s, peak, kl, cos_theta.clamp(-1.0, 1.0).acos(), self.depth_m)
            }
            Spectrum::PiersonMoskowitz => {
                let u195 = wind_at_height(u, 19.5);
                let s = |omega| pierson_moskowitz(u195, omega);
                polar_spectrum(
                    s,
                    pierson_moskowitz_peak(u195),
                    kl,
                    cos_theta.clamp(-1.0, 1.0).acos(),
                    self.depth_m,
                )
            }
        }
    }
}

/// Angular frequency (rad/s) of a wave of wavenumber `k` (rad/m) over `depth` metres of water:
/// `w = sqrt(g k tanh(k h))`.
pub fn dispersion(k: f64, depth: f64) -> f64 {
    (G * k * (k * depth).tanh()).sqrt()
}

/// `dw/dk` of [`dispersion`] (the group velocity, m/s).
pub fn group_velocity(k: f64, depth: f64) -> f64 {
    let omega = dispersion(k, depth);
    if omega <= 0.0 {
        // The shallow-water limit as k -> 0: sqrt(g h).
        return (G * depth).sqrt();
    }
    let t = (k * depth).tanh();
    G * (t + k * depth * (1.0 - t * t)) / (2.0 * omega)
}

/// The wind speed at `height` metres from the one at 10 m, on the neutral logarithmic profile
/// `U(z) = U10 (1 + sqrt(C10) / kappa ln(z / 10))` with drag coefficient `C10 = 1.3e-3` and von
/// Karman's `kappa = 0.41` (about 1.06 U10 at 19.5 m).
pub fn wind_at_height(u10: f64, height: f64) -> f64 {
    u10 * (1.0 + 1.3e-3_f64.sqrt() / 0.41 * (height / 10.0).ln())
}

/// Tessendorf's Phillips spectrum at wavenumber `k` and angle cosine `cos_theta` to the wind.
pub fn phillips(amplitude: f64, wind: f64, k: f64, cos_theta: f64) -> f64 {
    let lw = wind * wind / G;
    let small = lw / 1000.0;
    amplitude * (-1.0 / (k * lw).powi(2)).exp() / k.powi(4)
        * cos_theta.powi(2)
        * (-(k * small).powi(2)).exp()
}

/// The Pierson-Moskowitz frequency spectrum `S(w)` (m^2 s) for the wind `u195` at 19.5 m:
/// `alpha g^2 w^-5 exp(-beta (w0 / w)^4)`, `alpha = 8.1e-3`, `beta = 0.74`, `w0 = g / U19.5`.
pub fn pierson_moskowitz(u195: f64, omega: f64) -> f64 {
    if omega <= 0.0 || u195 <= 0.0 {
        return 0.0;
    }
    let w0 = G / u195;
    8.1e-3 * G * G / omega.powi(5) * (-0.74 * (w0 / omega).powi(4)).exp()
}

/// The peak angular frequency of [`pierson_moskowitz`]: `w0 (4 beta / 5)^(1/4)`.
pub fn pierson_moskowitz_peak(u195: f64) -> f64 {
    G / u195 * (4.0 * 0.74 / 5.0_f64).powf(0.25)
}

/// The JONSWAP peak angular frequency `22 (g^2 / (U10 F))^(1/3)`.
pub fn jonswap_peak(u10: f64, fetch: f64) -> f64 {
    22.0 * (G * G / (u10 * fetch)).cbrt()
}

/// The JONSWAP frequency spectrum `S(w)` (m^2 s) for wind `u10` over `fetch` metres.
pub fn jonswap(u10: f64, fetch: f64, gamma: f64, omega: f64) -> f64 {
    if omega <= 0.0 || u10 <= 0.0 {
        return 0.0;
    }
    let alpha = 0.076 * (u10 * u10 / (fetch * G)).powf(0.22);
    let peak = jonswap_peak(u10, fetch);
    let sigma = if omega <= peak { 0.07 } else { 0.09 };
    let r = (-(omega - peak).powi(2) / (2.0 * sigma * sigma * peak * peak)).exp();
    alpha * G * G / omega.powi(5) * (-1.25 * (peak / omega).powi(4)).exp() * gamma.powf(r)
}

/// Donelan-Banner directional spreading `D(theta)` at `omega` for a spectrum peaking at `peak`:
/// `beta / (2 tanh(beta pi)) sech^2(beta theta)`, which integrates to 1 over `theta` in `[-pi, pi]`.
pub fn donelan_banner(omega: f64, peak: f64, theta: f64) -> f64 {
    let ratio = omega / peak;
    let beta = if ratio < 0.95 {
        2.61 * ratio.powf(1.3)
    } else if ratio < 1.6 {
        2.28 * ratio.powf(-0.65)
    } else {
        let epsilon = -0.4 + 0.8393 * (-0.567 * (ratio * ratio).ln()).exp();
        10f64.powf(epsilon)
    };
    let sech = 1.0 / (beta * theta).cosh();
    beta / (2.0 * (beta * std::f64::consts::PI).tanh()) * sech * sech
}

/// A frequency spectrum `s` spread by [`donelan_banner`] as a wavenumber spectrum:
/// `Psi(k, theta) = S(w) D(theta) (dw/dk) / k`.
fn polar_spectrum(s: impl Fn(f64) -> f64, peak: f64, k: f64, theta: f64, depth: f64) -> f64 {
    let omega = dispersion(k, depth);
    s(omega) * donelan_banner(omega, peak, theta) * group_velocity(k, depth) / k
}

/// One cascade: a patch of the sea and the band of wavenumbers it carries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cascade {
    pub patch_m: f64,
    /// Modes with `min_k <= |k| < max_k` (rad/m) are simulated here.
    pub min_k: f64,
    pub max_k: f64,
}

/// The cascades of `patch_sizes` (largest first) at FFT size `n`: disjoint bands, each finer cascade
/// starting where the coarser one stops, at [`CASCADE_OVERLAP_HARMONICS`] of its fundamental or the
/// coarser one's Nyquist wavenumber (whichever is smaller), never below its own fundamental.
pub fn cascades(patch_sizes: &[f64], n: u32) -> Vec<Cascade> {
    let tau = std::f64::consts::TAU;
    let mut out: Vec<Cascade> = Vec::new();
    for (i, &patch) in patch_sizes.iter().enumerate() {
        let min_k = out.last().map_or(0.0, |c| c.max_k);
        let max_k = match patch_sizes.get(i + 1) {
            Some(&next) => {
                let nyquist = std::f64::consts::PI * n as f64 / patch;
                nyquist.clamp(tau / next, CASCADE_OVERLAP_HARMONICS * tau / next)
            }
            None => f64::INFINITY,
        };
        out.push(Cascade {
            patch_m: patch,
            min_k,
            max_k,
        });
    }
    out
}

/// The initial state of one mode of a patch: `h0(k)`, `conj(h0(-k))` and `w` (rounded to a multiple
/// of `2 pi / REPEAT_S`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Mode {
    pub h0: [f64; 2],
    pub h0_minus_conj: [f64; 2],
    pub k: [f64; 2],
    pub omega: f64,
}

impl Mode {
    /// `w` in whole cycles per repeat period (`w = cycles 2 pi / REPEAT_S`).
    pub fn cycles_per_repeat(&self) -> u32 {
        (self.omega * REPEAT_S / std::f64::consts::TAU).round() as u32
    }

    /// `h^(k, t) = h0(k) exp(-i w t) + conj(h0(-k)) exp(i w t)` as (re, im).
    pub fn height_at(&self, t: f64) -> [f64; 2] {
        let (s, c) = (self.omega * t).sin_cos();
        let [a, b] = self.h0;
        let [p, q] = self.h0_minus_conj;
        // (a + ib)(c - is) + (p + iq)(c + is)
        [a * c + b * s + p * c - q * s, b * c - a * s + q * c + p * s]
    }
}

/// The modes of `cascade` at FFT size `n`, row-major (`index = m_index * n + n_index`, x along a row):
/// the initial amplitudes of `ocean`'s spectrum with independent Gaussian draws per mode (a hash of
/// the seed, the cascade and the signed mode indices, so a mode keeps its draw at any `n`).
pub fn modes(ocean: &Ocean, cascade_index: usize, cascade: &Cascade, n: u32) -> Vec<Mode> {
    let n_i = n as i64;
    let dk = std::f64::consts::TAU / cascade.patch_m;
    let repeat = std::f64::consts::TAU / REPEAT_S;
    let signed = |index: i64| if index < n_i / 2 { index } else { index - n_i };
    let amplitude = |nx: i64, nz: i64| -> [f64; 2] {
        let k = [nx as f64 * dk, nz as f64 * dk];
        let kl = (k[0] * k[0] + k[1] * k[1]).sqrt();
        let nyquist = nx == -n_i / 2 || nz == -n_i / 2 || nx == n_i / 2 || nz == n_i / 2;
        if nyquist || kl < cascade.min_k || kl >= cascade.max_k || kl == 0.0 {
            return [0.0; 2];
        }
        let scale = (ocean.psi(k) * dk * dk / 2.0).sqrt();
        let [g1, g2] = gaussian_pair(ocean.seed, cascade_index as u64, nx, nz);
        [
            scale * g1 * std::f64::consts::FRAC_1_SQRT_2,
            scale * g2 * std::f64::consts::FRAC_1_SQRT_2,
        ]
    };
    let mut out = Vec::with_capacity((n * n) as usize);
    for row in 0..n_i {
        for column in 0..n_i {
            let (nx, nz) = (signed(column), signed(row));
            let k = [nx as f64 * dk, nz as f64 * dk];
            let h0 = amplitude(nx, nz);
            let minus = amplitude(-nx, -nz);
            let omega = dispersion((k[0] * k[0] + k[1] * k[1]).sqrt(), ocean.depth_m);
            out.push(Mode {
                h0,
                h0_minus_conj: [minus[0], -minus[1]],
                k,
                omega: (omega / repeat).floor() * repeat,
            });
        }
    }
    out
}

/// Two independent standard normal numbers for one mode: Box-Muller over a SplitMix64 hash of
/// (seed, cascade, nx, nz). A counter-based hash rather than a sequential generator, so each mode's
/// draw depends on nothing but its own indices.
fn gaussian_pair(seed: u64, cascade: u64, nx: i64, nz: i64) -> [f64; 2] {
    let mix = |mut z: u64| {
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let key = mix(mix(mix(seed) ^ cascade) ^ nx as u64) ^ (nz as u64).rotate_left(32);
    let a = mix(key);
    let b = mix(a);
    // Uniform in (0, 1] and [0, 1) from the top 53 bits.
    let u1 = ((a >> 11) + 1) as f64 / (1u64 << 53) as f64;
    let u2 = (b >> 11) as f64 / (1u64 << 53) as f64;
    let r = (-2.0 * u1.ln()).sqrt();
    let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
    [r * c, r * s]
}

/// The integral of `psi` over the wavenumbers `cascade` simulates at size `n` (its square grid of
/// modes, less the zero and Nyquist rows, within its band), by `sub x sub` midpoint quadrature in each
/// mode's cell: the height variance the cascade should show.
pub fn band_variance(ocean: &Ocean, cascade: &Cascade, n: u32, sub: u32) -> f64 {
    let dk = std::f64::consts::TAU / cascade.patch_m;
    let half = n as i64 / 2;
    let mut sum = 0.0;
    for nz in (1 - half)..half {
        for nx in (1 - half)..half {
            if nx == 0 && nz == 0 {
                continue;
            }
            let centre = [nx as f64 * dk, nz as f64 * dk];
            let kl = (centre[0] * centre[0] + centre[1] * centre[1]).sqrt();
            if kl < cascade.min_k || kl >= cascade.max_k {
                continue;
            }
            let mut cell = 0.0;
            for sz in 0..sub {
                for sx in 0..sub {
                    let offset = |s: u32| ((s as f64 + 0.5) / sub as f64 - 0.5) * dk;
                    cell += ocean.psi([centre[0] + offset(sx), centre[1] + offset(sz)]);
                }
            }
            sum += cell / (sub * sub) as f64 * dk * dk;
        }
    }
    sum
}

/// The height variance of `ocean`'s whole spectrum (m^2): the integral of `psi` over the wavenumber
/// plane, in polar coordinates (k log-spaced from 1e-4 to 1e3 rad/m in 4000 steps, 360 directions).
pub fn full_band_variance(ocean: &Ocean) -> f64 {
    let (k_lo, k_hi, steps) = (1e-4_f64, 1e3_f64, 4_000);
    let ratio = (k_hi / k_lo).ln() / steps as f64;
    let thetas = 360;
    let mut sum = 0.0;
    for i in 0..steps {
        let k = k_lo * ((i as f64 + 0.5) * ratio).exp();
        let dk = k * ratio;
        let mut ring = 0.0;
        for j in 0..thetas {
            let theta = (j as f64 + 0.5) / thetas as f64 * std::f64::consts::TAU;
            ring += ocean.psi([k * theta.cos(), k * theta.sin()]);
        }
        sum += ring * (std::f64::consts::TAU / thetas as f64) * k * dk;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn pierson_moskowitz_gives_its_significant_wave_height() {
        // Hs = 0.21 U19.5^2 / g for a fully developed sea, at 10 and 20 m/s.
        for u195 in [10.0, 20.0] {
            let u10 = u195 / wind_at_height(1.0, 19.5);
            let ocean = Ocean {
                spectrum: Spectrum::PiersonMoskowitz,
                wind_speed_ms: u10,
                depth_m: 10_000.0,
                ..Ocean::default()
            };
            let hs = 4.0 * full_band_variance(&ocean).sqrt();
            let expected = 0.21 * u195 * u195 / G;
            let error = (hs / expected - 1.0).abs();
            assert!(
                error < 0.05,
                "U19.5 {u195}: Hs {hs} m, 0.21 U^2/g {expected} m"
            );
        }
    }

    #[test]
    fn spreading_integrates_to_one() {
        for ratio in [0.5, 0.97, 1.3, 2.0, 5.0] {
            let steps = 20_000;
            let sum: f64 = (0..steps)
                .map(|j| {
                    let theta = -PI + (j as f64 + 0.5) / steps as f64 * 2.0 * PI;
                    donelan_banner(ratio, 1.0, theta)
                })
                .sum::<f64>()
                * 2.0
                * PI
                / steps as f64;
            assert!((sum - 1.0).abs() < 1e-6, "omega/peak {ratio}: {sum}");
        }
    }

    #[test]
    fn dispersion_has_its_deep_and_shallow_limits() {
        let k = 0.1;
        assert!((dispersion(k, 1e4) - (G * k).sqrt()).abs() < 1e-12);
        let shallow = 0.01;
        let c = dispersion(k, shallow) / k;
        assert!((c / (G * shallow).sqrt() - 1.0).abs() < 1e-4);
        // The group velocity against a finite difference of the dispersion relation.
        for depth in [1.0, 20.0, 1e4] {
            let d = 1e-6;
            let numeric = (dispersion(k + d, depth) - dispersion(k - d, depth)) / (2.0 * d);
            assert!((group_velocity(k, depth) / numeric - 1.0).abs() < 1e-6);
        }
        assert!(dispersion(0.0, 100.0) == 0.0);
        assert!(group_velocity(0.0, 100.0).is_finite());
    }

    #[test]
    fn the_default_phillips_amplitude_matches_a_developed_sea() {
        // A = 1.75e-3 gives Hs = 4 sqrt(A pi / 2) U^2 / g, near the developed sea's 0.21 U^2 / g.
        let ocean = Ocean {
            spectrum: Spectrum::Phillips { amplitude: 1.75e-3 },
            depth_m: 1e4,
            ..Ocean::default()
        };
        let hs = 4.0 * full_band_variance(&ocean).sqrt();
        let expected = 0.21 * 100.0 / G;
        assert!((hs / expected - 1.0).abs() < 0.05, "{hs} vs {expected}");
    }

    #[test]
    fn modes_pair_into_a_real_surface() {
        let ocean = Ocean::default();
        let n = 16;
        let cascade = cascades(&ocean.patch_sizes_m, n)[0];
        let modes = modes(&ocean, 0, &cascade, n);
        let at = |nx: i64, nz: i64| {
            let wrap = |v: i64| v.rem_euclid(n as i64) as usize;
            modes[wrap(nz) * n as usize + wrap(nx)]
        };
        let mut nonzero = 0;
        for nz in -7..8 {
            for nx in -7..8 {
                let t = 12.5;
                let a = at(nx, nz).height_at(t);
                let b = at(-nx, -nz).height_at(t);
                assert!((a[0] - b[0]).abs() < 1e-15 && (a[1] + b[1]).abs() < 1e-15);
                if a != [0.0, 0.0] {
                    nonzero += 1;
                }
                // h0(k) and h0(-k) come from different draws.
                if (nx, nz) != (0, 0) && at(nx, nz).h0 != [0.0; 2] {
                    assert_ne!(at(nx, nz).h0, at(-nx, -nz).h0);
                }
            }
        }
        assert!(nonzero > 100);
        // The Nyquist row and column stay zero.
        for i in -8..8 {
            assert_eq!(at(-8, i).h0, [0.0; 2]);
            assert_eq!(at(i, -8).h0, [0.0; 2]);
        }
    }

    #[test]
    fn cascades_split_the_band_without_gaps() {
        for n in [16, 64, 256, 512] {
            let c = cascades(&[256.0, 41.0, 7.3], n);
            assert_eq!(c[0].min_k, 0.0);
            for pair in c.windows(2) {
                assert_eq!(pair[0].max_k, pair[1].min_k);
                assert!(pair[1].min_k >= std::f64::consts::TAU / pair[1].patch_m);
            }
            assert_eq!(c[2].max_k, f64::INFINITY);
        }
    }

    #[test]
    fn calm_and_storm_give_finite_spectra() {
        for spectrum in [
            Spectrum::Phillips { amplitude: 1.75e-3 },
            Spectrum::Jonswap {
                fetch_m: 1e5,
                gamma: 3.3,
            },
            Spectrum::PiersonMoskowitz,
        ] {
            for wind in [0.0, 0.01, 40.0, 60.0] {
                let ocean = Ocean {
                    spectrum,
                    wind_speed_ms: wind,
                    ..Ocean::default()
                };
                assert!(ocean.problems().is_empty());
                for &k in &[1e-6, 1e-3, 0.1, 10.0, 1e3] {
                    for theta in [0.0, 1.0, PI] {
                        let v = ocean.psi([k * f64::cos(theta), k * f64::sin(theta)]);
                        assert!(v.is_finite() && v >= 0.0, "{spectrum:?} {wind} {k}: {v}");
                    }
                }
                if wind == 0.0 {
                    assert_eq!(ocean.psi([0.1, 0.0]), 0.0);
                }
            }
        }
    }

    #[test]
    fn bad_settings_name_their_key() {
        let bad = Ocean {
            wind_speed_ms: -1.0,
            patch_sizes_m: vec![10.0, 20.0],
            absorption_per_m: [f64::NAN, 0.0, 0.0],
            ..Ocean::default()
        };
        let problems = bad.problems().join("; ");
        for key in ["windSpeed", "patchSizes", "absorption"] {
            assert!(problems.contains(key), "{problems}");
        }
    }
}
