//! The terrain and sky files, and the time of day the sky shares with cameras.

use super::objects::texture_map;
use super::read::*;
use super::*;
use crate::time_of_day::{SkyTime, SunSetting};

pub fn parse_terrain(bytes: &[u8], file: &Path) -> Result<(TerrainFile, Vec<Warning>)> {
    read(bytes, file, |cx, top| {
        let name = top.req(cx, "name", string)?;
        let height_map = top.opt(cx, "heightMap", string)?;
        let material = top
            .section(cx, "material", texture_map)?
            .unwrap_or_default();
        let shader = top.opt(cx, "shader", string)?;
        let grass = top.or(cx, "grass", boolean, false)?;
        let ocean = top.or(cx, "ocean", boolean, false)?;
        let positive = |cx: &mut Ctx, key: &str, value: Option<f32>| match value {
            Some(v) if v <= 0.0 => Err(cx.invalid(key, format!("is {v}; it must be > 0"))),
            _ => Ok(value),
        };
        let sample_spacing_m = top.opt(cx, "sampleSpacing", number)?;
        let sample_spacing_m = positive(cx, "sampleSpacing", sample_spacing_m)?;
        let height_scale_m = top.opt(cx, "heightScale", number)?;
        let height_scale_m = positive(cx, "heightScale", height_scale_m)?;
        let height_offset_m = top.opt(cx, "heightOffset", number)?;
        let center_m = top.or(cx, "center", vec2_f64, [0.0; 2])?;
        let procedural = top.section(cx, "procedural", procedural)?;
        let sand_top_m = top.opt(cx, "sandTop", number)?;
        let snow_line_m = top.opt(cx, "snowLine", number)?;
        if let (Some(sand), Some(snow)) = (sand_top_m, snow_line_m)
            && snow <= sand
        {
            return Err(cx.invalid(
                "snowLine",
                format!("is {snow}; it must lie above `sandTop` ({sand})"),
            ));
        }
        if procedural.is_some() {
            if height_map.is_some() {
                return Err(cx.invalid(
                    "procedural",
                    "and `heightMap` are both given; a terrain has one height map".into(),
                ));
            }
            for (key, given, recipe) in [
                ("heightScale", height_scale_m, PROCEDURAL_HEIGHT_SCALE_M),
                ("heightOffset", height_offset_m, PROCEDURAL_HEIGHT_OFFSET_M),
            ] {
                if let Some(value) = given.filter(|v| *v != recipe) {
                    return Err(cx.invalid(
                        key,
                        format!(
                            "is {value}, but a `procedural` height map is stored with {key} {recipe}; leave it out"
                        ),
                    ));
                }
            }
        }
        Ok(TerrainFile {
            name,
            height_map,
            material,
            shader,
            grass,
            ocean,
            sample_spacing_m,
            height_scale_m,
            height_offset_m,
            center_m,
            procedural,
            sand_top_m,
            snow_line_m,
        })
    })
}

pub(super) fn procedural(cx: &mut Ctx, f: &mut Fields) -> Result<ProceduralTerrain> {
    let defaults = ProceduralTerrain::default();
    let seed = f.or(cx, "seed", unsigned, defaults.seed)?;
    let samples = f.or(cx, "samples", unsigned, defaults.samples)?;
    let power_of_two_plus_one = samples >= 3 && (samples - 1).is_power_of_two();
    if !power_of_two_plus_one || samples > PROCEDURAL_MAX_SAMPLES {
        return Err(cx.invalid(
            &join(&f.path, "samples"),
            format!(
                "is {samples}; it must be a power of two plus one (e.g. 1025, 2049) in [3, {PROCEDURAL_MAX_SAMPLES}]"
            ),
        ));
    }
    Ok(ProceduralTerrain { seed, samples })
}

pub fn parse_sky(bytes: &[u8], file: &Path) -> Result<(SkyFile, Vec<Warning>)> {
    read(bytes, file, |cx, top| {
        let name = top.req(cx, "name", string)?;
        let skybox = top.opt(cx, "skybox", string)?;
        let sun = time_of_day(cx, top)?;
        Ok(SkyFile { name, skybox, sun })
    })
}

/// The time of day an object gives with `"sun"` (angles) or `"time"` (a moment and a place), as the
/// sky file and a Camera component do: `sun` wins when both are given (with a warning), and a value
/// out of range is an error naming the key it came from.
pub(super) fn time_of_day(cx: &mut Ctx, f: &mut Fields) -> Result<Option<SunSetting>> {
    let angles = f.section(cx, "sun", |cx, f| {
        Ok(SunSetting::Angles {
            elevation_deg: f.req(cx, "elevation", number)?,
            azimuth_deg: f.req(cx, "azimuth", number)?,
        })
    })?;
    let time = f.section(cx, "time", |cx, f| {
        Ok(SunSetting::Time(SkyTime {
            hour: f.req(cx, "hour", number)?,
            day_of_year: f.req(cx, "dayOfYear", number)?,
            latitude_deg: f.req(cx, "latitude", number)?,
        }))
    })?;
    let (sun_key, time_key) = (join(&f.path, "sun"), join(&f.path, "time"));
    if angles.is_some() && time.is_some() {
        cx.warn(format!(
            "both `{sun_key}` and `{time_key}` are given; `{time_key}` is ignored"
        ));
    }
    let (key, setting) = match (angles, time) {
        (Some(angles), _) => (sun_key, angles),
        (None, Some(time)) => (time_key, time),
        (None, None) => return Ok(None),
    };
    match setting.problem() {
        Some(problem) => Err(cx.invalid(&key, problem)),
        None => Ok(Some(setting)),
    }
}
