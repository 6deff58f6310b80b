// import clouds/common.wgsl
// import common/frame.wgsl
// import sky/aerial_lookup.wgsl
// import sky/atmosphere.wgsl
// import sky/lookup.wgsl
// import sky/skyview_lookup.wgsl
// The clouds' light with a sky: the sun through the atmosphere to each sample (the transmittance LUT
// from the sample's own altitude, so clouds above the haze stay white at sunset while the lower ones
// redden), the sky's ambient from the frame's harmonics, and the air between the camera and the
// clouds (the aerial-perspective volume while the clouds lie within its reach, then the sky-view
// LUT's light scaled by the share of the ray's transmittance lost before them).

fn cloud_observer_km() -> vec3<f32> {
    return vec3<f32>(0.0, sky.bottom_radius + max(sky.observer_altitude, GROUND_OFFSET_KM), 0.0);
}

fn cloud_sun_direction() -> vec3<f32> {
    return sky.sun_direction;
}

fn cloud_sun_illuminance(p: vec3<f32>) -> vec3<f32> {
    let position = cloud_observer_km() + p * 0.001;
    return sky.sun_illuminance * transmittance_to_space(position, sky.sun_direction);
}

// The ambient's irradiance over pi facing `n` (nits): the clear sky's (the sky's own harmonics;
// the layer is lit by the sky above it, not by the frame's ambient, which it dims below).
fn cloud_ambient(n: vec3<f32>) -> vec3<f32> {
    return sh_irradiance(sky_ambient_clear, n);
}

// Transmittance of the air from the observer `km` kilometres along unit `dir`: two transmittances to
// space along the ray, or along the reversed ray where this one meets the ground.
fn air_transmittance(origin: vec3<f32>, dir: vec3<f32>, km: f32) -> vec3<f32> {
    let p = origin + dir * km;
    var through: vec3<f32>;
    if ground_hit(origin, dir) > 0.0 {
        through = transmittance_to_space(p, -dir) / max(transmittance_to_space(origin, -dir), vec3<f32>(1e-6));
    } else {
        through = transmittance_to_space(origin, dir) / max(transmittance_to_space(p, dir), vec3<f32>(1e-6));
    }
    return clamp(through, vec3<f32>(0.0), vec3<f32>(1.0));
}

// The march's clouds seen through the air at screen position `uv`: what reaches the camera (nits) and
// the clouds' transmittance.
fn cloud_through_air(m: CloudMarch, uv: vec2<f32>, dir: vec3<f32>) -> vec4<f32> {
    return cloud_seen(m, dir, uv, true);
}

// The march's clouds seen through the air along `dir`: with `aerial`, through the
// aerial-perspective volume at screen position `uv` within its reach; without (a direction off the
// screen), by the sky-view LUT's estimate alone.
fn cloud_seen(m: CloudMarch, dir: vec3<f32>, uv: vec2<f32>, aerial: bool) -> vec4<f32> {
    if m.transmittance >= 1.0 {
        return vec4<f32>(0.0, 0.0, 0.0, 1.0);
    }
    let km = m.depth * 0.001;
    let origin = cloud_observer_km();
    // Past the volume: the sky's light along the whole ray times the share of its extinction that
    // lies before the clouds.
    let near_air = air_transmittance(origin, dir, km);
    let t_ground = ground_hit(origin, dir);
    let whole_km = select(sphere_exit(origin, dir, sky.top_radius), t_ground, t_ground > 0.0);
    let whole_air = air_transmittance(origin, dir, max(whole_km, km));
    let share = saturate((vec3<f32>(1.0) - near_air) / max(vec3<f32>(1.0) - whole_air, vec3<f32>(1e-4)));
    var inscattered = sky_radiance(dir) * share;
    var transmitted = near_air;
    if aerial && sky.aerial_distance_km > 0.0 {
        // Within the volume's reach its froxels, fading to the estimate over its last quarter.
        let aerial = aerial_perspective(uv, km);
        let w = saturate((km / sky.aerial_distance_km - 0.75) * 4.0);
        inscattered = mix(aerial.rgb, inscattered, w);
        transmitted = mix(vec3<f32>(aerial.a), transmitted, w);
    }
    let seen = m.radiance * transmitted + (1.0 - m.transmittance) * inscattered * sky.sun_illuminance;
    return vec4<f32>(seen, m.transmittance);
}
