//! Measuring the terrain as drawn against its full-resolution surface (for tests and the report).
//!
//! The reference is the surface bake's errors are taken against: every sample a vertex, each quad split
//! along its (i, j)-(i+1, j+1) diagonal. A pixel's screen-space geometric error is how far apart, in
//! pixels, the drawn point under it and the reference point straight above or below it land on the
//! screen.

use glam::{DMat4, DVec3, DVec4};

use super::Placement;
use crate::camera::Camera;

/// The full-resolution surface of a placed height map.
pub struct Reference<'a> {
    pub placement: &'a Placement,
    /// Row-major `width x height` samples.
    pub samples: &'a [u16],
}

impl Reference<'_> {
    fn sample(&self, i: i64, j: i64) -> f64 {
        let (w, h) = self.placement.size;
        let i = i.clamp(0, i64::from(w) - 1) as usize;
        let j = j.clamp(0, i64::from(h) - 1) as usize;
        let raw = f64::from(self.samples[j * w as usize + i]);
        f64::from(self.placement.height_offset_m) + f64::from(self.placement.height_scale_m) * raw
    }

    /// Height (metres) of the surface at world `x`, `z` (clamped to the map).
    pub fn height(&self, x: f64, z: f64) -> f64 {
        let p = self.placement;
        let (w, h) = p.size;
        let fx = ((x - p.origin_m.0) / p.spacing_m).clamp(0.0, f64::from(w - 1));
        let fz = ((z - p.origin_m.1) / p.spacing_m).clamp(0.0, f64::from(h - 1));
        let (i, j) = (
            (fx.floor() as i64).min(i64::from(w) - 2).max(0),
            (fz.floor() as i64).min(i64::from(h) - 2).max(0),
        );
        let (u, v) = (fx - i as f64, fz - j as f64);
        let a = self.sample(i, j);
        let b = self.sample(i + 1, j);
        let c = self.sample(i, j + 1);
        let d = self.sample(i + 1, j + 1);
        match u >= v {
            true => a + u * (b - a) + v * (d - b),
            false => a + v * (c - a) + u * (d - c),
        }
    }

    /// The highest point of the surface within `radius` metres (a square) of world (`x`, `z`), on a
    /// 41 x 41 grid of probes.
    pub fn highest_near(&self, (x, z): (f64, f64), radius: f64) -> f64 {
        let mut top = f64::MIN;
        for k in 0..=40 {
            for l in 0..=40 {
                let (dx, dz) = (
                    (f64::from(k) / 20.0 - 1.0) * radius,
                    (f64::from(l) / 20.0 - 1.0) * radius,
                );
                top = top.max(self.height(x + dx, z + dz));
            }
        }
        top
    }

    /// A camera `above` metres over the highest point within 3 km of (`x`, `z`), looking along `yaw`
    /// and `pitch` (degrees).
    pub fn camera_over(&self, at: (f64, f64), above: f64, yaw: f32, pitch: f32) -> Camera {
        Camera {
            position: glam::DVec3::new(at.0, self.highest_near(at, 3000.0) + above, at.1),
            yaw,
            pitch,
            ..Camera::default()
        }
    }

    /// World x and z extents (lowest, highest) of the map.
    pub fn extent(&self) -> ([f64; 2], [f64; 2]) {
        let p = self.placement;
        let far = |origin: f64, n: u32| origin + f64::from(n - 1) * p.spacing_m;
        (
            [p.origin_m.0, p.origin_m.1],
            [far(p.origin_m.0, p.size.0), far(p.origin_m.1, p.size.1)],
        )
    }
}

/// Per drawn pixel of a frame's depth (reversed Z, 0 where empty, row-major `size`), the screen-space
/// geometric error in pixels; pixels off the map or empty are left out.
pub fn screen_errors(
    depth: &[f32],
    size: (u32, u32),
    camera: &Camera,
    reference: &Reference<'_>,
) -> Vec<f32> {
    let clip_from_world: DMat4 = camera
        .clip_from_world(size.0 as f32 / size.1 as f32)
        .as_dmat4();
    let world_from_clip = clip_from_world.inverse();
    let (lo, hi) = reference.extent();
    let to_pixel = |p: DVec3| {
        let clip = clip_from_world * p.extend(1.0);
        let ndc = clip.truncate() / clip.w;
        glam::DVec2::new(
            (ndc.x + 1.0) * 0.5 * f64::from(size.0),
            (1.0 - ndc.y) * 0.5 * f64::from(size.1),
        )
    };
    let mut out = Vec::new();
    for y in 0..size.1 {
        for x in 0..size.0 {
            let d = depth[(y * size.0 + x) as usize];
            if d <= 0.0 {
                continue;
            }
            let ndc = DVec4::new(
                (f64::from(x) + 0.5) / f64::from(size.0) * 2.0 - 1.0,
                1.0 - (f64::from(y) + 0.5) / f64::from(size.1) * 2.0,
                f64::from(d),
                1.0,
            );
            let p = world_from_clip * ndc;
            let relative = p.truncate() / p.w;
            let world = relative + camera.position;
            if world.x < lo[0] || world.z < lo[1] || world.x > hi[0] || world.z > hi[1] {
                continue;
            }
            let reference_y = reference.height(world.x, world.z) - camera.position.y;
            let on_reference = DVec3::new(relative.x, reference_y, relative.z);
            out.push(to_pixel(relative).distance(to_pixel(on_reference)) as f32);
        }
    }
    out
}

/// The `q` quantile (0..=1) of `values` (0 when empty).
pub fn quantile(values: &[f32], q: f64) -> f32 {
    if values.is_empty() {
        return 0.0;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f32::total_cmp);
    sorted[((sorted.len() - 1) as f64 * q.clamp(0.0, 1.0)).round() as usize]
}
