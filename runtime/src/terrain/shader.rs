//! What the terrain's shaders see: the bind-group layouts and programs of its passes and the GPU
//! structs they read (each declared in WGSL too, under the same name; a test in `crate::programs`
//! compares the two field by field).

use bytemuck::{Pod, Zeroable};

use crate::frame_data::gpu_struct;
use crate::rsm::shader::RSM_VIEW;
use crate::shaders::{
    FRAME, GroupLayout, MATERIAL, Program, Resource, ShaderFile, binding, shader_file,
};

const FRAME_WGSL: ShaderFile = shader_file("common/frame.wgsl");
const OBJECT_WGSL: ShaderFile = shader_file("common/object.wgsl");
const SHADOW_VIEW: ShaderFile = shader_file("shadows/view.wgsl");
const TERRAIN_COMMON: ShaderFile = shader_file("terrain/common.wgsl");
const TERRAIN_STATE: ShaderFile = shader_file("terrain/state.wgsl");
const TERRAIN_SELECT: ShaderFile = shader_file("terrain/select.wgsl");
const TERRAIN_FINISH: ShaderFile = shader_file("terrain/finish.wgsl");
const TERRAIN_PATCHES: ShaderFile = shader_file("terrain/patches.wgsl");
const TERRAIN_WGSL: ShaderFile = shader_file("terrain/terrain.wgsl");
const TERRAIN_CASTER_WGSL: ShaderFile = shader_file("terrain/caster.wgsl");
const TERRAIN_RSM: ShaderFile = shader_file("terrain/rsm.wgsl");

/// The terrain's LOD selection and patch generation (compute).
pub const TERRAIN_LOD: GroupLayout = GroupLayout {
    label: "terrain.lod",
    bindings: &[
        binding("terrain", Resource::Uniform("Terrain")),
        binding("terrain_nodes", Resource::Storage("array<vec4<f32>>")),
        binding(
            "lod_counts",
            Resource::StorageReadWrite("array<atomic<u32>, 4>"),
        ),
        binding(
            "lod_lists",
            Resource::StorageReadWrite("array<TerrainNode>"),
        ),
        binding(
            "lod_final",
            Resource::StorageReadWrite("array<TerrainNode>"),
        ),
        binding(
            "patches_visible",
            Resource::StorageReadWrite("array<TerrainNode>"),
        ),
        binding(
            "patches_all",
            Resource::StorageReadWrite("array<TerrainNode>"),
        ),
        binding("lod_draws", Resource::StorageReadWrite("LodDraws")),
    ],
};
/// Between the selection's passes: the counters and the dispatches they size.
pub const TERRAIN_LOD_FINISH: GroupLayout = GroupLayout {
    label: "terrain.lod_finish",
    bindings: &[
        binding("terrain", Resource::Uniform("Terrain")),
        binding(
            "lod_counts",
            Resource::StorageReadWrite("array<atomic<u32>, 4>"),
        ),
        binding(
            "lod_dispatch",
            Resource::StorageReadWrite("array<vec4<u32>, 4>"),
        ),
    ],
};
/// The LOD map as the selection writes it.
pub const TERRAIN_LOD_MAP_OUT: GroupLayout = GroupLayout {
    label: "terrain.lod_map_out",
    bindings: &[binding("lod_map_out", Resource::UintStorageTexture)],
};
/// The LOD map as patch generation reads it.
pub const TERRAIN_LOD_MAP_IN: GroupLayout = GroupLayout {
    label: "terrain.lod_map_in",
    bindings: &[binding("lod_map_in", Resource::UintTexture)],
};
/// What the terrain's draw reads after the frame and material groups.
pub const TERRAIN_DRAW: GroupLayout = GroupLayout {
    label: "terrain.draw",
    bindings: &[
        binding("terrain", Resource::Uniform("Terrain")),
        binding("terrain_heights", Resource::UintTexture),
        binding("terrain_normals", Resource::Texture),
        binding("patches", Resource::Storage("array<TerrainNode>")),
        binding("terrain_sampler", Resource::Sampler),
        binding("ground_albedo", Resource::TextureArray),
        binding("ground_normal", Resource::TextureArray),
    ],
};
/// The terrain's draw into one sun shadow-map layer.
pub const TERRAIN_CASTER: GroupLayout = GroupLayout {
    label: "terrain.caster",
    bindings: &[
        binding("shadow_view", Resource::Uniform("ShadowView")),
        binding("terrain", Resource::Uniform("Terrain")),
        binding("terrain_heights", Resource::UintTexture),
        binding("patches", Resource::Storage("array<TerrainNode>")),
    ],
};

/// Tiles of the ground's near scale in one of its far scale (`shaders/terrain/terrain.wgsl`).
pub const FAR_TILES: f32 = 8.0;

