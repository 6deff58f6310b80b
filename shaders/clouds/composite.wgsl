// import clouds/uniform.wgsl
// The clouds over the frame at full resolution: the four nearest low-resolution pixels, each weighted
// bilinearly and by how well the surface distance it marched to matches this pixel's (a joint
// bilateral upsample, so clouds neither bleed over the edges of near geometry nor leave halos around
// it), blended as (One, SrcAlpha): what the clouds send plus what lies behind times their
// transmittance.

fn surface_km(coord: vec2<f32>) -> f32 {
    let depth = textureLoad(cloud_scene_depth, vec2<i32>(coord), 0);
    if depth <= 0.0 {
        return CLOUD_FAR * 0.001;
    }
    let p = frame.world_from_clip * vec4<f32>(cloud_ndc(coord), depth, 1.0);
    return length(p.xyz / p.w) * 0.001;
}

@fragment
fn fs_clouds(@builtin(position) coord: vec4<f32>) -> @location(0) vec4<f32> {
    let size = vec2<i32>(clouds.low_size);
    let here = surface_km(coord.xy);
    let q = coord.xy / f32(clouds.resolution_divisor) - 0.5;
    let base = vec2<i32>(floor(q));
    let f = q - floor(q);
    var sum = vec4<f32>(0.0);
    var total = 0.0;
    var best = vec4<f32>(0.0, 0.0, 0.0, 1.0);
    var best_mismatch = 1e30;
    for (var k = 0; k < 4; k += 1) {
        let o = vec2<i32>(k & 1, k >> 1u);
        let texel = clamp(base + o, vec2<i32>(0), size - 1);
        let bilinear = select(1.0 - f.x, f.x, o.x == 1) * select(1.0 - f.y, f.y, o.y == 1);
        let marched = textureLoad(cloud_depth, texel, 0).y;
        let mismatch = abs(marched - here) / max(min(marched, here), 1e-3);
        let c = textureLoad(cloud_resolved, texel, 0);
        let w = bilinear / (1e-3 + mismatch);
        sum += c * w;
        total += w;
        if mismatch < best_mismatch {
            best_mismatch = mismatch;
            best = c;
        }
    }
    if total < 1e-6 {
        return best;
    }
    return sum / total;
}
