// import rsm/texel.wgsl
// import terrain/terrain.wgsl
// The terrain into the reflective shadow map: every selected patch seen from the sun, its surface as
// the G-buffer has it (a dielectric: all of its albedo is diffuse).

@vertex
fn vs_terrain_rsm(@builtin(vertex_index) vertex: u32, @builtin(instance_index) instance: u32) -> TerrainOut {
    return terrain_vertex(vertex, instance, rsm.clip_from_world);
}

@fragment
fn fs_terrain_rsm(in: TerrainOut) -> RsmOut {
    let s = terrain_surface(in, false);
    return rsm_texel(s.base_color, s.normal);
}
