//! The validating reader. Nothing in a pack is trusted: [`Pack::from_bytes`] checks the header, the
//! manifest hash, and every index, offset, length, count and enum; only then are slices handed out.
//! This is the one place where bytes become typed data (`bytemuck`, checked) and where the file is mapped.

use std::path::{Path, PathBuf};

use super::{
    BLOB_ALIGN, CloudLayer, FORMAT_VERSION, HEADER_SIZE, Header, IndexFormat, LodLevel, MAGIC,
    MAX_MANIFEST_BYTES, Manifest, Mesh, Terrain, Texture, TextureChannel, TextureFormat, Vertex,
    short_hash,
};

/// Largest texture side a pack may declare, in texels (wgpu's guaranteed 2D limit is 8192; BC data of
/// larger sides is still carried, the runtime decides).
const MAX_TEXTURE_SIDE: u32 = 16384;

#[derive(Debug, thiserror::Error)]
pub enum PackError {
    #[error("{}: {error}", path.display())]
    Io {
        path: PathBuf,
        error: std::io::Error,
    },
    #[error("{}: {error}", path.display())]
    At {
        path: PathBuf,
        error: Box<PackError>,
    },
    #[error("not a pack: {0}")]
    NotAPack(&'static str),
    #[error(
        "pack format version {found} is not supported (this build reads version {FORMAT_VERSION})"
    )]
    Version { found: u32 },
    #[error("file is {actual} bytes but its header says {expected}: truncated or extended")]
    Length { expected: u64, actual: u64 },
    #[error("manifest range {offset}+{len} is outside the file")]
    ManifestRange { offset: u64, len: u64 },
    #[error("manifest hash mismatch: the manifest is corrupt")]
    ManifestHash,
    #[error("manifest does not decode: {0}")]
    ManifestDecode(String),
    #[error("invalid manifest: {0}")]
    Invalid(String),
    #[error("blob {blob}: contents do not match their hash")]
    BlobHash { blob: u32 },
    #[error("blob {blob} is not aligned in memory for {what}")]
    Misaligned { blob: u32, what: &'static str },
}

type Result<T> = std::result::Result<T, PackError>;

fn invalid(message: String) -> PackError {
    PackError::Invalid(message)
}

/// The cloud layer's noise as stored in the pack (layouts in [`CloudLayer`]), ready to upload as it is.
#[derive(Clone, Copy, Debug)]
pub struct CloudNoise<'a> {
    /// `shape_size^3` R8Unorm texels.
    pub shape: &'a [u8],
    /// `detail_size^3` R8Unorm texels.
    pub detail: &'a [u8],
    /// `weather_size^2` Rg8Unorm texels.
    pub weather: &'a [u8],
}

/// A validated pack over any byte storage: a memory mapping (`Pack::open`), a `Vec<u8>`, or a slice.
#[derive(Debug)]
pub struct Pack<B: AsRef<[u8]>> {
    bytes: B,
    manifest: Manifest,
}

impl Pack<memmap2::Mmap> {
    /// Maps `path` read-only and validates it.
    pub fn open(path: &Path) -> Result<Self> {
        let io = |error| PackError::Io {
            path: path.to_owned(),
            error,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        // SAFETY: the mapping is read-only and private to this process; the pack format tells writers to
        // replace a pack by renaming a new file over it, never by writing into it, so the mapped bytes do
        // not change under us. Every byte is still validated before use, so even a concurrent writer could
        // at worst produce garbage values, not out-of-bounds access.
        let map = unsafe { memmap2::Mmap::map(&file) }.map_err(io)?;
        Pack::from_bytes(map).map_err(|e| PackError::At {
            path: path.to_owned(),
            error: Box::new(e),
        })
    }
}

impl<B: AsRef<[u8]>> Pack<B> {
    pub fn from_bytes(bytes: B) -> Result<Self> {
        let manifest = validate(bytes.as_ref())?;
        Ok(Pack { bytes, manifest })
    }

