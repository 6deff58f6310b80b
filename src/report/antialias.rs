//! The `antialias` section ([`scenes::antialias`]): single frames with FXAA and without
//! anti-aliasing against a 16x supersampled render of the same view, by FLIP.

use std::path::Path;

use anyhow::Result;
use runtime::RenderSettings;
use scenes::antialias;

use crate::Row;
use crate::output::Section;

pub fn measure(gpu: &runtime::Gpu, scratch: &Path, quick: bool) -> Result<Section> {
    let pack = crate::demo_pack(scratch)?;
    let cameras = antialias::views(quick);
    let size = antialias::SIZE;
    let start = std::time::Instant::now();
    let checks = antialias::measure(gpu, &pack, RenderSettings::default(), cameras, size, None)?;
    let ms = start.elapsed().as_secs_f64() * 1e3 / checks.len().max(1) as f64;
    let mean = |f: fn(&antialias::AaCheck) -> f64| {
        checks.iter().map(f).sum::<f64>() / checks.len().max(1) as f64
    };
    let per_view: serde_json::Map<String, serde_json::Value> = checks
        .iter()
        .map(|c| {
            (
                c.name.clone(),
                serde_json::json!({ "fxaa": c.flip_fxaa, "none": c.flip_none }),
            )
        })
        .collect();
    for c in &checks {
        eprintln!(
            "antialias {}: FLIP fxaa {:.4}, none {:.4}",
            c.name, c.flip_fxaa, c.flip_none
        );
    }
    let fxaa_ms = checks.iter().find_map(|c| c.fxaa_ms);
    let details = serde_json::json!({ "views": per_view, "size": [size.0, size.1],
        "factor": antialias::FACTOR, "frames": 2 });
    let rows = vec![
        Row {
            technique: "antialias",
            setting: "default: FXAA".into(),
            gpu_ms: fxaa_ms,
            cpu_ms: ms,
            error: mean(|c| c.flip_fxaa),
            metric: "flip_vs_supersampled",
            reference: "the same view at 4x4 the size, box-filtered in linear light".into(),
            details: details.clone(),
        },
        Row {
            technique: "antialias",
            setting: "none".into(),
            gpu_ms: None,
            cpu_ms: ms,
            error: mean(|c| c.flip_none),
            metric: "flip_vs_supersampled",
            reference: "the same view at 4x4 the size, box-filtered in linear light".into(),
            details,
        },
    ];
    Ok(Section {
        technique: "antialias",
        title: "Anti-aliasing",
        intro: format!(
            "FXAA over the tonemapped frame (`runtime::antialias`; FXAA 3.11's thresholds) against the \
             same view rendered at {f}x{f} the size without anti-aliasing and box-filtered down in \
             linear light (16 samples a pixel): mean FLIP over {} demo view(s) at {}x{}, 2 frames each, \
             the cameras' EV, bloom off in all three. The row without anti-aliasing is the floor: what \
             also changes with the frame's size (the terrain's and grass's level of detail, the clouds' \
             half-resolution march) stays in the error. Temporal anti-aliasing has its own section \
             (`taa`).",
            checks.len(),
            size.0,
            size.1,
            f = antialias::FACTOR
        ),
        shares: "The renderer itself at 16 times the pixels: its shading, shadows and level-of-detail \
                 rules (chosen per pixel, so finer there); not its anti-aliasing.",
        rows,
        tables: Vec::new(),
    })
}
