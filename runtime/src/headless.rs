//! Rendering without a window: into an sRGB texture, then read back (PNG, EXR, tests).

use crate::camera::Camera;
use crate::renderer::{FrameStats, Renderer};
use crate::{Gpu, capture};

/// The output format of headless frames (and of the golden images).
pub const OUTPUT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

pub struct Frame {
    pub width: u32,
    pub height: u32,
    /// Tonemapped, sRGB-encoded RGBA8, row-major.
    pub rgba8: Vec<u8>,
    /// Pre-exposed linear radiance before tonemapping, RGBA.
    pub hdr: Vec<[f32; 4]>,
    pub stats: FrameStats,
}

impl Frame {
    /// The first non-finite HDR value, as (x, y, channel).
    pub fn first_non_finite(&self) -> Option<(u32, u32, usize)> {
        self.hdr.iter().enumerate().find_map(|(i, px)| {
            let c = px.iter().position(|v| !v.is_finite())?;
            Some((i as u32 % self.width, i as u32 / self.width, c))
        })
    }
}

/// Renders `frames` frames from `camera` (the last is read back) at the renderer's size.
pub fn render(gpu: &Gpu, renderer: &mut Renderer, camera: &Camera, frames: u32) -> Frame {
    let (width, height) = renderer.size();
    let target = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("headless.output"),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: OUTPUT_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = target.create_view(&Default::default());
    let mut stats = FrameStats::default();
    for frame in 0..frames.max(1) {
        stats = renderer.render(gpu, camera, &view, frame + 1 == frames.max(1));
    }
    Frame { width, height, rgba8: capture::read_texture(gpu, &target, 4), hdr: capture::read_hdr(gpu, renderer.hdr()), stats }
}
