//! Lighting: the deferred pass (a full-screen triangle over the G-buffer) and the forward pass for
//! objects marked `isDeferred: false`, both writing pre-exposed radiance into the frame's HDR target
//! ([`crate::frame::HdrTarget`], Rgba16Float).
//!
//! Model (shaders/common/brdf.wgsl): Lambert + GGX / height-correlated Smith / Schlick for directional,
//! point and spot lights in physical units (see `settings`), plus a uniform ambient term with the
//! split-sum environment BRDF and multiple-scattering compensation (its specular light from the sky's
//! prefiltered radiance cube where there is one, `crate::ibl`), and, where the sun has a reflective
//! shadow map (`crate::rsm`), its bounce on the diffuse lobe. Point and spot lights exist only when
//! the pack has them: otherwise no light buffer is made and the shaders are built without the loop.

pub mod shader;

use crate::ao::AmbientOcclusion;
use crate::frame::SceneTargets;
use crate::gbuffer::{self, Targets};
use crate::rsm::BounceLight;
use crate::scene::GpuScene;
use crate::shaders::Program;
use crate::shadows::ShadowMaps;

use crate::gpu::HDR_FORMAT;

/// What the lighting's passes read besides the G-buffer and the scene: the frame's group and, where
/// the frame has them, the shadow maps, the bounce light, the sky's radiance cube and the ambient
/// occlusion (the deferred pass's alone).
pub struct LightSources<'a> {
    pub frame: &'a wgpu::BindGroup,
    pub shadows: Option<ShadowMaps<'a>>,
    pub bounce: Option<BounceLight<'a>>,
    pub ibl: Option<&'a wgpu::BindGroup>,
    pub ao: Option<AmbientOcclusion<'a>>,
}

/// The optional groups' layouts the lighting is built with.
pub struct SourceLayouts<'a> {
    pub shadows: Option<&'a wgpu::BindGroupLayout>,
    pub indirect: Option<&'a wgpu::BindGroupLayout>,
    pub ibl: Option<&'a wgpu::BindGroupLayout>,
    pub ao: Option<&'a wgpu::BindGroupLayout>,
}

pub struct Lighting {
    gbuffer_layout: wgpu::BindGroupLayout,
    gbuffer_group: wgpu::BindGroup,
    deferred: wgpu::RenderPipeline,
    /// Only when the scene has forward draws.
    forward: Option<wgpu::RenderPipeline>,
    /// With the sky's radiance cube: its group's index in the deferred and the forward pipelines.
    ibl_groups: Option<(u32, u32)>,
    /// With the ambient occlusion: its group's index in the deferred and the forward pipelines.
    ao_group: Option<(u32, u32)>,
}

fn gbuffer_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    targets: &Targets,
) -> wgpu::BindGroup {
    let mut resources: Vec<wgpu::BindingResource> = targets
        .color
        .iter()
        .map(wgpu::BindingResource::TextureView)
        .collect();
    resources.push(wgpu::BindingResource::TextureView(&targets.depth));
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("lighting.gbuffer"),
        layout,
        entries: &crate::gbuffer::shader::GBUFFER.bind(&resources),
    })
}

