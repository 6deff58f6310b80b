//! One bounce of sunlight by path tracing in f64 over a scene's own triangles: what the reflective
//! shadow map approximates, computed without any of its parts. No map, no texel flux, no distance
//! clamp: at a receiver, cosine-distributed rays find the nearest surface (every triangle tested), and
//! that surface sends back what it reflects of the sun (Lambertian, its albedo) where the sun reaches
//! it (a shadow ray, every triangle tested). So both legs have visibility, which the map's gather has
//! on neither.
//!
//! It shares with the GPU the scene (its triangles, albedos, the sun's direction and illuminance) and
//! the Lambertian model of the surfaces; it is Monte Carlo, so each estimate comes with its standard
//! error.

use glam::DVec3;

/// A triangle and the diffuse albedo of its surface; both faces reflect.
#[derive(Clone, Copy, Debug)]
pub struct Triangle {
    a: DVec3,
    e1: DVec3,
    e2: DVec3,
    /// Unit geometric normal (from the winding; flipped toward whoever looks at it).
    normal: DVec3,
    albedo: DVec3,
}

impl Triangle {
    pub fn new(a: DVec3, b: DVec3, c: DVec3, albedo: DVec3) -> Self {
        let (e1, e2) = (b - a, c - a);
        Triangle {
            a,
            e1,
            e2,
            normal: e1.cross(e2).normalize_or_zero(),
            albedo,
        }
    }

    /// Where along `dir` from `origin` the ray meets the triangle (Moller-Trumbore), if it does.
    pub fn hit(&self, origin: DVec3, dir: DVec3) -> Option<f64> {
        let p = dir.cross(self.e2);
        let det = self.e1.dot(p);
        if det.abs() < 1e-14 {
            return None;
        }
        let inv = 1.0 / det;
        let s = origin - self.a;
        let u = s.dot(p) * inv;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let q = s.cross(self.e1);
        let v = dir.dot(q) * inv;
        if v < 0.0 || u + v > 1.0 {
            return None;
        }
        let t = self.e2.dot(q) * inv;
        (t > 0.0).then_some(t)
    }
}

/// The scene: its triangles under a directional sun.
#[derive(Clone, Debug)]
pub struct Scene {
    pub triangles: Vec<Triangle>,
    /// Unit vector toward the sun.
    pub to_sun: DVec3,
    /// The sun's illuminance on a surface facing it, lux per channel.
    pub sun_illuminance: DVec3,
}

/// How far a ray starts off the surface it leaves, metres.
const OFFSET_M: f64 = 1e-5;

