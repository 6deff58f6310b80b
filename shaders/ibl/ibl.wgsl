// The ambient's specular light from the sky's prefiltered radiance cube (ibl/prefilter.wgsl): the mip
// of the surface's roughness, trilinear; and the split sum's BRDF term from its table (the scale
// and bias of F0 by n.v and roughness, integrated once when the cube is made: runtime/src/ibl).

fn ambient_specular_radiance(dir: vec3<f32>, roughness: f32) -> vec3<f32> {
    let top = f32(textureNumLevels(ibl_cube) - 1u);
    return textureSampleLevel(ibl_cube, ibl_sampler, dir, clamp(roughness, 0.0, 1.0) * top).rgb;
}

fn ambient_env_brdf(roughness: f32, n_dot_v: f32) -> vec2<f32> {
    let n = vec2<f32>(textureDimensions(ibl_dfg));
    let uv = (vec2<f32>(clamp(n_dot_v, 0.0, 1.0), clamp(roughness, 0.0, 1.0)) * (n - 1.0) + 0.5) / n;
    return textureSampleLevel(ibl_dfg, ibl_sampler, uv, 0.0).rg;
}
