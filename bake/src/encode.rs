//! The encode stage: every texture of the work list is keyed by its source bytes, looked up in the
//! cache and, when missing, decoded and BC-encoded; results go into the pack in work-list order as each
//! batch finishes, so the bake never holds the whole texture set.
//!
//! Memory: a first pass reads each source once (a worker at a time per file) to hash it and read its
//! size from the header. Textures are then taken in order into batches whose estimated working memory
//! ([`working_bytes`]) stays within the budget (a texture larger than the budget makes a batch of its
//! own); a batch is encoded in parallel, written, and dropped before the next starts. The split does not
//! change the output: the same bytes for any budget and thread count.

use std::borrow::Cow;
use std::path::Path;

use formats::pack::{Manifest, MipLevel, PackWriter, Texture, TextureFormat};
use rayon::prelude::*;

use crate::BakeError;
use crate::cache::Cache;
use crate::cached;
use crate::mesh::{TextureSource, TextureUse};
use crate::paths::Root;
use crate::progress::Progress;
use crate::texture::{self, BcFormat, EncodedTexture, Quality};
use crate::write::Assembled;

/// Largest image file read (the decoder's own limits bound the decoded size).
const MAX_IMAGE_FILE_BYTES: u64 = 1 << 30;

/// Working bytes per source texel while a texture is encoded: the decoded image (at most 8), the f32
/// RGBA copy in filter space (16), the f32 mip chain below it (16 / 3), each level quantised to 8 bits
/// (4 x 4 / 3) and its blocks (at most 16 / 12), and the filters' row buffers; measured by the
/// bounded-memory test (`bake/tests/all/memory.rs`).
pub const WORKING_BYTES_PER_TEXEL: u64 = 40;

/// What the encode stage put into the pack.
#[derive(Debug, Default)]
pub struct Encoded {
    pub textures: usize,
    /// Bytes of the texture sources read.
    pub source_bytes: u64,
    /// Batches the budget split the work into.
    pub batches: usize,
}

fn pack_format(format: BcFormat) -> TextureFormat {
    match format {
        BcFormat::Bc7Srgb => TextureFormat::Bc7RgbaUnormSrgb,
        BcFormat::Bc1Srgb => TextureFormat::Bc1RgbaUnormSrgb,
        BcFormat::Bc3Srgb => TextureFormat::Bc3RgbaUnormSrgb,
        BcFormat::Bc7Linear => TextureFormat::Bc7RgbaUnorm,
        BcFormat::Bc5 => TextureFormat::Bc5RgUnorm,
        BcFormat::Bc4 => TextureFormat::Bc4RUnorm,
    }
}

/// An encoded texture as the pack stores it: its manifest entry (blob unset) and its mips, in one blob.
fn to_pack(name: String, texture: EncodedTexture) -> (Texture, Vec<u8>) {
    let mut data = Vec::with_capacity(texture.mips.iter().map(|m| m.data.len()).sum());
    let mips = texture
        .mips
        .iter()
        .map(|mip| {
            let level = MipLevel {
                offset: data.len() as u64,
                length: mip.data.len() as u64,
            };
            data.extend_from_slice(&mip.data);
            level
        })
        .collect();
    let entry = Texture {
        name,
        format: pack_format(texture.format),
        width: texture.width,
        height: texture.height,
        has_alpha: texture.has_alpha,
        blob: 0,
        mips,
    };
    (entry, data)
}

/// A 64 x 64 magenta and grey checker (8 texels a square) as PNG bytes: a missing albedo texture's
/// stand-in, unmistakable in a render.
fn checker_png() -> Vec<u8> {
    let image = image::RgbaImage::from_fn(64, 64, |x, y| match (x / 8 + y / 8) % 2 {
        0 => image::Rgba([255, 0, 255, 255]),
        _ => image::Rgba([48, 48, 48, 255]),
    });
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut bytes, image::ImageFormat::Png)
        .expect("encoding to memory cannot fail");
    bytes.into_inner()
}

fn read_image(path: &Path) -> Result<Vec<u8>, String> {
    let len = std::fs::metadata(path).map_err(|e| e.to_string())?.len();
    if len > MAX_IMAGE_FILE_BYTES {
        return Err(format!(
            "{len} bytes is over the {MAX_IMAGE_FILE_BYTES}-byte image file limit"
        ));
    }
    std::fs::read(path).map_err(|e| e.to_string())
}

/// Estimated peak bytes of encoding `bytes` (an image file): the file, plus
/// [`WORKING_BYTES_PER_TEXEL`] per texel when its header gives a size; a DDS, which mostly passes
/// through, or a file whose header does not parse (decoding will report it) count their bytes twice.
pub fn working_bytes(bytes: &[u8]) -> u64 {
    let size = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .ok()
        .filter(|_| !bytes.starts_with(b"DDS "))
        .and_then(|reader| reader.into_dimensions().ok());
    let file = bytes.len() as u64;
    match size {
        Some((w, h)) => file + u64::from(w) * u64::from(h) * WORKING_BYTES_PER_TEXEL,
        None => 2 * file,
    }
}

