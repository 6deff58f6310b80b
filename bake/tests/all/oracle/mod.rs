//! Oracles shared by the FBX and OBJ tests: world-space vertices of a pack, a one-sided set distance,
//! and the ufbx sample files paired with their OBJ exports.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use glam::{DVec3, Mat4, Vec3};

/// Every vertex of every object in world space.
pub fn world_vertices<B: AsRef<[u8]>>(pack: &formats::pack::Pack<B>) -> Vec<Vec3> {
    let manifest = pack.manifest();
    let mut out = Vec::new();
    for object in &manifest.objects {
        let Some(instance) = &object.mesh else {
            continue;
        };
        let world_from_object = Mat4::from_cols_array(&object.world_from_object);
        let mesh = &manifest.meshes[instance.mesh as usize];
        for v in pack.vertices(mesh).unwrap() {
            out.push(world_from_object.transform_point3(Vec3::from(v.position)));
        }
    }
    out
}

/// The largest distance from a point of `a` to its nearest point of `b`.
pub fn one_sided(a: &[DVec3], b: &[DVec3]) -> f64 {
    a.iter()
        .map(|p| {
            b.iter()
                .map(|q| p.distance_squared(*q))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
        .sqrt()
}

/// The `.obj` a ufbx test file is checked against: the same name without `_<version>_<ascii|binary>`.
pub fn oracle_of(fbx: &Path) -> Option<PathBuf> {
    let stem = fbx.file_stem()?.to_str()?;
    let (rest, format) = stem.rsplit_once('_')?;
    let (name, version) = rest.rsplit_once('_')?;
    let versioned = matches!(format, "ascii" | "binary") && version.parse::<u32>().is_ok();
    let obj = fbx.with_file_name(format!("{name}.obj"));
    (versioned && obj.is_file()).then_some(obj)
}

/// Every ufbx sample FBX that has an OBJ export, with it, sorted.
pub fn ufbx_pairs() -> Vec<(PathBuf, PathBuf)> {
    let data = super::corpus::testdata("fbx/ufbx/data");
    let mut pairs: Vec<(PathBuf, PathBuf)> = std::fs::read_dir(&data)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "fbx"))
        .filter_map(|fbx| oracle_of(&fbx).map(|obj| (fbx, obj)))
        .collect();
    pairs.sort();
    assert!(
        pairs.len() >= 15,
        "found only {} FBX/OBJ pairs",
        pairs.len()
    );
    pairs
}

/// Runs `check` on every item, printing each outcome, and fails listing every mismatch.
pub fn assert_each<T>(
    items: &[T],
    what: &str,
    check: impl Fn(&T) -> (String, Result<String, String>),
) {
    let mut failures = Vec::new();
    for item in items {
        match check(item) {
            (name, Ok(detail)) => println!("match    {name}: {detail}"),
            (name, Err(why)) => {
                println!("MISMATCH {name}: {why}");
                failures.push(format!("{name}: {why}"));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} {what}:\n{}",
        failures.len(),
        items.len(),
        failures.join("\n")
    );
}
