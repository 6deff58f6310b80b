// The cloud layer's per-frame uniform (runtime/src/clouds/shader.rs `Clouds`), and the constants and pixel
// helpers every cloud program shares.

struct Clouds {
    // The layer's bottom and top above the ground, the planet's radius, the camera's altitude (m).
    bottom_m: f32,
    top_m: f32,
    planet_radius_m: f32,
    camera_altitude_m: f32,
    // Coverage and cloud type in [0, 1], extinction of density 1 (1/m), single-scattering albedo.
    coverage: f32,
    cloud_type: f32,
    extinction_per_m: f32,
    albedo: f32,
    // Henyey-Greenstein g of the forward and the backward lobe, the forward lobe's weight, the detail's
    // strength.
    g_forward: f32,
    g_backward: f32,
    forward_weight: f32,
    detail_strength: f32,
    // 1 / metres of a tile of the shape volume, the detail volume and the weather map; the longest
    // path marched through the layer (m).
    shape_per_m: f32,
    detail_per_m: f32,
    weather_per_m: f32,
    max_distance_m: f32,
    // Where the camera samples the shape volume (tiles in [0, 1): its world position less the wind's
    // offset); the length of the light march toward the sun (m).
    shape_origin: vec3<f32>,
    light_march_m: f32,
    // The same for the detail volume; the shortest distance the step growth starts from (m).
    detail_origin: vec3<f32>,
    near_step_m: f32,
    // The same for the weather map; this frame's jitter of the steps in [0, 1); the longest step over
    // the shortest along a ray, at most.
    weather_origin: vec2<f32>,
    jitter: f32,
    max_step_growth: f32,
    // Steps of the view march and of the light march; the low-resolution target's size.
    view_steps: u32,
    light_steps: u32,
    low_size: vec2<u32>,
    // Full-resolution pixels per low-resolution pixel along each axis; 1 when the history is valid;
    // the history's longest memory (frames); 1 to jitter the steps per pixel and frame (0: mid-step).
    resolution_divisor: u32,
    history_valid: u32,
    history_frames: u32,
    jitter_steps: u32,
    // The previous frame's clip space from its camera-relative world space.
    previous_clip_from_world: mat4x4<f32>,
    // This camera's position less the previous one's (m).
    camera_delta: vec3<f32>,
    _pad: f32,
}

// Below this transmittance a ray stops marching and the cloud counts as opaque (what lies behind adds
// less than it).
const CLOUD_EARLY_EXIT: f32 = 0.01;
// A distance standing for "no surface" (the sky), metres.
const CLOUD_FAR: f32 = 1e7;

// Normalised device coordinates of full-resolution pixel position `pixel` (programs that bind `frame`).
fn cloud_ndc(pixel: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(pixel.x * frame.inv_viewport.x * 2.0 - 1.0, 1.0 - pixel.y * frame.inv_viewport.y * 2.0);
}

// The camera-relative unit direction through `ndc`.
fn cloud_view_direction(ndc: vec2<f32>) -> vec3<f32> {
    let near = frame.world_from_clip * vec4<f32>(ndc, 1.0, 1.0);
    return normalize(near.xyz / near.w);
}
