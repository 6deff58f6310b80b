//! Mip chain construction in filter space.
//!
//! Each level is `max(1, floor(size / 2))` of the previous one per axis, and the filter is separable
//! with weights equal to the area of each source texel under the destination texel's footprint:
//! - even size: the 2-tap box (1/2, 1/2);
//! - odd size N = 2n + 1 -> n: the 3-tap polyphase box of destination texel i,
//!   ((n - i) / N, n / N, (i + 1) / N), whose footprint is N / n source texels wide; every source
//!   texel then contributes n / N in total, so no row or column is dropped or counted twice and the
//!   mean is preserved (a plain 2x2 box would skip the last row/column and shift the image);
//! - size 1 stays 1 (the other axis keeps shrinking).

use glam::{Vec3, Vec4};
use rayon::prelude::*;

/// One level in filter space, row-major.
pub(super) struct Level {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<Vec4>,
}

impl Level {
    pub fn row(&self, y: u32) -> &[Vec4] {
        let w = self.width as usize;
        &self.texels[y as usize * w..][..w]
    }
}

/// `level` resampled up to whole 4x4 blocks, bilinearly with texel centres aligned: WebGPU requires the
/// base size of a BC texture to be a multiple of the block size. Texture coordinates address the whole
/// image either way, so the content keeps its mapping; sizes that already fit are returned as they are.
pub(super) fn to_block_multiple(level: Level, renormalise: bool) -> Level {
    let (width, height) = (
        level.width.next_multiple_of(4),
        level.height.next_multiple_of(4),
    );
    if (width, height) == (level.width, level.height) {
        return level;
    }
    // Source position of a destination texel centre, and its two bilinear taps.
    let taps = |dst: u32, dst_size: u32, src_size: u32| -> (u32, u32, f32) {
        let x = ((dst as f32 + 0.5) * src_size as f32 / dst_size as f32 - 0.5)
            .clamp(0.0, (src_size - 1) as f32);
        let x0 = x.floor() as u32;
        (x0, (x0 + 1).min(src_size - 1), x - x0 as f32)
    };
    let mut texels = vec![Vec4::ZERO; width as usize * height as usize];
    texels
        .par_chunks_mut(width as usize)
        .enumerate()
        .for_each(|(y, row)| {
            let (y0, y1, fy) = taps(y as u32, height, level.height);
            let (row0, row1) = (level.row(y0), level.row(y1));
            for (x, out) in row.iter_mut().enumerate() {
                let (x0, x1, fx) = taps(x as u32, width, level.width);
                let top = row0[x0 as usize].lerp(row0[x1 as usize], fx);
                let bottom = row1[x0 as usize].lerp(row1[x1 as usize], fx);
                *out = filtered(top.lerp(bottom, fy), renormalise);
            }
        });
    Level {
        width,
        height,
        texels,
    }
}

/// A filtered texel, its XYZ made unit length again for normal maps (opposite vectors can cancel: the
/// flat normal then).
fn filtered(sum: Vec4, renormalise: bool) -> Vec4 {
    match renormalise {
        true => sum.truncate().normalize_or(Vec3::Z).extend(0.0),
        false => sum,
    }
}

/// The full chain from `level0` down to 1x1; `renormalise` keeps XYZ unit length (normal maps).
pub(super) fn chain(level0: Level, renormalise: bool) -> Vec<Level> {
    let mut levels = vec![level0];
    while let Some(last) = levels.last().filter(|l| l.width > 1 || l.height > 1) {
        let next = downsample(last, renormalise);
        levels.push(next);
    }
    levels
}

pub(super) fn downsample(src: &Level, renormalise: bool) -> Level {
    let (width, height) = ((src.width / 2).max(1), (src.height / 2).max(1));
    let taps_x = taps(src.width, width);
    let taps_y = taps(src.height, height);
    let mut texels = vec![Vec4::ZERO; width as usize * height as usize];
    texels
        .par_chunks_mut(width as usize)
        .zip(&taps_y)
        .for_each(|(row, taps_y)| {
            for (out, taps_x) in row.iter_mut().zip(&taps_x) {
                let mut sum = Vec4::ZERO;
                for &(y, wy) in taps_y {
                    let src_row = src.row(y);
                    let mut line = Vec4::ZERO;
                    for &(x, wx) in taps_x {
                        line += src_row[x as usize] * wx;
                    }
                    sum += line * wy;
                }
                *out = filtered(sum, renormalise);
            }
        });
    Level {
        width,
        height,
        texels,
    }
}

/// (source index, weight) pairs for each of the `dst` texels along an axis of `src` texels.
fn taps(src: u32, dst: u32) -> Vec<Vec<(u32, f32)>> {
    (0..dst)
        .map(|i| match src {
            1 => vec![(0, 1.0)],
            _ if src.is_multiple_of(2) => vec![(2 * i, 0.5), (2 * i + 1, 0.5)],
            _ => {
                let (n, size) = (dst as f32, src as f32);
                vec![
                    (2 * i, (n - i as f32) / size),
                    (2 * i + 1, n / size),
                    (2 * i + 2, (i as f32 + 1.0) / size),
                ]
            }
        })
        .collect()
}
