//! Cascaded shadow maps for the sun: where the cascades split the view, and each cascade's
//! light-space projection.
//!
//! Each cascade covers one slice of the view frustum with the smallest sphere around the slice, whose
//! radius depends only on the field of view, the aspect and the split depths: turning the camera
//! neither grows nor shrinks a cascade, so its texels keep their world size. The sphere's centre is
//! snapped to whole texels of a grid fixed in the world (in f64, absolute coordinates, since rendering
//! is camera-relative), so moving the camera by less than a texel moves no texel of the map, and shadow
//! edges do not shimmer. Light clip space: x and y in [-1, 1] across the sphere, reversed depth like
//! every map here: 1 nearest the sun (`caster_margin` beyond the sphere) and 0 at its far side.

use glam::{DVec3, Mat4, Vec3};

use crate::Camera;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CascadeSettings {
    /// Cascades (1 to 8).
    pub count: u32,
    /// The practical split scheme's blend, 0 (uniform) to 1 (logarithmic).
    pub lambda: f32,
    /// View depth where the last cascade, and the sun's shadows, end, metres.
    pub max_distance: f32,
    /// Texels across each cascade's map.
    pub resolution: u32,
    /// Fraction of each cascade's depth range, at its far end, blended into the next.
    pub blend: f32,
    /// How far toward the sun beyond a cascade's sphere casters are kept, metres (a tower outside
    /// the view still shadows it).
    pub caster_margin: f32,
    /// View depth a small first cascade ends at, metres (0: none): its texels, a millimetre or so,
    /// resolve the sun's own penumbrae (a few millimetres wide under a blocker half a metre up) near
    /// the camera. The other `count - 1` cascades split the rest as the practical scheme splits the
    /// whole range into `count - 1`, so they keep their texels whether it is there or not.
    pub contact_depth: f32,
}

impl Default for CascadeSettings {
    fn default() -> Self {
        CascadeSettings {
            count: 5,
            lambda: 0.8,
            max_distance: 300.0,
            resolution: 2048,
            blend: 0.1,
            caster_margin: 200.0,
            contact_depth: 0.5,
        }
    }
}

/// One cascade of a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cascade {
    /// Light clip space from camera-relative world space.
    pub clip_from_world: Mat4,
    /// The view depths of the slice it covers, metres.
    pub near: f32,
    pub far: f32,
    /// World size of one texel of its map, metres.
    pub texel_size: f32,
    /// The map's width (and height), metres.
    pub width: f32,
    /// The map's depth range along the sun, metres.
    pub depth_range: f32,
}

/// The `count + 1` split depths from `near` to `far` by the practical scheme (Zhang et al. 2006):
/// `lambda` of the logarithmic split plus `1 - lambda` of the uniform one.
pub fn split_distances(near: f32, far: f32, count: u32, lambda: f32) -> Vec<f32> {
    let count = count.max(1);
    let lambda = lambda.clamp(0.0, 1.0);
    let near = near.max(1e-4);
    let far = far.max(near * 1.001);
    (0..=count)
        .map(|i| {
            let t = i as f32 / count as f32;
            let logarithmic = near * (far / near).powf(t);
            let uniform = near + (far - near) * t;
            lambda * logarithmic + (1.0 - lambda) * uniform
        })
        .collect()
}

/// The split depths of `settings` from view depth `near`: a contact cascade to `contact_depth` (where
/// it ends before the practical scheme's first split), then the practical scheme's `count - 1`.
pub fn cascade_splits(near: f32, settings: &CascadeSettings) -> Vec<f32> {
    let count = settings.count.clamp(1, 8);
    let contact = settings.contact_depth;
    if count > 1 && contact > near {
        let rest = split_distances(near, settings.max_distance, count - 1, settings.lambda);
        if rest[1] > contact {
            let mut splits = vec![rest[0], contact];
            splits.extend_from_slice(&rest[1..]);
            return splits;
        }
    }
    split_distances(near, settings.max_distance, count, settings.lambda)
}

