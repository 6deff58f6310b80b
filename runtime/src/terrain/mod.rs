//! Terrain: the pack's height map drawn through a quadtree whose level of detail is chosen on the GPU
//! every frame (after Far Cry 5's terrain, GDC 2018), with no per-node CPU work.
//!
//! ```text
//! lod_select x levels (ping-pong node lists, coarsest first) -> lod_map (each final node's level
//!   into the finest grid) -> lod_patches (frustum cull, neighbour levels) -> indirect draws
//! ```
//!
//! A node splits while its geometric error (baked: the largest vertical distance between its patch and
//! the full-resolution surface, `formats::pack::LodLevel`) seen from its nearest point spans more than
//! `TerrainSettings::pixel_error` pixels. Nodes outside the frustum never split. Every final node is a
//! patch of `patch_quads^2` quads; vertices on an edge shared with a coarser neighbour move onto that
//! neighbour's vertices (`shaders/terrain/patch.wgsl`), so no crack can open. The camera's list is drawn
//! into the G-buffer, the whole list into the sun's shadow maps.
//!
//! Created only when the pack has a terrain: a pack without one has none of these resources.

pub mod measure;
pub mod shader;

use formats::pack::{self, Pack};
use glam::{DVec3, Mat4};

use crate::Gpu;
use crate::camera::Camera;
use crate::gbuffer::GBufferDraw;
use crate::gpu::{buffer, read_buffer};
use crate::scene::GpuScene;
use crate::shaders::Program;
use crate::shadows::pass::{CasterStages, SunCaster, caster_pipeline};
use shader::{LodDispatch, LodDraws, MAX_TERRAIN_LEVELS};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TerrainSettings {
    /// False: no terrain (nor grass) even where the pack has one.
    pub enabled: bool,
    /// Pixels of geometric error a node may show before it splits (the LOD threshold).
    pub pixel_error: f32,
    /// Nodes each of the two selection lists holds; a full list stops splitting (never a hole).
    pub list_capacity: u32,
    /// Sand up to this height, metres: the shore; where the pack's terrain gives none (its file's
    /// `sandTop`).
    pub sand_top_m: f32,
    /// Snow from this height, metres (on slopes gentler than `rock_normal_y`); where the pack's
    /// terrain gives none (`snowLine`).
    pub snow_line_m: f32,
    /// Rock where the surface normal's y falls below this (0.7: slopes steeper than about 45 degrees).
    pub rock_normal_y: f32,
    /// Metres one repeat of the ground's layer textures and the terrain material's spans near the
    /// camera (far away the layers repeat every `FAR_TILES` of it).
    pub tile_m: f32,
}

impl Default for TerrainSettings {
    fn default() -> Self {
        TerrainSettings {
            enabled: true,
            pixel_error: 1.0,
            list_capacity: 4096,
            sand_top_m: -1.0,
            snow_line_m: 2500.0,
            rock_normal_y: 0.7,
            tile_m: 4.0,
        }
    }
}

/// Where the terrain stands: the pack's placement and quadtree shape (see `formats::pack::Terrain`).
#[derive(Clone, Debug, PartialEq)]
pub struct Placement {
    pub size: (u32, u32),
    pub spacing_m: f64,
    pub height_scale_m: f32,
    pub height_offset_m: f32,
    pub origin_m: (f64, f64),
    pub patch_quads: u32,
    /// Per level, finest first: nodes across, down, and the first node's index in the node buffer.
    pub levels: Vec<[u32; 3]>,
}

impl Placement {
    pub fn of(t: &pack::Terrain) -> Self {
        let mut first = 0;
        let levels = t
            .lod
            .levels
            .iter()
            .map(|l| {
                let level = [l.nodes_x, l.nodes_z, first];
                first += l.nodes_x * l.nodes_z;
                level
            })
            .collect();
        Placement {
            size: (t.height_map.width, t.height_map.height),
            spacing_m: f64::from(t.spacing_m),
            height_scale_m: t.height_scale_m,
            height_offset_m: t.height_offset_m,
            origin_m: (t.origin_m[0], t.origin_m[1]),
            patch_quads: t.lod.patch_quads,
            levels,
        }
    }

    /// Nodes of every level together.
    pub fn node_count(&self) -> u32 {
        self.levels.iter().map(|l| l[0] * l[1]).sum()
    }

