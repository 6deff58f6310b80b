// Hillaire's multiple-scattering LUT: Psi_ms = L_2 / (1 - f_ms) over (sun zenith cosine, altitude),
// from 64 directions (an 8 x 8 grid over the sphere), isotropic phase. Unlike the paper, the transfer
// f_ms includes the ground's bounce (albedo times transmittance to it): against the f64 reference
// this halves the error with the default albedo of 0.3.

struct Transfer {
    second_order: vec3<f32>,
    transfer: vec3<f32>,
}

fn integrate_transfer(origin: vec3<f32>, dir: vec3<f32>, sun: vec3<f32>, steps: u32) -> Transfer {
    let t_ground = ground_hit(origin, dir);
    let t_top = max(sphere_exit(origin, dir, sky.top_radius), 0.0);
    let t_end = select(t_top, t_ground, t_ground > 0.0);
    let dt = t_end / f32(steps);
    var transmittance = vec3<f32>(1.0);
    var out: Transfer;
    out.second_order = vec3<f32>(0.0);
    out.transfer = vec3<f32>(0.0);
    for (var i = 0u; i < steps; i += 1u) {
        let q = origin + dir * ((f32(i) + 0.5) * dt);
        let m = medium_at(length(q));
        let scattering = m.rayleigh + vec3<f32>(m.mie);
        let weight = transmittance * step_length(m.extinction, dt);
        out.second_order += weight * scattering * transmittance_to_space(q, sun) / (4.0 * PI);
        out.transfer += weight * scattering;
        transmittance *= exp(-m.extinction * dt);
    }
    if t_ground > 0.0 {
        let g = origin + dir * t_ground;
        let n = normalize(g);
        let lit = max(dot(n, sun), 0.0) * transmittance_to_space(g + n * GROUND_OFFSET_KM, sun);
        out.second_order += transmittance * lit * sky.ground_albedo / PI;
        // Unit isotropic radiance lights the ground with irradiance pi; it returns albedo.
        out.transfer += transmittance * sky.ground_albedo;
    }
    return out;
}

@compute @workgroup_size(8, 8)
fn cs_multiscattering(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(multiscattering_out);
    if any(id.xy >= size) {
        return;
    }
    let unit = unit_from_texel(id.xy, size);
    let mu_s = unit.x * 2.0 - 1.0;
    let r = sky.bottom_radius + max(unit.y * (sky.top_radius - sky.bottom_radius), GROUND_OFFSET_KM);
    let origin = vec3<f32>(0.0, r, 0.0);
    let sun = vec3<f32>(sqrt(max(1.0 - mu_s * mu_s, 0.0)), mu_s, 0.0);
    let steps = max(sky.multiscattering_steps, 1u);
    var second_order = vec3<f32>(0.0);
    var transfer = vec3<f32>(0.0);
    for (var i = 0u; i < 8u; i += 1u) {
        for (var j = 0u; j < 8u; j += 1u) {
            let cos_theta = 1.0 - 2.0 * (f32(i) + 0.5) / 8.0;
            let sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
            let phi = 2.0 * PI * (f32(j) + 0.5) / 8.0;
            let dir = vec3<f32>(cos(phi) * sin_theta, cos_theta, sin(phi) * sin_theta);
            let t = integrate_transfer(origin, dir, sun, steps);
            second_order += t.second_order;
            transfer += t.transfer;
        }
    }
    second_order /= 64.0;
    transfer /= 64.0;
    let psi = second_order / max(vec3<f32>(1.0) - transfer, vec3<f32>(1e-3));
    textureStore(multiscattering_out, id.xy, vec4<f32>(psi, 1.0));
}
