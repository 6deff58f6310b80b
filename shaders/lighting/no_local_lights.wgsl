// import common/brdf.wgsl
// A scene without point or spot lights: no light buffer exists, and this costs nothing.

fn local_lights_radiance(s: Surface, position: vec3<f32>, v: vec3<f32>, pixel: vec2<f32>) -> vec3<f32> {
    return vec3<f32>(0.0);
}
