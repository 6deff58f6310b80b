// import common/brdf.wgsl
// import common/finite.wgsl
// import common/frame.wgsl
// import ocean/common.wgsl
// The ocean's surface, drawn after the deferred lighting over its HDR result and depth: a camera-centred
// grid warped to reach the horizon, displaced by every cascade, curving with the planet; shaded with the
// reflectance split (Fresnel over the waves drawn, the GGX lobe's albedo of those too fine to draw)
// between the sky's reflection (`sky_light`: the sky-view LUT, or the frame's ambient harmonics without
// a sky) with the sun's glint, and
// what lies under the water (the lit scene, absorbed along the path through the water and on the sun's
// way down to it), the water's own in-scattered light, and foam where the surface compresses or folds.

const WATER_F0: f32 = 0.02;
const FOAM_ALBEDO: f32 = 0.8;
/// Screen-space shift of what is seen through the surface, per unit of the normal's tilt (UV units).
const REFRACTION_SHIFT: f32 = 0.03;

struct SurfaceOut {
    @builtin(position) clip: vec4<f32>,
    /// Camera-relative world position of the displaced surface, metres.
    @location(0) position: vec3<f32>,
    /// Camera-relative x, z of the undisplaced grid point, metres (where the textures are read).
    @location(1) plane: vec2<f32>,
}

/// Texels per metre of cascade `c`.
fn texel_m(c: u32) -> f32 {
    return ocean.patch_m[c] / f32(ocean.fft_size);
}

/// How much of cascade `c` to draw where a sample spans `footprint` metres: all while it resolves the
/// cascade's texels, fading out by three texels a sample.
fn cascade_weight(c: u32, footprint: f32) -> f32 {
    return clamp(1.5 - 0.5 * footprint / texel_m(c), 0.0, 1.0);
}

/// Where grid vertex `index` lies this frame: its undisplaced point and the grid's spacing there.
struct GridPoint {
    plane: vec2<f32>,
    spacing: f32,
}

fn grid_point(index: u32) -> GridPoint {
    let quads = ocean.grid_quads;
    let corners = array<vec2<u32>, 6>(
        vec2<u32>(0u, 0u), vec2<u32>(0u, 1u), vec2<u32>(1u, 0u),
        vec2<u32>(1u, 0u), vec2<u32>(0u, 1u), vec2<u32>(1u, 1u),
    );
    let quad = index / 6u;
    let ij = vec2<u32>(quad % quads, quad / quads) + corners[index % 6u];
    let s = vec2<f32>(ij) / f32(quads) * 2.0 - 1.0;
    var out: GridPoint;
    out.plane = ocean.grid_centre_m + vec2<f32>(grid_offset(s.x), grid_offset(s.y));
    // The grid's spacing here: the warp's derivative over one quad.
    let b = ocean.grid_warp;
    out.spacing = ocean.grid_extent_m * b * cosh(b * max(abs(s.x), abs(s.y))) / sinh(b) * 2.0 / f32(quads);
    return out;
}

/// The displaced surface at `g` from the cascades' displacement `field` (this frame's, or the
/// previous frame's for the surface's motion), camera-relative metres.
fn displaced(field: texture_2d_array<f32>, g: GridPoint) -> vec3<f32> {
    var d = vec3<f32>(0.0);
    for (var c = 0u; c < ocean.cascade_count; c += 1u) {
        let sample = textureSampleLevel(field, ocean_sampler, cascade_uv(c, g.plane), c, 0.0);
        d += sample.xyz * cascade_weight(c, 0.25 * g.spacing);
    }
    // The sphere's drop below its tangent plane, r^2 / (R + sqrt(R^2 - r^2)) (no cancellation).
    let radius = ocean.planet_radius_m;
    let r2 = min(dot(g.plane, g.plane), radius * radius);
    let drop = r2 / (radius + sqrt(radius * radius - r2));
    return vec3<f32>(g.plane.x + d.x, ocean.surface_height_m + d.y - drop, g.plane.y + d.z);
}

@vertex
fn vs_ocean(@builtin(vertex_index) index: u32) -> SurfaceOut {
    let g = grid_point(index);
    var out: SurfaceOut;
    out.position = displaced(ocean_displacement, g);
    out.plane = g.plane;
    out.clip = frame.clip_from_world * vec4<f32>(out.position, 1.0);
    return out;
}

/// The surface with its motion since the previous frame (temporal anti-aliasing's `taa.motion`).
struct MovingSurfaceOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) position: vec3<f32>,
    @location(1) plane: vec2<f32>,
    /// Metres the surface here moved since the previous frame (the camera's motion apart).
    @location(2) moved: vec3<f32>,
}

struct MovingFragment {
    @location(0) color: vec4<f32>,
    @location(1) moved: vec4<f32>,
}

