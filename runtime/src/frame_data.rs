//! GPU-visible structs, declared once here and in `shaders/common/frame.wgsl` /
//! `shaders/gbuffer/material.wgsl`; a test compares every size and field offset with naga's layout of
//! the WGSL declaration. Units and spaces are documented on the WGSL side, which the shaders read.

use bytemuck::{Pod, Zeroable};

/// At most this many directional lights are shaded (the rest are reported and ignored).
pub const MAX_DIRECTIONAL_LIGHTS: usize = 4;

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct DirectionalLight {
    pub to_light: [f32; 4],
    pub illuminance: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct Frame {
    pub clip_from_world: [[f32; 4]; 4],
    pub world_from_clip: [[f32; 4]; 4],
    /// Ambient radiance as 9 spherical-harmonic coefficients (RGB, w unused).
    pub ambient: [[f32; 4]; 9],
    pub viewport: [f32; 4],
    pub exposure: f32,
    pub directional_count: u32,
    pub local_count: u32,
    /// `LOBE_DIFFUSE | LOBE_SPECULAR`, or one of them for a debug view.
    pub lobes: u32,
    pub directional: [DirectionalLight; MAX_DIRECTIONAL_LIGHTS],
}
const _: () = assert!(std::mem::size_of::<Frame>() == 432);

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct Object {
    pub world_from_object: [[f32; 4]; 4],
    pub normal_from_object: [[f32; 4]; 4],
}
const _: () = assert!(std::mem::size_of::<Object>() == 128);

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct LocalLight {
    pub position_range: [f32; 4],
    pub intensity: [f32; 4],
    pub direction_spot: [f32; 4],
    pub cone: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<LocalLight>() == 64);

/// Cascades the sun's shadows can have.
pub const MAX_CASCADES: usize = 8;
/// Point and spot shadow-map layers (six per point light, one per spot light).
pub const MAX_LOCAL_SHADOW_LAYERS: usize = 32;
/// Poisson-disk taps the shadow filters can use.
pub const MAX_SHADOW_TAPS: usize = 64;

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct ShadowCascade {
    pub clip_from_world: [[f32; 4]; 4],
    pub far: f32,
    pub uv_per_metre: f32,
    pub metres_per_depth: f32,
    pub texel_size: f32,
}
const _: () = assert!(std::mem::size_of::<ShadowCascade>() == 80);

/// The shadows' uniform (`shaders/shadows/sample.wgsl` documents each field).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct Shadows {
    pub cascades: [ShadowCascade; MAX_CASCADES],
    pub view_forward: [f32; 4],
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

/// One shadow-map layer's view (`shaders/shadows/caster.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct ShadowView {
    pub clip_from_world: [[f32; 4]; 4],
}

pub const LOBE_DIFFUSE: u32 = 1;
pub const LOBE_SPECULAR: u32 = 2;

pub const MATERIAL_HAS_BASE_COLOR: u32 = 1;
pub const MATERIAL_HAS_NORMAL: u32 = 2;
pub const MATERIAL_HAS_METALLIC: u32 = 4;
pub const MATERIAL_HAS_ROUGHNESS: u32 = 8;
pub const MATERIAL_HAS_OCCLUSION: u32 = 16;
pub const MATERIAL_HAS_EMISSIVE: u32 = 32;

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
const _: () = assert!(std::mem::size_of::<Material>() == 80);

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct Tonemap {
    pub mode: u32,
    pub _pad: [u32; 3],
}
const _: () = assert!(std::mem::size_of::<Tonemap>() == 16);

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
    pub mie_legendre: [f32; 2],
    /// Depth of the aerial-perspective volume, km; 0 when it is off.
    pub aerial_distance_km: f32,
    /// The Mie lobe's forward fraction past the field's bands (its Legendre moment 3; delta-M).
    pub mie_forward: f32,
    /// Henyey-Greenstein samples per texel of the observer's field correction.
    pub skyview_residual_samples: u32,
    pub _pad: [u32; 2],
}

