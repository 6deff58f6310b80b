// import common/brdf.wgsl
// The ambient light's reflection (the split-sum environment BRDF of brdf.wgsl over the frame's
// ambient), shared by the lighting and the image-based light's measurement.

/// Reflected radiance under the frame's ambient: the diffuse lobe takes the irradiance on the normal,
/// the specular lobe the ambient's radiance around the mirror direction as `ambient_specular_radiance`
/// gives it (the sky's prefiltered radiance cube, ibl/ibl.wgsl, or the harmonics' cosine-blurred
/// radiance without one, ibl/none.wgsl: exact for a uniform ambient).
fn ambient(s: Surface, v: vec3<f32>) -> Lobes {
    let diffuse_radiance = ambient_irradiance(s.normal);
    // The specular lobe's dominant direction, pulled from the mirror direction toward the normal as
    // the surface roughens (Lagarde and de Rousiers 2014, for the height-correlated Smith term): a
    // rough lobe seen at a grazing angle leans off the mirror direction.
    let a = max(s.roughness, MIN_ROUGHNESS) * max(s.roughness, MIN_ROUGHNESS);
    let smoothness = 1.0 - a;
    let dominant = normalize(mix(s.normal, reflect(-v, s.normal), smoothness * (sqrt(smoothness) + a)));
    let specular_radiance = ambient_specular_radiance(dominant, s.roughness);
    let n_dot_v = max(dot(s.normal, v), 1e-4);
    let ab = ambient_env_brdf(max(s.roughness, MIN_ROUGHNESS), n_dot_v);
    let f0 = surface_f0(s);
    let single = f0 * ab.x + ab.y;
    // Single scattering loses energy on rough surfaces; scale it back by 1 / (A + B) for F0 = 1.
    let specular = single * (1.0 + f0 * (1.0 / max(ab.x + ab.y, 1e-3) - 1.0));
    let diffuse = s.base_color * (1.0 - s.metallic) * (vec3<f32>(1.0) - specular);
    return Lobes(diffuse * diffuse_radiance * s.occlusion, specular * specular_radiance * specular_occlusion(s, n_dot_v));
}

/// The specular lobe's share of the ambient left by the surface's occlusion (Lagarde and de Rousiers
/// 2014, with GGX's alpha as their roughness): the diffuse occlusion on a rough surface; on a smooth
/// one less seen head-on (its narrow lobe looks out of the open cone) and more at a grazing angle;
/// 1 where nothing occludes.
fn specular_occlusion(s: Surface, n_dot_v: f32) -> f32 {
    let a = max(s.roughness, MIN_ROUGHNESS) * max(s.roughness, MIN_ROUGHNESS);
    return clamp(pow(n_dot_v + s.occlusion, exp2(-16.0 * a - 1.0)) - 1.0 + s.occlusion, 0.0, 1.0);
}
