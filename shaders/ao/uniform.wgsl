// The ambient occlusion's parameters (runtime/src/ao/shader.rs `Gtao`).

struct Gtao {
    /// The frame's size, pixels.
    size: vec2<u32>,
    /// Slices (screen directions) per pixel, and samples along each of a slice's two sides.
    slices: u32,
    steps: u32,
    /// Metres around a surface within which others occlude it.
    radius_m: f32,
    /// Share of the radius over which an occluder's weight fades to zero at the radius.
    fade: f32,
    /// Most pixels one side of a slice reaches.
    max_pixels: f32,
    /// This frame's turn of the slices, in steps of the 4x4 pattern (0 to 1; 0 without the
    /// temporal filter, which turns them every frame).
    rotation: f32,
}

/// An occluder's weight at `distance` metres: 1 up to where the fade starts, 0 from the radius.
fn ao_falloff(distance: f32) -> f32 {
    let start = gtao.radius_m * (1.0 - gtao.fade);
    if distance <= start {
        return 1.0;
    }
    return clamp((gtao.radius_m - distance) / max(gtao.radius_m - start, 1e-6), 0.0, 1.0);
}

/// The 4x4 interleaved (Bayer) pattern at `pixel`, sixteen values in [0, 1): turns the slices and
/// offsets the samples; the filter's window (ao/filter.wgsl) weighs each of them alike.
fn ao_pattern(pixel: vec2<i32>) -> f32 {
    let bayer = array<u32, 16>(0u, 8u, 2u, 10u, 12u, 4u, 14u, 6u, 3u, 11u, 1u, 9u, 15u, 7u, 13u, 5u);
    return (f32(bayer[u32(pixel.x & 3) + 4u * u32(pixel.y & 3)]) + 0.5) / 16.0;
}

/// The camera-relative position drawn at `pixel` (w = 1), or w = 0 where nothing is (the sky, or
/// off the frame).
fn ao_surface(pixel: vec2<i32>) -> vec4<f32> {
    if any(pixel < vec2<i32>(0)) || any(pixel >= vec2<i32>(gtao.size)) {
        return vec4<f32>(0.0);
    }
    let depth = textureLoad(gbuffer_depth, pixel, 0);
    if depth <= 0.0 {
        return vec4<f32>(0.0);
    }
    return vec4<f32>(frame_position(vec2<f32>(pixel) + 0.5, depth), 1.0);
}
