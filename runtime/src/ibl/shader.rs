//! What the image-based light's shaders see: the bind-group layouts and programs of its prefilter,
//! of the lighting's lookup and of its measurement, and the GPU struct they read (declared in WGSL
//! too, under the same name; a test in `crate::programs` compares the two field by field).

use bytemuck::{Pod, Zeroable};

use crate::frame_data::gpu_struct;
use crate::shaders::{FRAME, GroupLayout, Program, Resource, ShaderFile, binding, shader_file};

const PREFILTER_WGSL: ShaderFile = shader_file("ibl/prefilter.wgsl");
pub(crate) const IBL_WGSL: ShaderFile = shader_file("ibl/ibl.wgsl");
pub(crate) const NO_IBL_WGSL: ShaderFile = shader_file("ibl/none.wgsl");
const MEASURE_WGSL: ShaderFile = shader_file("ibl/measure.wgsl");
const OBJECT_WGSL: ShaderFile = shader_file("common/object.wgsl");

/// The prefilter of one mip: the sky's LUTs, the ground's radiance, the mip it writes and the one
/// before it (which it averages; mip 0 reads the sky).
pub const IBL_PREFILTER: GroupLayout = GroupLayout {
    label: "ibl.prefilter",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("skyview_lut", Resource::Lut),
        binding("transmittance_lut", Resource::Lut),
        binding("ibl_light", Resource::StorageReadWrite("IblLight")),
        binding("ibl_bake", Resource::Uniform("IblBake")),
        binding("ibl_out", Resource::StorageTextureArray),
        binding("ibl_previous", Resource::TextureArray),
    ],
};
/// What the lighting reads: the radiance cube, its sampler, the split sum's BRDF table, and the sky
/// the cube is made of (read directly by the narrowest lobes).
pub const IBL: GroupLayout = GroupLayout {
    label: "ibl",
    bindings: &[
        binding("ibl_cube", Resource::TextureCube),
        binding("ibl_sampler", Resource::Sampler),
        binding("ibl_dfg", Resource::Texture),
        binding("sky", Resource::Uniform("Sky")),
        binding("skyview_lut", Resource::Lut),
        binding("ibl_light", Resource::Uniform("IblLight")),
    ],
};
/// The measurement's cases and results (after [`FRAME`]'s group and [`IBL`]).
pub const IBL_MEASURE: GroupLayout = GroupLayout {
    label: "ibl.measure",
    bindings: &[
        binding("ibl_cases", Resource::Storage("array<vec4<f32>>")),
        binding(
            "ibl_results",
            Resource::StorageReadWrite("array<vec4<f32>>"),
        ),
    ],
};

gpu_struct! {
    /// One mip's prefilter (`shaders/ibl/prefilter.wgsl`).
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct IblBake {
        pub size: u32,
        pub mip: u32,
        pub mips: u32,
        pub samples: u32,
    }
}

gpu_struct! {
    /// The ground's radiance below the horizon (made by the prefilter's `cs_ground`) and how the
    /// lighting integrates the specular lobe over the cube (`shaders/ibl/ibl.wgsl`).
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct IblLight {
        /// Rgb, nits (w unused).
        pub ground: [f32; 4],
        /// Samples of the lobe per pixel.
        pub samples: u32,
        /// The part of a sample's share of the sphere its read averages over.
        pub share: f32,
        pub _pad0: u32,
        pub _pad1: u32,
    }
}

impl Program {
    /// The sky's radiance cube, mip by mip (`cs_ground`, then `cs_prefilter`).
    pub fn ibl_prefilter() -> Self {
        Program {
            label: "ibl.prefilter",
            files: vec![PREFILTER_WGSL],
            groups: vec![IBL_PREFILTER],
        }
    }

    /// The lighting's ambient specular for given surfaces (`cs_ibl_measure`).
    pub fn ibl_measure() -> Self {
        Program {
            label: "ibl.measure",
            files: vec![OBJECT_WGSL, IBL_WGSL, MEASURE_WGSL],
            groups: vec![FRAME, IBL, IBL_MEASURE],
        }
    }

    /// The lighting's lookup of the ambient's specular light: the cube's, or the harmonics' without
    /// one.
    pub(crate) fn ibl_files(ibl: bool) -> (ShaderFile, Option<GroupLayout>) {
        match ibl {
            true => (IBL_WGSL, Some(IBL)),
            false => (NO_IBL_WGSL, None),
        }
    }
}

/// Every variant of the image-based light's programs (for the validation tests and the shader
/// cache's key).
pub(crate) fn programs() -> Vec<Program> {
    vec![Program::ibl_prefilter(), Program::ibl_measure()]
}

/// Its GPU structs' layouts, from their Rust declarations.
#[cfg(test)]
pub(crate) fn structs() -> Vec<crate::frame_data::StructLayout> {
    use crate::frame_data::layout;
    vec![layout::<IblBake>(), layout::<IblLight>()]
}
