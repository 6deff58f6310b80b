//! Whole frames against a path tracer (issue 27; the report's `frame` section and
//! `tests/e2e/cycles.rs`): scenes built by script in Blender (`tools/blender/reference_scenes.py`),
//! exported as glTF with their lights and camera, and rendered by Cycles into linear EXRs
//! (`scripts/cycles-references.sh`; both committed under `src/report/cycles/SCENE/`). Our frame bakes the
//! same glTF, renders it from its camera at exposure 1 (the HDR target then holds nits) and is compared
//! with Cycles' radiance times 683 lm/W (Blender's watts are radiometric: a sun of 5 W/m2 is the
//! 3415 lx the exporter writes).
//!
//! The measure: the mean relative luminance error over the pixels the reference lights (luminance at
//! least [`LIT_FRACTION`] of its 99th percentile, the sun's glints included), leaving out edge
//! pixels (neither frame is anti-aliased, and a sub-pixel shift of a silhouette or a shadow's edge is not
//! a shading error): a pixel is an edge where its 3x3 neighbourhood in the reference spans more than
//! [`EDGE_RATIO`] in luminance. Also the mean of FLIP (LDR, both frames scaled alike, see [`flip_mean`])
//! over the whole frame.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use runtime::{Camera, Gpu, Pack, RenderSettings, Renderer, headless};

/// The frame measured (the references' size).
pub const SIZE: (u32, u32) = (256, 144);
/// Blender's watts to lumens (the glTF exporter's factor, and the photopic peak's).
pub const LUMENS_PER_WATT: f64 = 683.0;
/// Pixels darker than this fraction of the reference's brightest are not measured; the brightest is its
/// 99th-percentile luminance (the maximum is a glint of the sun's disk, tens of times brighter).
pub const LIT_FRACTION: f64 = 0.05;
/// A pixel whose reference 3x3 neighbourhood spans more than this luminance ratio is an edge.
pub const EDGE_RATIO: f64 = 1.5;

/// A reference scene: its folder under `src/report/cycles/`.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: String,
    pub dir: PathBuf,
}

/// The committed references, in the order the report lists them.
pub const SCENES: [&str; 5] = ["sun_direct", "sun_bounce", "room", "helmet", "ambient"];

/// The folder of the committed references.
pub fn references_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src/report/cycles")
}

impl Scene {
    pub fn named(name: &str) -> Scene {
        Scene {
            name: name.into(),
            dir: references_dir().join(name),
        }
    }

    /// What Cycles was run with (`meta.json`, written by the Blender script).
    pub fn meta(&self) -> Result<serde_json::Value> {
        let path = self.dir.join("meta.json");
        let text = std::fs::read_to_string(&path).with_context(|| path.display().to_string())?;
        serde_json::from_str(&text).with_context(|| path.display().to_string())
    }
}

/// A linear RGB image, row-major from the top.
#[derive(Clone, Debug)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<[f64; 3]>,
}

impl Image {
    /// Rec. 709 luminance of each pixel.
    pub fn luminance(&self) -> Vec<f64> {
        self.rgb.iter().map(|&c| luminance(c)).collect()
    }
}

fn luminance([r, g, b]: [f64; 3]) -> f64 {
    0.2126 * r + 0.7152 * g + 0.0722 * b
}

/// Reads an EXR (Cycles' linear output), in nits: its values times [`LUMENS_PER_WATT`].
pub fn read_reference(path: &Path) -> Result<Image> {
    let image = image::open(path)
        .with_context(|| format!("{}: not a readable EXR", path.display()))?
        .into_rgb32f();
    let rgb = image
        .pixels()
        .map(|p| p.0.map(|c| f64::from(c) * LUMENS_PER_WATT))
        .collect();
    Ok(Image {
        width: image.width(),
        height: image.height(),
        rgb,
    })
}

/// Our frame of a scene, with the time its frame took on the GPU.
pub struct Ours {
    pub image: Image,
    /// The frame's passes together, ms (NaN where the renderer did not time them).
    pub gpu_ms: f64,
    /// The frame's wall time, submission to read-back, ms.
    pub frame_ms: f64,
    pub bake_s: f64,
}