    /// The camera's sample cell (column, row) and its offset from that sample, metres.
    pub fn camera_cell(&self, camera: DVec3) -> ([i32; 2], [f32; 2]) {
        let along = |world: f64, origin: f64| {
            let samples = (world - origin) / self.spacing_m;
            let cell = samples.floor().clamp(-1e9, 1e9);
            (cell as i32, ((samples - cell) * self.spacing_m) as f32)
        };
        let (cx, ox) = along(camera.x, self.origin_m.0);
        let (cz, oz) = along(camera.z, self.origin_m.1);
        ([cx, cz], [ox, oz])
    }
}

/// Byte offsets of the indirect draws in the draw buffer.
const DRAW_VISIBLE_OFFSET: u64 = std::mem::offset_of!(LodDraws, visible) as u64;
const DRAW_ALL_OFFSET: u64 = std::mem::offset_of!(LodDraws, all) as u64;
/// Bytes of one node in the node lists and patch lists (`vec4<u32>`).
const NODE_BYTES: u64 = 16;

/// Patches drawn in the last frame whose counts were read back (see [`Terrain::read_counts`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LodCounts {
    /// Final nodes of the selection.
    pub nodes: u32,
    /// Patches in the camera's frustum (drawn into the G-buffer).
    pub visible: u32,
    /// Triangles of the visible patches.
    pub triangles: u64,
}

pub struct Terrain {
    settings: TerrainSettings,
    pub placement: Placement,
    /// The highest point of the surface, metres (world y): the coarsest LOD level's highest node.
    pub highest_m: f32,
    /// Index into the scene's materials.
    material: u32,
    capacity: u32,
    final_capacity: u32,
    /// The frame's `Terrain` uniform (grass reads it too).
    pub(crate) uniform: wgpu::Buffer,
    counts: wgpu::Buffer,
    dispatch: wgpu::Buffer,
    draws: wgpu::Buffer,
    lists: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    select: wgpu::ComputePipeline,
    finish: wgpu::ComputePipeline,
    lod_map: wgpu::ComputePipeline,
    patches: wgpu::ComputePipeline,
    lod_group: wgpu::BindGroup,
    finish_group: wgpu::BindGroup,
    map_out_group: wgpu::BindGroup,
    map_in_group: wgpu::BindGroup,
    draw_pipeline: wgpu::RenderPipeline,
    draw_group: wgpu::BindGroup,
    draw_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    caster_layout: wgpu::BindGroupLayout,
    /// Heights (`R16Uint`) and normals (`Rg8Snorm`, mipmapped), for the casters' groups and grass.
    pub(crate) heights_view: wgpu::TextureView,
    pub(crate) normals_view: wgpu::TextureView,
    /// The ground's layers: albedo with roughness, and normals, each a four-layer array.
    ground: [wgpu::TextureView; 2],
    /// Whether `ground` holds the pack's layers (else 1x1 stand-ins, and the layers' plain colours).
    has_ground: bool,
    /// Sand top and snow line, metres: the pack's, else the settings'.
    lines_m: (f32, f32),
    patches_all: wgpu::Buffer,
    caster: Option<Caster>,
    /// The draw into the reflective shadow map, when there is one: its pipeline and the draw group
    /// over every selected patch.
    rsm: Option<(wgpu::RenderPipeline, wgpu::BindGroup)>,
    /// Bytes of textures and buffers the terrain holds.
    pub gpu_bytes: u64,
    /// BC bytes of the ground's layer textures written from the pack (the renderer counts them with
    /// the scene's uploads).
    pub ground_upload_bytes: u64,
}

/// The terrain's draw into the sun's shadow maps: one group per layer.
struct Caster {
    pipeline: wgpu::RenderPipeline,
    groups: Vec<wgpu::BindGroup>,
}

/// The patch grid's triangles: `quads^2` quads, each split along its (i, j)-(i+1, j+1) diagonal as the
/// baked error assumes; vertices numbered row-major over `(quads + 1)^2`.
pub fn patch_indices(quads: u32) -> Vec<u16> {
    let row = quads + 1;
    let mut out = Vec::with_capacity((quads * quads * 6) as usize);
    for j in 0..quads {
        for i in 0..quads {
            let a = j * row + i;
            let (b, c, d) = (a + 1, a + row, a + row + 1);
            out.extend([a, b, d, a, d, c].map(|v| v as u16));
        }
    }
    out
}

