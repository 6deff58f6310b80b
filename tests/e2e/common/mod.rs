//! Shared helpers of the end-to-end tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// A path under ../shared/testdata (tests read real files written by others from there).
pub fn testdata(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/testdata")
        .join(relative)
}

/// Bakes `input` into `output` with the given thread count and quality; panics with the bake's message.
pub fn bake(
    input: &Path,
    output: &Path,
    threads: usize,
    quality: bake::Quality,
) -> bake::BakeSummary {
    let options = bake::BakeOptions {
        threads: Some(threads),
        quality,
        ..bake::BakeOptions::default()
    };
    bake::bake(input, output, &options)
        .unwrap_or_else(|e| panic!("bake of {} failed: {e}", input.display()))
}

/// The demo scene baked once per test binary (2 threads, fast BC7) into Cargo's scratch folder for
/// tests: its 4097^2 terrain makes each bake take seconds.
pub fn demo_pack() -> runtime::Pack<runtime::Mmap> {
    static BAKED: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    let path = BAKED.get_or_init(|| {
        let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("e2e-demo.pack");
        bake(&scenes::demo::demo_scene(), &out, 2, bake::Quality::Fast);
        out
    });
    runtime::Pack::open(path).unwrap()
}

/// The GPU for tests that also render, or `None` (with a note) when there is none and `CI` is not set;
/// under CI a missing adapter fails the test.
pub fn gpu() -> Option<runtime::Gpu> {
    match runtime::Gpu::headless() {
        Ok(gpu) => Some(gpu),
        Err(e) if std::env::var_os("CI").is_some() => {
            panic!("CI must have a GPU adapter (lavapipe): {e}")
        }
        Err(e) => {
            eprintln!("no GPU, render not checked: {e}");
            None
        }
    }
}

/// Renders `pack` from `camera` ("x,y,z,yaw,pitch") at `size` with the default settings, asserting the
/// HDR frame is finite; `None` when there is no GPU outside CI (see [`gpu`]). Returns the renderer's
/// features and the frame.
pub fn render_finite<B: AsRef<[u8]>>(
    pack: &formats::pack::Pack<B>,
    camera: &str,
    size: (u32, u32),
) -> Option<(Vec<&'static str>, runtime::headless::Frame)> {
    let gpu = gpu()?;
    let settings = runtime::RenderSettings::default();
    let mut renderer =
        runtime::Renderer::new(&gpu, pack, settings, runtime::headless::OUTPUT_FORMAT, size)
            .unwrap();
    let frame = runtime::headless::render(
        &gpu,
        &mut renderer,
        &runtime::Camera::parse(camera).unwrap(),
        1,
    );
    assert_eq!(
        frame.first_non_finite(),
        None,
        "non-finite HDR value (x, y, channel)"
    );
    Some((renderer.features(), frame))
}

/// Runs `blender -b --factory-startup --python tools/blender/SCRIPT -- ARGS` and panics with its output
/// when it fails; `None` (with a note) where Blender is not installed and `CI` is not set (under CI,
/// which installs it, a missing Blender fails the test).
pub fn blender(script: &str, args: &[&std::ffi::OsStr]) -> Option<()> {
    if std::process::Command::new("blender")
        .arg("--version")
        .output()
        .is_err()
    {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must have Blender (.ci/run installs it: apt-get install blender)"
        );
        eprintln!("no blender: {script} not run, its test not checked");
        return None;
    }
    let script = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tools/blender")
        .join(script);
    let output = std::process::Command::new("blender")
        .args([
            "-b",
            "--factory-startup",
            "--python-exit-code",
            "1",
            "--python",
        ])
        .arg(&script)
        .arg("--")
        .args(args)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{} failed:\n{}\n{}",
        script.display(),
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    Some(())
}
