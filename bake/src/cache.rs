//! The content-addressed bake cache: every product a bake makes (an encoded texture, an imported mesh,
//! a terrain's tiles, a cloud layer's noise) is stored under the blake3 hash of everything it was made
//! from, so a rebake reuses whatever did not change, across scenes and outputs.
//!
//! A **key** ([`KeyBuilder`]) hashes named fields: the tool and cache version, the product's kind, the
//! source bytes (never a timestamp), the product's canonical settings and, for meshes, the files the
//! model pulled in. The field names and their digests are kept per product name (`names/`), so a miss
//! can say which field changed ([`Outcome::Built`]).
//!
//! An **entry** is a small MessagePack description and raw byte sections (the blobs as the pack stores
//! them), written to a temporary file in the cache folder and renamed into place, so a killed bake
//! never leaves half an entry; a trailing blake3 of the whole entry catches a damaged one, which is
//! then rebuilt like a missing one. Nothing is ever evicted: delete the folder to clear it.
//!
//! Layout: `objects/ab/<64 hex digits>` (entries), `names/<64 hex digits>` (each product name's last
//! fields), `bakes/<64 hex digits>` (what each output was last baked from, see [`crate::record`]).

use std::io::Write;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use crate::BakeError;

/// Part of every key: a new tool version or cache layout rebuilds everything.
pub const TOOL_VERSION: &str = concat!("bake ", env!("CARGO_PKG_VERSION"), "; cache 3");

const MAGIC: &[u8; 8] = b"SCNCACHE";
const LAYOUT_VERSION: u32 = 1;

/// The default cache folder: `$SCENES_BAKE_CACHE`, else `$XDG_CACHE_HOME/scenes/bake`, else
/// `$HOME/.cache/scenes/bake`; `None` when none of them is set.
pub fn default_dir() -> Option<PathBuf> {
    let var = |name| std::env::var_os(name).filter(|v| !v.is_empty());
    if let Some(dir) = var("SCENES_BAKE_CACHE") {
        return Some(dir.into());
    }
    let base = var("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .or_else(|| var("HOME").map(|home| Path::new(&home).join(".cache")))?;
    Some(base.join("scenes").join("bake"))
}

/// A product's key: 32 bytes of blake3.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Key(pub [u8; 32]);

impl Key {
    pub fn hex(&self) -> String {
        blake3::Hash::from_bytes(self.0).to_hex().to_string()
    }
}

/// Builds a [`Key`] from named fields, remembering each field's digest for [`Outcome::Built`]'s reason.
#[derive(Clone, Debug)]
pub struct KeyBuilder {
    hasher: blake3::Hasher,
    fields: Vec<(String, String)>,
}

impl KeyBuilder {
    /// A key for a product of `kind` ("texture", "mesh", ...), versioned by [`TOOL_VERSION`].
    pub fn new(kind: &str) -> Self {
        KeyBuilder {
            hasher: blake3::Hasher::new(),
            fields: Vec::new(),
        }
        .field("tool", TOOL_VERSION.as_bytes())
        .field("kind", kind.as_bytes())
    }

    /// Adds a field; names and values are length-prefixed, so no two field lists hash alike.
    pub fn field(mut self, name: &str, value: &[u8]) -> Self {
        for part in [name.as_bytes(), value] {
            self.hasher.update(&(part.len() as u64).to_le_bytes());
            self.hasher.update(part);
        }
        self.fields
            .push((name.to_owned(), blake3::hash(value).to_hex().to_string()));
        self
    }

    /// A field whose value is its `Debug` text (settings: floats print as their shortest exact form).
    pub fn debug(self, name: &str, value: &impl std::fmt::Debug) -> Self {
        self.field(name, format!("{value:?}").as_bytes())
    }

    pub fn key(&self) -> Key {
        Key(*self.hasher.finalize().as_bytes())
    }
}

/// Why a product was reused or made, for `bake --explain`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    Reused,
    /// Made, because of this (e.g. "its source changed", "not in the cache").
    Built(String),
}

/// One product of a bake and what became of it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Explained {
    pub kind: &'static str,
    pub name: String,
    pub outcome: Outcome,
}

impl std::fmt::Display for Explained {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.outcome {
            Outcome::Reused => write!(f, "reused  {} {}", self.kind, self.name),
            Outcome::Built(why) => write!(f, "rebuilt {} {}: {why}", self.kind, self.name),
        }
    }
}

/// A stored product: its description and its byte sections.
pub struct Entry {
    data: Vec<u8>,
    meta: Range<usize>,
    sections: Vec<Range<usize>>,
}

impl Entry {
    pub fn meta(&self) -> &[u8] {
        &self.data[self.meta.clone()]
    }

