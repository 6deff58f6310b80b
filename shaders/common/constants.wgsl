// Constants and helpers every program shares (`Program::source` puts this file first in each).

const PI: f32 = 3.141592653589793;

/// Interleaved gradient noise (Jimenez 2014) at pixel `p`, in [0, 1): neighbouring pixels differ
/// widely, so a per-pixel rotation or jitter by it leaves fine noise instead of banding.
fn interleaved_gradient_noise(p: vec2<f32>) -> f32 {
    return fract(52.9829189 * fract(dot(p, vec2<f32>(0.06711056, 0.00583715))));
}
