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
