// import common/frame.wgsl
// Shadows as the lighting reads them: the sun's cascaded maps filtered by PCSS (a blocker search, then a
// filter as wide as the penumbra the sun's disk casts from that blocker distance), and point and spot
// lights' maps filtered by PCF. Taps are Poisson disks (runtime/src/shadows/pcss.rs) rotated per pixel.
// Every map stores reversed depth: nearer the light is greater, and a receiver is lit where its depth is
// at least the map's.
// Layouts mirror runtime/src/shadows/mod.rs (checked by a test against naga's layout).

struct ShadowCascade {
    /// The light's clip space from camera-relative world space (orthographic; depth 1 nearest the sun).
    clip_from_world: mat4x4<f32>,
    /// View depth where the cascade ends, metres.
    far: f32,
    /// Map UV per metre across the light's view.
    uv_per_metre: f32,
    /// Metres along the light per unit of map depth.
    metres_per_depth: f32,
    /// World size of one texel, metres.
    texel_size: f32,
}

struct Shadows {
    cascades: array<ShadowCascade, 8>,
    /// The camera's forward, unit, world space.
    view_forward: vec3<f32>,
    /// The blend band's fraction of a cascade.
    blend_band: f32,
    cascade_count: u32,
    blocker_taps: u32,
    filter_taps: u32,
    local_taps: u32,
    /// tan of the sun's angular radius.
    sun_tan_radius: f32,
    /// How far toward the sun blockers are searched for, metres.
    blocker_range: f32,
    /// The smallest filter radius, texels.
    min_filter_texels: f32,
    /// Lookup offset at grazing incidence, texels (times the sine of the incidence angle): toward the
    /// sun in its cascades, along the normal for local lights.
    normal_offset_texels: f32,
    /// PCF radius of point and spot lights' maps, texels.
    local_filter_texels: f32,
    /// Texels across a point or spot light's map.
    local_resolution: f32,
    /// 0 normal, 1 cascade colours, 2 the sun's maps inset, 3 the local maps inset.
    debug: u32,
    /// 1 when the sun casts (its maps hold this frame's cascades).
    sun_casts: u32,
    /// Clip space of each point or spot map layer (perspective, reversed depth, infinite far plane).
    local_from_world: array<mat4x4<f32>, 32>,
    /// Per layer: tan of half its field of view (x); y, z, w unused.
    local_params: array<vec4<f32>, 32>,
    /// Poisson-disk taps in the unit disk, each set made for its count with radii equalised to the
    /// disk's area: the sun's filter taps (xy) and blocker-search taps (zw).
    taps: array<vec4<f32>, 64>,
    /// Point and spot lights' PCF taps, two per element (xy, zw).
    local_tap_pairs: array<vec4<f32>, 32>,
    /// The far map (shadows/far.wgsl): the camera's offset from the terrain's first sample (x, z),
    /// 1 / the map's texel size (metres), the camera's world height.
    far_lookup: vec4<f32>,
    /// The far map's bias (metres a receiver may stand below the shadow's top and stay lit), its
    /// texel size, 1 when it holds this frame's sun (else 0: no far shadow), unused.
    far_params: vec4<f32>,
    /// The terrain's height samples: metres apart, metres per unit, the height of 0; and how far
    /// toward the sun the lighting marches them itself before the far map takes over, metres.
    far_terrain: vec4<f32>,
    /// The clouds' shadow map (clouds/shadow.wgsl), centred on the camera: 1 / its extent (metres),
    /// the layer's bottom relative to the camera's height, 1 when it holds this frame's clouds (else
    /// 0: no cloud shadow), the layer's thickness (metres).
    cloud_lookup: vec4<f32>,
}

/// Relative depth bias of point and spot maps (reversed depth grows toward the light).
const LOCAL_DEPTH_BIAS: f32 = 0.002;

fn local_tap(k: u32) -> vec2<f32> {
    let t = shadows.local_tap_pairs[k >> 1u];
    return select(t.xy, t.zw, (k & 1u) == 1u);
}

