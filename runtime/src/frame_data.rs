//! The GPU structs every technique shares (the frame, objects, lights, materials) and [`gpu_struct!`],
//! with which every GPU struct is declared: here for these, in a technique's `shader.rs` for its own.
//! Each is declared once in Rust and once in WGSL under the same name; a test (`crate::programs`)
//! compares every size and every field's name and offset with naga's layout of the WGSL declaration.
//! Fields are named scalars and vectors, not packed slots. Units and spaces are documented on the
//! WGSL side, which the shaders read.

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
        impl $crate::frame_data::GpuStruct for $name {
            const NAME: &'static str = stringify!($name);
            fn fields() -> Vec<(&'static str, usize)> {
                vec![$( (stringify!($field), std::mem::offset_of!($name, $field)) ),*]
            }
        }
    };
}
pub(crate) use gpu_struct;

/// A struct's name, size and (field name, offset) in order.
#[cfg(test)]
pub(crate) type StructLayout = (&'static str, usize, Vec<(&'static str, usize)>);

/// A struct's layout, as its declaration gives it.
#[cfg(test)]
pub(crate) fn layout<T: GpuStruct>() -> StructLayout {
    (T::NAME, std::mem::size_of::<T>(), T::fields())
}

/// The shared structs' layouts.
#[cfg(test)]
pub(crate) fn structs() -> Vec<StructLayout> {
    vec![
        layout::<DirectionalLight>(),
        layout::<Frame>(),
        layout::<Object>(),
        layout::<LocalLight>(),
        layout::<Material>(),
    ]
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
        /// 1 in the checking mode: every [`FiniteSite`] counts the non-finite values it meets.
        pub check_finite: u32,
        /// A test's switch: [`FiniteSite`] index + 1 makes a NaN at that site (0: none).
        pub inject_nan: u32,
        pub _pad: [u32; 2],
    }
}
const _: () = assert!(std::mem::size_of::<Frame>() == 448);

/// The places that clamp a value to the HDR ceiling (`hdr_clamp` in `shaders/common/finite.wgsl`:
/// the lit frame, the sky, the ocean, the clouds, the bounce light, emission). In the checking mode
/// ([`crate::RenderSettings::check_finite`]) each counts the non-finite values it meets, by their bits,
/// before clamping: a clamp turns a NaN into the ceiling (SPIR-V's FMin is undefined with a NaN and
/// commonly returns the other operand), so the frame itself would look finite.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FiniteSite {
    MaterialEmissive,
    RsmMap,
    RsmGather,
    LightingDeferred,
    OceanSurface,
    SkyBackground,
    CloudsMarch,
    LightingForward,
    Taa,
}

impl FiniteSite {
    pub const ALL: [FiniteSite; 9] = [
        FiniteSite::MaterialEmissive,
        FiniteSite::RsmMap,
        FiniteSite::RsmGather,
        FiniteSite::LightingDeferred,
        FiniteSite::OceanSurface,
        FiniteSite::SkyBackground,
        FiniteSite::CloudsMarch,
        FiniteSite::LightingForward,
        FiniteSite::Taa,
    ];

    pub fn label(self) -> &'static str {
        match self {
            FiniteSite::MaterialEmissive => "material.emissive",
            FiniteSite::RsmMap => "rsm.map",
            FiniteSite::RsmGather => "rsm.gather",
            FiniteSite::LightingDeferred => "lighting.deferred",
            FiniteSite::OceanSurface => "ocean.surface",
            FiniteSite::SkyBackground => "sky.background",
            FiniteSite::CloudsMarch => "clouds.march",
            FiniteSite::LightingForward => "lighting.forward",
            FiniteSite::Taa => "taa",
        }
    }

    /// Its counter's index, the WGSL constant `FINITE_<LABEL>` (dots as underscores).
    pub fn index(self) -> u32 {
        FiniteSite::ALL.iter().position(|&s| s == self).unwrap() as u32
    }

    pub(crate) fn wgsl_name(self) -> String {
        format!("FINITE_{}", self.label().replace('.', "_").to_uppercase())
    }
}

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

/// A uniform ambient radiance `l` (nits) as the frame's spherical harmonics ([`Frame::ambient`]):
/// band 0 alone, `l / Y_00`, so the irradiance over pi on any surface is `l`.
pub(crate) fn uniform_ambient(l: [f32; 3]) -> [[f32; 4]; 9] {
    let mut sh = [[0.0; 4]; 9];
    sh[0] = [l[0], l[1], l[2], 0.0].map(|c| c / 0.282_095);
    sh
}
