//! `bake`: the offline, parallel asset pipeline. Scene JSON (or one glTF model) + meshes + textures in,
//! one pack out.
//!
//! Stages ([`bake`]): **plan** (parse the scene and object files, resolve every path inside the root) ->
//! **import** meshes (in parallel, one task per distinct source) -> **terrain** (when the scene has one:
//! height tiles, LOD pyramid and normals, see [`terrain`]) -> **clouds** (when the scene has them: the
//! tiling noise volumes, see [`clouds`]) -> **encode** textures (in parallel, one
//! task per distinct source and role; each also splits its BC work) -> **write** (blobs in a fixed order,
//! then the manifest; a temporary file renamed into place). Everything the scene does not reference stays
//! out, everything referenced twice is stored once, and the output is a pure function of the inputs and
//! settings: the same bytes for any thread count.

pub mod check;
pub mod clouds;
pub mod dump;
pub mod mesh;
pub mod paths;
pub mod plan;
mod progress;
pub mod settings;
pub mod shapes;
pub mod terrain;
pub mod texture;
mod write;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

pub use progress::ProgressMode;
pub use texture::Quality;

/// An error that names the file and the problem (and, where it helps, who referenced the file).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BakeError {
    message: String,
}

impl BakeError {
    pub fn new(path: &Path, problem: impl std::fmt::Display) -> Self {
        BakeError {
            message: format!("{}: {problem}", path.display()),
        }
    }

    /// A message that already names its file.
    pub fn message(message: impl Into<String>) -> Self {
        BakeError {
            message: message.into(),
        }
    }

    /// Shows paths inside the root relative to it.
    pub fn in_root(mut self, root: &paths::Root) -> Self {
        let prefix = format!("{}/", root.dir().display());
        self.message = self.message.replace(&prefix, "");
        self
    }

    pub fn referenced_by(mut self, users: &[&str]) -> Self {
        if !users.is_empty() {
            self.message = format!("{} (referenced by {})", self.message, users.join(", "));
        }
        self
    }
}

/// Decoders' messages sometimes end in or contain newlines; an error stays on one line.
pub(crate) fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

impl std::fmt::Display for BakeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for BakeError {}

#[derive(Clone, Debug)]
pub struct BakeOptions {
    /// Folder every input path must stay inside; default: the input file's folder.
    pub root: Option<PathBuf>,
    /// Worker threads; default: all cores.
    pub threads: Option<usize>,
    pub quality: Quality,
    pub progress: ProgressMode,
    /// Missing models become placeholder boxes and missing albedo textures a checker, instead of an
    /// error; each is listed in the summary.
    pub allow_missing: bool,
}

impl Default for BakeOptions {
    fn default() -> Self {
        BakeOptions {
            root: None,
            threads: None,
            quality: Quality::Release,
            progress: ProgressMode::Hidden,
            allow_missing: false,
        }
    }
}

/// What a bake did, for the closing summary.
#[derive(Clone, Debug, Default)]
pub struct BakeSummary {
    pub objects: usize,
    pub meshes: usize,
    pub submeshes: usize,
    pub materials: usize,
    pub textures: usize,
    /// Bytes of every source file read (scene, object files, models, buffers counted once each, images).
    pub source_bytes: u64,
    pub pack_bytes: u64,
    /// (stage, wall time) in order.
    pub stages: Vec<(&'static str, Duration)>,
    pub warnings: Vec<String>,
    /// Files replaced by placeholders (`allow_missing`), e.g. "mesh asset/model/Bed.FBX".
    pub missing: Vec<String>,
}

impl std::fmt::Display for BakeSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mib = |b: u64| b as f64 / (1024.0 * 1024.0);
        writeln!(
            f,
            "baked {} objects, {} meshes ({} sub-meshes), {} materials, {} textures",
            self.objects, self.meshes, self.submeshes, self.materials, self.textures
        )?;
        writeln!(
            f,
            "source {:.2} MiB -> pack {:.2} MiB",
            mib(self.source_bytes),
            mib(self.pack_bytes)
        )?;
        let total: Duration = self.stages.iter().map(|(_, d)| *d).sum();
        let stages: Vec<String> = self
            .stages
            .iter()
            .map(|(name, d)| format!("{name} {:.2}s", d.as_secs_f64()))
            .collect();
        write!(f, "time {:.2}s: {}", total.as_secs_f64(), stages.join(", "))?;
        if !self.warnings.is_empty() {
            write!(f, "\n{} warnings (listed above)", self.warnings.len())?;
        }
        if !self.missing.is_empty() {
            write!(
                f,
                "\n{} missing files replaced by placeholders:",
                self.missing.len()
            )?;
            for entry in &self.missing {
                write!(f, "\n  {entry}")?;
            }
        }
        Ok(())
    }
}

