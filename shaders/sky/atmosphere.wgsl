// The atmosphere of formats::atmosphere (km, per km) and the LUT parametrisations of Hillaire 2020,
// shared by every sky program. The planet's centre is the origin, +Y up at the observer.

struct Sky {
    rayleigh_scattering: vec3<f32>,
    bottom_radius: f32,
    ozone_absorption: vec3<f32>,
    top_radius: f32,
    ground_albedo: vec3<f32>,
    mie_scattering: f32,
    mie_absorption: f32,
    mie_g: f32,
    rayleigh_scale_height: f32,
    mie_scale_height: f32,
    ozone_center: f32,
    ozone_half_width: f32,
    // Observer altitude above the ground, km (raised to GROUND_OFFSET_KM).
    observer_altitude: f32,
    transmittance_steps: u32,
    // Unit vector toward the sun, in the observer's frame (+Y up).
    sun_direction: vec3<f32>,
    multiscattering_steps: u32,
    skyview_steps: u32,
    // 0: the multiple-scattering term is left out (to measure what it adds).
    multiscattering_enabled: u32,
    // The sun's illuminance at the top of the atmosphere, lux: LUT radiance is per unit of it.
    sun_illuminance: f32,
    // Radians.
    sun_angular_radius: f32,
    // Nits of a star-map texel of 1.
    star_radiance: f32,
    // Legendre moments 1 and 2 of the Mie phase (its mean cosine and <P2>), for scattering the
    // multiple-scattering field.
    mie_k1: f32,
    mie_k2: f32,
    // Depth of the aerial-perspective volume, km; 0 when it is off.
    aerial_distance_km: f32,
    // Legendre moment 3 of the Mie phase: the share of its lobe taken as straight ahead when the
    // field is scattered (delta-M; in_scattering.wgsl).
    mie_forward: f32,
    // Henyey-Greenstein samples per texel of the observer's field correction
    // (skyview_residual.wgsl).
    skyview_residual_samples: u32,
    _pad0: u32,
    _pad1: u32,
    // Rotation from world directions to the star map's frame: the stars' turn with the time of day
    // (formats::time_of_day).
    stars_from_world: mat3x3<f32>,
}

struct Medium {
    rayleigh: vec3<f32>,
    mie: f32,
    extinction: vec3<f32>,
}

fn medium_at(radius: f32) -> Medium {
    let h = max(radius - sky.bottom_radius, 0.0);
    let rayleigh = sky.rayleigh_scattering * exp(-h / sky.rayleigh_scale_height);
    let mie_density = exp(-h / sky.mie_scale_height);
    let ozone = max(0.0, 1.0 - abs(h - sky.ozone_center) / sky.ozone_half_width);
    var m: Medium;
    m.rayleigh = rayleigh;
    m.mie = sky.mie_scattering * mie_density;
    m.extinction = rayleigh + vec3<f32>((sky.mie_scattering + sky.mie_absorption) * mie_density)
        + sky.ozone_absorption * ozone;
    return m;
}

fn rayleigh_phase(mu: f32) -> f32 {
    return 3.0 / (16.0 * PI) * (1.0 + mu * mu);
}

// Cornette-Shanks; finite for |g| <= 0.999.
fn mie_phase(mu: f32, g: f32) -> f32 {
    let g2 = g * g;
    let denominator = (2.0 + g2) * pow(max(1.0 + g2 - 2.0 * g * mu, 1e-6), 1.5);
    return 3.0 / (8.0 * PI) * (1.0 - g2) * (1.0 + mu * mu) / denominator;
}

// Distance along the ray from `origin` (|origin| = r) to the sphere of `radius`: the far root, or -1
// if the ray misses it.
fn sphere_exit(origin: vec3<f32>, dir: vec3<f32>, radius: f32) -> f32 {
    let b = dot(origin, dir);
    let c = dot(origin, origin) - radius * radius;
    let disc = b * b - c;
    if disc < 0.0 {
        return -1.0;
    }
    return -b + sqrt(disc);
}

// Distance to the ground ahead, or -1. Near the ground `|origin|^2 - R^2` cancels in f32, so it is
// formed as (r - R)(r + R) and the near root as c / (-b + sqrt(disc)).
fn ground_hit(origin: vec3<f32>, dir: vec3<f32>) -> f32 {
    let r = length(origin);
    let b = dot(origin, dir);
    let c = (r - sky.bottom_radius) * (r + sky.bottom_radius);
    let disc = b * b - c;
    if disc < 0.0 || b > 0.0 || c <= 0.0 {
        return -1.0;
    }
    return c / (-b + sqrt(disc));
}

// Positions are planet-centred kilometres in f32 (a step of 0.5 m at the ground), so nothing stands
// closer to the ground than this (Hillaire's planet radius offset).
const GROUND_OFFSET_KM: f32 = 0.01;

// Transmittance LUT coordinates (Bruneton): x_r = rho / H, x_mu uniform in the distance to the top.
fn transmittance_uv(r: f32, mu: f32) -> vec2<f32> {
    let h = sqrt(sky.top_radius * sky.top_radius - sky.bottom_radius * sky.bottom_radius);
    let rho = sqrt(max(r * r - sky.bottom_radius * sky.bottom_radius, 0.0));
    let disc = r * r * (mu * mu - 1.0) + sky.top_radius * sky.top_radius;
    let d = max(-r * mu + sqrt(max(disc, 0.0)), 0.0);
    let d_min = sky.top_radius - r;
    let d_max = rho + h;
    let x_mu = (d - d_min) / max(d_max - d_min, 1e-6);
    return vec2<f32>(x_mu, rho / h);
}

fn transmittance_params(uv: vec2<f32>) -> vec2<f32> {
    let h = sqrt(sky.top_radius * sky.top_radius - sky.bottom_radius * sky.bottom_radius);
    let rho = h * uv.y;
    let r = sqrt(rho * rho + sky.bottom_radius * sky.bottom_radius);
    let d_min = sky.top_radius - r;
    let d_max = rho + h;
    let d = d_min + uv.x * (d_max - d_min);
    var mu = 1.0;
    if d > 0.0 {
        mu = clamp((h * h - rho * rho - d * d) / (2.0 * r * d), -1.0, 1.0);
    }
    return vec2<f32>(r, mu);
}

// A texel centre's coordinates spread over [0, 1] (so the LUT's edges hold the range's ends).
fn unit_from_texel(texel: vec2<u32>, size: vec2<u32>) -> vec2<f32> {
    return vec2<f32>(texel) / vec2<f32>(max(size - 1u, vec2<u32>(1u)));
}

fn uv_from_unit(unit: vec2<f32>, size: vec2<f32>) -> vec2<f32> {
    return (unit * (size - 1.0) + 0.5) / size;
}
