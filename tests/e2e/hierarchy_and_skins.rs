//! The node hierarchy checked against an independent oracle: every baked vertex position, moved by its
//! object's world matrix, must be a source position moved by its node's world matrix, composed here from
//! the JSON's TRS / matrix properties with glam, and every source position must appear in the bake.

use crate::common;

use std::collections::HashSet;

use formats::pack::Pack;
use glam::{Mat4, Quat, Vec3};

/// World matrix of every node, from the raw JSON.
fn node_worlds(json: &serde_json::Value) -> Vec<Mat4> {
    let nodes = json["nodes"].as_array().unwrap();
    let local = |n: &serde_json::Value| -> Mat4 {
        let floats = |key: &str| {
            n[key].as_array().map(|a| {
                a.iter()
                    .map(|v| v.as_f64().unwrap() as f32)
                    .collect::<Vec<_>>()
            })
        };
        if let Some(m) = floats("matrix") {
            return Mat4::from_cols_slice(&m);
        }
        let t = floats("translation").map_or(Vec3::ZERO, |v| Vec3::from_slice(&v));
        let r = floats("rotation").map_or(Quat::IDENTITY, |v| Quat::from_slice(&v));
        let s = floats("scale").map_or(Vec3::ONE, |v| Vec3::from_slice(&v));
        Mat4::from_scale_rotation_translation(s, r, t)
    };
    let mut world = vec![None; nodes.len()];
    let scene = &json["scenes"][json["scene"].as_u64().unwrap_or(0) as usize];
    let mut stack: Vec<(usize, Mat4)> = scene["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| (n.as_u64().unwrap() as usize, Mat4::IDENTITY))
        .collect();
    while let Some((n, parent)) = stack.pop() {
        let w = parent * local(&nodes[n]);
        world[n] = Some(w);
        for c in nodes[n]["children"].as_array().into_iter().flatten() {
            stack.push((c.as_u64().unwrap() as usize, w));
        }
    }
    world
        .into_iter()
        .map(|w| w.unwrap_or(Mat4::IDENTITY))
        .collect()
}

fn key(p: Vec3) -> [i64; 3] {
    (p * 1e3).round().as_i64vec3().to_array()
}

#[test]
fn deep_hierarchy_bakes_to_the_same_world_positions() {
    let model = common::testdata(
        "gltf/assimp/test/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb",
    );
    let glb = gltf::Gltf::from_slice(&std::fs::read(&model).unwrap()).unwrap();
    let bin = glb.blob.clone().unwrap();
    let document = glb.document;
    let json: serde_json::Value = serde_json::to_value(document.as_json()).unwrap();
    let worlds = node_worlds(&json);
    let mut expected = HashSet::new();
    for node in document.nodes() {
        let Some(mesh) = node.mesh() else { continue };
        for primitive in mesh.primitives() {
            let reader = primitive.reader(|_| Some(&bin[..]));
            for p in reader.read_positions().unwrap() {
                expected.insert(key(worlds[node.index()].transform_point3(Vec3::from(p))));
            }
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("engine.pack");
    common::bake(&model, &out, 2, bake::Quality::Fast);
    let pack = Pack::open(&out).unwrap();
    // Each node an object drawing its glTF mesh in the node's space, at the node's world transform.
    let mut baked = HashSet::new();
    for object in &pack.manifest().objects {
        let Some(instance) = &object.mesh else {
            continue;
        };
        let world = Mat4::from_cols_array(&object.world_from_object);
        let mesh = &pack.manifest().meshes[instance.mesh as usize];
        for v in pack.vertices(mesh).unwrap().iter() {
            baked.insert(key(world.transform_point3(Vec3::from(v.position))));
        }
    }
    assert!(expected.len() > 1000, "{} source positions", expected.len());
    assert_eq!(
        baked, expected,
        "baked positions differ from the hierarchy's world positions"
    );
}

#[test]
fn skinned_model_bakes_in_bind_pose_with_a_note() {
    let model = common::testdata("gltf/bevy/assets/models/animated/Fox.glb");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fox.pack");
    let summary = common::bake(&model, &out, 2, bake::Quality::Fast);
    assert!(
        summary.warnings.iter().any(|w| w.contains("bind pose")),
        "{:?}",
        summary.warnings
    );
    let pack = Pack::open(&out).unwrap();
    pack.verify_contents().unwrap();
    let mesh = &pack.manifest().meshes[0];
    // The fox stands on the ground and is longer (Z) than tall: bind-pose bounds, not a collapsed skin.
    let size = Vec3::from(mesh.aabb_max) - Vec3::from(mesh.aabb_min);
    assert!(
        mesh.aabb_min[1].abs() < 1.0 && size.y > 10.0 && size.z > size.y,
        "{:?} {:?}",
        mesh.aabb_min,
        mesh.aabb_max
    );
}