/// A rotation of the taps per pixel (by interleaved gradient noise): the filter's error becomes fine
/// noise instead of banding.
fn tap_rotation(pixel: vec2<f32>) -> mat2x2<f32> {
    let a = 2.0 * PI * interleaved_gradient_noise(pixel);
    let c = cos(a);
    let s = sin(a);
    return mat2x2<f32>(c, s, -s, c);
}

/// Map depth per unit of map UV along the receiver's plane (unit normal `n`) in orthographic clip space
/// `m`: each tap of a wide filter is compared with the plane's own depth there, not the centre's, so a
/// surface at grazing incidence does not shadow itself. The plane's slope is capped at 20:1.
fn receiver_plane_gradient(m: mat4x4<f32>, n: vec3<f32>) -> vec2<f32> {
    let a = vec3<f32>(m[0][0], m[1][0], m[2][0]);
    let b = vec3<f32>(m[0][1], m[1][1], m[2][1]);
    let c = vec3<f32>(m[0][2], m[1][2], m[2][2]);
    let cos_axis = dot(n, c) / length(c);
    let capped = select(-1.0, 1.0, cos_axis >= 0.0) * max(abs(cos_axis), 0.05);
    let scale = -length(c) / capped;
    let dz_dx = scale * dot(n, a) / dot(a, a);
    let dz_dy = scale * dot(n, b) / dot(b, b);
    // uv = (x, -y) / 2 + 1 / 2.
    return vec2<f32>(2.0 * dz_dx, -2.0 * dz_dy);
}

/// The sun's visibility in cascade `i`, PCSS.
fn sun_cascade_shadow(i: u32, position: vec3<f32>, normal: vec3<f32>, rotation: mat2x2<f32>) -> f32 {
    let c = shadows.cascades[i];
    let n_dot_l = dot(normal, frame.directional[0].to_light.xyz);
    if n_dot_l <= 0.0 {
        return 0.0;
    }
    // As far as a normal offset would go, but toward the sun, not along the normal: a normal offset
    // moves the lookup sideways by its sine part and with it the shadow's edge, a centimetre and a
    // half at 45 degrees (issue 26's oblique case); toward the sun it changes only the depth.
    let sine = sqrt(max(1.0 - n_dot_l * n_dot_l, 0.0));
    let to_light = frame.directional[0].to_light.xyz;
    let p = position + to_light * (shadows.normal_offset_texels * c.texel_size * sine);
    let clip = c.clip_from_world * vec4<f32>(p, 1.0);
    let uv = clip.xy * vec2<f32>(0.5, -0.5) + 0.5;
    let gradient = receiver_plane_gradient(c.clip_from_world, normal);
    // Half a texel along the light, in map depth.
    let z = clip.z + 0.5 * c.texel_size / c.metres_per_depth;
    let texel_uv = c.texel_size * c.uv_per_metre;
    let size = vec2<i32>(textureDimensions(sun_shadow_maps).xy);
    let search = max(shadows.sun_tan_radius * shadows.blocker_range * c.uv_per_metre, 2.0 * texel_uv);

    var blockers = 0.0;
    var blocker_depth = 0.0;
    for (var k = 0u; k < shadows.blocker_taps; k++) {
        let o = rotation * shadows.taps[k].zw * search;
        let texel = clamp(vec2<i32>((uv + o) * vec2<f32>(size)), vec2<i32>(0), size - 1);
        let d = textureLoad(sun_shadow_maps, texel, i32(i), 0);
        if d > z + dot(gradient, o) {
            blockers += 1.0;
            blocker_depth += d;
        }
    }
    if blockers == 0.0 {
        return 1.0;
    }
    // The penumbra's half-width where the blockers stand: distance times tan(the sun's radius).
    let distance = max(blocker_depth / blockers - clip.z, 0.0) * c.metres_per_depth;
    let radius = clamp(distance * shadows.sun_tan_radius * c.uv_per_metre, shadows.min_filter_texels * texel_uv, search);
    var lit = 0.0;
    for (var k = 0u; k < shadows.filter_taps; k++) {
        let o = rotation * shadows.taps[k].xy * radius;
        lit += textureSampleCompareLevel(sun_shadow_maps, shadow_sampler, uv + o, i32(i), z + dot(gradient, o));
    }
    return lit / f32(max(shadows.filter_taps, 1u));
}

