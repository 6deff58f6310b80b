//! The sky in the frame: after the deferred pass, the sky-view LUT, the sun's disk and the star map
//! (the pack's skybox as a cube, turned to the time of day by [`SkyPass::set_stars`]: the uniform's
//! `stars_from_world`, see `formats::time_of_day`) fill the pixels no surface covers, and the aerial-perspective volume
//! (a froxel grid of in-scattered light and transmittance) lies over the surfaces; a one-thread
//! compute pass turns the sky (and the ground below the horizon) into the spherical harmonics of the
//! ambient radiance the lighting uses (copied into the frame uniform's `ambient`), so the sky lights
//! the scene.

use formats::atmosphere::Atmosphere;
use formats::pack::Pack;

use super::{SkyLuts, SkySettings, SkyView};
use crate::Gpu;
use crate::frame::FrameBuffers;
use crate::shaders::Program;

pub struct SkyPass {
    pub luts: SkyLuts,
    pub atmosphere: Atmosphere,
    background: wgpu::RenderPipeline,
    background_layout: wgpu::BindGroupLayout,
    background_group: wgpu::BindGroup,
    ambient: wgpu::ComputePipeline,
    ambient_group: wgpu::BindGroup,
    ambient_buffer: wgpu::Buffer,
    star_map: wgpu::TextureView,
    aerial: wgpu::ComputePipeline,
    aerial_group: wgpu::BindGroup,
    aerial_volume: wgpu::TextureView,
    /// What the view-dependent LUTs were last computed for (the view and the camera's
    /// world-from-clip matrix): while it holds, they are not recomputed.
    computed_for: std::cell::Cell<Option<(SkyView, [[f32; 4]; 4])>>,
}

/// The pack's skybox faces as one cube texture, uploaded from the mapping; a black 1x1 cube when the
/// sky has none.
pub fn star_map<B: AsRef<[u8]>>(
    gpu: &Gpu,
    pack: &Pack<B>,
    stats: &mut crate::scene::UploadStats,
) -> Result<wgpu::TextureView, formats::pack::PackError> {
    let cube = |texture: &wgpu::Texture| {
        texture.create_view(&wgpu::TextureViewDescriptor {
            label: Some("sky.star_map"),
            dimension: Some(wgpu::TextureViewDimension::Cube),
            ..Default::default()
        })
    };
    let m = pack.manifest();
    let Some(faces) = m.sky.as_ref().and_then(|s| s.skybox) else {
        let black = gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("sky.no_stars"),
            size: wgpu::Extent3d {
                width: 1,
                height: 1,
                depth_or_array_layers: 6,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        return Ok(cube(&black));
    };
    let first = &m.textures[faces[0] as usize];
    let texture = crate::scene::bc_texture(gpu, first, "sky.star_map", 6);
    for (layer, face) in faces.iter().enumerate() {
        let face = &m.textures[*face as usize];
        crate::scene::write_mips(gpu, pack, face, &texture, layer as u32, stats)?;
    }
    Ok(cube(&texture))
}

/// The aerial-perspective volume (`shaders/sky/aerial.wgsl`): Rgba16Float, written in compute.
fn aerial_volume(device: &wgpu::Device, (x, y, z): (u32, u32, u32)) -> wgpu::TextureView {
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("sky.aerial_volume"),
            size: wgpu::Extent3d {
                width: x.max(1),
                height: y.max(1),
                depth_or_array_layers: z.max(1),
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D3,
            format: wgpu::TextureFormat::Rgba16Float,
            usage: wgpu::TextureUsages::STORAGE_BINDING | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        })
        .create_view(&Default::default())
}

/// The frame's ambient: 9 spherical-harmonic coefficients of vec4.
const AMBIENT_BYTES: u64 = 9 * 16;

/// Where the aerial perspective lies over what is already drawn: out = in-scattered + dst * T.
/// What lies in front of the frame over it: `src.rgb + dst * src.a` (light added on the way, and the
/// transmittance of what is behind), alpha replaced.
pub const OVER_BLEND: wgpu::BlendState = wgpu::BlendState {
    color: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::SrcAlpha,
        operation: wgpu::BlendOperation::Add,
    },
    alpha: wgpu::BlendComponent::REPLACE,
};

fn background_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    luts: &SkyLuts,
    frame: FrameBuffers<'_>,
    depth: &wgpu::TextureView,
    stars: &wgpu::TextureView,
    aerial: &wgpu::TextureView,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("sky.background"),
        layout,
        entries: &super::shader::SKY_BACKGROUND.bind(&[
            frame.uniform.as_entire_binding(),
            luts.uniform.as_entire_binding(),
            wgpu::BindingResource::TextureView(&luts.skyview),
            wgpu::BindingResource::TextureView(luts.transmittance()),
            wgpu::BindingResource::Sampler(&luts.sampler),
            wgpu::BindingResource::TextureView(depth),
            wgpu::BindingResource::TextureView(stars),
            wgpu::BindingResource::TextureView(aerial),
            frame.finite_counters.as_entire_binding(),
        ]),
    })
}

