//! One asymmetric object, an L-shaped prism, written as an FBX the way a Z-up tool exports it (Z up,
//! centimetres) and as a glTF (Y up, metres), lands the same in our world whether a Unity scene places it
//! or it is baked on its own, and is never mirrored.
//!
//! The L, as authored (right-handed, Y up, metres): its outline in the XY plane has a long arm ending at
//! x = 2 (the marked +X end) and a short arm ending at y = 2; it is extruded from z = 0 to z = 0.5. A
//! mirror in any axis, or a half-turn, moves some of that, so comparing vertex sets and the signed volume
//! (positive when triangles wind outward) catches every wrong convention.
//!
//! The Unity transforms are what Unity's editor shows for such files: the glTF at rotation (0, 90, 0),
//! scale 2; the Z-up centimetre FBX with Unity's axis fix-up on the Transform (rotation (270, 90, 0),
//! scale 0.02), as `Garden_KitchenGround` of the seed scene has it.

use std::path::Path;

use glam::Vec3;

/// The L's outline, counter-clockwise seen from +Z.
const OUTLINE: [[f32; 2]; 6] = [
    [0.0, 0.0],
    [2.0, 0.0],
    [2.0, 0.5],
    [0.5, 0.5],
    [0.5, 2.0],
    [0.0, 2.0],
];
const DEPTH: f32 = 0.5;
/// The outline's area times the depth.
const VOLUME: f32 = (2.0 * 0.5 + 0.5 * 1.5) * DEPTH;

/// The L's 12 corners (outline at z = 0, then at z = DEPTH) and its faces as outward-wound polygons.
fn l_shape() -> (Vec<Vec3>, Vec<Vec<u32>>) {
    let back = OUTLINE.map(|[x, y]| Vec3::new(x, y, 0.0));
    let front = OUTLINE.map(|[x, y]| Vec3::new(x, y, DEPTH));
    let corners = [back, front].concat();
    // The front as two convex quads sharing the diagonal (0,0)-(0.5,0.5); the back reversed.
    let mut faces = vec![
        vec![6, 7, 8, 9],
        vec![6, 9, 10, 11],
        vec![3, 2, 1, 0],
        vec![5, 4, 3, 0],
    ];
    for i in 0..6u32 {
        let j = (i + 1) % 6;
        faces.push(vec![i, j, j + 6, i + 6]);
    }
    (corners, faces)
}

/// An ASCII FBX 7.4 of the L as a Z-up centimetre tool writes it: `file = 100 * Rx(90) * authored`.
fn write_fbx(path: &Path) {
    let (corners, faces) = l_shape();
    let vertices: Vec<String> = corners
        .iter()
        .flat_map(|p| [p.x, -p.z, p.y].map(|c| format!("{}", c * 100.0)))
        .collect();
    let indices: Vec<String> = faces
        .iter()
        .flat_map(|face| {
            let last = face.len() - 1;
            face.iter().enumerate().map(move |(k, &i)| match k == last {
                true => format!("{}", -(i as i64) - 1),
                false => format!("{i}"),
            })
        })
        .collect();
    let text = format!(
        r#"; FBX 7.4.0 project file
FBXHeaderExtension:  {{
	FBXHeaderVersion: 1003
	FBXVersion: 7400
}}
GlobalSettings:  {{
	Version: 1000
	Properties70:  {{
		P: "UpAxis", "int", "Integer", "",2
		P: "UpAxisSign", "int", "Integer", "",1
		P: "FrontAxis", "int", "Integer", "",1
		P: "FrontAxisSign", "int", "Integer", "",-1
		P: "CoordAxis", "int", "Integer", "",0
		P: "CoordAxisSign", "int", "Integer", "",1
		P: "UnitScaleFactor", "double", "Number", "",1
	}}
}}
Objects:  {{
	Geometry: 1000, "Geometry::L", "Mesh" {{
		Vertices: *{} {{
			a: {}
		}}
		PolygonVertexIndex: *{} {{
			a: {}
		}}
		GeometryVersion: 124
	}}
	Model: 2000, "Model::L", "Mesh" {{
		Version: 232
	}}
}}
Connections:  {{
	C: "OO",1000,2000
	C: "OO",2000,0
}}
"#,
        vertices.len(),
        vertices.join(","),
        indices.len(),
        indices.join(",")
    );
    std::fs::write(path, text).unwrap();
}

