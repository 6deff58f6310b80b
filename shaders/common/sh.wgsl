// Real spherical harmonics (the ambient light: sky/ambient.wgsl projects, common/frame.wgsl evaluates).

/// The real spherical harmonics of bands 0-2 at unit direction `d`.
fn sh_basis(d: vec3<f32>) -> array<f32, 9> {
    return array<f32, 9>(
        0.282095,
        0.488603 * d.y,
        0.488603 * d.z,
        0.488603 * d.x,
        1.092548 * d.x * d.y,
        1.092548 * d.y * d.z,
        0.315392 * (3.0 * d.z * d.z - 1.0),
        1.092548 * d.x * d.z,
        0.546274 * (d.x * d.x - d.y * d.y),
    );
}

/// Irradiance over pi on a surface facing unit `n` from the radiance whose harmonics are `c` (rgb):
/// the radiance a white Lambertian surface returns (Ramamoorthi and Hanrahan's clamped-cosine
/// convolution, per band: pi, 2 pi / 3, pi / 4). A uniform radiance L gives L.
fn sh_irradiance(c: array<vec4<f32>, 9>, n: vec3<f32>) -> vec3<f32> {
    let y = sh_basis(n);
    let band = array<f32, 9>(1.0, 2.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0, 0.25, 0.25, 0.25, 0.25, 0.25);
    var e = vec3<f32>(0.0);
    for (var k = 0u; k < 9u; k += 1u) {
        e += c[k].rgb * (band[k] * y[k]);
    }
    return max(e, vec3<f32>(0.0));
}