    pub fn manifest(&self) -> &Manifest {
        &self.manifest
    }

    /// The whole file.
    pub fn bytes(&self) -> &[u8] {
        self.bytes.as_ref()
    }

    /// The bytes of blob `index`.
    pub fn blob(&self, index: u32) -> Result<&[u8]> {
        let blob = self
            .manifest
            .blobs
            .get(index as usize)
            .ok_or_else(|| invalid(format!("blob {index} does not exist")))?;
        // Ranges were checked by `validate`.
        Ok(&self.bytes()[blob.offset as usize..(blob.offset + blob.length) as usize])
    }

    /// A mesh's vertices, cast in place (no copy).
    pub fn vertices(&self, mesh: &Mesh) -> Result<&[Vertex]> {
        bytemuck::try_cast_slice(self.blob(mesh.vertex_blob)?).map_err(|_| PackError::Misaligned {
            blob: mesh.vertex_blob,
            what: "vertices",
        })
    }

    /// A mesh's index bytes, in `mesh.index_format`.
    pub fn index_bytes(&self, mesh: &Mesh) -> Result<&[u8]> {
        self.blob(mesh.index_blob)
    }

    /// Indices widened to u32 (for tools and tests; the runtime uploads `index_bytes` as they are).
    pub fn indices_u32(&self, mesh: &Mesh) -> Result<Vec<u32>> {
        let bytes = self.index_bytes(mesh)?;
        Ok(match mesh.index_format {
            IndexFormat::U16 => bytes
                .chunks_exact(2)
                .map(|c| u32::from(u16::from_le_bytes([c[0], c[1]])))
                .collect(),
            IndexFormat::U32 => bytes
                .chunks_exact(4)
                .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                .collect(),
        })
    }

    /// The BC blocks of one mip level.
    pub fn mip(&self, texture: &Texture, level: usize) -> Result<&[u8]> {
        let mip = texture
            .mips
            .get(level)
            .ok_or_else(|| invalid(format!("texture {}: no mip level {level}", texture.name)))?;
        let blob = self.blob(texture.blob)?;
        Ok(&blob[mip.offset as usize..(mip.offset + mip.length) as usize])
    }

    /// The terrain's height samples as one row-major `width x height` grid, put together from its tiles
    /// (for tools and tests; the runtime uploads the tiles as they are).
    pub fn height_samples(&self, terrain: &Terrain) -> Result<Vec<u16>> {
        let h = &terrain.height_map;
        let mut samples = vec![0u16; h.width as usize * h.height as usize];
        for (i, &blob) in h.tiles.iter().enumerate() {
            let (origin, size) = h.tile_rect(i as u32);
            let bytes = self.blob(blob)?;
            for (row, chunk) in bytes.chunks_exact(size[0] as usize * 2).enumerate() {
                let start = (origin[1] as usize + row) * h.width as usize + origin[0] as usize;
                for (sample, b) in samples[start..].iter_mut().zip(chunk.chunks_exact(2)) {
                    *sample = u16::from_le_bytes([b[0], b[1]]);
                }
            }
        }
        Ok(samples)
    }

    /// The nodes of one LOD level: `[lowest, highest, geometric error, 0]` (see `LodLevel`), decoded
    /// (for tools and tests; the runtime uploads the blob as it is).
    pub fn lod_nodes(&self, level: &LodLevel) -> Result<Vec<[f32; 4]>> {
        Ok(self
            .blob(level.blob)?
            .chunks_exact(super::LOD_NODE_BYTES as usize)
            .map(|node| {
                std::array::from_fn(|k| {
                    f32::from_le_bytes(node[4 * k..4 * k + 4].try_into().expect("4 bytes"))
                })
            })
            .collect())
    }

