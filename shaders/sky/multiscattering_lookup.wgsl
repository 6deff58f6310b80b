// Reading the multiple-scattering LUT (programs that bind `multiscattering_lut` and `lut_sampler`).

// Hillaire's Psi_ms at `position` for the sun toward `sun`: in-scattered radiance is sigma_s * Psi_ms.
fn multiple_scattering(position: vec3<f32>, sun: vec3<f32>) -> vec3<f32> {
    let r = length(position);
    let unit = vec2<f32>(
        dot(position, sun) / r * 0.5 + 0.5,
        (r - sky.bottom_radius) / (sky.top_radius - sky.bottom_radius),
    );
    let uv = uv_from_unit(clamp(unit, vec2<f32>(0.0), vec2<f32>(1.0)),
        vec2<f32>(textureDimensions(multiscattering_lut)));
    let enabled = f32(sky.multiscattering_enabled != 0u);
    return enabled * textureSampleLevel(multiscattering_lut, lut_sampler, uv, 0.0).rgb;
}
