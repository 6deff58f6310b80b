// import sky/atmosphere.wgsl
// The transmittance LUT: transmittance to space over (distance-to-top, altitude), Bruneton's mapping.

@compute @workgroup_size(8, 8)
fn cs_transmittance(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(transmittance_out);
    if any(id.xy >= size) {
        return;
    }
    let params = transmittance_params(unit_from_texel(id.xy, size));
    let r = params.x;
    let mu = params.y;
    let origin = vec3<f32>(0.0, r, 0.0);
    let dir = vec3<f32>(sqrt(max(1.0 - mu * mu, 0.0)), mu, 0.0);
    let t_end = max(sphere_exit(origin, dir, sky.top_radius), 0.0);
    let steps = max(sky.transmittance_steps, 1u);
    let dt = t_end / f32(steps);
    var depth = vec3<f32>(0.0);
    for (var i = 0u; i < steps; i += 1u) {
        let q = origin + dir * ((f32(i) + 0.5) * dt);
        depth += medium_at(length(q)).extinction * dt;
    }
    textureStore(transmittance_out, id.xy, vec4<f32>(exp(-depth), 1.0));
}
