//! The `ao` section ([`scenes::ao`]): GTAO's visibility against the ray-traced obscurance of the
//! wall box's own triangles, over the slices and steps a pixel.

use std::path::Path;

use anyhow::Result;
use runtime::ao::AoSettings;
use scenes::ao;

use crate::Row;
use crate::output::Section;

/// Frames the temporal filter is measured after: as many as it averages.
const TEMPORAL_FRAMES: u32 = 8;

pub fn measure(gpu: &runtime::Gpu, scratch: &Path, quick: bool) -> Result<Section> {
    let pack = ao::pack(scratch)?;
    let (size, stride, samples) = if quick {
        ((256, 144), 3, 1024)
    } else {
        ((256, 144), 2, 4096)
    };
    let defaults = AoSettings::default();
    let mut cases = vec![
        defaults,
        AoSettings {
            slices: 1,
            steps: 4,
            ..defaults
        },
    ];
    if !quick {
        for (slices, steps) in [(2, 12), (4, 8), (8, 16)] {
            cases.push(AoSettings {
                slices,
                steps,
                ..defaults
            });
        }
        // The horizon's fade is not the obscurance's: a wider one drifts from the reference.
        cases.push(AoSettings {
            fade: 0.4,
            ..defaults
        });
    }
    let mut rows = Vec::new();
    let mut reference_error: f64 = 0.0;
    // Each case alone (2 frames), then the defaults with TAA and the temporal filter.
    let cases = cases
        .into_iter()
        .map(|c| (c, None))
        .chain([(defaults, Some(TEMPORAL_FRAMES))]);
    for (settings, temporal) in cases {
        let c = ao::measure(gpu, &pack, settings, size, (stride, samples), temporal)?;
        let setting = match (settings == defaults, settings.fade == defaults.fade) {
            (true, _) if temporal.is_some() => format!(
                "default, temporal over {TEMPORAL_FRAMES} frames (TAA): {} slices, {} steps",
                settings.slices, settings.steps
            ),
            (true, _) => format!(
                "default: {} slices, {} steps",
                settings.slices, settings.steps
            ),
            (false, true) => format!("{} slices, {} steps", settings.slices, settings.steps),
            (false, false) => format!("fade over {:.0}% of the radius", settings.fade * 100.0),
        };
        eprintln!(
            "ao {setting}: abs mean {:.4} occluded ({} of {}), {:.4} all, raw {:.4}; occlusion \
             traced {:.3} gpu {:.3}; reference error {:.4}",
            c.abs_mean,
            c.occluded,
            c.pixels,
            c.abs_mean_all,
            c.raw_abs_mean,
            c.traced_occlusion,
            c.gpu_occlusion,
            c.reference_error
        );
        reference_error = reference_error.max(c.reference_error);
        rows.push(Row {
            technique: "ao",
            setting,
            gpu_ms: c.gpu_ms,
            cpu_ms: c.gpu_ms.unwrap_or(0.0),
            error: c.abs_mean,
            metric: "ao_abs_mean",
            reference: format!(
                "ray-traced obscurance over the scene's triangles, {samples} rays a pixel"
            ),
            details: serde_json::json!({
                "abs_mean_all_pixels": c.abs_mean_all, "raw_abs_mean": c.raw_abs_mean,
                "occluded_pixels": c.occluded, "pixels": c.pixels,
                "traced_occlusion": c.traced_occlusion, "gpu_occlusion": c.gpu_occlusion,
                "reference_standard_error": c.reference_error, "trace_ms": c.trace_ms,
                "radius_m": c.settings.radius_m, "fade": c.settings.fade,
                "size": [size.0, size.1], "stride": stride,
            }),
        });
    }
    Ok(Section {
        technique: "ao",
        title: "Ambient occlusion",
        intro: format!(
            "GTAO over the G-buffer (`runtime::ao`: slices through the view ray, the highest horizon \
             on each side within {} m from the depth buffer, the cosine-weighted open arc in closed \
             form, a geometry-aware 5x5 filter over the 4x4 pattern's turns) against the obscurance \
             ray-traced in f64 over the triangles of the wall box with its panel \
             (`reference::ao`: {samples} stratified cosine rays from each pixel's surface, a hit \
             occluding by the same linear fade over the radius' last {:.0}%). `ao_abs_mean`: mean \
             |visibility - traced| over the sampled pixels the reference finds occluded (occlusion \
             above {}), one pixel in {} along each axis at {}x{} (the mean over every pixel and before the filter \
             in the details). The reference's own standard error is at most {:.4} a pixel. \
             `gpu_ms`: the horizon search and the filter. The temporal row renders {TEMPORAL_FRAMES} \
             frames with TAA on (jittered, its slices turned an eighth of the pattern's step each \
             frame, averaged over the frames; `gpu_ms` there adds the temporal filter).",
            defaults.radius_m,
            defaults.fade * 100.0,
            ao::OCCLUDED,
            stride,
            size.0,
            size.1,
            reference_error
        ),
        shares: "The triangles, the surface points (the G-buffer's depth and normals, read back) and \
                 the radius with its fade. Not the depth buffer as a height field, the slices, the \
                 steps or the filter.",
        rows,
        tables: Vec::new(),
    })
}