/// Bakes `scene`'s glTF into `scratch` with the ambient matching its world (none, or the world's
/// radiance in nits) and renders it from its camera at exposure 1, the bounce light on where the
/// reference follows a bounce.
pub fn render_ours(gpu: &Gpu, scene: &Scene, scratch: &Path) -> Result<Ours> {
    let meta = scene.meta()?;
    // The reference's uniform world radiance in Blender's units (W/(m2 sr)), 0 for a black world.
    let world_nits = meta["world_radiance"].as_f64().unwrap_or(0.0) * LUMENS_PER_WATT;
    let ambient = match world_nits > 0.0 {
        true => formats::ambient::AmbientChoice::Uniform([world_nits as f32; 3]),
        false => formats::ambient::AmbientChoice::None,
    };
    let pack_path = scratch.join(format!("{}.pack", scene.name));
    let options = bake::BakeOptions {
        quality: bake::Quality::Fast,
        ambient: Some(ambient),
        ..bake::BakeOptions::default()
    };
    let start = Instant::now();
    bake::bake(&scene.dir.join("scene.glb"), &pack_path, &options)
        .with_context(|| format!("baking the {} scene", scene.name))?;
    let bake_s = start.elapsed().as_secs_f64();
    let pack = Pack::open(&pack_path)?;
    let Some(camera) = pack.manifest().cameras.first() else {
        bail!("{}: the scene's glTF has no camera", scene.name);
    };
    let camera = Camera::named(&pack, &camera.name.clone()).map_err(anyhow::Error::msg)?;
    let mut settings = RenderSettings {
        exposure_ev100: RenderSettings::ev100_for_exposure(1.0),
        ..RenderSettings::default()
    };
    // The bounce light where the reference follows light past its first bounce.
    settings.rsm.enabled = meta["max_bounces"].as_u64().unwrap_or(0) > 0;
    settings.check_finite = true;
    let mut renderer = Renderer::new(gpu, &pack, settings, headless::OUTPUT_FORMAT, SIZE)?;
    // The second frame is timed: it sees the pipelines warm.
    headless::render(gpu, &mut renderer, &camera, 1);
    let start = Instant::now();
    let frame = headless::render(gpu, &mut renderer, &camera, 1);
    let frame_ms = start.elapsed().as_secs_f64() * 1e3;
    if let Some(problem) = frame.non_finite() {
        bail!("{}: our frame is not finite: {problem}", scene.name);
    }
    let rgb = frame
        .hdr
        .iter()
        .map(|p| [p[0], p[1], p[2]].map(f64::from))
        .collect();
    Ok(Ours {
        image: Image {
            width: frame.width,
            height: frame.height,
            rgb,
        },
        gpu_ms: match frame.stats.gpu_passes.is_empty() {
            true => f64::NAN,
            false => frame
                .stats
                .gpu_passes
                .iter()
                .map(|(_, ms)| f64::from(*ms))
                .sum(),
        },
        frame_ms,
        bake_s,
    })
}

/// Our frame against the reference.
#[derive(Clone, Copy, Debug)]
pub struct Comparison {
    /// Mean of |ours - reference| / reference luminance over the measured pixels.
    pub luminance_rel_mean: f64,
    /// Mean of (ours - reference) / reference: the sign says which is brighter.
    pub luminance_rel_bias: f64,
    /// Pixels measured (lit and not an edge), and edge pixels left out of the lit ones.
    pub measured: usize,
    pub edges: usize,
    /// Mean FLIP over the frame (0 identical, 1 most different).
    pub flip_mean: f64,
}

/// Compares `ours` with `reference` (same size, both in nits).
pub fn compare(ours: &Image, reference: &Image) -> Result<Comparison> {
    if (ours.width, ours.height) != (reference.width, reference.height) {
        bail!(
            "our frame is {}x{}, the reference {}x{}",
            ours.width,
            ours.height,
            reference.width,
            reference.height
        );
    }
    let (w, h) = (reference.width as usize, reference.height as usize);
    let lum_ref = reference.luminance();
    let lum_ours = ours.luminance();
    let threshold = LIT_FRACTION * percentile(&lum_ref, 0.99);
    let edge = |x: usize, y: usize| {
        let mut lo = f64::INFINITY;
        let mut hi: f64 = 0.0;
        for yy in y.saturating_sub(1)..(y + 2).min(h) {
            for xx in x.saturating_sub(1)..(x + 2).min(w) {
                let l = lum_ref[yy * w + xx];
                lo = lo.min(l);
                hi = hi.max(l);
            }
        }
        hi > EDGE_RATIO * lo
    };
    let (mut sum, mut bias, mut measured, mut edges) = (0.0, 0.0, 0usize, 0usize);
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            if lum_ref[i] < threshold {
                continue;
            }
            if edge(x, y) {
                edges += 1;
                continue;
            }
            let rel = (lum_ours[i] - lum_ref[i]) / lum_ref[i];
            sum += rel.abs();
            bias += rel;
            measured += 1;
        }
    }
    if measured == 0 {
        bail!("the reference lights no pixel away from an edge");
    }
    Ok(Comparison {
        luminance_rel_mean: sum / measured as f64,
        luminance_rel_bias: bias / measured as f64,
        measured,
        edges,
        flip_mean: flip_mean(ours, reference),
    })
}