    pub fn section(&self, index: usize) -> Option<&[u8]> {
        self.sections.get(index).map(|r| &self.data[r.clone()])
    }

    pub fn sections(&self) -> usize {
        self.sections.len()
    }

    /// Bytes the entry holds in memory.
    pub fn len(&self) -> usize {
        self.data.len()
    }

    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// The description, decoded; `None` when it does not decode (then the entry is rebuilt).
    pub fn decode_meta<T: serde::de::DeserializeOwned>(&self) -> Option<T> {
        rmp_serde::from_slice(self.meta()).ok()
    }

    /// Parses an entry file; `None` when it is damaged or of another layout.
    fn parse(data: Vec<u8>) -> Option<Self> {
        let body = data.len().checked_sub(32)?;
        if blake3::hash(&data[..body]).as_bytes() != &data[body..] {
            return None;
        }
        let mut at = 0usize;
        let mut take = |n: usize| -> Option<Range<usize>> {
            let end = at.checked_add(n).filter(|&end| end <= body)?;
            let range = at..end;
            at = end;
            Some(range)
        };
        let u64_at = |data: &[u8], r: Range<usize>| -> Option<usize> {
            usize::try_from(u64::from_le_bytes(data[r].try_into().ok()?)).ok()
        };
        if data[take(8)?] != MAGIC[..] {
            return None;
        }
        let version = u32::from_le_bytes(data[take(4)?].try_into().ok()?);
        let count = u32::from_le_bytes(data[take(4)?].try_into().ok()?);
        if version != LAYOUT_VERSION {
            return None;
        }
        let meta_len = u64_at(&data, take(8)?)?;
        let meta = take(meta_len)?;
        let mut sections = Vec::new();
        for _ in 0..count {
            let len = u64_at(&data, take(8)?)?;
            sections.push(take(len)?);
        }
        (at == body).then_some(Entry {
            data,
            meta,
            sections,
        })
    }
}

/// The cache a bake reads and fills, and the account of what it reused. Without a folder
/// ([`Cache::disabled`]) every product is built and nothing is stored.
pub struct Cache {
    dir: Option<PathBuf>,
    explained: Mutex<Vec<Explained>>,
    /// Every source file the bake depended on, with its blake3 (for [`crate::record`]).
    sources: Mutex<Vec<(PathBuf, String)>>,
}

/// The fields each product name was last built with (`names/`), to tell what changed.
#[derive(Serialize, Deserialize)]
struct LastFields {
    fields: Vec<(String, String)>,
}

impl Cache {
    /// A cache in `dir`, created if needed.
    pub fn open(dir: &Path) -> Result<Self, BakeError> {
        for sub in ["objects", "names", "bakes"] {
            std::fs::create_dir_all(dir.join(sub))
                .map_err(|e| BakeError::new(&dir.join(sub), format!("cannot create: {e}")))?;
        }
        Ok(Cache {
            dir: Some(dir.to_owned()),
            explained: Mutex::new(Vec::new()),
            sources: Mutex::new(Vec::new()),
        })
    }

    pub fn disabled() -> Self {
        Cache {
            dir: None,
            explained: Mutex::new(Vec::new()),
            sources: Mutex::new(Vec::new()),
        }
    }

    pub fn dir(&self) -> Option<&Path> {
        self.dir.as_deref()
    }

    fn object_path(dir: &Path, key: Key) -> PathBuf {
        let hex = key.hex();
        dir.join("objects").join(&hex[..2]).join(&hex)
    }

    fn name_path(dir: &Path, kind: &str, name: &str) -> PathBuf {
        let id = blake3::hash(format!("{kind}\0{name}").as_bytes());
        dir.join("names").join(id.to_hex().as_str())
    }

    /// Whether an entry for `key` is stored (not whether it is intact: [`Cache::fetch`] checks that).
    pub fn contains(&self, key: Key) -> bool {
        self.dir
            .as_deref()
            .is_some_and(|dir| Self::object_path(dir, key).is_file())
    }

    /// Bytes of the stored entry for `key`, if any (for memory planning before [`Cache::fetch`]).
    pub fn stored_len(&self, key: Key) -> Option<u64> {
        let dir = self.dir.as_deref()?;
        std::fs::metadata(Self::object_path(dir, key))
            .ok()
            .map(|m| m.len())
    }

