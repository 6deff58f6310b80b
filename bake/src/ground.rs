//! The terrain's ground layers (sand, grass, rock, snow): tiling textures bake makes for every
//! terrain, so the ground shows detail at every distance (`formats::pack::GroundLayers` has their
//! layout; the runtime blends them by height and slope, rock projected three ways on steep slopes).
//!
//! Each layer is a height field, a linear-light albedo and a roughness, all sums of periodic gradient
//! noise over [`SIZE`] texels (every octave's lattice divides the size, so the textures tile without a
//! seam), evaluated in f64 from an integer hash (only the sRGB encoding calls `powf`, whose last bit
//! may differ between math libraries; a different byte just misses the cache). Albedo is written
//! sRGB-encoded with the roughness in alpha; the normal comes from the height field's central
//! differences (wrapping), as a tangent-space normal map (x along the texture's u, y along v). Both go
//! through the ordinary texture path (mip chain in linear light, BC7 and BC5), as images made in
//! memory, so the bake cache keeps their encodings by content.
//!
//! | layer | albedo (linear) | roughness | relief |
//! |---|---|---|---|
//! | sand | warm beige with darker grains | 0.85 to 0.95 | wind ripples and grains |
//! | grass | greens with dry patches and soil | 0.75 to 0.9 | clumps |
//! | rock | grey with dark cracks and lichen | 0.55 to 0.8 | ridged, strong |
//! | snow | white, bluish in hollows | 0.35 to 0.55 | soft drifts |

use glam::DVec3;
use image::{ImageFormat, Rgb, RgbImage, Rgba, RgbaImage};

use crate::terrain::hash;

/// Texels along a layer texture's side.
pub const SIZE: u32 = 512;
/// The generator's version, in the key of a bake's record (`crate::record`): raise it whenever the
/// textures change, or a rebake of an unchanged scene keeps the old pack. (The textures' encodings are
/// cached by content and need no version.)
pub const VERSION: u32 = 1;

/// One ground layer, in the pack's order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layer {
    Sand,
    Grass,
    Rock,
    Snow,
}

/// The pack's order.
pub const LAYERS: [Layer; 4] = [Layer::Sand, Layer::Grass, Layer::Rock, Layer::Snow];