@vertex
fn vs_ocean_moving(@builtin(vertex_index) index: u32) -> MovingSurfaceOut {
    let g = grid_point(index);
    let now = displaced(ocean_displacement, g);
    var out: MovingSurfaceOut;
    out.position = now;
    out.plane = g.plane;
    out.clip = frame.clip_from_world * vec4<f32>(now, 1.0);
    out.moved = now - displaced(ocean_previous_displacement, g);
    return out;
}

@fragment
fn fs_ocean_moving(in: MovingSurfaceOut, @builtin(front_facing) front: bool) -> MovingFragment {
    var surface: SurfaceOut;
    surface.clip = in.clip;
    surface.position = in.position;
    surface.plane = in.plane;
    var out: MovingFragment;
    out.color = ocean_shade(surface, front);
    out.moved = vec4<f32>(in.moved, 1.0);
    return out;
}

/// The directional albedo of water's GGX lobe at perceptual `roughness` seen at `n_dot_v`: the
/// split sum's scale and bias of its F0, from the table.
fn ocean_reflectance(roughness: f32, n_dot_v: f32) -> f32 {
    let n = vec2<f32>(textureDimensions(ocean_dfg));
    let uv = (vec2<f32>(n_dot_v, clamp(roughness, 0.0, 1.0)) * (n - 1.0) + 0.5) / n;
    let ab = textureSampleLevel(ocean_dfg, ocean_sampler, uv, 0.0).rg;
    return WATER_F0 * ab.x + ab.y;
}

/// What the surface's sum of cascades gives at a point: the slopes, the Jacobian's terms, and the
/// slope variance of the cascades too fine to draw there (for the glint's roughness).
struct Waves {
    slope: vec2<f32>,
    /// dD_x/dx, dD_z/dz, dD_x/dz.
    jacobian: vec3<f32>,
    hidden_slope_variance: f32,
    /// Height of the finest drawn cascade (m), for the shore's foam.
    fine_height: f32,
}

fn waves_at(plane: vec2<f32>, footprint: f32) -> Waves {
    var w: Waves;
    for (var c = 0u; c < ocean.cascade_count; c += 1u) {
        let weight = cascade_weight(c, footprint);
        let uv = cascade_uv(c, plane);
        let derivatives = textureSampleLevel(ocean_derivatives, ocean_sampler, uv, c, 0.0);
        let displacement = textureSampleLevel(ocean_displacement, ocean_sampler, uv, c, 0.0);
        w.slope += derivatives.xy * weight;
        w.jacobian += vec3<f32>(derivatives.zw, displacement.w) * weight;
        w.hidden_slope_variance += ocean.slope_variance[c] * (1.0 - weight);
        if weight > 0.0 {
            w.fine_height = displacement.y;
        }
    }
    return w;
}

fn jacobian_determinant(j: vec3<f32>) -> f32 {
    return (1.0 + j.x) * (1.0 + j.y) - j.z * j.z;
}

/// The displaced surface's unit normal: the cross product of its tangents, kept facing up where the
/// surface folds (there the determinant, its y, turns negative) so it never degenerates.
fn surface_normal(w: Waves) -> vec3<f32> {
    let j = w.jacobian;
    let n = vec3<f32>(
        w.slope.y * j.z - (1.0 + j.y) * w.slope.x,
        jacobian_determinant(j),
        j.z * w.slope.x - w.slope.y * (1.0 + j.x),
    );
    let up = max(n.y, 0.05 * length(n.xz) + 1e-4);
    return normalize(vec3<f32>(n.x, up, n.z));
}

/// Camera-relative world position of the scene's surface at pixel `pixel` (none when its depth is 0).
fn scene_position(pixel: vec2<i32>, depth: f32) -> vec3<f32> {
    let ndc = vec2<f32>(
        (f32(pixel.x) + 0.5) * frame.inv_viewport.x * 2.0 - 1.0,
        1.0 - (f32(pixel.y) + 0.5) * frame.inv_viewport.y * 2.0,
    );
    let p = frame.world_from_clip * vec4<f32>(ndc, depth, 1.0);
    return p.xyz / p.w;
}

@fragment
fn fs_ocean(in: SurfaceOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    return ocean_shade(in, front);
}