impl Lighting {
    pub fn new(
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        scene: &GpuScene,
        targets: &Targets,
        layouts: SourceLayouts<'_>,
    ) -> Self {
        let SourceLayouts {
            shadows: shadow_layout,
            indirect: indirect_layout,
            ibl: ibl_layout,
            ao: ao_layout,
        } = layouts;
        let local_lights = !scene.local.is_empty();
        let shadows = shadow_layout.is_some();
        let ibl = ibl_layout.is_some();
        let gbuffer_layout =
            crate::gbuffer::shader::GBUFFER.create(device, wgpu::ShaderStages::FRAGMENT);
        let groups: Vec<&wgpu::BindGroupLayout> = [frame_layout, &gbuffer_layout]
            .into_iter()
            .chain(shadow_layout)
            .chain(indirect_layout)
            .chain(ibl_layout)
            .chain(ao_layout)
            .collect();
        let deferred = Program::deferred(
            local_lights,
            shadows,
            indirect_layout.is_some(),
            ibl,
            ao_layout.is_some(),
        )
        .fullscreen_pipeline(device, &groups, "fs_deferred", HDR_FORMAT);
        let deferred_ibl_group = 2 + u32::from(shadows) + u32::from(indirect_layout.is_some());
        let ao_group = ao_layout.map(|_| {
            (
                deferred_ibl_group + u32::from(ibl),
                2 + u32::from(shadows) + u32::from(ibl),
            )
        });
        let forward = (!scene.forward_draws.is_empty()).then(|| {
            gbuffer::mesh_pipeline_with(
                device,
                &Program::forward(local_lights, shadows, ibl, ao_layout.is_some()),
                &[frame_layout, &scene.material_layout]
                    .into_iter()
                    .chain(shadow_layout)
                    .chain(ibl_layout)
                    .chain(ao_layout)
                    .collect::<Vec<_>>(),
                "fs_forward",
                &[Some(HDR_FORMAT.into())],
            )
        });
        let gbuffer_group = gbuffer_group(device, &gbuffer_layout, targets);
        Lighting {
            gbuffer_layout,
            gbuffer_group,
            deferred,
            forward,
            ibl_groups: ibl.then_some((deferred_ibl_group, 2 + u32::from(shadows))),
            ao_group,
        }
    }

    pub fn has_forward(&self) -> bool {
        self.forward.is_some()
    }

    /// Rebinds the G-buffer's targets after they were made anew.
    pub fn resize(&mut self, device: &wgpu::Device, targets: &Targets) {
        self.gbuffer_group = gbuffer_group(device, &self.gbuffer_layout, targets);
    }

    /// The deferred pass over the whole of `hdr`, with the shadow maps, the bounce light, the sky's
    /// radiance cube and the ambient occlusion when the frame has them.
    pub fn record_deferred(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        hdr: &wgpu::TextureView,
        sources: LightSources<'_>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let LightSources {
            frame: frame_group,
            shadows,
            bounce,
            ibl,
            ao,
        } = sources;
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("lighting.deferred"),
            color_attachments: &[Some(crate::gpu::attachment(
                hdr,
                wgpu::LoadOp::Clear(wgpu::Color::BLACK),
            ))],
            depth_stencil_attachment: None,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.deferred);
        pass.set_bind_group(0, frame_group, &[]);
        pass.set_bind_group(1, &self.gbuffer_group, &[]);
        if let Some(maps) = shadows {
            pass.set_bind_group(2, maps.group, &[]);
        }
        if let Some(bounce) = bounce {
            pass.set_bind_group(3, bounce.group, &[]);
        }
        if let (Some((index, _)), Some(group)) = (self.ibl_groups, ibl) {
            pass.set_bind_group(index, group, &[]);
        }
        if let (Some((index, _)), Some(ao)) = (self.ao_group, ao) {
            pass.set_bind_group(index, ao.group, &[]);
        }
        pass.draw(0..3, 0..1);
    }

    /// The forward pass into the frame's HDR target, on top of the deferred result, depth-tested
    /// against the G-buffer's depth.
    pub fn record_forward(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: SceneTargets<'_>,
        sources: LightSources<'_>,
        scene: &GpuScene,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let LightSources {
            frame: frame_group,
            shadows,
            ibl,
            ao,
            ..
        } = sources;
        let SceneTargets { hdr, depth } = targets;
        let Some(pipeline) = &self.forward else {
            return;
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("lighting.forward"),
            color_attachments: &[Some(crate::gpu::attachment(hdr, wgpu::LoadOp::Load))],
            depth_stencil_attachment: Some(crate::gpu::depth_attachment(depth, wgpu::LoadOp::Load)),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, frame_group, &[]);
        if let Some(maps) = shadows {
            pass.set_bind_group(2, maps.group, &[]);
        }
        if let (Some((_, index)), Some(group)) = (self.ibl_groups, ibl) {
            pass.set_bind_group(index, group, &[]);
        }
        if let (Some((_, index)), Some(ao)) = (self.ao_group, ao) {
            pass.set_bind_group(index, ao.group, &[]);
        }
        gbuffer::draw_meshes(&mut pass, scene, &scene.forward_draws);
    }
}
