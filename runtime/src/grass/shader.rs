//! What the grass's shaders see: the bind-group layouts and programs of its passes and the GPU
//! structs they read (each declared in WGSL too, under the same name; a test in `crate::programs`
//! compares the two field by field).

use bytemuck::{Pod, Zeroable};

use crate::frame_data::gpu_struct;
use crate::shaders::{FRAME, GroupLayout, Program, Resource, ShaderFile, binding, shader_file};

const FRAME_WGSL: ShaderFile = shader_file("common/frame.wgsl");
const OBJECT_WGSL: ShaderFile = shader_file("common/object.wgsl");
const TERRAIN_COMMON: ShaderFile = shader_file("terrain/common.wgsl");
const GRASS_COMMON: ShaderFile = shader_file("grass/common.wgsl");
const GRASS_GENERATE_WGSL: ShaderFile = shader_file("grass/generate.wgsl");
const GRASS_BLADE: ShaderFile = shader_file("grass/blade.wgsl");
const GRASS_MOTION: ShaderFile = shader_file("grass/motion.wgsl");

/// Grass blades generated around the camera (compute).
pub const GRASS_GENERATE: GroupLayout = GroupLayout {
    label: "grass.generate",
    bindings: &[
        binding("grass", Resource::Uniform("Grass")),
        binding("terrain", Resource::Uniform("Terrain")),
        binding("terrain_heights", Resource::UintTexture),
        binding("terrain_normals", Resource::Texture),
        binding("blades_out", Resource::StorageReadWrite("array<Blade>")),
        binding("grass_draw", Resource::StorageReadWrite("GrassDraw")),
        binding("grass_exclusions", Resource::Storage("array<vec4<f32>>")),
    ],
};
/// What the blades' draw reads after the frame group.
pub const GRASS_DRAW: GroupLayout = GroupLayout {
    label: "grass.draw",
    bindings: &[
        binding("grass", Resource::Uniform("Grass")),
        binding("terrain", Resource::Uniform("Terrain")),
        binding("blades", Resource::Storage("array<Blade>")),
    ],
};

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct Grass {
        pub first_cell: [i32; 2],
        pub cells: i32,
        pub max_blades: i32,
        pub corner_m: [f32; 2],
        pub cell_m: f32,
        pub radius_m: f32,
        pub blade_height_m: f32,
        pub blade_width_m: f32,
        pub full_density_m: f32,
        pub time_s: f32,
        pub wind_direction: [f32; 2],
        pub wind_strength: f32,
        pub gust_speed: f32,
        pub translucency: f32,
        pub exclusion_count: u32,
        pub previous_time_s: f32,
        pub _pad: u32,
    }
}
const _: () = assert!(std::mem::size_of::<Grass>() == 80);

/// One grass blade in the blade buffer (`shaders/grass/common.wgsl`).
pub const BLADE_BYTES: u64 = 32;

/// `wgpu::util::DrawIndirectArgs`: vertices, instances, first vertex, first instance.
pub type GrassDraw = [u32; 4];

impl Program {
    /// Grass blades around the camera: `grass_generate`.
    pub fn grass_generate() -> Self {
        Program {
            label: "grass.generate",
            files: vec![GRASS_GENERATE_WGSL],
            groups: vec![GRASS_GENERATE],
        }
    }

    /// Grass blades into the G-buffer (`vs_blade`, `fs_blade`): frame and grass groups.
    pub fn grass() -> Self {
        Program {
            label: "grass",
            files: vec![
                FRAME_WGSL,
                OBJECT_WGSL,
                TERRAIN_COMMON,
                GRASS_COMMON,
                GRASS_BLADE,
            ],
            groups: vec![FRAME, GRASS_DRAW],
        }
    }
}

impl Program {
    /// The blades' motion since the previous frame (`vs_blade_motion`, `fs_blade_motion`): frame
    /// and grass groups.
    pub fn grass_motion() -> Self {
        let mut program = Program::grass();
        program.label = "grass.motion";
        program.files.push(GRASS_MOTION);
        program
    }
}

/// Every variant of the grass's programs (for the validation tests and the shader cache's key).
pub(crate) fn programs() -> Vec<Program> {
    vec![
        Program::grass_generate(),
        Program::grass(),
        Program::grass_motion(),
    ]
}

/// Its GPU structs' layouts, from their Rust declarations.
#[cfg(test)]
pub(crate) fn structs() -> Vec<crate::frame_data::StructLayout> {
    use crate::frame_data::layout;
    // The two the GPU alone fills (their buffers are only sized and cleared here), by hand.
    vec![
        layout::<Grass>(),
        (
            "Blade",
            BLADE_BYTES as usize,
            vec![("root", 0), ("shape", 16)],
        ),
        (
            "GrassDraw",
            std::mem::size_of::<GrassDraw>(),
            vec![
                ("vertex_count", 0),
                ("instance_count", 4),
                ("first_vertex", 8),
                ("first_instance", 12),
            ],
        ),
    ]
}
