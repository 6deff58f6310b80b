// import common/frame.wgsl
// A scene without shadow-casting lights: no shadow map exists, and these cost nothing.

fn sun_shadow(position: vec3<f32>, normal: vec3<f32>, pixel: vec2<f32>) -> f32 {
    return 1.0;
}

fn local_shadow(light: LocalLight, position: vec3<f32>, normal: vec3<f32>, pixel: vec2<f32>) -> f32 {
    return 1.0;
}

fn shadow_debug(radiance: vec3<f32>, position: vec3<f32>, normal: vec3<f32>, pixel: vec2<f32>) -> vec3<f32> {
    return radiance;
}
