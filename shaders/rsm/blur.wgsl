// import common/frame.wgsl
// import common/octahedral.wgsl
// import rsm/uniform.wgsl
// The gathered bounce blurred at its own resolution (compute, one thread per gathered pixel), across
// then down: nine gathered pixels on a line, each weighted by a Gaussian (sigma two pixels), by how
// closely its surface lies on this pixel's plane and by how alike the normals are. The rotated patterns'
// noise averages out over the neighbours' different rotations; light does not leak across edges.

/// A gathered pixel's surface: camera-relative position and unit normal, or none (nothing drawn).
struct RsmSurface {
    position: vec3<f32>,
    normal: vec3<f32>,
    drawn: bool,
}

fn rsm_surface(low: vec2<i32>) -> RsmSurface {
    let pixel = rsm_source_pixel(low);
    let depth = textureLoad(gbuffer_depth, pixel, 0);
    var s: RsmSurface;
    s.drawn = depth > 0.0;
    if s.drawn {
        s.position = frame_position(vec2<f32>(pixel) + 0.5, depth);
        s.normal = oct_decode(textureLoad(gbuffer_normal, pixel, 0).xy);
    }
    return s;
}

fn rsm_blur(low: vec2<i32>, step: vec2<i32>) {
    let here = rsm_surface(low);
    if !here.drawn {
        textureStore(rsm_blur_out, low, vec4<f32>(0.0, 0.0, 0.0, 1.0));
        return;
    }
    // How far off this pixel's plane a neighbour's surface may lie, m: grows with the distance.
    let tolerance = 0.02 * length(here.position) + 0.01;
    let size = vec2<i32>(rsm.low_size);
    var sum = vec3<f32>(0.0);
    var total = 0.0;
    for (var k = -4; k <= 4; k += 1) {
        let t = low + step * k;
        if any(t < vec2<i32>(0)) || any(t >= size) {
            continue;
        }
        let there = rsm_surface(t);
        if !there.drawn {
            continue;
        }
        let off_plane = abs(dot(here.normal, there.position - here.position)) / tolerance;
        let alike = max(dot(here.normal, there.normal), 0.0);
        let w = exp(-0.125 * f32(k * k)) * pow(alike, 8.0) / (1.0 + off_plane * off_plane);
        sum += textureLoad(rsm_blur_in, t, 0).rgb * w;
        total += w;
    }
    // The pixel itself weighs about 1.
    textureStore(rsm_blur_out, low, vec4<f32>(sum / max(total, 1e-6), 1.0));
}

@compute @workgroup_size(8, 8, 1)
fn cs_blur_across(@builtin(global_invocation_id) id: vec3<u32>) {
    if all(id.xy < rsm.low_size) {
        rsm_blur(vec2<i32>(id.xy), vec2<i32>(1, 0));
    }
}

@compute @workgroup_size(8, 8, 1)
fn cs_blur_down(@builtin(global_invocation_id) id: vec3<u32>) {
    if all(id.xy < rsm.low_size) {
        rsm_blur(vec2<i32>(id.xy), vec2<i32>(0, 1));
    }
}