/// A glTF of the L as authored, its triangles fanned from each face's first corner.
fn write_gltf(path: &Path) {
    let (corners, faces) = l_shape();
    let mut bytes: Vec<u8> = corners
        .iter()
        .flat_map(|p| p.to_array())
        .flat_map(f32::to_le_bytes)
        .collect();
    let position_bytes = bytes.len();
    let indices: Vec<u16> = faces
        .iter()
        .flat_map(|f| (1..f.len() - 1).flat_map(move |k| [f[0], f[k], f[k + 1]]))
        .map(|i| i as u16)
        .collect();
    bytes.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    std::fs::write(path.with_extension("bin"), &bytes).unwrap();
    let json = serde_json::json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "name": "L"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "buffers": [{"uri": "l.bin", "byteLength": bytes.len()}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": position_bytes},
            {"buffer": 0, "byteOffset": position_bytes, "byteLength": indices.len() * 2}
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": corners.len(), "type": "VEC3",
             "min": [0.0, 0.0, 0.0], "max": [2.0, 2.0, DEPTH]},
            {"bufferView": 1, "componentType": 5123, "count": indices.len(), "type": "SCALAR"}
        ]
    });
    std::fs::write(path, json.to_string()).unwrap();
}

/// A Unity scene of one object placing `model` at (3, 1, -2) with `rotation` and `scale`.
fn write_scene(dir: &Path, model: &str, rotation: [f32; 3], scale: f32) -> std::path::PathBuf {
    let object = serde_json::json!({
        "name": "L",
        "components": {
            "Transform": {"position": [3.0, 1.0, -2.0], "rotation": rotation, "scale": [scale, scale, scale]},
            "MeshFilter": {"pack": model},
            "MeshRenderer": {"material": {"textures": {}}, "shader": "pbr", "drawmode": "triangles"}
        }
    });
    let stem = Path::new(model).file_stem().unwrap().to_string_lossy();
    std::fs::write(dir.join(format!("{stem}.json")), object.to_string()).unwrap();
    let scene = dir.join(format!("scene_{stem}.json"));
    let list = serde_json::json!({"objects": {"L": format!("{stem}.json")}});
    std::fs::write(&scene, list.to_string()).unwrap();
    scene
}

/// World-space triangles of every object of the pack baked from `input`.
fn bake_triangles(input: &Path) -> Vec<[Vec3; 3]> {
    let out = input.with_extension("pack");
    let options = bake::BakeOptions {
        quality: bake::Quality::Fast,
        threads: Some(1),
        ..bake::BakeOptions::default()
    };
    bake::bake(input, &out, &options)
        .unwrap_or_else(|e| panic!("{}: bake failed: {e}", input.display()));
    let pack = formats::pack::Pack::open(&out).unwrap();
    let manifest = pack.manifest();
    let mut triangles = Vec::new();
    for object in &manifest.objects {
        let instance = object.mesh.as_ref().expect("the L has a mesh");
        let world_from_object = glam::Mat4::from_cols_array(&object.world_from_object);
        let mesh = &manifest.meshes[instance.mesh as usize];
        let vertices = pack.vertices(mesh).unwrap();
        let indices = pack.indices_u32(mesh).unwrap();
        for sub in &mesh.submeshes {
            let range = sub.first_index as usize..(sub.first_index + sub.index_count) as usize;
            for tri in indices[range].chunks_exact(3) {
                let tri: [u32; 3] = tri.try_into().unwrap();
                triangles.push(tri.map(|i| {
                    let v = vertices[(sub.base_vertex + i) as usize].position;
                    world_from_object.transform_point3(Vec3::from(v))
                }));
            }
        }
    }
    triangles
}

/// The enclosed volume, positive when the triangles wind counter-clockwise seen from outside.
fn signed_volume(triangles: &[[Vec3; 3]]) -> f32 {
    triangles
        .iter()
        .map(|[a, b, c]| a.dot(b.cross(*c)) / 6.0)
        .sum()
}

