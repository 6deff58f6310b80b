//! The ocean's fields by a direct discrete Fourier sum in f64: what the runtime's GPU FFT computes, from the
//! same modes (`formats::ocean::modes`), by the definition `f(x) = sum_k f^(k) exp(i k.x)` evaluated row by
//! row then column by column (a separable DFT, `O(N^3)`, no fast algorithm).

use formats::ocean::Mode;
use rayon::prelude::*;

/// The surface fields, in the order the runtime's FFT packs them (see `shaders/ocean/spectrum.wgsl`).
pub const FIELDS: [&str; 8] = [
    "displacement_x",
    "height",
    "displacement_z",
    "jacobian_xz",
    "slope_x",
    "slope_z",
    "jacobian_xx",
    "jacobian_zz",
];

/// The spectrum of each field of [`FIELDS`] at mode `mode` and time `t` (s), with choppy displacement
/// scaled by `choppiness`: `D^ = i lambda (k / |k|) h^`, its derivatives `dD_a / dx_b = -lambda k_a k_b /
/// |k| h^`, and the slopes `i k h^`.
pub fn field_spectra(mode: &Mode, t: f64, choppiness: f64) -> [[f64; 2]; 8] {
    let h = mode.height_at(t);
    let [kx, kz] = mode.k;
    let kl = (kx * kx + kz * kz).sqrt();
    let i_times = |s: f64| [-s * h[1], s * h[0]];
    let real = |s: f64| [s * h[0], s * h[1]];
    if kl == 0.0 {
        return [
            [0.0; 2], h, [0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2],
        ];
    }
    let l = choppiness;
    [
        i_times(l * kx / kl),
        h,
        i_times(l * kz / kl),
        real(-l * kx * kz / kl),
        i_times(kx),
        i_times(kz),
        real(-l * kx * kx / kl),
        real(-l * kz * kz / kl),
    ]
}

/// The eight fields of [`FIELDS`] over the `n x n` patch (row-major, x along a row) at time `t`, and the
/// largest imaginary part met (zero up to rounding when the modes pair into a real surface).
pub fn fields(modes: &[Mode], n: usize, t: f64, choppiness: f64) -> (Vec<[f64; 8]>, f64) {
    assert_eq!(
        modes.len(),
        n * n,
        "{} modes for a {n} x {n} patch",
        modes.len()
    );
    let spectra: Vec<[[f64; 2]; 8]> = modes
        .iter()
        .map(|m| field_spectra(m, t, choppiness))
        .collect();
    let twiddle: Vec<[f64; 2]> = (0..n)
        .map(|j| {
            let (s, c) = (std::f64::consts::TAU * j as f64 / n as f64).sin_cos();
            [c, s]
        })
        .collect();
    // Rows: along x for each row of modes.
    let rows: Vec<[[f64; 2]; 8]> = (0..n * n)
        .into_par_iter()
        .map(|index| {
            let (row, x) = (index / n, index % n);
            let mut out = [[0.0; 2]; 8];
            for column in 0..n {
                let w = twiddle[(column * x) % n];
                for (o, f) in out.iter_mut().zip(&spectra[row * n + column]) {
                    o[0] += f[0] * w[0] - f[1] * w[1];
                    o[1] += f[0] * w[1] + f[1] * w[0];
                }
            }
            out
        })
        .collect();
    // Columns: along z.
    let done: Vec<([f64; 8], f64)> = (0..n * n)
        .into_par_iter()
        .map(|index| {
            let (z, x) = (index / n, index % n);
            let mut out = [[0.0; 2]; 8];
            for row in 0..n {
                let w = twiddle[(row * z) % n];
                for (o, f) in out.iter_mut().zip(&rows[row * n + x]) {
                    o[0] += f[0] * w[0] - f[1] * w[1];
                    o[1] += f[0] * w[1] + f[1] * w[0];
                }
            }
            let imaginary = out.iter().fold(0.0_f64, |m, o| m.max(o[1].abs()));
            (out.map(|o| o[0]), imaginary)
        })
        .collect();
    let imaginary = done.iter().fold(0.0_f64, |m, d| m.max(d.1));
    (done.into_iter().map(|d| d.0).collect(), imaginary)
}

/// `||a - b|| / ||b||` over all samples of field `field` (the L2 norm; 0 when both are zero).
pub fn relative_l2(a: impl IntoIterator<Item = f64>, b: impl IntoIterator<Item = f64>) -> f64 {
    let (mut diff, mut norm) = (0.0, 0.0);
    for (x, y) in a.into_iter().zip(b) {
        diff += (x - y) * (x - y);
        norm += y * y;
    }
    if norm == 0.0 {
        return if diff == 0.0 { 0.0 } else { f64::INFINITY };
    }
    (diff / norm).sqrt()
}

