// import terrain/patch.wgsl
// The terrain into the sun's shadow maps: every selected patch, in or out of the camera's frustum
// (mountains behind the camera still shade what it sees).

@vertex
fn vs_terrain_caster(@builtin(vertex_index) vertex: u32, @builtin(instance_index) instance: u32) -> @builtin(position) vec4<f32> {
    let v = patch_vertex(patches[instance], vertex);
    return shadow_view.clip_from_world * vec4<f32>(v.position, 1.0);
}
