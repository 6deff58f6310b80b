// Per-object data of every mesh pass (mirrors runtime/src/frame_data.rs::Object).

struct Object {
    /// Camera-relative world space from object space, metres.
    world_from_object: mat4x4<f32>,
    /// Inverse transpose of the upper 3x3 of `world_from_object` (for normals), and in `[3][3]` the
    /// handedness: 1, or -1 when `world_from_object` mirrors (negative determinant), which swaps the
    /// rasteriser's front and back faces and the tangent frame's handedness.
    normal_from_object: mat4x4<f32>,
}
