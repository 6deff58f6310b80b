// import common/brdf.wgsl
// import lighting/ambient.wgsl
// import common/frame.wgsl
// Direct and ambient lighting of one surface point, in nits (before exposure).

/// The lobes the frame asks for (`frame.lobes`: all of them, or one alone for a debug view).
fn weigh(l: Lobes) -> vec3<f32> {
    let diffuse = select(0.0, 1.0, (frame.lobes & LOBE_DIFFUSE) != 0u);
    let specular = select(0.0, 1.0, (frame.lobes & LOBE_SPECULAR) != 0u);
    return l.diffuse * diffuse + l.specular * specular;
}

/// Radiance a translucent surface passes through from `light` behind it, before its shadow: Lambertian
/// transmission of `translucency` of the light on its back, coloured by its base colour (reflection and
/// transmission together stay at most the incoming light while translucency <= 1 - base colour).
fn translucent(s: Surface, light: DirectionalLight) -> vec3<f32> {
    let behind = max(-dot(s.normal, light.to_light.xyz), 0.0);
    if s.translucency <= 0.0 || behind <= 0.0 || (frame.lobes & LOBE_DIFFUSE) == 0u {
        return vec3<f32>(0.0);
    }
    return s.base_color * (s.translucency * behind / PI) * light.illuminance.rgb;
}

/// Radiance leaving `s` at camera-relative `position` towards the camera (`v`, unit, pointing away from
/// the surface), seen at `pixel` (which rotates the shadow filters' taps). The first directional light
/// (the sun) is the one that casts shadows.
fn shade(s: Surface, position: vec3<f32>, v: vec3<f32>, pixel: vec2<f32>) -> vec3<f32> {
    var radiance = weigh(ambient(s, v));
    for (var i = 0u; i < min(frame.directional_count, 4u); i++) {
        let light = frame.directional[i];
        var direct = weigh(brdf_cos(s, v, light.to_light.xyz)) * light.illuminance.rgb;
        var through = translucent(s, light);
        // Light on the front (direct) and through the back (translucent) exclude each other, so one
        // shadow lookup serves both, on the side the light reaches (the back is shadowed as a surface
        // facing the other way). One call site keeps one copy of the filter in the compiled shader.
        let front = any(direct > vec3<f32>(0.0));
        if i == 0u && (front || any(through > vec3<f32>(0.0))) {
            let visible = sun_shadow(position, select(-s.normal, s.normal, front), pixel);
            direct *= visible;
            through *= visible;
        }
        radiance += direct + through;
    }
    return radiance + local_lights_radiance(s, position, v, pixel);
}
