//! What the original project's Unity-exported values mean in our world (right-handed, +Y up, metres).
//!
//! **Axes.** Unity is left-handed with +Y up and +Z forward. Its +X and +Y are ours and its +Z is our -Z,
//! so with `C = diag(1, 1, -1)` a Unity position `p` is `C p` here, a Unity direction `d` is `C d`, and a
//! Unity matrix `M` is `C M C`. `det(C M C) = det(M)`: the conversion never mirrors.
//!
//! **Transforms.** `Transform.rotation` holds Euler angles in degrees that Unity applies Z first, then X,
//! then Y: `R = Ry * Rx * Rz`. Unity composes `M = T * R * S`; the original renderer built `T * S * R`,
//! which differs only when a non-uniform scale meets a rotation. We follow Unity, because the scene files
//! record what the author saw in Unity's editor (e.g. `Stair_Collider_B`, scale (0.007, 0.01, 0.01)).
//!
//! **Models.** Unity's model importers mirror a file's X axis into Unity's left-handed space, so a model
//! file's point `p` is `C M F p` here, with `F = diag(-1, 1, 1)` (see [`object_from_unity_model`]): a
//! half-turn about +Y against the same model baked on its own, which is where Unity showed it (Unity's
//! forward, +Z, is our -Z). An FBX keeps its file's axes and units in Unity: with *Bake Axis Conversion*
//! off (Unity's default) the Z-up-to-Y-up turn and the unit scale sit on the object's Transform, as in
//! the seed scene, where `Garden_KitchenGround`, a ground, is turned 270 degrees about X and scaled
//! 0.01 (its geometry is Z-up centimetres). So bake takes an FBX in a Unity scene raw: file axes and
//! units, and, when one node holds the mesh, that node's own space (Unity makes a file's single root
//! node the object itself, so the Transform already holds the node's transform).
//!
//! **Lights.** `DirectionLight.direction` is the way the light travels, in Unity world space.
//! `SpotLight.cutOff` / `outerCutOff` are whole degrees such as 12 / 120 or 9 / 90: Unity's inner and
//! outer *full* spot angles as its exporter wrote them (an outer value of 120 cannot be a half-angle of
//! a spot), so the half-angles are half of them; missing values take the original renderer's defaults,
//! half-angles 12.5 and 15 degrees. The original attenuated point lights by (constant 1, linear 0,
//! quadratic 0), i.e. not at all, and spots by (1, 0.09, 0.032); light colours carried no intensity.
//! Here colours stay as written and the runtime gives them physical units (see `runtime::settings`:
//! 100 000 lux for a directional light of colour 1, 800 lumens for a point or spot light, inverse-square
//! falloff windowed at 0.05 lux).
//!
//! **Shaders.** Every `MeshRenderer.shader` becomes our one material model, metallic-roughness PBR (see
//! [`shader_notes`]): `pbr` exactly; `pbr_tess`, `pbr_clearcoat`, `pbr_anisotropy` and `pbr_sss` as their
//! base layer, with a warning naming what is left out; `light` (the original's unlit light gizmos) and
//! unknown names as plain PBR with a warning. `drawmode` `triangles` is what we draw; `patches` (the
//! tessellated path) is drawn as triangles; `point` belongs to light gizmos without a mesh.

use glam::{EulerRot, Mat4, Quat, Vec3};

use crate::scene::Transform;

/// `C = diag(1, 1, -1)`: Unity's axes to ours (it is its own inverse).
const FLIP_Z: Vec3 = Vec3::new(1.0, 1.0, -1.0);

/// The original renderer's spot half-angles when a file gives none, degrees.
pub const DEFAULT_SPOT_INNER_HALF_DEG: f32 = 12.5;
pub const DEFAULT_SPOT_OUTER_HALF_DEG: f32 = 15.0;

/// Our `world_from_object` for a Unity `Transform`: `C * T * Ry * Rx * Rz * S * C`.
pub fn world_from_unity(transform: &Transform) -> Mat4 {
    let [rx, ry, rz] = transform.rotation_deg.map(f32::to_radians);
    let rotation = Quat::from_euler(EulerRot::YXZ, ry, rx, rz);
    let unity = Mat4::from_scale_rotation_translation(
        Vec3::from(transform.scale),
        rotation,
        Vec3::from(transform.position),
    );
    let flip = Mat4::from_scale(FLIP_Z);
    flip * unity * flip
}