/// The smallest sphere around the frustum slice between view depths `d0` and `d1` whose corners lie
/// `k * depth` from the view axis: (its centre's view depth, its radius).
fn slice_sphere(d0: f64, d1: f64, k: f64) -> (f64, f64) {
    let (a, b) = (d0 * k, d1 * k);
    // Equidistant from the near and far corners, unless the far corners alone set the sphere.
    let z = ((d1 * d1 + b * b - d0 * d0 - a * a) / (2.0 * (d1 - d0))).clamp(d0, d1);
    let radius = ((z - d0).powi(2) + a * a)
        .sqrt()
        .max(((d1 - z).powi(2) + b * b).sqrt());
    (z, radius)
}

/// A right-handed basis looking along `forward` (unit): (right, up). The sun straight overhead or
/// below has no up of its own; +Z stands in.
fn light_basis(forward: DVec3) -> (DVec3, DVec3) {
    let reference = if forward.y.abs() > 0.99 {
        DVec3::Z
    } else {
        DVec3::Y
    };
    let right = forward.cross(reference).normalize();
    (right, right.cross(forward))
}

/// The cascades of a frame seen by `camera` (view aspect `aspect`) under a sun toward `to_sun`.
pub fn fit_cascades(
    camera: &Camera,
    aspect: f32,
    to_sun: Vec3,
    settings: &CascadeSettings,
) -> Vec<Cascade> {
    let to_sun = to_sun.as_dvec3().try_normalize().unwrap_or(DVec3::Y);
    let half_fov = (f64::from(camera.fov_y).to_radians() * 0.5).tan();
    // Distance of a slice corner from the view axis per metre of depth.
    let k = half_fov * (1.0 + f64::from(aspect).powi(2)).sqrt();
    let view_axis = camera.forward().as_dvec3();
    let resolution = f64::from(settings.resolution.max(1));
    let splits = cascade_splits(camera.near, settings);
    splits
        .windows(2)
        .map(|w| {
            let (z, radius) = slice_sphere(f64::from(w[0]), f64::from(w[1]), k);
            let view = SunView::around(
                camera.position,
                camera.position + view_axis * z,
                radius,
                resolution,
                to_sun,
                f64::from(settings.caster_margin),
            );
            Cascade {
                clip_from_world: view.clip_from_world,
                near: w[0],
                far: w[1],
                texel_size: view.texel as f32,
                width: 2.0 * radius as f32,
                depth_range: view.depth_range as f32,
            }
        })
        .collect()
}

/// An orthographic view along the sun over a sphere, as the cascades and the reflective shadow map
/// have it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SunView {
    /// Light clip space from camera-relative world space (reversed depth: 1 toward the sun).
    pub clip_from_world: Mat4,
    /// World size of one texel, metres.
    pub texel: f64,
    /// Depth range along the sun, metres.
    pub depth_range: f64,
}

