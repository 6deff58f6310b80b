//! What each output was last baked from, so a rebake with nothing changed writes nothing.
//!
//! A bake is a pure function of its plan (everything the scene and object files say, after paths are
//! resolved: the [`Plan`], as its `Debug` text), the options that shape the output, the bytes of
//! every file read after planning (models and what they pull in, textures, height maps) and the
//! versions of what bake generates from code (the procedural terrain's recipe,
//! [`crate::terrain::PROCEDURAL_VERSION`], and the ground's layer textures, [`crate::ground::VERSION`]).
//! The record, keyed by the input, the output, the options, the plan and those versions, lists those files with their blake3 and
//! the header of the pack written. A rebake plans (reading the small description files), re-hashes the
//! listed files (reading them whole: a timestamp is never trusted) and, when all match and the output
//! still carries the recorded header, stops there.
//!
//! Under `--allow-missing` no record is kept (a missing file may turn up, which no hash notices).

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::BakeError;
use crate::cache::{Cache, KeyBuilder};
use crate::plan::Plan;

#[derive(Serialize, Deserialize)]
struct Record {
    files: Vec<(PathBuf, String)>,
    /// The pack's header (it holds the manifest's hash, which holds every blob's) and length.
    header: Vec<u8>,
    length: u64,
}

/// The record's key for baking `input` into `output` with `plan` and the output-shaping `options`
/// (quality; thread count and memory budget do not change the bytes).
pub fn key(input: &Path, output: &Path, options: &impl std::fmt::Debug, plan: &Plan) -> KeyBuilder {
    let output = std::path::absolute(output).unwrap_or_else(|_| output.to_owned());
    KeyBuilder::new("bake")
        .debug("input", &input)
        .debug("output", &output)
        .debug("options", options)
        .debug("plan", plan)
        .debug("terrain recipe", &crate::terrain::PROCEDURAL_VERSION)
        .debug("ground layers", &crate::ground::VERSION)
}

fn record_path(cache: &Cache, key: &KeyBuilder) -> Option<PathBuf> {
    Some(cache.dir()?.join("bakes").join(key.key().hex()))
}

fn pack_header(output: &Path) -> Option<(Vec<u8>, u64)> {
    use std::io::Read;
    let mut file = std::fs::File::open(output).ok()?;
    let length = file.metadata().ok()?.len();
    let mut header = vec![0; formats::pack::HEADER_SIZE];
    file.read_exact(&mut header).ok()?;
    Some((header, length))
}

/// The number of source files checked, when `output` is exactly what baking would write now.
pub fn up_to_date(cache: &Cache, key: &KeyBuilder, output: &Path) -> Option<usize> {
    let bytes = std::fs::read(record_path(cache, key)?).ok()?;
    let record: Record = rmp_serde::from_slice(&bytes).ok()?;
    if pack_header(output)? != (record.header, record.length) {
        return None;
    }
    let unchanged = record.files.par_iter().all(|(path, hash)| {
        crate::cached::file_hash(path).is_ok_and(|now| now.to_hex().as_str() == hash)
    });
    unchanged.then_some(record.files.len())
}

/// Records that `output` was baked from the sources `cache` noted.
pub fn save(cache: &Cache, key: &KeyBuilder, output: &Path) -> Result<(), BakeError> {
    let Some(path) = record_path(cache, key) else {
        return Ok(());
    };
    let (header, length) = pack_header(output)
        .ok_or_else(|| BakeError::new(output, "cannot read the pack just written"))?;
    let record = Record {
        files: cache.take_sources(),
        header,
        length,
    };
    let encoded = rmp_serde::to_vec(&record).expect("plain data encodes");
    crate::cache::write_atomically(&path, &[&encoded])
}
