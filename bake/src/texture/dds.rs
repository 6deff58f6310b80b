//! DDS sources (read with the `ddsfile` crate): block-compressed colour (BC1 / DXT1, BC3 / DXT5, BC7)
//! passes through untouched, mip levels kept, because re-encoding already lossy blocks only loses more;
//! uncompressed 8-bit RGBA / BGRA is decoded and then encoded like a PNG. Anything else (other block
//! formats, cube maps, arrays, volumes, sizes that are not whole 4x4 blocks) is refused by name.

use image::{DynamicImage, RgbaImage};

use super::{BcFormat, EncodedTexture, Limits, Mip, Role, TextureError};
use ddsfile::{Dds, DxgiFormat};

pub enum Contents {
    /// BC blocks to store as they are.
    Blocks(EncodedTexture),
    /// Texels to encode like any decoded image.
    Image(DynamicImage),
}

fn fail(problem: impl Into<String>) -> TextureError {
    TextureError::Dds(problem.into())
}

pub fn read(bytes: &[u8], role: Role, limits: &Limits) -> Result<Contents, TextureError> {
    let dds = Dds::read(bytes).map_err(|e| fail(format!("unreadable ({e})")))?;
    let (width, height) = (dds.get_width(), dds.get_height());
    if width == 0 || height == 0 || width > limits.max_width || height > limits.max_height {
        return Err(fail(format!(
            "{width}x{height} texels, outside 1..={}x{}",
            limits.max_width, limits.max_height
        )));
    }
    if dds.get_depth() > 1 || dds.get_num_array_layers() > 1 {
        return Err(fail(
            "cube maps, arrays and volumes are not textures of a material",
        ));
    }
    let format = dds.get_dxgi_format();
    let blocks = match format {
        Some(DxgiFormat::BC1_UNorm | DxgiFormat::BC1_UNorm_sRGB) => Some(BcFormat::Bc1Srgb),
        Some(DxgiFormat::BC3_UNorm | DxgiFormat::BC3_UNorm_sRGB) => Some(BcFormat::Bc3Srgb),
        Some(DxgiFormat::BC7_UNorm | DxgiFormat::BC7_UNorm_sRGB) => Some(BcFormat::Bc7Srgb),
        _ => None,
    };
    let data = dds
        .get_data(0)
        .map_err(|e| fail(format!("data cut short ({e})")))?;
    if let Some(bc) = blocks {
        if !matches!(role, Role::Albedo | Role::Emissive) {
            return Err(fail(format!(
                "{bc:?} blocks can only be a colour (albedo or emissive) texture here; give this {role:?} map as PNG"
            )));
        }
        return passthrough(bc, width, height, dds.get_num_mipmap_levels(), data)
            .map(Contents::Blocks);
    }
    let texels = u64::from(width) * u64::from(height) * 4;
    let image = match format {
        Some(DxgiFormat::R8G8B8A8_UNorm | DxgiFormat::R8G8B8A8_UNorm_sRGB) => {
            data.get(..texels as usize).map(<[u8]>::to_vec)
        }
        Some(DxgiFormat::B8G8R8A8_UNorm | DxgiFormat::B8G8R8A8_UNorm_sRGB) => {
            data.get(..texels as usize).map(|bgra| {
                bgra.chunks_exact(4)
                    .flat_map(|p| [p[2], p[1], p[0], p[3]])
                    .collect()
            })
        }
        other => {
            return Err(fail(format!(
                "format {other:?} is not supported (BC1, BC3, BC7 or 8-bit RGBA/BGRA)"
            )));
        }
    }
    .and_then(|rgba| RgbaImage::from_raw(width, height, rgba))
    .ok_or_else(|| fail("data cut short"))?;
    Ok(Contents::Image(DynamicImage::ImageRgba8(image)))
}

