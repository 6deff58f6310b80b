//! What the ocean's shaders see: the bind-group layouts and programs of its passes and the GPU
//! structs they read (each declared in WGSL too, under the same name; a test in `crate::programs`
//! compares the two field by field).

use bytemuck::{Pod, Zeroable};

use crate::frame_data::gpu_struct;
use crate::shaders::{FRAME, GroupLayout, Program, Resource, ShaderFile, binding, shader_file};

const OBJECT_WGSL: ShaderFile = shader_file("common/object.wgsl");
const OCTAHEDRAL: ShaderFile = shader_file("common/octahedral.wgsl");
const OCEAN_COMMON: ShaderFile = shader_file("ocean/common.wgsl");
const OCEAN_SPECTRUM: ShaderFile = shader_file("ocean/spectrum.wgsl");
const OCEAN_FFT: ShaderFile = shader_file("ocean/fft.wgsl");
const OCEAN_SURFACE_WGSL: ShaderFile = shader_file("ocean/surface.wgsl");
const OCEAN_SKY_LIGHT: ShaderFile = shader_file("ocean/sky_light.wgsl");
const OCEAN_AMBIENT_LIGHT: ShaderFile = shader_file("ocean/ambient_light.wgsl");

/// The ocean's simulation: modes to spectra, spectra to fields (`shaders/ocean/spectrum.wgsl`, `fft.wgsl`).
pub const OCEAN_SIMULATE: GroupLayout = GroupLayout {
    label: "ocean.simulate",
    bindings: &[
        binding("ocean", Resource::Uniform("Ocean")),
        binding("modes", Resource::Storage("array<OceanMode>")),
        binding("twiddles", Resource::Storage("array<vec2<f32>>")),
        binding("fft", Resource::StorageReadWrite("array<vec4<f32>>")),
        binding("displacement_out", Resource::StorageTextureArray),
        binding("derivatives_out", Resource::StorageTextureArray),
    ],
};
/// The ocean's surface: its fields, and the scene it lies over (copies of the HDR target and depth);
/// the previous frame's displacement (for its motion; this frame's where none is kept).
pub const OCEAN_SURFACE: GroupLayout = GroupLayout {
    label: "ocean.surface",
    bindings: &[
        binding("ocean", Resource::Uniform("Ocean")),
        binding("ocean_displacement", Resource::TextureArray),
        binding("ocean_derivatives", Resource::TextureArray),
        binding("ocean_sampler", Resource::Sampler),
        binding("ocean_scene_color", Resource::Texture),
        binding("ocean_scene_depth", Resource::DepthTexture),
        binding("ocean_dfg", Resource::Texture),
        binding("ocean_previous_displacement", Resource::TextureArray),
    ],
};
/// The sky the ocean reflects: its uniform and sky-view LUT.
pub const OCEAN_SKY: GroupLayout = GroupLayout {
    label: "ocean.sky",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("skyview_lut", Resource::Lut),
    ],
};

gpu_struct! {
    /// The ocean's uniform (`shaders/ocean/common.wgsl`).
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct Ocean {
        pub fft_size: u32,
        pub cascade_count: u32,
        pub log2_fft_size: u32,
        pub grid_quads: u32,
        pub patch_m: [f32; 4],
        pub slope_variance: [f32; 4],
        pub camera_uv: [[f32; 4]; 2],
        pub time_whole_s: u32,
        pub choppiness: f32,
        pub surface_height_m: f32,
        pub planet_radius_m: f32,
        pub grid_centre_m: [f32; 2],
        pub grid_extent_m: f32,
        pub grid_warp: f32,
        pub absorption_per_m: [f32; 3],
        pub debug_view: f32,
        pub scattering_per_m: [f32; 3],
        pub min_roughness: f32,
        pub time_fraction_s: f32,
        pub _pad: [f32; 3],
    }
}
const _: () = assert!(std::mem::size_of::<Ocean>() == 160);

gpu_struct! {
    /// One mode of an ocean cascade (`shaders/ocean/common.wgsl`).
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct OceanMode {
        pub h0: [f32; 4],
        pub k_omega: [f32; 4],
    }
}

impl Program {
    /// The ocean's simulation: `ocean_spectrum`, `ocean_fft_rows`, `ocean_fft_columns`.
    pub fn ocean_simulate() -> Self {
        Program {
            label: "ocean.simulate",
            files: vec![OCEAN_COMMON, OCEAN_SPECTRUM, OCEAN_FFT],
            groups: vec![OCEAN_SIMULATE],
        }
    }

    /// The ocean's surface (`vs_ocean`, `fs_ocean`); its groups are frame, ocean, then with `shadows`
    /// the shadows and with `sky` the sky's (whose sky-view LUT it reflects; without, the frame's
    /// ambient harmonics).
    pub fn ocean_surface(shadows: bool, sky: bool) -> Self {
        let (shadow_file, shadow_group) = Self::shadow_files(shadows);
        let mut files = vec![OBJECT_WGSL, OCTAHEDRAL, shadow_file];
        match sky {
            true => files.extend([OCEAN_SKY_LIGHT]),
            false => files.push(OCEAN_AMBIENT_LIGHT),
        }
        files.extend([OCEAN_SURFACE_WGSL]);
        Program {
            label: "ocean.surface",
            files,
            groups: [FRAME, OCEAN_SURFACE]
                .into_iter()
                .chain(shadow_group)
                .chain(sky.then_some(OCEAN_SKY))
                .collect(),
        }
    }
}

/// Every variant of the ocean's programs (for the validation tests and the shader cache's key).
pub(crate) fn programs() -> Vec<Program> {
    vec![
        Program::ocean_simulate(),
        Program::ocean_surface(false, false),
        Program::ocean_surface(true, false),
        Program::ocean_surface(false, true),
        Program::ocean_surface(true, true),
    ]
}

/// Its GPU structs' layouts, from their Rust declarations.
#[cfg(test)]
pub(crate) fn structs() -> Vec<crate::frame_data::StructLayout> {
    use crate::frame_data::layout;
    vec![layout::<Ocean>(), layout::<OceanMode>()]
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_wgsl_repeat_period_is_the_rust_one() {
        let value = crate::shaders::wgsl_constant(&super::Program::ocean_simulate(), "REPEAT_S");
        assert_eq!(value.map(f64::from), Some(formats::ocean::REPEAT_S));
    }
}
