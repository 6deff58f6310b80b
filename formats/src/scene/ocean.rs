//! The ocean file.

use super::read::*;
use super::*;

/// Reads an ocean file (see the module docs): missing keys take [`Ocean::default`]'s values, and the
/// result has no [`Ocean::problems`].
pub fn parse_ocean(bytes: &[u8], file: &Path) -> Result<(Ocean, Vec<Warning>)> {
    read(bytes, file, |cx, top| {
        let d = Ocean::default();
        let name = top.or(cx, "name", string, d.name)?;
        let spectrum = top.opt(cx, "spectrum", spectrum_kind)?;
        let fetch = top.opt(cx, "fetch", number_f64)?;
        let gamma = top.opt(cx, "gamma", number_f64)?;
        let amplitude = top.opt(cx, "amplitude", number_f64)?;
        let Spectrum::Jonswap {
            fetch_m: default_fetch,
            gamma: default_gamma,
        } = d.spectrum
        else {
            unreachable!("the default ocean is JONSWAP")
        };
        let spectrum = match spectrum.unwrap_or(SpectrumKind::Jonswap) {
            SpectrumKind::Jonswap => Spectrum::Jonswap {
                fetch_m: fetch.unwrap_or(default_fetch),
                gamma: gamma.unwrap_or(default_gamma),
            },
            SpectrumKind::Phillips => Spectrum::Phillips {
                amplitude: amplitude.unwrap_or(DEFAULT_PHILLIPS_AMPLITUDE),
            },
            SpectrumKind::PiersonMoskowitz => Spectrum::PiersonMoskowitz,
        };
        let jonswap = matches!(spectrum, Spectrum::Jonswap { .. });
        let phillips = matches!(spectrum, Spectrum::Phillips { .. });
        for (key, given, used) in [
            ("fetch", fetch.is_some(), jonswap),
            ("gamma", gamma.is_some(), jonswap),
            ("amplitude", amplitude.is_some(), phillips),
        ] {
            if given && !used {
                cx.warn(format!(
                    "`{key}` is ignored: the spectrum is {}",
                    spectrum_name(&spectrum)
                ));
            }
        }
        let ocean = Ocean {
            name,
            spectrum,
            wind_speed_ms: top.or(cx, "windSpeed", number_f64, d.wind_speed_ms)?,
            wind_direction_deg: top.or(cx, "windDirection", number_f64, d.wind_direction_deg)?,
            depth_m: top.or(cx, "depth", number_f64, d.depth_m)?,
            choppiness: top.or(cx, "choppiness", number_f64, d.choppiness)?,
            sea_level_m: top.or(cx, "seaLevel", number_f64, d.sea_level_m)?,
            patch_sizes_m: top.or(cx, "patchSizes", numbers_f64, d.patch_sizes_m)?,
            seed: top.or(cx, "seed", seed, d.seed)?,
            absorption_per_m: top.or(cx, "absorption", rgb_f64, d.absorption_per_m)?,
            scattering_per_m: top.or(cx, "scattering", rgb_f64, d.scattering_per_m)?,
        };
        let problems = ocean.problems();
        match problems.is_empty() {
            true => Ok(ocean),
            false => Err(SceneError::Settings {
                file: cx.file.clone(),
                problems,
            }),
        }
    })
}

/// Tessendorf's Phillips amplitude `A` when the file gives none: the fully developed sea's height
/// (see `formats::ocean`'s tests).
pub const DEFAULT_PHILLIPS_AMPLITUDE: f64 = 1.75e-3;

/// The spectrum an ocean file names, before its parameters are read.
#[derive(Clone, Copy)]
pub(super) enum SpectrumKind {
    Jonswap,
    Phillips,
    PiersonMoskowitz,
}

pub(super) fn spectrum_kind(cx: &mut Ctx, key: &str, v: &Json) -> Result<SpectrumKind> {
    let name = string(cx, key, v)?;
    match name.to_ascii_lowercase().as_str() {
        "jonswap" => Ok(SpectrumKind::Jonswap),
        "phillips" => Ok(SpectrumKind::Phillips),
        "pierson-moskowitz" => Ok(SpectrumKind::PiersonMoskowitz),
        _ => Err(cx.invalid(
            key,
            format!(
                "names an unknown spectrum {name:?} (expected jonswap, phillips or pierson-moskowitz)"
            ),
        )),
    }
}

/// The word an ocean file uses for `spectrum`.
pub fn spectrum_name(spectrum: &Spectrum) -> &'static str {
    match spectrum {
        Spectrum::Jonswap { .. } => "jonswap",
        Spectrum::Phillips { .. } => "phillips",
        Spectrum::PiersonMoskowitz => "pierson-moskowitz",
    }
}
