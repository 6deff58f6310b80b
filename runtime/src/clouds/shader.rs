//! What the clouds's shaders see: the bind-group layouts and programs of its passes and the GPU
//! structs they read (each declared in WGSL too, under the same name; a test in `crate::programs`
//! compares the two field by field).

use bytemuck::{Pod, Zeroable};

use crate::frame_data::gpu_struct;
use crate::shaders::{GroupLayout, Program, Resource, ShaderFile, binding, shader_file};

const FRAME_WGSL: ShaderFile = shader_file("common/frame.wgsl");
const FULLSCREEN: ShaderFile = shader_file("common/fullscreen.wgsl");
const CLOUDS_SKY_LIGHT: ShaderFile = shader_file("clouds/sky_light.wgsl");
const CLOUDS_PLAIN_LIGHT: ShaderFile = shader_file("clouds/plain_light.wgsl");
const CLOUDS_MARCH_WGSL: ShaderFile = shader_file("clouds/march.wgsl");
const CLOUDS_RESOLVE_WGSL: ShaderFile = shader_file("clouds/resolve.wgsl");
const CLOUDS_COMPOSITE_WGSL: ShaderFile = shader_file("clouds/composite.wgsl");
const CLOUDS_MEASURE_WGSL: ShaderFile = shader_file("clouds/measure.wgsl");
const CLOUDS_SHADOW_WGSL: ShaderFile = shader_file("clouds/shadow.wgsl");
const CLOUDS_AMBIENT_WGSL: ShaderFile = shader_file("clouds/ambient.wgsl");

/// The clouds' march: the layer's noise, the scene's depth, and the low-resolution targets it writes.
pub const CLOUDS_MARCH: GroupLayout = GroupLayout {
    label: "clouds.march",
    bindings: &[
        binding("clouds", Resource::Uniform("Clouds")),
        binding("frame", Resource::Uniform("Frame")),
        binding("cloud_shape", Resource::Texture3d),
        binding("cloud_detail", Resource::Texture3d),
        binding("cloud_weather_map", Resource::Texture),
        binding("cloud_sampler", Resource::Sampler),
        binding("cloud_scene_depth", Resource::DepthTexture),
        binding("cloud_march_out", Resource::StorageTexture),
        binding("cloud_depth_out", Resource::StorageTexture),
        crate::shaders::FINITE_COUNTERS,
    ],
};
/// The sky the clouds are lit by and seen through: its uniform, LUTs, aerial-perspective volume, and
/// its clear ambient (the harmonics of its radiance around the observer, before the clouds).
pub const CLOUDS_SKY: GroupLayout = GroupLayout {
    label: "clouds.sky",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("transmittance_lut", Resource::Lut),
        binding("skyview_lut", Resource::Lut),
        binding("aerial_volume", Resource::Texture3d),
        binding("lut_sampler", Resource::Sampler),
        binding(
            "sky_ambient_clear",
            Resource::Storage("array<vec4<f32>, 9>"),
        ),
    ],
};
/// The clouds' share of the ambient (with a sky): the layer's noise and the ambient it writes.
pub const CLOUDS_AMBIENT: GroupLayout = GroupLayout {
    label: "clouds.ambient",
    bindings: &[
        binding("clouds", Resource::Uniform("Clouds")),
        binding("frame", Resource::Uniform("Frame")),
        binding("cloud_shape", Resource::Texture3d),
        binding("cloud_detail", Resource::Texture3d),
        binding("cloud_weather_map", Resource::Texture),
        binding("cloud_sampler", Resource::Sampler),
        binding(
            "cloud_ambient_out",
            Resource::StorageReadWrite("array<vec4<f32>, 9>"),
        ),
    ],
};
/// The clouds' temporal resolve: this frame's march and the history it reprojects (one group per
/// direction of the ping-pong).
pub const CLOUDS_RESOLVE: GroupLayout = GroupLayout {
    label: "clouds.resolve",
    bindings: &[
        binding("clouds", Resource::Uniform("Clouds")),
        binding("frame", Resource::Uniform("Frame")),
        binding("cloud_current", Resource::Texture),
        binding("cloud_current_depth", Resource::Texture),
        binding("cloud_history", Resource::Texture),
        binding("cloud_history_depth", Resource::Texture),
        binding("cloud_history_sampler", Resource::Sampler),
        binding("cloud_history_out", Resource::StorageTexture),
        binding("cloud_history_depth_out", Resource::StorageTexture),
    ],
};
/// The clouds over the frame: the resolved low-resolution clouds, upsampled against the scene's depth.
pub const CLOUDS_COMPOSITE: GroupLayout = GroupLayout {
    label: "clouds.composite",
    bindings: &[
        binding("clouds", Resource::Uniform("Clouds")),
        binding("frame", Resource::Uniform("Frame")),
        binding("cloud_scene_depth", Resource::DepthTexture),
        binding("cloud_depth", Resource::Texture),
        binding("cloud_resolved", Resource::Texture),
    ],
};
/// The march along given rays (the measurement against the f64 reference).
pub const CLOUDS_MEASURE: GroupLayout = GroupLayout {
    label: "clouds.measure",
    bindings: &[
        binding("clouds", Resource::Uniform("Clouds")),
        binding("frame", Resource::Uniform("Frame")),
        binding("cloud_shape", Resource::Texture3d),
        binding("cloud_detail", Resource::Texture3d),
        binding("cloud_weather_map", Resource::Texture),
        binding("cloud_sampler", Resource::Sampler),
        binding("cloud_rays", Resource::Storage("array<vec4<f32>>")),
        binding(
            "cloud_results",
            Resource::StorageReadWrite("array<vec4<f32>>"),
        ),
    ],
};