impl SunView {
    /// The view of a map `resolution` texels across over the sphere of `radius` around absolute
    /// `centre`, for a camera at absolute `camera`, under a sun toward unit `to_sun`, reaching
    /// `caster_margin` metres beyond the sphere toward the sun. The centre snaps to whole texels of a
    /// grid fixed in the world.
    pub fn around(
        camera: DVec3,
        centre: DVec3,
        radius: f64,
        resolution: f64,
        to_sun: DVec3,
        caster_margin: f64,
    ) -> Self {
        let forward = -to_sun;
        let (right, up) = light_basis(forward);
        let texel = 2.0 * radius / resolution;
        // Snap the centre, in absolute coordinates, to whole texels across the light's view.
        let snap = |axis: DVec3| {
            let along = centre.dot(axis);
            ((along / texel).round() * texel - along) * axis
        };
        let snapped = centre + snap(right) + snap(up) - camera;
        let margin = caster_margin.max(0.0);
        let depth = 2.0 * radius + margin;
        let eye = snapped + to_sun * (radius + margin);
        let view = Mat4::look_to_rh(eye.as_vec3(), forward.as_vec3(), up.as_vec3());
        let r = radius as f32;
        // Near and far swapped: depth 1 at the eye (toward the sun), 0 at the far side.
        let projection = Mat4::orthographic_rh(-r, r, -r, r, depth as f32, 0.0);
        SunView {
            clip_from_world: projection * view,
            texel,
            depth_range: depth,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> Camera {
        Camera {
            position: DVec3::new(1234.5, 20.0, -5678.25),
            yaw: 30.0,
            pitch: -10.0,
            ..Camera::default()
        }
    }

    fn sun(elevation_deg: f32, azimuth_deg: f32) -> Vec3 {
        let (e, a) = (elevation_deg.to_radians(), azimuth_deg.to_radians());
        Vec3::new(-a.sin() * e.cos(), e.sin(), -a.cos() * e.cos())
    }

    #[test]
    fn splits_run_from_near_to_far_between_uniform_and_logarithmic() {
        let uniform = split_distances(1.0, 100.0, 4, 0.0);
        let logarithmic = split_distances(1.0, 100.0, 4, 1.0);
        let practical = split_distances(1.0, 100.0, 4, 0.5);
        for (i, expected) in [1.0, 25.75, 50.5, 75.25, 100.0].iter().enumerate() {
            assert!((uniform[i] - expected).abs() < 1e-3, "{uniform:?}");
        }
        for (i, expected) in [1.0, 3.1623, 10.0, 31.623, 100.0].iter().enumerate() {
            assert!((logarithmic[i] - expected).abs() < 1e-2, "{logarithmic:?}");
        }
        for i in 0..5 {
            let mid = 0.5 * (uniform[i] + logarithmic[i]);
            assert!((practical[i] - mid).abs() < 1e-3);
            if i > 0 {
                assert!(practical[i] > practical[i - 1]);
            }
        }
    }

    #[test]
    fn a_contact_cascade_leaves_the_others_as_they_were() {
        let settings = CascadeSettings::default();
        let with = cascade_splits(0.05, &settings);
        let without = split_distances(0.05, 300.0, settings.count - 1, settings.lambda);
        assert_eq!(with.len(), without.len() + 1);
        assert!((with[0] - 0.05).abs() < 1e-6 && with[1] == 0.5, "{with:?}");
        assert_eq!(with[2..], without[1..]);
        // No contact cascade where the practical split ends sooner, or where it is turned off.
        for other in [
            CascadeSettings {
                max_distance: 1.0,
                ..settings
            },
            CascadeSettings {
                contact_depth: 0.0,
                ..settings
            },
        ] {
            let plain = split_distances(0.05, other.max_distance, 5, 0.8);
            assert_eq!(cascade_splits(0.05, &other), plain);
        }
        // Its texels are fine enough for the sun's penumbra under a blocker half a metre up (about
        // 3 mm from 10% to 90%) to span a few of them.
        let camera = camera();
        let contact = fit_cascades(&camera, 16.0 / 9.0, sun(60.0, 40.0), &settings)[0];
        assert!(contact.texel_size < 0.001, "{} m", contact.texel_size);
    }

    /// The corners of view slice `cascade` in camera-relative world space.
    fn slice_corners(camera: &Camera, aspect: f32, cascade: &Cascade) -> Vec<Vec3> {
        let h = (camera.fov_y.to_radians() * 0.5).tan();
        let mut corners = Vec::new();
        for d in [cascade.near, cascade.far] {
            for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
                let view = Vec3::new(sx * d * h * aspect, sy * d * h, -d);
                corners.push(camera.world_from_view().transform_vector3(view));
            }
        }
        corners
    }

    #[test]
    fn every_slice_lies_inside_its_cascade() {
        let camera = camera();
        for elevation in [90.0, 60.0, 5.0, 0.0, -10.0] {
            let cascades = fit_cascades(
                &camera,
                16.0 / 9.0,
                sun(elevation, 40.0),
                &Default::default(),
            );
            assert_eq!(cascades.len(), 5);
            for cascade in &cascades {
                for corner in slice_corners(&camera, 16.0 / 9.0, cascade) {
                    let clip = cascade.clip_from_world.project_point3(corner);
                    assert!(clip.is_finite(), "sun {elevation}: {clip}");
                    assert!(
                        clip.x.abs() <= 1.0 && clip.y.abs() <= 1.0 && (0.0..=1.0).contains(&clip.z),
                        "sun {elevation}, cascade {:.1}-{:.1}: corner at {clip}",
                        cascade.near,
                        cascade.far
                    );
                }
            }
        }
    }

    /// Where a fixed world point falls on cascade `i`'s map, in texels.
    fn texel_of(camera: &Camera, to_sun: Vec3, point: DVec3, i: usize) -> (f64, f64) {
        let settings = CascadeSettings::default();
        let cascade = fit_cascades(camera, 1.5, to_sun, &settings)[i];
        let clip = cascade
            .clip_from_world
            .as_dmat4()
            .project_point3(point - camera.position);
        let half = f64::from(settings.resolution) / 2.0;
        (clip.x * half, clip.y * half)
    }

    #[test]
    fn sub_texel_camera_moves_and_turns_move_no_texel() {
        let to_sun = sun(35.0, 120.0);
        let start = camera();
        let offset = DVec3::new(3.0, -20.0, -8.0);
        let cascades = fit_cascades(&start, 1.5, to_sun, &Default::default());
        for (i, cascade) in cascades.iter().enumerate() {
            // A point within the cascade's reach (the contact cascade is a metre or so across).
            let reach = offset.length().min(0.25 * f64::from(cascade.width));
            let point = start.position + offset.normalize() * reach;
            let (x0, y0) = texel_of(&start, to_sun, point, i);
            let texel = f64::from(cascade.texel_size);
            for (step, turn) in [(0.3, 0.0), (0.05, 7.0), (0.45, -3.0)] {
                let moved = Camera {
                    position: start.position + DVec3::new(step, -step, 0.5 * step) * texel,
                    yaw: start.yaw + turn,
                    ..start
                };
                let (x1, y1) = texel_of(&moved, to_sun, point, i);
                // The point may land on another texel (the map moved by whole texels) but at the same
                // place within it.
                for (a, b) in [(x0, x1), (y0, y1)] {
                    let phase = (b - a) - (b - a).round();
                    // Within f32's precision of the eye's standoff (the caster margin, 200 m, holds
                    // to about 1e-5 m): a hundredth of the contact cascade's sub-millimetre texels.
                    let tolerance = (2e-3f64).max(1e-5 / texel);
                    assert!(phase.abs() < tolerance, "cascade {i}: {a} -> {b}");
                }
            }
        }
    }

    #[test]
    fn turning_the_camera_keeps_the_texel_size() {
        let to_sun = sun(50.0, 0.0);
        let a = fit_cascades(&camera(), 1.5, to_sun, &Default::default());
        let turned = Camera {
            yaw: 170.0,
            pitch: 60.0,
            ..camera()
        };
        let b = fit_cascades(&turned, 1.5, to_sun, &Default::default());
        for (a, b) in a.iter().zip(&b) {
            assert_eq!(a.texel_size, b.texel_size);
        }
    }

    #[test]
    fn degenerate_suns_give_finite_cascades() {
        for to_sun in [
            Vec3::Y,
            Vec3::NEG_Y,
            sun(0.0, 0.0),
            sun(89.9999, 10.0),
            Vec3::ZERO,
            Vec3::new(0.0, 1e-30, 0.0),
        ] {
            for cascade in fit_cascades(&camera(), 1.0, to_sun, &Default::default()) {
                assert!(
                    cascade.clip_from_world.is_finite() && cascade.texel_size > 0.0,
                    "sun {to_sun}: {cascade:?}"
                );
            }
        }
    }
}