/// The file's levels as they are: level `i` is `max(1, size >> i)` texels, whole blocks, in order.
fn passthrough(
    format: BcFormat,
    width: u32,
    height: u32,
    levels: u32,
    data: &[u8],
) -> Result<EncodedTexture, TextureError> {
    if !width.is_multiple_of(4) || !height.is_multiple_of(4) {
        return Err(fail(format!(
            "{width}x{height} is not whole 4x4 blocks, which GPUs need for BC textures; re-export it"
        )));
    }
    let full_chain = 32 - width.max(height).leading_zeros();
    let mut mips = Vec::new();
    let mut offset = 0usize;
    for level in 0..levels.clamp(1, full_chain) {
        let (w, h) = ((width >> level).max(1), (height >> level).max(1));
        let length = (w.div_ceil(4) * h.div_ceil(4)) as usize * format.block_bytes();
        let blocks = data
            .get(offset..offset + length)
            .ok_or_else(|| fail(format!("mip {level} is cut short")))?;
        mips.push(Mip {
            width: w,
            height: h,
            data: blocks.to_vec(),
        });
        offset += length;
    }
    Ok(EncodedTexture {
        format,
        width,
        height,
        has_alpha: format != BcFormat::Bc1Srgb,
        mips,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use ddsfile::{AlphaMode, D3D10ResourceDimension, NewDxgiParams};

    /// A DDS of `format` with `levels` levels whose bytes count up, so every block is recognisable.
    pub fn dds_file(
        format: DxgiFormat,
        (width, height): (u32, u32),
        levels: u32,
    ) -> (Vec<u8>, Vec<u8>) {
        let mut dds = Dds::new_dxgi(NewDxgiParams {
            height,
            width,
            depth: None,
            format,
            mipmap_levels: Some(levels),
            array_layers: None,
            caps2: None,
            is_cubemap: false,
            resource_dimension: D3D10ResourceDimension::Texture2D,
            alpha_mode: AlphaMode::Straight,
        })
        .unwrap();
        for (i, b) in dds.data.iter_mut().enumerate() {
            *b = (i * 7 % 251) as u8;
        }
        let mut file = Vec::new();
        dds.write(&mut file).unwrap();
        (file, dds.data.clone())
    }

    #[test]
    fn bc1_passes_through_with_its_levels() {
        let (file, data) = dds_file(DxgiFormat::BC1_UNorm_sRGB, (64, 32), 4);
        let Contents::Blocks(t) = read(&file, Role::Albedo, &Limits::default()).unwrap() else {
            panic!("BC1 is kept")
        };
        assert_eq!(
            (t.format, t.width, t.height, t.mips.len()),
            (BcFormat::Bc1Srgb, 64, 32, 4)
        );
        let stored: Vec<u8> = t.mips.iter().flat_map(|m| m.data.clone()).collect();
        assert_eq!(stored, data, "byte-identical blocks");
        assert_eq!(t.mips[3].width, 8);
    }

    #[test]
    fn refusals_name_the_problem() {
        let (file, _) = dds_file(DxgiFormat::BC1_UNorm, (64, 64), 1);
        let e = read(&file, Role::Normal, &Limits::default())
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("colour") && e.contains("PNG"), "{e}");
        let (file, _) = dds_file(DxgiFormat::BC1_UNorm, (30, 30), 1);
        assert!(
            read(&file, Role::Albedo, &Limits::default())
                .err()
                .unwrap()
                .to_string()
                .contains("whole 4x4 blocks")
        );
        let (file, _) = dds_file(DxgiFormat::R32_Float, (8, 8), 1);
        assert!(
            read(&file, Role::Albedo, &Limits::default())
                .err()
                .unwrap()
                .to_string()
                .contains("not supported")
        );
        let (file, _) = dds_file(DxgiFormat::BC1_UNorm, (64, 64), 3);
        assert!(
            read(&file[..file.len() - 10], Role::Albedo, &Limits::default()).is_err(),
            "truncated"
        );
    }

    #[test]
    fn uncompressed_bgra_is_decoded() {
        let (file, data) = dds_file(DxgiFormat::B8G8R8A8_UNorm, (4, 4), 1);
        let Contents::Image(image) = read(&file, Role::Albedo, &Limits::default()).unwrap() else {
            panic!("decoded")
        };
        let rgba = image.to_rgba8();
        assert_eq!(&rgba.as_raw()[..4], &[data[2], data[1], data[0], data[3]]);
    }
}
