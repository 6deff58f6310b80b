// Temporal anti-aliasing's parameters (runtime/src/taa/shader.rs `Taa`), read by its resolve and by
// the occlusion's temporal filter (ao/temporal.wgsl), which reprojects with the same matrices.

struct Taa {
    /// Camera-relative world from this frame's clip space, with its jitter.
    world_from_clip: mat4x4<f32>,
    /// Clip spaces without their jitter: this frame's, and the previous frame's from this frame's
    /// camera-relative world.
    clip_from_world: mat4x4<f32>,
    previous_clip_from_world: mat4x4<f32>,
    /// The current frame's share of the blend, and the clip box's half size in standard deviations.
    blend: f32,
    gamma: f32,
    /// 1 when the history holds nothing to keep (the first frame, a cut, a resize).
    reset: u32,
    _pad0: u32,
}