impl SkyPass {
    pub fn new(
        gpu: &Gpu,
        atmosphere: Atmosphere,
        settings: SkySettings,
        view: &SkyView,
        frame: FrameBuffers<'_>,
        depth: &wgpu::TextureView,
        star_map: wgpu::TextureView,
    ) -> Self {
        let device = &gpu.device;
        let luts = SkyLuts::new(gpu, &atmosphere, settings, view);
        let background_layout = super::shader::SKY_BACKGROUND.create(
            device,
            wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::VERTEX,
        );
        let background = Program::sky_background().fullscreen_pipeline_blended(
            device,
            &[&background_layout],
            "fs_sky",
            crate::gpu::HDR_FORMAT,
            Some(OVER_BLEND),
        );
        let aerial_volume = aerial_volume(device, settings.aerial_size);
        let (aerial, aerial_group) = Program::sky_aerial().compute_stage(
            device,
            "cs_aerial",
            &[
                frame.uniform.as_entire_binding(),
                luts.uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(luts.transmittance()),
                wgpu::BindingResource::TextureView(luts.multiscattering()),
                wgpu::BindingResource::TextureView(&aerial_volume),
            ],
        );
        let background_group = background_group(
            device,
            &background_layout,
            &luts,
            frame,
            depth,
            &star_map,
            &aerial_volume,
        );
        let ambient_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("sky.ambient"),
            size: AMBIENT_BYTES,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let (ambient, ambient_group) = Program::sky_ambient().compute_stage(
            device,
            "cs_ambient",
            &[
                luts.uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(&luts.skyview),
                wgpu::BindingResource::TextureView(luts.transmittance()),
                ambient_buffer.as_entire_binding(),
            ],
        );
        SkyPass {
            luts,
            atmosphere,
            background,
            background_layout,
            background_group,
            ambient,
            ambient_group,
            ambient_buffer,
            star_map,
            aerial,
            aerial_group,
            aerial_volume,
            computed_for: std::cell::Cell::new(None),
        }
    }

    pub fn settings(&self) -> &SkySettings {
        &self.luts.settings
    }

    /// The sky's own ambient: the harmonics of its radiance around the observer (9 RGB coefficients
    /// as vec4, nits), before anything dims it.
    pub fn ambient_buffer(&self) -> &wgpu::Buffer {
        &self.ambient_buffer
    }

    /// The aerial-perspective volume (in-scattered light and transmittance per froxel).
    pub fn aerial_volume(&self) -> &wgpu::TextureView {
        &self.aerial_volume
    }

    pub fn resize(
        &mut self,
        device: &wgpu::Device,
        frame: FrameBuffers<'_>,
        depth: &wgpu::TextureView,
    ) {
        self.background_group = background_group(
            device,
            &self.background_layout,
            &self.luts,
            frame,
            depth,
            &self.star_map,
            &self.aerial_volume,
        );
    }

    /// The sky-view LUT and the aerial-perspective volume for this frame's view (`world_from_clip` is
    /// the frame's camera), and the ambient the sky gives, copied into the frame uniform at
    /// `ambient_offset` when the frame takes the sky's ambient (before the passes that read it). When
    /// neither the view nor the camera moved since the last call, only the copy is recorded.
    #[allow(clippy::too_many_arguments)]
    pub fn record_luts(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        view: &SkyView,
        world_from_clip: [[f32; 4]; 4],
        frame_uniform: &wgpu::Buffer,
        ambient_offset: Option<u64>,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let key = (*view, world_from_clip);
        let stale = self.computed_for.get() != Some(key);
        if stale {
            self.computed_for.set(Some(key));
            self.luts.set_view(&gpu.queue, &self.atmosphere, view);
        }
        {
            // Recorded even when nothing is stale, so a timer's queries are always written.
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("sky.view_luts"),
                timestamp_writes: timestamps,
            });
            if stale {
                self.luts.dispatch_skyview(&mut pass);
                pass.set_pipeline(&self.ambient);
                pass.set_bind_group(0, &self.ambient_group, &[]);
                pass.dispatch_workgroups(1, 1, 1);
                pass.set_pipeline(&self.aerial);
                pass.set_bind_group(0, &self.aerial_group, &[]);
                let (x, y, _) = self.luts.settings.aerial_size;
                pass.dispatch_workgroups(x.div_ceil(8), y.div_ceil(8), 1);
            }
        }
        if let Some(offset) = ambient_offset {
            encoder.copy_buffer_to_buffer(
                &self.ambient_buffer,
                0,
                frame_uniform,
                offset,
                AMBIENT_BYTES,
            );
        }
    }

    /// Turns the star map to the time of day: `world_from_stars` from
    /// `formats::time_of_day::SkyTime::world_from_stars` (the identity leaves the map as drawn).
    pub fn set_stars(&self, queue: &wgpu::Queue, world_from_stars: glam::Mat3) {
        self.luts.set_stars(queue, world_from_stars);
    }

    /// The sky behind the scene, into `hdr` (loaded, not cleared).
    pub fn record_background(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        hdr: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("sky.background"),
            color_attachments: &[Some(crate::gpu::attachment(hdr, wgpu::LoadOp::Load))],
            depth_stencil_attachment: None,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.background);
        pass.set_bind_group(0, &self.background_group, &[]);
        pass.draw(0..3, 0..1);
    }
}
