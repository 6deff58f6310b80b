// import clouds/uniform.wgsl
// The cloud layer (formats::clouds): its density field over the baked noise and the ray march through
// it, shared by the frame's march and the measurement against the f64 reference (reference::clouds,
// which mirrors every function here). Positions are camera-relative world metres (+Y up); the planet's
// centre lies `planet radius + camera altitude` below the camera.

// Altitude above the ground of camera-relative point `p`: |c + p| - R with the centre c below the
// camera, formed without cancelling R (which f32 holds to half a metre).
fn cloud_altitude(p: vec3<f32>) -> f32 {
    let radius = clouds.planet_radius_m;
    let a = clouds.camera_altitude_m;
    let y = radius + a + p.y;
    let q = p.x * p.x + p.z * p.z;
    return a + p.y + q / (sqrt(y * y + q) + y);
}

// Both distances along unit `dir` from the camera to the sphere `h` metres above the ground (near,
// far), or (-1, -2) when the ray misses it. The quadratic t^2 + 2 b t + c with c formed as a product
// and its roots as q and c / q keep their precision in f32.
fn sphere_hits(dir: vec3<f32>, h: f32) -> vec2<f32> {
    let radius = clouds.planet_radius_m;
    let a = clouds.camera_altitude_m;
    let b = (radius + a) * dir.y;
    let c = (a - h) * (2.0 * radius + a + h);
    let disc = b * b - c;
    if disc < 0.0 {
        return vec2<f32>(-1.0, -2.0);
    }
    let s = sqrt(disc);
    let q = select(-b + s, -b - s, b >= 0.0);
    if abs(q) < 1e-6 {
        return vec2<f32>(0.0, 0.0);
    }
    let t0 = q;
    let t1 = c / q;
    return vec2<f32>(min(t0, t1), max(t0, t1));
}

// The part of the ray inside the layer, nearest first: (near, far) metres, far <= near when none.
fn layer_span(dir: vec3<f32>) -> vec2<f32> {
    let a = clouds.camera_altitude_m;
    let bottom = clouds.bottom_m;
    let top = clouds.top_m;
    let top_hits = sphere_hits(dir, top);
    let bottom_hits = sphere_hits(dir, bottom);
    let ground = sphere_hits(dir, 0.0);
    var span = vec2<f32>(0.0, -1.0);
    if a > top {
        if top_hits.y > top_hits.x && top_hits.x > 0.0 {
            let down = bottom_hits.y > bottom_hits.x && bottom_hits.x > 0.0;
            span = vec2<f32>(top_hits.x, select(top_hits.y, bottom_hits.x, down));
        }
    } else if a >= bottom {
        let down = bottom_hits.y > bottom_hits.x && bottom_hits.x > 0.0;
        span = vec2<f32>(0.0, select(top_hits.y, bottom_hits.x, down));
    } else {
        span = vec2<f32>(bottom_hits.y, top_hits.y);
    }
    if ground.y > ground.x && ground.x > 0.0 {
        span.y = min(span.y, ground.x);
    }
    return span;
}

fn cloud_weather(p: vec3<f32>) -> vec2<f32> {
    let uv = clouds.weather_origin + p.xz * clouds.weather_per_m;
    return textureSampleLevel(cloud_weather_map, cloud_sampler, uv, 0.0).rg;
}

// The layer's density at `p`, whose altitude is `h` (formats::clouds documents the field).
fn cloud_density(p: vec3<f32>, h: f32) -> f32 {
    let hf = (h - clouds.bottom_m) / (clouds.top_m - clouds.bottom_m);
    if hf <= 0.0 || hf >= 1.0 {
        return 0.0;
    }
    let w = cloud_weather(p);
    let c = saturate(w.x + 2.0 * clouds.coverage - 1.0);
    if c <= 0.0 {
        return 0.0;
    }
    let t = saturate(w.y + 2.0 * clouds.cloud_type - 1.0);
    let top = mix(0.3, 1.0, t);
    let g = smoothstep(0.0, 0.08, hf) * (1.0 - smoothstep(0.6 * top, top, hf));
    let s = textureSampleLevel(cloud_shape, cloud_sampler, clouds.shape_origin + p * clouds.shape_per_m, 0.0).r;
    let b = saturate((s * g - (1.0 - c)) / c) * c;
    if b <= 0.0 {
        return 0.0;
    }
    let e = clouds.detail_strength * textureSampleLevel(cloud_detail, cloud_sampler, clouds.detail_origin + p * clouds.detail_per_m, 0.0).r;
    return saturate((b - e) / (1.0 - e));
}

fn henyey_greenstein(mu: f32, g: f32) -> f32 {
    let g2 = g * g;
    return (1.0 - g2) / (4.0 * PI * pow(max(1.0 + g2 - 2.0 * g * mu, 1e-6), 1.5));
}

// The dual-lobe phase at cosine `mu`.
fn cloud_phase(mu: f32) -> f32 {
    let forward = henyey_greenstein(mu, clouds.g_forward);
    let backward = henyey_greenstein(mu, clouds.g_backward);
    return mix(backward, forward, clouds.forward_weight);
}

