//! What the shadows's shaders see: the bind-group layouts and programs of its passes and the GPU
//! structs they read (each declared in WGSL too, under the same name; a test in `crate::programs`
//! compares the two field by field).

use bytemuck::{Pod, Zeroable};

use crate::frame_data::gpu_struct;
use crate::shaders::{GroupLayout, MATERIAL, Program, Resource, ShaderFile, binding, shader_file};

const OBJECT_WGSL: ShaderFile = shader_file("common/object.wgsl");
const SHADOW_VIEW: ShaderFile = shader_file("shadows/view.wgsl");
const SHADOW_CASTER_WGSL: ShaderFile = shader_file("shadows/caster.wgsl");
const SHADOW_SAMPLE: ShaderFile = shader_file("shadows/sample.wgsl");
const NO_SHADOWS: ShaderFile = shader_file("shadows/none.wgsl");

/// What the lighting reads of the shadows (only when some light casts).
pub const SHADOWS: GroupLayout = GroupLayout {
    label: "shadows",
    bindings: &[
        binding("shadows", Resource::Uniform("Shadows")),
        binding("sun_shadow_maps", Resource::DepthTextureArray),
        binding("local_shadow_maps", Resource::DepthTextureArray),
        binding("shadow_sampler", Resource::ComparisonSampler),
        binding("far_shadow_map", Resource::Lut),
        binding("far_heights", Resource::UintTexture),
        binding("cloud_shadow_map", Resource::Texture),
    ],
};
/// One shadow map layer's view and the objects' transforms, for the caster pass.
pub const SHADOW_CASTER: GroupLayout = GroupLayout {
    label: "shadows.caster",
    bindings: &[
        binding("shadow_view", Resource::Uniform("ShadowView")),
        binding("objects", Resource::Storage("array<Object>")),
    ],
};

/// Cascades the sun's shadows can have.
pub const MAX_CASCADES: usize = 8;
/// Point and spot shadow-map layers (six per point light, one per spot light).
pub const MAX_LOCAL_SHADOW_LAYERS: usize = 32;
/// Poisson-disk taps the shadow filters can use.
pub const MAX_SHADOW_TAPS: usize = 64;

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct ShadowCascade {
        pub clip_from_world: [[f32; 4]; 4],
        pub far: f32,
        pub uv_per_metre: f32,
        pub metres_per_depth: f32,
        pub texel_size: f32,
    }
}
const _: () = assert!(std::mem::size_of::<ShadowCascade>() == 80);

gpu_struct! {
    /// The shadows' uniform (`shaders/shadows/sample.wgsl` documents each field).
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Pod, Zeroable)]
    pub struct Shadows {
        pub cascades: [ShadowCascade; MAX_CASCADES],
        pub view_forward: [f32; 3],
        pub blend_band: f32,
        pub cascade_count: u32,
        pub blocker_taps: u32,
        pub filter_taps: u32,
        pub local_taps: u32,
        pub sun_tan_radius: f32,
        pub blocker_range: f32,
        pub min_filter_texels: f32,
        pub normal_offset_texels: f32,
        pub local_filter_texels: f32,
        pub local_resolution: f32,
        pub debug: u32,
        pub sun_casts: u32,
        pub local_from_world: [[[f32; 4]; 4]; MAX_LOCAL_SHADOW_LAYERS],
        pub local_params: [[f32; 4]; MAX_LOCAL_SHADOW_LAYERS],
        pub taps: [[f32; 4]; MAX_SHADOW_TAPS],
        pub local_tap_pairs: [[f32; 4]; MAX_SHADOW_TAPS / 2],
        pub far_lookup: [f32; 4],
        pub far_params: [f32; 4],
        pub far_terrain: [f32; 4],
        pub cloud_lookup: [f32; 4],
    }
}

gpu_struct! {
    /// One shadow-map layer's view (`shaders/shadows/caster.wgsl`).
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct ShadowView {
        pub clip_from_world: [[f32; 4]; 4],
    }
}

impl Program {
    /// Depth from a light's view (`vs_caster`; `fs_caster_masked` for alpha-masked materials).
    pub fn shadow_caster() -> Self {
        Program {
            label: "shadows.caster",
            files: vec![OBJECT_WGSL, SHADOW_VIEW, SHADOW_CASTER_WGSL],
            groups: vec![SHADOW_CASTER, MATERIAL],
        }
    }

    /// The shadow functions and, with `shadows`, their group.
    pub(crate) fn shadow_files(
        shadows: bool,
    ) -> ((&'static str, &'static str), Option<GroupLayout>) {
        match shadows {
            true => (SHADOW_SAMPLE, Some(SHADOWS)),
            false => (NO_SHADOWS, None),
        }
    }
}

/// Every variant of the shadows's programs (for the validation tests and the shader cache's key).
pub(crate) fn programs() -> Vec<Program> {
    vec![Program::shadow_caster(), Program::far_shadow()]
}

/// Its GPU structs' layouts, from their Rust declarations.
#[cfg(test)]
pub(crate) fn structs() -> Vec<crate::frame_data::StructLayout> {
    use crate::frame_data::layout;
    vec![
        layout::<ShadowCascade>(),
        layout::<Shadows>(),
        layout::<ShadowView>(),
        layout::<super::far::FarShadowBake>(),
    ]
}