/// Levels the terrain's quadtree can have (`shaders/terrain/common.wgsl`).
pub const MAX_TERRAIN_LEVELS: usize = 16;

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct Terrain {
    pub camera_cell: [i32; 4],
    pub camera_offset: [f32; 4],
    pub scale: [f32; 4],
    pub lod: [f32; 4],
    pub counts: [u32; 4],
    pub frustum: [[f32; 4]; 5],
    pub material: [f32; 4],
    pub tile_offset: [f32; 4],
    pub levels: [[u32; 4]; MAX_TERRAIN_LEVELS],
}
const _: () = assert!(std::mem::size_of::<Terrain>() == 448);

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct Grass {
    pub first_cell: [i32; 4],
    pub grid: [f32; 4],
    pub blade: [f32; 4],
    pub wind: [f32; 4],
    pub shading: [f32; 4],
    pub exclusions: [u32; 4],
}
const _: () = assert!(std::mem::size_of::<Grass>() == 96);

/// The ocean's uniform (`shaders/ocean/common.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct Ocean {
    pub sizes: [u32; 4],
    pub patch_m: [f32; 4],
    pub slope_variance: [f32; 4],
    pub camera_uv: [[f32; 4]; 2],
    pub time: [f32; 4],
    pub grid: [f32; 4],
    pub absorption: [f32; 4],
    pub scattering: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<Ocean>() == 144);

/// One mode of an ocean cascade (`Mode` in `shaders/ocean/common.wgsl`).
/// The cloud layer's frame uniform (`shaders/clouds/uniform.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct Clouds {
    pub layer: [f32; 4],
    pub medium: [f32; 4],
    pub phase: [f32; 4],
    pub scales: [f32; 4],
    pub shape_origin: [f32; 4],
    pub detail_origin: [f32; 4],
    pub weather_origin: [f32; 4],
    pub counts: [u32; 4],
    pub flags: [u32; 4],
    pub previous_clip_from_world: [[f32; 4]; 4],
    pub camera_delta: [f32; 4],
}

/// Most samples of the reflective shadow map's gather pattern (`RSM_MAX_SAMPLES` in
/// `shaders/rsm/uniform.wgsl`).
pub const MAX_RSM_SAMPLES: usize = 256;

/// The reflective shadow map's frame uniform (`shaders/rsm/uniform.wgsl` documents each field).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct Rsm {
    pub clip_from_world: [[f32; 4]; 4],
    pub world_from_clip: [[f32; 4]; 4],
    pub illuminance_area: [f32; 4],
    pub gather: [f32; 4],
    pub counts: [u32; 4],
    pub sizes: [u32; 4],
    pub samples: [[f32; 4]; MAX_RSM_SAMPLES],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct OceanMode {
    pub h0: [f32; 4],
    pub k_omega: [f32; 4],
}

/// One grass blade in the blade buffer (`shaders/grass/common.wgsl`).
pub const BLADE_BYTES: u64 = 32;

/// `wgpu::util::DrawIndirectArgs`: vertices, instances, first vertex, first instance.
pub type GrassDraw = [u32; 4];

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

/// The terrain's two indirect draws (`shaders/terrain/state.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct LodDraws {
    pub visible: DrawArgs,
    pub all: DrawArgs,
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

#[cfg(test)]
mod tests {
    use crate::shaders::Program;

