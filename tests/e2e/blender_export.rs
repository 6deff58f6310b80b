//! The Blender exporter (`tools/blender/export_unity.py`) against Blender's own glTF exporter: a scene
//! built by script (`tools/blender/test_scene.py`: a hierarchy, a rotated and non-uniformly scaled
//! cube, a shared mesh, a sun, a point and a spot light, a camera) exported both ways, both baked, and
//! every object, light and camera compared, with each other and with the world matrices Blender itself
//! reports (`expected.json`).
//!
//! The original's format places a model the way Unity's importers do (they mirror a file's X, see
//! `formats::unity::object_from_unity_model`), so its object's placement is `world_from_object` times
//! that half-turn; the glTF bake's is the node's world matrix.

use glam::{DQuat, DVec3, Mat4, Vec3};
use serde_json::Value;

use crate::common;

const POSITION_TOLERANCE_M: f64 = 1e-5;
const ROTATION_TOLERANCE_RAD: f64 = 1e-5;

fn bake_manifest(input: &std::path::Path) -> formats::pack::Manifest {
    let out = input.with_extension("pack");
    common::bake(input, &out, 1, bake::Quality::Fast);
    formats::pack::Pack::open(&out).unwrap().manifest().clone()
}

/// Position, rotation and scale of a placement, in f64 (the angle between two f32 quaternions
/// resolves no better than 3e-4 rad: an arccosine near 1).
fn parts(m: Mat4) -> (DVec3, DQuat, DVec3) {
    let (scale, rotation, position) = m.as_dmat4().to_scale_rotation_translation();
    (position, rotation, scale)
}

fn assert_same_placement(what: &str, a: Mat4, b: Mat4) {
    let (pa, ra, sa) = parts(a);
    let (pb, rb, sb) = parts(b);
    assert!(
        (pa - pb).length() <= POSITION_TOLERANCE_M,
        "{what}: position {pa} against {pb}"
    );
    // The rotation between them, from its quaternion's vector part (well conditioned near 0).
    let between = 2.0 * (ra.inverse() * rb).xyz().length().asin();
    assert!(
        between <= ROTATION_TOLERANCE_RAD,
        "{what}: rotations {between} rad apart"
    );
    assert!(
        (sa - sb).abs().max_element() <= 1e-5,
        "{what}: scale {sa} against {sb}"
    );
}

fn object<'a>(manifest: &'a formats::pack::Manifest, name: &str) -> &'a formats::pack::Object {
    manifest
        .objects
        .iter()
        .find(|o| o.name == name)
        .unwrap_or_else(|| panic!("no object {name}"))
}

fn world(o: &formats::pack::Object) -> Mat4 {
    Mat4::from_cols_array(&o.world_from_object)
}

/// The angle between two directions, in f64 and well conditioned near 0.
fn angle(a: [f32; 3], b: [f32; 3]) -> f64 {
    let (a, b) = (
        Vec3::from(a).as_dvec3().normalize(),
        Vec3::from(b).as_dvec3().normalize(),
    );
    a.cross(b).length().atan2(a.dot(b))
}

/// The difference of two cone half-angles given by their cosines.
fn cone(a: f32, b: f32) -> f64 {
    (f64::from(a).acos() - f64::from(b).acos()).abs()
}

