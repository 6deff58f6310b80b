//! What the temporal anti-aliasing's shader sees: the bind-group layout and program of its resolve
//! and the GPU struct it reads (declared in WGSL too, under the same name; a test in
//! `crate::programs` compares the two field by field).

use bytemuck::{Pod, Zeroable};

use crate::frame_data::gpu_struct;
use crate::shaders::{
    FINITE_COUNTERS, GroupLayout, Program, Resource, ShaderFile, binding, shader_file,
};

const RESOLVE_WGSL: ShaderFile = shader_file("taa/resolve.wgsl");
const MOTION_WGSL: ShaderFile = shader_file("taa/motion.wgsl");
const STILL_WGSL: ShaderFile = shader_file("taa/still.wgsl");

/// The resolve: the frame's parameters and non-finite counters (its clamp's), its own, the frame
/// just drawn and its depth, the history, the history it writes.
pub const TAA: GroupLayout = GroupLayout {
    label: "taa",
    bindings: &[
        binding("frame", Resource::Uniform("Frame")),
        FINITE_COUNTERS,
        binding("taa", Resource::Uniform("Taa")),
        binding("taa_current", Resource::Texture),
        binding("taa_depth", Resource::DepthTexture),
        binding("taa_previous", Resource::Texture),
        binding("taa_sampler", Resource::Sampler),
        binding("taa_out", Resource::StorageTexture),
    ],
};
/// The surfaces' own motion (`taa.motion`), where the frame has surfaces that move.
pub const TAA_MOTION: GroupLayout = GroupLayout {
    label: "taa.motion",
    bindings: &[binding("taa_motion", Resource::Texture)],
};

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct Taa {
        pub world_from_clip: [[f32; 4]; 4],
        pub clip_from_world: [[f32; 4]; 4],
        pub previous_clip_from_world: [[f32; 4]; 4],
        pub blend: f32,
        pub gamma: f32,
        pub reset: u32,
        pub _pad0: u32,
    }
}
const _: () = assert!(std::mem::size_of::<Taa>() == 208);

impl Program {
    /// The resolve, reading the surfaces' own motion (its second group) when `moving`.
    pub fn taa(moving: bool) -> Self {
        Program {
            label: "taa.resolve",
            files: vec![RESOLVE_WGSL, if moving { MOTION_WGSL } else { STILL_WGSL }],
            groups: if moving {
                vec![TAA, TAA_MOTION]
            } else {
                vec![TAA]
            },
        }
    }
}

/// Every variant of the temporal anti-aliasing's programs (for the validation tests and the shader
/// cache's key).
pub(crate) fn programs() -> Vec<Program> {
    vec![Program::taa(false), Program::taa(true)]
}

/// Its GPU structs' layouts, from their Rust declarations.
#[cfg(test)]
pub(crate) fn structs() -> Vec<crate::frame_data::StructLayout> {
    use crate::frame_data::layout;
    vec![layout::<Taa>()]
}
