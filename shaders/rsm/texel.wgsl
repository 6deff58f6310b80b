// import common/finite.wgsl
// import common/octahedral.wgsl
// import rsm/uniform.wgsl
// What the reflective shadow map's passes (the meshes' `rsm/map.wgsl`, the terrain's `terrain/rsm.wgsl`)
// write per texel.

/// What the map's pass writes per texel.
struct RsmOut {
    /// Radiosity across the sun's beam, pre-exposed (rgb): illuminance times diffuse albedo.
    @location(0) radiosity: vec4<f32>,
    /// The surface's unit normal, octahedral (xy).
    @location(1) normal: vec4<f32>,
}

/// The map's texel of a surface of diffuse `albedo` and unit normal `n` (facing the sun).
fn rsm_texel(albedo: vec3<f32>, n: vec3<f32>) -> RsmOut {
    var out: RsmOut;
    out.radiosity = vec4<f32>(hdr_clamp(albedo * rsm.illuminance, FINITE_RSM_MAP), 1.0);
    out.normal = vec4<f32>(oct_encode(n), 0.0, 0.0);
    return out;
}
