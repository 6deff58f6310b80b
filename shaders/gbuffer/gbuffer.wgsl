// import common/octahedral.wgsl
// import gbuffer/material.wgsl
// import gbuffer/targets.wgsl
// G-buffer pass: every deferred sub-mesh writes its surface; lighting reads it back per pixel.
//
// Targets: see gbuffer/targets.wgsl.

@fragment
fn fs_gbuffer(in: VertexOut, @builtin(front_facing) front: bool) -> GBufferOut {
    let s = material_surface(in, front);
    var out: GBufferOut;
    out.base_color = vec4<f32>(s.base_color, 1.0);
    out.normal = vec4<f32>(oct_encode(s.normal), 0.0, 0.0);
    out.material = vec4<f32>(s.metallic, s.roughness, s.occlusion, s.translucency);
    out.emissive = vec4<f32>(material_emissive(in), 1.0);
    return out;
}
