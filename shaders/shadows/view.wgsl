// One shadow map layer's view, as every caster pass reads it.

struct ShadowView {
    /// The light's clip space from camera-relative world space; depth reversed (nearer the light is greater).
    clip_from_world: mat4x4<f32>,
}
