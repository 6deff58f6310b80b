//! What the ambient occlusion's shaders see: the bind-group layouts and programs of its passes and
//! the GPU struct they read (declared in WGSL too, `shaders/ao/uniform.wgsl`; a test in
//! `crate::programs` compares the two field by field).

use bytemuck::{Pod, Zeroable};

use crate::frame_data::gpu_struct;
use crate::shaders::{GroupLayout, Program, Resource, ShaderFile, binding, shader_file};

const GTAO_WGSL: ShaderFile = shader_file("ao/gtao.wgsl");
const FILTER_WGSL: ShaderFile = shader_file("ao/filter.wgsl");
const TEMPORAL_WGSL: ShaderFile = shader_file("ao/temporal.wgsl");

/// The horizon search: its parameters, the frame, the G-buffer's depth and normals, the raw
/// visibility it writes.
pub const AO_TRACE: GroupLayout = GroupLayout {
    label: "ao.gtao",
    bindings: &[
        binding("gtao", Resource::Uniform("Gtao")),
        binding("frame", Resource::Uniform("Frame")),
        binding("gbuffer_depth", Resource::DepthTexture),
        binding("gbuffer_normal", Resource::Texture),
        binding("ao_raw_out", Resource::StorageTexture),
    ],
};
/// The spatial filter: the raw visibility in, the filtered one out.
pub const AO_FILTER: GroupLayout = GroupLayout {
    label: "ao.filter",
    bindings: &[
        binding("gtao", Resource::Uniform("Gtao")),
        binding("frame", Resource::Uniform("Frame")),
        binding("gbuffer_depth", Resource::DepthTexture),
        binding("gbuffer_normal", Resource::Texture),
        binding("ao_raw", Resource::Texture),
        binding("ao_out", Resource::StorageTexture),
    ],
};
/// The temporal filter: TAA's matrices, the filtered visibility in, the history before and after.
pub const AO_TEMPORAL: GroupLayout = GroupLayout {
    label: "ao.temporal",
    bindings: &[
        binding("gtao", Resource::Uniform("Gtao")),
        binding("frame", Resource::Uniform("Frame")),
        binding("taa", Resource::Uniform("Taa")),
        binding("gbuffer_depth", Resource::DepthTexture),
        binding("ao_current", Resource::Texture),
        binding("ao_history", Resource::Texture),
        binding("ao_history_out", Resource::StorageTexture),
    ],
};
/// What the deferred lighting reads of it (only with the occlusion pass).
pub const LIGHTING_AO: GroupLayout = GroupLayout {
    label: "lighting.ao",
    bindings: &[binding("ao_visibility", Resource::Texture)],
};

gpu_struct! {
    /// The occlusion's parameters (`shaders/ao/uniform.wgsl` documents each field).
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct Gtao {
        pub size: [u32; 2],
        pub slices: u32,
        pub steps: u32,
        pub radius_m: f32,
        pub fade: f32,
        pub max_pixels: f32,
        pub rotation: f32,
    }
}
const _: () = assert!(std::mem::size_of::<Gtao>() == 32);

impl Program {
    /// The horizon search (`cs_gtao`).
    pub fn ao_gtao() -> Self {
        Program {
            label: "ao.gtao",
            files: vec![GTAO_WGSL],
            groups: vec![AO_TRACE],
        }
    }

    /// The spatial filter (`cs_ao_filter`).
    pub fn ao_filter() -> Self {
        Program {
            label: "ao.filter",
            files: vec![FILTER_WGSL],
            groups: vec![AO_FILTER],
        }
    }
}

impl Program {
    /// The temporal filter (`cs_ao_temporal`).
    pub fn ao_temporal() -> Self {
        Program {
            label: "ao.temporal",
            files: vec![TEMPORAL_WGSL],
            groups: vec![AO_TEMPORAL],
        }
    }
}

/// Every variant of the occlusion's programs (for the validation tests and the shader cache's key).
pub(crate) fn programs() -> Vec<Program> {
    vec![
        Program::ao_gtao(),
        Program::ao_filter(),
        Program::ao_temporal(),
    ]
}

/// Its GPU structs' layouts, from their Rust declarations.
#[cfg(test)]
pub(crate) fn structs() -> Vec<crate::frame_data::StructLayout> {
    use crate::frame_data::layout;
    vec![layout::<Gtao>()]
}