    /// The product stored under `key`, decoded by `decode` and recorded as reused, or `None`: then the
    /// caller builds it, and the miss is recorded with its reason (which of `key`'s fields changed since
    /// `name` was last built). `decode` may refuse an intact entry with a reason (e.g. a mesh whose
    /// pulled-in files changed).
    pub fn fetch<T>(
        &self,
        kind: &'static str,
        name: &str,
        key: &KeyBuilder,
        decode: impl FnOnce(&Entry) -> Result<T, String>,
    ) -> Option<T> {
        let (outcome, product) = match &self.dir {
            None => (Outcome::Built("no cache".into()), None),
            Some(dir) => {
                let stored = std::fs::read(Self::object_path(dir, key.key()));
                match stored.map(Entry::parse) {
                    Ok(Some(entry)) => match decode(&entry) {
                        Ok(product) => (Outcome::Reused, Some(product)),
                        Err(why) => (Outcome::Built(why), None),
                    },
                    Ok(None) => (Outcome::Built("its cache entry was damaged".into()), None),
                    Err(_) => (
                        Outcome::Built(Self::why_missing(dir, kind, name, key)),
                        None,
                    ),
                }
            }
        };
        self.record(kind, name, outcome);
        product
    }

    /// Records a product made without a cache lookup (e.g. one refused before it could be keyed).
    pub fn record(&self, kind: &'static str, name: &str, outcome: Outcome) {
        self.explained
            .lock()
            .expect("no panics while holding the log")
            .push(Explained {
                kind,
                name: name.to_owned(),
                outcome,
            });
    }

    fn why_missing(dir: &Path, kind: &str, name: &str, key: &KeyBuilder) -> String {
        let last: Option<LastFields> = std::fs::read(Self::name_path(dir, kind, name))
            .ok()
            .and_then(|bytes| rmp_serde::from_slice(&bytes).ok());
        let Some(last) = last else {
            return "not in the cache".into();
        };
        let changed: Vec<&str> = key
            .fields
            .iter()
            .filter(|(field, digest)| !last.fields.iter().any(|(f, d)| f == field && d == digest))
            .map(|(field, _)| field.as_str())
            .collect();
        match changed.is_empty() {
            true => "not in the cache (its entry was removed)".into(),
            false => format!("changed: {}", changed.join(", ")),
        }
    }

    /// Stores a product under `key` atomically (a temporary file renamed into place) and remembers the
    /// fields `name` was built with. Without a folder, does nothing.
    pub fn store(
        &self,
        kind: &str,
        name: &str,
        key: &KeyBuilder,
        meta: &[u8],
        sections: &[&[u8]],
    ) -> Result<(), BakeError> {
        let Some(dir) = &self.dir else {
            return Ok(());
        };
        let path = Self::object_path(dir, key.key());
        let mut body = Vec::with_capacity(24);
        body.extend_from_slice(MAGIC);
        body.extend_from_slice(&LAYOUT_VERSION.to_le_bytes());
        body.extend_from_slice(&(sections.len() as u32).to_le_bytes());
        body.extend_from_slice(&(meta.len() as u64).to_le_bytes());
        let lengths: Vec<[u8; 8]> = sections
            .iter()
            .map(|s| (s.len() as u64).to_le_bytes())
            .collect();
        let mut parts: Vec<&[u8]> = vec![&body, meta];
        for (length, section) in lengths.iter().zip(sections) {
            parts.push(length);
            parts.push(section);
        }
        let mut hasher = blake3::Hasher::new();
        for part in &parts {
            hasher.update(part);
        }
        let hash = hasher.finalize();
        parts.push(hash.as_bytes());
        write_atomically(&path, &parts)?;
        let last = LastFields {
            fields: key.fields.clone(),
        };
        let encoded = rmp_serde::to_vec(&last).expect("strings encode");
        write_atomically(&Self::name_path(dir, kind, name), &[&encoded])
    }

    /// Notes that the bake read `path`, whose bytes hash to `hash`.
    pub fn note_source(&self, path: &Path, hash: &blake3::Hash) {
        let mut sources = self
            .sources
            .lock()
            .expect("no panics while holding the list");
        if !sources.iter().any(|(p, _)| p == path) {
            sources.push((path.to_owned(), hash.to_hex().to_string()));
        }
    }

    /// Every source noted so far, sorted by path.
    pub fn take_sources(&self) -> Vec<(PathBuf, String)> {
        let mut all = std::mem::take(&mut *self.sources.lock().expect("no panics"));
        all.sort();
        all
    }

    /// Everything recorded so far, sorted by kind and name (the order of parallel work is not fixed).
    pub fn take_explained(&self) -> Vec<Explained> {
        let mut all = std::mem::take(&mut *self.explained.lock().expect("no panics"));
        all.sort_by(|a, b| (a.kind, &a.name).cmp(&(b.kind, &b.name)));
        all
    }
}