/// The far map's texel `t`, clamped to the map.
fn far_texel(t: vec2<i32>) -> vec4<f32> {
    let size = vec2<i32>(textureDimensions(far_shadow_map));
    return textureLoad(far_shadow_map, clamp(t, vec2<i32>(0), size - 1), 0);
}

/// The terrain's height at terrain-local `p` (metres from its first sample), bilinear over its
/// samples.
fn far_height(p: vec2<f32>) -> f32 {
    let f = p / shadows.far_terrain.x;
    let i = vec2<i32>(floor(f));
    let t = f - floor(f);
    let last = vec2<i32>(textureDimensions(far_heights)) - 1;
    let a = f32(textureLoad(far_heights, clamp(i, vec2<i32>(0), last), 0).r);
    let b = f32(textureLoad(far_heights, clamp(i + vec2<i32>(1, 0), vec2<i32>(0), last), 0).r);
    let c = f32(textureLoad(far_heights, clamp(i + vec2<i32>(0, 1), vec2<i32>(0), last), 0).r);
    let d = f32(textureLoad(far_heights, clamp(i + vec2<i32>(1, 1), vec2<i32>(0), last), 0).r);
    return shadows.far_terrain.z + shadows.far_terrain.y * mix(mix(a, b, t.x), mix(c, d, t.x), t.y);
}

/// The sun's visibility at camera-relative `position` from the terrain alone, past the cascades: the
/// receiver lifted onto the terrain where the drawn mesh lies below it, then the terrain within
/// `far_terrain.w` metres toward the sun marched here, sample by sample, and what lies beyond read
/// from the far map (the top of the shadow that farther terrain casts, bilinear between texels; a
/// penumbra as tall as the sun's disk seen from the caster). 1 without a far map or off it.
fn far_shadow(position: vec3<f32>) -> f32 {
    if shadows.far_params.z == 0.0 {
        return 1.0;
    }
    let p = position.xz + shadows.far_lookup.xy;
    let size = vec2<f32>(textureDimensions(far_shadow_map));
    let local = p * shadows.far_lookup.z - 0.5;
    if any(local < vec2<f32>(-0.5)) || any(local > size - 0.5) {
        return 1.0;
    }
    let to_sun = frame.directional[0].to_light.xyz;
    let horizontal = max(length(to_sun.xz), 1e-6);
    let along = to_sun.xz / horizontal;
    let tan_elevation = to_sun.y / horizontal;
    let height = max(position.y + shadows.far_lookup.w, far_height(p)) + 0.1;
    // The near terrain, sample by sample.
    let step = shadows.far_terrain.x;
    var near = -1e9;
    for (var t = step; t <= shadows.far_terrain.w; t += step) {
        near = max(near, far_height(p + along * t) - t * tan_elevation);
    }
    let near_lit = clamp(height - near + 0.5, 0.0, 1.0);
    // The far terrain, from the map.
    let i = vec2<i32>(floor(local));
    let f = local - floor(local);
    let m = mix(
        mix(far_texel(i), far_texel(i + vec2<i32>(1, 0)), f.x),
        mix(far_texel(i + vec2<i32>(0, 1)), far_texel(i + vec2<i32>(1, 1)), f.x),
        f.y
    );
    // Half the penumbra's height: the caster's distance times tan(the sun's radius), a metre at least.
    let half = max(m.y * shadows.sun_tan_radius, 1.0);
    let far_lit = clamp((height + shadows.far_params.x - m.x) / (2.0 * half) + 0.5, 0.0, 1.0);
    return min(near_lit, far_lit);
}

