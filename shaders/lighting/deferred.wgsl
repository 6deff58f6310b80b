// import common/brdf.wgsl
// import common/finite.wgsl
// import common/frame.wgsl
// import common/octahedral.wgsl
// import lighting/shade.wgsl
// Deferred lighting: one full-screen triangle reads the G-buffer and writes pre-exposed radiance.

@fragment
fn fs_deferred(@builtin(position) coord: vec4<f32>) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(coord.xy);
    let depth = textureLoad(gbuffer_depth, pixel, 0);
    if depth <= 0.0 {
        // Nothing drawn: the background is the ambient radiance until the sky arrives.
        let radiance = frame.ambient[0].rgb * 0.282095;
        return vec4<f32>(hdr_clamp(radiance * frame.exposure, FINITE_LIGHTING_DEFERRED), 1.0);
    }
    let position = frame_position(coord.xy, depth);
    var s: Surface;
    s.base_color = textureLoad(gbuffer_base_color, pixel, 0).rgb;
    s.normal = oct_decode(textureLoad(gbuffer_normal, pixel, 0).xy);
    let m = textureLoad(gbuffer_material, pixel, 0);
    s.metallic = m.x;
    s.roughness = m.y;
    s.occlusion = m.z;
    s.translucency = m.w;
    let v = normalize(-position);
    // The occlusion pass's visibility dims the ambient alone (shade's direct light ignores it).
    var lit = s;
    lit.occlusion = s.occlusion * ambient_visibility(pixel);
    let radiance = shade(lit, position, v, coord.xy) * frame.exposure + indirect_radiance(s, pixel)
        + textureLoad(gbuffer_emissive, pixel, 0).rgb;
    return vec4<f32>(hdr_clamp(shadow_debug(radiance, position, s.normal, coord.xy), FINITE_LIGHTING_DEFERRED), 1.0);
}
