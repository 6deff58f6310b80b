//! What the sky's shaders see: the bind-group layouts and programs of its passes and the GPU
//! structs they read (each declared in WGSL too, under the same name; a test in `crate::programs`
//! compares the two field by field).

use bytemuck::{Pod, Zeroable};

use crate::frame_data::gpu_struct;
use crate::shaders::{GroupLayout, Program, Resource, ShaderFile, binding, shader_file};

const FRAME_WGSL: ShaderFile = shader_file("common/frame.wgsl");
const FULLSCREEN: ShaderFile = shader_file("common/fullscreen.wgsl");
const TRANSMITTANCE: ShaderFile = shader_file("sky/transmittance.wgsl");
const MULTISCATTERING: ShaderFile = shader_file("sky/multiscattering.wgsl");
const SKYVIEW_LUT: ShaderFile = shader_file("sky/skyview_lut.wgsl");
const SKYVIEW_RESIDUAL: ShaderFile = shader_file("sky/skyview_residual.wgsl");
const SKYVIEW_RESOLVE: ShaderFile = shader_file("sky/skyview_resolve.wgsl");
const AERIAL: ShaderFile = shader_file("sky/aerial.wgsl");
const SKY_PROBE_WGSL: ShaderFile = shader_file("sky/probe.wgsl");
const SKY_BACKGROUND_WGSL: ShaderFile = shader_file("sky/background.wgsl");
const SKY_AMBIENT_WGSL: ShaderFile = shader_file("sky/ambient.wgsl");

pub const SKY_TRANSMITTANCE: GroupLayout = GroupLayout {
    label: "sky.transmittance",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("transmittance_out", Resource::LutStorage),
    ],
};
pub const SKY_MULTISCATTERING: GroupLayout = GroupLayout {
    label: "sky.multiscattering",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("transmittance_lut", Resource::Lut),
        binding("previous_order", Resource::Lut),
        binding("previous_sum", Resource::Lut),
        binding("order_out", Resource::LutStorage),
        binding("sum_out", Resource::LutStorage),
    ],
};
pub const SKY_VIEW: GroupLayout = GroupLayout {
    label: "sky.skyview",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("transmittance_lut", Resource::Lut),
        binding("multiscattering_lut", Resource::Lut),
        binding("skyview_out", Resource::LutStorage),
        binding("skyview_gain_out", Resource::LutStorage),
        binding("skyview_arriving_out", Resource::LutStorage),
    ],
};
pub const SKY_VIEW_RESIDUAL: GroupLayout = GroupLayout {
    label: "sky.skyview_residual",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("transmittance_lut", Resource::Lut),
        binding("multiscattering_lut", Resource::Lut),
        binding("skyview_arriving", Resource::Lut),
        binding("residual_out", Resource::LutStorage),
    ],
};
pub const SKY_VIEW_RESOLVE: GroupLayout = GroupLayout {
    label: "sky.skyview_resolve",
    bindings: &[
        binding("skyview_raw", Resource::Lut),
        binding("skyview_gain", Resource::Lut),
        binding("skyview_residual", Resource::Lut),
        binding("skyview_out", Resource::LutStorage),
    ],
};
pub const SKY_BACKGROUND: GroupLayout = GroupLayout {
    label: "sky.background",
    bindings: &[
        binding("frame", Resource::Uniform("Frame")),
        binding("sky", Resource::Uniform("Sky")),
        binding("skyview_lut", Resource::Lut),
        binding("transmittance_lut", Resource::Lut),
        binding("lut_sampler", Resource::Sampler),
        binding("gbuffer_depth", Resource::DepthTexture),
        binding("star_map", Resource::TextureCube),
        binding("aerial_volume", Resource::Texture3d),
        crate::shaders::FINITE_COUNTERS,
    ],
};
pub const SKY_AERIAL: GroupLayout = GroupLayout {
    label: "sky.aerial",
    bindings: &[
        binding("frame", Resource::Uniform("Frame")),
        binding("sky", Resource::Uniform("Sky")),
        binding("transmittance_lut", Resource::Lut),
        binding("multiscattering_lut", Resource::Lut),
        binding("aerial_out", Resource::StorageTexture3d),
    ],
};
pub const SKY_AMBIENT: GroupLayout = GroupLayout {
    label: "sky.ambient",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("skyview_lut", Resource::Lut),
        binding("transmittance_lut", Resource::Lut),
        binding(
            "sky_ambient",
            Resource::StorageReadWrite("array<vec4<f32>, 9>"),
        ),
    ],
};
pub const SKY_PROBE: GroupLayout = GroupLayout {
    label: "sky.probe",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("skyview_lut", Resource::Lut),
        binding("probe_directions", Resource::Storage("array<vec4<f32>>")),
        binding(
            "probe_radiance",
            Resource::StorageReadWrite("array<vec4<f32>>"),
        ),
    ],
};