/// The root for `input`: the one given, or the input's folder.
pub fn resolve_root(input: &Path, root: Option<&Path>) -> Result<paths::Root, BakeError> {
    let dir = match root {
        Some(dir) => dir.to_owned(),
        None => input
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_owned(),
    };
    paths::Root::new(&dir).map_err(BakeError::message)
}

/// Bakes `input` (a scene `.json`, or a `.gltf` / `.glb` model) into the pack at `output`.
pub fn bake(input: &Path, output: &Path, options: &BakeOptions) -> Result<BakeSummary, BakeError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads.unwrap_or(0))
        .build()
        .map_err(|e| BakeError::message(format!("cannot start worker threads: {e}")))?;
    pool.install(|| bake_in_pool(input, output, options))
}

fn bake_in_pool(
    input: &Path,
    output: &Path,
    options: &BakeOptions,
) -> Result<BakeSummary, BakeError> {
    let progress = progress::Progress::new(options.progress);
    let mut summary = BakeSummary::default();
    let mut clock = Instant::now();
    let mut lap = |summary: &mut BakeSummary, name: &'static str| {
        summary.stages.push((name, clock.elapsed()));
        clock = Instant::now();
    };

    progress.stage("plan");
    let root = resolve_root(input, options.root.as_deref())?;
    let input = std::path::absolute(input).map_err(|e| BakeError::new(input, e))?;
    let plan = match plan::is_model(&input) {
        true => plan::plan_model(&input, &root)?,
        false => plan::plan_scene(&input, &root, options.allow_missing)?,
    };
    for warning in &plan.warnings {
        progress.warn(warning);
    }
    summary.warnings.extend(plan.warnings.iter().cloned());
    summary.missing.clone_from(&plan.missing);
    summary.source_bytes += plan.description_bytes;
    lap(&mut summary, "plan");

    let imported = write::import_meshes(&plan, &root, options.allow_missing, &progress)?;
    for mesh in &imported {
        summary.missing.extend(mesh.missing.iter().cloned());
    }
    lap(&mut summary, "import");
    let terrain = write::bake_terrain(&plan, &root, &progress)?;
    if terrain.is_some() {
        lap(&mut summary, "terrain");
    }
    let clouds = write::bake_clouds(&plan, &progress);
    if clouds.is_some() {
        lap(&mut summary, "clouds");
    }
    let assembled = write::assemble(&plan, imported, terrain, clouds, &root)?;
    for warning in &assembled.warnings {
        progress.warn(warning);
    }
    summary.warnings.extend(assembled.warnings.iter().cloned());
    let encoded = write::encode_textures(&assembled, options.quality, &root, &progress)?;
    lap(&mut summary, "encode");

    progress.stage("write");
    summary.pack_bytes = write::write_pack(output, &assembled, &encoded)?;
    lap(&mut summary, "write");
    progress.finish();

    summary.objects = assembled.manifest.objects.len();
    summary.meshes = assembled.manifest.meshes.len();
    summary.submeshes = assembled
        .manifest
        .meshes
        .iter()
        .map(|m| m.submeshes.len())
        .sum();
    summary.materials = assembled.manifest.materials.len();
    summary.textures = encoded.len();
    summary.source_bytes +=
        assembled.source_bytes + encoded.iter().map(|t| t.source_bytes).sum::<u64>();
    Ok(summary)
}
