//! OBJ import: the ufbx test files' OBJ exports baked directly (positions as a set against the file's
//! `v` lines, triangle count against the fan-triangulated faces), a two-material OBJ + MTL written here,
//! and hand-written hostile files (no `.obj` lives under testdata/malformed), each a clean error or a
//! pack that verifies, in its own capped process.

use crate::corpus;
use crate::oracle;

use std::path::{Path, PathBuf};
use std::time::Duration;

use corpus::{bake_capped, run_all, testdata};

use glam::DVec3;

fn options() -> bake::BakeOptions {
    bake::BakeOptions {
        quality: bake::Quality::Fast,
        threads: Some(1),
        ..bake::BakeOptions::default()
    }
}

/// Every vertex of every object in world space.
fn triangles<B: AsRef<[u8]>>(pack: &formats::pack::Pack<B>) -> u64 {
    let manifest = pack.manifest();
    let per_mesh = |mesh: &formats::pack::Mesh| -> u64 {
        mesh.submeshes
            .iter()
            .map(|s| u64::from(s.index_count) / 3)
            .sum()
    };
    manifest
        .objects
        .iter()
        .filter_map(|o| o.mesh.as_ref())
        .map(|i| per_mesh(&manifest.meshes[i.mesh as usize]))
        .sum()
}

/// The file's `v` lines, and its face count after fan triangulation.
fn read_obj(path: &Path) -> (Vec<DVec3>, u64) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut vertices = Vec::new();
    let mut triangles = 0;
    for line in text.lines() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let xyz: Vec<f64> = words.take(3).map(|x| x.parse().unwrap()).collect();
                vertices.push(DVec3::new(xyz[0], xyz[1], xyz[2]));
            }
            Some("f") => triangles += (words.count() as u64).saturating_sub(2),
            _ => {}
        }
    }
    (vertices, triangles)
}

/// `Ok(detail)` or `Err(why)` for one OBJ baked on its own.
fn check_obj(obj: &Path, out: &Path) -> Result<String, String> {
    bake::bake(obj, out, &options()).map_err(|e| format!("bake failed: {e}"))?;
    let pack = formats::pack::Pack::open(out).map_err(|e| e.to_string())?;
    pack.verify_contents().map_err(|e| e.to_string())?;
    let baked: Vec<DVec3> = oracle::world_vertices(&pack)
        .into_iter()
        .map(|v| v.as_dvec3())
        .collect();
    let (expected, expected_triangles) = read_obj(obj);
    let (min, max) = expected
        .iter()
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    let tolerance = 1e-6 * (max - min).length();
    let missing = oracle::one_sided(&expected, &baked);
    let extra = oracle::one_sided(&baked, &expected);
    let baked_triangles = triangles(&pack);
    let detail = format!(
        "{} v lines, {} baked vertices; worst OBJ->baked {missing:.2e}, baked->OBJ {extra:.2e}, \
         tolerance {tolerance:.2e}; {expected_triangles} triangles expected, {baked_triangles} baked",
        expected.len(),
        baked.len()
    );
    match missing <= tolerance && extra <= tolerance && baked_triangles == expected_triangles {
        true => Ok(detail),
        false => Err(detail),
    }
}

#[test]
fn ufbx_objs_bake_to_their_own_vertices_and_faces() {
    let data = corpus::testdata("fbx/ufbx/data");
    let pairs = oracle::ufbx_pairs();
    // The pairs share few OBJs; the other OBJs there (animation frames) are checked the same way.
    let mut objs: Vec<PathBuf> = pairs.iter().map(|(_, obj)| obj.clone()).collect();
    objs.extend(corpus::files(&data, &["obj"]));
    objs.sort();
    objs.dedup();
    println!("{} FBX/OBJ pairs, {} OBJ files", pairs.len(), objs.len());
    let dir = tempfile::tempdir().unwrap();
    oracle::assert_each(
        &objs,
        "OBJ files differ from their own vertices or faces",
        |obj| {
            let name = obj.file_name().unwrap().to_string_lossy().into_owned();
            let out = dir.path().join(format!("{name}.pack"));
            (name, check_obj(obj, &out))
        },
    );
}

const TWO_QUADS: &str = "\
mtllib scene.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 2 0 0
v 3 0 0
v 3 1 0
v 2 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
o left
usemtl red
f 1/1/1 2/2/1 3/3/1 4/4/1
o right
usemtl blue
f 5/1/1 6/2/1 7/3/1 8/4/1
";

const TWO_MATERIALS: &str = "\
newmtl red
Kd 1 0 0
Ns 10
map_Kd -s 1 1 1 textures/Red.png
newmtl blue
Kd 0 0 0.5
Pr 0.25
Pm 1
map_Kd missing.png
";