    /// The cloud layer's shape volume, detail volume and weather map (their lengths were checked
    /// against the settings by `from_bytes`).
    pub fn cloud_noise(&self, clouds: &CloudLayer) -> Result<CloudNoise<'_>> {
        Ok(CloudNoise {
            shape: self.blob(clouds.shape)?,
            detail: self.blob(clouds.detail)?,
            weather: self.blob(clouds.weather)?,
        })
    }

    /// Reads every blob: checks its hash, that every index stays inside its sub-mesh and that vertex
    /// data is finite. `from_bytes` does not do this because it touches the whole file.
    pub fn verify_contents(&self) -> Result<()> {
        for (index, blob) in self.manifest.blobs.iter().enumerate() {
            let bytes = self.blob(index as u32)?;
            if blake3::hash(bytes).as_bytes() != &blob.hash {
                return Err(PackError::BlobHash { blob: index as u32 });
            }
            debug_assert_eq!(bytes.len() as u64, blob.length);
        }
        for (m, mesh) in self.manifest.meshes.iter().enumerate() {
            let vertices = self.vertices(mesh)?;
            if let Some(v) = vertices.iter().position(|v| !vertex_is_finite(v)) {
                return Err(invalid(format!(
                    "mesh {m} ({}): vertex {v} is not finite",
                    mesh.name
                )));
            }
            let indices = self.indices_u32(mesh)?;
            for (s, sub) in mesh.submeshes.iter().enumerate() {
                let range = sub.first_index as usize..(sub.first_index + sub.index_count) as usize;
                if let Some(&bad) = indices[range].iter().find(|&&i| i >= sub.vertex_count) {
                    return Err(invalid(format!(
                        "mesh {m} ({}): sub-mesh {s} has index {bad} but {} vertices",
                        mesh.name, sub.vertex_count
                    )));
                }
            }
        }
        Ok(())
    }
}

fn vertex_is_finite(v: &Vertex) -> bool {
    v.position
        .iter()
        .chain(&v.normal)
        .chain(&v.tangent)
        .chain(&v.uv)
        .all(|x| x.is_finite())
}

fn validate(bytes: &[u8]) -> Result<Manifest> {
    if bytes.len() < HEADER_SIZE {
        return Err(PackError::NotAPack("shorter than the header"));
    }
    let header: Header = bytemuck::pod_read_unaligned(&bytes[..HEADER_SIZE]);
    if header.magic != MAGIC {
        return Err(PackError::NotAPack("wrong magic bytes"));
    }
    if header.version != FORMAT_VERSION {
        return Err(PackError::Version {
            found: header.version,
        });
    }
    if header.header_size as usize != HEADER_SIZE {
        return Err(invalid(format!(
            "header size {} (expected {HEADER_SIZE})",
            header.header_size
        )));
    }
    let file_len = bytes.len() as u64;
    if header.total_len != file_len {
        return Err(PackError::Length {
            expected: header.total_len,
            actual: file_len,
        });
    }
    let manifest_end = header.manifest_offset.checked_add(header.manifest_len);
    if header.manifest_offset < HEADER_SIZE as u64
        || header.manifest_len > MAX_MANIFEST_BYTES
        || manifest_end.is_none_or(|end| end > file_len)
    {
        return Err(PackError::ManifestRange {
            offset: header.manifest_offset,
            len: header.manifest_len,
        });
    }
    let manifest_bytes = &bytes
        [header.manifest_offset as usize..(header.manifest_offset + header.manifest_len) as usize];
    if short_hash(manifest_bytes) != header.manifest_hash {
        return Err(PackError::ManifestHash);
    }
    let manifest: Manifest = rmp_serde::from_slice(manifest_bytes)
        .map_err(|e| PackError::ManifestDecode(e.to_string()))?;
    validate_manifest(&manifest, header.manifest_offset)?;
    Ok(manifest)
}

