//! The frame's context: the targets the renderer owns and every technique draws into or reads, and
//! what a frame computes once from the camera and the lights before any technique records.

use glam::{Mat4, Vec3};

use crate::camera::Camera;
use crate::gpu::HDR_FORMAT;

/// The renderer's HDR target (pre-exposed radiance): lighting, the ocean, the sky and the clouds draw
/// into it and the tonemap reads it. It changes only with the frame's size, so switching a technique
/// on or off rebinds nothing that reads it.
pub struct HdrTarget {
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
}

impl HdrTarget {
    pub fn new(device: &wgpu::Device, size: (u32, u32)) -> Self {
        let texture = crate::gpu::texture_2d(
            device,
            "frame.hdr",
            size,
            HDR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::COPY_DST,
        );
        let view = texture.create_view(&Default::default());
        HdrTarget { texture, view }
    }
}

/// The frame's buffers a technique's groups bind: the `Frame` parameters (`frame_data::Frame`) and
/// the non-finite counters of the checking mode (`shaders/common/finite.wgsl`).
#[derive(Clone, Copy)]
pub struct FrameBuffers<'a> {
    pub uniform: &'a wgpu::Buffer,
    pub finite_counters: &'a wgpu::Buffer,
}

/// What a pass drawing over the lit frame draws into: the HDR target, depth-tested against the
/// G-buffer's depth.
#[derive(Clone, Copy)]
pub struct SceneTargets<'a> {
    pub hdr: &'a wgpu::TextureView,
    pub depth: &'a wgpu::TextureView,
}

/// The frame's first directional light.
#[derive(Clone, Copy, Debug)]
pub struct Sun {
    /// Unit vector toward the sun, world space.
    pub toward: Vec3,
    /// Illuminance on a surface facing it, lux (before exposure).
    pub illuminance: Vec3,
}

/// What one frame computes once, for every technique's `prepare`.
#[derive(Clone, Copy, Debug)]
pub struct FrameContext<'a> {
    pub camera: &'a Camera,
    /// Width over height of the frame.
    pub aspect: f32,
    /// Clip space from camera-relative world space (reversed depth, infinite far plane).
    pub clip_from_world: Mat4,
    /// Scale from nits to HDR-target values.
    pub exposure: f32,
    /// The first directional light (the sky's sun where there is a sky), `None` without one.
    pub sun: Option<Sun>,
}

impl FrameContext<'_> {
    /// The sun while it gives light: `None` when it is down or there is none, and then nothing casts
    /// or bounces.
    pub fn lit_sun(&self) -> Option<Sun> {
        self.sun.filter(|sun| sun.illuminance.max_element() > 0.0)
    }
}
