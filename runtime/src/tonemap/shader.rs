//! What the tonemap's shaders see: the bind-group layouts and programs of its passes and the GPU
//! structs they read (each declared in WGSL too, under the same name; a test in `crate::programs`
//! compares the two field by field).

use bytemuck::{Pod, Zeroable};

use crate::frame_data::gpu_struct;
use crate::shaders::{GroupLayout, Program, Resource, ShaderFile, binding, shader_file};

const FULLSCREEN: ShaderFile = shader_file("common/fullscreen.wgsl");
const TONEMAP_WGSL: ShaderFile = shader_file("tonemap/tonemap.wgsl");

pub const TONEMAP: GroupLayout = GroupLayout {
    label: "tonemap",
    bindings: &[
        binding("tonemap", Resource::Uniform("Tonemap")),
        binding("hdr_texture", Resource::Texture),
    ],
};

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct Tonemap {
        pub mode: u32,
        pub _pad: [u32; 3],
    }
}
const _: () = assert!(std::mem::size_of::<Tonemap>() == 16);

impl Program {
    pub fn tonemap() -> Self {
        Program {
            label: "tonemap",
            files: vec![FULLSCREEN, TONEMAP_WGSL],
            groups: vec![TONEMAP],
        }
    }
}

/// Every variant of the tonemap's programs (for the validation tests and the shader cache's key).
pub(crate) fn programs() -> Vec<Program> {
    vec![Program::tonemap()]
}

/// Its GPU structs' layouts, from their Rust declarations.
#[cfg(test)]
pub(crate) fn structs() -> Vec<crate::frame_data::StructLayout> {
    use crate::frame_data::layout;
    vec![layout::<Tonemap>()]
}
