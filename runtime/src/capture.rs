//! Reading targets back to the CPU: the tonemapped frame as PNG, the HDR frame as EXR (linear,
//! pre-exposed radiance) and as floats for tests.

use std::path::Path;

/// Copies `texture` (mip 0) into a mappable buffer and returns its rows, tightly packed.
pub fn read_texture(gpu: &crate::Gpu, texture: &wgpu::Texture, bytes_per_texel: u32) -> Vec<u8> {
    let (width, height) = (texture.width(), texture.height());
    let row = width * bytes_per_texel;
    let padded = row.next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    let buffer = crate::gpu::readback_buffer(
        &gpu.device,
        "capture.readback",
        u64::from(padded) * u64::from(height),
    );
    let mut encoder = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("capture"),
        });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    let mapped = crate::gpu::submit_and_read(gpu, encoder, &buffer);
    let mut out = Vec::with_capacity((row * height) as usize);
    for y in 0..height as usize {
        out.extend_from_slice(&mapped[y * padded as usize..][..row as usize]);
    }
    out
}

/// An Rgba16Float texture as f32 RGBA.
pub fn read_hdr(gpu: &crate::Gpu, texture: &wgpu::Texture) -> Vec<[f32; 4]> {
    let bytes = read_texture(gpu, texture, 8);
    bytes
        .chunks_exact(8)
        .map(|t| {
            std::array::from_fn(|c| half::f16::from_le_bytes([t[c * 2], t[c * 2 + 1]]).to_f32())
        })
        .collect()
}

pub fn write_png(path: &Path, width: u32, height: u32, rgba8: &[u8]) -> image::ImageResult<()> {
    image::save_buffer(path, rgba8, width, height, image::ExtendedColorType::Rgba8)
}

pub fn write_exr(
    path: &Path,
    width: u32,
    height: u32,
    rgba: &[[f32; 4]],
) -> image::ImageResult<()> {
    let flat: Vec<f32> = rgba.iter().flatten().copied().collect();
    image::Rgba32FImage::from_raw(width, height, flat)
        .expect("the read-back holds width x height texels")
        .save(path)
}
