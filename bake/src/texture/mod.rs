//! Texture processing: PNG/JPEG bytes -> mip chain -> BC blocks, chosen by material role.
//!
//! Steps ([`process`]):
//! 1. **Filter space.** The image is widened to f32 RGBA (16-bit sources keep their precision) and
//!    mapped into the space where averaging texels is physically right: linear light for the colour
//!    roles (exact sRGB EOTF; alpha stays linear), unit vectors in [-1, 1] for normals, the raw channel
//!    for masks, the ORM layout (R = occlusion, G = roughness, B = metallic) for ORM and Unity
//!    metallic-smoothness maps (R = 1, G = 1 - A, B = R).
//! 2. **Mip chain** (`mips.rs`): every level is half the previous one (floor, at least 1) down to 1x1,
//!    filtered separably with exact area weights — a 2-tap box for even sizes and a 3-tap polyphase
//!    box for odd ones — so the mean is preserved. Normals are renormalised on every level.
//! 3. **Encode** (`encode.rs`): each level is quantised to 8 bits (sRGB OETF for the colour roles),
//!    padded to whole 4x4 blocks by replicating edge texels, and compressed with intel_tex_2.
//!
//! | role | format | channels stored |
//! |---|---|---|
//! | `Albedo` | BC7 sRGB | RGB + alpha (alpha settings only when some source alpha < 1) |
//! | `Emissive` | BC7 sRGB | RGB, opaque |
//! | `Normal` | BC5 | tangent-space X, Y in [0, 1]; the shader rebuilds Z |
//! | `Mask` | BC4 | one source channel |
//! | `Orm`, `MetallicSmoothness` | BC7 linear | occlusion, roughness, metallic, opaque |
//!
//! Parallelism: rayon over mip levels and over strips of 16 block rows (`STRIP_BLOCK_ROWS`)
//! within a level; mip filtering is parallel over rows. Every texel and block is computed by the
//! same code whatever the split and results are assembled in order, so the output bytes do not
//! depend on the thread count.
//!
//! Cost knobs: [`Quality`] picks the BC7 search (`Fast` = intel_tex_2 "very fast", `Release` =
//! "basic"); BC4 and BC5 have no settings. On FlightHelmet's 512^2 textures `Release` costs about 3x
//! `Fast` for +0.2 dB (albedo) to +1.5 dB (ORM) PSNR; the tests print the numbers. Decoding is
//! bounded by [`Limits`].
//!
//! Known limits: colour is not weighted by alpha when filtering (cut-out edges can pick up the colour
//! of transparent texels) and alpha-test coverage is not preserved down the chain; embedded gamma or
//! ICC profiles are ignored (colour textures are taken as sRGB); normal maps are taken as +Y
//! (OpenGL / glTF / Unity) with Z >= 0; values are clamped to [0, 1], so HDR emissive is lost (no
//! BC6H); peak working memory is about 32 bytes per source texel on top of the decoded image, and
//! `Limits` bounds only the decode.

mod dds;
mod decode;
mod encode;
mod mips;
#[cfg(test)]
mod tests;

pub use decode::decode;

use glam::{Vec3, Vec4};
use image::DynamicImage;
use rayon::prelude::*;

use mips::Level;

/// What a texture means to the material; decides the filter space and the BC format.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub enum Role {
    /// sRGB base colour, alpha kept.
    Albedo,
    /// sRGB emitted colour, opaque.
    Emissive,
    /// Tangent-space normal map, RGB = XYZ * 0.5 + 0.5.
    Normal,
    /// One channel of the source (0 = R .. 3 = A), stored as BC4.
    Mask { channel: u8 },
    /// Already packed R = occlusion, G = roughness, B = metallic (glTF's metallicRoughness uses G, B).
    Orm,
    /// Unity: R = metallic, A = smoothness; converted to the ORM layout.
    MetallicSmoothness,
}

