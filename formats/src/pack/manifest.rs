//! The manifest: what a pack holds, serialised as MessagePack with named fields.
//!
//! Indices (`mesh`, `material`, `texture`, `blob`) point into the manifest's own lists; the reader checks
//! every one of them. Vectors keep the order bake produced, which is deterministic (scene order, then
//! first reference), so two bakes of the same input give the same bytes.

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Tool and version that wrote the pack, e.g. "bake 0.1.0".
    pub generator: String,
    pub objects: Vec<Object>,
    pub meshes: Vec<Mesh>,
    pub materials: Vec<Material>,
    pub textures: Vec<Texture>,
    /// Viewpoints the scene names, for `viewer --camera NAME`; names are unique.
    #[serde(default)]
    pub cameras: Vec<Camera>,
    /// The scene's terrain, when it has one.
    #[serde(default)]
    pub terrain: Option<Terrain>,
    /// The scene's sky settings, when it has any.
    #[serde(default)]
    pub sky: Option<Sky>,
    /// The scene's ocean, when it has one (settings only: the runtime simulates it).
    #[serde(default)]
    pub ocean: Option<crate::ocean::Ocean>,
    /// The scene's cloud layer, when it has one: its settings and the noise bake made for them.
    #[serde(default)]
    pub clouds: Option<CloudLayer>,
    /// The uniform ambient radiance the scene asks for, nits (`[0; 3]` for none; `bake --ambient`),
    /// when it asks; a pack with a sky is lit by the sky instead unless the runtime is told otherwise.
    #[serde(default)]
    pub ambient: Option<[f32; 3]>,
    /// Filled by the writer.
    pub blobs: Vec<Blob>,
}

/// The scene's terrain: its file (the original's `settings/terrain.json`) and what bake derived from its
/// height map for the runtime's quadtree LOD.
///
/// Placement: sample (column `i`, row `j`) of the height map stands at world `x = origin_m[0] + i *
/// spacing_m`, `z = origin_m[1] + j * spacing_m` (row 0, the image's top row, at the smallest z), at height
/// `y = height_offset_m + height_scale_m * sample` metres. Between samples the surface is the grid of quads
/// each split along the diagonal from (i, j) to (i + 1, j + 1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Terrain {
    pub name: String,
    pub height_map: HeightMap,
    /// Index into `materials`: the surface's textures, as for a mesh.
    pub material: u32,
    /// Whether grass grows on it (the original's `"grass": "true"`).
    pub grass: bool,
    /// Metres between adjacent samples along x and z, > 0.
    pub spacing_m: f32,
    /// Metres per unit of a 16-bit sample, > 0.
    pub height_scale_m: f32,
    /// Height of sample value 0, metres.
    pub height_offset_m: f32,
    /// World x and z of sample (0, 0), metres.
    pub origin_m: [f64; 2],
    pub lod: TerrainLod,
    /// Blob of unit normals (world space, from the heights) as a full mip chain of `Rg8Snorm` texels
    /// (x, z; y = sqrt(1 - x^2 - z^2) >= 0), level 0 `width x height`, each next level
    /// `max(1, w >> 1) x max(1, h >> 1)`, row-major, row 0 first, levels one after another.
    pub normals: u32,
    /// The ground's layers, when bake made them: see [`GroundLayers`].
    pub layers: Option<GroundLayers>,
    /// Sand below this height, metres (the terrain file's `sandTop`); `None`: the renderer's default.
    pub sand_top_m: Option<f32>,
    /// Snow above this height on gentle slopes, metres (`snowLine`); `None`: the renderer's default.
    pub snow_line_m: Option<f32>,
}

/// The ground's layers, in the order sand, grass, rock, snow: indices into `textures` of each layer's
/// albedo (`Bc7RgbaUnormSrgb`, linear roughness in alpha) and tangent-space normal (`Bc5RgUnorm`, x
/// along world +x, y along world +z when the texture lies flat), all one size and mip count and tiling,
/// so the runtime stacks them as texture arrays.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct GroundLayers {
    pub albedo: [u32; GROUND_LAYER_COUNT],
    pub normal: [u32; GROUND_LAYER_COUNT],
}

/// Layers of [`GroundLayers`]: sand, grass, rock, snow.
pub const GROUND_LAYER_COUNT: usize = 4;

/// Height samples as the source image holds them: `width x height` unsigned 16-bit values, cut into
/// square tiles of `tile_size` samples (the last column and row of tiles narrower), no overlap.
/// `tiles` holds one blob per tile, row-major over the tile grid (`ceil(width / tile_size)` tiles a row),
/// each tile's samples little-endian, row-major, its top row first. 8-bit sources are widened by 257
/// (255 -> 65535).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct HeightMap {
    pub width: u32,
    pub height: u32,
    /// Samples along a tile's side, a power of two.
    pub tile_size: u32,
    pub tiles: Vec<u32>,
}