/// The `q` quantile of `values` (nearest rank).
fn percentile(values: &[f64], q: f64) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted[((sorted.len() - 1) as f64 * q) as usize]
}

/// FLIP between the two frames made LDR alike: scaled so the reference's 99th-percentile luminance is
/// 1, clamped, sRGB-encoded.
pub fn flip_mean(ours: &Image, reference: &Image) -> f64 {
    let white = percentile(&reference.luminance(), 0.99).max(1e-9);
    let ldr = |image: &Image| -> Vec<u8> {
        image
            .rgb
            .iter()
            .flat_map(|c| c.map(|v| srgb_byte(v / white)))
            .collect()
    };
    let (w, h) = (reference.width, reference.height);
    let reference = nv_flip::FlipImageRgb8::with_data(w, h, &ldr(reference));
    let test = nv_flip::FlipImageRgb8::with_data(w, h, &ldr(ours));
    let error = nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let values = error.to_vec();
    values.iter().map(|&v| f64::from(v)).sum::<f64>() / values.len() as f64
}

/// Writes ours, the reference (both scaled as for FLIP) and the relative luminance error (black 0,
/// white 20% or more; the pixels left out blue) side by side as a PNG.
pub fn write_side_by_side(path: &Path, ours: &Image, reference: &Image) -> Result<()> {
    let (w, h) = (reference.width, reference.height);
    let white = percentile(&reference.luminance(), 0.99).max(1e-9);
    let lum_ref = reference.luminance();
    let lum_ours = ours.luminance();
    let threshold = LIT_FRACTION * percentile(&lum_ref, 0.99);
    let mut out = image::RgbImage::new(3 * w, h);
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            out.put_pixel(x, y, image::Rgb(ours.rgb[i].map(|v| srgb_byte(v / white))));
            out.put_pixel(
                w + x,
                y,
                image::Rgb(reference.rgb[i].map(|v| srgb_byte(v / white))),
            );
            let error = match lum_ref[i] < threshold {
                true => [0, 0, 96],
                false => {
                    let rel = ((lum_ours[i] - lum_ref[i]) / lum_ref[i]).abs() / 0.2;
                    [srgb_byte(rel); 3]
                }
            };
            out.put_pixel(2 * w + x, y, image::Rgb(error));
        }
    }
    out.save(path)
        .with_context(|| format!("writing {}", path.display()))
}

fn srgb_byte(linear: f64) -> u8 {
    let v = linear.clamp(0.0, 1.0);
    let encoded = match v <= 0.003_130_8 {
        true => 12.92 * v,
        false => 1.055 * v.powf(1.0 / 2.4) - 0.055,
    };
    (encoded * 255.0).round() as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(value: f64) -> Image {
        Image {
            width: 16,
            height: 8,
            rgb: vec![[value; 3]; 128],
        }
    }

    #[test]
    fn a_frame_brighter_by_a_tenth_is_ten_percent_off_and_edges_are_left_out() {
        let reference = flat(100.0);
        let ours = flat(110.0);
        let c = compare(&ours, &reference).unwrap();
        assert!((c.luminance_rel_mean - 0.1).abs() < 1e-12, "{c:?}");
        assert!((c.luminance_rel_bias - 0.1).abs() < 1e-12);
        assert_eq!((c.measured, c.edges), (128, 0));
        assert_eq!(compare(&reference, &reference).unwrap().flip_mean, 0.0);
        // A dark half: its pixels are not lit, the lit ones beside it are edges.
        let mut split = flat(100.0);
        for y in 0..8 {
            for x in 0..8 {
                split.rgb[y * 16 + x] = [1.0; 3];
            }
        }
        let c = compare(&split, &split).unwrap();
        assert_eq!((c.measured, c.edges), (56, 8), "{c:?}");
    }
}
