//! `bake`: the offline, parallel asset pipeline. Scene JSON (or one glTF model) + meshes + textures in,
//! one pack out.
//!
//! Stages ([`bake`]): **plan** (parse the scene and object files, resolve every path inside the root) ->
//! **import** meshes (in parallel, one task per distinct source) -> **terrain** (when the scene has one:
//! height tiles, LOD pyramid and normals, see [`terrain`]) -> **clouds** (when the scene has them: the
//! tiling noise volumes, see [`clouds`]) -> **write** (mesh, terrain and cloud blobs into a temporary
//! file) -> **encode** textures (in parallel, one task per distinct source and role, each also
//! splitting its BC work; in batches under the memory budget, streamed into the pack, see [`encode`])
//! -> **finish** (the manifest, then the file renamed into place). Everything the scene does not
//! reference stays out, everything referenced twice is stored once, and the output is a pure function
//! of the inputs and settings: the same bytes for any thread count, memory budget or cache state.
//!
//! Every product (mesh, terrain, clouds, texture) goes through the content-addressed [`cache`] when
//! one is given; a rebake whose plan and sources are unchanged stops after planning and hashing
//! ([`record`]).

pub mod cache;
mod cached;
pub mod check;
pub mod clouds;
pub mod dump;
pub mod encode;
pub mod ground;
pub mod mesh;
pub mod paths;
pub mod plan;
mod progress;
pub mod record;
pub mod settings;
pub mod shapes;
pub mod terrain;
pub mod texture;
mod write;

// Links the C++ runtime intel_tex_2's kernels need (see Cargo.toml).
use link_cplusplus as _;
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
    /// Folder of the content-addressed cache ([`cache`]); `None` builds everything and keeps nothing.
    pub cache: Option<PathBuf>,
    /// Estimated working bytes of the textures encoded at once ([`encode`]).
    pub memory_budget: u64,
    /// The ambient light the pack asks for; `None` leaves it to the scene (its sky, else the
    /// runtime's default).
    pub ambient: Option<formats::ambient::AmbientChoice>,
}

/// The default [`BakeOptions::memory_budget`]: 2 GiB.
pub const DEFAULT_MEMORY_BUDGET: u64 = 2 << 30;

impl Default for BakeOptions {
    fn default() -> Self {
        BakeOptions {
            root: None,
            threads: None,
            quality: Quality::Release,
            progress: ProgressMode::Hidden,
            allow_missing: false,
            cache: None,
            memory_budget: DEFAULT_MEMORY_BUDGET,
            ambient: None,
        }
    }
}

/// The process's peak resident set so far (`VmHWM` of `/proc/self/status`), bytes; `None` where the
/// system does not say.
pub fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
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
    /// Every product and whether it was reused from the cache or built (and why), sorted.
    pub explained: Vec<cache::Explained>,
    /// The output was already what this bake would write: nothing was built or written.
    pub up_to_date: bool,
    /// Source files hashed to decide `up_to_date`.
    pub checked_files: usize,
    /// Batches the memory budget split the textures into.
    pub texture_batches: usize,
    pub memory_budget: u64,
    /// The process's peak resident set at the end of the bake.
    pub peak_rss: Option<u64>,
}

impl BakeSummary {
    /// Products reused from the cache and products built.
    pub fn reuse_counts(&self) -> (usize, usize) {
        let reused = self
            .explained
            .iter()
            .filter(|e| e.outcome == cache::Outcome::Reused)
            .count();
        (reused, self.explained.len() - reused)
    }
}

