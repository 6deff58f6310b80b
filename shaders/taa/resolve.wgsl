// import common/finite.wgsl
// import taa/uniform.wgsl
// Temporal anti-aliasing's resolve (Karis 2014, with Salvi 2016's variance clipping): the frame,
// drawn with a sub-pixel jitter that changes every frame, blended into the history of the frames
// before it, reprojected by the camera's motion from the depth. The history is read with a
// Catmull-Rom filter (no blur where it moves) and clipped into the current neighbourhood's colour
// box in YCoCg (what it holds that the neighbourhood does not, a disoccluded or changed surface, is
// not kept), and both are weighed by 1 / (1 + luma) so a bright sample does not flicker through.
// Surfaces that move of themselves (the ocean's waves, the grass in the wind) add their own motion
// (`taa_surface_motion`, from taa/motion.wgsl or taa/still.wgsl).

fn taa_ycocg(c: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(
        0.25 * c.r + 0.5 * c.g + 0.25 * c.b,
        0.5 * c.r - 0.5 * c.b,
        -0.25 * c.r + 0.5 * c.g - 0.25 * c.b,
    );
}

fn taa_rgb(c: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(c.x + c.y - c.z, c.x + c.z, c.x - c.y - c.z);
}

fn taa_luma(c: vec3<f32>) -> f32 {
    return dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
}

/// The history at `uv` through a Catmull-Rom filter, from nine bilinear reads (the corner weights'
/// taps merged in pairs).
fn taa_history(uv: vec2<f32>, size: vec2<f32>) -> vec3<f32> {
    let p = uv * size;
    let centre = floor(p - 0.5) + 0.5;
    let f = p - centre;
    let w0 = f * (-0.5 + f * (1.0 - 0.5 * f));
    let w1 = 1.0 + f * f * (-2.5 + 1.5 * f);
    let w2 = f * (0.5 + f * (2.0 - 1.5 * f));
    let w3 = f * f * (-0.5 + 0.5 * f);
    let w12 = w1 + w2;
    let at0 = (centre - 1.0) / size;
    let at12 = (centre + w2 / w12) / size;
    let at3 = (centre + 2.0) / size;
    let xs = array<f32, 3>(at0.x, at12.x, at3.x);
    let ys = array<f32, 3>(at0.y, at12.y, at3.y);
    let wx = array<f32, 3>(w0.x, w12.x, w3.x);
    let wy = array<f32, 3>(w0.y, w12.y, w3.y);
    var sum = vec3<f32>(0.0);
    var weight = 0.0;
    for (var j = 0; j < 3; j++) {
        for (var i = 0; i < 3; i++) {
            let w = wx[i] * wy[j];
            sum += textureSampleLevel(taa_previous, taa_sampler, vec2<f32>(xs[i], ys[j]), 0.0).rgb * w;
            weight += w;
        }
    }
    return max(sum / weight, vec3<f32>(0.0));
}

/// `h` pulled along the line to `centre` into the box of half size `extent` around it.
fn taa_clip(h: vec3<f32>, centre: vec3<f32>, extent: vec3<f32>) -> vec3<f32> {
    let d = h - centre;
    let reach = abs(d) / max(extent, vec3<f32>(1e-6));
    let worst = max(reach.x, max(reach.y, reach.z));
    return select(h, centre + d / worst, worst > 1.0);
}

@compute @workgroup_size(8, 8, 1)
fn cs_taa(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<i32>(textureDimensions(taa_current));
    let p = vec2<i32>(id.xy);
    if p.x >= size.x || p.y >= size.y {
        return;
    }
    let current = textureLoad(taa_current, p, 0).rgb;
    // The neighbourhood's mean and spread, in YCoCg.
    var m1 = vec3<f32>(0.0);
    var m2 = vec3<f32>(0.0);
    var lowest = vec3<f32>(1e30);
    var highest = vec3<f32>(-1e30);
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let q = clamp(p + vec2<i32>(dx, dy), vec2<i32>(0), size - 1);
            let c = taa_ycocg(textureLoad(taa_current, q, 0).rgb);
            m1 += c;
            m2 += c * c;
            lowest = min(lowest, c);
            highest = max(highest, c);
        }
    }
    let mean = m1 / 9.0;
    let sigma = sqrt(max(m2 / 9.0 - mean * mean, vec3<f32>(0.0)));
    // The clip box: mean +- gamma sigma, within the neighbourhood's range (so an edge's history,
    // whose spread is wide, cannot overshoot either side: no dark or bright rim where it moves).
    let box_low = max(lowest, mean - sigma * taa.gamma);
    let box_high = min(highest, mean + sigma * taa.gamma);
    // Where this pixel's surface was in the previous frame (points at infinity, depth 0, move with
    // the camera's turn alone: their w is 0).
    let dims = vec2<f32>(size);
    let uv = (vec2<f32>(p) + 0.5) / dims;
    let ndc = vec2<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0);
    let depth = textureLoad(taa_depth, p, 0);
    let world = taa.world_from_clip * vec4<f32>(ndc, depth, 1.0);
    let now = taa.clip_from_world * world;
    // Where the surface itself was (homogeneous: nothing moves at infinity).
    let was = world - vec4<f32>(taa_surface_motion(p) * world.w, 0.0);
    let before = taa.previous_clip_from_world * was;
    let to_uv = vec2<f32>(0.5, -0.5);
    let motion = (before.xy / before.w - now.xy / now.w) * to_uv;
    let history_uv = uv + motion;
    let inside = all(history_uv >= vec2<f32>(0.0)) && all(history_uv <= vec2<f32>(1.0));
    var out = current;
    if taa.reset == 0u && inside && before.w > 0.0 {
        var history = taa_history(history_uv, dims);
        // A NaN or an infinity the history met stays out of it: the frame takes over there.
        if non_finite(history) {
            history = current;
        }
        history = taa_rgb(taa_clip(taa_ycocg(history), 0.5 * (box_low + box_high), 0.5 * (box_high - box_low)));
        let wc = taa.blend / (1.0 + taa_luma(current));
        let wh = (1.0 - taa.blend) / (1.0 + taa_luma(history));
        out = (current * wc + history * wh) / (wc + wh);
    }
    textureStore(taa_out, p, vec4<f32>(max(hdr_clamp(out, FINITE_TAA), vec3<f32>(0.0)), 1.0));
}
