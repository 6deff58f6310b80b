//! A glTF scene baked into the pack: every node with a mesh an object at its world transform from the
//! hierarchy (nodes naming one mesh share it), and `KHR_lights_punctual` lights in physical units over
//! the runtime's per-unit scales, world positions and directions from the hierarchy, and a clear refusal
//! past the limits.

use std::path::{Path, PathBuf};

use formats::pack::LightKind;
use glam::{Quat, Vec3};

/// One triangle under a parent node turned 90 degrees about +Y and lifted 2 m, holding three lights:
/// a directional one tilted 30 degrees about +X, a point at (1, 0, 0) of the parent, a spot at
/// (0, 3, 0) of the parent pointing down its -Z; a second node, "copy", draws the triangle again at
/// (5, 0, 0) of the parent, scaled 2. `sun_lux` is the directional one's intensity.
fn write_gltf(path: &Path, sun_lux: f32) {
    let positions: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]];
    let bytes: Vec<u8> = positions
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let turn = Quat::from_rotation_y(90f32.to_radians());
    let tilt = Quat::from_rotation_x(-30f32.to_radians());
    let json = serde_json::json!({
        "asset": {"version": "2.0"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensionsRequired": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"type": "directional", "name": "sun", "color": [1.0, 0.9, 0.8], "intensity": sun_lux},
            {"type": "point", "name": "bulb", "color": [1.0, 1.0, 1.0], "intensity": 100.0, "range": 20.0},
            {"type": "spot", "name": "lamp", "intensity": 50.0,
             "spot": {"innerConeAngle": 0.3, "outerConeAngle": 0.6}}
        ]}},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [
            {"name": "rig", "translation": [0.0, 2.0, 0.0], "rotation": turn.to_array(),
             "children": [1, 2, 3, 4, 5]},
            {"name": "floor", "mesh": 0},
            {"rotation": tilt.to_array(), "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"translation": [1.0, 0.0, 0.0], "extensions": {"KHR_lights_punctual": {"light": 1}}},
            {"translation": [0.0, 3.0, 0.0], "extensions": {"KHR_lights_punctual": {"light": 2}}},
            {"name": "copy", "mesh": 0, "translation": [5.0, 0.0, 0.0], "scale": [2.0, 2.0, 2.0]}
        ],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": [{"uri": format!("data:application/octet-stream;base64,{}",
            base64_of(&bytes)), "byteLength": bytes.len()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": bytes.len()}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
            "min": [0.0, 0.0, -1.0], "max": [1.0, 0.0, 0.0]}]
    });
    std::fs::write(path, json.to_string()).unwrap();
}

fn base64_of(bytes: &[u8]) -> String {
    use base64::Engine;
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

/// A temporary folder holding [`write_gltf`]'s scene as `file`.
fn scene(file: &str, sun_lux: f32) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(file);
    write_gltf(&path, sun_lux);
    (dir, path)
}

