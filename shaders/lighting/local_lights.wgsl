// import common/brdf.wgsl
// import lighting/shade.wgsl
// Point and spot lights: inverse-square falloff, windowed to zero at the light's range (Karis 2013), and
// the spot cone's smooth edge.

fn distance_window(distance: f32, range: f32) -> f32 {
    let r = distance / range;
    let w = clamp(1.0 - r * r * r * r, 0.0, 1.0);
    return w * w;
}

fn local_lights_radiance(s: Surface, position: vec3<f32>, v: vec3<f32>, pixel: vec2<f32>) -> vec3<f32> {
    var radiance = vec3<f32>(0.0);
    for (var i = 0u; i < frame.local_count; i++) {
        let light = local_lights[i];
        let to_light = light.position - position;
        // A light inside the surface would divide by zero; 1 mm is as close as it gets.
        let d2 = max(dot(to_light, to_light), 1e-6);
        let l = to_light * inverseSqrt(d2);
        var attenuation = distance_window(sqrt(d2), light.range_m) / d2;
        if light.spot != 0u {
            let cd = dot(-l, light.direction);
            let t = clamp((cd - light.cos_outer) * light.inv_cone_width, 0.0, 1.0);
            attenuation *= t * t;
        }
        if attenuation > 0.0 {
            attenuation *= local_shadow(light, position, s.normal, pixel);
        }
        radiance += weigh(brdf_cos(s, v, l)) * light.intensity * attenuation;
    }
    return radiance;
}
