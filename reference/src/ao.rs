//! Ambient occlusion ray-traced over a scene's triangles in f64: what screen-space ambient occlusion
//! (the runtime's GTAO, `runtime::ao`) estimates from a depth buffer, computed from the geometry
//! itself. At a surface point, cosine-distributed rays find the nearest triangle (every one tested);
//! a hit at distance `d` occludes by `falloff(d)`, 1 up to where the fade starts and falling linearly
//! to 0 at the radius (the obscurance of Zhukov et al. 1998 with a linear fade, which is what the
//! runtime's horizon search weighs its samples by). The visibility is one minus the mean occlusion:
//! the cosine-weighted share of the hemisphere open within the radius.
//!
//! It shares with the GPU the triangles, the radius and the fade; none of the depth buffer's
//! shortcuts (only what the camera sees, a height field with nothing behind it, a few slices and
//! steps, the spatial filter).

use glam::DVec3;

use crate::bounce::{Triangle, orthonormal};

/// How far a ray starts off the surface it leaves, metres.
const OFFSET_M: f64 = 1e-5;

/// The occlusion of a hit at distance `d`: 1 up to `radius * (1 - fade)`, then linearly to 0 at
/// `radius` (`fade` is the share of the radius faded over, 0 to 1).
pub fn falloff(d: f64, radius: f64, fade: f64) -> f64 {
    let start = radius * (1.0 - fade.clamp(0.0, 1.0));
    if d <= start {
        1.0
    } else if d >= radius {
        0.0
    } else {
        (radius - d) / (radius - start)
    }
}

/// The visibility at `x` (unit normal `n`) within `radius` over `triangles`: `samples` (rounded down
/// to a square) stratified cosine-distributed rays, and the estimate's standard error.
pub fn visibility(
    triangles: &[Triangle],
    x: DVec3,
    n: DVec3,
    radius: f64,
    fade: f64,
    samples: u32,
    seed: u64,
) -> (f64, f64) {
    let side = (f64::from(samples).sqrt() as u32).max(1);
    let mut rng = fastrand::Rng::with_seed(seed);
    let (t, b) = orthonormal(n);
    let origin = x + n * OFFSET_M;
    let (mut sum, mut sum_sq) = (0.0, 0.0);
    for i in 0..side {
        for j in 0..side {
            let u1 = (f64::from(i) + rng.f64()) / f64::from(side);
            let u2 = (f64::from(j) + rng.f64()) / f64::from(side);
            let (r, phi) = (u1.sqrt(), std::f64::consts::TAU * u2);
            let dir = t * (r * phi.cos()) + b * (r * phi.sin()) + n * (1.0 - u1).max(0.0).sqrt();
            let nearest = triangles
                .iter()
                .filter_map(|tri| tri.hit(origin, dir))
                .fold(f64::INFINITY, f64::min);
            let occlusion = falloff(nearest, radius, fade);
            sum += occlusion;
            sum_sq += occlusion * occlusion;
        }
    }
    let count = f64::from(side * side);
    let mean = sum / count;
    let variance = (sum_sq / count - mean * mean).max(0.0);
    (1.0 - mean, (variance / count).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> [Triangle; 2] {
        [
            Triangle::new(a, b, c, DVec3::ONE),
            Triangle::new(a, c, d, DVec3::ONE),
        ]
    }

    #[test]
    fn open_ground_is_fully_visible_and_a_crease_is_half_hidden() {
        // A floor (y = 0) and a wall (x = 0) both 100 m a side.
        let floor = quad(
            DVec3::new(-50.0, 0.0, -50.0),
            DVec3::new(50.0, 0.0, -50.0),
            DVec3::new(50.0, 0.0, 50.0),
            DVec3::new(-50.0, 0.0, 50.0),
        );
        let wall = quad(
            DVec3::new(0.0, 0.0, -50.0),
            DVec3::new(0.0, 50.0, -50.0),
            DVec3::new(0.0, 50.0, 50.0),
            DVec3::new(0.0, 0.0, 50.0),
        );
        let scene = [floor, wall].concat();
        let far = visibility(
            &scene,
            DVec3::new(10.0, 0.0, 0.0),
            DVec3::Y,
            1.0,
            0.0,
            1024,
            1,
        );
        assert_eq!(far.0, 1.0);
        // In the corner, without a fade and a radius past the scene: a wall through the point hides
        // the half of the hemisphere beyond it, which holds half the cosine-weighted directions.
        let (v, e) = visibility(
            &scene,
            DVec3::new(1e-4, 0.0, 0.0),
            DVec3::Y,
            1e3,
            0.0,
            4096,
            2,
        );
        assert!((v - 0.5).abs() < 3.0 * e + 1e-3, "{v} +- {e}");
        // At distance h from the wall with radius r: fully open beyond r.
        let near = visibility(
            &scene,
            DVec3::new(0.5, 0.0, 0.0),
            DVec3::Y,
            0.4,
            0.0,
            256,
            3,
        );
        assert_eq!(near.0, 1.0);
    }

    #[test]
    fn the_fade_falls_linearly_to_the_radius() {
        assert_eq!(falloff(0.5, 1.0, 0.4), 1.0);
        assert!((falloff(0.8, 1.0, 0.4) - 0.5).abs() < 1e-12);
        assert_eq!(falloff(1.0, 1.0, 0.4), 0.0);
        assert_eq!(falloff(f64::INFINITY, 1.0, 0.4), 0.0);
        assert_eq!(falloff(0.99, 1.0, 0.0), 1.0);
    }
}
