//! Grass on the terrain: blades generated on the GPU every frame in a grid of cells around the camera
//! (fixed in the world, so blades stay put as it moves), density falling with distance, frustum culled,
//! appended to a storage buffer and drawn instanced through an indirect draw (`shaders/grass/`).
//!
//! Created only when the pack's terrain says grass grows on it (the original's `"grass": "true"`) and the
//! settings do not turn it off.

pub mod shader;

use std::cell::Cell;

use glam::DVec3;

use crate::Gpu;
use crate::camera::Camera;
use crate::gbuffer::GBufferDraw;
use crate::scene::GpuScene;
use crate::shaders::Program;
use crate::terrain::{self, Terrain};
use shader::{BLADE_BYTES, GrassDraw};

/// Vertices of one blade: three segments of two, and the tip.
const BLADE_VERTICES: u32 = 7;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GrassSettings {
    /// False: no grass even where the terrain asks for it.
    pub enabled: bool,
    /// Metres from the camera where grass ends (blades shrink to nothing over its last 30%).
    pub radius_m: f32,
    /// Metres between candidate blades (one a cell of this size).
    pub cell_m: f32,
    /// Metres from the camera within which every cell grows a blade; beyond, density falls as 1 / d^2.
    pub full_density_m: f32,
    /// Height and width of a blade, metres (heights vary from 0.6x to 1.4x).
    pub blade_height_m: f32,
    pub blade_width_m: f32,
    /// Blades the buffer holds.
    pub max_blades: u32,
    /// Degrees about +Y the wind blows toward, 0 toward -Z like the camera's yaw.
    pub wind_yaw_deg: f32,
    /// 0 (still) to 1 (blades bent flat).
    pub wind_strength: f32,
    /// Metres a second the gusts travel.
    pub gust_speed: f32,
    /// Share of the light on a blade's back that passes through, [0, 1].
    pub translucency: f32,
}

impl Default for GrassSettings {
    fn default() -> Self {
        GrassSettings {
            enabled: true,
            radius_m: 60.0,
            cell_m: 0.25,
            full_density_m: 8.0,
            blade_height_m: 0.45,
            blade_width_m: 0.05,
            max_blades: 262_144,
            wind_yaw_deg: 30.0,
            wind_strength: 0.25,
            gust_speed: 2.0,
            translucency: 0.4,
        }
    }
}

pub struct Grass {
    settings: GrassSettings,
    uniform: wgpu::Buffer,
    draw_args: wgpu::Buffer,
    generate: wgpu::ComputePipeline,
    generate_group: wgpu::BindGroup,
    pipeline: wgpu::RenderPipeline,
    draw_layout: wgpu::BindGroupLayout,
    draw_group: wgpu::BindGroup,
    /// The blades' motion for temporal anti-aliasing ([`Grass::set_motion`]), when asked for.
    motion: Option<wgpu::RenderPipeline>,
    /// The wind's time at the last frame prepared (where this frame's motion starts).
    prepared_time_s: Cell<Option<f32>>,
    /// Cells along the grid's side.
    side: u32,
    /// Footprints where no grass grows.
    exclusion_count: u32,
    /// Bytes of buffers grass holds.
    pub gpu_bytes: u64,
}

