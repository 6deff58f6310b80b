// import common/brdf.wgsl
// No reflective shadow map in this scene (or it is turned off): no bounce light.

fn indirect_radiance(s: Surface, pixel: vec2<i32>) -> vec3<f32> {
    return vec3<f32>(0.0);
}
