// Bloom (after Jimenez 2014's "Next generation post processing in Call of Duty: Advanced Warfare"):
// a chain of half-resolution levels, each the 13-tap downsample of the one above it, then back up,
// each level adding the 3x3 tent upsample of the level below it; the top level, divided by the
// number of levels, is mixed with the HDR target into the display's HDR target as
// hdr * (1 - strength) + bloom * strength. Every filter's weights sum to one, so each level keeps the
// frame's mean and the mix keeps its energy (up to what the clamped borders lose). No Karis average on the first
// downsample: it would trade energy for fewer fireflies.

struct BloomPass {
    /// 1 / the size of the level read, texels.
    source_texel: vec2<f32>,
    /// 1 / the size of the level written, texels.
    target_texel: vec2<f32>,
    /// The upsample's tent radius, in texels of the level read.
    radius: f32,
    /// What the upsample is multiplied by (strength / levels in the composite, else 1).
    scale: f32,
    /// The composite: what the HDR target is multiplied by (1 - strength).
    keep: f32,
    _pad1: f32,
}

fn bloom_read(uv: vec2<f32>) -> vec3<f32> {
    return textureSampleLevel(bloom_source, bloom_sampler, uv, 0.0).rgb;
}

/// The 13-tap downsample: five overlapping 4x4 boxes (four corners weighted 1/8 each, the centre 1/2)
/// as 13 bilinear reads.
@fragment
fn fs_downsample(@builtin(position) coord: vec4<f32>) -> @location(0) vec4<f32> {
    let uv = coord.xy * bloom.target_texel;
    let t = bloom.source_texel;
    let a = bloom_read(uv + t * vec2<f32>(-2.0, -2.0));
    let b = bloom_read(uv + t * vec2<f32>(0.0, -2.0));
    let c = bloom_read(uv + t * vec2<f32>(2.0, -2.0));
    let d = bloom_read(uv + t * vec2<f32>(-2.0, 0.0));
    let e = bloom_read(uv);
    let f = bloom_read(uv + t * vec2<f32>(2.0, 0.0));
    let g = bloom_read(uv + t * vec2<f32>(-2.0, 2.0));
    let h = bloom_read(uv + t * vec2<f32>(0.0, 2.0));
    let i = bloom_read(uv + t * vec2<f32>(2.0, 2.0));
    let j = bloom_read(uv + t * vec2<f32>(-1.0, -1.0));
    let k = bloom_read(uv + t * vec2<f32>(1.0, -1.0));
    let l = bloom_read(uv + t * vec2<f32>(-1.0, 1.0));
    let m = bloom_read(uv + t * vec2<f32>(1.0, 1.0));
    var sum = e * 0.125 + (a + c + g + i) * 0.03125 + (b + d + f + h) * 0.0625 + (j + k + l + m) * 0.125;
    // Out of range values never enter the chain (a NaN would spread over the whole frame).
    sum = select(vec3<f32>(0.0), sum, (sum == sum) & (abs(sum) <= vec3<f32>(65504.0)));
    return vec4<f32>(sum, 1.0);
}

/// The 3x3 tent upsample (weights 1 2 1 / 2 4 2 / 1 2 1, over 16) at `coord` of the level written.
fn tent(coord: vec2<f32>) -> vec3<f32> {
    let uv = coord * bloom.target_texel;
    let t = bloom.source_texel * bloom.radius;
    var sum = bloom_read(uv) * 4.0;
    sum += (bloom_read(uv + vec2<f32>(-t.x, 0.0)) + bloom_read(uv + vec2<f32>(t.x, 0.0))
        + bloom_read(uv + vec2<f32>(0.0, -t.y)) + bloom_read(uv + vec2<f32>(0.0, t.y))) * 2.0;
    sum += bloom_read(uv - t) + bloom_read(uv + t) + bloom_read(uv + vec2<f32>(-t.x, t.y))
        + bloom_read(uv + vec2<f32>(t.x, -t.y));
    return sum * (bloom.scale / 16.0);
}

/// An upsample, added onto the level written (the pipeline blends).
@fragment
fn fs_upsample(@builtin(position) coord: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(tent(coord.xy), 1.0);
}