/// A deep-water sea's significant wave height `Hm0` (m) and peak period `Tp` (s) after wind `u10`
/// (m/s, at 10 m) has blown over `fetch` metres, by the fetch-limited growth curves of the US Army
/// Corps of Engineers' Coastal Engineering Manual (EM 1110-2-1100, Part II, Chapter 2, Eqs. II-2-36 to
/// II-2-38): scaled by the friction velocity `u* = u10 sqrt(C_D)`, `C_D = 0.001 (1.1 + 0.035 u10)`,
/// `g Hm0 / u*^2 = 4.13e-2 (g X / u*^2)^(1/2)` and `g Tp / u* = 0.651 (g X / u*^2)^(1/3)`, each capped at
/// the fully developed sea (211.5 and 239.8). An empirical fit to measured growth, independent of the
/// JONSWAP spectrum's shape fits that `formats::ocean::jonswap` transcribes.
pub fn fetch_limited_cem(u10: f64, fetch: f64) -> (f64, f64) {
    let g = formats::ocean::G;
    let drag = 0.001 * (1.1 + 0.035 * u10);
    let u_star = u10 * drag.sqrt();
    let chi = g * fetch / (u_star * u_star);
    let height = (4.13e-2 * chi.sqrt()).min(211.5) * u_star * u_star / g;
    let period = (0.651 * chi.cbrt()).min(239.8) * u_star / g;
    (height, period)
}

#[cfg(test)]
mod tests {
    use super::*;
    use formats::ocean::{Ocean, cascades, modes};

    #[test]
    fn one_mode_is_a_travelling_cosine_with_gerstner_displacement() {
        // A single pair k = (2, 0) * 2 pi / L: h = 2 a cos(k x - w t), D_x = -2 a lambda sin(k x - w t).
        let n = 8;
        let patch = 10.0;
        let k = 2.0 * std::f64::consts::TAU / patch;
        let omega = 1.3;
        let a = 0.25;
        let mut grid = vec![Mode::default(); n * n];
        for (index, sign) in [(2usize, 1.0), (n - 2, -1.0)] {
            grid[index] = Mode {
                h0: if sign > 0.0 { [a, 0.0] } else { [0.0, 0.0] },
                h0_minus_conj: if sign > 0.0 { [0.0, 0.0] } else { [a, 0.0] },
                k: [sign * k, 0.0],
                omega,
            };
        }
        let t = 0.7;
        let (f, imaginary) = fields(&grid, n, t, 1.0);
        assert!(imaginary < 1e-12);
        for (x, sample) in f.iter().take(n).enumerate() {
            let phase = k * x as f64 * patch / n as f64 - omega * t;
            assert!((sample[1] - 2.0 * a * phase.cos()).abs() < 1e-12);
            assert!((sample[0] + 2.0 * a * phase.sin()).abs() < 1e-12);
            // The slope is the derivative of the height; the Jacobian's xx term that of D_x.
            assert!((sample[4] + 2.0 * a * k * phase.sin()).abs() < 1e-12);
            assert!((sample[6] + 2.0 * a * k * phase.cos()).abs() < 1e-12);
        }
    }

    #[test]
    fn a_spectrum_gives_a_real_surface() {
        let ocean = Ocean::default();
        let n = 32;
        let cascade = cascades(&ocean.patch_sizes_m, n as u32)[0];
        let grid = modes(&ocean, 0, &cascade, n as u32);
        let (f, imaginary) = fields(&grid, n, 3.0, 1.0);
        let peak = f.iter().fold(0.0_f64, |m, s| m.max(s[1].abs()));
        assert!(peak > 0.01, "the sea is flat: {peak}");
        assert!(
            imaginary < 1e-12 * peak.max(1.0),
            "imaginary part {imaginary}"
        );
    }
}

#[cfg(test)]
mod growth_tests {
    #[test]
    fn the_growth_curves_give_the_manuals_worked_values() {
        // Hand-worked from the equations: 10 m/s over 100 km, u* = 0.3808 m/s.
        let (h, t) = super::fetch_limited_cem(10.0, 100_000.0);
        assert!((h - 1.588).abs() < 0.005, "Hm0 {h}");
        assert!((t - 4.78).abs() < 0.02, "Tp {t}");
        // A long fetch reaches the fully developed cap.
        let (h_long, t_long) = super::fetch_limited_cem(10.0, 1e9);
        let u_star_sq = 100.0 * 0.001 * 1.45;
        assert!((h_long - 211.5 * u_star_sq / formats::ocean::G).abs() < 1e-9);
        assert!(t_long > t);
    }
}