/// Checks every cross-reference and range of the manifest; `blob_limit` is where the blob area ends.
fn validate_manifest(m: &Manifest, blob_limit: u64) -> Result<()> {
    let mut previous_end = HEADER_SIZE as u64;
    for (i, blob) in m.blobs.iter().enumerate() {
        let end = blob.offset.checked_add(blob.length);
        if blob.offset % BLOB_ALIGN != 0
            || blob.offset < previous_end
            || end.is_none_or(|end| end > blob_limit)
        {
            return Err(invalid(format!(
                "blob {i} at {}+{} is misaligned, overlapping or outside the blob area",
                blob.offset, blob.length
            )));
        }
        previous_end = blob.offset + blob.length;
    }
    let blob_len = |index: u32, what: &str| -> Result<u64> {
        m.blobs
            .get(index as usize)
            .map(|b| b.length)
            .ok_or_else(|| invalid(format!("{what}: blob {index} does not exist")))
    };
    for (t, texture) in m.textures.iter().enumerate() {
        validate_texture(texture, blob_len(texture.blob, &format!("texture {t}"))?)
            .map_err(|e| invalid(format!("texture {t} ({}): {e}", texture.name)))?;
    }
    for (i, material) in m.materials.iter().enumerate() {
        validate_material(m, material)
            .map_err(|e| invalid(format!("material {i} ({}): {e}", material.name)))?;
    }
    for (i, mesh) in m.meshes.iter().enumerate() {
        let vertex_bytes = blob_len(mesh.vertex_blob, &format!("mesh {i}"))?;
        let index_bytes = blob_len(mesh.index_blob, &format!("mesh {i}"))?;
        validate_mesh(mesh, vertex_bytes, index_bytes)
            .map_err(|e| invalid(format!("mesh {i} ({}): {e}", mesh.name)))?;
    }
    for (i, object) in m.objects.iter().enumerate() {
        validate_object(m, object)
            .map_err(|e| invalid(format!("object {i} ({}): {e}", object.name)))?;
    }
    if let Some(terrain) = &m.terrain {
        validate_terrain(m, terrain)
            .map_err(|e| invalid(format!("terrain ({}): {e}", terrain.name)))?;
    }
    if let Some(sky) = &m.sky {
        validate_sky(m, sky).map_err(|e| invalid(format!("sky ({}): {e}", sky.name)))?;
    }
    if let Some(ocean) = &m.ocean {
        let problems = ocean.problems();
        if !problems.is_empty() {
            return Err(invalid(format!(
                "ocean ({}): {}",
                ocean.name,
                problems.join("; ")
            )));
        }
    }
    if let Some(clouds) = &m.clouds {
        validate_clouds(m, clouds)
            .map_err(|e| invalid(format!("clouds ({}): {e}", clouds.settings.name)))?;
    }
    for (i, camera) in m.cameras.iter().enumerate() {
        validate_camera(camera)
            .map_err(|e| invalid(format!("camera {i} ({}): {e}", camera.name)))?;
        if m.cameras[..i].iter().any(|c| c.name == camera.name) {
            return Err(invalid(format!(
                "camera {i}: the name \"{}\" is used twice",
                camera.name
            )));
        }
    }
    Ok(())
}

/// Largest height map side, samples: a quadtree of 2^16 quads a side.
const MAX_HEIGHT_MAP_SIDE: u32 = (1 << 16) + 1;

