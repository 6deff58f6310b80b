//! GPU-visible structs, declared once here (with [`gpu_struct!`], which lists their fields for the
//! layout test) and once in WGSL under the same name; a test compares every size and every field's
//! name and offset with naga's layout of the WGSL declaration. Fields are named scalars and vectors,
//! not packed slots. Units and spaces are documented on the WGSL side, which the shaders read.

use bytemuck::{Pod, Zeroable};

/// A struct the GPU reads: the same fields, in the same order and under the same names, as the
/// WGSL struct of its name. The layout test reads the fields from here (`GpuStruct::fields`).
#[cfg(test)]
pub(crate) trait GpuStruct {
    const NAME: &'static str;
    /// Each field's name and byte offset, in order.
    fn fields() -> Vec<(&'static str, usize)>;
}

/// Declares a `#[repr(C)]` struct and its [`GpuStruct`] field list.
macro_rules! gpu_struct {
    (
        $(#[$meta:meta])*
        pub struct $name:ident {
            $( $(#[$field_meta:meta])* pub $field:ident : $ty:ty ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        pub struct $name { $( $(#[$field_meta])* pub $field: $ty ),* }

        #[cfg(test)]
        impl GpuStruct for $name {
            const NAME: &'static str = stringify!($name);
            fn fields() -> Vec<(&'static str, usize)> {
                vec![$( (stringify!($field), std::mem::offset_of!($name, $field)) ),*]
            }
        }
    };
}

/// At most this many directional lights are shaded (the rest are reported and ignored).
pub const MAX_DIRECTIONAL_LIGHTS: usize = 4;

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct DirectionalLight {
        pub to_light: [f32; 4],
        pub illuminance: [f32; 4],
    }
}

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct Frame {
        pub clip_from_world: [[f32; 4]; 4],
        pub world_from_clip: [[f32; 4]; 4],
        /// Ambient radiance as 9 spherical-harmonic coefficients (RGB, w unused).
        pub ambient: [[f32; 4]; 9],
        pub viewport: [f32; 2],
        pub inv_viewport: [f32; 2],
        pub exposure: f32,
        pub directional_count: u32,
        pub local_count: u32,
        /// `LOBE_DIFFUSE | LOBE_SPECULAR`, or one of them for a debug view.
        pub lobes: u32,
        pub directional: [DirectionalLight; MAX_DIRECTIONAL_LIGHTS],
    }
}
const _: () = assert!(std::mem::size_of::<Frame>() == 432);

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct Object {
        pub world_from_object: [[f32; 4]; 4],
        pub normal_from_object: [[f32; 4]; 4],
    }
}
const _: () = assert!(std::mem::size_of::<Object>() == 128);

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct LocalLight {
        pub position: [f32; 3],
        pub range_m: f32,
        pub intensity: [f32; 3],
        pub _pad: f32,
        pub direction: [f32; 3],
        pub spot: u32,
        pub cos_outer: f32,
        pub inv_cone_width: f32,
        pub first_layer: i32,
        pub cube: u32,
    }
}
const _: () = assert!(std::mem::size_of::<LocalLight>() == 64);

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

pub const LOBE_DIFFUSE: u32 = 1;
pub const LOBE_SPECULAR: u32 = 2;

pub const MATERIAL_HAS_BASE_COLOR: u32 = 1;
pub const MATERIAL_HAS_NORMAL: u32 = 2;
pub const MATERIAL_HAS_METALLIC: u32 = 4;
pub const MATERIAL_HAS_ROUGHNESS: u32 = 8;
pub const MATERIAL_HAS_OCCLUSION: u32 = 16;
pub const MATERIAL_HAS_EMISSIVE: u32 = 32;

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct Material {
        pub base_color_factor: [f32; 4],
        pub emissive_factor: [f32; 4],
        pub metallic_factor: f32,
        pub roughness_factor: f32,
        pub normal_scale: f32,
        pub occlusion_strength: f32,
        pub alpha_cutoff: f32,
        pub flags: u32,
        pub metallic_channel: u32,
        pub roughness_channel: u32,
        pub occlusion_channel: u32,
        pub _pad: [u32; 3],
    }
}
const _: () = assert!(std::mem::size_of::<Material>() == 80);

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct Tonemap {
        pub mode: u32,
        pub _pad: [u32; 3],
    }
}
const _: () = assert!(std::mem::size_of::<Tonemap>() == 16);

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
    }
}

