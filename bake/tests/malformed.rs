//! Hostile input corpora (../shared/testdata/malformed): every glTF as a model, every PNG and JPEG as the
//! texture of a one-object scene. Each bake runs as its own process under a memory cap and a time limit,
//! and must end in a clean error (exit 1, a message naming the file) or a pack that verifies. A panic, a
//! crash, a hang or running out of the cap fails the test.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn testdata(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/testdata")
        .join(relative)
}

/// Address-space cap for one bake, in KiB (`ulimit -v`): far above what a sane input needs.
const MEMORY_CAP_KIB: u64 = 4 << 20;
const TIME_LIMIT: Duration = Duration::from_secs(60);

#[derive(Debug, PartialEq)]
enum Outcome {
    Baked,
    Rejected,
}

/// Runs one bake under the caps; `Err` explains a failure of the robustness contract.
/// A clean rejection is exit code 1 with a last line `error: ...` that names `culprit` (a file name).
fn bake_capped(input: &Path, culprit: &str, out: &Path) -> Result<Outcome, String> {
    let mut command = Command::new("sh");
    command
        .arg("-c")
        .arg(format!("ulimit -v {MEMORY_CAP_KIB}; exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_bake"))
        .arg(input)
        .arg("-o")
        .arg(out)
        .args(["--threads", "1", "--quality", "fast"]);
    let mut child = command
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
            return Err(format!("hung for more than {TIME_LIMIT:?}"));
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
            Ok(Outcome::Baked)
        }
        Some(1) => {
            let last = stderr.lines().last().unwrap_or_default();
            match last.starts_with("error: ") && last.contains(culprit) {
                true => Ok(Outcome::Rejected),
                false => Err(format!("unclear error message: {stderr}")),
            }
        }
        _ => Err(format!(
            "crashed ({status}): {}",
            stderr.lines().rev().take(3).collect::<Vec<_>>().join(" | ")
        )),
    }
}

fn files(dir: &Path, extensions: &[&str]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_owned()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap().flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else if path
                .extension()
                .is_some_and(|e| extensions.contains(&e.to_string_lossy().to_lowercase().as_str()))
            {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// Runs `job` over `inputs` on two threads; returns (baked, rejected) or panics listing every failure.
fn run_all(
    inputs: &[PathBuf],
    job: impl Fn(usize, &Path) -> Result<Outcome, String> + Sync,
) -> (usize, usize) {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(input) = inputs.get(i) else { break };
                    let result = job(i, input);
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
    assert!(
        failures.is_empty(),
        "{} of {} inputs broke the contract:\n{}",
        failures.len(),
        inputs.len(),
        failures.join("\n")
    );
    let baked = results
        .iter()
        .filter(|(_, r)| r.as_ref().ok() == Some(&Outcome::Baked))
        .count();
    (baked, results.len() - baked)
}

#[test]
fn malformed_gltf_gives_clean_errors_or_sane_packs() {
    let mut inputs = Vec::new();
    for corpus in [
        "malformed/gltf-validator",
        "malformed/gltf-assimp",
        "malformed/gltf-tinygltf",
    ] {
        inputs.extend(files(&testdata(corpus), &["gltf", "glb"]));
    }
    assert!(inputs.len() > 250, "found only {} glTF files", inputs.len());
    let dir = tempfile::tempdir().unwrap();
    let (baked, rejected) = run_all(&inputs, |i, input| {
        let name = input.file_name().unwrap_or_default().to_string_lossy();
        bake_capped(input, &name, &dir.path().join(format!("{i}.pack")))
    });
    println!(
        "{} glTF inputs: {baked} baked, {rejected} rejected cleanly",
        inputs.len()
    );
}

#[test]
fn malformed_images_give_clean_errors_or_sane_packs() {
    let mut inputs = files(&testdata("malformed/png"), &["png"]);
    inputs.extend(files(&testdata("malformed/jpeg"), &["jpg", "jpeg"]));
    assert!(inputs.len() > 150, "found only {} images", inputs.len());
    let dir = tempfile::tempdir().unwrap();
    let (baked, rejected) = run_all(&inputs, |i, image| {
        let root = dir.path().join(format!("scene{i}"));
        std::fs::create_dir_all(&root).unwrap();
        let ext = image.extension().unwrap().to_string_lossy();
        std::fs::copy(image, root.join(format!("texture.{ext}"))).unwrap();
        let object = format!(
            r#"{{"name":"Ball","components":{{"Transform":{{"position":[0,0,0],"rotation":[0,0,0],"scale":[1,1,1]}},"MeshFilter":{{"shape":"sphere"}},"MeshRenderer":{{"material":{{"textures":{{"material.albedo":"./texture.{ext}"}}}}}}}}}}"#
        );
        std::fs::write(root.join("ball.json"), object).unwrap();
        std::fs::write(
            root.join("scene.json"),
            r#"{"objects":{"Ball":"./ball.json"}}"#,
        )
        .unwrap();
        bake_capped(
            &root.join("scene.json"),
            &format!("texture.{ext}"),
            &root.join("out.pack"),
        )
    });
    println!(
        "{} images: {baked} baked, {rejected} rejected cleanly",
        inputs.len()
    );
    assert!(
        rejected >= 14,
        "PngSuite's 14 corrupt x*.png files must be rejected (rejected {rejected})"
    );
}

/// Errors in what the importer reads are refused with a message that says which rule broke (the glTF
/// validator's code for each file is in its .report.json beside it).
#[test]
fn structural_gltf_errors_are_refused() {
    let cases = [
        ("node/node_loop.gltf", "cycle"),
        ("node/node_parent_override.gltf", "more than one parent"),
        ("node/matrix_trs.gltf", "both a matrix and TRS"),
        ("node/rotation_non_unit.gltf", "not a unit quaternion"),
        // Its first error found is the extra parent (it also lists a non-root in its scene).
        ("node/node_loop_scene.gltf", "more than one parent"),
        ("glb/chunk_too_big.glb", "GLB"),
        ("glb/two_empty_bin_chunks.glb", "BIN"),
        ("glb/unaligned_chunk.glb", "not a multiple of 4"),
        ("asset/1_0_version.gltf", "is not 2.x"),
        ("asset/min_version_invalid.gltf", "minVersion"),
        ("buffer_view/invalid_stride_multiple.gltf", "byteStride"),
        ("buffer_view/invalid_stride_too_big.gltf", "byteStride"),
        ("mesh_data/joints_no_weights.gltf", "bufferView"),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (file, expected) in cases {
        let input = testdata("malformed/gltf-validator/test/base/data").join(file);
        let options = bake::BakeOptions {
            threads: Some(1),
            quality: bake::Quality::Fast,
            ..Default::default()
        };
        let error = bake::bake(&input, &dir.path().join("out.pack"), &options)
            .expect_err(file)
            .to_string();
        assert!(
            error.contains(expected),
            "{file}: expected {expected:?} in {error:?}"
        );
    }
}
