// import common/brdf.wgsl
// import common/frame.wgsl
// One bounce of the sun's light (runtime/src/rsm): the irradiance the reflective shadow map's gather and
// resolve left at each pixel, reflected by the surface's diffuse lobe. Pre-exposed.

fn indirect_radiance(s: Surface, pixel: vec2<i32>) -> vec3<f32> {
    if (frame.lobes & LOBE_DIFFUSE) == 0u {
        return vec3<f32>(0.0);
    }
    let e = textureLoad(rsm_indirect, pixel, 0).rgb;
    return s.base_color * (1.0 - s.metallic) * s.occlusion / PI * e;
}
