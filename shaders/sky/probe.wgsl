// import sky/skyview_lookup.wgsl
// The sky's radiance for a list of view directions, as the sky pass reads it (for tests and the
// report).

@compute @workgroup_size(64)
fn cs_probe(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= arrayLength(&probe_directions) {
        return;
    }
    let view = normalize(probe_directions[id.x].xyz);
    probe_radiance[id.x] = vec4<f32>(sky_radiance(view), 1.0);
}
