//! Each product's way in and out of the [`crate::cache`]: the fields of its key, its description
//! (MessagePack) and its byte sections (the blobs as the pack stores them, so a reused product is
//! copied into the pack without being decoded).

use std::path::PathBuf;

use formats::pack::{HeightMap, Texture};
use serde::{Deserialize, Serialize};

use crate::cache::{Cache, Entry, KeyBuilder};
use crate::mesh::{BuiltSubMesh, MaterialDesc, ModelCamera, ModelLight, ModelNode};
use crate::terrain::{self, LodNodes};
use crate::write::{BakedTerrain, ImportedMesh};

/// The blake3 of a file's bytes, read whole.
pub fn file_hash(path: &std::path::Path) -> Result<blake3::Hash, String> {
    let mut hasher = blake3::Hasher::new();
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    hasher
        .update_reader(std::io::BufReader::with_capacity(1 << 20, file))
        .map_err(|e| e.to_string())?;
    Ok(hasher.finalize())
}

fn encode(meta: &impl Serialize) -> Vec<u8> {
    rmp_serde::to_vec_named(meta).expect("cache descriptions are plain data")
}

fn decode<T: serde::de::DeserializeOwned>(entry: &Entry) -> Result<T, String> {
    entry
        .decode_meta()
        .ok_or_else(|| "its cache entry did not decode".to_owned())
}

fn section(entry: &Entry, index: usize) -> Result<&[u8], String> {
    entry
        .section(index)
        .ok_or_else(|| "its cache entry lacks a section".to_owned())
}

// Meshes.

/// What an imported mesh keeps beside its vertex and index sections.
#[derive(Serialize, Deserialize)]
struct MeshMeta {
    materials: Vec<MaterialDesc>,
    cameras: Vec<ModelCamera>,
    lights: Vec<ModelLight>,
    nodes: Vec<ModelNode>,
    warnings: Vec<String>,
    source_bytes: u64,
    /// Per sub-mesh: its part and material (vertices and indices are sections 2i and 2i + 1).
    submeshes: Vec<(usize, Option<usize>)>,
    /// Every file the import read after the model itself, with its blake3.
    reads: Vec<(PathBuf, String)>,
}

/// A mesh's key: its plan key (file and space, or shape), and the model file's bytes. The files the
/// model pulls in are checked on reuse ([`load_mesh`]), since they are known only after an import.
pub fn mesh_key(plan_key: &crate::plan::MeshKey, model_bytes: Option<&[u8]>) -> KeyBuilder {
    let key = KeyBuilder::new("mesh").debug("mesh", plan_key);
    match model_bytes {
        Some(bytes) => key.field("source", bytes),
        None => key,
    }
}

/// Stores an imported mesh with the files its import read besides the model (`reads`, hashed now).
/// A mesh with missing textures is not stored: the files may turn up.
pub fn store_mesh(
    cache: &Cache,
    name: &str,
    key: &KeyBuilder,
    mesh: &ImportedMesh,
    reads: &[(PathBuf, blake3::Hash)],
) -> Result<(), crate::BakeError> {
    if !mesh.missing.is_empty() || cache.dir().is_none() {
        return Ok(());
    }
    let meta = MeshMeta {
        materials: mesh.materials.clone(),
        cameras: mesh.cameras.clone(),
        lights: mesh.lights.clone(),
        nodes: mesh.nodes.clone(),
        warnings: mesh.warnings.clone(),
        source_bytes: mesh.source_bytes,
        submeshes: mesh
            .submeshes
            .iter()
            .map(|s| (s.part, s.material))
            .collect(),
        reads: reads
            .iter()
            .map(|(path, hash)| (path.clone(), hash.to_hex().to_string()))
            .collect(),
    };
    let sections: Vec<&[u8]> = mesh
        .submeshes
        .iter()
        .flat_map(|s| {
            [
                bytemuck::cast_slice(&s.vertices),
                bytemuck::cast_slice(&s.indices),
            ]
        })
        .collect();
    cache.store("mesh", name, key, &encode(&meta), &sections)
}

/// A stored mesh, refused when a file its import read has changed since.
pub fn load_mesh(cache: &Cache, entry: &Entry) -> Result<ImportedMesh, String> {
    let meta: MeshMeta = decode(entry)?;
    for (path, hash) in &meta.reads {
        let now = file_hash(path).map(|h| h.to_hex().to_string());
        if now.as_deref() != Ok(hash.as_str()) {
            return Err(format!("changed: {} (read by the model)", path.display()));
        }
    }
    for (path, hash) in &meta.reads {
        let hash = blake3::Hash::from_hex(hash).map_err(|e| e.to_string())?;
        cache.note_source(path, &hash);
    }
    let submeshes = meta
        .submeshes
        .iter()
        .enumerate()
        .map(|(i, &(part, material))| {
            Ok(BuiltSubMesh {
                part,
                material,
                vertices: bytemuck::pod_collect_to_vec(section(entry, 2 * i)?),
                indices: bytemuck::pod_collect_to_vec(section(entry, 2 * i + 1)?),
            })
        })
        .collect::<Result<_, String>>()?;
    Ok(ImportedMesh {
        missing: Vec::new(),
        submeshes,
        materials: meta.materials,
        cameras: meta.cameras,
        lights: meta.lights,
        nodes: meta.nodes,
        warnings: meta.warnings,
        source_bytes: meta.source_bytes,
    })
}

