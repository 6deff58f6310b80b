// The spectra of the ocean's eight fields at the frame's time, from each mode's initial amplitudes:
// h^(k, t) = h0(k) exp(-i w t) + conj(h0(-k)) exp(i w t), the choppy displacement i lambda k / |k| h^, its
// derivatives -lambda k_a k_b / |k| h^ and the slopes i k h^. Two real fields share one complex number
// (A + iB: the inverse transform of a real field's spectrum is real, so a + ib comes back).

fn cmul(a: vec2<f32>, b: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x);
}

/// A + iB for the spectra A and B.
fn pack(a: vec2<f32>, b: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(a.x - b.y, a.y + b.x);
}

/// i s z.
fn i_times(s: f32, z: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(-s * z.y, s * z.x);
}

/// The period every mode repeats with, seconds (`formats::ocean::REPEAT_S`, checked by a test).
const REPEAT_S: u32 = 3600u;

/// (cos, sin) of the phase w t of a mode of `cycles` whole cycles per repeat period, t being the
/// uniform's time modulo the period. The product w t reaches about 1e5 rad within the hour, where an
/// f32 keeps only 0.008 rad; so the phase is counted in cycles: the whole seconds' part exactly, in
/// integers modulo the period ((cycles mod P) s mod P, below 2^32 for any mode), the fraction of a
/// second's part in f32 (a few cycles at most for any wave the defaults hold), and only the fraction
/// of a cycle becomes an angle.
fn rotation(cycles: f32) -> vec2<f32> {
    let whole = ((u32(cycles) % REPEAT_S) * ocean.time_whole_s) % REPEAT_S;
    let period = f32(REPEAT_S);
    let turns = fract(f32(whole) / period + cycles * ocean.time_fraction_s / period);
    let phase = 2.0 * PI * turns;
    return vec2<f32>(cos(phase), sin(phase));
}

@compute @workgroup_size(8, 8, 1)
fn ocean_spectrum(@builtin(global_invocation_id) id: vec3<u32>) {
    let n = ocean.fft_size;
    if id.x >= n || id.y >= n {
        return;
    }
    let cascade = id.z;
    let texel = id.y * n + id.x;
    let mode = modes[cascade * n * n + texel];
    let turn = rotation(mode.k_omega.w);
    let h = cmul(mode.h0.xy, vec2<f32>(turn.x, -turn.y)) + cmul(mode.h0.zw, turn);
    let k = mode.k_omega.xy;
    let kl = length(k);
    // k = 0 carries nothing: no direction, so no displacement.
    let unit = select(vec2<f32>(0.0), k / max(kl, 1e-30), kl > 0.0);
    let lambda = ocean.choppiness;
    let dx = i_times(lambda * unit.x, h);
    let dz = i_times(lambda * unit.y, h);
    let jxz = -lambda * unit.x * k.y * h;
    let slope_x = i_times(k.x, h);
    let slope_z = i_times(k.y, h);
    let jxx = -lambda * unit.x * k.x * h;
    let jzz = -lambda * unit.y * k.y * h;
    let base = cascade * 2u * n * n + texel;
    fft[base] = vec4<f32>(pack(dx, h), pack(dz, jxz));
    fft[base + n * n] = vec4<f32>(pack(slope_x, slope_z), pack(jxx, jzz));
}
