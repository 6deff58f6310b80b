//! Point and spot lights' shadow views: which lights get maps this frame, and the views of their layers.
//!
//! A point light has six layers, the faces +X, -X, +Y, -Y, +Z, -Z of a cube (the shader picks the face
//! by the major axis of the light-to-receiver vector, as a cube map does); each face's view is widened
//! past 90 degrees so a PCF filter of `margin_texels` at a face's edge still reads that face. A spot
//! light has one perspective view over its outer cone; one wider than [`MAX_SPOT_HALF_ANGLE_DEG`]
//! (the original's data has 90-degree cones) takes a cube instead.

use glam::{DVec3, Mat4, Vec3};

use super::shader::MAX_LOCAL_SHADOW_LAYERS;
use crate::scene::Local;

/// The widest spot cone (outer half-angle, degrees) shadowed with one perspective map.
pub const MAX_SPOT_HALF_ANGLE_DEG: f32 = 60.0;

/// The cube faces in layer order: the direction each looks in, and its up.
const FACES: [(Vec3, Vec3); 6] = [
    (Vec3::X, Vec3::NEG_Y),
    (Vec3::NEG_X, Vec3::NEG_Y),
    (Vec3::Y, Vec3::Z),
    (Vec3::NEG_Y, Vec3::NEG_Z),
    (Vec3::Z, Vec3::NEG_Y),
    (Vec3::NEG_Z, Vec3::NEG_Y),
];

/// Whether `light`'s shadow is a cube of six layers (a point light or a wide spot).
pub fn is_cube(light: &Local) -> bool {
    match light.spot {
        None => true,
        Some((_, cos_outer, _)) => cos_outer < MAX_SPOT_HALF_ANGLE_DEG.to_radians().cos(),
    }
}

fn layers_of(light: &Local) -> u32 {
    if is_cube(light) { 6 } else { 1 }
}

/// The map layers a scene of `lights` needs at most: its casting cubes and spots up to the budget.
pub fn capacity(lights: &[Local], max_cubes: u32, max_spots: u32) -> u32 {
    let casting = lights.iter().filter(|l| l.cast_shadows);
    let cubes = casting.clone().filter(|l| is_cube(l)).count() as u32;
    let spots = casting.filter(|l| !is_cube(l)).count() as u32;
    (6 * cubes.min(max_cubes) + spots.min(max_spots)).min(MAX_LOCAL_SHADOW_LAYERS as u32)
}

/// Which casting lights get maps with the camera at `camera`: the most important first (intensity over
/// squared distance; lights whose range ends `reach` metres short of the camera are skipped), at most
/// `max_cubes` cubes and `max_spots` spots within `capacity` layers. Per light: its first layer and
/// whether it is a cube, or `None`.
pub fn assign(
    lights: &[Local],
    camera: DVec3,
    max_cubes: u32,
    max_spots: u32,
    capacity: u32,
    reach: f32,
) -> Vec<Option<(u32, bool)>> {
    let mut ranked: Vec<(usize, f64)> = lights
        .iter()
        .enumerate()
        .filter(|(_, l)| l.cast_shadows)
        .filter_map(|(i, l)| {
            let distance = l.position.distance(camera);
            (distance <= f64::from(l.range + reach)).then(|| {
                let score = f64::from(l.intensity.max_element()) / distance.powi(2).max(1.0);
                (i, score)
            })
        })
        .collect();
    ranked.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    let mut out = vec![None; lights.len()];
    let (mut cubes, mut spots, mut next) = (0, 0, 0);
    for (i, _) in ranked {
        let cube = is_cube(&lights[i]);
        let (used, limit) = match cube {
            true => (&mut cubes, max_cubes),
            false => (&mut spots, max_spots),
        };
        let layers = layers_of(&lights[i]);
        if *used < limit && next + layers <= capacity {
            *used += 1;
            out[i] = Some((next, cube));
            next += layers;
        }
    }
    out
}

/// tan of the half field of view that puts `margin_texels` of a `resolution`-texel map outside the
/// half-angle whose tangent is `tan_half`.
fn widened(tan_half: f32, resolution: u32, margin_texels: f32) -> f32 {
    let margin = (2.0 * margin_texels / resolution.max(1) as f32).min(0.5);
    tan_half / (1.0 - margin)
}

/// The views of `light`'s layers, the light at camera-relative `relative`: per layer its clip space
/// from camera-relative world space (reversed depth, infinite far plane, near plane `near` metres) and
/// the tangent of its half field of view.
pub fn views(
    light: &Local,
    relative: Vec3,
    resolution: u32,
    margin_texels: f32,
    near: f32,
) -> Vec<(Mat4, f32)> {
    let view = |forward: Vec3, up: Vec3, tan_half: f32| {
        let projection =
            Mat4::perspective_infinite_reverse_rh(2.0 * tan_half.atan(), 1.0, near.max(1e-4));
        (
            projection * Mat4::look_to_rh(relative, forward, up),
            tan_half,
        )
    };
    match (is_cube(light), light.spot) {
        (false, Some((direction, cos_outer, _))) => {
            let forward = direction.try_normalize().unwrap_or(Vec3::NEG_Y);
            let up = if forward.y.abs() > 0.99 {
                Vec3::Z
            } else {
                Vec3::Y
            };
            let half = cos_outer.clamp(-1.0, 1.0).acos();
            vec![view(
                forward,
                up,
                widened(half.tan(), resolution, margin_texels),
            )]
        }
        _ => FACES
            .iter()
            .map(|&(forward, up)| view(forward, up, widened(1.0, resolution, margin_texels)))
            .collect(),
    }
}