/// Our object space from a model file's own, for a model that a Unity scene places: Unity's importers
/// (FBX and OBJ, and glTFast and UnityGLTF for glTF) mirror the file's X to reach its left-handed axes,
/// `F = diag(-1, 1, 1)`, so a file point `p` is `C M F p` here, which is `(C M C)(C F) p` with
/// [`world_from_unity`]'s `C M C`. `C F = diag(-1, 1, -1)` is a half-turn about +Y: no mirroring, no
/// rewinding.
pub fn object_from_unity_model() -> Mat4 {
    Mat4::from_scale(Vec3::new(-1.0, 1.0, -1.0))
}

/// A Unity world-space direction as a unit vector here, or `None` if it is zero or not finite.
pub fn direction_from_unity(d: [f32; 3]) -> Option<Vec3> {
    let v = Vec3::from(d) * FLIP_Z;
    (v.is_finite() && v.length_squared() > 0.0).then(|| v.normalize())
}

/// Cosines of a spot's inner and outer half-angles from the file's full angles in degrees (see the
/// module notes); the outer cone is never narrower than the inner one.
pub fn spot_cone(cut_off: Option<f32>, outer_cut_off: Option<f32>) -> (f32, f32) {
    let half_cos = |full: Option<f32>, default_half: f32| {
        full.map_or(default_half, |a| a.clamp(0.0, 180.0) * 0.5)
            .to_radians()
            .cos()
    };
    let cos_inner = half_cos(cut_off, DEFAULT_SPOT_INNER_HALF_DEG);
    let cos_outer = half_cos(outer_cut_off, DEFAULT_SPOT_OUTER_HALF_DEG).min(cos_inner);
    (cos_inner, cos_outer)
}

/// What our material model leaves out of an object's `shader` and `drawmode` (empty for plain `pbr` with
/// triangles, or none given). Only objects that draw a mesh are asked.
pub fn shader_notes(shader: Option<&str>, drawmode: Option<&str>) -> Vec<String> {
    let mut notes = Vec::new();
    let shader_note = match shader.unwrap_or("pbr") {
        "pbr" => None,
        "pbr_tess" => Some("tessellation and displacement are not drawn"),
        "pbr_clearcoat" => Some("the clear-coat layer is not modelled, only the base layer"),
        "pbr_anisotropy" => Some("anisotropic highlights are drawn isotropic"),
        "pbr_sss" => Some("subsurface scattering is not modelled; the surface is opaque"),
        "light" => Some("the unlit light-gizmo shader is drawn as a plain PBR surface"),
        _ => Some("an unknown shader; drawn as plain PBR"),
    };
    if let Some(note) = shader_note {
        notes.push(format!("shader \"{}\": {note}", shader.unwrap_or_default()));
    }
    match drawmode.unwrap_or("triangles") {
        "triangles" => {}
        "patches" => notes.push("drawmode \"patches\": drawn as triangles".into()),
        other => notes.push(format!("drawmode \"{other}\": drawn as triangles")),
    }
    notes
}

#[cfg(test)]
mod tests {
    use super::*;

    fn transform(position: [f32; 3], rotation_deg: [f32; 3], scale: [f32; 3]) -> Transform {
        Transform {
            position,
            rotation_deg,
            scale,
        }
    }

    #[test]
    fn rotation_order_and_handedness() {
        // 90 degrees about Unity's Y turns Unity's +Z (our -Z) to +X.
        let m = world_from_unity(&transform([1.0, 2.0, 3.0], [0.0, 90.0, 0.0], [1.0; 3]));
        assert!((m.transform_vector3(Vec3::NEG_Z) - Vec3::X).length() < 1e-6);
        assert!((m.transform_point3(Vec3::ZERO) - Vec3::new(1.0, 2.0, -3.0)).length() < 1e-6);
        assert!(m.determinant() > 0.0, "no mirroring");
        // Z first, then X: Rx(90) * Rz(90) * X = Rx(90) * Y = Unity +Z, our -Z.
        let v = world_from_unity(&transform([0.0; 3], [90.0, 0.0, 90.0], [1.0; 3]))
            .transform_vector3(Vec3::X);
        assert!((v - Vec3::NEG_Z).length() < 1e-5, "{v}");
        // Scale before rotation (T * R * S).
        let v = world_from_unity(&transform([0.0; 3], [0.0, 0.0, 90.0], [2.0, 1.0, 1.0]))
            .transform_vector3(Vec3::X);
        assert!((v.length() - 2.0).abs() < 1e-5, "{v}");
    }

