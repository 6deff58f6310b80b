// import common/frame.wgsl
// The clamp of every value written to an HDR target (the lit frame, the sky, the ocean, the clouds,
// the bounce light, emission) and, in the checking mode (`frame.check_finite`), a count of the
// non-finite values each place meets, by their bits, before the clamp hides them: SPIR-V's FMin is
// undefined with a NaN operand and commonly returns the other, so a NaN would leave as the ceiling.
// A float compare cannot see one either (WGSL lets a compiler assume there is none, and naga lowers
// `!=` to an ordered compare). The places' indices (`FINITE_*`) are written from
// runtime/src/frame_data.rs (`FiniteSite`); a group holding `finite_counters` is bound wherever
// `hdr_clamp` is called.

/// Whether any component of `x` is a NaN or an infinity: its exponent bits are all ones.
fn non_finite(x: vec3<f32>) -> bool {
    let exponent = bitcast<vec3<u32>>(x) & vec3<u32>(0x7f800000u);
    return any(exponent == vec3<u32>(0x7f800000u));
}

/// `x` below the HDR ceiling; in the checking mode a non-finite `x` is counted at `site` first. With
/// `frame.inject_nan == site + 1` (a test's switch) `x` becomes a NaN first, so the tests can show the
/// counters see one.
fn hdr_clamp(x: vec3<f32>, site: u32) -> vec3<f32> {
    var value = x;
    if frame.inject_nan == site + 1u {
        // A quiet NaN made from a run-time value (a constant NaN is not valid WGSL).
        value = vec3<f32>(bitcast<f32>(0x7fc00000u | (bitcast<u32>(x.x) & 0u)));
    }
    if frame.check_finite != 0u && non_finite(value) {
        atomicAdd(&finite_counters[site], 1u);
    }
    return min(value, vec3<f32>(HDR_MAX));
}
