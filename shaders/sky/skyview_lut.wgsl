// import sky/atmosphere.wgsl
// import sky/in_scattering.wgsl
// import sky/lookup.wgsl
// import sky/multiscattering_lookup.wgsl
// import sky/skyview_map.wgsl
// Hillaire's sky-view LUT: the sky's in-scattered radiance (per unit solar irradiance) seen from the
// observer over the mapping of skyview_map.wgsl.

// Radiance in-scattered along the ray from the observer at `origin` along `dir`, up to the ground or
// space, for the sun toward `sun`.
fn integrate_sky(origin: vec3<f32>, dir: vec3<f32>, sun: vec3<f32>, steps: u32) -> March {
    var start = origin;
    if length(origin) > sky.top_radius {
        // From space: start where the ray enters the atmosphere, if it does.
        let b = dot(origin, dir);
        let disc = b * b - (dot(origin, origin) - sky.top_radius * sky.top_radius);
        if disc < 0.0 || -b - sqrt(disc) < 0.0 {
            return empty_march();
        }
        start = origin + dir * (-b - sqrt(disc));
    }
    let t_ground = ground_hit(start, dir);
    let t_top = max(sphere_exit(start, dir, sky.top_radius), 0.0);
    let t_end = select(t_top, t_ground, t_ground > 0.0);
    let mu = dot(dir, sun);
    let phase_r = rayleigh_phase(mu);
    let phase_m = mie_phase(mu, sky.mie_g);
    let shadow = planet_shadow(start, dir, sun);
    var march = empty_march();
    if t_ground > 0.0 {
        march.behind = ground_radiance(start + dir * t_ground, sun);
    }
    let exit = shadow.y;
    if shadow.x <= 0.0 && exit > 0.0 && exit < t_end && steps >= 4u {
        // Twilight: the ray starts in the planet's shadow and leaves it. The sunlit air past the exit
        // gets half the steps, so its thin layer is not left to a few long ones.
        let half = steps / 2u;
        march_span(&march, start, dir, exit, t_end, steps - half, sun, shadow, phase_r, phase_m);
        march_span(&march, start, dir, 0.0, exit, half, sun, shadow, phase_r, phase_m);
    } else {
        march_span(&march, start, dir, 0.0, t_end, steps, sun, shadow, phase_r, phase_m);
    }
    return march;
}

// The sunlit ground's radiance at `g` (on the ground, planet-centred): Lambertian under the sun and
// the multiple-scattering field.
fn ground_radiance(g: vec3<f32>, sun: vec3<f32>) -> vec3<f32> {
    let n = normalize(g);
    let lifted = g + n * GROUND_OFFSET_KM;
    var irradiance = max(dot(n, sun), 0.0) * transmittance_to_space(lifted, sun);
    if sky.multiscattering_enabled != 0u {
        irradiance += field_irradiance(field_from(multiscattering_lut, lifted, sun));
    }
    return sky.ground_albedo * irradiance / PI;
}

// A ray marched from its far end back toward the observer: the air's radiance from the current point
// on, the transmittance from there to the far end, and the radiance of what lies at the far end (the
// ground, or nothing). Back to front, each step knows the light arriving from beyond it.
// `near_mie` integrates the Mie scattering coefficient, weighted by nearness to the observer's
// altitude, against the transmittance to the current point: the gain of the observer's field
// correction (skyview_residual.wgsl, skyview_resolve.wgsl).
struct March {
    radiance: vec3<f32>,
    transmittance: vec3<f32>,
    behind: vec3<f32>,
    near_mie: vec3<f32>,
}

// Weight of the observer's field correction at radius `r`: 1 at the observer's altitude, falling
// off with the height between (the field the observer sees holds for the air around it).
fn observer_nearness(r: f32) -> f32 {
    let observer = length(observer_position());
    if observer > sky.top_radius {
        return 0.0;
    }
    return exp(-abs(r - observer) / OBSERVER_FIELD_HEIGHT_KM);
}

const OBSERVER_FIELD_HEIGHT_KM: f32 = 5.0;

fn empty_march() -> March {
    var march: March;
    march.radiance = vec3<f32>(0.0);
    march.transmittance = vec3<f32>(1.0);
    march.behind = vec3<f32>(0.0);
    march.near_mie = vec3<f32>(0.0);
    return march;
}

// Marches [t_from, t_to] of the ray from `start`, back to front, in `steps` steps that grow
// quadratically from t_from (fine where the span begins: near the observer, where the air is
// densest, or at the shadow's exit), adding to `march`.
fn march_span(march: ptr<function, March>, start: vec3<f32>, dir: vec3<f32>, t_from: f32, t_to: f32,
    steps: u32, sun: vec3<f32>, shadow: vec2<f32>, phase_r: f32, phase_m: f32) {
    for (var i = steps; i > 0u; i -= 1u) {
        let s0 = f32(i - 1u) / f32(steps);
        let s1 = f32(i) / f32(steps);
        let t0 = t_from + (t_to - t_from) * s0 * s0;
        let t1 = t_from + (t_to - t_from) * s1 * s1;
        let dt = t1 - t0;
        let q = start + dir * (t0 + 0.5 * dt);
        let m = medium_at(length(q));
        let beyond = (*march).radiance + (*march).transmittance * (*march).behind;
        let source = in_scattering(start, dir, t0, t1, sun, m, shadow, phase_r, phase_m,
            vec4<f32>(beyond, 1.0));
        let step = exp(-m.extinction * dt);
        let along = step_length(m.extinction, dt);
        (*march).radiance = source * along + step * (*march).radiance;
        (*march).near_mie = m.mie * observer_nearness(length(q)) * along
            + step * (*march).near_mie;
        (*march).transmittance *= step;
    }
}

@compute @workgroup_size(8, 8)
fn cs_skyview(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(skyview_out);
    if any(id.xy >= size) {
        return;
    }
    let uv = (vec2<f32>(id.xy) + 0.5) / vec2<f32>(size);
    let origin = observer_position();
    let view = skyview_direction(uv, length(origin));
    let march = integrate_sky(origin, view, skyview_sun(), max(sky.skyview_steps, 1u));
    textureStore(skyview_out, id.xy, vec4<f32>(march.radiance, 1.0));
    textureStore(skyview_gain_out, id.xy, vec4<f32>(march.near_mie, 1.0));
    let arriving = march.radiance + march.transmittance * march.behind;
    textureStore(skyview_arriving_out, id.xy, vec4<f32>(arriving, 1.0));
}
