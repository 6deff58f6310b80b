//! What a frame shows: which of its pixels are sky (or cloud), ocean, terrain and grass, and how much
//! texture the terrain's pixels carry. The demo's tests and the gallery's figures use it.
//!
//! **Classes**, from the depth buffer and the passes that wrote it, over three renders of the same
//! view (the same frame count, so the ocean's waves are the same): the frame, the frame without grass
//! and the frame without terrain (nor grass); in this order,
//! - sky or cloud: nothing wrote depth (reversed Z 0);
//! - ocean: the frame's depth differs from the depth under the ocean's surface
//!   ([`runtime::ocean::Ocean::read_depth_under`]);
//! - grass: the frame's depth differs from the frame without grass;
//! - terrain: the depth without grass differs from the depth without terrain;
//! - anything else is a mesh.
//!
//! **Local contrast** of a terrain pixel: the standard deviation of the tonemapped frame's luma
//! (`0.2126 R' + 0.7152 G' + 0.0722 B'` of the sRGB-encoded values, in [0, 1]) over the terrain
//! pixels of its 5x5 window (at least [`MIN_WINDOW_PIXELS`] of them; pixels with fewer are left out).
//! A terrain pixel is *flat* below [`FLAT_CONTRAST`]: about one 8-bit step of luma either way, which
//! a smooth untextured slope under haze measures.

use anyhow::{Result, bail};
use runtime::{Camera, Gpu, Pack, RenderSettings, Renderer, Shot, headless};

/// Terrain pixels a 5x5 window needs for its local contrast to count.
pub const MIN_WINDOW_PIXELS: usize = 13;
/// Local contrast (luma standard deviation) below which a terrain pixel is flat.
pub const FLAT_CONTRAST: f64 = 0.005;

/// What drew a pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Class {
    Sky,
    Ocean,
    Grass,
    Terrain,
    Mesh,
}

/// One view's measures.
#[derive(Clone, Debug)]
pub struct Coverage {
    pub width: u32,
    pub height: u32,
    /// Per pixel, row-major.
    pub classes: Vec<Class>,
    /// Per pixel: the terrain pixel's local contrast, `None` for other pixels and thin windows.
    pub contrast: Vec<Option<f64>>,
}

impl Coverage {
    /// Share of the frame's pixels of `class`.
    pub fn share(&self, class: Class) -> f64 {
        let n = self.classes.iter().filter(|&&c| c == class).count();
        n as f64 / self.classes.len() as f64
    }

    /// Mean local contrast over the terrain pixels that have one (0 when none do).
    pub fn terrain_contrast(&self) -> f64 {
        let values: Vec<f64> = self.contrast.iter().flatten().copied().collect();
        match values.is_empty() {
            true => 0.0,
            false => values.iter().sum::<f64>() / values.len() as f64,
        }
    }

    /// Share of the frame's pixels that are flat terrain (local contrast below [`FLAT_CONTRAST`]).
    pub fn flat_terrain(&self) -> f64 {
        let flat = self
            .contrast
            .iter()
            .flatten()
            .filter(|&&c| c < FLAT_CONTRAST)
            .count();
        flat as f64 / self.classes.len() as f64
    }

    /// A one-line summary for logs and the report.
    pub fn summary(&self) -> String {
        format!(
            "sky {:.1}%, ocean {:.1}%, terrain {:.1}% (contrast {:.4}, flat {:.1}% of the frame), grass {:.1}%, meshes {:.1}%",
            100.0 * self.share(Class::Sky),
            100.0 * self.share(Class::Ocean),
            100.0 * self.share(Class::Terrain),
            self.terrain_contrast(),
            100.0 * self.flat_terrain(),
            100.0 * self.share(Class::Grass),
            100.0 * self.share(Class::Mesh),
        )
    }
}