#[test]
fn mtl_materials_textures_and_a_missing_map_under_allow_missing() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("textures")).unwrap();
    image::RgbaImage::from_pixel(8, 8, image::Rgba([200, 40, 40, 255]))
        .save(dir.path().join("textures/Red.png"))
        .unwrap();
    std::fs::write(dir.path().join("scene.obj"), TWO_QUADS).unwrap();
    std::fs::write(dir.path().join("scene.mtl"), TWO_MATERIALS).unwrap();
    let out = dir.path().join("scene.pack");
    let input = dir.path().join("scene.obj");
    let error = bake::bake(&input, &out, &options())
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("\"missing.png\" (material blue, base colour)")
            && error.contains("scene.obj"),
        "{error}"
    );
    let allow_missing = bake::BakeOptions {
        allow_missing: true,
        ..options()
    };
    let summary = bake::bake(&input, &out, &allow_missing).unwrap();
    assert_eq!(summary.submeshes, 2, "{summary:?}");
    assert_eq!(summary.textures, 2, "Red.png and the checker: {summary:?}");
    assert_eq!(
        summary.missing,
        ["texture \"missing.png\" (material blue, base colour) in scene.obj"]
    );
    let pack = formats::pack::Pack::open(&out).unwrap();
    pack.verify_contents().unwrap();
    let manifest = pack.manifest();
    let material = |name: &str| {
        manifest
            .materials
            .iter()
            .find(|m| m.name == name)
            .unwrap_or_else(|| panic!("no material {name}: {:?}", manifest.materials))
    };
    let (red, blue) = (material("red"), material("blue"));
    assert_eq!(red.base_color_factor, [1.0, 0.0, 0.0, 1.0]);
    assert!(red.base_color.is_some());
    assert_eq!(red.metallic_factor, 0.0);
    let expected = (2.0f32 / 12.0).sqrt().sqrt();
    assert!((red.roughness_factor - expected).abs() < 1e-6, "{red:?}");
    assert_eq!(blue.base_color_factor, [0.0, 0.0, 0.5, 1.0]);
    let checker = &manifest.textures[blue.base_color.expect("a checker") as usize];
    assert!(checker.name.contains("checker"), "{}", checker.name);
    assert_eq!((blue.roughness_factor, blue.metallic_factor), (0.25, 1.0));
    // V is flipped: the corner at vt (0, 0) is at uv (0, 1).
    let mesh = &manifest.meshes[0];
    let vertices = pack.vertices(mesh).unwrap();
    let origin = vertices.iter().find(|v| v.position == [0.0; 3]).unwrap();
    assert_eq!(origin.uv, [0.0, 1.0]);
}

/// (file name, OBJ text, `None` if it must bake or a piece of the expected error).
const HOSTILE: &[(&str, &str, Option<&str>)] = &[
    (
        "missing_index.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
        Some("line 4: face refers to vertex 4, but 3 vertex entries are defined"),
    ),
    (
        "huge_index.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/4611686018427387904 2/1 3/1\n",
        Some("texture coordinate 4611686018427387904"),
    ),
    (
        "relative_index.obj",
        "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n",
        Some("defined before it"),
    ),
    (
        "nan_vertex.obj",
        "v 0 0 0\nv NaN 0 0\nv 0 1 0\nf 1 2 3\n",
        Some("not finite"),
    ),
    ("empty.obj", "", Some("no triangles")),
    (
        "garbage.obj",
        "\u{7f}ELF\u{1}\u{1}\u{0}\u{0}\u{3}>\u{0}",
        Some("binary data"),
    ),
    (
        "points_and_lines.obj",
        "v 0 0 0\nv 1 0 0\nf 1\nl 1 2\n",
        Some("no triangles"),
    ),
    (
        "bad_number.obj",
        "v 0 0 zero\nf 1 1 1\n",
        Some("position parse error"),
    ),
    (
        "escaping_mtllib.obj",
        "mtllib ../../../etc/passwd\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        Some("outside the bake root"),
    ),
    (
        "missing_mtllib.obj",
        "mtllib nowhere.mtl\nusemtl x\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        None,
    ),
    (
        "short_colours.obj",
        "mtllib short.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        None,
    ),
];

/// An MTL tobj would panic on (colours of none or two values), and one the spec allows (one value).
const SHORT_COLOURS: &str = "newmtl a\nKd 0.5\nKs 1 1\nKa\n";

#[test]
fn hostile_objs_fail_cleanly() {
    let malformed = corpus::files(&testdata("malformed"), &["obj"]);
    let dir = tempfile::tempdir().unwrap();
    let models = dir.path().join("models");
    std::fs::create_dir(&models).unwrap();
    std::fs::write(models.join("short.mtl"), SHORT_COLOURS).unwrap();
    let mut inputs = malformed.clone();
    for (name, text, expected) in HOSTILE {
        let path = models.join(name);
        std::fs::write(&path, text).unwrap();
        let out = dir.path().join(format!("{name}.pack"));
        let result = bake::bake(&path, &out, &options());
        match (expected, result) {
            (None, Ok(summary)) => println!("baked    {name}: {:?}", summary.warnings),
            (Some(piece), Err(e)) => {
                let message = e.to_string();
                println!("rejected {name}: {message}");
                assert!(
                    message.contains(piece) && message.contains(name),
                    "{name}: {message}"
                );
            }
            (expected, result) => panic!("{name}: expected {expected:?}, got {result:?}"),
        }
        inputs.push(path);
    }
    let (baked, rejected) = run_all(&inputs, |i, input| {
        let name = input.file_name().unwrap().to_string_lossy().into_owned();
        bake_capped(
            input,
            &name,
            &dir.path().join(format!("capped{i}.pack")),
            Duration::from_secs(10),
        )
    });
    println!(
        "{} OBJ files ({} from malformed/): {baked} baked, {rejected} rejected cleanly",
        inputs.len(),
        malformed.len()
    );
    let expected_baked = HOSTILE.iter().filter(|(_, _, e)| e.is_none()).count();
    assert!(baked >= expected_baked, "{baked} baked");
}
