// The surfaces' own motion for the resolve where nothing in the frame moves of itself (or the
// setting is off): none, and no target for it.

fn taa_surface_motion(p: vec2<i32>) -> vec3<f32> {
    return vec3<f32>(0.0);
}
