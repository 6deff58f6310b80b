//! Tonemapping: the pre-exposed HDR target to the output (an sRGB target, which encodes on write).
//! AgX by default (shaders/tonemap/tonemap.wgsl); `Clamp` for tests.

pub mod shader;

use crate::settings::Tonemapper;
use crate::shaders::Program;

pub struct Tonemap {
    layout: wgpu::BindGroupLayout,
    group: wgpu::BindGroup,
    uniform: wgpu::Buffer,
    pipeline: wgpu::RenderPipeline,
}

fn group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    uniform: &wgpu::Buffer,
    hdr: &wgpu::TextureView,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("tonemap"),
        layout,
        entries: &shader::TONEMAP.bind(&[
            uniform.as_entire_binding(),
            wgpu::BindingResource::TextureView(hdr),
        ]),
    })
}

impl Tonemap {
    pub fn new(
        gpu: &crate::Gpu,
        output_format: wgpu::TextureFormat,
        hdr: &wgpu::TextureView,
        tonemapper: Tonemapper,
    ) -> Self {
        let device = &gpu.device;
        let layout = shader::TONEMAP.create(device, wgpu::ShaderStages::FRAGMENT);
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("tonemap.uniform"),
            size: std::mem::size_of::<shader::Tonemap>() as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let operator = match tonemapper {
            Tonemapper::AgX => 0,
            Tonemapper::Clamp => 1,
        };
        gpu.queue.write_buffer(
            &uniform,
            0,
            bytemuck::bytes_of(&shader::Tonemap {
                mode: operator,
                _pad: [0; 3],
            }),
        );
        let pipeline =
            Program::tonemap().fullscreen_pipeline(device, &[&layout], "fs_tonemap", output_format);
        let group = group(device, &layout, &uniform, hdr);
        Tonemap {
            layout,
            group,
            uniform,
            pipeline,
        }
    }

    pub fn resize(&mut self, device: &wgpu::Device, hdr: &wgpu::TextureView) {
        self.group = group(device, &self.layout, &self.uniform, hdr);
    }

    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        output: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        crate::gpu::fullscreen_pass(
            encoder,
            "tonemap",
            output,
            (&self.pipeline, &self.group),
            timestamps,
        );
    }
}