fn bake(
    input: &Path,
    ambient: Option<formats::ambient::AmbientChoice>,
) -> Result<formats::pack::Manifest, String> {
    let out = input.with_extension("pack");
    let options = bake::BakeOptions {
        quality: bake::Quality::Fast,
        threads: Some(1),
        ambient,
        ..bake::BakeOptions::default()
    };
    bake::bake(input, &out, &options).map_err(|e| e.to_string())?;
    Ok(formats::pack::Pack::open(&out).unwrap().manifest().clone())
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

#[test]
fn punctual_lights_bake_in_physical_units_where_their_nodes_put_them() {
    let (_dir, path) = scene("lit.gltf", 3415.0);
    let manifest = bake(&path, None).unwrap();
    let light = |name: &str| {
        let object = manifest
            .objects
            .iter()
            .find(|o| o.name == name)
            .unwrap_or_else(|| panic!("no object {name}"));
        assert!(object.mesh.is_none() && object.lights.len() == 1);
        let position = Vec3::from_slice(&object.world_from_object[12..15]);
        (object.lights[0].clone(), position)
    };
    let turn = glam::Mat3::from_rotation_y(90f32.to_radians());
    // The sun: 3415 lx over 100 klx a unit; the node's -Z tilted 30 degrees down, then turned.
    let (sun, _) = light("sun");
    let per_lux = 1.0 / formats::limits::DIRECTIONAL_LUX_PER_UNIT;
    for (c, expected) in sun.color.iter().zip([1.0, 0.9, 0.8]) {
        assert!(
            (c - expected * 3415.0 * per_lux).abs() < 1e-6,
            "{:?}",
            sun.color
        );
    }
    assert!(sun.cast_shadows);
    let down_30 = Vec3::new(
        0.0,
        -(30f32.to_radians().sin()),
        -(30f32.to_radians().cos()),
    );
    let LightKind::Directional { direction } = sun.kind else {
        panic!("{:?}", sun.kind)
    };
    assert!(
        close(Vec3::from(direction), turn * down_30),
        "{direction:?}"
    );
    // The bulb: 100 cd over the candela a unit (800 lm / 4 pi); at (1, 0, 0) of the rig.
    let (bulb, at) = light("bulb");
    let per_cd = 1.0 / formats::limits::intensity_per_unit_cd() as f32;
    assert!(
        (bulb.color[0] - 100.0 * per_cd).abs() < 1e-5,
        "{:?}",
        bulb.color
    );
    assert_eq!(bulb.kind, LightKind::Point);
    assert!(close(at, Vec3::new(0.0, 2.0, 0.0) + turn * Vec3::X), "{at}");
    // The lamp: its cone's cosines, its direction the rig's -Z.
    let (lamp, at) = light("lamp");
    assert!(close(at, Vec3::new(0.0, 5.0, 0.0)), "{at}");
    let LightKind::Spot {
        direction,
        cos_inner,
        cos_outer,
    } = lamp.kind
    else {
        panic!("{:?}", lamp.kind)
    };
    assert!((cos_inner - 0.3f32.cos()).abs() < 1e-6 && (cos_outer - 0.6f32.cos()).abs() < 1e-6);
    assert!(
        close(Vec3::from(direction), turn * Vec3::NEG_Z),
        "{direction:?}"
    );
    assert!((lamp.color[0] - 50.0 * per_cd).abs() < 1e-5);
}

#[test]
fn every_node_with_a_mesh_is_an_object_at_its_world_transform_sharing_the_mesh() {
    let (_dir, path) = scene("nodes.gltf", 3415.0);
    let manifest = bake(&path, None).unwrap();
    let drawn: Vec<_> = manifest
        .objects
        .iter()
        .filter(|o| o.mesh.is_some())
        .collect();
    let names: Vec<&str> = drawn.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["floor", "copy"]);
    // One pack mesh, in the glTF mesh's own space, drawn by both.
    assert_eq!(manifest.meshes.len(), 1);
    assert!(drawn.iter().all(|o| o.mesh.as_ref().unwrap().mesh == 0));
    let mesh = &manifest.meshes[0];
    assert!(close(Vec3::from(mesh.aabb_min), Vec3::new(0.0, 0.0, -1.0)));
    assert!(close(Vec3::from(mesh.aabb_max), Vec3::new(1.0, 0.0, 0.0)));
    let rig = glam::Mat4::from_rotation_translation(
        Quat::from_rotation_y(90f32.to_radians()),
        Vec3::new(0.0, 2.0, 0.0),
    );
    let copy = rig
        * glam::Mat4::from_scale_rotation_translation(
            Vec3::splat(2.0),
            Quat::IDENTITY,
            Vec3::X * 5.0,
        );
    for (object, expected) in drawn.iter().zip([rig, copy]) {
        let world = glam::Mat4::from_cols_array(&object.world_from_object);
        assert!(
            world.abs_diff_eq(expected, 1e-5),
            "{}: {world} against {expected}",
            object.name
        );
    }
}

#[test]
fn a_light_past_the_limits_is_refused_with_its_name_and_the_file() {
    let (_dir, path) = scene("blinding.gltf", 1e9);
    let error = bake(&path, None).map(|_| ()).unwrap_err();
    assert!(
        error.contains("blinding.gltf") && error.contains("light \"sun\"") && error.contains("lx"),
        "{error}"
    );
    assert!(!path.with_extension("pack").exists(), "a pack was written");
}

#[test]
fn the_ambient_a_gltf_scene_is_baked_with_reaches_the_pack() {
    use formats::ambient::AmbientChoice;
    let (_dir, path) = scene("ambient.gltf", 3415.0);
    let with = |ambient| bake(&path, ambient).unwrap();
    let plain = with(None);
    assert!(plain.ambient.is_none() && plain.sky.is_none());
    assert_eq!(with(Some(AmbientChoice::None)).ambient, Some([0.0; 3]));
    let uniform = with(Some(AmbientChoice::Uniform([683.0, 500.0, 100.0])));
    assert_eq!(uniform.ambient, Some([683.0, 500.0, 100.0]));
    let sky = with(Some(AmbientChoice::Sky));
    assert!(sky.ambient.is_none() && sky.sky.is_some(), "{:?}", sky.sky);
}
