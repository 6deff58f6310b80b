//! The cloud layer file.

use super::read::*;
use super::*;

/// Reads a clouds file (see the module docs): missing keys take [`Clouds::default`]'s values, and the
/// result has no [`Clouds::problems`].
pub fn parse_clouds(bytes: &[u8], file: &Path) -> Result<(Clouds, Vec<Warning>)> {
    read(bytes, file, |cx, top| {
        let d = Clouds::default();
        let clouds = Clouds {
            name: top.opt(cx, "name", string)?.unwrap_or(d.name),
            bottom_m: top.opt(cx, "bottom", number_f64)?.unwrap_or(d.bottom_m),
            top_m: top.opt(cx, "top", number_f64)?.unwrap_or(d.top_m),
            coverage: top.opt(cx, "coverage", number_f64)?.unwrap_or(d.coverage),
            cloud_type: top
                .opt(cx, "cloudType", number_f64)?
                .unwrap_or(d.cloud_type),
            extinction_per_m: top
                .opt(cx, "extinction", number_f64)?
                .unwrap_or(d.extinction_per_m),
            albedo: top.opt(cx, "albedo", number_f64)?.unwrap_or(d.albedo),
            phase_forward: top
                .opt(cx, "phaseForward", number_f64)?
                .unwrap_or(d.phase_forward),
            phase_backward: top
                .opt(cx, "phaseBackward", number_f64)?
                .unwrap_or(d.phase_backward),
            phase_blend: top
                .opt(cx, "phaseBlend", number_f64)?
                .unwrap_or(d.phase_blend),
            wind_speed_ms: top
                .opt(cx, "windSpeed", number_f64)?
                .unwrap_or(d.wind_speed_ms),
            wind_direction_deg: top
                .opt(cx, "windDirection", number_f64)?
                .unwrap_or(d.wind_direction_deg),
            shape_scale_m: top
                .opt(cx, "shapeScale", number_f64)?
                .unwrap_or(d.shape_scale_m),
            detail_scale_m: top
                .opt(cx, "detailScale", number_f64)?
                .unwrap_or(d.detail_scale_m),
            weather_scale_m: top
                .opt(cx, "weatherScale", number_f64)?
                .unwrap_or(d.weather_scale_m),
            detail_strength: top
                .opt(cx, "detailStrength", number_f64)?
                .unwrap_or(d.detail_strength),
            shape_size: top.opt(cx, "shapeSize", unsigned)?.unwrap_or(d.shape_size),
            detail_size: top
                .opt(cx, "detailSize", unsigned)?
                .unwrap_or(d.detail_size),
            weather_size: top
                .opt(cx, "weatherSize", unsigned)?
                .unwrap_or(d.weather_size),
            seed: top.opt(cx, "seed", seed)?.unwrap_or(d.seed),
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
