//! The content-addressed cache through the `bake` binary: a no-op rebake writes nothing, one touched
//! texture rebuilds that texture alone (and the pack equals a bake without the cache), a changed
//! setting or a model's pulled-in buffer is named in `--explain`, a damaged entry is rebuilt, and a
//! change of root (which renames what the pack holds) rewrites the pack.

use std::path::{Path, PathBuf};
use std::process::Command;

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        match entry.file_type().unwrap().is_dir() {
            true => copy_dir(&entry.path(), &target),
            false => {
                std::fs::copy(entry.path(), &target).unwrap();
            }
        }
    }
}

/// A copy of the demo's sources in a fresh folder.
fn demo_copy() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let demo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets_src/demo");
    copy_dir(&demo, &dir.path().join("demo"));
    let scene = dir.path().join("demo/scene.json");
    (dir, scene)
}

/// Runs `bake INPUT -o OUTPUT --explain ARGS...`; returns its explain lines (stdout), failing on a
/// non-zero exit.
fn bake(input: &Path, output: &Path, args: &[&str]) -> Vec<String> {
    let out = Command::new(env!("CARGO_BIN_EXE_bake"))
        .arg(input)
        .arg("-o")
        .arg(output)
        .arg("--explain")
        .args(args)
        .args(match args.contains(&"--quality") {
            true => &[][..],
            false => &["--quality", "fast"][..],
        })
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "bake failed: {stderr}");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(str::to_owned)
        .collect()
}

fn rebuilt(lines: &[String]) -> Vec<&String> {
    lines.iter().filter(|l| l.starts_with("rebuilt ")).collect()
}

/// Changes one pixel of a PNG, keeping it a valid image of the same size.
fn touch_png(path: &Path) {
    let mut image = image::open(path).unwrap().to_rgba8();
    let pixel = image.get_pixel_mut(3, 5);
    pixel.0[0] = pixel.0[0].wrapping_add(97);
    image.save(path).unwrap();
}

#[test]
fn a_noop_rebake_writes_nothing_and_one_touched_texture_rebuilds_only_it() {
    let (dir, scene) = demo_copy();
    let cache = dir.path().join("cache");
    let cache_arg = cache.to_str().unwrap();
    let pack = dir.path().join("demo.pack");

    let first = bake(&scene, &pack, &["--cache", cache_arg]);
    assert!(!first.is_empty());
    assert!(
        first.iter().all(|l| l.starts_with("rebuilt ")),
        "a cold cache reuses nothing: {first:#?}"
    );
    let kinds = ["mesh", "terrain", "clouds", "texture"];
    for kind in kinds {
        assert!(
            first
                .iter()
                .any(|l| l.starts_with(&format!("rebuilt {kind} "))),
            "the demo has a {kind}: {first:#?}"
        );
    }
    let baked = std::fs::read(&pack).unwrap();
    let modified = std::fs::metadata(&pack).unwrap().modified().unwrap();

    // Nothing changed: the plan and the hashes agree, and the pack is not touched.
    let second = bake(&scene, &pack, &["--cache", cache_arg]);
    assert_eq!(second, [format!("up to date {}", pack.display())]);
    assert_eq!(
        std::fs::metadata(&pack).unwrap().modified().unwrap(),
        modified
    );

    // One texture changed: it alone is rebuilt, and the pack is what a bake without a cache makes.
    touch_png(&dir.path().join("demo/textures/ground_albedo.png"));
    let third = bake(&scene, &pack, &["--cache", cache_arg]);
    assert_eq!(
        rebuilt(&third),
        ["rebuilt texture textures/ground_albedo.png (Albedo): changed: source"],
        "{third:#?}"
    );
    assert_eq!(third.len(), first.len());
    let rebaked = std::fs::read(&pack).unwrap();
    assert_ne!(rebaked, baked);
    let fresh = dir.path().join("fresh.pack");
    bake(&scene, &fresh, &["--no-cache"]);
    assert!(std::fs::read(&fresh).unwrap() == rebaked);

    // Another setting: every texture is rebuilt and says why; meshes, terrain and clouds are reused.
    let release = bake(
        &scene,
        &pack,
        &["--cache", cache_arg, "--quality", "release"],
    );
    let textures = first.iter().filter(|l| l.contains(" texture ")).count();
    assert_eq!(rebuilt(&release).len(), textures, "{release:#?}");
    assert!(
        rebuilt(&release)
            .iter()
            .all(|l| l.starts_with("rebuilt texture ") && l.ends_with("changed: quality"))
    );
}

#[test]
fn a_models_pulled_in_buffer_is_part_of_its_key_and_a_damaged_entry_is_rebuilt() {
    let dir = tempfile::tempdir().unwrap();
    let source = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/testdata/gltf/assimp/test/models/glTF2/BoxTextured-glTF");
    copy_dir(&source, &dir.path().join("box"));
    let model = dir.path().join("box/BoxTextured.gltf");
    let cache = dir.path().join("cache");
    let cache_arg = cache.to_str().unwrap();
    let pack = dir.path().join("box.pack");
    bake(&model, &pack, &["--cache", cache_arg]);
    let first = std::fs::read(&pack).unwrap();

    // The buffer's bytes change (one position nudged: a float's lowest bit), the model file does not.
    let bin = dir.path().join("box/BoxTextured0.bin");
    let mut bytes = std::fs::read(&bin).unwrap();
    bytes[0] ^= 1;
    std::fs::write(&bin, &bytes).unwrap();
    let lines = bake(&model, &pack, &["--cache", cache_arg]);
    let rebuilt = rebuilt(&lines);
    assert_eq!(rebuilt.len(), 1, "{lines:#?}");
    assert!(
        rebuilt[0].starts_with("rebuilt mesh BoxTextured.gltf: changed: ")
            && rebuilt[0].ends_with("BoxTextured0.bin (read by the model)"),
        "{}",
        rebuilt[0]
    );
    assert_ne!(std::fs::read(&pack).unwrap(), first);

    // Every stored entry damaged (a byte flipped in the middle): all are rebuilt, the pack unchanged.
    let before = std::fs::read(&pack).unwrap();
    let objects = cache.join("objects");
    let mut damaged = 0;
    for shard in std::fs::read_dir(&objects).unwrap() {
        for entry in std::fs::read_dir(shard.unwrap().path()).unwrap() {
            let path = entry.unwrap().path();
            let mut bytes = std::fs::read(&path).unwrap();
            let middle = bytes.len() / 2;
            bytes[middle] ^= 0x40;
            std::fs::write(&path, &bytes).unwrap();
            damaged += 1;
        }
    }
    assert!(damaged >= 2);
    std::fs::remove_dir_all(cache.join("bakes")).unwrap();
    let lines = bake(&model, &pack, &["--cache", cache_arg]);
    assert!(
        lines
            .iter()
            .all(|l| l.starts_with("rebuilt ") && l.ends_with("its cache entry was damaged")),
        "{lines:#?}"
    );
    assert!(std::fs::read(&pack).unwrap() == before);

    // Another root names the model differently: the pack is rewritten (its parts reused), not kept.
    let root = dir.path().to_str().unwrap();
    let lines = bake(&model, &pack, &["--cache", cache_arg, "--root", root]);
    assert!(lines.iter().all(|l| l.starts_with("reused ")), "{lines:#?}");
    assert!(std::fs::read(&pack).unwrap() != before);
}
