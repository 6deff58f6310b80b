//! Ambient occlusion: GTAO (Jimenez, Wu, Pesce and Jarabo 2016) over the G-buffer, on the ambient's
//! two lobes alone (the sun, the lamps and the bounce light keep their own shadows).
//!
//! Each frame, after the G-buffer:
//! - `ao.gtao` (compute, `shaders/ao/gtao.wgsl`): per pixel, `slices` planes through the view ray,
//!   turned by a 4x4 pattern; in each, the highest horizon on both sides within `radius_m` from
//!   `steps` depth samples a side, evenly spaced, and the cosine-weighted open arc between them in
//!   closed form, written with the arc the same slices leave with nothing in the way.
//! - `ao.filter` (compute, `shaders/ao/filter.wgsl`): a geometry-aware 5x5 filter that takes each of
//!   the pattern's sixteen turns alike, so 2 slices a pixel act as 32; the visibility is the
//!   filtered visible arcs over the filtered open ones (exactly 1 in the open).
//!
//! The deferred lighting multiplies each surface's own occlusion by the result for the diffuse
//! ambient and, through Lagarde and de Rousiers' specular occlusion, the ambient's specular lobe
//! (`shaders/lighting/ambient.wgsl`).
//!
//! Where TAA runs, `ao.temporal` (compute, `shaders/ao/temporal.wgsl`) follows: the slices turn by an
//! eighth of the pattern's step every frame and each pixel's filtered visibility is averaged over
//! up to 8 frames of the same surface, reprojected with TAA's matrices and kept only where the
//! surface lies at the same distance (so 2 slices a pixel act as 256 once converged; the report's
//! `ao` rows measure it after 8 frames). Without TAA each frame stands alone. The objects drawn
//! forward (`isDeferred: false`) are occluded too: their depth and normals go into the G-buffer first
//! (`gbuffer::GBuffer`'s prepass, only with this pass), and the forward pass reads the same
//! visibility at its pixels. Made only when the scene draws meshes into
//! the G-buffer and [`AoSettings::enabled`]; without, nothing of it exists and the lighting is built
//! without its read. Measured against `reference::ao`'s ray tracing of the scene's triangles (the
//! report's `ao` section).

pub mod shader;

use crate::Gpu;
use crate::frame::FrameBuffers;
use crate::gbuffer::Targets as GBufferTargets;
use crate::shaders::Program;
use shader::{AO_FILTER, AO_TEMPORAL, AO_TRACE, Gtao, LIGHTING_AO};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AoSettings {
    /// False: no occlusion pass, and nothing of it allocated.
    pub enabled: bool,
    /// Metres around a surface within which others hide its ambient.
    pub radius_m: f32,
    /// Share of the radius over which an occluder's weight fades to zero at the radius (0 to 1).
    pub fade: f32,
    /// Slices per pixel (1 to 8).
    pub slices: u32,
    /// Depth samples along each side of a slice (1 to 32).
    pub steps: u32,
    /// Most pixels a slice reaches either way (a surface near the camera searches no farther).
    pub max_pixels: f32,
    /// The temporal filter where TAA runs (else nothing of it exists).
    pub temporal: bool,
}

/// The slices' turns of the temporal filter, in eighths of the pattern's step: every turn once in 8
/// frames, each frame's far from the last.
const TURNS: [u32; 8] = [0, 4, 2, 6, 1, 5, 3, 7];

impl Default for AoSettings {
    /// A metre's radius, 2 slices of 8 steps a side, the last 10% faded (the quick report's `ao`
    /// section, docs/report/issue29: 0.035 mean error over the wall box's occluded pixels, 0.056
    /// with 1 slice of 4 steps; the full section also shows the horizon's fade drifting from the
    /// obscurance's as it widens).
    fn default() -> Self {
        AoSettings {
            enabled: true,
            radius_m: 1.0,
            fade: 0.1,
            slices: 2,
            steps: 8,
            max_pixels: 256.0,
            temporal: true,
        }
    }
}

