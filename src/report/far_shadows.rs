//! The `far_shadows` section ([`scenes::far_shadow`]): the terrain's shadow past the cascades against
//! an f64 march of the full-resolution height field, over the far map's resolution.

use std::path::Path;

use anyhow::Result;
use runtime::RenderSettings;
use runtime::shadows::far::FarShadowSettings;
use scenes::far_shadow;

use crate::Row;
use crate::output::Section;

pub fn measure(gpu: &runtime::Gpu, scratch: &Path, quick: bool) -> Result<Section> {
    let pack = crate::demo_pack(scratch)?;
    let (size, stride) = if quick {
        ((256, 144), 2)
    } else {
        ((640, 360), 2)
    };
    let defaults = FarShadowSettings::default();
    let resolutions: &[u32] = if quick {
        &[256]
    } else {
        &[128, 256, 512, 1024, 2048]
    };
    let mut cases: Vec<FarShadowSettings> = resolutions
        .iter()
        .map(|&resolution| FarShadowSettings {
            resolution,
            ..defaults
        })
        .collect();
    if !quick {
        cases.push(FarShadowSettings {
            bias_m: 1.0,
            bias_texels: 0.5,
            ..defaults
        });
    }
    let near: &[u32] = if quick { &[0] } else { &[0, 4, 8, 32, 64] };
    for &near_samples in near {
        cases.push(FarShadowSettings {
            near_samples,
            ..defaults
        });
    }
    cases.push(FarShadowSettings {
        enabled: false,
        ..defaults
    });
    let mut rows = Vec::new();
    for far in cases {
        let mut base = RenderSettings::default();
        base.shadows.far = far;
        let start = std::time::Instant::now();
        let views = far_shadow::measure(gpu, &pack, base, size, stride)?;
        let ms = start.elapsed().as_secs_f64() * 1e3 / views.len() as f64;
        let (sampled, wrong): (usize, usize) = views
            .iter()
            .fold((0, 0), |(s, w), v| (s + v.sampled, w + v.wrong));
        let error = wrong as f64 / sampled.max(1) as f64;
        let setting = match (far.enabled, far == defaults) {
            (false, _) => "no far map (cascades only)".to_string(),
            (true, true) => "default".to_string(),
            (true, false) if far.resolution != defaults.resolution => {
                format!("{} texels", far.resolution)
            }
            (true, false) if far.near_samples != defaults.near_samples => {
                format!("near march {} samples", far.near_samples)
            }
            (true, false) => format!("bias {} m + {} texels", far.bias_m, far.bias_texels),
        };
        eprintln!("far_shadows {setting}: wrong {:.4} of {sampled}", error);
        let per_view: serde_json::Map<String, serde_json::Value> = views
            .iter()
            .map(|v| {
                (
                    v.name.to_string(),
                    serde_json::json!({
                        "sampled": v.sampled, "wrong": v.wrong, "reference_shadowed": v.shadowed,
                        "false_shadow": v.false_shadow,
                        "wrong_fraction": v.wrong_fraction(), "reference_ms": v.reference_ms,
                    }),
                )
            })
            .collect();
        rows.push(Row {
            technique: "far_shadows",
            setting,
            gpu_ms: None,
            cpu_ms: ms,
            error,
            metric: "wrong_fraction",
            reference: "an f64 march of the full-resolution height field toward the sun".into(),
            details: serde_json::json!({
                "resolution": far.resolution, "size": [size.0, size.1], "stride": stride,
                "views": per_view, "sampled": sampled, "wrong": wrong,
            }),
        });
    }
    Ok(Section {
        technique: "far_shadows",
        title: "Shadows past the cascades",
        intro: format!(
            "The terrain's shadow beyond the cascades' {} m (`runtime::shadows::far`): a map over the \
             whole terrain of the height below which a point is shadowed, marched toward the sun. \
             `wrong_fraction`: terrain pixels past {} m of view depth whose lit / shadowed (visibility \
             0.5) differs from an f64 march of the full-resolution height field toward the sun, over \
             three views of the demo's hills with the sun at 10, 15 and 20 degrees, every {}nd pixel \
             at {}x{}. `cpu_ms`: per view, render and reference. The lighting marches the nearest \
             terrain toward the sun itself ({} samples by default) and reads farther terrain's \
             shadow from the map; the cascades-only row shows what the cascades alone get wrong there.",
            far_shadow::PAST_M,
            far_shadow::PAST_M,
            stride,
            size.0,
            size.1,
            defaults.near_samples
        ),
        shares: "The height samples only: the reference marches the full-resolution surface (every \
                 sample a vertex) in half-sample steps from the point lifted onto it; the technique \
                 reads a coarse map of shadow heights and its receivers are the drawn LOD mesh.",
        rows,
        tables: Vec::new(),
    })
}