/// Writes `parts` to a temporary file beside `path`, then renames it over `path`.
pub(crate) fn write_atomically(path: &Path, parts: &[&[u8]]) -> Result<(), BakeError> {
    let dir = path.parent().expect("cache paths have a folder");
    let fail = |e: std::io::Error| BakeError::new(path, format!("cannot write to the cache: {e}"));
    std::fs::create_dir_all(dir).map_err(fail)?;
    let mut temp = tempfile::Builder::new()
        .prefix(".partial.")
        .tempfile_in(dir)
        .map_err(fail)?;
    {
        let mut out = std::io::BufWriter::new(temp.as_file_mut());
        for part in parts {
            out.write_all(part).map_err(fail)?;
        }
        out.flush().map_err(fail)?;
    }
    temp.persist(path).map_err(|e| fail(e.error))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(value: &[u8]) -> KeyBuilder {
        KeyBuilder::new("test")
            .field("source", value)
            .field("settings", b"a")
    }

    #[test]
    fn an_entry_comes_back_as_stored_and_a_damaged_one_is_rebuilt() {
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::open(dir.path()).unwrap();
        let k = key(b"one");
        assert!(
            cache
                .fetch("test", "x", &k, |_| Ok::<(), String>(()))
                .is_none()
        );
        cache
            .store("test", "x", &k, b"meta", &[b"first", b"", b"third"])
            .unwrap();
        let read = cache.fetch("test", "x", &k, |entry| {
            assert_eq!(entry.meta(), b"meta");
            assert_eq!(entry.sections(), 3);
            assert_eq!(entry.section(0), Some(&b"first"[..]));
            assert_eq!(entry.section(1), Some(&b""[..]));
            assert_eq!(entry.section(2), Some(&b"third"[..]));
            assert_eq!(entry.section(3), None);
            Ok::<usize, String>(entry.len())
        });
        assert!(read.is_some_and(|len| len > 13));

        // One flipped byte: the entry is refused, and rebuilt.
        let path = Cache::object_path(dir.path(), k.key());
        let mut bytes = std::fs::read(&path).unwrap();
        bytes[30] ^= 1;
        std::fs::write(&path, &bytes).unwrap();
        assert!(
            cache
                .fetch("test", "x", &k, |_| Ok::<(), String>(()))
                .is_none()
        );
        // Cut short: refused too.
        std::fs::write(&path, &bytes[..20]).unwrap();
        assert!(
            cache
                .fetch("test", "x", &k, |_| Ok::<(), String>(()))
                .is_none()
        );

        let log = cache.take_explained();
        let outcomes: Vec<&Outcome> = log.iter().map(|e| &e.outcome).collect();
        assert_eq!(
            outcomes,
            [
                &Outcome::Built("not in the cache".into()),
                &Outcome::Reused,
                &Outcome::Built("its cache entry was damaged".into()),
                &Outcome::Built("its cache entry was damaged".into()),
            ]
        );
    }

    #[test]
    fn a_miss_names_the_fields_that_changed() {
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::open(dir.path()).unwrap();
        cache.store("test", "x", &key(b"one"), b"", &[]).unwrap();
        assert!(
            cache
                .fetch("test", "x", &key(b"two"), |_| Ok::<(), String>(()))
                .is_none()
        );
        let other = KeyBuilder::new("test")
            .field("source", b"two")
            .field("settings", b"b");
        assert!(
            cache
                .fetch("test", "x", &other, |_| Ok::<(), String>(()))
                .is_none()
        );
        assert!(
            cache
                .fetch("test", "y", &key(b"one"), |_| Ok::<(), String>(()))
                .is_some()
        );
        let log = cache.take_explained();
        assert_eq!(log[0].outcome, Outcome::Built("changed: source".into()));
        assert_eq!(
            log[1].outcome,
            Outcome::Built("changed: source, settings".into())
        );
        // Content-addressed: another name with the same fields reuses the entry.
        assert_eq!(
            (log[2].name.as_str(), &log[2].outcome),
            ("y", &Outcome::Reused)
        );
    }

    #[test]
    fn keys_differ_when_any_field_differs_and_fields_do_not_run_together() {
        let a = KeyBuilder::new("k").field("ab", b"c").key();
        let b = KeyBuilder::new("k").field("a", b"bc").key();
        let c = KeyBuilder::new("j").field("ab", b"c").key();
        assert_ne!(a, b);
        assert_ne!(a, c);
        assert_eq!(a, KeyBuilder::new("k").field("ab", b"c").key());
    }

    #[test]
    fn a_disabled_cache_builds_everything_and_stores_nothing() {
        let cache = Cache::disabled();
        let k = key(b"one");
        cache.store("test", "x", &k, b"m", &[b"s"]).unwrap();
        assert!(
            cache
                .fetch("test", "x", &k, |_| Ok::<(), String>(()))
                .is_none()
        );
        assert_eq!(
            cache.take_explained()[0].outcome,
            Outcome::Built("no cache".into())
        );
    }
}
