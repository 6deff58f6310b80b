// import gbuffer/material.wgsl
// import rsm/texel.wgsl
// The reflective shadow map's pass: every opaque and alpha-masked mesh seen from the sun (the map's
// view), writing the radiosity and normal of the surface nearest the sun in each texel (the terrain
// adds its own, `terrain/rsm.wgsl`).

@vertex
fn vs_rsm(in: VertexIn) -> VertexOut {
    return mesh_vertex(in, rsm.clip_from_world);
}

@fragment
fn fs_rsm(in: VertexOut, @builtin(front_facing) front: bool) -> RsmOut {
    // The side the sun sees is the front here: its normal faces the sun.
    let s = material_surface(in, front);
    // Metals reflect no diffuse light (their specular bounce is not gathered).
    return rsm_texel(s.base_color * (1.0 - s.metallic), s.normal);
}