impl Layer {
    pub fn name(self) -> &'static str {
        match self {
            Layer::Sand => "sand",
            Layer::Grass => "grass",
            Layer::Rock => "rock",
            Layer::Snow => "snow",
        }
    }

    /// The layer's texel at (x, y): height (texels of relief), linear albedo, roughness.
    fn texel(self, x: u32, y: u32) -> (f64, DVec3, f64) {
        let (u, v) = (f64::from(x), f64::from(y));
        let seed = self as u32 * 1000;
        let n = |cells: u32, octaves: u32, k: u32| fbm(u, v, cells, octaves, seed + k);
        match self {
            Layer::Sand => {
                let warp = 0.6 * n(4, 2, 1);
                let ripple = (std::f64::consts::TAU * (12.0 * v / f64::from(SIZE) + warp)).sin();
                let grains = n(128, 2, 2);
                let patches = n(8, 3, 3);
                // Ripples fade in and out across the tile, so their rows do not march on for ever.
                let height = (0.4 + 0.8 * smooth(-0.5, 0.5, patches)) * ripple + 1.2 * grains;
                let light = DVec3::new(0.50, 0.42, 0.30);
                let dark = DVec3::new(0.33, 0.27, 0.19);
                let albedo =
                    light.lerp(dark, (0.35 + 0.5 * grains + 0.3 * patches).clamp(0.0, 1.0));
                (height, albedo, 0.9 + 0.05 * grains)
            }
            Layer::Grass => {
                let clumps = n(16, 4, 1);
                let dry = smooth(-0.1, 0.5, n(6, 3, 2));
                let soil = smooth(0.35, 0.7, n(24, 3, 3));
                let green = DVec3::new(0.05, 0.12, 0.025)
                    .lerp(DVec3::new(0.15, 0.25, 0.06), 0.5 + 0.5 * clumps);
                let albedo = green
                    .lerp(DVec3::new(0.22, 0.22, 0.08), 0.7 * dry)
                    .lerp(DVec3::new(0.13, 0.09, 0.05), soil);
                (4.0 * clumps, albedo, 0.82 + 0.08 * clumps)
            }
            Layer::Rock => {
                let cracks = 1.0 - n(12, 5, 1).abs();
                let cracks = cracks * cracks * cracks * cracks;
                let strata = n(4, 4, 2);
                let lichen = smooth(0.3, 0.6, n(20, 3, 3));
                let grey = DVec3::splat(0.20 + 0.07 * strata) + DVec3::new(0.01, 0.0, -0.01);
                let albedo = grey
                    .lerp(DVec3::new(0.07, 0.065, 0.06), 0.8 * (1.0 - cracks).powi(6))
                    .lerp(DVec3::new(0.20, 0.22, 0.11), 0.6 * lichen);
                (10.0 * cracks + 6.0 * strata, albedo, 0.68 + 0.12 * strata)
            }
            Layer::Snow => {
                let drifts = n(6, 5, 1);
                let hollow = smooth(-0.6, 0.2, -drifts);
                let albedo =
                    DVec3::new(0.86, 0.88, 0.92).lerp(DVec3::new(0.66, 0.73, 0.85), 0.5 * hollow);
                (3.0 * drifts, albedo, 0.45 + 0.1 * drifts)
            }
        }
    }

    /// Albedo (sRGB) with roughness in alpha, as a PNG.
    pub fn albedo_png(self) -> Vec<u8> {
        let image = RgbaImage::from_fn(SIZE, SIZE, |x, y| {
            let (_, albedo, roughness) = self.texel(x, y);
            let c = albedo.to_array().map(srgb_byte);
            Rgba([c[0], c[1], c[2], unit_byte(roughness)])
        });
        png(|bytes| image.write_to(bytes, ImageFormat::Png))
    }

    /// The tangent-space normal map, as a PNG.
    pub fn normal_png(self) -> Vec<u8> {
        let heights: Vec<f64> = (0..SIZE * SIZE)
            .map(|k| self.texel(k % SIZE, k / SIZE).0)
            .collect();
        let at = |x: i64, y: i64| {
            let wrap = |c: i64| c.rem_euclid(i64::from(SIZE)) as usize;
            heights[wrap(y) * SIZE as usize + wrap(x)]
        };
        let image = RgbImage::from_fn(SIZE, SIZE, |x, y| {
            let (x, y) = (i64::from(x), i64::from(y));
            let du = (at(x + 1, y) - at(x - 1, y)) / 2.0;
            let dv = (at(x, y + 1) - at(x, y - 1)) / 2.0;
            let n = DVec3::new(-du, -dv, 1.0).normalize();
            let c = (n * 0.5 + 0.5).to_array().map(unit_byte);
            Rgb(c)
        });
        png(|bytes| image.write_to(bytes, ImageFormat::Png))
    }
}

fn png(write: impl FnOnce(&mut std::io::Cursor<Vec<u8>>) -> image::ImageResult<()>) -> Vec<u8> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    write(&mut bytes).expect("encoding to memory cannot fail");
    bytes.into_inner()
}

fn unit_byte(v: f64) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Linear light to an sRGB-encoded byte (IEC 61966-2-1).
fn srgb_byte(v: f64) -> u8 {
    let v = v.clamp(0.0, 1.0);
    let encoded = match v <= 0.003_130_8 {
        true => 12.92 * v,
        false => 1.055 * v.powf(1.0 / 2.4) - 0.055,
    };
    unit_byte(encoded)
}