gpu_struct! {
    /// The atmosphere, observer and sample counts of the sky programs (`shaders/sky/atmosphere.wgsl`):
    /// kilometres and per kilometre; `sun_direction` is a unit vector in the observer's frame (+Y up).
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Pod, Zeroable)]
    pub struct Sky {
        pub rayleigh_scattering: [f32; 3],
        pub bottom_radius: f32,
        pub ozone_absorption: [f32; 3],
        pub top_radius: f32,
        pub ground_albedo: [f32; 3],
        pub mie_scattering: f32,
        pub mie_absorption: f32,
        pub mie_g: f32,
        pub rayleigh_scale_height: f32,
        pub mie_scale_height: f32,
        pub ozone_center: f32,
        pub ozone_half_width: f32,
        pub observer_altitude: f32,
        pub transmittance_steps: u32,
        pub sun_direction: [f32; 3],
        pub multiscattering_steps: u32,
        pub skyview_steps: u32,
        /// 0 leaves the multiple-scattering term out.
        pub multiscattering_enabled: u32,
        /// The sun's illuminance at the top of the atmosphere, lux.
        pub sun_illuminance: f32,
        /// Radians.
        pub sun_angular_radius: f32,
        /// Nits of a star-map texel of 1.
        pub star_radiance: f32,
        /// Legendre moments 1 and 2 of the Mie phase function.
        pub mie_k1: f32,
        pub mie_k2: f32,
        /// Depth of the aerial-perspective volume, km; 0 when it is off.
        pub aerial_distance_km: f32,
        /// The Mie lobe's forward fraction past the field's bands (its Legendre moment 3; delta-M).
        pub mie_forward: f32,
        /// Henyey-Greenstein samples per texel of the observer's field correction.
        pub skyview_residual_samples: u32,
        pub _pad: [u32; 2],
        /// Rotation from world directions to the star map's frame (`formats::time_of_day`), as
        /// WGSL's `mat3x3<f32>`: three columns, each padded to 16 bytes.
        pub stars_from_world: [[f32; 4]; 3],
    }
}

/// Spherical-harmonic terms a texel of the sky's multiple-scattering LUT holds (its field's six terms
/// even across the sun's vertical plane: `shaders/sky/multiscattering_lookup.wgsl`).
pub const FIELD_TERMS: u32 = 6;

impl Program {
    pub fn sky_transmittance() -> Self {
        Program {
            label: "sky.transmittance",
            files: vec![TRANSMITTANCE],
            groups: vec![SKY_TRANSMITTANCE],
        }
    }

    pub fn sky_multiscattering() -> Self {
        Program {
            label: "sky.multiscattering",
            files: vec![MULTISCATTERING],
            groups: vec![SKY_MULTISCATTERING],
        }
    }

    pub fn sky_view() -> Self {
        Program {
            label: "sky.skyview",
            files: vec![SKYVIEW_LUT],
            groups: vec![SKY_VIEW],
        }
    }

    pub fn sky_view_residual() -> Self {
        Program {
            label: "sky.skyview_residual",
            files: vec![SKYVIEW_RESIDUAL],
            groups: vec![SKY_VIEW_RESIDUAL],
        }
    }

    pub fn sky_view_resolve() -> Self {
        Program {
            label: "sky.skyview_resolve",
            files: vec![SKYVIEW_RESOLVE],
            groups: vec![SKY_VIEW_RESOLVE],
        }
    }

    pub fn sky_aerial() -> Self {
        Program {
            label: "sky.aerial",
            files: vec![FRAME_WGSL, AERIAL],
            groups: vec![SKY_AERIAL],
        }
    }

    pub fn sky_probe() -> Self {
        Program {
            label: "sky.probe",
            files: vec![SKY_PROBE_WGSL],
            groups: vec![SKY_PROBE],
        }
    }

    pub fn sky_background() -> Self {
        Program {
            label: "sky.background",
            files: vec![FULLSCREEN, SKY_BACKGROUND_WGSL],
            groups: vec![SKY_BACKGROUND],
        }
    }

    pub fn sky_ambient() -> Self {
        Program {
            label: "sky.ambient",
            files: vec![SKY_AMBIENT_WGSL],
            groups: vec![SKY_AMBIENT],
        }
    }
}

/// Every variant of the sky's programs (for the validation tests and the shader cache's key).
pub(crate) fn programs() -> Vec<Program> {
    vec![
        Program::sky_transmittance(),
        Program::sky_multiscattering(),
        Program::sky_view(),
        Program::sky_view_residual(),
        Program::sky_view_resolve(),
        Program::sky_aerial(),
        Program::sky_probe(),
        Program::sky_background(),
        Program::sky_ambient(),
    ]
}

/// Its GPU structs' layouts, from their Rust declarations.
#[cfg(test)]
pub(crate) fn structs() -> Vec<crate::frame_data::StructLayout> {
    use crate::frame_data::layout;
    vec![layout::<Sky>()]
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_wgsl_field_terms_are_the_rust_ones() {
        let value =
            crate::shaders::wgsl_constant(&super::Program::sky_multiscattering(), "FIELD_TERMS");
        assert_eq!(value, Some(super::FIELD_TERMS));
    }
}
