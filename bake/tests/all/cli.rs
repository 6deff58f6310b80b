//! The `bake` binary on real and hostile input: `bake check` on the original scene, paths escaping the
//! root, a bake killed while it writes, and bad-input reporting.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn testdata(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/testdata")
        .join(relative)
}

/// The binary, with a cache of this test process's own (the user's stays untouched).
fn bake() -> Command {
    static CACHE: std::sync::OnceLock<tempfile::TempDir> = std::sync::OnceLock::new();
    let cache = CACHE.get_or_init(|| tempfile::tempdir().unwrap());
    let mut command = Command::new(env!("CARGO_BIN_EXE_bake"));
    command.env("SCENES_BAKE_CACHE", cache.path());
    command
}

fn text(output: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

/// Every mesh and texture path the scene's object files reference, counted by hand from the JSON with
/// serde_json (independently of `formats::scene`): path -> referencing object names.
fn referenced_assets(
    scene_root: &Path,
    scene: &Path,
) -> std::collections::BTreeMap<String, Vec<String>> {
    let normalise = |raw: &str| raw.replace('\\', "/").trim_start_matches("./").to_string();
    let scene: serde_json::Value = serde_json::from_slice(&std::fs::read(scene).unwrap()).unwrap();
    let mut out = std::collections::BTreeMap::<String, Vec<String>>::new();
    for (name, path) in scene["objects"].as_object().unwrap() {
        let object: serde_json::Value = serde_json::from_slice(
            &std::fs::read(scene_root.join(normalise(path.as_str().unwrap()))).unwrap(),
        )
        .unwrap();
        let components = &object["components"];
        let mut paths: Vec<String> = components["MeshFilter"]["pack"]
            .as_str()
            .map(normalise)
            .into_iter()
            .collect();
        if let Some(textures) = components["MeshRenderer"]["material"]["textures"].as_object() {
            paths.extend(textures.values().filter_map(|v| v.as_str()).map(normalise));
        }
        for p in paths {
            out.entry(p).or_default().push(name.clone());
        }
    }
    out
}

#[test]
fn check_lists_each_missing_asset_of_the_seed_scene_once() {
    let root = testdata("seed-scene");
    let scene = root.join("asset/objects/scene.json");
    let output = bake()
        .arg("check")
        .arg(&scene)
        .arg("--root")
        .arg(&root)
        .output()
        .unwrap();
    let (stdout, stderr) = text(&output);
    assert_eq!(
        output.status.code(),
        Some(1),
        "missing files must fail the check\n{stdout}\n{stderr}"
    );
    assert!(
        !stderr.contains("error"),
        "every object file parses: {stderr}"
    );
    let expected = referenced_assets(&root, &scene);
    assert!(
        expected.len() > 20,
        "the seed scene references {} assets",
        expected.len()
    );
    for (path, users) in &expected {
        let lines: Vec<&str> = stdout
            .lines()
            .filter(|l| l.contains(&format!(" {path} [")))
            .collect();
        assert_eq!(lines.len(), 1, "{path} should be listed once:\n{stdout}");
        assert!(lines[0].starts_with("MISSING"), "{}", lines[0]);
        for user in users {
            assert!(
                lines[0].contains(user.as_str()),
                "{path} should name {user}: {}",
                lines[0]
            );
        }
    }
    let object_files = stdout
        .lines()
        .filter(|l| l.contains("[objectfile;"))
        .count();
    assert_eq!(
        object_files, 39,
        "every object file of scene.json is listed"
    );
    assert!(
        stdout
            .lines()
            .filter(|l| l.contains("[objectfile;"))
            .all(|l| l.starts_with("ok")),
        "{stdout}"
    );
}

#[test]
fn an_empty_object_file_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("scene.json"),
        r#"{"objects":{"Empty":"./test.json"}}"#,
    )
    .unwrap();
    std::fs::copy(
        testdata("seed-scene/asset/objects/test.json"),
        dir.path().join("test.json"),
    )
    .unwrap();
    let stderr = bake_fails(&dir.path().join("scene.json"), &dir.path().join("out.pack"));
    assert!(
        stderr.contains("test.json") && stderr.contains("empty"),
        "{stderr}"
    );
}

/// A scene in a temp root whose one object uses `texture` (a raw path as in the scene files).
fn scene_with_texture(dir: &Path, texture: &str) -> PathBuf {
    let object = format!(
        r#"{{"name":"Ball","components":{{"Transform":{{"position":[0,0,0],"rotation":[0,0,0],"scale":[1,1,1]}},"MeshFilter":{{"shape":"sphere"}},"MeshRenderer":{{"material":{{"textures":{{"material.albedo":"{texture}"}}}}}}}}}}"#
    );
    std::fs::write(dir.join("ball.json"), object).unwrap();
    let scene = dir.join("scene.json");
    std::fs::write(&scene, r#"{"objects":{"Ball":".\\ball.json"}}"#).unwrap();
    scene
}

/// Bakes `input` to `out`, expects a failure that writes nothing, and returns stderr.
fn bake_fails(input: &Path, out: &Path) -> String {
    let output = bake().arg(input).arg("-o").arg(out).output().unwrap();
    assert!(
        !output.status.success(),
        "the bake of {} should fail",
        input.display()
    );
    assert!(!out.exists(), "nothing is written on failure");
    text(&output).1
}

#[test]
fn paths_outside_the_root_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_with_texture(dir.path(), "../../../../../../etc/hostname");
    let stderr = bake_fails(&scene, &dir.path().join("out.pack"));
    assert!(
        stderr.contains("outside the bake root") && stderr.contains("ball.json"),
        "{stderr}"
    );
}