    #[test]
    fn spot_angles_are_full_cone_angles() {
        let (inner, outer) = spot_cone(Some(12.0), Some(120.0));
        assert!(
            (inner - 6f32.to_radians().cos()).abs() < 1e-6
                && (outer - 60f32.to_radians().cos()).abs() < 1e-6
        );
        let (inner, outer) = spot_cone(None, None);
        assert!(
            (inner - 12.5f32.to_radians().cos()).abs() < 1e-6
                && (outer - 15f32.to_radians().cos()).abs() < 1e-6
        );
        // An outer angle below the inner one is widened to it.
        let (inner, outer) = spot_cone(Some(40.0), Some(10.0));
        assert_eq!(inner, outer);
        assert_eq!(direction_from_unity([0.0; 3]), None);
        assert_eq!(direction_from_unity([0.0, 0.0, 2.0]), Some(Vec3::NEG_Z));
    }

    #[test]
    fn shaders_map_to_pbr_with_notes() {
        assert!(shader_notes(Some("pbr"), Some("triangles")).is_empty());
        assert!(shader_notes(None, None).is_empty());
        let sss = shader_notes(Some("pbr_sss"), Some("patches"));
        assert!(
            sss[0].contains("pbr_sss")
                && sss[0].contains("subsurface")
                && sss[1].contains("patches"),
            "{sss:?}"
        );
        assert!(shader_notes(Some("toon"), None)[0].contains("unknown shader"));
    }

    /// World matrices of real scene objects against values worked out by hand from their JSON: the
    /// non-uniform `Stair_Collider_B`, a door frame turned -90 degrees about Y, and a ground turned 270
    /// degrees about X (an FBX authored Z-up).
    #[test]
    fn seed_objects_land_where_unity_had_them() {
        let settings = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../shared/testdata/seed-scene/asset/objects/settings/"
        );
        let world = |name: &str| {
            let path = std::path::PathBuf::from(format!("{settings}{name}.json"));
            let (object, _) =
                crate::scene::parse_object(&std::fs::read(&path).unwrap(), &path).unwrap();
            world_from_unity(&object.transform)
        };
        let close = |m: Mat4, expected: [[f32; 4]; 4]| {
            let ok = m
                .to_cols_array_2d()
                .iter()
                .flatten()
                .zip(expected.iter().flatten())
                .all(|(a, b)| (a - b).abs() < 1e-5);
            assert!(ok, "{m:?}\nexpected (columns) {expected:?}");
        };
        // position (-13.724, -0.014, -0.277), rotation (2.5e-6, 0, 0), scale (0.0070297, 0.01, 0.01).
        close(
            world("Stair_Collider_B"),
            [
                [0.0070297, 0.0, 0.0, 0.0],
                [0.0, 0.01, 0.0, 0.0],
                [0.0, 0.0, 0.01, 0.0],
                [-13.724, -0.014, 0.277, 1.0],
            ],
        );
        // Unity Ry(-90) takes local +X to Unity +Z (our -Z) and local +Z (our -Z) to Unity -X.
        close(
            world("Door_Entrance_Frame (1)"),
            [
                [0.0, 0.0, -0.01, 0.0],
                [0.0, 0.01, 0.0, 0.0],
                [0.01, 0.0, 0.0, 0.0],
                [-11.52854, 0.0, 4.5118, 1.0],
            ],
        );
        // Unity Rx(270) takes local +Y to Unity -Z (our +Z), and local -Z (Unity +Z) to Unity +Y.
        close(
            world("Garden_KitchenGround"),
            [
                [0.01, 0.0, 0.0, 0.0],
                [0.0, 0.0, 0.01, 0.0],
                [0.0, -0.01, 0.0, 0.0],
                [1.401073, 0.3500018, 6.362178, 1.0],
            ],
        );
    }
}
