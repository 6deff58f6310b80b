// import common/brdf.wgsl
// The ambient light's reflection, shared by the lighting and the image-based light's measurement.

/// Reflected radiance under the frame's ambient: the diffuse lobe takes the irradiance on the normal,
/// the specular lobe the single-scattering reflection `ambient_specular_single` gives (the sky's
/// radiance cube integrated against the GGX BRDF, ibl/ibl.wgsl, or the harmonics' cosine-blurred
/// radiance around the dominant direction with the split sum, ibl/none.wgsl: exact for a uniform
/// ambient), scaled for the energy single scattering loses.
fn ambient(s: Surface, v: vec3<f32>) -> Lobes {
    let diffuse_radiance = ambient_irradiance(s.normal);
    let n_dot_v = max(dot(s.normal, v), 1e-4);
    let roughness = max(s.roughness, MIN_ROUGHNESS);
    let ab = ambient_env_brdf(roughness, n_dot_v);
    let f0 = surface_f0(s);
    // The lobe's directional albedo (the split sum's scale and bias of F0).
    let single = f0 * ab.x + ab.y;
    // Single scattering loses energy on rough surfaces; scale it back by 1 / (A + B) for F0 = 1.
    let compensation = 1.0 + f0 * (1.0 / max(ab.x + ab.y, 1e-3) - 1.0);
    let specular = single * compensation;
    let diffuse = s.base_color * (1.0 - s.metallic) * (vec3<f32>(1.0) - specular);
    let reflected = ambient_specular_single(s.normal, v, roughness, f0, single);
    return Lobes(diffuse * diffuse_radiance * s.occlusion, compensation * reflected * specular_occlusion(s, n_dot_v));
}

/// The specular lobe's dominant direction for `n` seen from `v` at perceptual `roughness`: the
/// mirror direction pulled toward the normal as the surface roughens (Lagarde and de Rousiers 2014,
/// for the height-correlated Smith term): a rough lobe seen at a grazing angle leans off the mirror.
fn ambient_dominant_direction(n: vec3<f32>, v: vec3<f32>, roughness: f32) -> vec3<f32> {
    let a = roughness * roughness;
    let smoothness = 1.0 - a;
    return normalize(mix(n, reflect(-v, n), smoothness * (sqrt(smoothness) + a)));
}

/// The specular lobe's share of the ambient left by the surface's occlusion (Lagarde and de Rousiers
/// 2014, with GGX's alpha as their roughness): the diffuse occlusion on a rough surface; on a smooth
/// one less seen head-on (its narrow lobe looks out of the open cone) and more at a grazing angle;
/// 1 where nothing occludes.
fn specular_occlusion(s: Surface, n_dot_v: f32) -> f32 {
    let a = max(s.roughness, MIN_ROUGHNESS) * max(s.roughness, MIN_ROUGHNESS);
    return clamp(pow(n_dot_v + s.occlusion, exp2(-16.0 * a - 1.0)) - 1.0 + s.occlusion, 0.0, 1.0);
}