/// The clouds' transmittance of the sun's light at camera-relative `position`: where the sun's ray
/// from it meets the layer's bottom, from the clouds' map (bilinear); a receiver inside the layer
/// keeps the part of it above itself (the layer taken as uniform through its height). 1 without a
/// cloud map or off it.
fn cloud_shadow(position: vec3<f32>) -> f32 {
    let c = shadows.cloud_lookup;
    if c.z == 0.0 {
        return 1.0;
    }
    let to_sun = frame.directional[0].to_light.xyz;
    let rise = c.y - position.y;
    let q = position.xz + to_sun.xz * (max(rise, 0.0) / max(to_sun.y, 0.05));
    let size = vec2<f32>(textureDimensions(cloud_shadow_map));
    let local = (q * c.x + 0.5) * size - 0.5;
    if any(local < vec2<f32>(-0.5)) || any(local > size - 0.5) {
        return 1.0;
    }
    let i = vec2<i32>(floor(local));
    let f = local - floor(local);
    let last = vec2<i32>(size) - 1;
    let a = textureLoad(cloud_shadow_map, clamp(i, vec2<i32>(0), last), 0).r;
    let b = textureLoad(cloud_shadow_map, clamp(i + vec2<i32>(1, 0), vec2<i32>(0), last), 0).r;
    let d = textureLoad(cloud_shadow_map, clamp(i + vec2<i32>(0, 1), vec2<i32>(0), last), 0).r;
    let e = textureLoad(cloud_shadow_map, clamp(i + vec2<i32>(1, 1), vec2<i32>(0), last), 0).r;
    let t = mix(mix(a, b, f.x), mix(d, e, f.x), f.y);
    let above = clamp((c.w + rise) / max(c.w, 1.0), 0.0, 1.0);
    return pow(clamp(t, 0.0, 1.0), above);
}

/// The cascade holding view depth `depth` (`cascade_count` past the last).
fn cascade_at(depth: f32) -> u32 {
    var i = 0u;
    while i < shadows.cascade_count && depth >= shadows.cascades[i].far {
        i++;
    }
    return i;
}

/// The sun's visibility at camera-relative `position` with unit normal `normal` (1 lit, 0 shadowed), seen
/// at `pixel`: what the scene lets through (`sun_occlusion`) times what the clouds do.
fn sun_shadow(position: vec3<f32>, normal: vec3<f32>, pixel: vec2<f32>) -> f32 {
    return sun_occlusion(position, normal, pixel) * cloud_shadow(position);
}

/// The scene's shadow of the sun at `position`: from its cascade, blended into the next (or into the
/// terrain's far shadow past the last) over the blend band at the cascade's far end.
fn sun_occlusion(position: vec3<f32>, normal: vec3<f32>, pixel: vec2<f32>) -> f32 {
    if shadows.sun_casts == 0u {
        return 1.0;
    }
    let depth = dot(position, shadows.view_forward);
    let i = cascade_at(depth);
    if i >= shadows.cascade_count {
        return far_shadow(position);
    }
    let rotation = tap_rotation(pixel);
    let far = shadows.cascades[i].far;
    let near = select(0.0, shadows.cascades[max(i, 1u) - 1u].far, i > 0u);
    let band = shadows.blend_band * (far - near);
    let t = (depth - (far - band)) / max(band, 1e-6);
    // This cascade, and the next one too inside the band (none past the last: lit). A loop whose
    // count is known only at run time, not two calls: a compiler inlines each call, and a CPU
    // rasteriser's LLVM then compiles the filter twice (see the README's software frame).
    let last = select(i, i + 1u, t > 0.0 && i + 1u < shadows.cascade_count);
    var visibility = array<f32, 2>(1.0, 1.0);
    for (var c = i; c <= last; c++) {
        visibility[c - i] = sun_cascade_shadow(c, position, normal, rotation);
    }
    var visible = visibility[0];
    if t > 0.0 {
        // Past the last cascade's band the far map takes over.
        var next = visibility[1];
        if i + 1u >= shadows.cascade_count {
            next = far_shadow(position);
        }
        visible = mix(visible, next, clamp(t, 0.0, 1.0));
    }
    return visible;
}