fn validate_terrain(m: &Manifest, t: &super::Terrain) -> std::result::Result<(), String> {
    let blob_len = |index: u32, what: &str| -> std::result::Result<u64, String> {
        m.blobs
            .get(index as usize)
            .map(|b| b.length)
            .ok_or_else(|| format!("{what}: blob {index} does not exist"))
    };
    let h = &t.height_map;
    let sides = 2..=MAX_HEIGHT_MAP_SIDE;
    if !sides.contains(&h.width) || !sides.contains(&h.height) {
        return Err(format!(
            "a {}x{} height map (each side 2 to {MAX_HEIGHT_MAP_SIDE} samples)",
            h.width, h.height
        ));
    }
    if !h.tile_size.is_power_of_two() || !(16..=1 << 16).contains(&h.tile_size) {
        return Err(format!(
            "tile size {} is not a power of two in [16, 65536]",
            h.tile_size
        ));
    }
    let (across, down) = h.tile_grid();
    if h.tiles.len() as u64 != u64::from(across) * u64::from(down) {
        return Err(format!(
            "{} height tiles for a grid of {across}x{down}",
            h.tiles.len()
        ));
    }
    for (i, &blob) in h.tiles.iter().enumerate() {
        let (origin, size) = h.tile_rect(i as u32);
        let expected = u64::from(size[0]) * u64::from(size[1]) * 2;
        let actual = blob_len(blob, &format!("height tile {i}"))?;
        if actual != expected {
            return Err(format!(
                "height tile {i} ({}x{} samples at {}, {}) is a blob of {actual} bytes, expected {expected}",
                size[0], size[1], origin[0], origin[1]
            ));
        }
    }
    let p = t.lod.patch_quads;
    if !p.is_power_of_two() || !(2..=256).contains(&p) {
        return Err(format!(
            "LOD patch of {p} quads is not a power of two in [2, 256]"
        ));
    }
    let grid = h.lod_grid(p);
    if t.lod.levels.len() != grid.len() {
        return Err(format!(
            "{} LOD levels, expected {} for a {}x{} map in patches of {p} quads",
            t.lod.levels.len(),
            grid.len(),
            h.width,
            h.height
        ));
    }
    for (l, (level, &(nodes_x, nodes_z))) in t.lod.levels.iter().zip(&grid).enumerate() {
        if (level.nodes_x, level.nodes_z) != (nodes_x, nodes_z) {
            return Err(format!(
                "LOD level {l} has {}x{} nodes, expected {nodes_x}x{nodes_z}",
                level.nodes_x, level.nodes_z
            ));
        }
        let expected = u64::from(nodes_x) * u64::from(nodes_z) * super::LOD_NODE_BYTES;
        let actual = blob_len(level.blob, &format!("LOD level {l}"))?;
        if actual != expected {
            return Err(format!(
                "LOD level {l} is a blob of {actual} bytes, expected {expected} ({nodes_x}x{nodes_z} nodes)"
            ));
        }
    }
    let expected = h.normals_byte_len();
    let actual = blob_len(t.normals, "normals")?;
    if actual != expected {
        return Err(format!(
            "normals are a blob of {actual} bytes, expected {expected} (a full Rg8Snorm mip chain)"
        ));
    }
    let positive = [t.spacing_m, t.height_scale_m];
    if !positive.iter().all(|v| v.is_finite() && *v > 0.0) {
        return Err(format!(
            "spacing {} m and height scale {} m must be finite and > 0",
            t.spacing_m, t.height_scale_m
        ));
    }
    finite(&[t.height_offset_m], "height offset")?;
    if !t.origin_m.iter().all(|v| v.is_finite()) {
        return Err("origin is not finite".into());
    }
    if t.material as usize >= m.materials.len() {
        return Err(format!("material {} does not exist", t.material));
    }
    let lines = [t.sand_top_m, t.snow_line_m];
    finite(
        &lines.iter().flatten().copied().collect::<Vec<_>>(),
        "sand top and snow line",
    )?;
    if let Some(layers) = &t.layers {
        validate_layers(m, layers)?;
    }
    Ok(())
}

