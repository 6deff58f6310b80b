//! The `bloom` and `exposure` sections ([`scenes::post`]): bloom's chain against its f64 copy over
//! its level counts, the energy a rendered view keeps through it, and auto exposure's binned measure
//! against the exact windowed mean of the same frame.

use std::path::Path;

use anyhow::Result;
use runtime::bloom::BloomSettings;
use runtime::{Camera, RenderSettings, Shot};
use scenes::post;

use crate::Row;
use crate::output::Section;

/// The demo's views with the brightest light in them (the sun's disk, its glints), and the main one.
const BLOOM_VIEWS: [&str; 2] = ["Coast_At_Sunset", "Sea_Glints"];
const EXPOSURE_VIEWS: [&str; 3] = ["House_At_Noon", "Coast_At_Sunset", "Night_Stars"];

fn view(pack: &runtime::Pack<runtime::Mmap>, name: &str) -> Result<(Camera, Shot)> {
    let camera = Camera::named(pack, name).map_err(anyhow::Error::msg)?;
    Ok((camera, Shot::from_arg(pack, name)))
}

pub fn measure_bloom(gpu: &runtime::Gpu, scratch: &Path, quick: bool) -> Result<Section> {
    let size = if quick { (256, 144) } else { (640, 360) };
    let defaults = BloomSettings::default();
    let levels: &[u32] = if quick { &[6] } else { &[2, 3, 4, 5, 6, 7] };
    let mut rows = Vec::new();
    for &n in levels {
        let settings = BloomSettings {
            levels: n,
            ..defaults
        };
        let k = post::bloom_kernel(gpu, size, settings);
        eprintln!(
            "bloom {n} levels: kernel rel L1 {:.2e}, energy {:.2e}",
            k.rel_l1, k.energy_rel
        );
        rows.push(Row {
            technique: "bloom",
            setting: match settings == defaults {
                true => format!("{n} levels (default)"),
                false => format!("{n} levels"),
            },
            gpu_ms: None,
            cpu_ms: k.ms,
            error: k.rel_l1,
            metric: "kernel_rel_l1",
            reference:
                "the same chain in f64 (reference::bloom) over a point, a patch and a gradient"
                    .into(),
            details: serde_json::json!({
                "levels": n, "size": [size.0, size.1], "max_rel": k.max_rel,
                "energy_rel_test_image": k.energy_rel,
            }),
        });
    }
    let pack = crate::demo_pack(scratch)?;
    let mut worst = 0.0f64;
    let mut per_view = serde_json::Map::new();
    let mut bloom_ms = None;
    for name in BLOOM_VIEWS {
        let (camera, shot) = view(&pack, name)?;
        let e = post::bloom_energy(
            gpu,
            &pack,
            RenderSettings::default(),
            (&camera, shot),
            size,
            2,
        )?;
        eprintln!("bloom {name}: energy rel {:.2e}", e.energy_rel);
        worst = worst.max(e.energy_rel);
        bloom_ms = bloom_ms.or(e.bloom_ms);
        per_view.insert(name.into(), serde_json::json!(e.energy_rel));
    }
    rows.push(Row {
        technique: "bloom",
        setting: "default".into(),
        gpu_ms: bloom_ms,
        cpu_ms: bloom_ms.unwrap_or(0.0),
        error: worst,
        metric: "energy_rel",
        reference: "the frame's total light before bloom (the HDR target), worst view".into(),
        details: serde_json::json!({ "views": per_view, "size": [size.0, size.1], "frames": 2 }),
    });
    Ok(Section {
        technique: "bloom",
        title: "Bloom",
        intro: format!(
            "Bloom (`runtime::bloom`): a chain of half-size levels (13-tap downsamples, 3x3 tent \
             upsamples), mixed into the display's HDR target at strength {} (the default, {} levels). \
             `kernel_rel_l1`: the GPU's chain against the same chain in f64 on a test image (a point \
             of 5000, a 3x3 patch of 400, a gradient), at {}x{}. `energy_rel`: |total after - total \
             before| / total before over the demo's sunset and glint views, 2 frames each, a fixed \
             EV (the cameras').",
            defaults.strength, defaults.levels, size.0, size.1
        ),
        shares: "kernel_rel_l1's reference is the same chain (its filters, level sizes and edge clamp) \
                 in f64: it measures the GPU's implementation (f16 levels, bilinear reads), not the \
                 choice of kernel. energy_rel has no model in common with the chain: it sums the \
                 frame's pixels before and after.",
        rows,
        tables: Vec::new(),
    })
}

pub fn measure_exposure(gpu: &runtime::Gpu, scratch: &Path, quick: bool) -> Result<Section> {
    let size = if quick { (256, 144) } else { (640, 360) };
    let pack = crate::demo_pack(scratch)?;
    let mut worst = 0.0f64;
    let mut per_view = serde_json::Map::new();
    let mut ms = None;
    for name in EXPOSURE_VIEWS {
        let (camera, shot) = view(&pack, name)?;
        let e = post::exposure_measure(
            gpu,
            &pack,
            RenderSettings::default(),
            (&camera, shot),
            size,
            4,
        )?;
        let error = (e.measured_log2 - e.exact_log2).abs();
        eprintln!(
            "exposure {name}: measured {:.3} exact {:.3} (log2 nits), EV100 {:.2}",
            e.measured_log2, e.exact_log2, e.ev100
        );
        worst = worst.max(error);
        ms = ms.or(e.exposure_ms);
        per_view.insert(
            name.into(),
            serde_json::json!({
                "measured_log2_nits": e.measured_log2, "exact_log2_nits": e.exact_log2,
                "ev100": e.ev100, "error_ev": error,
            }),
        );
    }
    let rows = vec![Row {
        technique: "exposure",
        setting: "default".into(),
        gpu_ms: ms,
        cpu_ms: ms.unwrap_or(0.0),
        error: worst,
        metric: "mean_abs_ev",
        reference: "the exact mean log2 luminance over the same window of the same frame's pixels"
            .into(),
        details: serde_json::json!({ "views": per_view, "size": [size.0, size.1] }),
    }];
    Ok(Section {
        technique: "exposure",
        title: "Auto exposure",
        intro: format!(
            "Auto exposure (`runtime::exposure`): a {}-bin histogram of log2 luminance in compute, \
             its mean between the {}th and {}th percentiles, the EV100 putting that mean at middle \
             grey. `mean_abs_ev`: |binned mean - exact mean| in EV (log2 units) over the demo's noon, \
             sunset and night views, the worst; its details give the EV100 each view settles at.",
            runtime::exposure::shader::BINS,
            (100.0 * runtime::exposure::AutoExposureSettings::default().low) as u32,
            (100.0 * runtime::exposure::AutoExposureSettings::default().high) as u32,
        ),
        shares: "The reference reads the same frame and the same window; it shares the luminance \
                 weights and the window, not the binning (each pixel exact, sorted).",
        rows,
        tables: Vec::new(),
    })
}