impl HeightMap {
    pub fn byte_len(&self) -> u64 {
        u64::from(self.width) * u64::from(self.height) * 2
    }

    /// Tiles across (x) and down (z).
    pub fn tile_grid(&self) -> (u32, u32) {
        (
            self.width.div_ceil(self.tile_size),
            self.height.div_ceil(self.tile_size),
        )
    }

    /// The first sample (column, row) and size of tile `index`.
    pub fn tile_rect(&self, index: u32) -> ([u32; 2], [u32; 2]) {
        let across = self.tile_grid().0;
        let (tx, tz) = (index % across, index / across);
        let origin = [tx * self.tile_size, tz * self.tile_size];
        let size = [
            self.tile_size.min(self.width - origin[0]),
            self.tile_size.min(self.height - origin[1]),
        ];
        (origin, size)
    }

    /// `(nodes_x, nodes_z)` of each level of the LOD quadtree over this map (see `TerrainLod`), finest
    /// first, down to the first level of one node. `patch_quads` must be at least 1.
    pub fn lod_grid(&self, patch_quads: u32) -> Vec<(u32, u32)> {
        let quads = [u64::from(self.width) - 1, u64::from(self.height) - 1];
        let mut levels = Vec::new();
        for level in 0.. {
            let side = u64::from(patch_quads) << level;
            let nodes = quads.map(|q| q.div_ceil(side).max(1) as u32);
            levels.push((nodes[0], nodes[1]));
            if nodes == [1, 1] {
                break;
            }
        }
        levels
    }

    /// `(width, height)` of each level of the normals' mip chain (see `Terrain::normals`), level 0 first.
    pub fn mip_sizes(&self) -> Vec<(u32, u32)> {
        let mut size = (self.width.max(1), self.height.max(1));
        let mut levels = vec![size];
        while size != (1, 1) {
            size = ((size.0 >> 1).max(1), (size.1 >> 1).max(1));
            levels.push(size);
        }
        levels
    }

    /// Bytes of the normals' blob: two bytes a texel over the whole mip chain.
    pub fn normals_byte_len(&self) -> u64 {
        self.mip_sizes()
            .iter()
            .map(|&(w, h)| u64::from(w) * u64::from(h) * 2)
            .sum()
    }
}

/// The quadtree the runtime selects LOD over. A node at level `l` (0 the finest) covers
/// `patch_quads << l` quads (sample intervals) a side, starting at a multiple of that in samples, and is
/// drawn as a patch of `patch_quads x patch_quads` quads whose vertices stand every `1 << l` samples
/// (clamped to the last sample at the map's far edges). The coarsest level is the first whose nodes cover
/// the whole map alone: `nodes_x = nodes_z = 1`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TerrainLod {
    /// Quads along a patch's side, a power of two.
    pub patch_quads: u32,
    /// Finest first.
    pub levels: Vec<LodLevel>,
}

/// One level of the quadtree: `nodes_x = ceil((width - 1) / (patch_quads << l))` by `nodes_z` likewise.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct LodLevel {
    pub nodes_x: u32,
    pub nodes_z: u32,
    /// Blob of `nodes_x * nodes_z` nodes, row-major, each four little-endian f32: the lowest and highest
    /// height of the samples it covers (metres, world y), its geometric error (metres: the largest
    /// vertical distance between the full-resolution surface and the node's patch, never less than any
    /// of its children's), and 0.
    pub blob: u32,
}

/// Bytes of one node in `LodLevel::blob`.
pub const LOD_NODE_BYTES: u64 = 16;

/// The scene's sky settings (the original's `settings/sky.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sky {
    pub name: String,
    /// The night sky's cube faces as textures of one square size, in the order +X, -X, +Y, -Y, +Z, -Z
    /// (from the original's right, left, top, bottom, front, back, as its OpenGL renderer bound them).
    pub skybox: Option<[u32; 6]>,
    /// Where the sun stands, when the scene says (see `crate::time_of_day`).
    #[serde(default)]
    pub sun: Option<crate::time_of_day::SunAngles>,
    /// The sky file's time of day, when it gives one (its `time`, not overridden by a `sun`): the star
    /// map turns with it (`crate::time_of_day::SkyTime::world_from_stars`); `None` draws it unturned.
    #[serde(default)]
    pub time: Option<crate::time_of_day::SkyTime>,
}