/// The surface's pre-exposed radiance (or, in the Jacobian's debug view, its terms).
fn ocean_shade(in: SurfaceOut, front: bool) -> vec4<f32> {
    let distance = max(length(in.position), 1e-3);
    let v = -in.position / distance;
    // A pixel's footprint on the surface, metres (the projection's y scale is 1 / tan(fov / 2)).
    let footprint = distance * 2.0 * frame.inv_viewport.y / max(frame.clip_from_world[1][1], 1e-6);
    let w = waves_at(in.plane, footprint);
    var n = surface_normal(w);
    let j = jacobian_determinant(w.jacobian);
    // Seen from below the surface, its other side.
    if dot(n, v) < 0.0 && !front {
        n = -n;
    }
    let n_dot_v = clamp(dot(n, v), 1e-4, 1.0);
    // The waves too fine to draw here tilt the facets the pixel sees: their slope variance makes the
    // surface a GGX lobe of alpha^2 = min^2 + 2 sigma^2 (the glint's too), and the share of the light
    // it reflects is that lobe's directional albedo (the split sum's table), which at a grazing view
    // falls well below the drawn surface's Fresnel: facets tilted toward the eye reflect more
    // steeply, and those tilted away are hidden. Where every wave is drawn it is near Fresnel's.
    let alpha = sqrt(min(ocean.min_roughness * ocean.min_roughness + 2.0 * w.hidden_slope_variance, 1.0));
    let fresnel = ocean_reflectance(sqrt(alpha), n_dot_v);

    // The sky's reflection, from above the horizon.
    var r = reflect(-v, n);
    r = normalize(vec3<f32>(r.x, max(r.y, 0.0), r.z));
    let reflected = sky_light(r);

    // The sun: its glint (GGX, rougher where the finer waves are too small to draw) and its light in
    // the water and on the foam.
    var glint = vec3<f32>(0.0);
    var sun_in_water = vec3<f32>(0.0);
    var sun_on_foam = vec3<f32>(0.0);
    var to_sun = vec3<f32>(0.0, 1.0, 0.0);
    if frame.directional_count > 0u {
        let sun = frame.directional[0];
        to_sun = sun.to_light.xyz;
        let visible = sun_shadow(in.position, n, in.clip.xy);
        let e = sun.illuminance.rgb * visible;
        let n_dot_l = dot(n, to_sun);
        if n_dot_l > 0.0 {
            let h = normalize(v + to_sun);
            let spec = d_ggx(max(dot(n, h), 0.0), alpha) * v_smith_ggx_correlated(n_dot_v, n_dot_l, alpha)
                * f_schlick(vec3<f32>(WATER_F0), max(dot(v, h), 0.0)).x;
            glint = e * spec * n_dot_l;
        }
        sun_in_water = e * max(to_sun.y, 0.0) * (1.0 - WATER_F0);
        sun_on_foam = e * max(n_dot_l, 0.0) / PI;
    }

    // What lies beneath, shifted by the surface's tilt, where that stays behind the surface.
    let pixel = vec2<i32>(in.clip.xy);
    let size = vec2<i32>(frame.viewport.xy);
    let shift = vec2<i32>(n.xz * REFRACTION_SHIFT * frame.viewport.xy * clamp(4.0 / distance, 0.0, 1.0));
    var under = clamp(pixel + shift, vec2<i32>(0), size - 1);
    var depth = textureLoad(ocean_scene_depth, under, 0);
    if depth > in.clip.z {
        under = pixel;
        depth = textureLoad(ocean_scene_depth, under, 0);
    }
    let extinction = ocean.absorption_per_m + ocean.scattering_per_m;
    var behind = vec3<f32>(0.0);
    var through = vec3<f32>(0.0);
    var water_depth = 1e9;
    if depth > 0.0 {
        let floor = scene_position(under, depth);
        let path = max(length(floor) - distance, 0.0);
        // The floor's light came down through the water too (from the sun's height).
        let below = max(ocean.surface_height_m - floor.y, 0.0);
        let down = exp(-extinction * below / max(to_sun.y, 0.1));
        through = exp(-extinction * path);
        behind = textureLoad(ocean_scene_color, under, 0).rgb * through * down;
        water_depth = max(in.position.y - floor.y, 0.0);
    }
    // Single scattering in the water, lit from above by the sun and the sky (isotropic phase).
    let albedo = ocean.scattering_per_m / max(extinction, vec3<f32>(1e-6));
    let light = (sun_in_water + PI * ambient_irradiance(vec3<f32>(0.0, 1.0, 0.0))) / (4.0 * PI);
    let water = albedo * light * (vec3<f32>(1.0) - through);
    // The glint's BRDF holds its own Fresnel.
    var radiance = (1.0 - fresnel) * (behind / max(frame.exposure, 1e-30) + water) + fresnel * reflected + glint;

    // Foam where the waves compress and fold, and along the shore.
    let shore = (1.0 - smoothstep(0.0, 0.6, water_depth)) * clamp(0.5 + 4.0 * w.fine_height, 0.0, 1.0);
    let foam = max(foam_from_jacobian(j), shore);
    let foam_light = FOAM_ALBEDO * (sun_on_foam + ambient_irradiance(n));
    radiance = mix(radiance, foam_light, foam);

    if ocean.debug_view > 0.5 {
        // Debug view: foam, the Jacobian's determinant, the normal's length (1 where it is sound), and
        // alpha 2 to tell the sea's pixels.
        return vec4<f32>(foam_from_jacobian(j), j, length(n), 2.0);
    }
    return vec4<f32>(hdr_clamp(radiance * frame.exposure, FINITE_OCEAN_SURFACE), 1.0);
}
