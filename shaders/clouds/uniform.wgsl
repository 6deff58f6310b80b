// The cloud layer's per-frame uniform (runtime/src/frame_data.rs `Clouds`), and the constants and pixel
// helpers every cloud program shares.

struct Clouds {
    // Bottom and top of the layer above the ground (m), the planet's radius (m), the camera's
    // altitude (m).
    layer: vec4<f32>,
    // Coverage, cloud type, extinction of density 1 (1/m), single-scattering albedo.
    medium: vec4<f32>,
    // Henyey-Greenstein g of the forward and the backward lobe, the forward lobe's weight, the detail's
    // strength.
    phase: vec4<f32>,
    // 1 / metres of a tile of the shape volume, the detail volume and the weather map; the longest
    // path marched through the layer (m).
    scales: vec4<f32>,
    // Where the camera samples the shape volume (xyz, tiles in [0, 1): its world position less the
    // wind's offset); w: length of the light march toward the sun (m).
    shape_origin: vec4<f32>,
    // The same for the detail volume; w: the shortest distance the step growth starts from (m).
    detail_origin: vec4<f32>,
    // The same for the weather map (xy); z: this frame's jitter of the steps in [0, 1); w: the longest
    // step over the shortest along a ray, at most.
    weather_origin: vec4<f32>,
    // Steps of the view march, of the light march, and the low-resolution target's width and height.
    counts: vec4<u32>,
    // Full-resolution pixels per low-resolution pixel along each axis; 1 when the history is valid;
    // the history's longest memory (frames); 1 to jitter the steps per pixel and frame (0: mid-step).
    flags: vec4<u32>,
    // The previous frame's clip space from its camera-relative world space.
    previous_clip_from_world: mat4x4<f32>,
    // This camera's position less the previous one's (m); w unused.
    camera_delta: vec4<f32>,
}

// Below this transmittance a ray stops marching (what lies behind adds less than it).
const CLOUD_EARLY_EXIT: f32 = 0.01;
// A distance standing for "no surface" (the sky), metres.
const CLOUD_FAR: f32 = 1e7;

// Normalised device coordinates of full-resolution pixel position `pixel` (programs that bind `frame`).
fn cloud_ndc(pixel: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(pixel.x * frame.viewport.z * 2.0 - 1.0, 1.0 - pixel.y * frame.viewport.w * 2.0);
}

// The camera-relative unit direction through `ndc`.
fn cloud_view_direction(ndc: vec2<f32>) -> vec3<f32> {
    let near = frame.world_from_clip * vec4<f32>(ndc, 1.0, 1.0);
    return normalize(near.xyz / near.w);
}
