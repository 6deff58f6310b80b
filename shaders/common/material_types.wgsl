// The material uniform every mesh pass reads (mirrors runtime/src/frame_data.rs::Material).

struct Material {
    /// Linear RGBA multiplier of the base colour texture.
    base_color_factor: vec4<f32>,
    /// Emissive colour (xyz), relative to the exposure: 1 reaches the tonemapper as 1 (w unused).
    emissive_factor: vec4<f32>,
    metallic_factor: f32,
    roughness_factor: f32,
    normal_scale: f32,
    occlusion_strength: f32,
    /// Alpha-mask threshold, [0, 1]; 0 when the material is opaque.
    alpha_cutoff: f32,
    /// Bit set of MATERIAL_HAS_* flags.
    flags: u32,
    /// Which channel (0 = R .. 3 = A) of its texture holds metallic, roughness, occlusion.
    metallic_channel: u32,
    roughness_channel: u32,
    occlusion_channel: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}


/// Channel `index` (0 = R .. 3 = A) of a texel.
fn channel(texel: vec4<f32>, index: u32) -> f32 {
    return texel[min(index, 3u)];
}

/// Whether the bound material has `flag` (a MATERIAL_HAS_* bit).
fn has(flag: u32) -> bool {
    return (material.flags & flag) != 0u;
}