/// Levels the terrain's quadtree can have (`shaders/terrain/common.wgsl`).
pub const MAX_TERRAIN_LEVELS: usize = 16;

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct Terrain {
        pub camera_cell: [i32; 2],
        pub last_cell: [i32; 2],
        pub camera_offset_m: [f32; 2],
        pub camera_height_m: f32,
        pub _pad0: f32,
        pub spacing_m: f32,
        pub height_scale_m: f32,
        pub height_offset_m: f32,
        pub _pad1: f32,
        pub pixels_per_tan: f32,
        pub pixel_error: f32,
        pub _pad2: [f32; 2],
        pub level_count: u32,
        pub patch_quads: u32,
        pub node_capacity: u32,
        pub final_capacity: u32,
        pub frustum: [[f32; 4]; 5],
        pub sand_top_m: f32,
        pub snow_line_m: f32,
        pub rock_normal_y: f32,
        pub tile_m: f32,
        pub tile_offset_m: [f32; 2],
        pub _pad3: [f32; 2],
        pub levels: [[u32; 4]; MAX_TERRAIN_LEVELS],
    }
}
const _: () = assert!(std::mem::size_of::<Terrain>() == 448);

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct Grass {
        pub first_cell: [i32; 2],
        pub cells: i32,
        pub max_blades: i32,
        pub corner_m: [f32; 2],
        pub cell_m: f32,
        pub radius_m: f32,
        pub blade_height_m: f32,
        pub blade_width_m: f32,
        pub full_density_m: f32,
        pub time_s: f32,
        pub wind_direction: [f32; 2],
        pub wind_strength: f32,
        pub gust_speed: f32,
        pub translucency: f32,
        pub exclusion_count: u32,
        pub _pad: [u32; 2],
    }
}
const _: () = assert!(std::mem::size_of::<Grass>() == 80);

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
        pub time_s: f32,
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
    }
}
const _: () = assert!(std::mem::size_of::<Ocean>() == 144);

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

/// Spherical-harmonic terms a texel of the sky's multiple-scattering LUT holds (its field's six terms
/// even across the sun's vertical plane: `shaders/sky/multiscattering_lookup.wgsl`).
pub const FIELD_TERMS: u32 = 6;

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

gpu_struct! {
    /// One mode of an ocean cascade (`shaders/ocean/common.wgsl`).
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct OceanMode {
        pub h0: [f32; 4],
        pub k_omega: [f32; 4],
    }
}

/// One grass blade in the blade buffer (`shaders/grass/common.wgsl`).
pub const BLADE_BYTES: u64 = 32;

/// `wgpu::util::DrawIndirectArgs`: vertices, instances, first vertex, first instance.
pub type GrassDraw = [u32; 4];

gpu_struct! {
    /// `wgpu::util::DrawIndexedIndirectArgs`, padded to 32 bytes.
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct DrawArgs {
        pub index_count: u32,
        pub instance_count: u32,
        pub first_index: u32,
        pub base_vertex: i32,
        pub first_instance: u32,
        pub _pad: [u32; 3],
    }
}

gpu_struct! {
    /// The terrain's two indirect draws (`shaders/terrain/state.wgsl`).
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct LodDraws {
        pub visible: DrawArgs,
        pub all: DrawArgs,
    }
}
const _: () = assert!(std::mem::size_of::<LodDraws>() == 64);

/// The LOD selection's counters: nodes in list 0 and 1, final nodes, the list the next pass reads.
pub type LodCounts = [u32; 4];
/// Workgroups (x, y, z, unused) over list 0, list 1, the final nodes in 64s, the final nodes one each.
pub type LodDispatch = [[u32; 4]; 4];

/// A uniform ambient radiance `l` (nits) as the frame's spherical harmonics ([`Frame::ambient`]):
/// band 0 alone, `l / Y_00`, so the irradiance over pi on any surface is `l`.
pub(crate) fn uniform_ambient(l: [f32; 3]) -> [[f32; 4]; 9] {
    let mut sh = [[0.0; 4]; 9];
    sh[0] = [l[0], l[1], l[2], 0.0].map(|c| c / 0.282_095);
    sh
}
