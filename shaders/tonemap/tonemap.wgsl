// Tonemapping: pre-exposed HDR radiance -> display. AgX (Troy Sobotka's, in the widely used polynomial
// fit of its base contrast curve): a log2 encoding over [-12.47, 4.03] EV around middle grey, a sigmoid,
// and the inset/outset matrices that desaturate highlights instead of skewing their hue. The output is
// linear; the sRGB target encodes it.

struct Tonemap {
    /// 0: AgX; 1: none (clamp), for tests and debugging.
    mode: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

const AGX_MIN_EV: f32 = -12.47393;
const AGX_MAX_EV: f32 = 4.026069;

fn agx_contrast(x: vec3<f32>) -> vec3<f32> {
    let x2 = x * x;
    let x4 = x2 * x2;
    return 15.5 * x4 * x2 - 40.14 * x4 * x + 31.96 * x4 - 6.868 * x2 * x + 0.4298 * x2 + 0.1191 * x - 0.00232;
}

fn agx(color: vec3<f32>) -> vec3<f32> {
    let inset = mat3x3<f32>(
        vec3<f32>(0.842479062253094, 0.0423282422610123, 0.0423756549057051),
        vec3<f32>(0.0784335999999992, 0.878468636469772, 0.0784336),
        vec3<f32>(0.0792237451477643, 0.0791661274605434, 0.879142973793104),
    );
    let outset = mat3x3<f32>(
        vec3<f32>(1.19687900512017, -0.0528968517574562, -0.0529716355144438),
        vec3<f32>(-0.0980208811401368, 1.15190312990417, -0.0980434501171241),
        vec3<f32>(-0.0990297440797205, -0.0989611768448433, 1.15107367264116),
    );
    var c = inset * max(color, vec3<f32>(1e-10));
    c = clamp(log2(c), vec3<f32>(AGX_MIN_EV), vec3<f32>(AGX_MAX_EV));
    c = (c - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV);
    c = agx_contrast(c);
    c = outset * c;
    // The curve's output is display-encoded with a 2.2 power; return linear for the sRGB target.
    return pow(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0)), vec3<f32>(2.2));
}

@fragment
fn fs_tonemap(@builtin(position) coord: vec4<f32>) -> @location(0) vec4<f32> {
    let hdr = textureLoad(hdr_texture, vec2<i32>(coord.xy), 0).rgb;
    let safe = max(hdr, vec3<f32>(0.0));
    if tonemap.mode == 1u {
        return vec4<f32>(clamp(safe, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
    }
    return vec4<f32>(agx(safe), 1.0);
}
