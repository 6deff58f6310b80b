//! Quantisation to 8 bits and BC encoding of one level with intel_tex_2.

use glam::Vec4;
use intel_tex_2::{RSurface, RgSurface, RgbaSurface, bc4, bc5, bc7};
use rayon::prelude::*;

use super::mips::Level;
use super::{BcFormat, Quality, linear_to_srgb};

/// Block rows per rayon task (64 texel rows): large enough to amortise the task, small enough that
/// a 256x256 level still splits into 4 tasks.
pub(super) const STRIP_BLOCK_ROWS: u32 = 16;

/// BC7 settings for `quality`; the alpha variants spend bits on alpha, wasted on opaque textures.
pub(super) fn bc7_settings(quality: Quality, has_alpha: bool) -> bc7::EncodeSettings {
    match (quality, has_alpha) {
        (Quality::Fast, false) => bc7::opaque_very_fast_settings(),
        (Quality::Fast, true) => bc7::alpha_very_fast_settings(),
        (Quality::Release, false) => bc7::opaque_basic_settings(),
        (Quality::Release, true) => bc7::alpha_basic_settings(),
    }
}

/// BC blocks of `level`, row-major; `bc7` is ignored by BC4 and BC5, which have no settings.
pub(super) fn encode_level(level: &Level, format: BcFormat, bc7: &bc7::EncodeSettings) -> Vec<u8> {
    let blocks_x = level.width.div_ceil(4);
    let blocks_y = level.height.div_ceil(4);
    let strips: Vec<Vec<u8>> = (0..blocks_y.div_ceil(STRIP_BLOCK_ROWS))
        .into_par_iter()
        .map(|strip| {
            let first_row = strip * STRIP_BLOCK_ROWS;
            let block_rows = (blocks_y - first_row).min(STRIP_BLOCK_ROWS);
            let (width, height) = (blocks_x * 4, block_rows * 4);
            // The kernels only read whole blocks: replicate the last column and row into the
            // padding so the edge blocks fit the real texels, not zeros.
            let mut texels = Vec::with_capacity((width * height) as usize * texel_bytes(format));
            for y in first_row * 4..first_row * 4 + height {
                let row = level.row(y.min(level.height - 1));
                for x in 0..width {
                    pack(format, row[x.min(level.width - 1) as usize], &mut texels);
                }
            }
            let mut blocks = vec![0; (blocks_x * block_rows) as usize * format.block_bytes()];
            let data = &texels;
            match format {
                BcFormat::Bc7Srgb | BcFormat::Bc7Linear => {
                    let stride = width * 4;
                    let surface = RgbaSurface {
                        data,
                        width,
                        height,
                        stride,
                    };
                    bc7::compress_blocks_into(bc7, &surface, &mut blocks);
                }
                BcFormat::Bc5 => {
                    let stride = width * 2;
                    bc5::compress_blocks_into(
                        &RgSurface {
                            data,
                            width,
                            height,
                            stride,
                        },
                        &mut blocks,
                    );
                }
                BcFormat::Bc4 => {
                    let stride = width;
                    bc4::compress_blocks_into(
                        &RSurface {
                            data,
                            width,
                            height,
                            stride,
                        },
                        &mut blocks,
                    );
                }
                BcFormat::Bc1Srgb | BcFormat::Bc3Srgb => unreachable!("{}", PASSED_THROUGH),
            }
            blocks
        })
        .collect();
    strips.concat()
}

/// `process` picks only the formats it encodes; BC1 and BC3 come from DDS files as they are.
const PASSED_THROUGH: &str = "BC1 and BC3 are passed through from DDS, never encoded";

fn texel_bytes(format: BcFormat) -> usize {
    match format {
        BcFormat::Bc7Srgb | BcFormat::Bc7Linear => 4,
        BcFormat::Bc5 => 2,
        BcFormat::Bc4 => 1,
        BcFormat::Bc1Srgb | BcFormat::Bc3Srgb => unreachable!("{}", PASSED_THROUGH),
    }
}

/// Appends one filter-space texel as the 8-bit texel the kernel expects.
fn pack(format: BcFormat, t: Vec4, out: &mut Vec<u8>) {
    match format {
        BcFormat::Bc7Srgb => out.extend([
            unorm8(linear_to_srgb(t.x)),
            unorm8(linear_to_srgb(t.y)),
            unorm8(linear_to_srgb(t.z)),
            unorm8(t.w),
        ]),
        BcFormat::Bc7Linear => out.extend(t.to_array().map(unorm8)),
        BcFormat::Bc5 => out.extend([unorm8(t.x * 0.5 + 0.5), unorm8(t.y * 0.5 + 0.5)]),
        BcFormat::Bc4 => out.push(unorm8(t.x)),
        BcFormat::Bc1Srgb | BcFormat::Bc3Srgb => unreachable!("{}", PASSED_THROUGH),
    }
}

fn unorm8(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}