/// The scene's cloud layer: its settings (see `crate::clouds` for the density field they define) and
/// the tiling noise bake made for them, which the runtime samples with repeat addressing, texel
/// centres at `(i + 0.5) / n`. Each blob's length is the matching entry of `settings.noise_bytes()`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CloudLayer {
    pub settings: crate::clouds::Clouds,
    /// Blob: the shape volume, `shape_size^3` R8Unorm texels, x fastest, then y (up), then z.
    pub shape: u32,
    /// Blob: the detail volume, `detail_size^3` R8Unorm texels, same order.
    pub detail: u32,
    /// Blob: the weather map, `weather_size^2` Rg8Unorm texels (coverage, type), x fastest, then z
    /// (row 0 at the smallest z).
    pub weather: u32,
}

/// A named viewpoint (a scene's camera object, or a glTF camera node, placed in the world). No roll:
/// the viewer's camera has none.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Camera {
    pub name: String,
    /// Metres, world space.
    pub position: [f32; 3],
    /// Degrees about +Y; 0 looks toward -Z, 90 toward -X.
    pub yaw: f32,
    /// Degrees, positive upward, [-90, 90].
    pub pitch: f32,
    /// Vertical field of view, degrees, (0, 180).
    pub fov_y: f32,
    /// Where the sun stands seen from this camera, when its Camera component gives a time of day
    /// (`sun` or `time`, see `crate::time_of_day`); `None` keeps the scene's (the sky's). glTF
    /// cameras have none.
    #[serde(default)]
    pub sun: Option<crate::time_of_day::SunAngles>,
    /// The camera's time of day, when its component gives one as `time` (not overridden by a `sun`):
    /// the star map turns with it, as with [`Sky::time`]; with `sun` only, the map is drawn unturned.
    #[serde(default)]
    pub time: Option<crate::time_of_day::SkyTime>,
    /// The EV100 this camera is seen at (its component's `exposure`); `None` keeps the renderer's.
    #[serde(default)]
    pub exposure_ev100: Option<f32>,
}

/// A range of bytes in the file.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Blob {
    /// Bytes from the start of the file; a multiple of `BLOB_ALIGN`.
    pub offset: u64,
    pub length: u64,
    /// blake3 of the blob's bytes, checked by `Pack::verify_contents`.
    pub hash: [u8; 32],
}

/// One placed thing of the scene: a mesh instance, a light, or both.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Object {
    pub name: String,
    /// Column-major 4x4, metres; maps object space to world space (right-handed, Y up).
    pub world_from_object: [f32; 16],
    pub mesh: Option<MeshInstance>,
    pub lights: Vec<Light>,
    /// False: drawn in the forward pass (the original's `isDeferred`).
    pub deferred: bool,
}

#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct MeshInstance {
    pub mesh: u32,
    /// One material per sub-mesh of `mesh`, in the same order (an object may override the mesh's own).
    pub materials: Vec<u32>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum IndexFormat {
    U16,
    U32,
}

impl IndexFormat {
    pub fn size(self) -> u64 {
        match self {
            IndexFormat::U16 => 2,
            IndexFormat::U32 => 4,
        }
    }
}

/// Geometry stored once however many objects use it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mesh {
    /// Where it came from (source path, or `shape:sphere`), for messages and `bake dump`.
    pub name: String,
    /// Blob of `Vertex` records (see `pack::Vertex`), all sub-meshes back to back.
    pub vertex_blob: u32,
    /// Blob of indices in `index_format`, relative to each sub-mesh's `base_vertex`.
    pub index_blob: u32,
    pub index_format: IndexFormat,
    pub submeshes: Vec<SubMesh>,
    /// Metres, object space.
    pub aabb_min: [f32; 3],
    pub aabb_max: [f32; 3],
}

/// The triangles of one material. Which material is the object's choice (`MeshInstance::materials`),
/// so a mesh shared by objects with different materials is stored once.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SubMesh {
    /// First vertex in the mesh's vertex blob; indices are relative to it.
    pub base_vertex: u32,
    pub vertex_count: u32,
    /// First index in the mesh's index blob; a triangle list.
    pub first_index: u32,
    pub index_count: u32,
    /// Metres, object space.
    pub aabb_min: [f32; 3],
    pub aabb_max: [f32; 3],
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum AlphaMode {
    Opaque,
    /// Discard where alpha < cutoff; cutoff in [0, 1].
    Mask {
        cutoff: f32,
    },
    Blend,
}

/// One channel of a texture (0 = R .. 3 = A).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct TextureChannel {
    pub texture: u32,
    pub channel: u8,
}