/// The ground's layers exist, have their formats and share one size and mip count.
fn validate_layers(m: &Manifest, layers: &super::GroundLayers) -> std::result::Result<(), String> {
    use super::TextureFormat::{Bc5RgUnorm, Bc7RgbaUnormSrgb};
    let mut shape = None;
    for (indices, format) in [
        (layers.albedo, Bc7RgbaUnormSrgb),
        (layers.normal, Bc5RgUnorm),
    ] {
        for index in indices {
            let texture = m
                .textures
                .get(index as usize)
                .ok_or_else(|| format!("ground layer texture {index} does not exist"))?;
            if texture.format != format {
                return Err(format!(
                    "ground layer texture {index} is {:?}, expected {format:?}",
                    texture.format
                ));
            }
            let this = (texture.width, texture.height, texture.mips.len());
            if *shape.get_or_insert(this) != this {
                return Err(format!(
                    "ground layer texture {index} is {}x{} with {} levels, unlike the others",
                    this.0, this.1, this.2
                ));
            }
        }
    }
    Ok(())
}

fn validate_clouds(m: &Manifest, c: &CloudLayer) -> std::result::Result<(), String> {
    let problems = c.settings.problems();
    if !problems.is_empty() {
        return Err(problems.join("; "));
    }
    let [shape, detail, weather] = c.settings.noise_bytes();
    let s = &c.settings;
    for (what, blob, expected, texels) in [
        (
            "shape volume",
            c.shape,
            shape,
            format!("{0}x{0}x{0} R8Unorm", s.shape_size),
        ),
        (
            "detail volume",
            c.detail,
            detail,
            format!("{0}x{0}x{0} R8Unorm", s.detail_size),
        ),
        (
            "weather map",
            c.weather,
            weather,
            format!("{0}x{0} Rg8Unorm", s.weather_size),
        ),
    ] {
        let actual = m
            .blobs
            .get(blob as usize)
            .map(|b| b.length)
            .ok_or_else(|| format!("{what}: blob {blob} does not exist"))?;
        if actual != expected {
            return Err(format!(
                "the {what} is a blob of {actual} bytes, expected {expected} ({texels} texels)"
            ));
        }
    }
    Ok(())
}

fn validate_sky(m: &Manifest, sky: &super::Sky) -> std::result::Result<(), String> {
    validate_time_of_day(sky.sun, sky.time)?;
    let Some(faces) = sky.skybox else {
        return Ok(());
    };
    let size = |i: u32| m.textures.get(i as usize).map(|t| (t.width, t.height));
    let first = size(faces[0]);
    for face in faces {
        match size(face) {
            None => return Err(format!("skybox texture {face} does not exist")),
            Some((w, h)) if w != h || Some((w, h)) != first => {
                return Err("the skybox faces are not squares of one size".into());
            }
            Some(_) => {}
        }
    }
    Ok(())
}

/// A sky's or a camera's `sun` and `time`, in the ranges their files allow.
fn validate_time_of_day(
    sun: Option<crate::time_of_day::SunAngles>,
    time: Option<crate::time_of_day::SkyTime>,
) -> std::result::Result<(), String> {
    if let Some(sun) = sun {
        let setting = crate::time_of_day::SunSetting::Angles {
            elevation_deg: sun.elevation_deg,
            azimuth_deg: sun.azimuth_deg,
        };
        if let Some(problem) = setting.problem() {
            return Err(format!("sun: {problem}"));
        }
    }
    match time.and_then(|t| t.problem()) {
        Some(problem) => Err(format!("time: {problem}")),
        None => Ok(()),
    }
}

fn validate_camera(c: &super::Camera) -> std::result::Result<(), String> {
    validate_time_of_day(c.sun, c.time)?;
    finite(&c.position, "position")?;
    finite(&[c.yaw, c.pitch, c.fov_y], "yaw, pitch or field of view")?;
    if !(-90.0..=90.0).contains(&c.pitch) {
        return Err(format!("pitch {} is outside [-90, 90] degrees", c.pitch));
    }
    if !(c.fov_y > 0.0 && c.fov_y < 180.0) {
        return Err(format!(
            "field of view {} is outside (0, 180) degrees",
            c.fov_y
        ));
    }
    let (lo, hi) = crate::scene::EXPOSURE_RANGE_EV100;
    if let Some(ev) = c.exposure_ev100.filter(|ev| !(lo..=hi).contains(ev)) {
        return Err(format!("exposure EV100 {ev} is outside [{lo}, {hi}]"));
    }
    Ok(())
}