impl AoSettings {
    /// The settings the passes run with: every value within its documented range.
    pub fn clamped(&self) -> Self {
        AoSettings {
            radius_m: self.radius_m.max(1e-3),
            fade: self.fade.clamp(0.0, 1.0),
            slices: self.slices.clamp(1, 8),
            steps: self.steps.clamp(1, 32),
            max_pixels: self.max_pixels.max(1.0),
            ..*self
        }
    }
}

/// The frame's occlusion as [`Ao::record`] leaves it, bound as the group `LIGHTING_AO` the deferred
/// lighting reads.
#[derive(Clone, Copy)]
pub struct AmbientOcclusion<'a> {
    pub group: &'a wgpu::BindGroup,
}

pub struct Ao {
    settings: AoSettings,
    uniform: wgpu::Buffer,
    layouts: Layouts,
    trace: wgpu::ComputePipeline,
    filter: wgpu::ComputePipeline,
    targets: Targets,
    size: (u32, u32),
    /// The temporal filter, where TAA runs ([`Ao::set_temporal`]).
    temporal: Option<Temporal>,
}

/// The temporal filter: its pipeline, TAA's uniform it reprojects with, and its two histories
/// (each frame writes one from the other), with the lighting's group of each.
struct Temporal {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
    taa_uniform: wgpu::Buffer,
    histories: [wgpu::TextureView; 2],
    groups: [wgpu::BindGroup; 2],
    lighting: [wgpu::BindGroup; 2],
    /// Frames filtered: which history is written next, and the slices' turn.
    frame: std::cell::Cell<u64>,
}

impl Temporal {
    fn targets(
        &mut self,
        device: &wgpu::Device,
        ao: (&Layouts, &wgpu::Buffer, &wgpu::TextureView),
        frame: FrameBuffers<'_>,
        gbuffer: &GBufferTargets,
        size: (u32, u32),
    ) {
        let (layouts, uniform, filtered) = ao;
        self.histories = [0, 1].map(|_| crate::gpu::storage_target(device, "ao.history", size));
        let view = wgpu::BindingResource::TextureView;
        let group = |i: usize| {
            AO_TEMPORAL.bind_group(
                device,
                &self.layout,
                &[
                    uniform.as_entire_binding(),
                    frame.uniform.as_entire_binding(),
                    self.taa_uniform.as_entire_binding(),
                    view(&gbuffer.depth),
                    view(filtered),
                    view(&self.histories[1 - i]),
                    view(&self.histories[i]),
                ],
            )
        };
        self.groups = [group(0), group(1)];
        self.lighting = [0, 1].map(|i| {
            LIGHTING_AO.bind_group(device, &layouts.lighting, &[view(&self.histories[i])])
        });
    }
}

struct Layouts {
    trace: wgpu::BindGroupLayout,
    filter: wgpu::BindGroupLayout,
    lighting: wgpu::BindGroupLayout,
}

/// The raw and filtered visibility and the groups that read and write them.
struct Targets {
    raw: wgpu::TextureView,
    filtered: wgpu::TextureView,
    trace: wgpu::BindGroup,
    filter: wgpu::BindGroup,
    lighting: wgpu::BindGroup,
}

impl Targets {
    fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        uniform: &wgpu::Buffer,
        frame: FrameBuffers<'_>,
        gbuffer: &GBufferTargets,
        size: (u32, u32),
    ) -> Self {
        let raw = crate::gpu::storage_target(device, "ao.raw", size);
        let filtered = crate::gpu::storage_target(device, "ao.visibility", size);
        let view = wgpu::BindingResource::TextureView;
        let trace = AO_TRACE.bind_group(
            device,
            &layouts.trace,
            &[
                uniform.as_entire_binding(),
                frame.uniform.as_entire_binding(),
                view(&gbuffer.depth),
                view(&gbuffer.color[1]),
                view(&raw),
            ],
        );
        let filter = AO_FILTER.bind_group(
            device,
            &layouts.filter,
            &[
                uniform.as_entire_binding(),
                frame.uniform.as_entire_binding(),
                view(&gbuffer.depth),
                view(&gbuffer.color[1]),
                view(&raw),
                view(&filtered),
            ],
        );
        let lighting = LIGHTING_AO.bind_group(device, &layouts.lighting, &[view(&filtered)]);
        Targets {
            raw,
            filtered,
            trace,
            filter,
            lighting,
        }
    }
}

