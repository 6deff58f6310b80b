//! FBX import against external oracles: ufbx's test files with an `.obj` of the expected geometry, the
//! per-polygon material split and embedded TGAs of `kwxport_test_vcolors`, an ASCII file (`jeep1`), and
//! the FBX corpora (clean error or sane pack, each bake its own capped process).
//!
//! OBJ comparison. The OBJ exports hold the file's raw coordinates (the FBX's own axes and units: Maya's
//! are centimetres). The bake converts to right-handed, Y up, metres, so the test reads the file's axes
//! and unit with ufbx (no conversion) and maps the OBJ's vertices the same way before comparing. Vertices
//! are compared as sets (every OBJ vertex near a baked one and the reverse), within 1e-4 of the bounding
//! box diagonal.

use crate::corpus;
use crate::oracle;

use std::path::Path;
use std::time::Duration;

use corpus::{bake_capped, files, run_all, testdata};

use glam::{DMat3, DVec3, Vec3};

fn bake(input: &Path, out: &Path) -> bake::BakeSummary {
    let options = bake::BakeOptions {
        quality: bake::Quality::Fast,
        threads: Some(1),
        ..bake::BakeOptions::default()
    };
    bake::bake(input, out, &options)
        .unwrap_or_else(|e| panic!("{}: bake failed: {e}", input.display()))
}

fn obj_vertices(path: &Path) -> Vec<DVec3> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .filter_map(|line| line.strip_prefix("v "))
        .map(|rest| {
            let xyz: Vec<f64> = rest
                .split_whitespace()
                .take(3)
                .map(|x| x.parse().unwrap())
                .collect();
            DVec3::new(xyz[0], xyz[1], xyz[2])
        })
        .collect()
}

fn axis(a: ufbx::CoordinateAxis) -> DVec3 {
    use ufbx::CoordinateAxis as A;
    match a {
        A::PositiveX => DVec3::X,
        A::NegativeX => -DVec3::X,
        A::PositiveY => DVec3::Y,
        A::NegativeY => -DVec3::Y,
        A::PositiveZ => DVec3::Z,
        A::NegativeZ => -DVec3::Z,
        A::Unknown => panic!("unknown axis"),
    }
}

/// The file's axes and unit as ufbx reads them, as the map to right-handed, Y up, metres: its right axis
/// to +X, up to +Y, front to +Z, scaled by metres per unit.
fn world_from_file(fbx: &Path) -> DMat3 {
    let bytes = std::fs::read(fbx).unwrap();
    let scene = ufbx::load_memory(&bytes, ufbx::LoadOpts::default()).unwrap();
    let axes = &scene.settings.axes;
    let file_from_world = DMat3::from_cols(axis(axes.right), axis(axes.up), axis(axes.front));
    file_from_world.transpose() * scene.settings.unit_meters
}

/// `Ok(detail)` or `Err(why)` for one FBX against its OBJ.
fn compare_with_obj(fbx: &Path, obj: &Path, dir: &Path) -> Result<String, String> {
    let out = dir.join(format!(
        "{}.pack",
        fbx.file_stem().unwrap().to_string_lossy()
    ));
    let options = bake::BakeOptions {
        quality: bake::Quality::Fast,
        threads: Some(1),
        ..bake::BakeOptions::default()
    };
    bake::bake(fbx, &out, &options).map_err(|e| format!("bake failed: {e}"))?;
    let pack = formats::pack::Pack::open(&out).map_err(|e| e.to_string())?;
    let baked: Vec<DVec3> = oracle::world_vertices(&pack)
        .into_iter()
        .map(|v| v.as_dvec3())
        .collect();
    let world_from_file = world_from_file(fbx);
    let expected: Vec<DVec3> = obj_vertices(obj)
        .into_iter()
        .map(|v| world_from_file * v)
        .collect();
    let (min, max) = expected
        .iter()
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    let tolerance = 1e-4 * (max - min).length();
    let missing = oracle::one_sided(&expected, &baked);
    let extra = oracle::one_sided(&baked, &expected);
    let detail = format!(
        "{} OBJ vertices, {} baked; worst OBJ->baked {missing:.2e}, baked->OBJ {extra:.2e}, tolerance {tolerance:.2e}",
        expected.len(),
        baked.len()
    );
    match missing <= tolerance && extra <= tolerance {
        true => Ok(detail),
        false => Err(detail),
    }
}

