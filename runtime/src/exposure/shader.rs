//! What auto exposure's shaders see: the bind-group layout and program of its measure and the GPU
//! structs they read (each declared in WGSL too, under the same name; a test in `crate::programs`
//! compares the two field by field).

use bytemuck::{Pod, Zeroable};

use crate::frame_data::gpu_struct;
use crate::shaders::{GroupLayout, Program, Resource, ShaderFile, binding, shader_file};

const HISTOGRAM_WGSL: ShaderFile = shader_file("exposure/histogram.wgsl");

/// Bins of the luminance histogram (`BINS` in the shader).
pub const BINS: u32 = 128;

/// The measure's two passes: the frame's histogram, then its windowed mean.
pub const EXPOSURE: GroupLayout = GroupLayout {
    label: "exposure",
    bindings: &[
        binding("exposure", Resource::Uniform("Exposure")),
        binding("exposure_hdr", Resource::Texture),
        binding("exposure_bins", Resource::Counters),
        binding(
            "exposure_result",
            Resource::StorageReadWrite("ExposureResult"),
        ),
    ],
};

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct Exposure {
        pub exposure: f32,
        pub min_log2: f32,
        pub bin_log2: f32,
        pub low: f32,
        pub high: f32,
        pub _pad0: f32,
        pub _pad1: f32,
        pub _pad2: f32,
    }
}
const _: () = assert!(std::mem::size_of::<Exposure>() == 32);

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct ExposureResult {
        pub mean_log2: f32,
        pub counted: f32,
        pub pixels: f32,
        pub _pad: f32,
    }
}
const _: () = assert!(std::mem::size_of::<ExposureResult>() == 16);

impl Program {
    pub fn exposure() -> Self {
        Program {
            label: "exposure",
            files: vec![HISTOGRAM_WGSL],
            groups: vec![EXPOSURE],
        }
    }
}

/// Every variant of auto exposure's programs (for the validation tests and the shader cache's key).
pub(crate) fn programs() -> Vec<Program> {
    vec![Program::exposure()]
}

/// Its GPU structs' layouts, from their Rust declarations.
#[cfg(test)]
pub(crate) fn structs() -> Vec<crate::frame_data::StructLayout> {
    use crate::frame_data::layout;
    vec![layout::<Exposure>(), layout::<ExposureResult>()]
}
