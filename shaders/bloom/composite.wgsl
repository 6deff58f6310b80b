// import bloom/chain.wgsl
// Bloom's composite: the display's HDR target, the frame and the chain's top level (see chain.wgsl).

/// The display's HDR target: the frame kept at 1 - strength, the chain's top level added.
@fragment
fn fs_composite(@builtin(position) coord: vec4<f32>) -> @location(0) vec4<f32> {
    let hdr = textureLoad(bloom_hdr, vec2<i32>(coord.xy), 0).rgb;
    return vec4<f32>(hdr * bloom.keep + tent(coord.xy), 1.0);
}
