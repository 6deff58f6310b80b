// import common/frame.wgsl
// import common/octahedral.wgsl
// import ao/uniform.wgsl
// The occlusion's spatial filter (compute, one thread per pixel): a 5x5 window whose outer rows and
// columns weigh half, so each of the 4x4 pattern's sixteen turns counts alike and its noise cancels,
// each neighbour weighted too by how closely its surface lies on this pixel's plane and how alike
// the normals are (no occlusion bleeds across an edge). The visible and the open arcs are averaged
// apart and divided after. Writes the visibility the deferred lighting reads.

/// Visible over open arcs, within [0, 1].
fn ao_ratio(arcs: vec2<f32>) -> f32 {
    return clamp(arcs.x / max(arcs.y, 1e-6), 0.0, 1.0);
}

@compute @workgroup_size(8, 8, 1)
fn cs_ao_filter(@builtin(global_invocation_id) id: vec3<u32>) {
    if any(id.xy >= gtao.size) {
        return;
    }
    let pixel = vec2<i32>(id.xy);
    let centre = ao_surface(pixel);
    let raw = textureLoad(ao_raw, pixel, 0).rg;
    if centre.w == 0.0 {
        textureStore(ao_out, pixel, vec4<f32>(1.0));
        return;
    }
    let x = centre.xyz;
    let n = oct_decode(textureLoad(gbuffer_normal, pixel, 0).xy);
    // How far off this pixel's plane a neighbour's surface may lie, m: grows with the distance.
    let tolerance = 0.01 * length(x) + 0.005;
    var sum = vec2<f32>(0.0);
    var total = 0.0;
    for (var k = 0; k < 25; k += 1) {
        let o = vec2<i32>(k % 5 - 2, k / 5 - 2);
        let q = ao_surface(pixel + o);
        if q.w == 0.0 {
            continue;
        }
        let window = select(1.0, 0.5, abs(o.x) == 2) * select(1.0, 0.5, abs(o.y) == 2);
        let off_plane = abs(dot(n, q.xyz - x)) / tolerance;
        let alike = max(dot(n, oct_decode(textureLoad(gbuffer_normal, pixel + o, 0).xy)), 0.0);
        let w = window * pow(alike, 8.0) / (1.0 + off_plane * off_plane);
        sum += textureLoad(ao_raw, pixel + o, 0).rg * w;
        total += w;
    }
    let filtered = select(ao_ratio(raw), ao_ratio(sum), total > 1e-4);
    textureStore(ao_out, pixel, vec4<f32>(filtered, 0.0, 0.0, 1.0));
}
