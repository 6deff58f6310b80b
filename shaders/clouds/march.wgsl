// import clouds/common.wgsl
// import clouds/uniform.wgsl
// import common/finite.wgsl
// import common/frame.wgsl
// The frame's march at low resolution: one ray through the centre of each block of full-resolution
// pixels, up to the scene's surface there, its steps jittered per pixel and frame (interleaved
// gradient noise plus the frame's golden-ratio offset), so the temporal resolve averages them.

// Distance (m) to the scene's surface at full-resolution texel `texel`, or CLOUD_FAR over the sky.
fn scene_distance(texel: vec2<i32>, ndc: vec2<f32>) -> f32 {
    let depth = textureLoad(cloud_scene_depth, texel, 0);
    if depth <= 0.0 {
        return CLOUD_FAR;
    }
    let p = frame.world_from_clip * vec4<f32>(ndc, depth, 1.0);
    return length(p.xyz / p.w);
}

@compute @workgroup_size(8, 8, 1)
fn cs_march(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= clouds.low_size.x || id.y >= clouds.low_size.y {
        return;
    }
    let scale = clouds.resolution_divisor;
    let full = vec2<i32>(frame.viewport.xy);
    let texel = min(vec2<i32>(id.xy * scale + scale / 2u), full - 1);
    let pixel = (vec2<f32>(id.xy) + 0.5) * f32(scale);
    let ndc = cloud_ndc(pixel);
    let dir = cloud_view_direction(ndc);
    let limit = scene_distance(texel, ndc);
    var jitter = 0.5;
    if clouds.jitter_steps != 0u {
        jitter = fract(interleaved_gradient_noise(vec2<f32>(id.xy)) + clouds.jitter);
    }
    let m = march_clouds(dir, limit, jitter);
    let uv = pixel * frame.inv_viewport;
    let seen = cloud_through_air(m, uv, dir);
    textureStore(cloud_march_out, id.xy, vec4<f32>(hdr_clamp(seen.rgb * frame.exposure, FINITE_CLOUDS_MARCH), seen.a));
    textureStore(cloud_depth_out, id.xy, vec4<f32>(m.depth * 0.001, min(limit, CLOUD_FAR) * 0.001, 0.0, 0.0));
}
