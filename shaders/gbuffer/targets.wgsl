// The G-buffer's colour targets, as every pass writing it fills them (runtime/src/gbuffer/mod.rs has
// their formats): base colour (sRGB), octahedral normal (camera-relative world space), metallic /
// roughness / occlusion / translucency, emissive (pre-exposed); depth is reversed Z.

struct GBufferOut {
    @location(0) base_color: vec4<f32>,
    @location(1) normal: vec4<f32>,
    @location(2) material: vec4<f32>,
    @location(3) emissive: vec4<f32>,
}