impl std::fmt::Display for BakeSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mib = |b: u64| b as f64 / (1024.0 * 1024.0);
        let total: Duration = self.stages.iter().map(|(_, d)| *d).sum();
        if self.up_to_date {
            return write!(
                f,
                "up to date: the plan and all {} source files are unchanged; nothing written ({:.3}s)",
                self.checked_files,
                total.as_secs_f64()
            );
        }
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
        let (reused, built) = self.reuse_counts();
        writeln!(f, "cache: {reused} products reused, {built} built")?;
        let peak = self
            .peak_rss
            .map_or_else(|| "unknown".to_owned(), |b| format!("{:.1} MiB", mib(b)));
        writeln!(
            f,
            "memory: peak RSS {peak}, texture budget {:.0} MiB ({} batches)",
            mib(self.memory_budget),
            self.texture_batches
        )?;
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
    let mut summary = BakeSummary {
        memory_budget: options.memory_budget,
        ..BakeSummary::default()
    };
    let cache = match &options.cache {
        Some(dir) => cache::Cache::open(dir)?,
        None => cache::Cache::disabled(),
    };
    let mut clock = Instant::now();
    let mut lap = |summary: &mut BakeSummary, name: &'static str| {
        let elapsed = clock.elapsed();
        tracing::info!(
            stage = name,
            ms = elapsed.as_secs_f64() * 1e3,
            "bake stage done"
        );
        summary.stages.push((name, elapsed));
        clock = Instant::now();
    };

    progress.stage("plan");
    let root = resolve_root(input, options.root.as_deref())?;
    let input = std::path::absolute(input).map_err(|e| BakeError::new(input, e))?;
    let mut plan = match plan::is_model(&input) {
        true => plan::plan_model(&input, &root)?,
        false => plan::plan_scene(&input, &root, options.allow_missing)?,
    };
    if let Some(ambient) = options.ambient {
        plan.set_ambient(ambient, &input);
    }
    for warning in &plan.warnings {
        progress.warn(warning);
    }
    summary.warnings.extend(plan.warnings.iter().cloned());
    summary.missing.clone_from(&plan.missing);
    summary.source_bytes += plan.description_bytes;
    // What shapes the output besides the plan and the sources (not threads, budget or progress): the
    // root names what the pack calls its meshes and textures.
    let shaping = (options.quality, options.allow_missing, root.dir());
    let record_key = record::key(&input, output, &shaping, &plan);
    let recorded = !options.allow_missing && cache.dir().is_some();
    if recorded && let Some(files) = record::up_to_date(&cache, &record_key, output) {
        lap(&mut summary, "check");
        progress.finish();
        summary.up_to_date = true;
        summary.checked_files = files;
        summary.peak_rss = peak_rss_bytes();
        return Ok(summary);
    }
    lap(&mut summary, "plan");

    let imported = write::import_meshes(&plan, &root, options.allow_missing, &cache, &progress)?;
    for mesh in &imported {
        summary.missing.extend(mesh.missing.iter().cloned());
    }
    lap(&mut summary, "import");
    let terrain = write::bake_terrain(&plan, &root, &cache, &progress)?;
    if terrain.is_some() {
        lap(&mut summary, "terrain");
    }
    let clouds = write::bake_clouds(&plan, &cache, &progress)?;
    if clouds.is_some() {
        lap(&mut summary, "clouds");
    }
    let mut assembled = write::assemble(&plan, imported, terrain, clouds, &root)?;
    for warning in &assembled.warnings {
        progress.warn(warning);
    }
    summary.warnings.extend(assembled.warnings.iter().cloned());
    progress.stage("write");
    let (mut writer, mut manifest) = write::begin_pack(output, &mut assembled)?;
    lap(&mut summary, "write");
    let settings = encode::EncodeSettings {
        quality: options.quality,
        memory_budget: options.memory_budget,
    };
    let encoded = encode::encode_into(
        &mut writer,
        &mut manifest,
        &assembled,
        &settings,
        &root,
        &cache,
        &progress,
    )?;
    lap(&mut summary, "encode");

    progress.stage("finish");
    let counts = (
        manifest.objects.len(),
        manifest.meshes.len(),
        manifest.meshes.iter().map(|m| m.submeshes.len()).sum(),
        manifest.materials.len(),
    );
    summary.pack_bytes = writer
        .finish(manifest)
        .map_err(|e| BakeError::message(e.to_string()))?;
    if recorded {
        record::save(&cache, &record_key, output)?;
    }
    lap(&mut summary, "finish");
    progress.finish();

    (
        summary.objects,
        summary.meshes,
        summary.submeshes,
        summary.materials,
    ) = counts;
    summary.textures = encoded.textures;
    summary.texture_batches = encoded.batches;
    summary.source_bytes += assembled.source_bytes + encoded.source_bytes;
    summary.explained = cache.take_explained();
    summary.peak_rss = peak_rss_bytes();
    Ok(summary)
}
