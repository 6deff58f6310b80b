// import sky/aerial_slices.wgsl
// import sky/atmosphere.wgsl
// import sky/in_scattering.wgsl
// import sky/lookup.wgsl
// import sky/skyview_map.wgsl
// Hillaire 2020's aerial-perspective volume: per froxel (screen x and y, distance slice), the light
// the air scatters toward the camera between it and the slice's far end (rgb, per unit solar
// irradiance) and the mean transmittance over that path (a). One thread marches one column through
// all slices, two steps per slice.

const AERIAL_SUBSTEPS: u32 = 2u;

@compute @workgroup_size(8, 8)
fn cs_aerial(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(aerial_out);
    if any(id.xy >= size.xy) {
        return;
    }
    let uv = (vec2<f32>(id.xy) + 0.5) / vec2<f32>(size.xy);
    let ndc = vec2<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0);
    let near = frame.world_from_clip * vec4<f32>(ndc, 1.0, 1.0);
    let dir = normalize(near.xyz / near.w);
    let origin = observer_position();
    let sun = sky.sun_direction;
    let mu = dot(dir, sun);
    let phase_r = rayleigh_phase(mu);
    let phase_m = mie_phase(mu, sky.mie_g);
    // The air ends at the ground (no surface beyond it is seen).
    let t_ground = ground_hit(origin, dir);
    let t_limit = select(1e9, t_ground, t_ground > 0.0);
    let shadow = planet_shadow(origin, dir, sun);
    var transmittance = vec3<f32>(1.0);
    var radiance = vec3<f32>(0.0);
    var t = 0.0;
    for (var k = 0u; k < size.z; k += 1u) {
        let t_end = min(aerial_slice_end(f32(k), f32(size.z)), t_limit);
        let dt = max(t_end - t, 0.0) / f32(AERIAL_SUBSTEPS);
        for (var i = 0u; i < AERIAL_SUBSTEPS; i += 1u) {
            let q = origin + dir * (t + 0.5 * dt);
            let m = medium_at(length(q));
            // What lies past the froxel is not known here: the field's bands alone.
            let source = in_scattering(origin, dir, t, t + dt, sun, m, shadow, phase_r, phase_m,
                vec4<f32>(0.0));
            radiance += transmittance * source * step_length(m.extinction, dt);
            transmittance *= exp(-m.extinction * dt);
            t += dt;
        }
        let mean = (transmittance.r + transmittance.g + transmittance.b) / 3.0;
        textureStore(aerial_out, vec3<u32>(id.xy, k), vec4<f32>(radiance, mean));
    }
}