/// Planes of the frustum of `clip_from_world` (reversed Z, infinite far): left, right, bottom, top,
/// near, each `[nx, ny, nz, d]` with unit normal, inside where `n . p + d >= 0`.
pub fn frustum_planes(clip_from_world: &Mat4) -> [[f32; 4]; 5] {
    let m = clip_from_world.transpose();
    let (r0, r1, r2, r3) = (m.x_axis, m.y_axis, m.z_axis, m.w_axis);
    [r3 + r0, r3 - r0, r3 + r1, r3 - r1, r3 - r2].map(|p| {
        let len = p.truncate().length();
        (p / len.max(f32::MIN_POSITIVE)).to_array()
    })
}

/// The highest of the nodes' highest heights in a level's blob ([`pack::LodLevel::blob`]); NaN when
/// there is none.
fn highest_node(blob: &[u8]) -> f32 {
    blob.chunks_exact(pack::LOD_NODE_BYTES as usize)
        .map(|node| f32::from_le_bytes([node[4], node[5], node[6], node[7]]))
        .filter(|h| h.is_finite())
        .fold(f32::NAN, f32::max)
}

impl Terrain {
    /// Uploads the pack's terrain (heights from its tiles, normals, LOD nodes) and builds the passes.
    pub fn new<B: AsRef<[u8]>>(
        gpu: &Gpu,
        pack: &Pack<B>,
        terrain: &pack::Terrain,
        scene: &GpuScene,
        frame_layout: &wgpu::BindGroupLayout,
        settings: &TerrainSettings,
    ) -> Result<Self, pack::PackError> {
        let device = &gpu.device;
        let placement = Placement::of(terrain);
        let levels = placement.levels.len() as u32;
        if levels as usize > MAX_TERRAIN_LEVELS {
            return Err(pack::PackError::Invalid(format!(
                "terrain {}: {levels} LOD levels, the runtime draws at most {MAX_TERRAIN_LEVELS}",
                terrain.name
            )));
        }
        let max_side = device.limits().max_texture_dimension_2d;
        let (width, height) = placement.size;
        if width > max_side || height > max_side {
            return Err(pack::PackError::Invalid(format!(
                "terrain {}: a {width}x{height} height map; this GPU's textures are at most {max_side} a side",
                terrain.name
            )));
        }
        // The final list holds at most roots + 3/4 of every list's splits (each split adds 3 leaves);
        // one workgroup a final node writes the LOD map, so it stays under the dispatch limit.
        let dispatch_limit = device.limits().max_compute_workgroups_per_dimension;
        let capacity = settings.list_capacity.clamp(
            64,
            (u64::from(dispatch_limit) * 4 / (3 * u64::from(levels))) as u32,
        );
        let final_capacity = 1 + 3 * levels * capacity / 4;

        let mut gpu_bytes = 0;
        let heights = crate::gpu::texture_2d(
            device,
            "terrain.heights",
            (width, height),
            wgpu::TextureFormat::R16Uint,
            wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        );
        let h = &terrain.height_map;
        for (index, &blob) in h.tiles.iter().enumerate() {
            let (origin, size) = h.tile_rect(index as u32);
            write_texels(gpu, &heights, 0, origin, size, 2, pack.blob(blob)?);
        }
        gpu_bytes += h.byte_len();
        let normals = upload_normals(gpu, pack, terrain)?;
        gpu_bytes += pack.blob(terrain.normals)?.len() as u64;
        let (ground, ground_bytes) = upload_ground(gpu, pack, terrain)?;
        gpu_bytes += ground_bytes;
        let node_bytes: Vec<u8> = terrain
            .lod
            .levels
            .iter()
            .map(|l| pack.blob(l.blob))
            .collect::<Result<Vec<_>, _>>()?
            .concat();
        let nodes = buffer(
            device,
            "terrain.nodes",
            node_bytes.len() as u64,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        );
        gpu.queue.write_buffer(&nodes, 0, &node_bytes);
        let highest_m = match terrain.lod.levels.last() {
            Some(coarsest) => highest_node(pack.blob(coarsest.blob)?),
            None => f32::NAN,
        };
        // Nodes that say nothing usable: the highest the samples can encode.
        let highest_m = if highest_m.is_finite() {
            highest_m
        } else {
            placement.height_offset_m + placement.height_scale_m * f32::from(u16::MAX)
        };
        let finest = placement.levels[0];
        let lod_map = crate::gpu::texture_2d(
            device,
            "terrain.lod_map",
            (finest[0], finest[1]),
            wgpu::TextureFormat::R32Uint,
            wgpu::TextureUsages::STORAGE_BINDING | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let lod_map_view = lod_map.create_view(&Default::default());

        let storage = wgpu::BufferUsages::STORAGE;
        let uniform = buffer(
            device,
            "terrain.uniform",
            std::mem::size_of::<shader::Terrain>() as u64,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        );
        let indirect = storage
            | wgpu::BufferUsages::INDIRECT
            | wgpu::BufferUsages::COPY_DST
            | wgpu::BufferUsages::COPY_SRC;
        let counts = buffer(
            device,
            "terrain.lod_counts",
            std::mem::size_of::<shader::LodCounts>() as u64,
            storage | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC,
        );
        let dispatch = buffer(
            device,
            "terrain.lod_dispatch",
            std::mem::size_of::<LodDispatch>() as u64,
            indirect,
        );
        let draws = buffer(
            device,
            "terrain.lod_draws",
            std::mem::size_of::<LodDraws>() as u64,
            indirect,
        );
        let lists = buffer(
            device,
            "terrain.lod_lists",
            2 * u64::from(capacity) * NODE_BYTES,
            storage | wgpu::BufferUsages::COPY_DST,
        );
        let final_bytes = u64::from(final_capacity) * NODE_BYTES;
        let finals = buffer(device, "terrain.lod_final", final_bytes, storage);
        let patches_visible = buffer(device, "terrain.patches_visible", final_bytes, storage);
        let patches_all = buffer(device, "terrain.patches_all", final_bytes, storage);
        gpu_bytes += node_bytes.len() as u64
            + u64::from(finest[0] * finest[1]) * 4
            + 2 * u64::from(capacity) * NODE_BYTES
            + 3 * final_bytes;
        let index_data = patch_indices(placement.patch_quads);
        let indices = buffer(
            device,
            "terrain.patch_indices",
            (index_data.len() * 2) as u64,
            wgpu::BufferUsages::INDEX | wgpu::BufferUsages::COPY_DST,
        );
        gpu.queue
            .write_buffer(&indices, 0, bytemuck::cast_slice(&index_data));

        let compute = wgpu::ShaderStages::COMPUTE;
        let lod_layout = shader::TERRAIN_LOD.create(device, compute);
        let map_out_layout = shader::TERRAIN_LOD_MAP_OUT.create(device, compute);
        let map_in_layout = shader::TERRAIN_LOD_MAP_IN.create(device, compute);
        let lod_group = shader::TERRAIN_LOD.bind_group(
            device,
            &lod_layout,
            &[
                uniform.as_entire_binding(),
                nodes.as_entire_binding(),
                counts.as_entire_binding(),
                lists.as_entire_binding(),
                finals.as_entire_binding(),
                patches_visible.as_entire_binding(),
                patches_all.as_entire_binding(),
                draws.as_entire_binding(),
            ],
        );
        let finish_program = Program::terrain_lod_finish();
        let (finish, finish_group) = finish_program.compute_stage(
            device,
            "lod_finish",
            &[
                uniform.as_entire_binding(),
                counts.as_entire_binding(),
                dispatch.as_entire_binding(),
            ],
        );
        let map_out_group = shader::TERRAIN_LOD_MAP_OUT.bind_group(
            device,
            &map_out_layout,
            &[wgpu::BindingResource::TextureView(&lod_map_view)],
        );
        let map_in_group = shader::TERRAIN_LOD_MAP_IN.bind_group(
            device,
            &map_in_layout,
            &[wgpu::BindingResource::TextureView(&lod_map_view)],
        );
        let lod_program = Program::terrain_lod();
        let lod_layouts = [&lod_layout, &map_out_layout];
        let patch_program = Program::terrain_patches();

        let heights_view = heights.create_view(&Default::default());
        let normals_view = normals.create_view(&Default::default());
        let sampler = terrain_sampler(gpu);
        let draw_layout = shader::TERRAIN_DRAW.create(device, wgpu::ShaderStages::VERTEX_FRAGMENT);
        let draw_group = shader::TERRAIN_DRAW.bind_group(
            device,
            &draw_layout,
            &[
                uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(&heights_view),
                wgpu::BindingResource::TextureView(&normals_view),
                patches_visible.as_entire_binding(),
                wgpu::BindingResource::Sampler(&sampler),
                wgpu::BindingResource::TextureView(&ground[0]),
                wgpu::BindingResource::TextureView(&ground[1]),
            ],
        );
        let draw_pipeline = crate::gbuffer::generated_pipeline(
            device,
            &Program::terrain(),
            &[frame_layout, &scene.material_layout, &draw_layout],
            ("vs_terrain", "fs_terrain"),
            wgpu::PrimitiveTopology::TriangleList,
        );
        let caster_layout = shader::TERRAIN_CASTER.create(device, wgpu::ShaderStages::VERTEX);
        Ok(Terrain {
            highest_m,
            settings: *settings,
            material: terrain.material,
            capacity,
            final_capacity,
            select: lod_program.compute_pipeline(device, &lod_layouts, "lod_select"),
            finish,
            finish_group,
            lod_map: lod_program.compute_pipeline(device, &lod_layouts, "lod_map"),
            patches: patch_program.compute_pipeline(
                device,
                &[&lod_layout, &map_in_layout],
                "lod_patches",
            ),
            placement,
            uniform,
            counts,
            dispatch,
            draws,
            lists,
            index_count: index_data.len() as u32,
            indices,
            lod_group,
            map_out_group,
            map_in_group,
            draw_pipeline,
            draw_group,
            draw_layout,
            sampler,
            caster_layout,
            heights_view,
            normals_view,
            ground,
            has_ground: terrain.layers.is_some(),
            lines_m: (
                terrain.sand_top_m.unwrap_or(settings.sand_top_m),
                terrain.snow_line_m.unwrap_or(settings.snow_line_m),
            ),
            patches_all,
            caster: None,
            rsm: None,
            gpu_bytes,
            ground_upload_bytes: ground_bytes,
        })
    }

    pub fn settings(&self) -> &TerrainSettings {
        &self.settings
    }

    /// Lets the terrain cast into the sun's shadow maps, one group per layer view uniform.
    /// Draws the terrain into the reflective shadow map too (`rsm_view_layout`: the map's view group,
    /// after the frame, material and draw groups).
    pub fn attach_rsm(
        &mut self,
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        material_layout: &wgpu::BindGroupLayout,
        rsm_view_layout: &wgpu::BindGroupLayout,
    ) {
        let group = shader::TERRAIN_DRAW.bind_group(
            device,
            &self.draw_layout,
            &[
                self.uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(&self.heights_view),
                wgpu::BindingResource::TextureView(&self.normals_view),
                self.patches_all.as_entire_binding(),
                wgpu::BindingResource::Sampler(&self.sampler),
                wgpu::BindingResource::TextureView(&self.ground[0]),
                wgpu::BindingResource::TextureView(&self.ground[1]),
            ],
        );
        let pipeline = crate::gbuffer::generated_pipeline_into(
            device,
            &Program::terrain_rsm(),
            &[
                frame_layout,
                material_layout,
                &self.draw_layout,
                rsm_view_layout,
            ],
            ("vs_terrain_rsm", "fs_terrain_rsm"),
            wgpu::PrimitiveTopology::TriangleList,
            &crate::rsm::MAP_TARGETS,
        );
        self.rsm = Some((pipeline, group));
    }

    pub fn attach_sun_shadows(
        &mut self,
        device: &wgpu::Device,
        layer_views: &[&wgpu::Buffer],
        slope_bias: f32,
    ) {
        let groups = layer_views
            .iter()
            .map(|view| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(shader::TERRAIN_CASTER.label),
                    layout: &self.caster_layout,
                    entries: &shader::TERRAIN_CASTER.bind(&[
                        view.as_entire_binding(),
                        self.uniform.as_entire_binding(),
                        wgpu::BindingResource::TextureView(&self.heights_view),
                        self.patches_all.as_entire_binding(),
                    ]),
                })
            })
            .collect();
        let stages = CasterStages {
            label: "terrain.caster",
            program: &Program::terrain_caster(),
            layouts: &[&self.caster_layout],
            vertex: "vs_terrain_caster",
            buffers: &[],
            fragment: None,
        };
        self.caster = Some(Caster {
            pipeline: caster_pipeline(device, stages, slope_bias),
            groups,
        });
    }

    /// The frame's uniform: the camera's cell, the projection's pixel scale, the frustum.
    pub fn uniform_data(
        &self,
        camera: &Camera,
        clip_from_world: &Mat4,
        viewport_height: u32,
    ) -> shader::Terrain {
        let p = &self.placement;
        let s = &self.settings;
        let (cell, offset) = p.camera_cell(camera.position);
        let pixels_per_tan =
            viewport_height as f32 / (2.0 * (camera.fov_y.to_radians() * 0.5).tan());
        // Offsets modulo the far scale's tile line both scales up.
        let tile = f64::from(s.tile_m.max(1e-3));
        let far_tile = tile * f64::from(shader::FAR_TILES);
        let mut levels = [[0; 4]; MAX_TERRAIN_LEVELS];
        for (slot, l) in levels.iter_mut().zip(&p.levels) {
            *slot = [l[0], l[1], l[2], 0];
        }
        shader::Terrain {
            camera_cell: cell,
            last_cell: [p.size.0 as i32 - 1, p.size.1 as i32 - 1],
            camera_offset_m: offset,
            camera_height_m: camera.position.y as f32,
            ground_layers: u32::from(self.has_ground),
            spacing_m: p.spacing_m as f32,
            height_scale_m: p.height_scale_m,
            height_offset_m: p.height_offset_m,
            _pad1: 0.0,
            pixels_per_tan,
            pixel_error: s.pixel_error.max(1e-3),
            _pad2: [0.0; 2],
            level_count: p.levels.len() as u32,
            patch_quads: p.patch_quads,
            node_capacity: self.capacity,
            final_capacity: self.final_capacity,
            frustum: frustum_planes(clip_from_world),
            sand_top_m: self.lines_m.0,
            snow_line_m: self.lines_m.1,
            rock_normal_y: s.rock_normal_y,
            tile_m: tile as f32,
            tile_offset_m: [
                camera.position.x.rem_euclid(far_tile) as f32,
                camera.position.z.rem_euclid(far_tile) as f32,
            ],
            tile_offset_y_m: camera.position.y.rem_euclid(far_tile) as f32,
            _pad3: 0.0,
            levels,
        }
    }

    /// Writes the frame's uniform and resets the selection to the root alone.
    pub fn prepare(
        &self,
        queue: &wgpu::Queue,
        camera: &Camera,
        clip_from_world: &Mat4,
        viewport_height: u32,
    ) {
        let data = self.uniform_data(camera, clip_from_world, viewport_height);
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&data));
        let draw = shader::DrawArgs {
            index_count: self.index_count,
            ..Default::default()
        };
        let draws = LodDraws {
            visible: draw,
            all: draw,
        };
        queue.write_buffer(&self.counts, 0, bytemuck::cast_slice(&[1u32, 0, 0, 0]));
        let dispatch: LodDispatch = [[1, 1, 1, 0], [0, 1, 1, 0], [0, 1, 1, 0], [0, 1, 1, 0]];
        queue.write_buffer(&self.dispatch, 0, bytemuck::cast_slice(&dispatch));
        queue.write_buffer(&self.draws, 0, bytemuck::bytes_of(&draws));
        let root = self.placement.levels.len() as u32 - 1;
        queue.write_buffer(&self.lists, 0, bytemuck::cast_slice(&[0u32, 0, root, 0]));
    }

    /// Records the selection, the LOD map and patch generation (one compute pass).
    pub fn record_lod(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("terrain.lod"),
            timestamp_writes: timestamps,
        });
        // Offsets of `LodDispatch`'s entries: list 0, list 1, final nodes in 64s, one each.
        let dispatch = |k: u64| 16 * k;
        for level in 0..self.placement.levels.len() as u64 {
            pass.set_pipeline(&self.select);
            pass.set_bind_group(0, &self.lod_group, &[]);
            pass.set_bind_group(1, &self.map_out_group, &[]);
            pass.dispatch_workgroups_indirect(&self.dispatch, dispatch(level % 2));
            pass.set_pipeline(&self.finish);
            pass.set_bind_group(0, &self.finish_group, &[]);
            pass.dispatch_workgroups(1, 1, 1);
        }
        pass.set_pipeline(&self.lod_map);
        pass.set_bind_group(0, &self.lod_group, &[]);
        pass.set_bind_group(1, &self.map_out_group, &[]);
        pass.dispatch_workgroups_indirect(&self.dispatch, dispatch(3));
        pass.set_pipeline(&self.patches);
        pass.set_bind_group(1, &self.map_in_group, &[]);
        pass.dispatch_workgroups_indirect(&self.dispatch, dispatch(2));
    }

    /// Reads back the last submitted frame's counts (waits for the GPU; for tests and the report).
    pub fn read_counts(&self, gpu: &Gpu) -> LodCounts {
        let counts: shader::LodCounts =
            bytemuck::pod_read_unaligned(&read_buffer(gpu, &self.counts));
        let draws: LodDraws = bytemuck::pod_read_unaligned(&read_buffer(gpu, &self.draws));
        let visible = draws.visible.instance_count;
        LodCounts {
            nodes: counts[2].min(self.final_capacity),
            visible,
            triangles: u64::from(visible) * u64::from(self.index_count / 3),
        }
    }
}