/// Measures `camera`'s view of `pack` at `shot`'s time of day and exposure, at `size` after
/// `frames` frames, rendered with `settings` (their grass, then their terrain switched off for the
/// other renders).
pub fn measure<B: AsRef<[u8]>>(
    gpu: &Gpu,
    pack: &Pack<B>,
    settings: &RenderSettings,
    camera: &Camera,
    shot: Shot,
    size: (u32, u32),
    frames: u32,
) -> Result<Coverage> {
    if pack.manifest().terrain.is_none() {
        bail!("the pack has no terrain");
    }
    let format = headless::OUTPUT_FORMAT;
    let mut full = Renderer::new(gpu, pack, settings.clone(), format, size)?;
    full.set_shot(gpu, shot);
    let frame = headless::render_streamed(gpu, &mut full, pack, camera, frames)?;
    let depth = full.read_depth(gpu);
    let under_ocean = full.ocean.as_ref().map(|o| o.read_depth_under(gpu));
    drop(full);
    let mut without = settings.clone();
    let depth_without = |without: &RenderSettings| -> Result<Vec<f32>> {
        let mut renderer = Renderer::new(gpu, pack, without.clone(), format, size)?;
        renderer.set_shot(gpu, shot);
        headless::render_streamed(gpu, &mut renderer, pack, camera, frames)?;
        Ok(renderer.read_depth(gpu))
    };
    without.grass.enabled = false;
    let no_grass = depth_without(&without)?;
    without.terrain.enabled = false;
    let no_terrain = depth_without(&without)?;

    let classes: Vec<Class> = (0..depth.len())
        .map(|k| match () {
            _ if depth[k] == 0.0 => Class::Sky,
            _ if under_ocean
                .as_ref()
                .is_some_and(|under| under[k] != depth[k]) =>
            {
                Class::Ocean
            }
            _ if no_grass[k] != depth[k] => Class::Grass,
            _ if no_terrain[k] != no_grass[k] => Class::Terrain,
            _ => Class::Mesh,
        })
        .collect();
    let luma: Vec<f64> = frame
        .rgba8
        .chunks_exact(4)
        .map(|p| {
            (0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2])) / 255.0
        })
        .collect();
    let contrast = local_contrast(&luma, &classes, frame.width as usize, frame.height as usize);
    Ok(Coverage {
        width: frame.width,
        height: frame.height,
        classes,
        contrast,
    })
}

/// Each terrain pixel's luma standard deviation over the terrain pixels of its 5x5 window.
fn local_contrast(luma: &[f64], classes: &[Class], w: usize, h: usize) -> Vec<Option<f64>> {
    (0..w * h)
        .map(|k| {
            if classes[k] != Class::Terrain {
                return None;
            }
            let (x, y) = (k % w, k / w);
            let (mut n, mut sum, mut squares) = (0usize, 0.0, 0.0);
            for yy in y.saturating_sub(2)..(y + 3).min(h) {
                for xx in x.saturating_sub(2)..(x + 3).min(w) {
                    let i = yy * w + xx;
                    if classes[i] == Class::Terrain {
                        n += 1;
                        sum += luma[i];
                        squares += luma[i] * luma[i];
                    }
                }
            }
            (n >= MIN_WINDOW_PIXELS).then(|| {
                let mean = sum / n as f64;
                (squares / n as f64 - mean * mean).max(0.0).sqrt()
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flat_patch_has_no_contrast_and_a_checker_has_half() {
        let (w, h) = (8, 8);
        let classes = vec![Class::Terrain; w * h];
        let flat = local_contrast(&vec![0.4; w * h], &classes, w, h);
        assert!(flat.iter().flatten().all(|c| *c < 1e-6), "{flat:?}");
        // Windows clipped to 3, 4 or 5 pixels a side: those of 5x5, 5x4, 4x4 and 5x3 hold 13 or more.
        let (five, four, three) = (4, 2, 2);
        let counted = (five + four) * (five + four) + 2 * five * three;
        assert_eq!(flat.iter().flatten().count(), counted);
        let checker: Vec<f64> = (0..w * h).map(|k| ((k % w + k / w) % 2) as f64).collect();
        let contrast = local_contrast(&checker, &classes, w, h);
        // A full 5x5 window holds 12 of one and 13 of the other: sigma = sqrt(p (1 - p)).
        let full = contrast[3 * w + 3].unwrap();
        assert!(
            (full - (12.0f64 / 25.0 * 13.0 / 25.0).sqrt()).abs() < 1e-12,
            "{full}"
        );
        // Corners see 3x3 = 9 pixels, too few.
        assert_eq!(contrast[0], None);
        let sky = vec![Class::Sky; w * h];
        assert!(
            local_contrast(&checker, &sky, w, h)
                .iter()
                .all(Option::is_none)
        );
    }
}
