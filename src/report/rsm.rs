//! The `rsm` section: the reflective shadow map's bounce in the wall box ([`scenes::bounce`]) against
//! the brute force over every texel of the same map, over sample counts and gather resolutions (the
//! gather's own error), and at the defaults against a one-bounce path tracer over the box's triangles,
//! plain and with an occluder (the bounce's error).

use std::path::Path;

use anyhow::Result;
use bake::shapes::WallBox;
use runtime::rsm::RsmSettings;
use scenes::bounce;

use crate::Row;
use crate::output::Section;

pub fn measure(gpu: &runtime::Gpu, scratch: &Path, quick: bool) -> Result<Section> {
    let defaults = RsmSettings::default();
    let scene = WallBox::default();
    let pack = bounce::pack(scratch, &scene)?;
    // Every `stride`-th pixel of every `stride`-th row: the brute force costs receivers x texels.
    let stride = if quick { 4 } else { 2 };
    let samples: &[u32] = if quick {
        &[16, 64, 256]
    } else {
        &[8, 16, 32, 64, 128, 256]
    };
    let divisors: &[u32] = if quick { &[1, 4] } else { &[1, 2, 4] };
    let mut cases: Vec<RsmSettings> = samples
        .iter()
        .map(|&samples| RsmSettings {
            samples,
            ..defaults
        })
        .collect();
    cases.extend(divisors.iter().map(|&resolution_divisor| RsmSettings {
        resolution_divisor,
        ..defaults
    }));
    cases.push(RsmSettings {
        blur: false,
        ..defaults
    });
    let mut rows = Vec::new();
    let mut texels = 0;
    let mut brute_ms = 0.0;
    for rsm in cases {
        let m = bounce::measure(gpu, &pack, bounce::experiment_settings(rsm), stride)?;
        texels = m.texels;
        brute_ms = m.brute_ms;
        let setting = match rsm == defaults {
            true => "default: gather".to_string(),
            false => format!(
                "{} samples, 1/{}{}",
                rsm.samples,
                rsm.resolution_divisor,
                if rsm.blur { "" } else { ", no blur" }
            ),
        };
        eprintln!("rsm {setting}: relative L1 {:.4}", m.rel_l1);
        rows.push(Row {
            technique: "rsm",
            setting,
            gpu_ms: m.gather_gpu_ms,
            cpu_ms: m.gather_ms,
            error: m.rel_l1,
            metric: "gather_rel_l1",
            reference: "the f64 brute force over every texel of the same map (reference::rsm)"
                .into(),
            details: serde_json::json!({
                "samples": rsm.samples,
                "resolution_divisor": rsm.resolution_divisor,
                "blur": rsm.blur,
                "map_resolution": rsm.resolution,
                "receivers": m.receivers.len(),
                "texels": m.texels,
                "brute_force_ms": m.brute_ms,
            }),
        });
    }
    // The bounce itself: the default settings against the path tracer, in the plain box and with a
    // panel between the wall and the floor.
    let traced_samples = if quick { 4096 } else { 16384 };
    let mut traced_ms = 0.0;
    for occluder in [false, true] {
        let scene = WallBox { occluder, ..scene };
        let pack = bounce::pack(scratch, &scene)?;
        let m = bounce::measure(gpu, &pack, bounce::experiment_settings(defaults), stride)?;
        let t = bounce::trace(&m, &scene, traced_samples);
        traced_ms = t.ms;
        let setting = if occluder { "occluded" } else { "default" };
        eprintln!(
            "rsm {setting}: relative L1 {:.4} (+- {:.4}) against the path tracer, brute force {:.4}",
            t.rel_l1, t.rel_uncertainty, t.brute_rel_l1
        );
        rows.push(Row {
            technique: "rsm",
            setting: setting.into(),
            gpu_ms: m.gather_gpu_ms,
            cpu_ms: m.gather_ms,
            error: t.rel_l1,
            metric: "indirect_rel_l1",
            reference:
                "a one-bounce f64 path tracer over the scene's triangles, visibility on both \
                        legs (reference::bounce)"
                    .into(),
            details: serde_json::json!({
                "receivers": m.receivers.len(),
                "samples_per_receiver": traced_samples,
                "rel_uncertainty": t.rel_uncertainty,
                "brute_force_rel_l1": t.brute_rel_l1,
                "trace_ms": t.ms,
            }),
        });
    }
    let intro = format!(
        "The wall box (a {}x{} m white floor, a red wall {} m high and {} m wide, the sun {} degrees \
         up on the wall, {} lux at exposure 1, no ambient) at {}x{} from `{}`: the bounce irradiance \
         the gather and resolve leave at one pixel of each {stride}x{stride} block (the frame's \
         surfaces read back), against `reference::rsm`'s f64 brute force from every one of the {texels} \
         drawn texels of the same {}-texel map over {} m, read back ({brute_ms:.0} ms per measurement on \
         the CPU's cores). The error is the summed absolute difference over the summed \
         brute force (relative L1). The GPU reads `samples` texels per gathered pixel where the brute \
         force reads all {texels}; `wall ms` is the gather, blur and resolve passes alone, \
         submitted and waited for. `1/N`: gathered at 1/N of the resolution along each axis. Those \
         rows (`gather_rel_l1`) measure the gather, blur and upsample against the map they read. The \
         `default` and `occluded` rows (`indirect_rel_l1`) measure the bounce itself at the default \
         settings, against `reference::bounce`: {traced_samples} stratified cosine-distributed rays \
         a receiver over the scene's own triangles, the sun's light at the surface they meet found \
         with a shadow ray ({traced_ms:.0} ms on the CPU's cores); `occluded` adds a grey panel \
         1.2 m high 1 m in front of the wall, which hides part of the wall from the floor behind it \
         and shades the wall's foot. The details give each figure's uncertainty (the receivers' \
         standard errors over the traced sum) and the brute force's own error against the tracer: \
         what the map itself misses (no visibility on either leg).",
        2.0 * scene.floor_half_size,
        2.0 * scene.floor_half_size,
        scene.wall_height,
        2.0 * scene.wall_half_width,
        scene.sun_elevation_deg,
        bounce::SUN_LUX,
        bounce::SIZE.0,
        bounce::SIZE.1,
        bounce::CAMERA,
        defaults.resolution,
        defaults.extent_m,
    );
    Ok(Section {
        technique: "rsm",
        title: "Reflective shadow map: one bounce of the sun",
        intro,
        shares: "For the `gather_rel_l1` rows, the map: the brute force sums the GPU's own map texels \
            with the same flux, the same distance clamp and no visibility on either side, so those rows \
            measure the gather, blur and upsample only. For the `indirect_rel_l1` rows, the scene \
            alone (its triangles, albedos, the sun) and the Lambertian model: the path tracer has no \
            map, texels, clamp or sampling pattern, and has visibility on both legs.",
        rows,
        tables: Vec::new(),
    })
}
