// import clouds/common.wgsl
// import common/frame.wgsl
// The clouds' light without a sky: the frame's first directional light as the sun, unattenuated, and
// its uniform ambient; no air in front of them. The measurement against the f64 reference uses this
// light, which the reference can evaluate exactly.

fn cloud_sun_direction() -> vec3<f32> {
    return normalize(frame.directional[0].to_light.xyz);
}

fn cloud_sun_illuminance(p: vec3<f32>) -> vec3<f32> {
    return select(vec3<f32>(0.0), frame.directional[0].illuminance.rgb, frame.directional_count > 0u);
}

// The ambient's irradiance over pi facing `n` (nits).
fn cloud_ambient(n: vec3<f32>) -> vec3<f32> {
    return ambient_irradiance(n);
}

fn cloud_through_air(m: CloudMarch, uv: vec2<f32>, dir: vec3<f32>) -> vec4<f32> {
    return vec4<f32>(m.radiance, m.transmittance);
}