/// A point or spot light's visibility (PCF), from its first map layer this frame (none when it casts
/// none) and one face of its cube or its one spot map.
fn local_shadow(light: LocalLight, position: vec3<f32>, normal: vec3<f32>, pixel: vec2<f32>) -> f32 {
    var layer = light.first_layer;
    if layer < 0 {
        return 1.0;
    }
    let d = position - light.position;
    if light.cube != 0u {
        let a = abs(d);
        if a.x >= a.y && a.x >= a.z {
            layer += select(1, 0, d.x > 0.0);
        } else if a.y >= a.z {
            layer += select(3, 2, d.y > 0.0);
        } else {
            layer += select(5, 4, d.z > 0.0);
        }
    }
    let distance = max(length(d), 1e-6);
    let n_dot_l = -dot(normal, d) / distance;
    if n_dot_l <= 0.0 {
        return 0.0;
    }
    let sine = sqrt(max(1.0 - n_dot_l * n_dot_l, 0.0));
    let texel = 2.0 * distance * shadows.local_params[layer].x / shadows.local_resolution;
    let p = position + normal * (shadows.normal_offset_texels * texel * sine);
    let clip = shadows.local_from_world[layer] * vec4<f32>(p, 1.0);
    if clip.w <= 1e-6 {
        return 1.0;
    }
    let ndc = clip.xyz / clip.w;
    let uv = ndc.xy * vec2<f32>(0.5, -0.5) + 0.5;
    let z = ndc.z * (1.0 + LOCAL_DEPTH_BIAS);
    let rotation = tap_rotation(pixel);
    let radius = shadows.local_filter_texels / shadows.local_resolution;
    var lit = 0.0;
    for (var k = 0u; k < shadows.local_taps; k++) {
        let o = rotation * local_tap(k) * radius;
        lit += textureSampleCompareLevel(local_shadow_maps, shadow_sampler, uv + o, layer, z);
    }
    return lit / f32(max(shadows.local_taps, 1u));
}

/// The debug views over pre-exposed `radiance`: each cascade tinted its own colour, the maps inset
/// along the bottom of the view (one square per layer, depth as grey), or the sun's visibility at
/// the surface (unit `normal`).
fn shadow_debug(radiance: vec3<f32>, position: vec3<f32>, normal: vec3<f32>, pixel: vec2<f32>) -> vec3<f32> {
    if shadows.debug == 4u {
        return vec3<f32>(sun_occlusion(position, normal, pixel));
    }
    if shadows.debug == 5u {
        return vec3<f32>(cloud_shadow(position));
    }
    if shadows.debug == 1u && shadows.sun_casts != 0u {
        let colours = array<vec3<f32>, 8>(
            vec3<f32>(1.0, 0.3, 0.3), vec3<f32>(0.3, 1.0, 0.3), vec3<f32>(0.3, 0.3, 1.0), vec3<f32>(1.0, 1.0, 0.3),
            vec3<f32>(1.0, 0.3, 1.0), vec3<f32>(0.3, 1.0, 1.0), vec3<f32>(1.0, 0.6, 0.2), vec3<f32>(0.6, 0.6, 0.6),
        );
        let i = cascade_at(dot(position, shadows.view_forward));
        if i < shadows.cascade_count {
            return radiance * colours[i];
        }
        return radiance;
    }
    if shadows.debug == 2u || shadows.debug == 3u {
        let side = floor(frame.viewport.y / 4.0);
        let cell = vec2<i32>(floor(vec2<f32>(pixel.x, pixel.y - (frame.viewport.y - side)) / side));
        if pixel.y < frame.viewport.y - side || cell.x < 0 {
            return radiance;
        }
        let inner = (vec2<f32>(pixel.x, pixel.y - (frame.viewport.y - side)) - vec2<f32>(cell) * side) / side;
        if shadows.debug == 2u && u32(cell.x) < shadows.cascade_count && shadows.sun_casts != 0u {
            let size = vec2<f32>(textureDimensions(sun_shadow_maps).xy);
            return vec3<f32>(textureLoad(sun_shadow_maps, vec2<i32>(inner * size), cell.x, 0));
        }
        if shadows.debug == 3u && cell.x < i32(textureNumLayers(local_shadow_maps)) {
            let size = vec2<f32>(textureDimensions(local_shadow_maps).xy);
            // Perspective depth is n / distance: its square root spreads the near range.
            return vec3<f32>(sqrt(textureLoad(local_shadow_maps, vec2<i32>(inner * size), cell.x, 0)));
        }
    }
    return radiance;
}