/// Metallic-roughness PBR material (glTF 2.0's model). Texture values multiply the factors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Material {
    pub name: String,
    /// Linear RGBA, [0, 1].
    pub base_color_factor: [f32; 4],
    /// A `Bc7RgbaUnormSrgb` texture.
    pub base_color: Option<u32>,
    /// A `Bc5RgUnorm` texture: tangent-space X, Y; Z is rebuilt.
    pub normal: Option<u32>,
    /// Scales the normal map's X and Y.
    pub normal_scale: f32,
    /// [0, 1].
    pub metallic_factor: f32,
    /// Perceptual roughness, [0, 1].
    pub roughness_factor: f32,
    pub metallic: Option<TextureChannel>,
    pub roughness: Option<TextureChannel>,
    pub occlusion: Option<TextureChannel>,
    /// [0, 1]: 0 ignores the occlusion texture.
    pub occlusion_strength: f32,
    /// Linear RGB, in units of the base colour's radiance scale (glTF's emissive x emissive_strength).
    pub emissive_factor: [f32; 3],
    /// A `Bc7RgbaUnormSrgb` texture.
    pub emissive: Option<u32>,
    pub alpha_mode: AlphaMode,
    pub double_sided: bool,
}

impl Default for Material {
    /// glTF's default material: white, fully rough dielectric.
    fn default() -> Self {
        Material {
            name: String::new(),
            base_color_factor: [1.0; 4],
            base_color: None,
            normal: None,
            normal_scale: 1.0,
            metallic_factor: 1.0,
            roughness_factor: 1.0,
            metallic: None,
            roughness: None,
            occlusion: None,
            occlusion_strength: 1.0,
            emissive_factor: [0.0; 3],
            emissive: None,
            alpha_mode: AlphaMode::Opaque,
            double_sided: false,
        }
    }
}

/// Block-compressed formats, named after their `wgpu::TextureFormat`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum TextureFormat {
    Bc7RgbaUnormSrgb,
    Bc7RgbaUnorm,
    Bc5RgUnorm,
    Bc4RUnorm,
    /// Passed through from a DDS source (DXT1), colour.
    Bc1RgbaUnormSrgb,
    /// Passed through from a DDS source (DXT5), colour.
    Bc3RgbaUnormSrgb,
}

impl TextureFormat {
    /// Bytes per 4x4 block.
    pub fn block_bytes(self) -> u64 {
        match self {
            TextureFormat::Bc4RUnorm | TextureFormat::Bc1RgbaUnormSrgb => 8,
            _ => 16,
        }
    }

    pub fn channels(self) -> u8 {
        match self {
            TextureFormat::Bc4RUnorm => 1,
            TextureFormat::Bc5RgUnorm => 2,
            _ => 4,
        }
    }

    /// Bytes of one mip level of `width` x `height` texels.
    pub fn level_bytes(self, width: u32, height: u32) -> u64 {
        u64::from(width.div_ceil(4)) * u64::from(height.div_ceil(4)) * self.block_bytes()
    }
}

/// A block-compressed texture with its mip chain in one blob (full for what bake encodes; a DDS passed
/// through keeps the levels it has).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Texture {
    /// Source path (relative to the bake root), for messages and `bake dump`.
    pub name: String,
    pub format: TextureFormat,
    /// Texels of mip 0.
    pub width: u32,
    pub height: u32,
    /// Some source alpha is below 1.
    pub has_alpha: bool,
    pub blob: u32,
    /// Level 0 first, each half the previous (rounded down, at least 1), down to 1x1.
    pub mips: Vec<MipLevel>,
}

#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct MipLevel {
    /// Bytes from the start of the texture's blob.
    pub offset: u64,
    pub length: u64,
}

/// A light as the original project describes it.
///
/// The original gave colours without intensity; they are kept as given here (linear RGB). Physical units
/// and the attenuation mapping come with the scene-semantics work and are documented there.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Light {
    /// Linear RGB as written in the scene file.
    pub color: [f32; 3],
    pub kind: LightKind,
    /// Whether it casts shadows: the scene's `castShadows`, else true for directional lights and false
    /// for point and spot lights (packs written before shadows read as false).
    #[serde(default)]
    pub cast_shadows: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum LightKind {
    /// At the object's position.
    Point,
    /// At the object's position. `direction`: unit, world space, the way the light travels.
    /// Cosines of the inner and outer cone half-angles, outer <= inner.
    Spot {
        direction: [f32; 3],
        cos_inner: f32,
        cos_outer: f32,
    },
    /// `direction`: unit, world space, the way the light travels.
    Directional { direction: [f32; 3] },
}