    /// (WGSL struct name, Rust size, Rust field offsets in declaration order).
    fn rust_layouts() -> Vec<(&'static str, usize, Vec<usize>)> {
        use super::*;
        use std::mem::{offset_of, size_of};
        vec![
            (
                "DirectionalLight",
                size_of::<DirectionalLight>(),
                vec![
                    offset_of!(DirectionalLight, to_light),
                    offset_of!(DirectionalLight, illuminance),
                ],
            ),
            (
                "Frame",
                size_of::<Frame>(),
                vec![
                    offset_of!(Frame, clip_from_world),
                    offset_of!(Frame, world_from_clip),
                    offset_of!(Frame, ambient),
                    offset_of!(Frame, viewport),
                    offset_of!(Frame, exposure),
                    offset_of!(Frame, directional_count),
                    offset_of!(Frame, local_count),
                    offset_of!(Frame, lobes),
                    offset_of!(Frame, directional),
                ],
            ),
            (
                "Object",
                size_of::<Object>(),
                vec![
                    offset_of!(Object, world_from_object),
                    offset_of!(Object, normal_from_object),
                ],
            ),
            (
                "LocalLight",
                size_of::<LocalLight>(),
                vec![
                    offset_of!(LocalLight, position_range),
                    offset_of!(LocalLight, intensity),
                    offset_of!(LocalLight, direction_spot),
                    offset_of!(LocalLight, cone),
                ],
            ),
            (
                "Material",
                size_of::<Material>(),
                vec![
                    offset_of!(Material, base_color_factor),
                    offset_of!(Material, emissive_factor),
                    offset_of!(Material, metallic_factor),
                    offset_of!(Material, roughness_factor),
                    offset_of!(Material, normal_scale),
                    offset_of!(Material, occlusion_strength),
                    offset_of!(Material, alpha_cutoff),
                    offset_of!(Material, flags),
                    offset_of!(Material, metallic_channel),
                    offset_of!(Material, roughness_channel),
                    offset_of!(Material, occlusion_channel),
                    offset_of!(Material, _pad),
                    offset_of!(Material, _pad) + 4,
                    offset_of!(Material, _pad) + 8,
                ],
            ),
            ("Tonemap", size_of::<Tonemap>(), vec![0, 4, 8, 12]),
            (
                "ShadowCascade",
                size_of::<ShadowCascade>(),
                vec![
                    offset_of!(ShadowCascade, clip_from_world),
                    offset_of!(ShadowCascade, far),
                    offset_of!(ShadowCascade, uv_per_metre),
                    offset_of!(ShadowCascade, metres_per_depth),
                    offset_of!(ShadowCascade, texel_size),
                ],
            ),
            (
                "Shadows",
                size_of::<Shadows>(),
                vec![
                    offset_of!(Shadows, cascades),
                    offset_of!(Shadows, view_forward),
                    offset_of!(Shadows, cascade_count),
                    offset_of!(Shadows, blocker_taps),
                    offset_of!(Shadows, filter_taps),
                    offset_of!(Shadows, local_taps),
                    offset_of!(Shadows, sun_tan_radius),
                    offset_of!(Shadows, blocker_range),
                    offset_of!(Shadows, min_filter_texels),
                    offset_of!(Shadows, normal_offset_texels),
                    offset_of!(Shadows, local_filter_texels),
                    offset_of!(Shadows, local_resolution),
                    offset_of!(Shadows, debug),
                    offset_of!(Shadows, sun_casts),
                    offset_of!(Shadows, local_from_world),
                    offset_of!(Shadows, local_params),
                    offset_of!(Shadows, taps),
                    offset_of!(Shadows, local_tap_pairs),
                ],
            ),
            ("ShadowView", size_of::<ShadowView>(), vec![0]),
            (
                "Grass",
                size_of::<Grass>(),
                vec![
                    offset_of!(Grass, first_cell),
                    offset_of!(Grass, grid),
                    offset_of!(Grass, blade),
                    offset_of!(Grass, wind),
                    offset_of!(Grass, shading),
                    offset_of!(Grass, exclusions),
                ],
            ),
            ("Blade", BLADE_BYTES as usize, vec![0, 16]),
            ("GrassDraw", size_of::<GrassDraw>(), vec![0, 4, 8, 12]),
            (
                "DrawArgs",
                size_of::<DrawArgs>(),
                vec![0, 4, 8, 12, 16, 20, 24, 28],
            ),
            ("LodDraws", size_of::<LodDraws>(), vec![0, 32]),
            (
                "Terrain",
                size_of::<Terrain>(),
                vec![
                    offset_of!(Terrain, camera_cell),
                    offset_of!(Terrain, camera_offset),
                    offset_of!(Terrain, scale),
                    offset_of!(Terrain, lod),
                    offset_of!(Terrain, counts),
                    offset_of!(Terrain, frustum),
                    offset_of!(Terrain, material),
                    offset_of!(Terrain, tile_offset),
                    offset_of!(Terrain, levels),
                ],
            ),
            (
                "Ocean",
                size_of::<Ocean>(),
                vec![
                    offset_of!(Ocean, sizes),
                    offset_of!(Ocean, patch_m),
                    offset_of!(Ocean, slope_variance),
                    offset_of!(Ocean, camera_uv),
                    offset_of!(Ocean, time),
                    offset_of!(Ocean, grid),
                    offset_of!(Ocean, absorption),
                    offset_of!(Ocean, scattering),
                ],
            ),
            (
                "Clouds",
                size_of::<Clouds>(),
                vec![
                    offset_of!(Clouds, layer),
                    offset_of!(Clouds, medium),
                    offset_of!(Clouds, phase),
                    offset_of!(Clouds, scales),
                    offset_of!(Clouds, shape_origin),
                    offset_of!(Clouds, detail_origin),
                    offset_of!(Clouds, weather_origin),
                    offset_of!(Clouds, counts),
                    offset_of!(Clouds, flags),
                    offset_of!(Clouds, previous_clip_from_world),
                    offset_of!(Clouds, camera_delta),
                ],
            ),
            (
                "Rsm",
                size_of::<Rsm>(),
                vec![
                    offset_of!(Rsm, clip_from_world),
                    offset_of!(Rsm, world_from_clip),
                    offset_of!(Rsm, illuminance_area),
                    offset_of!(Rsm, gather),
                    offset_of!(Rsm, counts),
                    offset_of!(Rsm, sizes),
                    offset_of!(Rsm, samples),
                ],
            ),
            (
                "Mode",
                size_of::<OceanMode>(),
                vec![offset_of!(OceanMode, h0), offset_of!(OceanMode, k_omega)],
            ),
            (
                "Sky",
                size_of::<Sky>(),
                vec![
                    0, 12, 16, 28, 32, 44, 48, 52, 56, 60, 64, 68, 72, 76, 80, 92, 96, 100, 104,
                    108, 112, 116, 120, 124, 128, 132, 136, 140,
                ],
            ),
        ]
    }

