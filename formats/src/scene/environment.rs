//! The terrain and sky files.

use super::objects::texture_map;
use super::read::*;
use super::*;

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
        let angles = top.section(cx, "sun", |cx, f| {
            Ok(crate::time_of_day::SunSetting::Angles {
                elevation_deg: f.req(cx, "elevation", number)?,
                azimuth_deg: f.req(cx, "azimuth", number)?,
            })
        })?;
        let time = top.section(cx, "time", |cx, f| {
            Ok(crate::time_of_day::SunSetting::Time(
                crate::time_of_day::SkyTime {
                    hour: f.req(cx, "hour", number)?,
                    day_of_year: f.req(cx, "dayOfYear", number)?,
                    latitude_deg: f.req(cx, "latitude", number)?,
                },
            ))
        })?;
        if angles.is_some() && time.is_some() {
            cx.warn("both `sun` and `time` are given; `time` is ignored".into());
        }
        let sun = angles.or(time);
        if let Some(problem) = sun
            .as_ref()
            .and_then(crate::time_of_day::SunSetting::problem)
        {
            return Err(cx.invalid("sun", problem));
        }
        Ok(SkyFile { name, skybox, sun })
    })
}