/// The clouds' shadow map: the layer's noise and the map it writes.
pub const CLOUDS_SHADOW: GroupLayout = GroupLayout {
    label: "clouds.shadow",
    bindings: &[
        binding("clouds", Resource::Uniform("Clouds")),
        binding("frame", Resource::Uniform("Frame")),
        binding("cloud_shape", Resource::Texture3d),
        binding("cloud_detail", Resource::Texture3d),
        binding("cloud_weather_map", Resource::Texture),
        binding("cloud_sampler", Resource::Sampler),
        binding("cloud_shadow", Resource::Uniform("CloudShadow")),
        binding("cloud_shadow_out", Resource::StorageTexture),
    ],
};

gpu_struct! {
    /// The clouds' shadow map's parameters (`shaders/clouds/shadow.wgsl`).
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct CloudShadow {
        pub to_sun: [f32; 3],
        pub extent_m: f32,
        pub size: u32,
        pub steps: u32,
        pub _pad0: u32,
        pub _pad1: u32,
    }
}
const _: () = assert!(std::mem::size_of::<CloudShadow>() == 32);

gpu_struct! {
    /// One mode of an ocean cascade (`Mode` in `shaders/ocean/common.wgsl`).
    /// The cloud layer's frame uniform (`shaders/clouds/uniform.wgsl`).
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct Clouds {
        pub bottom_m: f32,
        pub top_m: f32,
        pub planet_radius_m: f32,
        pub camera_altitude_m: f32,
        pub coverage: f32,
        pub cloud_type: f32,
        pub extinction_per_m: f32,
        pub albedo: f32,
        pub g_forward: f32,
        pub g_backward: f32,
        pub forward_weight: f32,
        pub detail_strength: f32,
        pub shape_per_m: f32,
        pub detail_per_m: f32,
        pub weather_per_m: f32,
        pub max_distance_m: f32,
        pub shape_origin: [f32; 3],
        pub light_march_m: f32,
        pub detail_origin: [f32; 3],
        pub near_step_m: f32,
        pub weather_origin: [f32; 2],
        pub jitter: f32,
        pub max_step_growth: f32,
        pub view_steps: u32,
        pub light_steps: u32,
        pub low_size: [u32; 2],
        pub resolution_divisor: u32,
        pub history_valid: u32,
        pub history_frames: u32,
        pub jitter_steps: u32,
        pub previous_clip_from_world: [[f32; 4]; 4],
        pub camera_delta: [f32; 3],
        pub _pad: f32,
    }
}
const _: () = assert!(std::mem::size_of::<Clouds>() == 224);

impl Program {
    /// The clouds' march (`cs_march`); its groups are the march's and, with `sky`, the sky's (the sun
    /// through the atmosphere, the air in front); without, the frame's first light and ambient.
    pub fn clouds_march(sky: bool) -> Self {
        let light = if sky {
            CLOUDS_SKY_LIGHT
        } else {
            CLOUDS_PLAIN_LIGHT
        };
        let files = vec![light, CLOUDS_MARCH_WGSL];
        Program {
            label: "clouds.march",
            files,
            groups: [CLOUDS_MARCH]
                .into_iter()
                .chain(sky.then_some(CLOUDS_SKY))
                .collect(),
        }
    }

    /// The clouds' share of the ambient (`cs_cloud_ambient`; with a sky only).
    pub fn clouds_ambient() -> Self {
        Program {
            label: "clouds.ambient",
            files: vec![CLOUDS_AMBIENT_WGSL],
            groups: vec![CLOUDS_AMBIENT, CLOUDS_SKY],
        }
    }

    /// The clouds' temporal resolve (`cs_resolve`).
    pub fn clouds_resolve() -> Self {
        Program {
            label: "clouds.resolve",
            files: vec![FRAME_WGSL, CLOUDS_RESOLVE_WGSL],
            groups: vec![CLOUDS_RESOLVE],
        }
    }

    /// The clouds' upsample over the frame (`vs_fullscreen`, `fs_clouds`).
    pub fn clouds_composite() -> Self {
        Program {
            label: "clouds.composite",
            files: vec![FRAME_WGSL, FULLSCREEN, CLOUDS_COMPOSITE_WGSL],
            groups: vec![CLOUDS_COMPOSITE],
        }
    }

    /// The clouds' shadow map (`cs_cloud_shadow`).
    pub fn clouds_shadow() -> Self {
        Program {
            label: "clouds.shadow",
            files: vec![CLOUDS_PLAIN_LIGHT, CLOUDS_SHADOW_WGSL],
            groups: vec![CLOUDS_SHADOW],
        }
    }

    /// The clouds' march along given rays under the frame's plain light (`cs_measure`).
    pub fn clouds_measure() -> Self {
        Program {
            label: "clouds.measure",
            files: vec![CLOUDS_PLAIN_LIGHT, CLOUDS_MEASURE_WGSL],
            groups: vec![CLOUDS_MEASURE],
        }
    }
}

/// Every variant of the clouds's programs (for the validation tests and the shader cache's key).
pub(crate) fn programs() -> Vec<Program> {
    vec![
        Program::clouds_march(false),
        Program::clouds_march(true),
        Program::clouds_resolve(),
        Program::clouds_composite(),
        Program::clouds_measure(),
        Program::clouds_shadow(),
        Program::clouds_ambient(),
    ]
}

/// Its GPU structs' layouts, from their Rust declarations.
#[cfg(test)]
pub(crate) fn structs() -> Vec<crate::frame_data::StructLayout> {
    use crate::frame_data::layout;
    vec![layout::<Clouds>(), layout::<CloudShadow>()]
}