fn finite(values: &[f32], what: &str) -> std::result::Result<(), String> {
    match values.iter().all(|v| v.is_finite()) {
        true => Ok(()),
        false => Err(format!("{what} is not finite")),
    }
}

fn unit_direction(d: &[f32; 3], what: &str) -> std::result::Result<(), String> {
    finite(d, what)?;
    let len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    match (len2 - 1.0).abs() < 1e-3 {
        true => Ok(()),
        false => Err(format!("{what} is not unit length")),
    }
}

fn validate_texture(t: &Texture, blob_len: u64) -> std::result::Result<(), String> {
    if t.width == 0 || t.height == 0 || t.width > MAX_TEXTURE_SIDE || t.height > MAX_TEXTURE_SIDE {
        return Err(format!(
            "size {}x{} outside 1..={MAX_TEXTURE_SIDE}",
            t.width, t.height
        ));
    }
    if !t.width.is_multiple_of(4) || !t.height.is_multiple_of(4) {
        return Err(format!(
            "size {}x{} is not whole 4x4 blocks",
            t.width, t.height
        ));
    }
    let levels = 32 - t.width.max(t.height).leading_zeros();
    if t.mips.is_empty() || t.mips.len() > levels as usize {
        return Err(format!(
            "{} mip levels, expected 1 to a full chain of {levels}",
            t.mips.len()
        ));
    }
    for (level, mip) in t.mips.iter().enumerate() {
        let (w, h) = ((t.width >> level).max(1), (t.height >> level).max(1));
        let expected = t.format.level_bytes(w, h);
        if mip.length != expected
            || mip
                .offset
                .checked_add(mip.length)
                .is_none_or(|end| end > blob_len)
        {
            return Err(format!(
                "mip {level} at {}+{} (expected {expected} bytes within the blob's {blob_len})",
                mip.offset, mip.length
            ));
        }
    }
    Ok(())
}

fn validate_material(m: &Manifest, mat: &super::Material) -> std::result::Result<(), String> {
    let texture =
        |index: u32, what: &str, formats: &[TextureFormat]| -> std::result::Result<(), String> {
            match m.textures.get(index as usize) {
                None => Err(format!("{what} texture {index} does not exist")),
                Some(t) if !formats.contains(&t.format) => {
                    Err(format!("{what} texture has format {:?}", t.format))
                }
                Some(_) => Ok(()),
            }
        };
    let channel = |c: &TextureChannel, what: &str| -> std::result::Result<(), String> {
        match m.textures.get(c.texture as usize) {
            None => Err(format!("{what} texture {} does not exist", c.texture)),
            Some(t) if c.channel >= t.format.channels() => Err(format!(
                "{what} reads channel {} of a {:?} texture",
                c.channel, t.format
            )),
            Some(_) => Ok(()),
        }
    };
    let srgb = [
        TextureFormat::Bc7RgbaUnormSrgb,
        TextureFormat::Bc1RgbaUnormSrgb,
        TextureFormat::Bc3RgbaUnormSrgb,
    ];
    if let Some(t) = mat.base_color {
        texture(t, "base colour", &srgb)?;
    }
    if let Some(t) = mat.emissive {
        texture(t, "emissive", &srgb)?;
    }
    if let Some(t) = mat.normal {
        texture(t, "normal", &[TextureFormat::Bc5RgUnorm])?;
    }
    for (c, what) in [
        (&mat.metallic, "metallic"),
        (&mat.roughness, "roughness"),
        (&mat.occlusion, "occlusion"),
    ] {
        if let Some(c) = c {
            channel(c, what)?;
        }
    }
    finite(&mat.base_color_factor, "base colour factor")?;
    finite(&mat.emissive_factor, "emissive factor")?;
    let scalars = [
        mat.normal_scale,
        mat.metallic_factor,
        mat.roughness_factor,
        mat.occlusion_strength,
    ];
    finite(&scalars, "a scalar factor")?;
    if let super::AlphaMode::Mask { cutoff } = mat.alpha_mode {
        finite(&[cutoff], "alpha cutoff")?;
    }
    Ok(())
}

