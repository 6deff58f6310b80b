// Reading the sky LUTs, shared by every sky program.

// A sky LUT at `uv`, filtered bilinearly with its edges clamped, as a sampler would. The LUTs are
// Rgba32Float (twilight skies and grazing transmittances fall below half floats' normal range, 6e-5,
// and lost their precision there), which wgpu does not promise to filter.
fn lut_sample(lut: texture_2d<f32>, uv: vec2<f32>) -> vec4<f32> {
    let size = vec2<i32>(textureDimensions(lut));
    let p = clamp(uv * vec2<f32>(size) - 0.5, vec2<f32>(0.0), vec2<f32>(size - 1));
    let i = vec2<i32>(floor(p));
    let j = min(i + 1, size - 1);
    let f = p - floor(p);
    let below = mix(textureLoad(lut, i, 0), textureLoad(lut, vec2<i32>(j.x, i.y), 0), f.x);
    let above = mix(textureLoad(lut, vec2<i32>(i.x, j.y), 0), textureLoad(lut, j, 0), f.x);
    return mix(below, above, f.y);
}