impl GBufferDraw for Terrain {
    /// The camera's patches.
    fn draw(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        scene: &GpuScene,
        frame_group: &wgpu::BindGroup,
    ) {
        pass.set_pipeline(&self.draw_pipeline);
        pass.set_bind_group(0, frame_group, &[]);
        pass.set_bind_group(1, &scene.materials[self.material as usize], &[]);
        pass.set_bind_group(2, &self.draw_group, &[]);
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint16);
        pass.draw_indexed_indirect(&self.draws, DRAW_VISIBLE_OFFSET);
    }
}

impl crate::rsm::RsmCaster for Terrain {
    /// Every selected patch, in or out of the camera's frustum.
    fn draw_rsm(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        scene: &GpuScene,
        frame_group: &wgpu::BindGroup,
        view_group: &wgpu::BindGroup,
    ) {
        let Some((pipeline, group)) = &self.rsm else {
            return;
        };
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, frame_group, &[]);
        pass.set_bind_group(1, &scene.materials[self.material as usize], &[]);
        pass.set_bind_group(2, group, &[]);
        pass.set_bind_group(3, view_group, &[]);
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint16);
        pass.draw_indexed_indirect(&self.draws, DRAW_ALL_OFFSET);
    }
}

impl SunCaster for Terrain {
    fn draw_sun_layer(&self, pass: &mut wgpu::RenderPass<'_>, layer: usize) {
        let Some(caster) = &self.caster else {
            return;
        };
        let Some(group) = caster.groups.get(layer) else {
            return;
        };
        pass.set_pipeline(&caster.pipeline);
        pass.set_bind_group(0, group, &[]);
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint16);
        pass.draw_indexed_indirect(&self.draws, DRAW_ALL_OFFSET);
    }
}

