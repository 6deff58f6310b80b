//! Bloom: the light a lens and an eye scatter around what is bright (the sun's disk, glints on the
//! water, lamps), energy-conserving, after Jimenez 2014 (`shaders/bloom/chain.wgsl`, `composite.wgsl`):
//!
//! ```text
//! HDR -> downsample -> level 0 (1/2) -> ... -> level n-1 (1/2^n)
//!   level n-2 += upsample(level n-1) ... level 0 += upsample(level 1)
//!   display = HDR * (1 - strength) + upsample(level 0) / n * strength
//! ```
//!
//! It reads the pre-exposed HDR target, so it scales with the exposure, and writes the display's
//! HDR target, which auto exposure's histogram and the tonemap read; the HDR target itself stays the
//! scene's radiance (what the techniques' checks read). Each filter's weights sum to one, so the
//! frame's total is kept (`report` section `bloom`, row `energy_rel`).
//! Created only when [`BloomSettings::enabled`]; every pass's parameters are fixed at creation (and on
//! resize), so a frame writes nothing to the GPU for it.

pub mod shader;

use crate::Gpu;
use crate::gpu::HDR_FORMAT;
use crate::shaders::Program;
use shader::{BLOOM, BLOOM_COMPOSITE, BloomPass};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BloomSettings {
    pub enabled: bool,
    /// How much of the frame is replaced by its blurred copy (0 to 1).
    pub strength: f32,
    /// Levels of the chain, each half the size of the one above (fewer where the frame is small:
    /// the last level keeps at least 2 texels a side). Six at 1280x720: the widest spread reaches
    /// about a tenth of the frame.
    pub levels: u32,
    /// The upsample's tent radius, in texels of the level read.
    pub radius: f32,
}

impl Default for BloomSettings {
    fn default() -> Self {
        BloomSettings {
            enabled: true,
            strength: 0.04,
            levels: 6,
            radius: 1.0,
        }
    }
}

/// The sizes of the chain's levels for a frame of `size`: halves, rounded up, while both sides keep
/// 2 texels, `levels` at most (none for a frame with a side under 3 texels).
pub fn level_sizes(size: (u32, u32), levels: u32) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    let mut s = size;
    while (out.len() as u32) < levels {
        s = (s.0.div_ceil(2), s.1.div_ceil(2));
        if s.0 < 2 || s.1 < 2 {
            break;
        }
        out.push(s);
    }
    out
}

struct Level {
    view: wgpu::TextureView,
    size: (u32, u32),
}

/// One full-screen pass: what it reads (its group) and the view it writes.
struct Step {
    group: wgpu::BindGroup,
    target: usize,
}

pub struct Bloom {
    settings: BloomSettings,
    layout: wgpu::BindGroupLayout,
    composite_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    downsample: wgpu::RenderPipeline,
    upsample: wgpu::RenderPipeline,
    composite: wgpu::RenderPipeline,
    levels: Vec<Level>,
    /// The downsamples, level 0 first (from the HDR target).
    down: Vec<Step>,
    /// The upsamples, the smallest level's first; the composite's group last.
    up: Vec<Step>,
    /// The display's HDR target: what the tonemap reads.
    pub display: crate::frame::HdrTarget,
    /// Kept alive for the groups.
    _params: Vec<wgpu::Buffer>,
}

impl Bloom {
    pub fn new(
        gpu: &Gpu,
        settings: BloomSettings,
        hdr: &wgpu::TextureView,
        size: (u32, u32),
    ) -> Self {
        let device = &gpu.device;
        let layout = BLOOM.create(device, wgpu::ShaderStages::FRAGMENT);
        let composite_layout = BLOOM_COMPOSITE.create(device, wgpu::ShaderStages::FRAGMENT);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("bloom"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let program = Program::bloom();
        let add = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent::REPLACE,
        };
        let downsample =
            program.fullscreen_pipeline(device, &[&layout], "fs_downsample", HDR_FORMAT);
        let upsample = program.fullscreen_pipeline_blended(
            device,
            &[&layout],
            "fs_upsample",
            HDR_FORMAT,
            Some(add),
        );
        let composite = Program::bloom_composite().fullscreen_pipeline(
            device,
            &[&composite_layout],
            "fs_composite",
            HDR_FORMAT,
        );
        let mut bloom = Bloom {
            settings,
            layout,
            composite_layout,
            sampler,
            downsample,
            upsample,
            composite,
            levels: Vec::new(),
            down: Vec::new(),
            up: Vec::new(),
            display: crate::frame::HdrTarget::new(device, size),
            _params: Vec::new(),
        };
        bloom.resize(device, hdr, size);
        bloom
    }

    pub fn settings(&self) -> &BloomSettings {
        &self.settings
    }

