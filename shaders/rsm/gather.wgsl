// import common/finite.wgsl
// import common/frame.wgsl
// import common/octahedral.wgsl
// import rsm/uniform.wgsl
// The gather (compute, one thread per gathered pixel): the irradiance one bounce of the sun's light
// brings to the surface at the pixel's block centre, from the map's texels the pattern picks around the
// surface's projection into the map, the pattern turned per pixel by interleaved gradient noise.
//
// Each texel is a small Lambertian emitter of its flux Phi: at a receiver x (unit normal n) a distance
// d away it gives Phi cos(theta_p) cos(theta_x) / (pi max(d, d_min)^2); a sample stands for
// `weight * radius^2` texels. Nothing is scaled or clamped beyond the HDR target's range: the sum
// estimates the brute-force sum over every texel (`reference::rsm`).

/// Camera-relative world position of map texel `t` from its depth (reversed, above 0 where a surface was
/// drawn).
fn rsm_texel_position(t: vec2<i32>, depth: f32) -> vec3<f32> {
    let uv = (vec2<f32>(t) + 0.5) / f32(rsm.resolution);
    let p = rsm.world_from_clip * vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, depth, 1.0);
    return p.xyz / p.w;
}

/// Irradiance at `x` (unit normal `n`) from map texel `t`, pre-exposed.
fn rsm_texel_irradiance(t: vec2<i32>, x: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let depth = textureLoad(rsm_depth, t, 0);
    if depth <= 0.0 {
        return vec3<f32>(0.0);
    }
    let to_receiver = x - rsm_texel_position(t, depth);
    let d2 = dot(to_receiver, to_receiver);
    if d2 <= 0.0 {
        return vec3<f32>(0.0);
    }
    let n_p = oct_decode(textureLoad(rsm_normal, t, 0).xy);
    // cos(theta_p) cos(theta_x) d^2, at most d^2: the ratio below is in [0, 1].
    let cosines = max(dot(n_p, to_receiver), 0.0) * max(-dot(n, to_receiver), 0.0);
    let flux = textureLoad(rsm_radiosity, t, 0).rgb * rsm.texel_area_m2;
    let nearest = rsm.min_distance_m;
    return flux * ((cosines / d2) / (PI * max(d2, nearest * nearest)));
}

/// The gathered irradiance at `x` (unit normal `n`), the pattern turned by `rotation` radians.
fn rsm_gather(x: vec3<f32>, n: vec3<f32>, rotation: f32) -> vec3<f32> {
    let clip = rsm.clip_from_world * vec4<f32>(x, 1.0);
    let size = f32(rsm.resolution);
    let centre = vec2<f32>(clip.x * 0.5 + 0.5, 0.5 - clip.y * 0.5) * size;
    let radius = rsm.radius_texels;
    let c = cos(rotation);
    let s = sin(rotation);
    var e = vec3<f32>(0.0);
    for (var k = 0u; k < min(rsm.sample_count, RSM_MAX_SAMPLES); k += 1u) {
        let sample = rsm.samples[k];
        let offset = vec2<f32>(c * sample.x - s * sample.y, s * sample.x + c * sample.y) * radius;
        let t = floor(centre + offset);
        if any(t < vec2<f32>(0.0)) || any(t >= vec2<f32>(size)) {
            continue;
        }
        e += rsm_texel_irradiance(vec2<i32>(t), x, n) * (sample.z * radius * radius);
    }
    return hdr_clamp(e, FINITE_RSM_GATHER);
}

@compute @workgroup_size(8, 8, 1)
fn cs_gather(@builtin(global_invocation_id) id: vec3<u32>) {
    if any(id.xy >= rsm.low_size) {
        return;
    }
    let low = vec2<i32>(id.xy);
    let pixel = rsm_source_pixel(low);
    let depth = textureLoad(gbuffer_depth, pixel, 0);
    var e = vec3<f32>(0.0);
    if depth > 0.0 {
        let x = frame_position(vec2<f32>(pixel) + 0.5, depth);
        let n = oct_decode(textureLoad(gbuffer_normal, pixel, 0).xy);
        e = rsm_gather(x, n, 2.0 * PI * interleaved_gradient_noise(vec2<f32>(low)));
    }
    textureStore(rsm_gathered_out, low, vec4<f32>(e, 1.0));
}