/// Trilinear, repeating: the normals (which never reach the repeat) and the tiled material textures.
/// Anisotropic on GPUs; not on CPU adapters, where software anisotropic filtering of a terrain seen
/// from above costs seconds a frame.
fn terrain_sampler(gpu: &Gpu) -> wgpu::Sampler {
    let software = gpu.adapter.get_info().device_type == wgpu::DeviceType::Cpu;
    gpu.device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("terrain.sampler"),
        address_mode_u: wgpu::AddressMode::Repeat,
        address_mode_v: wgpu::AddressMode::Repeat,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        mipmap_filter: wgpu::MipmapFilterMode::Linear,
        anisotropy_clamp: if software { 1 } else { 8 },
        ..Default::default()
    })
}

/// The ground's layer textures as two four-layer arrays (albedo with roughness, then normals) and
/// their bytes, or 1x1 stand-ins when the pack has none (the shader then draws the layers' plain
/// colours).
fn upload_ground<B: AsRef<[u8]>>(
    gpu: &Gpu,
    pack: &Pack<B>,
    terrain: &pack::Terrain,
) -> Result<([wgpu::TextureView; 2], u64), pack::PackError> {
    let layers = pack::GROUND_LAYER_COUNT as u32;
    let Some(ground) = &terrain.layers else {
        let stand_in = || {
            crate::gpu::texture_2d_array(
                &gpu.device,
                "terrain.ground_stand_in",
                (1, 1, layers),
                wgpu::TextureFormat::Rgba8Unorm,
                wgpu::TextureUsages::TEXTURE_BINDING,
            )
            .create_view(&Default::default())
        };
        return Ok(([stand_in(), stand_in()], 0));
    };
    let m = pack.manifest();
    let mut stats = crate::scene::UploadStats::default();
    let mut upload = |indices: &[u32; pack::GROUND_LAYER_COUNT], label: &str| {
        let first = &m.textures[indices[0] as usize];
        let array = crate::scene::bc_texture(gpu, first, label, layers);
        for (layer, &index) in indices.iter().enumerate() {
            let texture = &m.textures[index as usize];
            crate::scene::write_mips(gpu, pack, texture, &array, layer as u32, &mut stats)?;
        }
        Ok::<_, pack::PackError>(array.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        }))
    };
    let views = [
        upload(&ground.albedo, "terrain.ground_albedo")?,
        upload(&ground.normal, "terrain.ground_normal")?,
    ];
    Ok((views, stats.texture_bytes))
}

