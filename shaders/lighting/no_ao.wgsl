// No ambient occlusion pass (no meshes in the scene, or it is turned off): the ambient is as the
// surfaces' own occlusion leaves it.

fn ambient_visibility(pixel: vec2<i32>) -> f32 {
    return 1.0;
}
