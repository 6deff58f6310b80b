//! Named cameras: glTF camera nodes become the pack's cameras (position, yaw, pitch, field of view in
//! world space), which the viewer picks by name.

use crate::common;

use formats::pack::Pack;

/// BoxTextured with four camera nodes added: one at the root, one under a turned and moved parent, an
/// orthographic one (left out) and a second use of the first camera (renamed).
fn model_with_cameras(dir: &std::path::Path) -> std::path::PathBuf {
    let source = common::testdata("gltf/assimp/test/models/glTF2/BoxTextured-glTF");
    for file in ["BoxTextured0.bin", "CesiumLogoFlat.png"] {
        std::fs::copy(source.join(file), dir.join(file)).unwrap();
    }
    let mut json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(source.join("BoxTextured.gltf")).unwrap()).unwrap();
    let half = (-10f64).to_radians();
    json["cameras"] = serde_json::json!([
        {"name": "Front", "type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}},
        {"type": "perspective", "perspective": {"yfov": 1.2, "znear": 0.1, "aspectRatio": 1.5}},
        {"type": "orthographic", "orthographic": {"xmag": 1.0, "ymag": 1.0, "znear": 0.1, "zfar": 10.0}}
    ]);
    let nodes = json["nodes"].as_array_mut().unwrap();
    let first = nodes.len();
    nodes.extend([
        serde_json::json!({"name": "FrontNode", "camera": 0, "translation": [0.0, 1.0, 5.0], "rotation": [half.sin(), 0.0, 0.0, half.cos()]}),
        serde_json::json!({"name": "Turned", "translation": [2.0, 0.0, 0.0], "rotation": [0.0, 45f64.to_radians().sin(), 0.0, 45f64.to_radians().cos()], "children": [first + 2]}),
        serde_json::json!({"name": "Side", "camera": 1, "translation": [0.0, 0.0, 3.0]}),
        serde_json::json!({"name": "Ortho", "camera": 2}),
        serde_json::json!({"name": "Again", "camera": 0}),
    ]);
    let roots = json["scenes"][0]["nodes"].as_array_mut().unwrap();
    roots.extend([first, first + 1, first + 3, first + 4].map(serde_json::Value::from));
    let path = dir.join("BoxTextured.gltf");
    std::fs::write(&path, serde_json::to_vec(&json).unwrap()).unwrap();
    path
}

#[test]
fn gltf_cameras_become_named_pack_cameras() {
    let dir = tempfile::tempdir().unwrap();
    let model = model_with_cameras(dir.path());
    let out = dir.path().join("box.pack");
    let summary = common::bake(&model, &out, 1, bake::Quality::Fast);
    assert!(
        summary
            .warnings
            .iter()
            .any(|w| w.contains("camera \"Ortho\" is orthographic")),
        "{:?}",
        summary.warnings
    );
    let pack = Pack::open(&out).unwrap();
    let cameras = &pack.manifest().cameras;
    let names: Vec<&str> = cameras.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["Front", "Side", "Front (2)"]);

    let close = |a: f32, b: f32| (a - b).abs() < 1e-3;
    let front = &cameras[0];
    assert_eq!(front.position, [0.0, 1.0, 5.0]);
    assert!(
        close(front.yaw, 0.0) && close(front.pitch, -20.0),
        "{front:?}"
    );
    assert!(close(front.fov_y, 0.8f32.to_degrees()));
    // Parent turned 90 degrees about +Y and moved to x = 2: the child 3 m down its +Z sits at x = 5 and
    // looks toward -X.
    let side = &cameras[1];
    assert!(
        side.position
            .iter()
            .zip([5.0, 0.0, 0.0])
            .all(|(a, b)| close(*a, b)),
        "{side:?}"
    );
    assert!(close(side.yaw, 90.0) && close(side.pitch, 0.0), "{side:?}");

    let camera = runtime::Camera::named(&pack, "Side").unwrap();
    assert_eq!((camera.yaw, camera.fov_y), (side.yaw, side.fov_y));
    let error = runtime::Camera::named(&pack, "Back").unwrap_err();
    assert!(
        error.contains("\"Front\", \"Side\", \"Front (2)\""),
        "{error}"
    );
    assert!(runtime::Camera::from_arg(&pack, "0,1,2,3,4").is_ok());
}