// Optical depth from `p` toward the sun over the light march's length, in steps doubling in length,
// each sampled at its middle.
fn light_optical_depth(p: vec3<f32>, to_sun: vec3<f32>) -> f32 {
    let steps = max(clouds.light_steps, 1u);
    let unit = clouds.light_march_m / (exp2(f32(steps)) - 1.0);
    var tau = 0.0;
    var s = 0.0;
    for (var j = 0u; j < steps; j += 1u) {
        let ds = unit * exp2(f32(j));
        let q = p + to_sun * (s + 0.5 * ds);
        tau += cloud_density(q, cloud_altitude(q)) * ds;
        s += ds;
    }
    return tau * clouds.extinction_per_m;
}

// Radiance scattered at `p` (altitude `h`) toward the camera per unit of scattering coefficient
// (nits), from the sun and the sky:
// - single scattering: the sun through the light march's optical depth `tau` (Beer-Lambert), by the
//   dual-lobe phase `phase`;
// - multiple scattering, by diffusion: of the sun's light that reaches `p`, the share that scattered
//   on the way is `T_d(tau) - exp(-tau)` with the two-stream transmittance `T_d = 1 / (1 + 3/4 (1 -
//   g) tau)` (g the phase's mean cosine), spread over about a hemisphere (`1 / 2 pi`), and dimmed by
//   the powder term (Schneider 2015) just inside the lit side, where little has scattered inward yet,
//   seen away from the sun;
// - the sky's ambient, dimmer toward the layer's bottom.
fn cloud_in_scattering(p: vec3<f32>, h: f32, mu: f32, phase: f32) -> vec3<f32> {
    let sun = cloud_sun_illuminance(p);
    var direct = vec3<f32>(0.0);
    if any(sun > vec3<f32>(0.0)) {
        let tau = light_optical_depth(p, cloud_sun_direction());
        let beer = exp(-tau);
        let g = mix(clouds.g_backward, clouds.g_forward, clouds.forward_weight);
        let diffused = max(1.0 / (1.0 + 0.75 * (1.0 - g) * tau) - beer, 0.0);
        let powder = mix(1.0 - exp(-2.0 * tau), 1.0, saturate(0.5 + 0.5 * mu));
        direct = sun * (phase * beer + diffused * powder / (2.0 * PI));
    }
    let hf = saturate((h - clouds.bottom_m) / (clouds.top_m - clouds.bottom_m));
    return direct + cloud_ambient() * mix(0.3, 1.0, hf);
}

// Where step `k` of `steps` ends on [near, far]: lengths growing in proportion to the distance from
// the camera (from `detail_origin.w` metres on), so every step spans about the same angle of detail.
fn cloud_step_end(near: f32, far: f32, k: f32, steps: f32) -> f32 {
    let u = k / steps;
    let growth = log(clamp(far / max(near, clouds.near_step_m), 1.0, clouds.max_step_growth));
    if growth < 1e-3 {
        return mix(near, far, u);
    }
    return near + (far - near) * (exp(growth * u) - 1.0) / (exp(growth) - 1.0);
}

struct CloudMarch {
    // Radiance the clouds send toward the camera along the ray (nits).
    radiance: vec3<f32>,
    transmittance: f32,
    // Distance to the clouds (m): the mean of where the light was lost, or the span's end when none.
    depth: f32,
}

// Marches the ray along unit `dir` through the layer up to `limit` metres (the scene's surface) and
// at most `scales.w` metres past where it enters the layer, each sample `jitter` of the way through
// its step.
fn march_clouds(dir: vec3<f32>, limit: f32, jitter: f32) -> CloudMarch {
    var m: CloudMarch;
    m.radiance = vec3<f32>(0.0);
    m.transmittance = 1.0;
    m.depth = min(limit, CLOUD_FAR);
    let span = layer_span(dir);
    let near = span.x;
    let far = min(span.y, min(limit, near + clouds.max_distance_m));
    if !(far > near) {
        return m;
    }
    m.depth = far;
    let mu = dot(dir, cloud_sun_direction());
    let phase = cloud_phase(mu);
    let steps = f32(max(clouds.view_steps, 1u));
    let albedo = clouds.albedo;
    var start = near;
    var lost = 0.0;
    for (var k = 1.0; k <= steps; k += 1.0) {
        let end = cloud_step_end(near, far, k, steps);
        let dt = end - start;
        let t = start + jitter * dt;
        let p = dir * t;
        let h = cloud_altitude(p);
        let d = cloud_density(p, h);
        if d > 0.0 {
            let step_t = exp(-clouds.extinction_per_m * d * dt);
            let absorbed = m.transmittance * (1.0 - step_t);
            m.radiance += absorbed * albedo * cloud_in_scattering(p, h, mu, phase);
            lost += absorbed * t;
            m.transmittance *= step_t;
            if m.transmittance < CLOUD_EARLY_EXIT {
                break;
            }
        }
        start = end;
    }
    if m.transmittance < 0.9999 {
        m.depth = lost / (1.0 - m.transmittance);
    }
    return m;
}
