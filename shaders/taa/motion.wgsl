// The surfaces' own motion for the resolve (with moving surfaces in the frame): what the
// `taa.motion` target holds at a pixel, the camera-relative metres its surface moved since the
// previous frame (the grass in the wind, the ocean's waves; 0 where nothing moved of itself).

fn taa_surface_motion(p: vec2<i32>) -> vec3<f32> {
    return textureLoad(taa_motion, p, 0).xyz;
}