/// BC7 encoder effort; BC4 and BC5 have no settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quality {
    /// intel_tex_2 "very fast" BC7 settings, for iteration.
    Fast,
    /// intel_tex_2 "basic" BC7 settings, for shipping packs.
    Release,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BcFormat {
    Bc7Srgb,
    Bc7Linear,
    Bc5,
    Bc4,
    /// Only passed through from DDS files (see `dds`), never encoded here.
    Bc1Srgb,
    Bc3Srgb,
}

impl BcFormat {
    /// Bytes per 4x4 block.
    pub fn block_bytes(self) -> usize {
        match self {
            BcFormat::Bc7Srgb | BcFormat::Bc7Linear | BcFormat::Bc5 | BcFormat::Bc3Srgb => 16,
            BcFormat::Bc4 | BcFormat::Bc1Srgb => 8,
        }
    }
}

/// Bounds on what [`decode`] accepts, so hostile files fail cleanly instead of exhausting memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    pub max_width: u32,
    pub max_height: u32,
    /// Bytes the decoder may allocate, the decoded image included.
    pub max_alloc: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_width: 16384,
            max_height: 16384,
            max_alloc: 1 << 30,
        }
    }
}

/// One mip level: BC blocks, row-major, `ceil(width / 4) * ceil(height / 4)` of them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mip {
    pub width: u32,
    pub height: u32,
    pub data: Vec<u8>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EncodedTexture {
    pub format: BcFormat,
    pub width: u32,
    pub height: u32,
    /// The stored alpha carries information (only `Albedo` whose source has some alpha < 1).
    pub has_alpha: bool,
    /// From `width` x `height` down: the full chain to 1x1 when encoded here, the file's own levels
    /// when a DDS passes through.
    pub mips: Vec<Mip>,
}

#[derive(thiserror::Error, Debug)]
pub enum TextureError {
    #[error("unsupported image format (expected PNG, JPEG or DDS)")]
    UnsupportedFormat,
    #[error("DDS: {0}")]
    Dds(String),
    #[error("{format} decode failed: {}", decode::detail(source))]
    Decode {
        format: &'static str,
        source: image::ImageError,
    },
    #[error("image is {width}x{height} pixels, larger than the {max_width}x{max_height} limit")]
    TooLarge {
        width: u32,
        height: u32,
        max_width: u32,
        max_height: u32,
    },
    #[error("{format} decode needs more than the {max_alloc}-byte memory limit")]
    MemoryLimit {
        format: &'static str,
        max_alloc: u64,
    },
    #[error("image is {width}x{height} pixels; a texture needs at least one")]
    Empty { width: u32, height: u32 },
    #[error("mask channel {0} does not exist (expected 0 to 3)")]
    MaskChannel(u8),
}

/// Decodes PNG or JPEG bytes and processes them for `role`.
pub fn encode_bytes(
    bytes: &[u8],
    role: Role,
    quality: Quality,
    limits: &Limits,
) -> Result<EncodedTexture, TextureError> {
    if bytes.starts_with(b"DDS ") {
        return match dds::read(bytes, role, limits)? {
            dds::Contents::Blocks(texture) => Ok(texture),
            dds::Contents::Image(image) => process(&image, role, quality),
        };
    }
    process(&decode(bytes, limits)?, role, quality)
}

/// Builds the mip chain of `image` for `role` and BC-encodes every level.
pub fn process(
    image: &DynamicImage,
    role: Role,
    quality: Quality,
) -> Result<EncodedTexture, TextureError> {
    let (width, height) = (image.width(), image.height());
    if width == 0 || height == 0 {
        return Err(TextureError::Empty { width, height });
    }
    if let Role::Mask { channel } = role
        && channel > 3
    {
        return Err(TextureError::MaskChannel(channel));
    }
    let level0 = mips::to_block_multiple(filter_space(image, role), role == Role::Normal);
    let (width, height) = (level0.width, level0.height);
    let has_alpha = role == Role::Albedo && level0.texels.par_iter().any(|t| t.w < 1.0);
    let format = match role {
        Role::Albedo | Role::Emissive => BcFormat::Bc7Srgb,
        Role::Normal => BcFormat::Bc5,
        Role::Mask { .. } => BcFormat::Bc4,
        Role::Orm | Role::MetallicSmoothness => BcFormat::Bc7Linear,
    };
    let bc7 = encode::bc7_settings(quality, has_alpha);
    let levels = mips::chain(level0, role == Role::Normal);
    let mips = levels
        .par_iter()
        .map(|level| Mip {
            width: level.width,
            height: level.height,
            data: encode::encode_level(level, format, &bc7),
        })
        .collect();
    Ok(EncodedTexture {
        format,
        width,
        height,
        has_alpha,
        mips,
    })
}