impl Scene {
    /// The nearest triangle along the ray and the distance to it.
    fn nearest(&self, origin: DVec3, dir: DVec3) -> Option<(f64, &Triangle)> {
        self.triangles
            .iter()
            .filter_map(|t| t.hit(origin, dir).map(|d| (d, t)))
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    fn blocked(&self, origin: DVec3, dir: DVec3) -> bool {
        self.triangles.iter().any(|t| t.hit(origin, dir).is_some())
    }

    /// The radiance leaving the surface the ray from `x` along `dir` meets first, toward `x`: its
    /// albedo over pi times the sun's irradiance on it (zero in its shadow).
    fn first_bounce(&self, x: DVec3, dir: DVec3) -> DVec3 {
        let Some((t, triangle)) = self.nearest(x, dir) else {
            return DVec3::ZERO;
        };
        let y = x + dir * t;
        let facing = match triangle.normal.dot(dir) > 0.0 {
            true => -triangle.normal,
            false => triangle.normal,
        };
        let cos_sun = facing.dot(self.to_sun);
        if cos_sun <= 0.0 || self.blocked(y + facing * OFFSET_M, self.to_sun) {
            return DVec3::ZERO;
        }
        triangle.albedo / std::f64::consts::PI * self.sun_illuminance * cos_sun
    }

    /// The irradiance at `x` (unit normal `n`) of light that came from the sun and was reflected once,
    /// from `samples` (rounded down to a square) stratified cosine-distributed rays, and the
    /// estimate's standard error, per channel.
    pub fn one_bounce(&self, x: DVec3, n: DVec3, samples: u32, seed: u64) -> (DVec3, DVec3) {
        let side = (f64::from(samples).sqrt() as u32).max(1);
        let mut rng = fastrand::Rng::with_seed(seed);
        let (t, b) = orthonormal(n);
        let origin = x + n * OFFSET_M;
        let (mut sum, mut sum_sq) = (DVec3::ZERO, DVec3::ZERO);
        for i in 0..side {
            for j in 0..side {
                let u1 = (f64::from(i) + rng.f64()) / f64::from(side);
                let u2 = (f64::from(j) + rng.f64()) / f64::from(side);
                let (r, phi) = (u1.sqrt(), std::f64::consts::TAU * u2);
                let dir =
                    t * (r * phi.cos()) + b * (r * phi.sin()) + n * (1.0 - u1).max(0.0).sqrt();
                // Cosine-distributed: E = pi times the mean radiance.
                let value = self.first_bounce(origin, dir) * std::f64::consts::PI;
                sum += value;
                sum_sq += value * value;
            }
        }
        let count = f64::from(side * side);
        let mean = sum / count;
        let variance = (sum_sq / count - mean * mean).max(DVec3::ZERO);
        // Stratified samples: the plain estimate's error is an upper bound of theirs.
        (mean, (variance / count).map(f64::sqrt))
    }
}

/// The share of a sun disk of `angular_radius` radians around unit `to_sun` seen from `point` past
/// `triangles` (each ray tested against every one): `samples` (rounded down to a square) stratified
/// directions uniform over the disk's solid angle. The ray-traced reference for soft shadows: exact
/// geometry, none of a shadow map's depth, filter or blocker search.
pub fn visible_fraction(
    triangles: &[Triangle],
    point: DVec3,
    to_sun: DVec3,
    angular_radius: f64,
    samples: u32,
) -> f64 {
    let side = (f64::from(samples).sqrt() as u32).max(1);
    let (t, b) = orthonormal(to_sun);
    let cos_max = angular_radius.cos();
    let mut seen = 0u32;
    for i in 0..side {
        for j in 0..side {
            // Uniform over the cap's solid angle: cos theta uniform in [cos_max, 1].
            let u1 = (f64::from(i) + 0.5) / f64::from(side);
            let u2 = (f64::from(j) + 0.5) / f64::from(side);
            let cos_theta = 1.0 - u1 * (1.0 - cos_max);
            let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
            let phi = std::f64::consts::TAU * u2;
            let dir =
                t * (sin_theta * phi.cos()) + b * (sin_theta * phi.sin()) + to_sun * cos_theta;
            seen += u32::from(!triangles.iter().any(|tri| tri.hit(point, dir).is_some()));
        }
    }
    f64::from(seen) / f64::from(side * side)
}

/// Two unit vectors perpendicular to unit `n` and to each other.
pub fn orthonormal(n: DVec3) -> (DVec3, DVec3) {
    let helper = if n.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let t = n.cross(helper).normalize();
    (t, n.cross(t))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles making the square [x0, x1] x [z0, z1] at height `y`.
    fn square(x: [f64; 2], y: f64, z: [f64; 2], albedo: f64) -> [Triangle; 2] {
        let p = |a: f64, b: f64| DVec3::new(a, y, b);
        let albedo = DVec3::splat(albedo);
        [
            Triangle::new(p(x[0], z[0]), p(x[1], z[0]), p(x[1], z[1]), albedo),
            Triangle::new(p(x[0], z[0]), p(x[1], z[1]), p(x[0], z[1]), albedo),
        ]
    }

    #[test]
    fn a_huge_lit_ceiling_sends_down_its_albedo_times_the_sun() {
        // A thin ceiling lit from above cannot light the floor (the sun is blocked by it); lit from
        // below, by a sun under the horizon seen only by the ceiling's underside, a point under an
        // infinite ceiling receives albedo times the sun's irradiance on it (the ceiling's radiosity,
        // whole hemisphere, view factor 1).
        let ceiling = square([-1e4, 1e4], 1.0, [-1e4, 1e4], 0.5);
        let to_sun = DVec3::new(0.0, -1.0, 0.0);
        let scene = Scene {
            triangles: ceiling.to_vec(),
            to_sun,
            sun_illuminance: DVec3::splat(1000.0),
        };
        let (e, error) = scene.one_bounce(DVec3::ZERO, DVec3::Y, 1024, 7);
        assert!((e.x - 500.0).abs() < 1.0, "{e} +- {error}");
    }

    #[test]
    fn a_half_plane_hides_half_the_disk_under_its_edge() {
        // A blocker over x < 0 at 1 m: straight under its edge half the disk is seen, far out all.
        let blocker = square([-1e3, 0.0], 1.0, [-1e3, 1e3], 0.5);
        let a = 2f64.to_radians();
        let f = |x: f64| visible_fraction(&blocker, DVec3::new(x, 0.0, 0.0), DVec3::Y, a, 4096);
        assert!((f(0.0) - 0.5).abs() < 0.02, "{}", f(0.0));
        assert_eq!(f(0.1), 1.0);
        assert_eq!(f(-0.1), 0.0);
    }

    #[test]
    fn a_blocker_between_the_surfaces_takes_the_bounce_away() {
        let ceiling = square([-1e4, 1e4], 2.0, [-1e4, 1e4], 0.5);
        let blocker = square([-1e3, 1e3], 1.0, [-1e3, 1e3], 0.0);
        let scene = Scene {
            triangles: [ceiling, blocker].concat(),
            to_sun: DVec3::new(0.0, -1.0, 0.0),
            sun_illuminance: DVec3::splat(1000.0),
        };
        let (e, _) = scene.one_bounce(DVec3::ZERO, DVec3::Y, 256, 7);
        // The blocker is black, in the ceiling's light and hides nearly all of it.
        assert!(e.x < 1.0, "{e}");
    }
}
