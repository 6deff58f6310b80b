//! The `shadows` section: PCSS's penumbra against the analytic one ([`scenes::penumbra`]), over tap
//! counts and cascade counts.

use std::path::Path;

use anyhow::Result;
use runtime::RenderSettings;
use scenes::penumbra::{self, Penumbra};

use crate::Row;
use crate::output::Section;

/// The acceptance's light: a disk of 2 degrees' angular radius (penumbrae many texels wide).
const WIDE_LIGHT_DEG: f32 = 2.0;
/// Occluder heights of the error, metres.
const HEIGHTS: [f64; 3] = [1.0, 2.0, 4.0];

fn settings(quick: bool) -> Vec<(String, RenderSettings)> {
    let with = |f: &dyn Fn(&mut RenderSettings)| {
        let mut s = RenderSettings::default();
        f(&mut s);
        s
    };
    let mut out = vec![("default".to_string(), RenderSettings::default())];
    let taps: &[(u32, u32)] = if quick {
        &[(8, 8)]
    } else {
        &[(8, 8), (16, 16), (16, 32), (32, 64)]
    };
    for &(blocker, filter) in taps {
        out.push((
            format!("{blocker} blocker / {filter} filter taps"),
            with(&|s| {
                s.shadows.blocker_taps = blocker;
                s.shadows.filter_taps = filter;
            }),
        ));
    }
    out.push((
        "4 cascades, no contact cascade".to_string(),
        with(&|s| {
            s.shadows.cascades.count = 4;
            s.shadows.cascades.contact_depth = 0.0;
        }),
    ));
    let cascades: &[u32] = if quick { &[2] } else { &[2, 3, 6, 8] };
    for &count in cascades {
        out.push((
            format!("{count} cascades"),
            with(&|s| s.shadows.cascades.count = count),
        ));
    }
    out
}

