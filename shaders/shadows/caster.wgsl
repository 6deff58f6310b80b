// import common/material_types.wgsl
// Shadow casters: depth alone, from one light's view (a sun cascade, a spot light, or one face of a point
// light's cube). Alpha-masked materials cut their holes here too, so foliage casts leaf-shaped shadows.

struct CasterIn {
    @builtin(instance_index) object: u32,
    @location(0) position: vec3<f32>,
    @location(3) uv: vec2<f32>,
}

struct CasterOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
}

@vertex
fn vs_caster(in: CasterIn) -> CasterOut {
    let world = objects[in.object].world_from_object * vec4<f32>(in.position, 1.0);
    var out: CasterOut;
    out.clip = shadow_view.clip_from_world * world;
    out.uv = in.uv;
    return out;
}

/// Alpha-masked casters only (opaque ones have no fragment stage).
@fragment
fn fs_caster_masked(in: CasterOut) {
    var alpha = material.base_color_factor.a;
    if (material.flags & MATERIAL_HAS_BASE_COLOR) != 0u {
        alpha *= textureSample(base_color_texture, material_sampler, in.uv).a;
    }
    if alpha < material.alpha_cutoff {
        discard;
    }
}
