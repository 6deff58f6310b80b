//! What the reflective shadow map's shaders see: the bind-group layouts and programs of its passes
//! and the GPU structs they read (each declared in WGSL too, under the same name; a test in
//! `crate::programs` compares the two field by field).

use bytemuck::{Pod, Zeroable};

use crate::frame_data::gpu_struct;
use crate::shaders::{
    FRAME, GroupLayout, MATERIAL, Program, Resource, ShaderFile, binding, shader_file,
};

const OBJECT_WGSL: ShaderFile = shader_file("common/object.wgsl");
const RSM_MAP: ShaderFile = shader_file("rsm/map.wgsl");
const RSM_GATHER_WGSL: ShaderFile = shader_file("rsm/gather.wgsl");
const RSM_RESOLVE_WGSL: ShaderFile = shader_file("rsm/resolve.wgsl");
const RSM_BLUR_WGSL: ShaderFile = shader_file("rsm/blur.wgsl");

/// What the deferred lighting reads of the bounce light (only with a reflective shadow map).
pub const LIGHTING_INDIRECT: GroupLayout = GroupLayout {
    label: "lighting.indirect",
    bindings: &[binding("rsm_indirect", Resource::Texture)],
};
/// The reflective shadow map's pass: its view and the sun's light (after the frame and material groups).
pub const RSM_VIEW: GroupLayout = GroupLayout {
    label: "rsm.view",
    bindings: &[binding("rsm", Resource::Uniform("Rsm"))],
};
/// The reflective shadow map's gather: the map, the G-buffer's surfaces, the gathered target it writes.
pub const RSM_GATHER: GroupLayout = GroupLayout {
    label: "rsm.gather",
    bindings: &[
        binding("rsm", Resource::Uniform("Rsm")),
        binding("frame", Resource::Uniform("Frame")),
        binding("gbuffer_depth", Resource::DepthTexture),
        binding("gbuffer_normal", Resource::Texture),
        binding("rsm_radiosity", Resource::Texture),
        binding("rsm_normal", Resource::Texture),
        binding("rsm_depth", Resource::DepthTexture),
        binding("rsm_gathered_out", Resource::StorageTexture),
        crate::shaders::FINITE_COUNTERS,
    ],
};
/// One direction of the reflective shadow map's blur at the gathered resolution.
pub const RSM_BLUR: GroupLayout = GroupLayout {
    label: "rsm.blur",
    bindings: &[
        binding("rsm", Resource::Uniform("Rsm")),
        binding("frame", Resource::Uniform("Frame")),
        binding("gbuffer_depth", Resource::DepthTexture),
        binding("gbuffer_normal", Resource::Texture),
        binding("rsm_blur_in", Resource::Texture),
        binding("rsm_blur_out", Resource::StorageTexture),
    ],
};
/// The reflective shadow map's resolve: the gathered target filtered and upsampled over the frame.
pub const RSM_RESOLVE: GroupLayout = GroupLayout {
    label: "rsm.resolve",
    bindings: &[
        binding("rsm", Resource::Uniform("Rsm")),
        binding("frame", Resource::Uniform("Frame")),
        binding("gbuffer_depth", Resource::DepthTexture),
        binding("gbuffer_normal", Resource::Texture),
        binding("rsm_gathered", Resource::Texture),
        binding("rsm_indirect_out", Resource::StorageTexture),
    ],
};

/// Most samples of the reflective shadow map's gather pattern (`RSM_MAX_SAMPLES` in
/// `shaders/rsm/uniform.wgsl`).
pub const MAX_RSM_SAMPLES: usize = 256;

gpu_struct! {
    /// The reflective shadow map's frame uniform (`shaders/rsm/uniform.wgsl` documents each field).
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Pod, Zeroable)]
    pub struct Rsm {
        pub clip_from_world: [[f32; 4]; 4],
        pub world_from_clip: [[f32; 4]; 4],
        pub illuminance: [f32; 3],
        pub texel_area_m2: f32,
        pub radius_texels: f32,
        pub min_distance_m: f32,
        pub _pad0: [f32; 2],
        pub resolution: u32,
        pub sample_count: u32,
        pub resolution_divisor: u32,
        pub _pad1: u32,
        pub low_size: [u32; 2],
        pub full_size: [u32; 2],
        pub samples: [[f32; 4]; MAX_RSM_SAMPLES],
    }
}

impl Program {
    /// The reflective shadow map's pass (`vs_rsm`, `fs_rsm`): frame, material, then its view.
    pub fn rsm_map() -> Self {
        Program {
            label: "rsm.map",
            files: vec![OBJECT_WGSL, RSM_MAP],
            groups: vec![FRAME, MATERIAL, RSM_VIEW],
        }
    }

    /// The reflective shadow map's gather (`cs_gather`).
    pub fn rsm_gather() -> Self {
        Program {
            label: "rsm.gather",
            files: vec![RSM_GATHER_WGSL],
            groups: vec![RSM_GATHER],
        }
    }

    /// The reflective shadow map's blur (`cs_blur_across`, `cs_blur_down`).
    pub fn rsm_blur() -> Self {
        Program {
            label: "rsm.blur",
            files: vec![RSM_BLUR_WGSL],
            groups: vec![RSM_BLUR],
        }
    }

    /// The reflective shadow map's resolve (`cs_resolve`).
    pub fn rsm_resolve() -> Self {
        Program {
            label: "rsm.resolve",
            files: vec![RSM_RESOLVE_WGSL],
            groups: vec![RSM_RESOLVE],
        }
    }
}

/// Every variant of the reflective shadow map's programs (for the validation tests and the shader cache's key).
pub(crate) fn programs() -> Vec<Program> {
    vec![
        Program::rsm_map(),
        Program::rsm_gather(),
        Program::rsm_blur(),
        Program::rsm_resolve(),
    ]
}

/// Its GPU structs' layouts, from their Rust declarations.
#[cfg(test)]
pub(crate) fn structs() -> Vec<crate::frame_data::StructLayout> {
    use crate::frame_data::layout;
    vec![layout::<Rsm>()]
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_wgsl_sample_limit_is_the_rust_one() {
        let value = crate::shaders::wgsl_constant(&super::Program::rsm_gather(), "RSM_MAX_SAMPLES");
        assert_eq!(value, Some(super::MAX_RSM_SAMPLES as u32));
    }
}