/// One texture of the work list after the first pass.
struct Job<'a> {
    use_: &'a TextureUse,
    users: Vec<&'a str>,
    name: String,
    key: crate::cache::KeyBuilder,
    /// Bytes it holds while it is made: the cached entry's, or [`working_bytes`].
    cost: u64,
    source_bytes: u64,
    source_hash: blake3::Hash,
}

/// A texture's source bytes: read from its file, or borrowed from the model that embeds them.
fn source_bytes<'a>(
    use_: &'a TextureUse,
    root: &Root,
    users: &[&str],
) -> Result<Cow<'a, [u8]>, BakeError> {
    match &use_.source {
        TextureSource::File(path) => read_image(path)
            .map(Cow::Owned)
            .map_err(|e| BakeError::new(path, e).in_root(root).referenced_by(users)),
        TextureSource::Embedded(e) => Ok(Cow::Borrowed(&e.bytes)),
        TextureSource::Checker => Ok(Cow::Owned(checker_png())),
    }
}

fn name_of(use_: &TextureUse, root: &Root) -> String {
    match &use_.source {
        TextureSource::File(path) => root.display(path),
        TextureSource::Embedded(e) => e.label.clone(),
        TextureSource::Checker => "checker (missing texture)".into(),
    }
}

/// The product's name in the cache's account: the texture and, when not its usual one, its role.
fn product_name(name: &str, use_: &TextureUse) -> String {
    format!("{name} ({:?})", use_.role)
}

/// Settings of the encode stage.
pub struct EncodeSettings {
    pub quality: Quality,
    /// Estimated working bytes of the textures in flight at once.
    pub memory_budget: u64,
}

/// Encodes (or reuses) every texture of `assembled` and writes each into `writer`, adding its entry to
/// `manifest.textures` in work-list order.
pub fn encode_into(
    writer: &mut PackWriter,
    manifest: &mut Manifest,
    assembled: &Assembled,
    settings: &EncodeSettings,
    root: &Root,
    cache: &Cache,
    progress: &Progress,
) -> Result<Encoded, BakeError> {
    progress.stage_items("encode", assembled.textures.len());
    let limits = texture::Limits::default();
    // First pass: hash each source, and see what each costs to make.
    let jobs: Vec<Job> = assembled
        .textures
        .par_iter()
        .map(|(use_, users)| {
            let users: Vec<&str> = users.iter().map(String::as_str).collect();
            let bytes = source_bytes(use_, root, &users)?;
            let source_hash = blake3::hash(&bytes);
            if let TextureSource::File(path) = &use_.source {
                cache.note_source(path, &source_hash);
            }
            let key = cached::texture_key(&bytes, use_.role, settings.quality, &limits);
            let cost = match cache.stored_len(key.key()) {
                Some(stored) => stored,
                None => working_bytes(&bytes),
            };
            Ok(Job {
                use_,
                name: name_of(use_, root),
                users,
                key,
                cost,
                source_bytes: bytes.len() as u64,
                source_hash,
            })
        })
        .collect::<Result<_, BakeError>>()?;

    let mut encoded = Encoded::default();
    let mut rest = &jobs[..];
    while !rest.is_empty() {
        let mut taken = 0;
        let mut charged = 0u64;
        while taken < rest.len()
            && (taken == 0 || charged + rest[taken].cost <= settings.memory_budget)
        {
            charged += rest[taken].cost;
            taken += 1;
        }
        let (batch, later) = rest.split_at(taken);
        rest = later;
        let made: Vec<(Texture, Vec<u8>)> = batch
            .par_iter()
            .map(|job| make(job, settings.quality, &limits, root, cache, progress))
            .collect::<Result<_, BakeError>>()?;
        for (mut texture, data) in made {
            texture.blob = writer
                .add_blob(&data)
                .map_err(|e| BakeError::message(e.to_string()))?;
            manifest.textures.push(texture);
        }
        encoded.batches += 1;
    }
    encoded.textures = jobs.len();
    encoded.source_bytes = jobs.iter().map(|j| j.source_bytes).sum();
    Ok(encoded)
}

/// One texture: reused from the cache, or read, encoded and stored.
fn make(
    job: &Job,
    quality: Quality,
    limits: &texture::Limits,
    root: &Root,
    cache: &Cache,
    progress: &Progress,
) -> Result<(Texture, Vec<u8>), BakeError> {
    let product = product_name(&job.name, job.use_);
    let reused = cache.fetch("texture", &product, &job.key, |entry| {
        cached::load_texture(entry, &job.name)
    });
    if let Some(reused) = reused {
        progress.item(&job.name);
        return Ok(reused);
    }
    let bytes = source_bytes(job.use_, root, &job.users)?;
    if blake3::hash(&bytes) != job.source_hash {
        return Err(BakeError::message(format!(
            "{}: changed while the bake ran",
            job.name
        )));
    }
    let texture = texture::encode_bytes(&bytes, job.use_.role, quality, limits).map_err(|e| {
        BakeError::message(format!("{}: {}", job.name, crate::one_line(&e.to_string())))
            .referenced_by(&job.users)
    })?;
    drop(bytes);
    let (texture, data) = to_pack(job.name.clone(), texture);
    cached::store_texture(cache, &product, &job.key, &texture, &data)?;
    progress.item(&job.name);
    Ok((texture, data))
}
