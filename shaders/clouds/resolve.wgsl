// import clouds/uniform.wgsl
// Temporal reprojection of the low-resolution clouds: each pixel finds where its clouds (at the
// march's cloud distance) stood in the previous frame, reads the history there, clamps it to the range
// of this frame's 3x3 neighbourhood (so what moved or was uncovered cannot leave a trail) and blends
// this frame in with weight 1 / frames, frames counting up to the history's memory.

// The history at `uv` by Catmull-Rom over its 4x4 nearest texels (a bilinear read each frame would blur
// what the camera carries along), edges clamped.
fn history_catmull_rom(uv: vec2<f32>) -> vec4<f32> {
    let size = vec2<i32>(textureDimensions(cloud_history));
    let p = uv * vec2<f32>(size) - 0.5;
    let i = vec2<i32>(floor(p));
    let f = p - floor(p);
    let wx = catmull_rom_weights(f.x);
    let wy = catmull_rom_weights(f.y);
    var sum = vec4<f32>(0.0);
    for (var y = 0; y < 4; y += 1) {
        for (var x = 0; x < 4; x += 1) {
            let q = clamp(i + vec2<i32>(x - 1, y - 1), vec2<i32>(0), size - 1);
            sum += textureLoad(cloud_history, q, 0) * (wx[x] * wy[y]);
        }
    }
    return sum;
}

fn catmull_rom_weights(t: f32) -> array<f32, 4> {
    let t2 = t * t;
    let t3 = t2 * t;
    return array<f32, 4>(
        0.5 * (-t3 + 2.0 * t2 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (-3.0 * t3 + 4.0 * t2 + t),
        0.5 * (t3 - t2),
    );
}

@compute @workgroup_size(8, 8, 1)
fn cs_resolve(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<i32>(clouds.low_size);
    let p = vec2<i32>(id.xy);
    if p.x >= size.x || p.y >= size.y {
        return;
    }
    let current = textureLoad(cloud_current, p, 0);
    let depth = textureLoad(cloud_current_depth, p, 0);
    var lo = current;
    var hi = current;
    for (var dy = -1; dy <= 1; dy += 1) {
        for (var dx = -1; dx <= 1; dx += 1) {
            let q = clamp(p + vec2<i32>(dx, dy), vec2<i32>(0), size - 1);
            let c = textureLoad(cloud_current, q, 0);
            lo = min(lo, c);
            hi = max(hi, c);
        }
    }
    var frames = 1.0;
    var out = current;
    if clouds.history_valid != 0u {
        let scale = f32(clouds.resolution_divisor);
        let pixel = (vec2<f32>(p) + 0.5) * scale;
        let dir = cloud_view_direction(cloud_ndc(pixel));
        let then = clouds.previous_clip_from_world * vec4<f32>(dir * (depth.x * 1000.0) + clouds.camera_delta, 1.0);
        if then.w > 0.0 {
            let previous = then.xy / then.w;
            let uv = vec2<f32>(0.5 + 0.5 * previous.x, 0.5 - 0.5 * previous.y);
            if all(uv >= vec2<f32>(0.0)) && all(uv <= vec2<f32>(1.0)) {
                let history = history_catmull_rom(uv);
                let memory = textureSampleLevel(cloud_history_depth, cloud_history_sampler, uv, 0.0);
                frames = min(memory.y + 1.0, f32(clouds.history_frames));
                out = mix(clamp(history, lo, hi), current, 1.0 / frames);
            }
        }
    }
    textureStore(cloud_history_out, p, out);
    textureStore(cloud_history_depth_out, p, vec4<f32>(depth.x, frames, 0.0, 0.0));
}
