// import common/frame.wgsl
// import common/octahedral.wgsl
// import rsm/uniform.wgsl
// The resolve (compute, one thread per full-resolution pixel): the gathered pixels of the 4x4
// neighbourhood around this pixel, each weighted by a tent over two gathered pixels, by how closely its
// surface lies on this pixel's plane and by how alike the normals are (a geometry-aware filter and
// upsample: the rotated patterns' noise averages out, and light does not leak across edges). Writes the
// irradiance the deferred lighting reflects.

@compute @workgroup_size(8, 8, 1)
fn cs_resolve(@builtin(global_invocation_id) id: vec3<u32>) {
    if any(id.xy >= rsm.full_size) {
        return;
    }
    let pixel = vec2<i32>(id.xy);
    let depth = textureLoad(gbuffer_depth, pixel, 0);
    if depth <= 0.0 {
        textureStore(rsm_indirect_out, pixel, vec4<f32>(0.0, 0.0, 0.0, 1.0));
        return;
    }
    let x = frame_position(vec2<f32>(pixel) + 0.5, depth);
    let n = oct_decode(textureLoad(gbuffer_normal, pixel, 0).xy);
    // How far off this pixel's plane a neighbour's surface may lie, m: grows with the distance.
    let tolerance = 0.02 * length(x) + 0.01;
    let low_size = vec2<i32>(rsm.low_size);
    let q = (vec2<f32>(pixel) + 0.5) / f32(rsm.resolution_divisor) - 0.5;
    let base = vec2<i32>(floor(q)) - 1;
    var sum = vec3<f32>(0.0);
    var total = 0.0;
    for (var k = 0; k < 16; k += 1) {
        let t = base + vec2<i32>(k & 3, k >> 2u);
        if any(t < vec2<i32>(0)) || any(t >= low_size) {
            continue;
        }
        let away = abs(vec2<f32>(t) - q);
        let tent = max(1.0 - 0.5 * away.x, 0.0) * max(1.0 - 0.5 * away.y, 0.0);
        let source = rsm_source_pixel(t);
        let source_depth = textureLoad(gbuffer_depth, source, 0);
        if tent <= 0.0 || source_depth <= 0.0 {
            continue;
        }
        let off_plane = abs(dot(n, frame_position(vec2<f32>(source) + 0.5, source_depth) - x)) / tolerance;
        let alike = max(dot(n, oct_decode(textureLoad(gbuffer_normal, source, 0).xy)), 0.0);
        let w = tent * pow(alike, 8.0) / (1.0 + off_plane * off_plane);
        sum += textureLoad(rsm_gathered, t, 0).rgb * w;
        total += w;
    }
    let e = select(vec3<f32>(0.0), sum / max(total, 1e-30), total > 1e-6);
    textureStore(rsm_indirect_out, pixel, vec4<f32>(e, 1.0));
}
