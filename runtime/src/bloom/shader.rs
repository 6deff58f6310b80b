//! What the bloom's shaders see: the bind-group layout and program of its passes and the GPU struct
//! they read (declared in WGSL too, under the same name; a test in `crate::programs` compares the two
//! field by field).

use bytemuck::{Pod, Zeroable};

use crate::frame_data::gpu_struct;
use crate::shaders::{GroupLayout, Program, Resource, ShaderFile, binding, shader_file};

const FULLSCREEN: ShaderFile = shader_file("common/fullscreen.wgsl");
const CHAIN_WGSL: ShaderFile = shader_file("bloom/chain.wgsl");
const COMPOSITE_WGSL: ShaderFile = shader_file("bloom/composite.wgsl");

/// One pass of the chain: its parameters and the level it reads.
pub const BLOOM: GroupLayout = GroupLayout {
    label: "bloom",
    bindings: &[
        binding("bloom", Resource::Uniform("BloomPass")),
        binding("bloom_source", Resource::Texture),
        binding("bloom_sampler", Resource::Sampler),
    ],
};
/// The composite: [`BLOOM`] and the frame's HDR target.
pub const BLOOM_COMPOSITE: GroupLayout = GroupLayout {
    label: "bloom.composite",
    bindings: &[
        binding("bloom", Resource::Uniform("BloomPass")),
        binding("bloom_source", Resource::Texture),
        binding("bloom_sampler", Resource::Sampler),
        binding("bloom_hdr", Resource::Texture),
    ],
};

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct BloomPass {
        pub source_texel: [f32; 2],
        pub target_texel: [f32; 2],
        pub radius: f32,
        pub scale: f32,
        pub keep: f32,
        pub _pad1: f32,
    }
}
const _: () = assert!(std::mem::size_of::<BloomPass>() == 32);

impl Program {
    /// The chain's down- and upsamples.
    pub fn bloom() -> Self {
        Program {
            label: "bloom",
            files: vec![FULLSCREEN, CHAIN_WGSL],
            groups: vec![BLOOM],
        }
    }

    /// The composite into the display's HDR target.
    pub fn bloom_composite() -> Self {
        Program {
            label: "bloom.composite",
            files: vec![FULLSCREEN, COMPOSITE_WGSL],
            groups: vec![BLOOM_COMPOSITE],
        }
    }
}

/// Every variant of the bloom's programs (for the validation tests and the shader cache's key).
pub(crate) fn programs() -> Vec<Program> {
    vec![Program::bloom(), Program::bloom_composite()]
}

/// Its GPU structs' layouts, from their Rust declarations.
#[cfg(test)]
pub(crate) fn structs() -> Vec<crate::frame_data::StructLayout> {
    use crate::frame_data::layout;
    vec![layout::<BloomPass>()]
}