/// Level 0 in the role's filter space (see the module doc).
fn filter_space(image: &DynamicImage, role: Role) -> Level {
    let rgba = image.to_rgba32f();
    let texels = rgba
        .as_raw()
        .par_chunks_exact(4)
        .map(|p| {
            // Float sources may hold NaN or values outside [0, 1].
            let c = Vec4::from_slice(p).map(|v| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) });
            match role {
                Role::Albedo => srgb_to_linear(c.truncate()).extend(c.w),
                Role::Emissive => srgb_to_linear(c.truncate()).extend(1.0),
                Role::Normal => (c.truncate() * 2.0 - 1.0).normalize_or(Vec3::Z).extend(0.0),
                Role::Mask { channel } => Vec4::new(c[usize::from(channel)], 0.0, 0.0, 1.0),
                Role::Orm => c.truncate().extend(1.0),
                Role::MetallicSmoothness => Vec4::new(1.0, 1.0 - c.w, c.x, 1.0),
            }
        })
        .collect();
    Level {
        width: rgba.width(),
        height: rgba.height(),
        texels,
    }
}

/// The exact sRGB EOTF (IEC 61966-2-1), per channel.
fn srgb_to_linear(c: Vec3) -> Vec3 {
    c.map(|v| {
        if v <= 0.04045 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    })
}

/// The inverse of [`srgb_to_linear`].
fn linear_to_srgb(v: f32) -> f32 {
    if v <= 0.003_130_8 {
        v * 12.92
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// Decodes one mip to RGBA8, `width * height` texels, as a GPU samples it: BC5 gives (X, Y, 0, 255),
/// BC4 (R, 0, 0, 255). Missing blocks stay zero. Test-only while `bcdec_rs` is a dev-dependency.
#[cfg(test)]
pub fn decode_mip(format: BcFormat, mip: &Mip) -> Vec<u8> {
    let (width, height) = (mip.width as usize, mip.height as usize);
    let blocks_x = width.div_ceil(4);
    let mut rgba = vec![0u8; width * height * 4];
    for (i, block) in mip.data.chunks_exact(format.block_bytes()).enumerate() {
        let mut texels = [0u8; 64];
        match format {
            BcFormat::Bc7Srgb | BcFormat::Bc7Linear => bcdec_rs::bc7(block, &mut texels, 16),
            BcFormat::Bc1Srgb => bcdec_rs::bc1(block, &mut texels, 16),
            BcFormat::Bc3Srgb => bcdec_rs::bc3(block, &mut texels, 16),
            BcFormat::Bc5 => {
                let mut rg = [0u8; 32];
                bcdec_rs::bc5(block, &mut rg, 8, false);
                for (t, c) in texels.chunks_exact_mut(4).zip(rg.chunks_exact(2)) {
                    t.copy_from_slice(&[c[0], c[1], 0, 255]);
                }
            }
            BcFormat::Bc4 => {
                let mut r = [0u8; 16];
                bcdec_rs::bc4(block, &mut r, 4, false);
                for (t, &c) in texels.chunks_exact_mut(4).zip(&r) {
                    t.copy_from_slice(&[c, 0, 0, 255]);
                }
            }
        }
        let (bx, by) = (i % blocks_x * 4, i / blocks_x * 4);
        for (y, row) in texels.chunks_exact(16).enumerate() {
            let py = by + y;
            let columns = width.saturating_sub(bx).min(4);
            if py < height && columns > 0 {
                let start = (py * width + bx) * 4;
                rgba[start..start + columns * 4].copy_from_slice(&row[..columns * 4]);
            }
        }
    }
    rgba
}
