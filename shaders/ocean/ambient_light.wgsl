// import common/sh.wgsl
// The light the sea reflects where the scene has no sky: the frame's ambient radiance (order-2
// spherical harmonics) arriving from direction `d`, nits.

fn sky_light(d: vec3<f32>) -> vec3<f32> {
    let y = sh_basis(d);
    var l = vec3<f32>(0.0);
    for (var k = 0u; k < 9u; k += 1u) {
        l += frame.ambient[k].rgb * y[k];
    }
    return max(l, vec3<f32>(0.0));
}
