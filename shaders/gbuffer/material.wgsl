// import common/brdf.wgsl
// import common/finite.wgsl
// import common/frame.wgsl
// import common/material_types.wgsl
// Materials as every mesh pass reads them: the vertex stage and the surface at a fragment.

struct VertexIn {
    @builtin(instance_index) object: u32,
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) tangent: vec4<f32>,
    @location(3) uv: vec2<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    /// Camera-relative world position, metres.
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) tangent: vec4<f32>,
    @location(3) uv: vec2<f32>,
    /// 1, or -1 for a mirroring transform (see `Object::normal_from_object`).
    @location(4) @interpolate(flat) handedness: f32,
}

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    return mesh_vertex(in, frame.clip_from_world);
}

/// A mesh vertex seen through `clip_from_world` (from camera-relative world space): the camera's, or a
/// light's.
fn mesh_vertex(in: VertexIn, clip_from_world: mat4x4<f32>) -> VertexOut {
    let object = objects[in.object];
    let world = object.world_from_object * vec4<f32>(in.position, 1.0);
    var out: VertexOut;
    out.clip = clip_from_world * world;
    out.position = world.xyz;
    out.normal = (object.normal_from_object * vec4<f32>(in.normal, 0.0)).xyz;
    out.tangent = vec4<f32>((object.world_from_object * vec4<f32>(in.tangent.xyz, 0.0)).xyz, in.tangent.w);
    out.uv = in.uv;
    out.handedness = object.normal_from_object[3][3];
    return out;
}

/// The material's surface at a fragment; `front` (the rasteriser's, undone for mirroring transforms)
/// flips the normal of back faces (double-sided).
fn material_surface(in: VertexOut, rasterised_front: bool) -> Surface {
    let front = rasterised_front == (in.handedness > 0.0);
    var base = material.base_color_factor;
    if has(MATERIAL_HAS_BASE_COLOR) {
        base *= textureSample(base_color_texture, material_sampler, in.uv);
    }
    if base.a < material.alpha_cutoff {
        discard;
    }
    var n = normalize(in.normal);
    if !front {
        n = -n;
    }
    if has(MATERIAL_HAS_NORMAL) {
        // BC5 holds tangent-space X and Y; Z is rebuilt (always facing out of the surface).
        let xy = (textureSample(normal_texture, material_sampler, in.uv).xy * 2.0 - 1.0) * material.normal_scale;
        let z = sqrt(clamp(1.0 - dot(xy, xy), 0.0, 1.0));
        let t = normalize(in.tangent.xyz - n * dot(n, in.tangent.xyz));
        let b = cross(n, t) * select(-1.0, 1.0, in.tangent.w >= 0.0) * sign(in.handedness);
        let mapped = t * xy.x + b * xy.y + n * z;
        n = select(n, normalize(mapped), dot(mapped, mapped) > 1e-12);
    }
    var s: Surface;
    s.translucency = 0.0;
    s.base_color = base.rgb;
    s.normal = n;
    s.metallic = material.metallic_factor;
    s.roughness = material.roughness_factor;
    s.occlusion = 1.0;
    if has(MATERIAL_HAS_METALLIC) {
        s.metallic *= channel(textureSample(metallic_texture, material_sampler, in.uv), material.metallic_channel);
    }
    if has(MATERIAL_HAS_ROUGHNESS) {
        s.roughness *= channel(textureSample(roughness_texture, material_sampler, in.uv), material.roughness_channel);
    }
    if has(MATERIAL_HAS_OCCLUSION) {
        let ao = channel(textureSample(occlusion_texture, material_sampler, in.uv), material.occlusion_channel);
        s.occlusion = mix(1.0, ao, material.occlusion_strength);
    }
    s.metallic = clamp(s.metallic, 0.0, 1.0);
    s.roughness = clamp(s.roughness, 0.0, 1.0);
    return s;
}

/// Emitted radiance, pre-exposed (the HDR target's units).
fn material_emissive(in: VertexOut) -> vec3<f32> {
    var e = material.emissive_factor.rgb;
    if has(MATERIAL_HAS_EMISSIVE) {
        e *= textureSample(emissive_texture, material_sampler, in.uv).rgb;
    }
    return hdr_clamp(e, FINITE_MATERIAL_EMISSIVE);
}

