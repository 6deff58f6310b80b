// The reflective shadow map's pass: every opaque and alpha-masked mesh seen from the sun (the map's
// view), writing the radiosity and normal of the surface nearest the sun in each texel.

struct RsmOut {
    /// Radiosity across the sun's beam, pre-exposed (rgb): illuminance times diffuse albedo.
    @location(0) radiosity: vec4<f32>,
    /// The surface's unit normal, octahedral (xy).
    @location(1) normal: vec4<f32>,
}

@vertex
fn vs_rsm(in: VertexIn) -> VertexOut {
    return mesh_vertex(in, rsm.clip_from_world);
}

@fragment
fn fs_rsm(in: VertexOut, @builtin(front_facing) front: bool) -> RsmOut {
    // The side the sun sees is the front here: its normal faces the sun.
    let s = material_surface(in, front);
    // Metals reflect no diffuse light (their specular bounce is not gathered).
    let albedo = s.base_color * (1.0 - s.metallic);
    var out: RsmOut;
    out.radiosity = vec4<f32>(min(albedo * rsm.illuminance_area.rgb, vec3<f32>(HDR_MAX)), 1.0);
    out.normal = vec4<f32>(oct_encode(s.normal), 0.0, 0.0);
    return out;
}