/// The cube face the shader reads for a receiver `d` from the light (`shaders/shadows/sample.wgsl`).
pub fn face_of(d: Vec3) -> usize {
    let a = d.abs();
    if a.x >= a.y && a.x >= a.z {
        if d.x > 0.0 { 0 } else { 1 }
    } else if a.y >= a.z {
        if d.y > 0.0 { 2 } else { 3 }
    } else if d.z > 0.0 {
        4
    } else {
        5
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn light(position: DVec3, spot: Option<(Vec3, f32, f32)>, cast_shadows: bool) -> Local {
        Local {
            position,
            intensity: Vec3::splat(60.0),
            range: 30.0,
            spot,
            cast_shadows,
        }
    }

    #[test]
    fn each_direction_lands_inside_its_face_with_room_for_the_filter() {
        let resolution = 512;
        let margin = 3.0;
        let l = light(DVec3::ZERO, None, true);
        let faces = views(&l, Vec3::new(1.0, 2.0, 3.0), resolution, margin, 0.05);
        let mut rng = fastrand::Rng::with_seed(3);
        for _ in 0..2000 {
            let d = Vec3::new(rng.f32() - 0.5, rng.f32() - 0.5, rng.f32() - 0.5).normalize() * 4.0;
            let (clip_from_world, _) = faces[face_of(d)];
            let clip = clip_from_world * (Vec3::new(1.0, 2.0, 3.0) + d).extend(1.0);
            assert!(clip.w > 0.0, "{d}");
            let ndc = clip.truncate() / clip.w;
            let room = 1.0 - ndc.x.abs().max(ndc.y.abs());
            // The filter's margin in NDC is 2 * margin / resolution.
            assert!(
                room >= 2.0 * margin / resolution as f32 - 1e-4,
                "{d}: {ndc}"
            );
            // Reversed depth: near / distance along the face's axis.
            let axis = d.abs().max_element();
            assert!(
                (ndc.z - 0.05 / axis).abs() < 1e-5,
                "{d}: {} vs {}",
                ndc.z,
                0.05 / axis
            );
        }
    }

    #[test]
    fn a_spot_map_covers_its_cone_and_wide_spots_take_a_cube() {
        let cos_outer = 40f32.to_radians().cos();
        let spot = light(DVec3::ZERO, Some((Vec3::NEG_Y, cos_outer, 0.9)), true);
        assert!(!is_cube(&spot));
        let [(clip_from_world, _)] = views(&spot, Vec3::ZERO, 512, 2.0, 0.05)[..] else {
            panic!("one view")
        };
        for k in 0..64 {
            let a = k as f32 / 64.0 * std::f32::consts::TAU;
            let edge = Vec3::new(
                a.cos() * 40f32.to_radians().sin(),
                -cos_outer,
                a.sin() * 40f32.to_radians().sin(),
            );
            let clip = clip_from_world * (edge * 3.0).extend(1.0);
            let ndc = clip.truncate() / clip.w;
            assert!(ndc.x.abs() < 1.0 && ndc.y.abs() < 1.0, "{edge}: {ndc}");
        }
        let wide = light(DVec3::ZERO, Some((Vec3::NEG_Y, 0.0, 0.9)), true);
        assert!(is_cube(&wide));
        assert_eq!(views(&wide, Vec3::ZERO, 512, 2.0, 0.05).len(), 6);
    }

    #[test]
    fn the_budget_keeps_the_nearest_casters() {
        let lights = vec![
            light(DVec3::new(50.0, 0.0, 0.0), None, true),
            light(DVec3::new(2.0, 0.0, 0.0), None, true),
            light(DVec3::new(1.0, 0.0, 0.0), None, false),
            light(
                DVec3::new(5.0, 0.0, 0.0),
                Some((Vec3::NEG_Y, 0.8, 0.9)),
                true,
            ),
            light(DVec3::new(9.0, 0.0, 0.0), None, true),
            light(DVec3::new(900.0, 0.0, 0.0), None, true),
        ];
        assert_eq!(capacity(&lights, 2, 4), 13);
        let out = assign(&lights, DVec3::ZERO, 2, 4, capacity(&lights, 2, 4), 100.0);
        // Nearest cube first, then the spot, then the next cube; the far ones and the non-caster get none.
        assert_eq!(out[1], Some((0, true)));
        assert_eq!(out[3], Some((6, false)));
        assert_eq!(out[4], Some((7, true)));
        assert_eq!((out[0], out[2], out[5]), (None, None, None));
        // With no budget, no light casts.
        assert!(
            assign(&lights, DVec3::ZERO, 0, 0, 0, 100.0)
                .iter()
                .all(Option::is_none)
        );
    }
}
