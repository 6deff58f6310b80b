// import sky/atmosphere.wgsl
// import sky/lut_sample.wgsl
// Reading the transmittance LUT (programs that bind `transmittance_lut`).

// Transmittance from `position` (km, planet centre at the origin) toward `dir` to space; 0 when the
// ground is in the way.
fn transmittance_to_space(position: vec3<f32>, dir: vec3<f32>) -> vec3<f32> {
    if ground_hit(position, dir) > 0.0 {
        return vec3<f32>(0.0);
    }
    let r = length(position);
    let unit = transmittance_uv(r, dot(position, dir) / r);
    let uv = uv_from_unit(unit, vec2<f32>(textureDimensions(transmittance_lut)));
    return lut_sample(transmittance_lut, uv).rgb;
}

// (1 - exp(-sigma_t dt)) / sigma_t per channel, dt where sigma_t vanishes.
fn step_length(extinction: vec3<f32>, dt: f32) -> vec3<f32> {
    let optical = extinction * dt;
    let exact = (vec3<f32>(1.0) - exp(-optical)) / max(extinction, vec3<f32>(1e-12));
    return select(exact, vec3<f32>(dt), optical < vec3<f32>(1e-6));
}
