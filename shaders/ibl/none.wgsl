// import common/brdf.wgsl
// No radiance cube (no sky, or an ambient of the scene's or the settings' own): the ambient's
// specular light is the split sum of its harmonics' cosine-blurred radiance around the dominant
// direction (exact for a uniform ambient) and the BRDF term from Karis' analytic fit.

/// The specular lobe's single-scattering reflected radiance; `single` is its directional albedo.
fn ambient_specular_single(n: vec3<f32>, v: vec3<f32>, roughness: f32, f0: vec3<f32>, single: vec3<f32>) -> vec3<f32> {
    return single * ambient_irradiance(ambient_dominant_direction(n, v, roughness));
}

fn ambient_env_brdf(roughness: f32, n_dot_v: f32) -> vec2<f32> {
    return env_brdf_approx(roughness, n_dot_v);
}
