// The ambient light's visibility at each pixel, as the occlusion pass left it (runtime/src/ao,
// shaders/ao/): the deferred lighting multiplies the surface's own occlusion by it for the ambient's
// two lobes alone.

fn ambient_visibility(pixel: vec2<i32>) -> f32 {
    return textureLoad(ao_visibility, pixel, 0).r;
}