#[test]
fn a_blender_scene_exported_as_unity_json_bakes_as_its_gltf_does() {
    let dir = tempfile::tempdir().unwrap();
    if common::blender("test_scene.py", &[dir.path().as_os_str()]).is_none() {
        return;
    }
    let unity = bake_manifest(&dir.path().join("unity/scene.json"));
    let gltf = bake_manifest(&dir.path().join("scene.glb"));
    let expected: Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("expected.json")).unwrap()).unwrap();

    let names = |m: &formats::pack::Manifest| {
        let mut names: Vec<String> = m.objects.iter().map(|o| o.name.clone()).collect();
        names.sort();
        names
    };
    assert_eq!(names(&unity), names(&gltf), "the same objects");
    let unity_model = formats::unity::object_from_unity_model();
    let mut checked = 0;
    for e in expected["objects"].as_array().unwrap() {
        let name = e["name"].as_str().unwrap();
        let blender: Vec<f32> = e["world_from_object"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap() as f32)
            .collect();
        let blender = Mat4::from_cols_slice(&blender);
        match e["kind"].as_str().unwrap() {
            "mesh" => {
                let (u, g) = (object(&unity, name), object(&gltf, name));
                assert_same_placement(name, world(u) * unity_model, world(g));
                assert_same_placement(name, world(g), blender);
                // The same triangles where they land.
                let faces = |m: &formats::pack::Manifest, o: &formats::pack::Object| {
                    let mesh = &m.meshes[o.mesh.as_ref().unwrap().mesh as usize];
                    mesh.submeshes.iter().map(|s| s.index_count).sum::<u32>()
                };
                assert_eq!(faces(&unity, u), faces(&gltf, g), "{name}: indices");
            }
            "camera" => {
                let (u, g) = (&unity.cameras[0], &gltf.cameras[0]);
                let at = |p: [f32; 3]| Vec3::from(p).as_dvec3();
                assert!((at(u.position) - at(g.position)).length() <= POSITION_TOLERANCE_M);
                let from_blender = blender.w_axis.truncate().as_dvec3();
                assert!((at(g.position) - from_blender).length() <= POSITION_TOLERANCE_M);
                for (a, b) in [(u.yaw, g.yaw), (u.pitch, g.pitch), (u.fov_y, g.fov_y)] {
                    assert!(
                        f64::from(a - b).abs().to_radians() <= ROTATION_TOLERANCE_RAD,
                        "{a} against {b}"
                    );
                }
            }
            kind => {
                let (u, g) = (object(&unity, name), object(&gltf, name));
                let at = |o| world(o).w_axis.truncate().as_dvec3();
                let (pu, pg) = (at(u), at(g));
                assert!(
                    (pu - pg).length() <= POSITION_TOLERANCE_M,
                    "{name}: {pu} against {pg}"
                );
                let from_blender = blender.w_axis.truncate().as_dvec3();
                assert!((pg - from_blender).length() <= POSITION_TOLERANCE_M);
                let (lu, lg) = (&u.lights[0], &g.lights[0]);
                for (a, b) in lu.color.iter().zip(&lg.color) {
                    assert!(
                        (a - b).abs() <= 1e-6 * b.abs().max(1.0),
                        "{name}: colour {a} against {b}"
                    );
                }
                assert_eq!(lu.cast_shadows, lg.cast_shadows);
                use formats::pack::LightKind::*;
                match (&lu.kind, &lg.kind, kind) {
                    (Point, Point, "point") => {}
                    (Directional { direction: a }, Directional { direction: b }, "directional") => {
                        assert!(
                            angle(*a, *b) <= ROTATION_TOLERANCE_RAD,
                            "{name}: {a:?} against {b:?}"
                        );
                    }
                    (
                        Spot {
                            direction: a,
                            cos_inner: ia,
                            cos_outer: oa,
                        },
                        Spot {
                            direction: b,
                            cos_inner: ib,
                            cos_outer: ob,
                        },
                        "spot",
                    ) => {
                        assert!(
                            angle(*a, *b) <= ROTATION_TOLERANCE_RAD,
                            "{name}: {a:?} against {b:?}"
                        );
                        assert!(
                            cone(*ia, *ib) <= ROTATION_TOLERANCE_RAD,
                            "{name}: inner cone"
                        );
                        assert!(
                            cone(*oa, *ob) <= ROTATION_TOLERANCE_RAD,
                            "{name}: outer cone"
                        );
                    }
                    other => panic!("{name}: light kinds differ: {other:?}"),
                }
            }
        }
        checked += 1;
    }
    assert!(checked >= 9, "only {checked} objects checked");
}