    /// The chain's levels for a frame of `size` reading `hdr`.
    pub fn resize(&mut self, device: &wgpu::Device, hdr: &wgpu::TextureView, size: (u32, u32)) {
        self.display = crate::frame::HdrTarget::new(device, size);
        self.levels = level_sizes(size, self.settings.levels)
            .into_iter()
            .enumerate()
            .map(|(i, size)| {
                let texture = crate::gpu::texture_2d(
                    device,
                    &format!("bloom.level{i}"),
                    size,
                    HDR_FORMAT,
                    wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
                );
                Level {
                    view: texture.create_view(&Default::default()),
                    size,
                }
            })
            .collect();
        let texel = |(w, h): (u32, u32)| [1.0 / w as f32, 1.0 / h as f32];
        let mut params = Vec::new();
        let strength = self.settings.strength.clamp(0.0, 1.0);
        let mut step = |source: &wgpu::TextureView, source_size, target_size, target| {
            let composite = target == usize::MAX;
            let data = BloomPass {
                source_texel: texel(source_size),
                target_texel: texel(target_size),
                radius: self.settings.radius,
                scale: match composite {
                    true => strength / self.levels.len() as f32,
                    false => 1.0,
                },
                keep: 1.0 - strength,
                ..Default::default()
            };
            let buffer = wgpu::util::DeviceExt::create_buffer_init(
                device,
                &wgpu::util::BufferInitDescriptor {
                    label: Some("bloom.pass"),
                    contents: bytemuck::bytes_of(&data),
                    usage: wgpu::BufferUsages::STORAGE,
                },
            );
            let mut resources = vec![
                buffer.as_entire_binding(),
                wgpu::BindingResource::TextureView(source),
                wgpu::BindingResource::Sampler(&self.sampler),
            ];
            let (layout, group) = match composite {
                true => {
                    resources.push(wgpu::BindingResource::TextureView(hdr));
                    (&self.composite_layout, &BLOOM_COMPOSITE)
                }
                false => (&self.layout, &BLOOM),
            };
            let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(group.label),
                layout,
                entries: &group.bind(&resources),
            });
            params.push(buffer);
            Step { group, target }
        };
        let n = self.levels.len();
        let mut down = Vec::new();
        for i in 0..n {
            let (source, source_size) = match i {
                0 => (hdr, size),
                _ => (&self.levels[i - 1].view, self.levels[i - 1].size),
            };
            down.push(step(source, source_size, self.levels[i].size, i));
        }
        let mut up = Vec::new();
        for i in (1..n).rev() {
            let source = &self.levels[i];
            up.push(step(
                &source.view,
                source.size,
                self.levels[i - 1].size,
                i - 1,
            ));
        }
        if let Some(top) = self.levels.first() {
            // The composite writes the display's target (`usize::MAX`: no level).
            up.push(step(&top.view, top.size, size, usize::MAX));
        }
        self.down = down;
        self.up = up;
        self._params = params;
    }

    /// Records the chain and its composite into [`Bloom::display`]. A frame too small for a level
    /// (a side under 3 texels) has no chain: it is copied as it is.
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        hdr: &wgpu::Texture,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let Some((composite, up)) = self.up.split_last() else {
            encoder.copy_texture_to_texture(
                hdr.as_image_copy(),
                self.display.texture.as_image_copy(),
                hdr.size(),
            );
            return;
        };
        let mut timestamps = timestamps;
        let steps = self
            .down
            .iter()
            .map(|s| (s, &self.downsample, wgpu::LoadOp::Clear(wgpu::Color::BLACK)))
            .chain(up.iter().map(|s| (s, &self.upsample, wgpu::LoadOp::Load)));
        for (step, pipeline, load) in steps {
            self.pass(
                encoder,
                &self.levels[step.target].view,
                load,
                pipeline,
                step,
                None,
            );
        }
        // One pass timed: the composite, which is most of it at full resolution (on a GPU with
        // timestamps the others are a fraction of it).
        self.pass(
            encoder,
            &self.display.view,
            wgpu::LoadOp::Clear(wgpu::Color::BLACK),
            &self.composite,
            composite,
            timestamps.take(),
        );
    }

    fn pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        load: wgpu::LoadOp<wgpu::Color>,
        pipeline: &wgpu::RenderPipeline,
        step: &Step,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("bloom"),
            color_attachments: &[Some(crate::gpu::attachment(target, load))],
            depth_stencil_attachment: None,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &step.group, &[]);
        pass.draw(0..3, 0..1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_halve_rounding_up_and_stop_at_two_texels() {
        assert_eq!(
            level_sizes((256, 144), 6),
            [(128, 72), (64, 36), (32, 18), (16, 9), (8, 5), (4, 3)]
        );
        assert_eq!(level_sizes((256, 144), 2), [(128, 72), (64, 36)]);
        assert_eq!(level_sizes((5, 3), 6), [(3, 2)]);
        assert_eq!(level_sizes((3, 3), 6), [(2, 2)]);
        assert!(level_sizes((3, 2), 6).is_empty());
    }
}
