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

// The dual-lobe phase at cosine `mu`, both lobes' eccentricities scaled by `eccentricity`.
fn cloud_phase_scaled(mu: f32, eccentricity: f32) -> f32 {
    let forward = henyey_greenstein(mu, clouds.g_forward * eccentricity);
    let backward = henyey_greenstein(mu, clouds.g_backward * eccentricity);
    return mix(backward, forward, clouds.forward_weight);
}

// The dual-lobe phase at cosine `mu`.
fn cloud_phase(mu: f32) -> f32 {
    return cloud_phase_scaled(mu, 1.0);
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

// Multiple scattering by octaves (Wrenninge, "Art-directable multiple volumetric scattering", 2015):
// octave i adds the sun's light attenuated by the optical depth scaled by EXTINCTION^i, weighted by
// CONTRIBUTION^i, through the phase with eccentricity scaled by ECCENTRICITY^i; octave 0 is single
// scattering. The three factors were chosen against the volumetric path tracer (reference::
// cloud_paths, the report's clouds section) for the frame's mean radiance; the sum is not energy-
// conserving at a thin lit edge (2.2 times single scattering at tau 0), where little is seen.
const CLOUD_OCTAVES: u32 = 4u;
const CLOUD_OCTAVE_EXTINCTION: f32 = 0.35;
const CLOUD_OCTAVE_CONTRIBUTION: f32 = 0.6;
const CLOUD_OCTAVE_ECCENTRICITY: f32 = 0.0;

// The sun's light scattered toward the camera per unit of scattering coefficient and of illuminance,
// at optical depth `tau` from the light and cosine `mu`, by octaves.
fn cloud_sun_scattering(tau: f32, mu: f32) -> f32 {
    var sum = 0.0;
    var extinction = 1.0;
    var contribution = 1.0;
    var eccentricity = 1.0;
    for (var i = 0u; i < CLOUD_OCTAVES; i += 1u) {
        sum += contribution * cloud_phase_scaled(mu, eccentricity) * exp(-extinction * tau);
        extinction *= CLOUD_OCTAVE_EXTINCTION;
        contribution *= CLOUD_OCTAVE_CONTRIBUTION;
        eccentricity *= CLOUD_OCTAVE_ECCENTRICITY;
    }
    return sum;
}

// Radiance scattered at `p` (altitude `h`) toward the camera per unit of scattering coefficient
// (nits), from the sun and the sky:
// - the sun through the light march's optical depth `tau`, by octaves (cloud_sun_scattering);
// - the ambient: at the layer's bottom the light from below (the frame's irradiance facing down), at
//   its top the light from above, between the two by height.
fn cloud_in_scattering(p: vec3<f32>, h: f32, mu: f32) -> vec3<f32> {
    let sun = cloud_sun_illuminance(p);
    var direct = vec3<f32>(0.0);
    if any(sun > vec3<f32>(0.0)) {
        let tau = light_optical_depth(p, cloud_sun_direction());
        direct = sun * cloud_sun_scattering(tau, mu);
    }
    let hf = saturate((h - clouds.bottom_m) / (clouds.top_m - clouds.bottom_m));
    let ambient = mix(cloud_ambient(vec3<f32>(0.0, -1.0, 0.0)), cloud_ambient(vec3<f32>(0.0, 1.0, 0.0)), hf);
    return direct + ambient;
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
            m.radiance += absorbed * albedo * cloud_in_scattering(p, h, mu);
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
    if m.transmittance < CLOUD_EARLY_EXIT {
        // Stopped early: the cloud is taken as opaque, the rest of it scattering as the part marched
        // did (what lies behind would add less than CLOUD_EARLY_EXIT).
        m.radiance /= 1.0 - m.transmittance;
        m.transmittance = 0.0;
    }
    return m;
}
