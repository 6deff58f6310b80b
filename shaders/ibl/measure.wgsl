// import lighting/ambient.wgsl
// Measurement: the lighting's ambient specular reflection (lighting/ambient.wgsl, with the radiance
// cube) for given surfaces: per case, the normal and roughness (xyzw) and the view direction and F0
// (xyzw), a metal of that F0; writes the specular radiance (rgb, nits).

@compute @workgroup_size(64)
fn cs_ibl_measure(@builtin(global_invocation_id) id: vec3<u32>) {
    let count = arrayLength(&ibl_cases) / 2u;
    if id.x >= count {
        return;
    }
    let a = ibl_cases[2u * id.x];
    let b = ibl_cases[2u * id.x + 1u];
    var s: Surface;
    s.base_color = vec3<f32>(b.w);
    s.metallic = 1.0;
    s.roughness = a.w;
    s.occlusion = 1.0;
    s.normal = normalize(a.xyz);
    s.translucency = 0.0;
    ibl_results[id.x] = vec4<f32>(ambient(s, normalize(b.xyz)).specular, 1.0);
}
