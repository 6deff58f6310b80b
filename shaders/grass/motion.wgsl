// The blades' motion for temporal anti-aliasing (the `taa.motion` pass, after the G-buffer): each
// blade drawn again over the G-buffer's depth (equal where it won, so only its visible pixels), with
// the distance each point moved in the wind since the previous frame's time, camera-relative
// metres. The camera's own motion is not in it: the resolve reprojects that from the depth.

struct BladeMotionOut {
    @builtin(position) @invariant clip: vec4<f32>,
    @location(0) moved: vec3<f32>,
}

@vertex
fn vs_blade_motion(@builtin(vertex_index) vertex: u32, @builtin(instance_index) instance: u32) -> BladeMotionOut {
    let blade = blades[instance];
    let now = blade_point(blade, vertex, grass.time_s).position;
    let before = blade_point(blade, vertex, grass.previous_time_s).position;
    var out: BladeMotionOut;
    out.clip = frame.clip_from_world * vec4<f32>(now, 1.0);
    out.moved = now - before;
    return out;
}

@fragment
fn fs_blade_motion(in: BladeMotionOut) -> @location(0) vec4<f32> {
    return vec4<f32>(in.moved, 1.0);
}
