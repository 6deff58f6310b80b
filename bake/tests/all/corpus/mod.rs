//! Running a bake on every file of a corpus, each in its own process under a memory cap and a time limit:
//! it must end in a clean error (exit 1, a last line naming the file) or a pack that verifies. Shared by
//! the malformed-input and FBX corpus tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

pub fn testdata(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/testdata")
        .join(relative)
}

/// Address-space cap for one bake, in KiB (`ulimit -v`): far above what a sane input needs.
const MEMORY_CAP_KIB: u64 = 4 << 20;

#[derive(Debug, PartialEq)]
pub enum Outcome {
    Baked,
    Rejected,
}

/// Runs one bake under the caps; `Err` explains a failure of the robustness contract.
/// A clean rejection is exit code 1 with a last line `error: ...` that names `culprit` (a file name).
pub fn bake_capped(
    input: &Path,
    culprit: &str,
    out: &Path,
    time_limit: Duration,
) -> Result<Outcome, String> {
    let mut command = Command::new("sh");
    command
        .arg("-c")
        .arg(format!("ulimit -v {MEMORY_CAP_KIB}; exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_bake"))
        .arg(input)
        .arg("-o")
        .arg(out)
        .args(["--threads", "1", "--quality", "fast", "--no-cache"]);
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
        if start.elapsed() > time_limit {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("hung for more than {time_limit:?}"));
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

pub fn files(dir: &Path, extensions: &[&str]) -> Vec<PathBuf> {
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
pub fn run_all(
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
