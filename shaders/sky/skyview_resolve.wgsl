// import sky/lut_sample.wgsl
// The observer's field correction, part 2 (part 1: skyview_residual.wgsl): each sky-view texel gets
// the residual of its view direction times its gain, the Mie scattering of the air near the
// observer's altitude along the view, seen through the air in front (March.near_mie).

@compute @workgroup_size(8, 8)
fn cs_skyview_resolve(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(skyview_out);
    if any(id.xy >= size) {
        return;
    }
    let uv = (vec2<f32>(id.xy) + 0.5) / vec2<f32>(size);
    let marched = textureLoad(skyview_raw, id.xy, 0).rgb;
    let gain = textureLoad(skyview_gain, id.xy, 0).rgb;
    let residual = lut_sample(skyview_residual, uv).rgb;
    textureStore(skyview_out, id.xy, vec4<f32>(max(marched + gain * residual, vec3<f32>(0.0)), 1.0));
}
