//! Bounded memory: a generated scene with more than three times as many source texture bytes as the
//! bake's memory budget bakes with a peak resident set under the budget plus a stated overhead (the
//! process itself, its threads, the meshes and the manifest), and the same pack as an unbounded bake.

use std::path::Path;
use std::process::Command;

/// What a bake's resident set may hold besides the textures in flight (the binary, the allocator's
/// arenas for two threads, the plan and manifest, the pack writer's buffer): with the budget, 1.5 times
/// the measured peak of 31.5 MiB.
const OVERHEAD_MIB: f64 = 15.0;
const BUDGET_MIB: u64 = 32;
const SIDE: u32 = 512;

/// A `SIDE`^2 RGBA PNG of noise (incompressible, so the file is about 1 MiB).
fn noise_png(path: &Path, seed: u64) {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let image = image::RgbaImage::from_fn(SIDE, SIDE, |_, _| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        image::Rgba((state as u32).to_le_bytes())
    });
    image.save(path).unwrap();
}

/// A scene of `count` cubes, each with its own noise albedo.
fn generated_scene(dir: &Path, count: usize) -> u64 {
    std::fs::create_dir_all(dir.join("objects")).unwrap();
    std::fs::create_dir_all(dir.join("textures")).unwrap();
    let mut objects = serde_json::Map::new();
    let mut texture_bytes = 0;
    for i in 0..count {
        let texture = dir.join(format!("textures/noise{i}.png"));
        noise_png(&texture, i as u64 + 1);
        texture_bytes += std::fs::metadata(&texture).unwrap().len();
        let object = serde_json::json!({
            "name": format!("Cube{i}"),
            "components": {
                "Transform": {"position": [i as f32 * 2.0, 0, 0], "rotation": [0, 0, 0], "scale": [1, 1, 1]},
                "MeshFilter": {"shape": "cube"},
                "MeshRenderer": {
                    "material": {"textures": {"material.albedo": format!("./textures/noise{i}.png")}},
                    "shader": "pbr",
                    "drawmode": "triangles"
                }
            },
            "isDeferred": true
        });
        let file = format!("objects/cube{i}.json");
        std::fs::write(dir.join(&file), object.to_string()).unwrap();
        objects.insert(format!("Cube{i}"), format!("./{file}").into());
    }
    let scene = serde_json::json!({ "objects": objects });
    std::fs::write(dir.join("scene.json"), scene.to_string()).unwrap();
    texture_bytes
}

/// Bakes and returns the summary's peak RSS in MiB and the number of texture batches.
fn bake(scene: &Path, pack: &Path, budget_mib: u64) -> (f64, usize) {
    let out = Command::new(env!("CARGO_BIN_EXE_bake"))
        .arg(scene)
        .arg("-o")
        .arg(pack)
        .args(["--no-cache", "--quality", "fast", "--threads", "2"])
        .args(["--memory-budget", &budget_mib.to_string()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{stderr}");
    let line = stderr
        .lines()
        .find(|l| l.starts_with("memory: peak RSS "))
        .unwrap_or_else(|| panic!("no memory line in {stderr}"));
    eprintln!("{line}");
    let words: Vec<&str> = line.split_whitespace().collect();
    let peak: f64 = words[3].parse().unwrap();
    let batches: usize = words[9].trim_start_matches('(').parse().unwrap();
    (peak, batches)
}

#[test]
fn a_scene_three_times_the_budget_bakes_within_the_budget_and_the_stated_overhead() {
    let dir = tempfile::tempdir().unwrap();
    let scene_dir = dir.path().join("scene");
    let texture_bytes = generated_scene(&scene_dir, 100);
    let budget = BUDGET_MIB << 20;
    assert!(
        texture_bytes >= 3 * budget,
        "{texture_bytes} source texture bytes"
    );
    let scene = scene_dir.join("scene.json");
    let bounded = dir.path().join("bounded.pack");
    let (peak, batches) = bake(&scene, &bounded, BUDGET_MIB);
    eprintln!(
        "{:.0} MiB of source textures, budget {BUDGET_MIB} MiB: peak RSS {peak:.1} MiB in {batches} batches",
        texture_bytes as f64 / f64::from(1 << 20)
    );
    assert!(batches > 1);
    assert!(
        peak <= BUDGET_MIB as f64 + OVERHEAD_MIB,
        "peak RSS {peak:.1} MiB over the budget {BUDGET_MIB} MiB + {OVERHEAD_MIB} MiB"
    );
    // The budget changes how the work is split, not what is written.
    let unbounded = dir.path().join("unbounded.pack");
    let (unbounded_peak, one) = bake(&scene, &unbounded, 1 << 20);
    eprintln!("without a budget: peak RSS {unbounded_peak:.1} MiB in {one} batch");
    assert_eq!(one, 1);
    assert!(peak < unbounded_peak, "the budget held less at once");
    assert!(std::fs::read(&bounded).unwrap() == std::fs::read(&unbounded).unwrap());
}