/// 0 at or below `lo`, 1 at or above `hi`, cubic between.
fn smooth(lo: f64, hi: f64, x: f64) -> f64 {
    let t = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Sixteen unit gradients, 22.5 degrees apart (cos and sin of k pi / 8, written out so no libm call
/// decides the bytes).
const GRADIENTS: [(f64, f64); 16] = {
    let (c1, s1) = (0.923_879_532_511_286_7, 0.382_683_432_365_089_8);
    let d = std::f64::consts::FRAC_1_SQRT_2;
    [
        (1.0, 0.0),
        (c1, s1),
        (d, d),
        (s1, c1),
        (0.0, 1.0),
        (-s1, c1),
        (-d, d),
        (-c1, s1),
        (-1.0, 0.0),
        (-c1, -s1),
        (-d, -d),
        (-s1, -c1),
        (0.0, -1.0),
        (s1, -c1),
        (d, -d),
        (c1, -s1),
    ]
};

/// Periodic gradient noise in about [-1, 1] at texel (u, v): `cells` lattice cells across [`SIZE`],
/// wrapping, with quintic fades.
fn noise(u: f64, v: f64, cells: u32, seed: u32) -> f64 {
    let scale = f64::from(cells) / f64::from(SIZE);
    let (x, y) = (u * scale, v * scale);
    let (ix, iy) = (x.floor(), y.floor());
    let (fx, fy) = (x - ix, y - iy);
    let corner = |dx: u32, dy: u32| {
        let cx = (ix as u32 + dx) % cells;
        let cy = (iy as u32 + dy) % cells;
        let (gx, gy) = GRADIENTS[(hash(i64::from(cx), i64::from(cy), seed) >> 28) as usize];
        gx * (fx - f64::from(dx)) + gy * (fy - f64::from(dy))
    };
    let fade = |t: f64| t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
    let (a, b) = (fade(fx), fade(fy));
    let top = corner(0, 0) + a * (corner(1, 0) - corner(0, 0));
    let bottom = corner(0, 1) + a * (corner(1, 1) - corner(0, 1));
    (top + b * (bottom - top)) * std::f64::consts::SQRT_2
}

/// `octaves` of [`noise`] from `cells` cells up, each twice the cells and half the amplitude, in
/// about [-1, 1].
fn fbm(u: f64, v: f64, cells: u32, octaves: u32, seed: u32) -> f64 {
    let (mut sum, mut total, mut amplitude) = (0.0, 0.0, 1.0);
    for octave in 0..octaves {
        sum += amplitude * noise(u, v, cells << octave, seed + octave);
        total += amplitude;
        amplitude *= 0.5;
    }
    sum / total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layers_tile_without_a_seam() {
        for layer in LAYERS {
            // The texel past the last column and row is the first one again: compare the jump across
            // the seam with the jumps inside.
            let step = |a: (u32, u32), b: (u32, u32)| {
                (layer.texel(a.0, a.1).0 - layer.texel(b.0, b.1).0).abs()
            };
            let mut seam: f64 = 0.0;
            let mut inside: f64 = 0.0;
            for k in 0..SIZE {
                seam = seam
                    .max(step((SIZE - 1, k), (0, k)))
                    .max(step((k, SIZE - 1), (k, 0)));
                inside = inside.max(step((SIZE / 2 - 1, k), (SIZE / 2, k)));
            }
            assert!(
                seam <= 1.5 * inside,
                "{}: seam {seam}, inside {inside}",
                layer.name()
            );
        }
    }

    #[test]
    fn noise_wraps_at_the_size() {
        for cells in [4, 16, 128] {
            for v in [0.0, 37.5, 300.25] {
                let a = noise(0.0, v, cells, 7);
                let b = noise(f64::from(SIZE), v, cells, 7);
                assert!((a - b).abs() < 1e-12, "{cells} cells: {a} vs {b}");
            }
        }
    }

    #[test]
    fn albedo_and_roughness_stay_in_range() {
        for layer in LAYERS {
            for (x, y) in [(0, 0), (100, 300), (511, 17), (256, 256)] {
                let (h, albedo, roughness) = layer.texel(x, y);
                assert!(h.is_finite());
                assert!(
                    albedo.min_element() >= 0.0 && albedo.max_element() <= 0.95,
                    "{albedo}"
                );
                assert!((0.3..=1.0).contains(&roughness), "{roughness}");
            }
        }
    }
}
