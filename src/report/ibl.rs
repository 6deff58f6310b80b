//! The `ibl` section ([`scenes::ibl`]): the lighting's ambient specular reflection from the sky's
//! radiance cube against a Monte Carlo integral of the full GGX BRDF over the sky's radiance, over
//! the cube's size, the lighting's samples of the lobe and the first mip's points of the sky.

use std::path::Path;

use anyhow::Result;
use runtime::ibl::IblSettings;
use runtime::{Camera, RenderSettings};
use scenes::ibl;

use crate::Row;
use crate::output::Section;

pub fn measure(gpu: &runtime::Gpu, scratch: &Path, quick: bool) -> Result<Section> {
    let pack = crate::demo_pack(scratch)?;
    let camera = Camera::parse("0,2,10,0,0").map_err(anyhow::Error::msg)?;
    let defaults = IblSettings::default();
    let mut cases = vec![defaults];
    let sizes: &[u32] = if quick { &[] } else { &[16, 32, 128] };
    let lobe_samples: &[u32] = if quick {
        &[8, 16, 64]
    } else {
        &[4, 8, 16, 64, 128]
    };
    let sky_points: &[u32] = if quick { &[] } else { &[1, 2] };
    cases.extend(sizes.iter().map(|&size| IblSettings { size, ..defaults }));
    cases.extend(lobe_samples.iter().map(|&lobe_samples| IblSettings {
        lobe_samples,
        ..defaults
    }));
    cases.extend(sky_points.iter().map(|&samples| IblSettings {
        samples,
        ..defaults
    }));
    // Once first, so no row's time holds the programs' compiles.
    ibl::measure(gpu, &pack, RenderSettings::default(), &camera)?;
    let mut rows = Vec::new();
    for setting in cases {
        let settings = RenderSettings {
            ibl: setting,
            ..RenderSettings::default()
        };
        let start = std::time::Instant::now();
        let checks = ibl::measure(gpu, &pack, settings.clone(), &camera)?;
        let ms = start.elapsed().as_secs_f64() * 1e3;
        let lighting_ms = ibl::lighting_ms(gpu, &pack, settings, &camera)?;
        let errors: Vec<f64> = checks.iter().map(ibl::CaseCheck::relative_error).collect();
        if std::env::var_os("IBL_DETAIL").is_some() && setting == defaults {
            for c in &checks {
                eprintln!(
                    "sun {:?} n {:.2?} v {:.2?} r {} f0 {}: technique {:.1?} reference {:.1?} ({:+.1}%)",
                    c.sun,
                    c.case.normal.to_array(),
                    c.case.view.to_array(),
                    c.case.roughness,
                    c.case.f0,
                    c.technique.to_array(),
                    c.reference.to_array(),
                    100.0 * (c.technique.y / c.reference.y - 1.0)
                );
            }
        }
        let mean = errors.iter().sum::<f64>() / errors.len().max(1) as f64;
        let worst = checks
            .iter()
            .zip(&errors)
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(c, e)| {
                serde_json::json!({
                    "error": e, "normal": c.case.normal.to_array(), "view": c.case.view.to_array(),
                    "roughness": c.case.roughness, "f0": c.case.f0, "sun": c.sun,
                })
            });
        let by_roughness: serde_json::Map<String, serde_json::Value> = [0.1f32, 0.35, 0.6, 1.0]
            .iter()
            .map(|&r| {
                let e: Vec<f64> = checks
                    .iter()
                    .zip(&errors)
                    .filter(|(c, _)| c.case.roughness == r)
                    .map(|(_, e)| *e)
                    .collect();
                (
                    format!("{r}"),
                    serde_json::json!(e.iter().sum::<f64>() / e.len().max(1) as f64),
                )
            })
            .collect();
        let label = match setting == defaults {
            true => "default".to_string(),
            false => format!(
                "{} texels, {} lobe samples, {}^2 sky points",
                setting.size, setting.lobe_samples, setting.samples
            ),
        };
        eprintln!("ibl {label}: mean relative {mean:.4}");
        rows.push(Row {
            technique: "ibl",
            setting: label,
            gpu_ms: lighting_ms,
            cpu_ms: ms,
            error: mean,
            metric: "specular_rel",
            reference:
                "Monte Carlo over the full GGX BRDF of the sky's radiance (4096 samples a case)"
                    .into(),
            details: serde_json::json!({
                "size": setting.size, "mips": setting.mips, "lobe_samples": setting.lobe_samples,
                "sky_points": setting.samples,
                "cases": checks.len(), "worst": worst, "mean_by_roughness": by_roughness,
            }),
        });
    }
    Ok(Section {
        technique: "ibl",
        title: "Specular light from the sky",
        intro: format!(
            "The ambient's specular lobe from the sky's radiance cube (`runtime::ibl`: {} texels a \
             face, {} mips each the average of the one before, the first averaging {}^2 points of \
             the sky a texel), integrated against the GGX BRDF per pixel by filtered importance \
             sampling ({} samples of the visible normals, each reading the mip of its share of the \
             sphere, or the sky itself where that is finer than the first mip). `specular_rel`: the \
             mean |technique - reference| / reference of the reflected radiance's luminance over {} \
             cases (6 normals, 3 views, 4 roughnesses, metals of F0 1 and 0.04) under a morning and \
             a low sun. `gpu_ms`: the deferred lighting pass of the demo's frame from the same \
             camera at 256x144 (the whole pass, the lobe's samples among the rest); `cpu_ms`: the \
             whole measure of a setting (after one measure whose time is not kept: the compiles).",
            defaults.size,
            defaults.mips,
            defaults.samples,
            defaults.lobe_samples,
            ibl::cases(0.0).len() * ibl::SUNS.len()
        ),
        shares: "The sky's radiance, read from the same sky-view LUT the cube is made from (the sky \
                 section measures that LUT against the f64 atmosphere), the ground's model below \
                 the horizon, the BRDF's model (GGX, height-correlated Smith, Schlick) and the \
                 energy compensation's form. Not shared: the cube's texels and their averages, the \
                 lighting's few samples of the lobe and the mip each reads, the split sum's table \
                 that gives the compensation's albedo.",
        rows,
        tables: Vec::new(),
    })
}
