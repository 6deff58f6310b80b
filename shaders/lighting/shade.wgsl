// Direct and ambient lighting of one surface point, in nits (before exposure).

/// Radiance leaving `s` at camera-relative `position` towards the camera (`v`, unit, pointing away from
/// the surface).
fn shade(s: Surface, position: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    var radiance = ambient(s, v, frame.ambient.rgb);
    for (var i = 0u; i < min(frame.directional_count, 4u); i++) {
        let light = frame.directional[i];
        radiance += brdf_cos(s, v, light.to_light.xyz) * light.illuminance.rgb;
    }
    return radiance + local_lights_radiance(s, position, v);
}