fn validate_mesh(
    mesh: &Mesh,
    vertex_bytes: u64,
    index_bytes: u64,
) -> std::result::Result<(), String> {
    let stride = std::mem::size_of::<Vertex>() as u64;
    if !vertex_bytes.is_multiple_of(stride) {
        return Err(format!(
            "vertex blob of {vertex_bytes} bytes is not a whole number of vertices"
        ));
    }
    let vertices = vertex_bytes / stride;
    let index_size = mesh.index_format.size();
    if !index_bytes.is_multiple_of(index_size) {
        return Err(format!(
            "index blob of {index_bytes} bytes is not a whole number of indices"
        ));
    }
    let indices = index_bytes / index_size;
    finite(&mesh.aabb_min, "bounds")?;
    finite(&mesh.aabb_max, "bounds")?;
    for (s, sub) in mesh.submeshes.iter().enumerate() {
        let vertex_end = u64::from(sub.base_vertex) + u64::from(sub.vertex_count);
        let index_end = u64::from(sub.first_index) + u64::from(sub.index_count);
        if vertex_end > vertices {
            return Err(format!(
                "sub-mesh {s}: vertices up to {vertex_end} but the blob holds {vertices}"
            ));
        }
        if index_end > indices || sub.index_count % 3 != 0 {
            return Err(format!(
                "sub-mesh {s}: indices up to {index_end} (count {}) but the blob holds {indices}",
                sub.index_count
            ));
        }
        if mesh.index_format == IndexFormat::U16 && sub.vertex_count > 1 << 16 {
            return Err(format!(
                "sub-mesh {s}: {} vertices cannot use 16-bit indices",
                sub.vertex_count
            ));
        }
        finite(&sub.aabb_min, "sub-mesh bounds")?;
        finite(&sub.aabb_max, "sub-mesh bounds")?;
    }
    Ok(())
}

fn validate_object(m: &Manifest, object: &super::Object) -> std::result::Result<(), String> {
    finite(&object.world_from_object, "transform")?;
    if let Some(instance) = &object.mesh {
        let mesh = m
            .meshes
            .get(instance.mesh as usize)
            .ok_or_else(|| format!("mesh {} does not exist", instance.mesh))?;
        if instance.materials.len() != mesh.submeshes.len() {
            return Err(format!(
                "{} materials for {} sub-meshes",
                instance.materials.len(),
                mesh.submeshes.len()
            ));
        }
        if let Some(bad) = instance
            .materials
            .iter()
            .find(|&&i| i as usize >= m.materials.len())
        {
            return Err(format!("material {bad} does not exist"));
        }
    }
    for light in &object.lights {
        finite(&light.color, "light colour")?;
        match &light.kind {
            super::LightKind::Point => {}
            super::LightKind::Directional { direction } => {
                unit_direction(direction, "light direction")?
            }
            super::LightKind::Spot {
                direction,
                cos_inner,
                cos_outer,
            } => {
                unit_direction(direction, "spot direction")?;
                let ok = (-1.0..=1.0).contains(cos_inner)
                    && (-1.0..=1.0).contains(cos_outer)
                    && cos_outer <= cos_inner;
                if !ok {
                    return Err(format!(
                        "spot cone cosines inner {cos_inner}, outer {cos_outer}"
                    ));
                }
            }
        }
    }
    Ok(())
}