pub fn measure(gpu: &runtime::Gpu, scratch: &Path, quick: bool) -> Result<Section> {
    let mut rows = Vec::new();
    let mut table = String::from(
        "At the default settings, per occluder height (10%-90% widths, millimetres; the rms is each \
         pixel's lit fraction against the analytic one near the edge):\n\n| light | height (m) | \
         analytic | measured | error | rms |\n|---|---|---|---|---|---|\n",
    );
    let mut taps_table = String::from(
        "Every setting: the width error, and the rms of each pixel's lit fraction against the \
         analytic one (noise and bias together; fewer taps are noisier):\n\n| setting | width \
         error | rms | wall ms |\n|---|---|---|---|\n",
    );
    let mut sun_rows = Vec::new();
    for (name, base) in settings(quick) {
        let s = penumbra::experiment_settings(base.clone(), WIDE_LIGHT_DEG);
        let measured: Vec<Penumbra> = HEIGHTS
            .iter()
            .map(|&h| penumbra::measure(gpu, scratch, h, &s))
            .collect::<Result<_>>()?;
        let error =
            measured.iter().map(Penumbra::relative_error).sum::<f64>() / HEIGHTS.len() as f64;
        let cpu_ms = measured.iter().map(|p| p.frame_ms).sum::<f64>() / HEIGHTS.len() as f64;
        let gpu_ms = measured
            .iter()
            .map(|p| p.gpu_ms)
            .sum::<Option<f64>>()
            .map(|ms| ms / HEIGHTS.len() as f64);
        let rms = measured.iter().map(|p| p.rms_fraction_error).sum::<f64>() / HEIGHTS.len() as f64;
        eprintln!(
            "shadows: {name}: penumbra error {:.2}%, rms fraction error {rms:.3}",
            100.0 * error
        );
        taps_table.push_str(&format!(
            "| {name} | {:.2}% | {rms:.3} | {cpu_ms:.1} |\n",
            100.0 * error
        ));
        if name == "default" {
            for p in &measured {
                table.push_str(&row_of(WIDE_LIGHT_DEG, p));
            }
            // The sun itself: narrow penumbrae meet the first cascade's texels.
            let sun = formats::atmosphere::Atmosphere::default().sun_angular_radius_deg;
            let s = penumbra::experiment_settings(base.clone(), sun);
            for h in [0.25, 0.5, 1.0, 4.0, 16.0] {
                let p = penumbra::measure(gpu, scratch, h, &s)?;
                table.push_str(&row_of(sun, &p));
                if h == 0.5 || h == 1.0 {
                    sun_rows.push(Row {
                        technique: "shadows",
                        setting: format!("real sun {h} m"),
                        gpu_ms: p.gpu_ms,
                        cpu_ms: p.frame_ms,
                        error: p.relative_error(),
                        metric: "penumbra_rel_err",
                        reference: format!(
                            "the analytic visible fraction of the sun's disk ({sun} deg radius) \
                             across a straight edge, 10%-90% width"
                        ),
                        details: serde_json::json!({
                            "height_m": h, "measured_m": p.measured, "analytic_m": p.analytic,
                            "rms_fraction_error": p.rms_fraction_error,
                        }),
                    });
                }
            }
        }
        rows.push(Row {
            technique: "shadows",
            setting: name,
            gpu_ms,
            cpu_ms,
            error,
            metric: "penumbra_rel_err",
            reference: format!(
                "the analytic visible fraction of a disk light ({WIDE_LIGHT_DEG} deg radius) across a \
                 straight edge, 10%-90% width"
            ),
            details: serde_json::json!({
                "heights_m": HEIGHTS,
                "measured_m": measured.iter().map(|p| p.measured).collect::<Vec<_>>(),
                "analytic_m": measured.iter().map(|p| p.analytic).collect::<Vec<_>>(),
                "blocker_taps": base.shadows.blocker_taps,
                "filter_taps": base.shadows.filter_taps,
                "cascades": base.shadows.cascades.count,
                "rms_fraction_error": rms,
            }),
        });
    }
    rows.append(&mut sun_rows);
    // Where PCSS is approximate: against the ray-traced disk, pixel by pixel.
    let hard_settings = penumbra::experiment_settings(RenderSettings::default(), WIDE_LIGHT_DEG);
    for case in penumbra::hard_cases() {
        let m = penumbra::measure_hard(gpu, scratch, &case, &hard_settings)?;
        eprintln!(
            "shadows: {}: {:.4} (signed {:+.4})",
            case.name, m.penumbra_fraction_err, m.penumbra_signed_err
        );
        rows.push(Row {
            technique: "shadows",
            setting: case.name.into(),
            gpu_ms: None,
            cpu_ms: m.frame_ms,
            error: m.penumbra_fraction_err,
            metric: "penumbra_fraction_err",
            reference: format!(
                "the ray-traced visible fraction of the {WIDE_LIGHT_DEG}-degree disk at each pixel \
                 (reference::bounce::visible_fraction, 1024 directions)"
            ),
            details: serde_json::json!({
                "penumbra_pixels": m.penumbra_pixels,
                "signed_err": m.penumbra_signed_err,
                "outside_fraction_err": m.outside_fraction_err,
                "sun_elevation_deg": case.sun_elevation_deg,
                "receiver_tilt_deg": case.receiver_tilt_deg,
                "blockers": case.blockers.len(),
            }),
        });
    }
    let intro = format!(
        "The sun's PCSS against the analytic penumbra: a 1 cm thick square occluder over a plane, lit \
         straight down by a disk light of {WIDE_LIGHT_DEG} degrees' angular radius; the rendered \
         profile across the occluder's edge (the lit fraction per column, {}x{} frame) crosses 10% and \
         90% some width apart, compared with the analytic width, at heights {HEIGHTS:?} m; the error \
         is the mean relative difference. The camera looks straight down from under the occluder, 0.3 m \
         above the plane or closer (a pixel spans at most a quarter of the analytic width), so the \
         penumbra lies in the contact cascade (the first, to 0.5 m of view depth, texels under a \
         millimetre); the row without it (4 cascades over 300 m, the first's texel about 1.5 cm) is \
         how the shadows further off fare, and measured 775% and 335% for the sun's own 0.27 degrees \
         at 0.5 and 1 m before the contact cascade. The `real sun` rows and the table's 0.27-degree \
         lines are the sun's own disk. `GPU ms` is the shadow and deferred \
         lighting passes where the adapter has timestamps; `wall ms` a whole frame with its cascades drawn \
         (the mean of 4). The last rows (`penumbra_fraction_err`) are where PCSS is approximate: the \
         easy case again, an oblique sun (45 degrees), two crossing blockers 0.6 and 2 m up, a \
         receiver tilted 30 degrees, each against the ray-traced visibility of the same disk at \
         every second pixel: the mean absolute difference of the lit fraction over the penumbra's \
         pixels (traced between 2% and 98%), in points of lit fraction. Two blockers at different \
         heights are PCSS's known limit (one mean blocker depth for both); the oblique sun and the \
         tilted receiver measured 11.6 and 10.2 points before the sun's lookup offset went toward \
         the sun instead of along the normal (which had moved the shadow's edge sideways).",
        penumbra::SIZE.0,
        penumbra::SIZE.1
    );
    Ok(Section {
        technique: "shadows",
        title: "Shadows: PCSS for the sun",
        intro,
        shares: "The scene's geometry and the light's angular size only: the analytic penumbra of a straight \
            edge under a disk light, and the ray-traced disk of the hard cases, are exact geometry, with \
            none of PCSS's blocker search, filter, taps, cascades or depth bias.",
        rows,
        tables: vec![taps_table, table],
    })
}

fn row_of(light_deg: f32, p: &Penumbra) -> String {
    format!(
        "| {light_deg:.2} deg | {:.2} | {:.1} | {:.1} | {:.1}% | {:.3} |\n",
        p.distance,
        1e3 * p.analytic,
        1e3 * p.measured,
        100.0 * p.relative_error(),
        p.rms_fraction_error
    )
}
