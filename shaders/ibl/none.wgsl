// import common/brdf.wgsl
// No radiance cube (no sky, or an ambient of the scene's or the settings' own): the ambient's
// specular light is its harmonics' cosine-blurred radiance around the mirror direction (exact for a
// uniform ambient), and the split sum's BRDF term from Karis' analytic fit.

fn ambient_specular_radiance(dir: vec3<f32>, roughness: f32) -> vec3<f32> {
    return ambient_irradiance(dir);
}

fn ambient_env_brdf(roughness: f32, n_dot_v: f32) -> vec2<f32> {
    return env_brdf_approx(roughness, n_dot_v);
}