impl Ao {
    /// The occlusion pass over a G-buffer of `size`, or `None` when the settings turn it off or the
    /// scene draws no meshes into the G-buffer (`has_meshes`).
    pub fn new(
        gpu: &Gpu,
        settings: AoSettings,
        has_meshes: bool,
        frame: FrameBuffers<'_>,
        gbuffer: &GBufferTargets,
        size: (u32, u32),
    ) -> Option<Self> {
        if !settings.enabled || !has_meshes {
            return None;
        }
        let device = &gpu.device;
        let uniform = crate::gpu::buffer(
            device,
            "ao.uniform",
            std::mem::size_of::<Gtao>() as u64,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        );
        let layouts = Layouts {
            trace: AO_TRACE.create(device, wgpu::ShaderStages::COMPUTE),
            filter: AO_FILTER.create(device, wgpu::ShaderStages::COMPUTE),
            lighting: LIGHTING_AO.create(device, wgpu::ShaderStages::FRAGMENT),
        };
        let trace = Program::ao_gtao().compute_pipeline(device, &[&layouts.trace], "cs_gtao");
        let filter =
            Program::ao_filter().compute_pipeline(device, &[&layouts.filter], "cs_ao_filter");
        let targets = Targets::new(device, &layouts, &uniform, frame, gbuffer, size);
        let ao = Ao {
            settings: settings.clamped(),
            uniform,
            layouts,
            trace,
            filter,
            targets,
            size,
            temporal: None,
        };
        ao.write_uniform(&gpu.queue, 0.0);
        Some(ao)
    }

    pub fn settings(&self) -> &AoSettings {
        &self.settings
    }

    /// What the deferred lighting's group of it is laid out as.
    pub fn lighting_layout(&self) -> &wgpu::BindGroupLayout {
        &self.layouts.lighting
    }

    /// Bytes of its targets (two, and the temporal filter's two histories).
    pub fn bytes(&self) -> u64 {
        let targets = 2 + 2 * u64::from(self.temporal.is_some());
        targets * u64::from(self.size.0) * u64::from(self.size.1) * 8
    }

    /// Filters over time with `taa_uniform`'s matrices (TAA's, where it runs and the settings ask),
    /// or not (`None`).
    pub fn set_temporal(
        &mut self,
        gpu: &Gpu,
        taa_uniform: Option<&wgpu::Buffer>,
        frame: FrameBuffers<'_>,
        gbuffer: &GBufferTargets,
    ) {
        let device = &gpu.device;
        self.temporal = taa_uniform
            .filter(|_| self.settings.temporal)
            .map(|buffer| {
                let layout = AO_TEMPORAL.create(device, wgpu::ShaderStages::COMPUTE);
                let pipeline =
                    Program::ao_temporal().compute_pipeline(device, &[&layout], "cs_ao_temporal");
                let placeholder = || crate::gpu::storage_target(device, "ao.history", (1, 1));
                let empty = || {
                    LIGHTING_AO.bind_group(
                        device,
                        &self.layouts.lighting,
                        &[wgpu::BindingResource::TextureView(&self.targets.filtered)],
                    )
                };
                let mut temporal = Temporal {
                    groups: [0, 1].map(|_| empty()),
                    lighting: [0, 1].map(|_| empty()),
                    histories: [placeholder(), placeholder()],
                    layout,
                    pipeline,
                    taa_uniform: buffer.clone(),
                    frame: std::cell::Cell::new(0),
                };
                temporal.targets(
                    device,
                    (&self.layouts, &self.uniform, &self.targets.filtered),
                    frame,
                    gbuffer,
                    self.size,
                );
                temporal
            });
        self.write_uniform(&gpu.queue, 0.0);
    }

