// import sky/aerial_slices.wgsl
// Reading the aerial-perspective volume (programs that bind `aerial_volume` and `lut_sampler`): at
// screen position `uv` and distance `km`, the light scattered toward the camera on the way (rgb, per
// unit solar irradiance) and the mean transmittance (a). Nearer than the first slice both are taken
// in proportion to the distance (the path's start holds nothing and transmits everything).
fn aerial_perspective(uv: vec2<f32>, km: f32) -> vec4<f32> {
    let slices = f32(textureDimensions(aerial_volume).z);
    // Slice k's texel centre holds distance aerial_slice_end(k): s = sqrt(d / D) * slices - 1.
    let s = sqrt(max(km, 0.0) / sky.aerial_distance_km) * slices - 1.0;
    let w = (clamp(s, 0.0, slices - 1.0) + 0.5) / slices;
    let sample = textureSampleLevel(aerial_volume, lut_sampler, vec3<f32>(uv, w), 0.0);
    let near = clamp(km / aerial_slice_end(0.0, slices), 0.0, 1.0);
    return vec4<f32>(sample.rgb * near, mix(1.0, sample.a, near));
}