impl Grass {
    pub fn new(
        gpu: &Gpu,
        terrain: &Terrain,
        scene: &GpuScene,
        frame_layout: &wgpu::BindGroupLayout,
        settings: &GrassSettings,
    ) -> Self {
        let device = &gpu.device;
        let settings = GrassSettings {
            cell_m: settings.cell_m.max(0.01),
            radius_m: settings.radius_m.clamp(0.0, 2000.0),
            max_blades: settings.max_blades.clamp(1, 1 << 24),
            translucency: settings.translucency.clamp(0.0, 1.0),
            wind_strength: settings.wind_strength.clamp(0.0, 1.0),
            ..*settings
        };
        // Cells a side, at most 4096 (the dispatch's limit in 8x8 groups is far above it).
        let side = ((2.0 * settings.radius_m / settings.cell_m).ceil() as u32).clamp(1, 4096);
        let uniform = crate::gpu::buffer(
            device,
            "grass.uniform",
            std::mem::size_of::<shader::Grass>() as u64,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        );
        let blade_bytes = u64::from(settings.max_blades) * BLADE_BYTES;
        let blades = crate::gpu::buffer(
            device,
            "grass.blades",
            blade_bytes,
            wgpu::BufferUsages::STORAGE,
        );
        let draw_args = crate::gpu::buffer(
            device,
            "grass.draw_args",
            std::mem::size_of::<GrassDraw>() as u64,
            wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::INDIRECT
                | wgpu::BufferUsages::COPY_DST
                | wgpu::BufferUsages::COPY_SRC,
        );
        let footprints = exclusions(scene, &terrain.placement);
        let exclusion_buffer = crate::gpu::buffer(
            device,
            "grass.exclusions",
            (footprints.len() * 16) as u64,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        );
        gpu.queue
            .write_buffer(&exclusion_buffer, 0, bytemuck::cast_slice(&footprints));
        let program = Program::grass_generate();
        let (generate, generate_group) = program.compute_stage(
            device,
            "grass_generate",
            &[
                uniform.as_entire_binding(),
                terrain.uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(&terrain.heights_view),
                wgpu::BindingResource::TextureView(&terrain.normals_view),
                blades.as_entire_binding(),
                draw_args.as_entire_binding(),
                exclusion_buffer.as_entire_binding(),
            ],
        );
        let draw_layout = shader::GRASS_DRAW.create(device, wgpu::ShaderStages::VERTEX_FRAGMENT);
        let draw_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(shader::GRASS_DRAW.label),
            layout: &draw_layout,
            entries: &shader::GRASS_DRAW.bind(&[
                uniform.as_entire_binding(),
                terrain.uniform.as_entire_binding(),
                blades.as_entire_binding(),
            ]),
        });
        Grass {
            settings,
            pipeline: crate::gbuffer::generated_pipeline(
                device,
                &Program::grass(),
                &[frame_layout, &draw_layout],
                ("vs_blade", "fs_blade"),
                wgpu::PrimitiveTopology::TriangleStrip,
            ),
            uniform,
            draw_args,
            generate,
            generate_group,
            draw_layout,
            draw_group,
            motion: None,
            prepared_time_s: Cell::new(None),
            side,
            exclusion_count: footprints.len() as u32,
            gpu_bytes: blade_bytes + (footprints.len() * 16) as u64 + 16 + 96,
        }
    }

    pub fn settings(&self) -> &GrassSettings {
        &self.settings
    }

    /// Draws the blades' motion in [`Grass::record_motion`] (`on`), or not.
    pub fn set_motion(
        &mut self,
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        on: bool,
    ) {
        self.motion = on.then(|| {
            let targets = [Some(crate::taa::MOTION_FORMAT.into())];
            Program::grass_motion()
                .render_pipeline("vs_blade_motion")
                .fragment("fs_blade_motion", &targets)
                .primitive(wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleStrip,
                    ..crate::gbuffer::mesh_primitive()
                })
                .depth(crate::gbuffer::depth_state(false))
                .build(device, &[frame_layout, &self.draw_layout])
        });
    }

    /// Draws, where asked for, how far each visible blade moved since the previous frame into
    /// `pass` (the motion target over the G-buffer's depth).
    pub fn record_motion(&self, pass: &mut wgpu::RenderPass<'_>, frame_group: &wgpu::BindGroup) {
        if let Some(pipeline) = &self.motion {
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, frame_group, &[]);
            pass.set_bind_group(1, &self.draw_group, &[]);
            pass.draw_indirect(&self.draw_args, 0);
        }
    }

    /// The frame's uniform: the grid around `camera` over `placement`'s map, the wind at `time_s`
    /// (and at `previous_time_s` the frame before).
    pub fn uniform_data(
        &self,
        camera: DVec3,
        placement: &terrain::Placement,
        (time_s, previous_time_s): (f32, f32),
    ) -> shader::Grass {
        let s = &self.settings;
        let cell = f64::from(s.cell_m);
        let half = i64::from(self.side / 2);
        let local = |world: f64, origin: f64| {
            let along = world - origin;
            let first = (along / cell).floor() as i64 - half;
            let corner = first as f64 * cell - along;
            (
                first.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32,
                corner as f32,
            )
        };
        let (fx, cx) = local(camera.x, placement.origin_m.0);
        let (fz, cz) = local(camera.z, placement.origin_m.1);
        let yaw = s.wind_yaw_deg.to_radians();
        shader::Grass {
            first_cell: [fx, fz],
            cells: self.side as i32,
            max_blades: s.max_blades as i32,
            corner_m: [cx, cz],
            cell_m: s.cell_m,
            radius_m: s.radius_m,
            blade_height_m: s.blade_height_m.max(0.0),
            blade_width_m: s.blade_width_m.max(0.0),
            full_density_m: s.full_density_m.max(1e-3),
            time_s,
            wind_direction: [-yaw.sin(), -yaw.cos()],
            wind_strength: s.wind_strength,
            gust_speed: s.gust_speed,
            translucency: s.translucency,
            exclusion_count: self.exclusion_count,
            previous_time_s,
            _pad: 0,
        }
    }

    /// Writes the frame's uniform and empties the blade count.
    pub fn prepare(
        &self,
        queue: &wgpu::Queue,
        camera: &Camera,
        placement: &terrain::Placement,
        time_s: f32,
    ) {
        let previous = self.prepared_time_s.replace(Some(time_s)).unwrap_or(time_s);
        let data = self.uniform_data(camera.position, placement, (time_s, previous));
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&data));
        let draw: GrassDraw = [BLADE_VERTICES, 0, 0, 0];
        queue.write_buffer(&self.draw_args, 0, bytemuck::cast_slice(&draw));
    }

    /// Records the blades' generation (after the terrain's uniform is written).
    pub fn record_generate(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("grass.generate"),
            timestamp_writes: timestamps,
        });
        pass.set_pipeline(&self.generate);
        pass.set_bind_group(0, &self.generate_group, &[]);
        let groups = self.side.div_ceil(8);
        pass.dispatch_workgroups(groups, groups, 1);
    }

    /// Blades drawn in the last submitted frame (waits for the GPU; for tests and the report).
    pub fn read_blade_count(&self, gpu: &Gpu) -> u32 {
        let bytes = crate::gpu::read_buffer(gpu, &self.draw_args);
        let draw: GrassDraw = bytemuck::pod_read_unaligned(&bytes);
        draw[1]
    }
}

impl GBufferDraw for Grass {
    fn draw(&self, pass: &mut wgpu::RenderPass<'_>, _: &GpuScene, frame_group: &wgpu::BindGroup) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, frame_group, &[]);
        pass.set_bind_group(1, &self.draw_group, &[]);
        pass.draw_indirect(&self.draw_args, 0);
    }
}

/// The objects' footprints (world x and z bounds of every drawn sub-mesh, widened by 10 cm) as
/// `[min x, min z, max x, max z]` in metres from the terrain's first sample.
fn exclusions(scene: &GpuScene, placement: &terrain::Placement) -> Vec<[f32; 4]> {
    const MARGIN: f64 = 0.1;
    let (ox, oz) = placement.origin_m;
    scene
        .deferred_draws
        .iter()
        .chain(&scene.forward_draws)
        .map(|draw| {
            let (lo, hi) = scene.world_bounds(draw);
            [
                (lo.x - ox - MARGIN) as f32,
                (lo.z - oz - MARGIN) as f32,
                (hi.x - ox + MARGIN) as f32,
                (hi.z - oz + MARGIN) as f32,
            ]
        })
        .collect()
}
