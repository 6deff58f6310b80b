//! The original project's real scene (`../shared/testdata/seed-scene`, whose meshes and textures were
//! never published) baked with `--allow-missing`: placeholders and lights stand where Unity had them,
//! and the runtime renders it.

use crate::common;

use formats::pack::Pack;
use glam::{Mat4, Vec3};

/// (object name, Unity position, has a light, references a model file), from the JSON read directly.
fn seed_objects(root: &std::path::Path) -> Vec<(String, Vec3, bool, bool)> {
    let read = |path: &std::path::Path| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
    };
    let scene = read(&root.join("asset/objects/scene.json"));
    let mut out = Vec::new();
    for (name, path) in scene["objects"].as_object().unwrap() {
        let object = read(&root.join(path.as_str().unwrap().replace('\\', "/")));
        let c = &object["components"];
        let p: Vec<f32> = c["Transform"]["position"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap() as f32)
            .collect();
        let light = ["PointLight", "SpotLight", "DirectionLight"]
            .iter()
            .any(|k| c.get(k).is_some());
        let model = c["MeshFilter"].get("pack").is_some();
        out.push((name.clone(), Vec3::from_slice(&p), light, model));
    }
    out
}

#[test]
fn seed_scene_bakes_with_placeholders_where_unity_had_them() {
    let root = common::testdata("seed-scene");
    let scene = root.join("asset/objects/scene.json");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("seed.pack");

    let options = |allow_missing| bake::BakeOptions {
        root: Some(root.clone()),
        allow_missing,
        quality: bake::Quality::Fast,
        ..Default::default()
    };
    let error = bake::bake(&scene, &out, &options(false))
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("asset/model/") && !out.exists(),
        "without --allow-missing a missing file is an error: {error}"
    );

    let summary = bake::bake(&scene, &out, &options(true)).unwrap();
    assert!(
        summary
            .missing
            .iter()
            .any(|m| m.starts_with("mesh ") && m.ends_with(".FBX")),
        "{:?}",
        summary.missing
    );
    assert!(
        summary.missing.iter().any(|m| m.starts_with("texture ")),
        "{:?}",
        summary.missing
    );
    assert!(
        summary
            .to_string()
            .contains("missing files replaced by placeholders")
    );

    let pack = Pack::open(&out).unwrap();
    let m = pack.manifest();
    let expected = seed_objects(&root);
    let (mut lights, mut placeholders) = (0, 0);
    for (name, unity_position, has_light, has_model) in &expected {
        let object = m
            .objects
            .iter()
            .find(|o| &o.name == name)
            .unwrap_or_else(|| panic!("{name} is in the pack"));
        let world = Mat4::from_cols_array(&object.world_from_object);
        // Unity's +Z is our -Z.
        let position = *unity_position * Vec3::new(1.0, 1.0, -1.0);
        assert!(
            (world.w_axis.truncate() - position).length() < 1e-4,
            "{name}: at {} not {position}",
            world.w_axis
        );
        if *has_light {
            assert!(!object.lights.is_empty(), "{name} keeps its light");
            lights += 1;
            // Without castShadows (the original has none) the sun casts and lamps do not.
            for light in &object.lights {
                let directional =
                    matches!(light.kind, formats::pack::LightKind::Directional { .. });
                assert_eq!(light.cast_shadows, directional, "{name}: {light:?}");
            }
        }
        if *has_model {
            // The placeholder: a box 1 m across centred on the object's origin, in world space.
            let mesh = &m.meshes[object.mesh.as_ref().expect("a placeholder mesh").mesh as usize];
            let (lo, hi) = (Vec3::from(mesh.aabb_min), Vec3::from(mesh.aabb_max));
            let corners = [lo, hi].map(|c| world.transform_point3(c));
            let (min, max) = (corners[0].min(corners[1]), corners[0].max(corners[1]));
            assert!(
                ((min + max) * 0.5 - position).length() < 1e-4,
                "{name}: placeholder centred at {}",
                (min + max) * 0.5
            );
            let extent = max - min;
            assert!(
                (extent.max_element() - 1.0).abs() < 1e-3,
                "{name}: placeholder {extent} across"
            );
            placeholders += 1;
        }
    }
    assert!(
        lights >= 10 && placeholders >= 10,
        "{lights} lights, {placeholders} placeholders"
    );

    let Some((features, frame)) = common::render_finite(&pack, "16,3,9,40,-15", (192, 108)) else {
        return;
    };
    assert!(features.contains(&"lighting.local_lights"));
    // Its sun casts; none of its lamps do, so they get no maps.
    assert!(features.contains(&"shadows.sun") && !features.contains(&"shadows.local"));
    assert!(
        frame.stats.draws >= placeholders,
        "every placeholder is drawn"
    );
}
