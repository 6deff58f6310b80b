//! FBX import against external oracles: ufbx's test files with an `.obj` of the expected geometry, the
//! per-polygon material split and embedded TGAs of `kwxport_test_vcolors`, an ASCII file (`jeep1`), and
//! the FBX corpora (clean error or sane pack, each bake its own capped process).
//!
//! OBJ comparison. The OBJ exports hold the file's raw coordinates (the FBX's own axes and units: Maya's
//! are centimetres). The bake converts to right-handed, Y up, metres, so the test reads the file's axes
//! and unit with ufbx (no conversion) and maps the OBJ's vertices the same way before comparing. Vertices
//! are compared as sets (every OBJ vertex near a baked one and the reverse), within 1e-4 of the bounding
//! box diagonal.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use glam::{DMat3, DVec3, Mat4, Vec3};

fn testdata(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/testdata")
        .join(relative)
}

fn bake(input: &Path, out: &Path) -> bake::BakeSummary {
    let options = bake::BakeOptions {
        quality: bake::Quality::Fast,
        threads: Some(1),
        ..bake::BakeOptions::default()
    };
    bake::bake(input, out, &options)
        .unwrap_or_else(|e| panic!("{}: bake failed: {e}", input.display()))
}

/// Every vertex of every object in world space.
fn world_vertices<B: AsRef<[u8]>>(pack: &formats::pack::Pack<B>) -> Vec<Vec3> {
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

/// The largest distance from a point of `a` to its nearest point of `b`.
fn one_sided(a: &[DVec3], b: &[DVec3]) -> f64 {
    a.iter()
        .map(|p| {
            b.iter()
                .map(|q| p.distance_squared(*q))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
        .sqrt()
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
    let baked: Vec<DVec3> = world_vertices(&pack)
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
    let missing = one_sided(&expected, &baked);
    let extra = one_sided(&baked, &expected);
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

/// The `.obj` a ufbx test file is checked against: the same name without `_<version>_<ascii|binary>`.
fn oracle_of(fbx: &Path) -> Option<PathBuf> {
    let stem = fbx.file_stem()?.to_str()?;
    let (rest, format) = stem.rsplit_once('_')?;
    let (name, version) = rest.rsplit_once('_')?;
    let versioned = matches!(format, "ascii" | "binary") && version.parse::<u32>().is_ok();
    let obj = fbx.with_file_name(format!("{name}.obj"));
    (versioned && obj.is_file()).then_some(obj)
}

#[test]
fn ufbx_files_match_their_obj_positions() {
    let data = testdata("fbx/ufbx/data");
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
    let dir = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    for (fbx, obj) in &pairs {
        let name = fbx.file_name().unwrap().to_string_lossy();
        match compare_with_obj(fbx, obj, dir.path()) {
            Ok(detail) => println!("match    {name}: {detail}"),
            Err(why) => {
                println!("MISMATCH {name}: {why}");
                failures.push(format!("{name}: {why}"));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} FBX files differ from their OBJ:\n{}",
        failures.len(),
        pairs.len(),
        failures.join("\n")
    );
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
    let summary = bake(&input, &out);
    assert!(summary.submeshes >= 1, "{summary:?}");
    let pack = formats::pack::Pack::open(&out).unwrap();
    pack.verify_contents().unwrap();
    let vertices = world_vertices(&pack);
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

/// Address-space cap for one bake, in KiB (`ulimit -v`).
const MEMORY_CAP_KIB: u64 = 4 << 20;
const TIME_LIMIT: Duration = Duration::from_secs(10);

/// One bake in its own process under the caps: `Ok(true)` baked a valid pack, `Ok(false)` a clean
/// error (exit 1, last line `error: ...` naming the file), `Err` anything else.
fn bake_capped(input: &Path, out: &Path) -> Result<bool, String> {
    let culprit = input.file_name().unwrap().to_string_lossy().into_owned();
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {MEMORY_CAP_KIB}; exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_bake"))
        .arg(input)
        .arg("-o")
        .arg(out)
        .args(["--threads", "1", "--quality", "fast"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| e.to_string())?;
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().map_err(|e| e.to_string())? {
            break status;
        }
        if start.elapsed() > TIME_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("ran for more than {TIME_LIMIT:?}"));
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let mut stderr = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().expect("piped"), &mut stderr)
        .map_err(|e| e.to_string())?;
    match status.code() {
        Some(0) => {
            let pack = formats::pack::Pack::open(out)
                .map_err(|e| format!("baked an unreadable pack: {e}"))?;
            pack.verify_contents()
                .map_err(|e| format!("baked an invalid pack: {e}"))?;
            Ok(true)
        }
        Some(1) => {
            let last = stderr.lines().last().unwrap_or_default();
            match last.starts_with("error: ") && last.contains(&culprit) {
                true => Ok(false),
                false => Err(format!("unclear error message: {stderr}")),
            }
        }
        _ => Err(format!(
            "crashed ({status}): {}",
            stderr.lines().rev().take(3).collect::<Vec<_>>().join(" | ")
        )),
    }
}

fn fbx_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_owned()];
    while let Some(d) = stack.pop() {
        for path in std::fs::read_dir(&d).unwrap().flatten().map(|e| e.path()) {
            if path.is_dir() {
                stack.push(path);
            } else if path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("fbx"))
            {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

#[test]
fn every_fbx_bakes_or_fails_cleanly() {
    let mut inputs = fbx_files(&testdata("fbx"));
    inputs.extend(fbx_files(&testdata("malformed/fbx-ufbx-fuzz")));
    assert!(inputs.len() > 150, "found only {} FBX files", inputs.len());
    let dir = tempfile::tempdir().unwrap();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(input) = inputs.get(i) else { break };
                    let result = bake_capped(input, &dir.path().join(format!("{i}.pack")));
                    results.lock().unwrap().push((input.clone(), result));
                }
            });
        }
    });
    let results = results.into_inner().unwrap();
    let failures: Vec<String> = results
        .iter()
        .filter_map(|(p, r)| r.as_ref().err().map(|e| format!("{}: {e}", p.display())))
        .collect();
    let baked = results.iter().filter(|(_, r)| r == &Ok(true)).count();
    println!(
        "{} FBX files: {baked} baked, {} rejected cleanly, {} failures",
        results.len(),
        results.len() - baked - failures.len(),
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "{} of {} FBX files broke the contract:\n{}",
        failures.len(),
        results.len(),
        failures.join("\n")
    );
}