/// Every corner of `a` within `tolerance` of a corner of `b`, and the reverse.
fn same_corners(a: &[[Vec3; 3]], b: &[[Vec3; 3]], tolerance: f32) -> Result<(), String> {
    let points = |t: &[[Vec3; 3]]| t.iter().flatten().copied().collect::<Vec<_>>();
    let (a, b) = (points(a), points(b));
    let far = |from: &[Vec3], to: &[Vec3]| {
        from.iter()
            .copied()
            .find(|p| to.iter().all(|q| p.distance(*q) > tolerance))
    };
    match far(&a, &b).or_else(|| far(&b, &a)) {
        Some(p) => Err(format!("corner {p} has no counterpart")),
        None => Ok(()),
    }
}

/// The corner of `triangles` furthest along `direction`.
fn extreme(triangles: &[[Vec3; 3]], direction: Vec3) -> Vec3 {
    triangles
        .iter()
        .flatten()
        .copied()
        .max_by(|a, b| a.dot(direction).total_cmp(&b.dot(direction)))
        .unwrap()
}

#[test]
fn fbx_and_gltf_land_alike_in_a_unity_scene_and_on_their_own() {
    let dir = tempfile::tempdir().unwrap();
    write_fbx(&dir.path().join("l.fbx"));
    write_gltf(&dir.path().join("l.gltf"));

    // Baked on their own: exactly as authored.
    let own_gltf = bake_triangles(&dir.path().join("l.gltf"));
    let own_fbx = bake_triangles(&dir.path().join("l.fbx"));
    same_corners(&own_fbx, &own_gltf, 1e-4).expect("the FBX and glTF agree on their own");
    assert!(
        (signed_volume(&own_gltf) - VOLUME).abs() < 1e-4,
        "glTF volume {}",
        signed_volume(&own_gltf)
    );
    let tip = extreme(&own_fbx, Vec3::X);
    assert!(
        (tip.x - 2.0).abs() < 1e-4,
        "the long arm ends at +X on its own: {tip}"
    );

    // Placed by a Unity scene.
    let unity_gltf = bake_triangles(&write_scene(dir.path(), "l.gltf", [0.0, 90.0, 0.0], 2.0));
    let unity_fbx = bake_triangles(&write_scene(dir.path(), "l.fbx", [270.0, 90.0, 0.0], 0.02));
    same_corners(&unity_fbx, &unity_gltf, 1e-4).expect("the FBX and glTF agree in Unity");
    for (name, triangles) in [("glTF", &unity_gltf), ("FBX", &unity_fbx)] {
        let volume = signed_volume(triangles);
        assert!(
            (volume - 8.0 * VOLUME).abs() < 1e-3,
            "{name}: volume {volume}, expected {} (negative: mirrored)",
            8.0 * VOLUME
        );
    }
    // By hand: Unity's importer mirrors X, so the tip (2, 0, 0) and the front (z = 0.5) of the authored L
    // are Unity-local (-2, 0, 0) and z = +0.5; scale 2 and Ry(90), (a, b, c) -> (c, b, -a), give (0, 0, 4)
    // and x = +1; plus (3, 1, -2) that is Unity (3, 1, 2) for the tip, our (3, 1, -2); the tip's face
    // spans x 3..4 (back to front) and y 1..2 (the arm is 0.5 thick). The short arm's end, (0, 2, z),
    // stands at height 1 + 4 = 5.
    let tip = extreme(&unity_fbx, Vec3::NEG_Z);
    assert!(
        tip.z < -1.99 && tip.z > -2.01,
        "the long arm points to -Z: {tip}"
    );
    let end: Vec<Vec3> = unity_fbx
        .iter()
        .flatten()
        .copied()
        .filter(|p| p.z < -1.99)
        .collect();
    let expected = [[3.0, 1.0], [4.0, 1.0], [3.0, 2.0], [4.0, 2.0]];
    for [x, y] in expected {
        let corner = Vec3::new(x, y, -2.0);
        assert!(
            end.iter().any(|p| p.distance(corner) < 1e-4),
            "the long arm's end lacks {corner}: {end:?}"
        );
    }
    let top = extreme(&unity_fbx, Vec3::Y);
    let side = extreme(&unity_fbx, Vec3::X);
    assert!((top.y - 5.0).abs() < 1e-4, "the short arm's end: {top}");
    assert!((side.x - 4.0).abs() < 1e-4, "the front face: {side}");
}
