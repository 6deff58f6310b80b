//! PNG / JPEG decoding with bounded memory.

use std::error::Error as _;
use std::io::Cursor;

use image::{DynamicImage, ImageDecoder, ImageError, ImageFormat, ImageReader};

use super::{Limits, TextureError};

/// Decodes PNG or JPEG `bytes`, recognised by their magic bytes (file extensions lie).
///
/// The dimensions are checked against `limits` from the header before any pixel is decoded, and the
/// decoder's allocations (the output image included) are capped at `limits.max_alloc`, so
/// decompression bombs fail cleanly. 8- and 16-bit, grey, grey + alpha, RGB, RGBA and palette
/// images are accepted.
pub fn decode(bytes: &[u8], limits: &Limits) -> Result<DynamicImage, TextureError> {
    let (format, name) = if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        (ImageFormat::Png, "PNG")
    } else if bytes.starts_with(&[0xFF, 0xD8, 0xFF]) {
        (ImageFormat::Jpeg, "JPEG")
    } else {
        return Err(TextureError::UnsupportedFormat);
    };
    let fail = |source: ImageError| match source {
        ImageError::Limits(_) => TextureError::MemoryLimit {
            format: name,
            max_alloc: limits.max_alloc,
        },
        source => TextureError::Decode {
            format: name,
            source,
        },
    };

    let mut image_limits = image::Limits::default();
    image_limits.max_alloc = Some(limits.max_alloc);
    let mut reader = ImageReader::with_format(Cursor::new(bytes), format);
    reader.limits(image_limits.clone());
    let mut decoder = reader.into_decoder().map_err(fail)?;

    let (width, height) = decoder.dimensions();
    if width > limits.max_width || height > limits.max_height {
        return Err(TextureError::TooLarge {
            width,
            height,
            max_width: limits.max_width,
            max_height: limits.max_height,
        });
    }
    // The output buffer counts towards the budget, as in `ImageReader::decode`.
    image_limits.reserve(decoder.total_bytes()).map_err(fail)?;
    decoder.set_limits(image_limits).map_err(fail)?;
    DynamicImage::from_decoder(decoder).map_err(fail)
}

/// The decoder's own message ("invalid IHDR length"), without `image`'s "Format error decoding
/// Png:" prefix; the error already says which format it was.
pub(super) fn detail(error: &ImageError) -> String {
    match error {
        ImageError::Decoding(e) => e.source().map_or_else(|| e.to_string(), |s| s.to_string()),
        e => e.to_string(),
    }
}
