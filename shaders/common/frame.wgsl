// import common/sh.wgsl
// Per-frame data shared by every pass. Positions are camera-relative world space (world minus the camera
// position, metres): f32 keeps millimetres kilometres away from the origin. Layouts mirror
// runtime/src/frame_data.rs (checked by a test against naga's layout).

struct DirectionalLight {
    /// Unit, world space, pointing towards the light (w unused).
    to_light: vec4<f32>,
    /// Illuminance on a surface facing the light, lux, per RGB channel (w unused).
    illuminance: vec4<f32>,
}

struct Frame {
    /// Clip space from camera-relative world space; reversed Z (near 1, infinity 0).
    clip_from_world: mat4x4<f32>,
    /// The inverse of `clip_from_world`.
    world_from_clip: mat4x4<f32>,
    /// Ambient radiance around the camera as order-2 real spherical harmonics (9 coefficients, nits,
    /// RGB; w unused): the sky's, or a uniform one without a sky.
    ambient: array<vec4<f32>, 9>,
    /// Target size in pixels, and its reciprocal.
    viewport: vec2<f32>,
    inv_viewport: vec2<f32>,
    /// Scale from nits to the values stored in the HDR target (pre-exposure): 1 / (1.2 * 2^EV100).
    exposure: f32,
    directional_count: u32,
    local_count: u32,
    /// Which reflection lobes are shaded: `LOBE_DIFFUSE | LOBE_SPECULAR` normally, one alone for a debug view.
    lobes: u32,
    directional: array<DirectionalLight, 4>,
    /// 1 in the checking mode (common/finite.wgsl counts the non-finite values each clamp meets).
    check_finite: u32,
    /// A test's switch: a clamp's `FINITE_*` index + 1 makes a NaN there (0: none).
    inject_nan: u32,
}

/// Irradiance from the frame's ambient on a surface facing unit `n`, over pi (common/sh.wgsl's
/// `sh_irradiance`): a uniform ambient of L gives L.
fn ambient_irradiance(n: vec3<f32>) -> vec3<f32> {
    return sh_irradiance(frame.ambient, n);
}

/// Camera-relative world position at `pixel` (window coordinates, a pixel's centre at +0.5) of
/// reversed-Z `depth` (above 0: something was drawn there).
fn frame_position(pixel: vec2<f32>, depth: f32) -> vec3<f32> {
    let ndc = vec2<f32>(pixel.x * frame.inv_viewport.x * 2.0 - 1.0, 1.0 - pixel.y * frame.inv_viewport.y * 2.0);
    let p = frame.world_from_clip * vec4<f32>(ndc, depth, 1.0);
    return p.xyz / p.w;
}

struct LocalLight {
    /// Camera-relative world position, metres.
    position: vec3<f32>,
    /// Where its window reaches zero, metres.
    range_m: f32,
    /// Luminous intensity, candela, per RGB channel.
    intensity: vec3<f32>,
    _pad: f32,
    /// Unit direction a spot light's light travels.
    direction: vec3<f32>,
    /// 1 for a spot, 0 for a point light.
    spot: u32,
    /// The spot's cone: cos(outer half-angle) and 1 / (cos(inner) - cos(outer)).
    cos_outer: f32,
    inv_cone_width: f32,
    /// The first shadow-map layer this frame, or -1 when it casts none.
    first_layer: i32,
    /// 1 when its shadow is a cube of six layers (+X, -X, +Y, -Y, +Z, -Z), 0 for one spot map.
    cube: u32,
}


/// Largest value the Rgba16Float HDR target stores (f16 max is 65504): nothing overflows to Inf.
const HDR_MAX: f32 = 64000.0;
