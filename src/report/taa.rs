//! The `taa` section ([`scenes::antialias`]): temporal anti-aliasing against a 16x supersampled
//! render of the same view, by FLIP, converged with the time stopped, as flicker between two
//! frames, and with the time running (the waves and the grass moving); over the blend's share of the
//! current frame.

use std::path::Path;

use anyhow::Result;
use runtime::RenderSettings;
use runtime::taa::TaaSettings;
use scenes::antialias::{self, TaaCheck};

use crate::Row;
use crate::output::Section;

const REFERENCE: &str =
    "the same view at 4x4 the size without anti-aliasing, box-filtered in linear light";

pub fn measure(gpu: &runtime::Gpu, scratch: &Path, quick: bool) -> Result<Section> {
    let pack = crate::demo_pack(scratch)?;
    let cameras = antialias::views(quick);
    let size = antialias::SIZE;
    let defaults = TaaSettings::default();
    let mut settings = vec![("default".to_string(), defaults, cameras)];
    if !quick {
        for blend in [0.05, 0.2] {
            let s = TaaSettings { blend, ..defaults };
            settings.push((format!("blend {blend}"), s, &cameras[..1]));
        }
        for gamma in [1.0, 2.0] {
            let s = TaaSettings { gamma, ..defaults };
            settings.push((format!("clip {gamma} sigma"), s, &cameras[..1]));
        }
    }
    let mut rows = Vec::new();
    let mut floor = None;
    for (label, setting, cameras) in settings {
        let start = std::time::Instant::now();
        let checks = antialias::measure(
            gpu,
            &pack,
            RenderSettings::default(),
            cameras,
            size,
            Some(setting),
        )?;
        let ms = start.elapsed().as_secs_f64() * 1e3 / checks.len().max(1) as f64;
        let taa: Vec<&TaaCheck> = checks.iter().filter_map(|c| c.taa.as_ref()).collect();
        let mean = |f: fn(&TaaCheck) -> f64| {
            taa.iter().map(|c| f(c)).sum::<f64>() / taa.len().max(1) as f64
        };
        let views: serde_json::Map<String, serde_json::Value> = checks
            .iter()
            .filter_map(|c| {
                let t = c.taa.as_ref()?;
                eprintln!(
                    "taa {label} {}: FLIP {:.4} (none {:.4}), flicker {:.4}, time running {:.4} (none {:.4})",
                    c.name, t.flip, c.flip_none, t.flicker, t.flip_moving, t.flip_none_moving
                );
                Some((
                    c.name.clone(),
                    serde_json::json!({
                        "flip": t.flip, "none": c.flip_none, "fxaa": c.flip_fxaa,
                        "flicker": t.flicker, "flip_moving": t.flip_moving,
                        "none_moving": t.flip_none_moving,
                    }),
                ))
            })
            .collect();
        let gpu_ms = taa.iter().find_map(|c| c.ms);
        let details = serde_json::json!({
            "views": views, "size": [size.0, size.1], "factor": antialias::FACTOR,
            "frames": antialias::TAA_FRAMES, "blend": setting.blend, "gamma": setting.gamma,
            "phases": setting.phases,
        });
        let row = |setting: String, metric: &'static str, error: f64| Row {
            technique: "taa",
            setting,
            gpu_ms,
            cpu_ms: ms,
            error,
            metric,
            reference: REFERENCE.into(),
            details: details.clone(),
        };
        rows.push(row(label.clone(), "flip_vs_supersampled", mean(|c| c.flip)));
        if label == "default" {
            rows.push(row(
                "default, time running".into(),
                "flip_vs_supersampled",
                mean(|c| c.flip_moving),
            ));
            rows.push(row("default".into(), "flicker_flip", mean(|c| c.flicker)));
            let none = checks.iter().map(|c| c.flip_none).sum::<f64>() / checks.len().max(1) as f64;
            let none_moving = mean(|c| c.flip_none_moving);
            floor = Some((none, none_moving));
        }
    }
    let (none, none_moving) = floor.unwrap_or_default();
    let intro = format!(
        "Temporal anti-aliasing (`runtime::taa`: the projection jittered along Halton (2, 3), {} \
         positions; the history reprojected by the camera's motion from the depth, read through a \
         Catmull-Rom filter, clipped to the current 3x3 neighbourhood's mean +- {} standard deviations \
         in YCoCg, blended at {} with 1 / (1 + luma) weights) against the same view rendered at {f}x{f} \
         the size without anti-aliasing and box-filtered down in linear light: mean FLIP over {} demo \
         view(s) at {}x{}, after {} frames from a still camera, the cameras' EV, bloom off. \
         `flip_vs_supersampled` with the time stopped measures its convergence; `default, time \
         running` the same with the time moving on 1/60 s a frame, against the reference at the last \
         frame's time (the waves and the grass move; TAA reprojects the blades' motion in the wind, \
         not the ocean's displacement, off by default: its ghosts and lag); `flicker_flip` the FLIP between two successive frames with the time \
         stopped (0 without TAA). Without anti-aliasing the same views give {none:.4} stopped and \
         {none_moving:.4} with the time running (the floor: what also changes with the frame's size, \
         the level of detail and the clouds' half-resolution march, stays in the error).",
        defaults.phases,
        defaults.gamma,
        defaults.blend,
        cameras.len(),
        size.0,
        size.1,
        antialias::TAA_FRAMES,
        f = antialias::FACTOR
    );
    Ok(Section {
        technique: "taa",
        title: "Temporal anti-aliasing",
        intro,
        shares: "The renderer itself at 16 times the pixels: its shading, shadows and level-of-detail \
                 rules (chosen per pixel, so finer there); not its anti-aliasing.",
        rows,
        tables: Vec::new(),
    })
}
