// import common/finite.wgsl
// import common/frame.wgsl
// import sky/aerial_lookup.wgsl
// import sky/atmosphere.wgsl
// import sky/lookup.wgsl
// import sky/skyview_lookup.wgsl
// import sky/skyview_map.wgsl
// The sky behind everything and the air in front of every surface: where the G-buffer holds no
// surface, the sky-view LUT's radiance, the sun's disk and, below the horizon, the planet's ground;
// over surfaces, the aerial-perspective volume. Scaled to the sun's illuminance and pre-exposed. World space here is the observer's
// frame (our +Y up), so view directions index the LUT directly.

// Linear limb darkening of the sun's disk (intensity at the limb over the centre, 1 - u).
const LIMB_DARKENING: f32 = 0.6;

fn sun_disk(view: vec3<f32>) -> vec3<f32> {
    let cos_angle = dot(view, sky.sun_direction);
    let cos_radius = cos(sky.sun_angular_radius);
    if cos_angle < cos_radius {
        return vec3<f32>(0.0);
    }
    // sin of the angle from the disk's centre over sin of its radius: 0 at the centre, 1 at the limb.
    let x = clamp(sqrt(max(1.0 - cos_angle * cos_angle, 0.0)) / sin(sky.sun_angular_radius), 0.0, 1.0);
    let mu = sqrt(1.0 - x * x);
    let darkening = 1.0 - LIMB_DARKENING * (1.0 - mu);
    // The disk's radiance integrates to the illuminance: L_centre * solid angle * (1 - u / 3) = E.
    let solid_angle = 2.0 * PI * (1.0 - cos_radius);
    let centre = sky.sun_illuminance / (solid_angle * (1.0 - LIMB_DARKENING / 3.0));
    return centre * darkening * transmittance_to_space(observer_position(), sky.sun_direction);
}

// The night sky's star map, turned to the time of day, seen through the atmosphere: faint light that
// the day's sky outshines on its own, so no blend factor is needed. The cube is indexed in Unity's
// axes (z negated), as the original bound its faces.
fn stars(origin: vec3<f32>, view: vec3<f32>) -> vec3<f32> {
    let s = sky.stars_from_world * view;
    let texel = textureSampleLevel(star_map, lut_sampler, vec3<f32>(s.xy, -s.z), 0.0).rgb;
    return texel * sky.star_radiance * transmittance_to_space(origin, view);
}

// The planet's Lambertian ground where no geometry covers it, lit by the sun and by the sky's ambient
// (the frame's ambient on an upward surface), seen through the air in between.
fn planet_ground(origin: vec3<f32>, view: vec3<f32>, t: f32) -> vec3<f32> {
    let g = origin + view * t;
    let n = normalize(g);
    let sun = sky.sun_illuminance * max(dot(n, sky.sun_direction), 0.0) / PI
        * transmittance_to_space(g + n * GROUND_OFFSET_KM, sky.sun_direction);
    let lit = sky.ground_albedo * (sun + ambient_irradiance(vec3<f32>(0.0, 1.0, 0.0)));
    return lit * ground_transmittance(origin, view, t);
}

/// Transmittance from `origin` along `view` to the ground `t` km on: T(origin -> g) from two
/// transmittances to space along the reversed ray.
fn ground_transmittance(origin: vec3<f32>, view: vec3<f32>, t: f32) -> vec3<f32> {
    let g = origin + view * t;
    let n = normalize(g);
    let up = -view;
    let through = transmittance_to_space(g + n * GROUND_OFFSET_KM, up)
        / max(transmittance_to_space(origin, up), vec3<f32>(1e-6));
    return clamp(through, vec3<f32>(0.0), vec3<f32>(1.0));
}

// Over surfaces, their aerial perspective: the light the air scatters toward the camera on the way
// (rgb) and the transmittance (alpha), which the pipeline's blend (One, SrcAlpha) lays over the lit
// surface. Over the sky, the sky itself (alpha 0 replaces what was there).
@fragment
fn fs_sky(@builtin(position) coord: vec4<f32>) -> @location(0) vec4<f32> {
    let depth = textureLoad(gbuffer_depth, vec2<i32>(coord.xy), 0);
    let ndc = vec2<f32>(coord.x * frame.inv_viewport.x * 2.0 - 1.0, 1.0 - coord.y * frame.inv_viewport.y * 2.0);
    if depth > 0.0 {
        if sky.aerial_distance_km <= 0.0 {
            // Aerial perspective off: nothing added, everything transmitted.
            return vec4<f32>(0.0, 0.0, 0.0, 1.0);
        }
        let p = frame.world_from_clip * vec4<f32>(ndc, depth, 1.0);
        let km = length(p.xyz / p.w) / 1000.0;
        let origin = observer_position();
        let toward = normalize(p.xyz / p.w);
        let t_ground = ground_hit(origin, toward);
        if km > sky.aerial_distance_km && t_ground > 0.0 {
            // Past the volume's reach (a sea seen from space), on a ray that meets the planet: the
            // sky-view LUT's light, scattered along the whole way down, and the transmittance to
            // the ground (surfaces there lie at the ground, to the air).
            let through = ground_transmittance(origin, toward, t_ground);
            let inscattered = sky_radiance(toward) * sky.sun_illuminance * frame.exposure;
            return vec4<f32>(hdr_clamp(inscattered, FINITE_SKY_BACKGROUND), dot(through, vec3<f32>(1.0 / 3.0)));
        }
        let aerial = aerial_perspective(coord.xy * frame.inv_viewport, km);
        let inscattered = aerial.rgb * sky.sun_illuminance * frame.exposure;
        return vec4<f32>(hdr_clamp(inscattered, FINITE_SKY_BACKGROUND), aerial.a);
    }
    let near = frame.world_from_clip * vec4<f32>(ndc, 1.0, 1.0);
    let view = normalize(near.xyz / near.w);
    var radiance = sky_radiance(view) * sky.sun_illuminance + sun_disk(view);
    let origin = observer_position();
    let t_ground = ground_hit(origin, view);
    if t_ground > 0.0 {
        radiance += planet_ground(origin, view, t_ground);
    } else {
        radiance += stars(origin, view);
    }
    return vec4<f32>(hdr_clamp(radiance * frame.exposure, FINITE_SKY_BACKGROUND), 0.0);
}