#[test]
fn a_bad_texture_names_the_file_and_who_uses_it() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.png"), b"\x89PNG\r\n\x1a\n not really").unwrap();
    let scene = scene_with_texture(dir.path(), "./bad.png");
    let stderr = bake_fails(&scene, &dir.path().join("out.pack"));
    assert!(
        stderr.contains("bad.png") && stderr.contains("referenced by Ball"),
        "{stderr}"
    );
}

#[test]
fn a_bake_killed_while_writing_leaves_the_previous_pack() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("helmet.pack");
    let model = testdata("gltf/bevy/assets/models/FlightHelmet/FlightHelmet.gltf");
    let run = |out: &Path| {
        bake()
            .arg(&model)
            .arg("-o")
            .arg(out)
            .args(["--quality", "fast"])
            .output()
            .unwrap()
    };
    assert!(run(&out).status.success());
    let previous = std::fs::read(&out).unwrap();

    // Kill the next bake as soon as its temporary pack appears, i.e. while it is writing (without
    // the cache, which would find the pack up to date and write nothing).
    let mut killed_while_writing = 0;
    for _attempt in 0..6 {
        let mut child = bake()
            .arg(&model)
            .arg("-o")
            .arg(&out)
            .args(["--quality", "fast", "--no-cache"])
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let partial = || {
            std::fs::read_dir(dir.path())
                .unwrap()
                .flatten()
                .any(|e| e.file_name().to_string_lossy().ends_with(".partial"))
        };
        let mut writing = false;
        while child.try_wait().unwrap().is_none() {
            if partial() {
                writing = true;
                child.kill().unwrap();
                break;
            }
            std::thread::yield_now();
        }
        let status = child.wait().unwrap();
        if writing && !status.success() {
            killed_while_writing += 1;
        }
        let pack = formats::pack::Pack::open(&out).expect("the previous pack is still readable");
        pack.verify_contents().unwrap();
        assert_eq!(
            std::fs::read(&out).unwrap(),
            previous,
            "killed or finished, the pack is whole"
        );
        for stale in std::fs::read_dir(dir.path()).unwrap().flatten() {
            if stale.file_name().to_string_lossy().ends_with(".partial") {
                std::fs::remove_file(stale.path()).unwrap();
            }
        }
    }
    assert!(
        killed_while_writing > 0,
        "no attempt caught the bake while it was writing"
    );
}

#[test]
fn check_follows_a_models_own_files() {
    let dir = tempfile::tempdir().unwrap();
    let model_dir = dir.path().join("model");
    std::fs::create_dir_all(&model_dir).unwrap();
    let source = testdata("gltf/assimp/test/models/glTF2/BoxTextured-glTF");
    for file in ["BoxTextured.gltf", "BoxTextured0.bin"] {
        std::fs::copy(source.join(file), model_dir.join(file)).unwrap();
    }
    let object =
        r#"{"name":"Box","components":{"MeshFilter":{"pack":".\\model\\BoxTextured.gltf"}}}"#;
    std::fs::write(dir.path().join("box.json"), object).unwrap();
    std::fs::write(
        dir.path().join("scene.json"),
        r#"{"objects":{"Box":"./box.json"}}"#,
    )
    .unwrap();
    let output = bake()
        .arg("check")
        .arg(dir.path().join("scene.json"))
        .output()
        .unwrap();
    let (stdout, _) = text(&output);
    assert_eq!(output.status.code(), Some(1), "{stdout}");
    let line = |path: &str| {
        stdout
            .lines()
            .find(|l| l.contains(&format!(" {path} [")))
            .unwrap_or_else(|| panic!("{path} not listed:\n{stdout}"))
            .to_owned()
    };
    assert!(line("model/BoxTextured.gltf").starts_with("ok"));
    assert!(line("model/BoxTextured0.bin").starts_with("ok"));
    let png = line("model/CesiumLogoFlat.png");
    assert!(
        png.starts_with("MISSING") && png.contains("texture; referenced by Box"),
        "{png}"
    );
}

#[test]
fn a_model_bakes_with_a_root_above_it_and_not_outside_it() {
    let dir = tempfile::tempdir().unwrap();
    let models = testdata("gltf/assimp/test/models/glTF2");
    let model = models.join("BoxTextured-glTF/BoxTextured.gltf");
    let out = dir.path().join("box.pack");
    let ok = bake()
        .arg(&model)
        .arg("-o")
        .arg(&out)
        .arg("--root")
        .arg(&models)
        .output()
        .unwrap();
    assert!(ok.status.success(), "{}", text(&ok).1);
    let outside = bake()
        .arg(&model)
        .arg("-o")
        .arg(&out)
        .arg("--root")
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(!outside.status.success());
    assert!(
        text(&outside).1.contains("outside the bake root"),
        "{}",
        text(&outside).1
    );
}