// Textures.

/// A texture's key: its source bytes, its role, the BC7 effort and the decode limits.
pub fn texture_key(
    source: &[u8],
    role: crate::texture::Role,
    quality: crate::texture::Quality,
    limits: &crate::texture::Limits,
) -> KeyBuilder {
    KeyBuilder::new("texture")
        .field("source", source)
        .debug("role", &role)
        .debug("quality", &quality)
        .debug("limits", limits)
}

/// Stores a texture as the pack holds it: its manifest entry (blob index unset) and its mip chain.
pub fn store_texture(
    cache: &Cache,
    name: &str,
    key: &KeyBuilder,
    texture: &Texture,
    data: &[u8],
) -> Result<(), crate::BakeError> {
    cache.store("texture", name, key, &encode(texture), &[data])
}

/// A stored texture, named `name` (the same bytes may come from another file).
pub fn load_texture(entry: &Entry, name: &str) -> Result<(Texture, Vec<u8>), String> {
    let mut texture: Texture = decode(entry)?;
    texture.name = name.to_owned();
    Ok((texture, section(entry, 0)?.to_vec()))
}

// Terrain.

#[derive(Serialize, Deserialize)]
struct TerrainMeta {
    height_map: HeightMap,
    /// Nodes across and down per LOD level; the sections are the tiles, then the levels, then normals.
    levels: Vec<(u32, u32)>,
}

/// A terrain's key: where its heights come from (the image's bytes or the recipe) and its scale.
pub fn terrain_key(heights: &[u8], scale: &terrain::Scale) -> KeyBuilder {
    KeyBuilder::new("terrain")
        .field("heights", heights)
        .debug("scale", scale)
}

pub fn store_terrain(
    cache: &Cache,
    name: &str,
    key: &KeyBuilder,
    terrain: &BakedTerrain,
) -> Result<(), crate::BakeError> {
    let meta = TerrainMeta {
        height_map: terrain.height_map.clone(),
        levels: terrain
            .baked
            .lod
            .iter()
            .map(|l| (l.nodes_x, l.nodes_z))
            .collect(),
    };
    let levels: Vec<Vec<u8>> = terrain.baked.lod.iter().map(LodNodes::to_bytes).collect();
    let mut sections: Vec<&[u8]> = terrain.baked.tiles.iter().map(Vec::as_slice).collect();
    sections.extend(levels.iter().map(Vec::as_slice));
    sections.push(&terrain.baked.normals);
    cache.store("terrain", name, key, &encode(&meta), &sections)
}

pub fn load_terrain(entry: &Entry) -> Result<BakedTerrain, String> {
    let meta: TerrainMeta = decode(entry)?;
    let tiles = entry.sections() - meta.levels.len() - 1;
    let lod = meta
        .levels
        .iter()
        .enumerate()
        .map(|(i, &(nodes_x, nodes_z))| {
            LodNodes::from_bytes(nodes_x, nodes_z, section(entry, tiles + i)?)
                .ok_or_else(|| "its cache entry has a short LOD level".to_owned())
        })
        .collect::<Result<_, String>>()?;
    Ok(BakedTerrain {
        height_map: meta.height_map,
        baked: terrain::Baked {
            tiles: (0..tiles)
                .map(|i| section(entry, i).map(<[u8]>::to_vec))
                .collect::<Result<_, _>>()?,
            lod,
            normals: section(entry, entry.sections() - 1)?.to_vec(),
        },
    })
}

// Clouds.

pub fn clouds_key(settings: &formats::clouds::Clouds) -> KeyBuilder {
    KeyBuilder::new("clouds").debug("settings", settings)
}

pub fn store_clouds(
    cache: &Cache,
    name: &str,
    key: &KeyBuilder,
    noise: &crate::clouds::Noise,
) -> Result<(), crate::BakeError> {
    let sections: [&[u8]; 3] = [&noise.shape, &noise.detail, &noise.weather];
    cache.store("clouds", name, key, &[], &sections)
}

pub fn load_clouds(entry: &Entry) -> Result<crate::clouds::Noise, String> {
    Ok(crate::clouds::Noise {
        shape: section(entry, 0)?.to_vec(),
        detail: section(entry, 1)?.to_vec(),
        weather: section(entry, 2)?.to_vec(),
    })
}