    #[test]
    fn rust_structs_match_the_wgsl_layouts() {
        let mut checked = std::collections::BTreeSet::new();
        for program in [
            Program::forward(true, true),
            Program::shadow_caster(),
            Program::terrain(),
            Program::terrain_lod(),
            Program::grass_generate(),
            Program::ocean_simulate(),
            Program::clouds_resolve(),
            Program::rsm_gather(),
            Program::tonemap(),
            Program::sky_transmittance(),
        ] {
            let source = program.source();
            let module = naga::front::wgsl::parse_str(&source).unwrap();
            for (name, size, offsets) in rust_layouts() {
                let Some((_, ty)) = module
                    .types
                    .iter()
                    .find(|(_, t)| t.name.as_deref() == Some(name))
                else {
                    continue;
                };
                let naga::TypeInner::Struct { members, span } = &ty.inner else {
                    panic!("{name} is not a struct")
                };
                assert_eq!(
                    *span as usize, size,
                    "{name}: WGSL size {span}, Rust {size}"
                );
                let wgsl: Vec<usize> = members.iter().map(|m| m.offset as usize).collect();
                assert_eq!(wgsl, offsets, "{name}: field offsets differ");
                checked.insert(name);
            }
        }
        assert_eq!(
            checked.len(),
            rust_layouts().len(),
            "every struct was found in a program"
        );
    }
}
