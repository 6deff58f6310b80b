//! What the anti-aliasing's shaders see: the bind-group layout and program of its pass and the GPU
//! struct it reads (declared in WGSL too, under the same name; a test in `crate::programs` compares
//! the two field by field).

use bytemuck::{Pod, Zeroable};

use crate::frame_data::gpu_struct;
use crate::shaders::{GroupLayout, Program, Resource, ShaderFile, binding, shader_file};

const FULLSCREEN: ShaderFile = shader_file("common/fullscreen.wgsl");
const FXAA_WGSL: ShaderFile = shader_file("antialias/fxaa.wgsl");

/// FXAA's pass: its parameters and the tonemapped frame it reads.
pub const FXAA: GroupLayout = GroupLayout {
    label: "antialias.fxaa",
    bindings: &[
        binding("fxaa", Resource::Uniform("Fxaa")),
        binding("fxaa_input", Resource::Texture),
        binding("fxaa_sampler", Resource::Sampler),
    ],
};

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct Fxaa {
        pub texel: [f32; 2],
        pub edge_min: f32,
        pub edge_threshold: f32,
        pub subpixel: f32,
        pub _pad0: f32,
        pub _pad1: f32,
        pub _pad2: f32,
    }
}
const _: () = assert!(std::mem::size_of::<Fxaa>() == 32);

impl Program {
    pub fn fxaa() -> Self {
        Program {
            label: "antialias.fxaa",
            files: vec![FULLSCREEN, FXAA_WGSL],
            groups: vec![FXAA],
        }
    }
}

/// Every variant of the anti-aliasing's programs (for the validation tests and the shader cache's
/// key).
pub(crate) fn programs() -> Vec<Program> {
    vec![Program::fxaa()]
}

/// Its GPU structs' layouts, from their Rust declarations.
#[cfg(test)]
pub(crate) fn structs() -> Vec<crate::frame_data::StructLayout> {
    use crate::frame_data::layout;
    vec![layout::<Fxaa>()]
}