/// Levels the terrain's quadtree can have (`shaders/terrain/common.wgsl`).
pub const MAX_TERRAIN_LEVELS: usize = 16;

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct Terrain {
        pub camera_cell: [i32; 2],
        pub last_cell: [i32; 2],
        pub camera_offset_m: [f32; 2],
        pub camera_height_m: f32,
        /// 1 when the ground's layer textures are bound, else 0 (their plain colours).
        pub ground_layers: u32,
        pub spacing_m: f32,
        pub height_scale_m: f32,
        pub height_offset_m: f32,
        pub _pad1: f32,
        pub pixels_per_tan: f32,
        pub pixel_error: f32,
        pub _pad2: [f32; 2],
        pub level_count: u32,
        pub patch_quads: u32,
        pub node_capacity: u32,
        pub final_capacity: u32,
        pub frustum: [[f32; 4]; 5],
        pub sand_top_m: f32,
        pub snow_line_m: f32,
        pub rock_normal_y: f32,
        pub tile_m: f32,
        /// The camera's x and z, and below its y, modulo the far scale's tile (`tile_m * FAR_TILES`).
        pub tile_offset_m: [f32; 2],
        pub tile_offset_y_m: f32,
        pub _pad3: f32,
        pub levels: [[u32; 4]; MAX_TERRAIN_LEVELS],
    }
}
const _: () = assert!(std::mem::size_of::<Terrain>() == 448);

gpu_struct! {
    /// `wgpu::util::DrawIndexedIndirectArgs`, padded to 32 bytes.
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct DrawArgs {
        pub index_count: u32,
        pub instance_count: u32,
        pub first_index: u32,
        pub base_vertex: i32,
        pub first_instance: u32,
        pub _pad: [u32; 3],
    }
}

gpu_struct! {
    /// The terrain's two indirect draws (`shaders/terrain/state.wgsl`).
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct LodDraws {
        pub visible: DrawArgs,
        pub all: DrawArgs,
    }
}
const _: () = assert!(std::mem::size_of::<LodDraws>() == 64);

/// The LOD selection's counters: nodes in list 0 and 1, final nodes, the list the next pass reads.
pub type LodCounts = [u32; 4];
/// Workgroups (x, y, z, unused) over list 0, list 1, the final nodes in 64s, the final nodes one each.
pub type LodDispatch = [[u32; 4]; 4];

impl Program {
    /// Between the terrain's LOD passes: `lod_finish`.
    pub fn terrain_lod_finish() -> Self {
        Program {
            label: "terrain.lod_finish",
            files: vec![TERRAIN_COMMON, TERRAIN_FINISH],
            groups: vec![TERRAIN_LOD_FINISH],
        }
    }

    /// The terrain's LOD selection: `lod_select`, `lod_map`.
    pub fn terrain_lod() -> Self {
        Program {
            label: "terrain.lod",
            files: vec![TERRAIN_STATE, TERRAIN_SELECT],
            groups: vec![TERRAIN_LOD, TERRAIN_LOD_MAP_OUT],
        }
    }

    /// The terrain's patch generation: `lod_patches`.
    pub fn terrain_patches() -> Self {
        Program {
            label: "terrain.patches",
            files: vec![TERRAIN_STATE, TERRAIN_PATCHES],
            groups: vec![TERRAIN_LOD, TERRAIN_LOD_MAP_IN],
        }
    }

    /// The terrain into the G-buffer (`vs_terrain`, `fs_terrain`): frame, material, terrain groups.
    pub fn terrain() -> Self {
        Program {
            label: "terrain",
            files: vec![FRAME_WGSL, OBJECT_WGSL, TERRAIN_WGSL],
            groups: vec![FRAME, MATERIAL, TERRAIN_DRAW],
        }
    }

    /// The terrain into the reflective shadow map (`vs_terrain_rsm`, `fs_terrain_rsm`): the terrain's
    /// groups, then the map's view.
    pub fn terrain_rsm() -> Self {
        Program {
            label: "terrain.rsm",
            files: vec![OBJECT_WGSL, TERRAIN_RSM],
            groups: vec![FRAME, MATERIAL, TERRAIN_DRAW, RSM_VIEW],
        }
    }

    /// The terrain into a sun shadow-map layer (`vs_terrain_caster`, depth alone).
    pub fn terrain_caster() -> Self {
        Program {
            label: "terrain.caster",
            files: vec![SHADOW_VIEW, TERRAIN_CASTER_WGSL],
            groups: vec![TERRAIN_CASTER],
        }
    }
}

/// Every variant of the terrain's programs (for the validation tests and the shader cache's key).
pub(crate) fn programs() -> Vec<Program> {
    vec![
        Program::terrain_lod(),
        Program::terrain_lod_finish(),
        Program::terrain_patches(),
        Program::terrain(),
        Program::terrain_caster(),
        Program::terrain_rsm(),
    ]
}

/// Its GPU structs' layouts, from their Rust declarations.
#[cfg(test)]
pub(crate) fn structs() -> Vec<crate::frame_data::StructLayout> {
    use crate::frame_data::layout;
    vec![
        layout::<Terrain>(),
        layout::<DrawArgs>(),
        layout::<LodDraws>(),
    ]
}
