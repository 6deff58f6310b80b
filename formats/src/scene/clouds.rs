//! The cloud layer file.

use super::read::*;
use super::*;

/// Reads a clouds file (see the module docs): missing keys take [`Clouds::default`]'s values, and the
/// result has no [`Clouds::problems`].
pub fn parse_clouds(bytes: &[u8], file: &Path) -> Result<(Clouds, Vec<Warning>)> {
    read(bytes, file, |cx, top| {
        let d = Clouds::default();
        let clouds = Clouds {
            name: top.or(cx, "name", string, d.name)?,
            bottom_m: top.or(cx, "bottom", number_f64, d.bottom_m)?,
            top_m: top.or(cx, "top", number_f64, d.top_m)?,
            coverage: top.or(cx, "coverage", number_f64, d.coverage)?,
            cloud_type: top.or(cx, "cloudType", number_f64, d.cloud_type)?,
            extinction_per_m: top.or(cx, "extinction", number_f64, d.extinction_per_m)?,
            albedo: top.or(cx, "albedo", number_f64, d.albedo)?,
            phase_forward: top.or(cx, "phaseForward", number_f64, d.phase_forward)?,
            phase_backward: top.or(cx, "phaseBackward", number_f64, d.phase_backward)?,
            phase_blend: top.or(cx, "phaseBlend", number_f64, d.phase_blend)?,
            wind_speed_ms: top.or(cx, "windSpeed", number_f64, d.wind_speed_ms)?,
            wind_direction_deg: top.or(cx, "windDirection", number_f64, d.wind_direction_deg)?,
            shape_scale_m: top.or(cx, "shapeScale", number_f64, d.shape_scale_m)?,
            detail_scale_m: top.or(cx, "detailScale", number_f64, d.detail_scale_m)?,
            weather_scale_m: top.or(cx, "weatherScale", number_f64, d.weather_scale_m)?,
            detail_strength: top.or(cx, "detailStrength", number_f64, d.detail_strength)?,
            shape_size: top.or(cx, "shapeSize", unsigned, d.shape_size)?,
            detail_size: top.or(cx, "detailSize", unsigned, d.detail_size)?,
            weather_size: top.or(cx, "weatherSize", unsigned, d.weather_size)?,
            seed: top.or(cx, "seed", seed, d.seed)?,
        };
        let problems = clouds.problems();
        match problems.is_empty() {
            true => Ok(clouds),
            false => Err(SceneError::Settings {
                file: cx.file.clone(),
                problems,
            }),
        }
    })
}
