// import common/finite.wgsl
// import common/frame.wgsl
// import gbuffer/material.wgsl
// import lighting/shade.wgsl
// Forward pass for objects the scene marks `isDeferred: false`: the same surface and lighting as the
// deferred path, shaded where it is drawn (depth-tested against the G-buffer's depth), the ambient
// dimmed by the occlusion pass's visibility at the pixel as the deferred path's is (their depth and
// normals went into the G-buffer before it ran).

@fragment
fn fs_forward(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let s = material_surface(in, front);
    var lit = s;
    lit.occlusion = s.occlusion * ambient_visibility(vec2<i32>(in.clip.xy));
    let radiance = shade(lit, in.position, normalize(-in.position), in.clip.xy) * frame.exposure + material_emissive(in);
    return vec4<f32>(hdr_clamp(shadow_debug(radiance, in.position, s.normal, in.clip.xy), FINITE_LIGHTING_FORWARD), 1.0);
}