    /// Whether it filters over time.
    pub fn is_temporal(&self) -> bool {
        self.temporal.is_some()
    }

    /// Writes this frame's turn of the slices (the temporal filter's; none without it).
    pub fn prepare(&self, queue: &wgpu::Queue) {
        if let Some(t) = &self.temporal {
            let turn = TURNS[(t.frame.get() % TURNS.len() as u64) as usize];
            self.write_uniform(queue, turn as f32 / TURNS.len() as f32);
        }
    }

    /// Makes the targets for a frame of `size` and binds them with the G-buffer's new ones.
    pub fn resize(
        &mut self,
        gpu: &Gpu,
        size: (u32, u32),
        frame: FrameBuffers<'_>,
        gbuffer: &GBufferTargets,
    ) {
        self.size = size;
        self.targets = Targets::new(
            &gpu.device,
            &self.layouts,
            &self.uniform,
            frame,
            gbuffer,
            size,
        );
        if let Some(temporal) = &mut self.temporal {
            temporal.targets(
                &gpu.device,
                (&self.layouts, &self.uniform, &self.targets.filtered),
                frame,
                gbuffer,
                size,
            );
        }
        self.write_uniform(&gpu.queue, 0.0);
    }

    fn write_uniform(&self, queue: &wgpu::Queue, rotation: f32) {
        let s = self.settings;
        queue.write_buffer(
            &self.uniform,
            0,
            bytemuck::bytes_of(&Gtao {
                size: [self.size.0, self.size.1],
                slices: s.slices,
                steps: s.steps,
                radius_m: s.radius_m,
                fade: s.fade,
                max_pixels: s.max_pixels,
                rotation,
            }),
        );
    }

    /// The horizon search and the filter, after the G-buffer.
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) -> AmbientOcclusion<'_> {
        let groups = (self.size.0.div_ceil(8), self.size.1.div_ceil(8));
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("ao"),
            timestamp_writes: timestamps,
        });
        pass.set_pipeline(&self.trace);
        pass.set_bind_group(0, &self.targets.trace, &[]);
        pass.dispatch_workgroups(groups.0, groups.1, 1);
        pass.set_pipeline(&self.filter);
        pass.set_bind_group(0, &self.targets.filter, &[]);
        pass.dispatch_workgroups(groups.0, groups.1, 1);
        let Some(t) = &self.temporal else {
            return AmbientOcclusion {
                group: &self.targets.lighting,
            };
        };
        let i = (t.frame.get() % 2) as usize;
        t.frame.set(t.frame.get() + 1);
        pass.set_pipeline(&t.pipeline);
        pass.set_bind_group(0, &t.groups[i], &[]);
        pass.dispatch_workgroups(groups.0, groups.1, 1);
        AmbientOcclusion {
            group: &t.lighting[i],
        }
    }

    /// The last frame's visibility as the lighting read it (filtered, and over time where the
    /// temporal filter runs), per pixel, row by row.
    pub fn read_visibility(&self, gpu: &Gpu) -> Vec<f32> {
        let target = match &self.temporal {
            Some(t) => &t.histories[((t.frame.get() + 1) % 2) as usize],
            None => &self.targets.filtered,
        };
        crate::capture::read_hdr(gpu, target.texture())
            .into_iter()
            .map(|v| v[0])
            .collect()
    }

    /// The last frame's visibility before the filter (its slices' visible over open arcs).
    pub fn read_raw(&self, gpu: &Gpu) -> Vec<f32> {
        crate::capture::read_hdr(gpu, self.targets.raw.texture())
            .into_iter()
            .map(|v| (v[0] / v[1].max(1e-6)).clamp(0.0, 1.0))
            .collect()
    }
}
