//! Anti-aliasing of single frames: FXAA (`shaders/antialias/fxaa.wgsl`) over the tonemapped frame.
//! With it on, the tonemap writes an sRGB texture of the frame's size, and this pass reads it and
//! writes the output. Temporal anti-aliasing is `crate::taa`, on the HDR target before bloom; this
//! one is for single frames (headless captures) and for TAA turned off.
//!
//! Made only when [`AntialiasSettings::enabled`].

pub mod shader;

use crate::Gpu;
use crate::shaders::Program;
use shader::{FXAA, Fxaa};

/// The format the tonemap writes for the anti-aliasing to read.
pub const INPUT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AntialiasSettings {
    pub enabled: bool,
    /// Luma contrast (of display-encoded colour) below which nothing is done, absolute and relative
    /// to the neighbourhood's brightest (FXAA 3.11's defaults: 0.0312 and 0.125).
    pub edge_min: f32,
    pub edge_threshold: f32,
    /// How much of the sub-pixel low-pass is used (0 to 1; FXAA 3.11's default 0.75).
    pub subpixel: f32,
}

impl Default for AntialiasSettings {
    fn default() -> Self {
        AntialiasSettings {
            enabled: true,
            edge_min: 0.0312,
            edge_threshold: 0.125,
            subpixel: 0.75,
        }
    }
}

pub struct Antialias {
    settings: AntialiasSettings,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    uniform: wgpu::Buffer,
    pipeline: wgpu::RenderPipeline,
    group: wgpu::BindGroup,
    /// What the tonemap writes.
    pub input: wgpu::TextureView,
}

impl Antialias {
    pub fn new(
        gpu: &Gpu,
        settings: AntialiasSettings,
        output_format: wgpu::TextureFormat,
        size: (u32, u32),
    ) -> Self {
        let device = &gpu.device;
        let layout = FXAA.create(device, wgpu::ShaderStages::FRAGMENT);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("antialias"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let uniform = crate::gpu::buffer(
            device,
            "antialias.uniform",
            std::mem::size_of::<Fxaa>() as u64,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        );
        let pipeline =
            Program::fxaa().fullscreen_pipeline(device, &[&layout], "fs_fxaa", output_format);
        let (input, group) = Self::targets(gpu, &settings, &layout, &sampler, &uniform, size);
        Antialias {
            settings,
            layout,
            sampler,
            uniform,
            pipeline,
            group,
            input,
        }
    }

    fn targets(
        gpu: &Gpu,
        settings: &AntialiasSettings,
        layout: &wgpu::BindGroupLayout,
        sampler: &wgpu::Sampler,
        uniform: &wgpu::Buffer,
        size: (u32, u32),
    ) -> (wgpu::TextureView, wgpu::BindGroup) {
        let input = crate::gpu::texture_2d(
            &gpu.device,
            "antialias.input",
            size,
            INPUT_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        )
        .create_view(&Default::default());
        gpu.queue.write_buffer(
            uniform,
            0,
            bytemuck::bytes_of(&Fxaa {
                texel: [1.0 / size.0 as f32, 1.0 / size.1 as f32],
                edge_min: settings.edge_min.max(0.0),
                edge_threshold: settings.edge_threshold.max(0.0),
                subpixel: settings.subpixel.clamp(0.0, 1.0),
                ..Default::default()
            }),
        );
        let group = FXAA.bind_group(
            &gpu.device,
            layout,
            &[
                uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(&input),
                wgpu::BindingResource::Sampler(sampler),
            ],
        );
        (input, group)
    }

    pub fn settings(&self) -> &AntialiasSettings {
        &self.settings
    }

    pub fn resize(&mut self, gpu: &Gpu, size: (u32, u32)) {
        (self.input, self.group) = Self::targets(
            gpu,
            &self.settings,
            &self.layout,
            &self.sampler,
            &self.uniform,
            size,
        );
    }

    /// FXAA from [`Antialias::input`] into `output`.
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        output: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        crate::gpu::fullscreen_pass(
            encoder,
            "antialias.fxaa",
            output,
            (&self.pipeline, &self.group),
            timestamps,
        );
    }
}