#[test]
fn ufbx_files_match_their_obj_positions() {
    let pairs = oracle::ufbx_pairs();
    let dir = tempfile::tempdir().unwrap();
    oracle::assert_each(&pairs, "FBX files differ from their OBJ", |(fbx, obj)| {
        let name = fbx.file_name().unwrap().to_string_lossy().into_owned();
        (name, compare_with_obj(fbx, obj, dir.path()))
    });
}

#[test]
fn kwxport_splits_per_polygon_materials_and_keeps_embedded_tgas() {
    let input =
        testdata("fbx/assimp-nonbsd/test/models-nonbsd/FBX/2013_BINARY/kwxport_test_vcolors.fbx");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("kwxport.pack");
    let summary = bake(&input, &out);
    assert_eq!(summary.submeshes, 3, "{summary:?}");
    assert_eq!(summary.textures, 3, "{summary:?}");
    let pack = formats::pack::Pack::open(&out).unwrap();
    pack.verify_contents().unwrap();
    let manifest = pack.manifest();
    let mut names: Vec<&str> = manifest.textures.iter().map(|t| t.name.as_str()).collect();
    names.sort();
    assert_eq!(
        names,
        [
            "kwxport_test_vcolors.fbx#bottom.tga",
            "kwxport_test_vcolors.fbx#top.tga",
            "kwxport_test_vcolors.fbx#updown.tga"
        ]
    );
    assert!(
        manifest.materials.iter().all(|m| m.base_color.is_some()),
        "every material has its base colour texture: {:?}",
        manifest.materials
    );
}

#[test]
fn jeep1_ascii_bakes() {
    let input = testdata("fbx/assimp-nonbsd/test/models-nonbsd/FBX/2013_ASCII/jeep1.fbx");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("jeep1.pack");
    // Its texture, jeep1.jpg, is not in the corpus: an error naming it, unless --allow-missing.
    let options = |allow_missing| bake::BakeOptions {
        quality: bake::Quality::Fast,
        threads: Some(1),
        allow_missing,
        ..bake::BakeOptions::default()
    };
    let error = bake::bake(&input, &out, &options(false))
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("jeep1.jpg") && error.contains("--allow-missing"),
        "{error}"
    );
    assert!(!out.exists());
    let summary = bake::bake(&input, &out, &options(true)).unwrap();
    assert_eq!(
        summary.missing,
        ["texture \"jeep1.jpg\" (material Material01, base colour) in jeep1.fbx"]
    );
    assert!(summary.submeshes >= 1, "{summary:?}");
    let pack = formats::pack::Pack::open(&out).unwrap();
    pack.verify_contents().unwrap();
    let vertices = oracle::world_vertices(&pack);
    assert!(!vertices.is_empty());
    // Upright: a vehicle is wider and longer than it is tall.
    let (min, max) = vertices
        .iter()
        .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    let size = max - min;
    assert!(
        size.y < size.x.max(size.z),
        "jeep1 is taller than it is long: {size}"
    );
}

const TIME_LIMIT: Duration = Duration::from_secs(10);

#[test]
fn every_fbx_bakes_or_fails_cleanly() {
    let mut inputs = files(&testdata("fbx"), &["fbx"]);
    inputs.extend(files(&testdata("malformed/fbx-ufbx-fuzz"), &["fbx"]));
    assert!(inputs.len() > 150, "found only {} FBX files", inputs.len());
    let dir = tempfile::tempdir().unwrap();
    let (baked, rejected) = run_all(&inputs, |i, input| {
        let name = input.file_name().unwrap().to_string_lossy().into_owned();
        bake_capped(
            input,
            &name,
            &dir.path().join(format!("{i}.pack")),
            TIME_LIMIT,
        )
    });
    println!(
        "{} FBX files: {baked} baked, {rejected} rejected cleanly",
        inputs.len()
    );
}