/// Writes `bytes` (rows of `size[0]` texels of `texel_bytes`) into `texture`'s `mip` at `origin`.
fn write_texels(
    gpu: &Gpu,
    texture: &wgpu::Texture,
    mip: u32,
    origin: [u32; 2],
    size: [u32; 2],
    texel_bytes: u32,
    bytes: &[u8],
) {
    gpu.queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: mip,
            origin: wgpu::Origin3d {
                x: origin[0],
                y: origin[1],
                z: 0,
            },
            aspect: wgpu::TextureAspect::All,
        },
        bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(size[0] * texel_bytes),
            rows_per_image: Some(size[1]),
        },
        wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        },
    );
}

/// The baked normals' mip chain as an `Rg8Snorm` texture.
fn upload_normals<B: AsRef<[u8]>>(
    gpu: &Gpu,
    pack: &Pack<B>,
    terrain: &pack::Terrain,
) -> Result<wgpu::Texture, pack::PackError> {
    let (width, height) = (terrain.height_map.width, terrain.height_map.height);
    let mips = 32 - width.max(height).leading_zeros();
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("terrain.normals"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: mips,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rg8Snorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let bytes = pack.blob(terrain.normals)?;
    let mut offset = 0;
    for mip in 0..mips {
        let size = [(width >> mip).max(1), (height >> mip).max(1)];
        let len = (size[0] * size[1] * 2) as usize;
        write_texels(
            gpu,
            &texture,
            mip,
            [0, 0],
            size,
            2,
            &bytes[offset..offset + len],
        );
        offset += len;
    }
    Ok(texture)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_highest_node_bounds_the_surface() {
        let nodes: Vec<u8> = [
            [-3.0_f32, 12.5, 0.1, 0.0],
            [1.0, 840.0, 2.0, 0.0],
            [0.0, f32::NAN, 0.0, 0.0],
        ]
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
        assert_eq!(highest_node(&nodes), 840.0);
        assert!(highest_node(&[]).is_nan());
    }

    #[test]
    fn patch_triangles_split_every_quad_along_its_main_diagonal() {
        let indices = patch_indices(4);
        assert_eq!(indices.len(), 4 * 4 * 6);
        assert!(indices.iter().all(|&v| v < 25));
        // The first quad: corners 0, 1, 5, 6; both triangles share the (0, 0)-(1, 1) diagonal.
        assert_eq!(&indices[..6], &[0, 1, 6, 0, 6, 5]);
    }

    #[test]
    fn frustum_planes_keep_what_is_ahead_and_drop_what_is_behind() {
        let camera = Camera::default();
        let clip_from_world = camera.clip_from_world(16.0 / 9.0);
        let planes = frustum_planes(&clip_from_world);
        let inside = |p: glam::Vec3| {
            planes
                .iter()
                .all(|q| glam::Vec3::from_slice(&q[..3]).dot(p) + q[3] >= 0.0)
        };
        let ahead = camera.forward() * 100.0;
        assert!(inside(ahead));
        assert!(
            inside(camera.forward() * 1e7),
            "the far plane is at infinity"
        );
        assert!(!inside(-ahead), "behind the camera");
        assert!(
            !inside(camera.right() * 100.0),
            "beside it, outside the field of view"
        );
        for q in planes {
            let n = glam::Vec3::from_slice(&q[..3]);
            assert!((n.length() - 1.0).abs() < 1e-5 && q.iter().all(|v| v.is_finite()));
        }
    }

    #[test]
    fn the_camera_cell_is_exact_far_from_the_origin() {
        let placement = Placement {
            size: (1025, 1025),
            spacing_m: 160.0,
            height_scale_m: 0.1,
            height_offset_m: 0.0,
            origin_m: (-81_920.0, -81_920.0),
            patch_quads: 16,
            levels: vec![[64, 64, 0]],
        };
        let camera = glam::DVec3::new(80_000.123, 10.0, -81_919.5);
        let (cell, offset) = placement.camera_cell(camera);
        assert_eq!(cell, [1012, 0]);
        assert!((f64::from(offset[0]) - (80_000.123 - (1012.0 * 160.0 - 81_920.0))).abs() < 1e-3);
        assert!((f64::from(offset[1]) - 0.5).abs() < 1e-6);
    }
}
