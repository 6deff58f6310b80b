//! The `cloud_shadows` section ([`scenes::cloud_shadow`]): the clouds' transmittance of the sun's
//! light on the ground against an f64 march of the same density, over the map's resolution and
//! steps.

use std::path::Path;

use anyhow::Result;
use runtime::RenderSettings;
use runtime::clouds::shadow::CloudShadowSettings;
use scenes::cloud_shadow;

use crate::Row;
use crate::output::Section;

pub fn measure(gpu: &runtime::Gpu, scratch: &Path, quick: bool) -> Result<Section> {
    let pack = crate::demo_pack(scratch)?;
    let (size, stride) = if quick {
        ((256, 144), 3)
    } else {
        ((640, 360), 3)
    };
    let defaults = CloudShadowSettings::default();
    let mut cases = vec![defaults];
    // Off: what the measure sees without any cloud shadow.
    cases.push(CloudShadowSettings {
        enabled: false,
        ..defaults
    });
    let resolutions: &[u32] = if quick { &[] } else { &[128, 256, 1024] };
    let steps: &[u32] = if quick { &[] } else { &[8, 24, 48] };
    cases.extend(resolutions.iter().map(|&resolution| CloudShadowSettings {
        resolution,
        ..defaults
    }));
    cases.extend(
        steps
            .iter()
            .map(|&steps| CloudShadowSettings { steps, ..defaults }),
    );
    let mut rows = Vec::new();
    for shadow in cases {
        let mut base = RenderSettings::default();
        base.clouds.shadow = shadow;
        let start = std::time::Instant::now();
        let views = cloud_shadow::measure(gpu, &pack, base, size, stride)?;
        let ms = start.elapsed().as_secs_f64() * 1e3 / views.len() as f64;
        let sampled: usize = views.iter().map(|v| v.sampled).sum();
        let error = views
            .iter()
            .map(|v| v.mean_abs * v.sampled as f64)
            .sum::<f64>()
            / sampled.max(1) as f64;
        let setting = match (shadow.enabled, shadow == defaults) {
            (false, _) => "no cloud shadow".to_string(),
            (true, true) => "default".to_string(),
            (true, false) => format!("{} texels, {} steps", shadow.resolution, shadow.steps),
        };
        eprintln!("cloud_shadows {setting}: mean |dT| {error:.4} over {sampled}");
        let per_view: serde_json::Map<String, serde_json::Value> = views
            .iter()
            .map(|v| {
                (
                    v.name.to_string(),
                    serde_json::json!({
                        "sampled": v.sampled, "mean_abs": v.mean_abs, "max_abs": v.max_abs,
                        "reference_mean": v.mean_reference, "shaded_fraction": v.shaded,
                        "reference_ms": v.reference_ms,
                    }),
                )
            })
            .collect();
        rows.push(Row {
            technique: "cloud_shadows",
            setting,
            gpu_ms: None,
            cpu_ms: ms,
            error,
            metric: "transmittance_abs",
            reference: "an f64 march of the same density along the sun ray from each point".into(),
            details: serde_json::json!({
                "resolution": shadow.resolution, "steps": shadow.steps, "extent_m": shadow.extent_m,
                "size": [size.0, size.1], "stride": stride, "views": per_view,
            }),
        });
    }
    // The clouds' share of the ambient (scenes::cloud_ambient).
    for coverage in scenes::cloud_ambient::COVERAGES {
        let c =
            scenes::cloud_ambient::measure(gpu, scratch, &scenes::cloud_ambient::layer(coverage))?;
        eprintln!(
            "cloud_shadows ambient, coverage {coverage}: {:.4} of the change, {:.3} of the sky hidden",
            c.error, c.hidden
        );
        let rgb = |v: glam::DVec3| [v.x, v.y, v.z];
        rows.push(Row {
            technique: "cloud_shadows",
            setting: format!("ambient, coverage {coverage} (absorbing layer)"),
            gpu_ms: None,
            cpu_ms: c.frame_ms,
            error: c.error,
            metric: "ambient_change_rel",
            reference: "an f64 march of the same density over 48 x 48 directions of the sky".into(),
            details: serde_json::json!({
                "clear_up": rgb(c.clear), "dimmed_up": rgb(c.dimmed), "expected_up": rgb(c.expected),
                "cosine_change_up": rgb(c.cosine_change), "hidden_sky": c.hidden,
                "camera": scenes::cloud_ambient::CAMERA,
            }),
        });
    }
    Ok(Section {
        technique: "cloud_shadows",
        title: "Cloud shadows",
        intro: format!(
            "The clouds' shadow (`runtime::clouds::shadow`): a map centred on the camera on the layer's \
             bottom, {} texels over {} km ({:.0} m each), each the sun's transmittance through the layer ({} steps), \
             read where the sun's ray from a surface meets the layer. `transmittance_abs`: mean \
             |renderer - reference| of that transmittance over the demo's terrain pixels (every {}rd \
             at {}x{}) in two views under its broken cumulus (coverage 0.5), the sun 30 degrees up; \
             the details give each view's cloudiness (the reference's mean and the share below 0.9). \
             `cpu_ms`: per view, render and reference. \
             The `ambient` rows: the layer's share of the ambient (`clouds.ambient`: 256 directions \
             of the upper hemisphere marched as the view marches, each adding the clouds' light less \
             the sky's they hide, projected on the ambient's order-2 harmonics; the ground below \
             loses the sky's and the sun's light they take) for a layer of pure absorbers over a \
             ground, the camera looking up: `ambient_change_rel` is the largest over the channels of \
             |frame - reference| / |change| of the upward irradiance the lighting evaluates, the \
             change being the reference's. `cpu_ms` there: a frame at 64x36 that makes the pass.",
            defaults.resolution,
            defaults.extent_m / 1000.0,
            defaults.extent_m / defaults.resolution as f32,
            defaults.steps,
            stride,
            size.0,
            size.1
        ),
        shares: "The density field (the same baked noise, coverage and shape functions, mirrored in \
                 f64). The reference marches the spherical layer from the receiver itself in 2 m steps; \
                 the technique reads a flat map of coarse texels marched in few steps, stored in f16, \
                 and takes a receiver inside the layer as under a uniform layer. For the ambient: the \
                 density field, the sky-view LUT's radiance and the order-2 harmonics (the lighting's \
                 representation); not the march, its directions or the air before the clouds (f64 \
                 transmittance of the same atmosphere).",
        rows,
        tables: Vec::new(),
    })
}
