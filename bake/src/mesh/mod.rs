//! Meshes: importers hand over triangle lists per primitive, already in model space; [`build`] groups
//! them into one sub-mesh per material, fills in what the source lacks (flat normals as glTF requires,
//! MikkTSpace tangents when there are UVs, an orthonormal tangent otherwise) and checks every value.

pub mod accessor;
pub mod fbx;
pub mod gltf;
pub mod obj;
pub mod shapes;

use std::path::PathBuf;
use std::sync::Arc;

use formats::pack::{Material, Vertex};
use glam::{Mat3, Mat4, Vec3};

use serde::{Deserialize, Serialize};

use crate::texture::Role;

/// One triangle list of an import, in model space.
#[derive(Clone, Debug, Default)]
pub struct Primitive {
    /// Index into the import's materials; `None` uses the default material.
    pub material: Option<usize>,
    /// Which of the import's parts it belongs to ([`ImportedModel::nodes`]); 0 for a flattened import.
    pub part: usize,
    pub positions: Vec<[f32; 3]>,
    pub normals: Option<Vec<[f32; 3]>>,
    pub tangents: Option<Vec<[f32; 4]>>,
    pub uvs: Option<Vec<[f32; 2]>>,
    /// Triangle list; every index < positions.len() (importers check).
    pub indices: Vec<u32>,
}

impl Primitive {
    /// Applies a model-from-node transform: positions by the matrix, normals by its inverse transpose,
    /// tangents by its upper 3x3 with the handedness flipped (and triangles rewound) when it mirrors.
    pub fn transform(&mut self, model_from_node: Mat4) {
        if model_from_node == Mat4::IDENTITY {
            return;
        }
        let linear = Mat3::from_mat4(model_from_node);
        let normal_matrix = linear.inverse().transpose();
        let mirrored = linear.determinant() < 0.0;
        for p in &mut self.positions {
            *p = model_from_node.transform_point3(Vec3::from(*p)).into();
        }
        for n in self.normals.iter_mut().flatten() {
            *n = (normal_matrix * Vec3::from(*n)).normalize_or_zero().into();
        }
        for t in self.tangents.iter_mut().flatten() {
            let xyz = (linear * Vec3::new(t[0], t[1], t[2])).normalize_or_zero();
            *t = [xyz.x, xyz.y, xyz.z, if mirrored { -t[3] } else { t[3] }];
        }
        if mirrored {
            for tri in self.indices.chunks_exact_mut(3) {
                tri.swap(1, 2);
            }
        }
    }
}

/// Where a texture's bytes come from. Two references to the same source and role share one texture.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum TextureSource {
    /// A file inside the bake root.
    File(PathBuf),
    /// Bytes inside a model (glb chunk, data URI).
    Embedded(Embedded),
    /// A checker standing in for a missing albedo texture (`--allow-missing`).
    Checker,
}

/// Image bytes carried inside a model, identified by their content alone, so the same image embedded in
/// two models is stored once.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Embedded {
    pub hash: [u8; 32],
    /// For messages and names, e.g. "BoxTextured.glb#image0".
    pub label: String,
    #[serde(with = "shared_bytes")]
    pub bytes: Arc<[u8]>,
}

/// `Arc<[u8]>` as one MessagePack binary (serde's default would write an array of numbers).
mod shared_bytes {
    use std::sync::Arc;

    pub fn serialize<S: serde::Serializer>(bytes: &Arc<[u8]>, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_bytes(bytes)
    }

    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Arc<[u8]>, D::Error> {
        struct Bytes;
        impl<'de> serde::de::Visitor<'de> for Bytes {
            type Value = Arc<[u8]>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("bytes")
            }
            fn visit_bytes<E: serde::de::Error>(self, v: &[u8]) -> Result<Self::Value, E> {
                Ok(v.into())
            }
        }
        d.deserialize_bytes(Bytes)
    }
}

impl TextureSource {
    pub fn embedded(label: String, bytes: Vec<u8>) -> Self {
        TextureSource::Embedded(Embedded {
            hash: *blake3::hash(&bytes).as_bytes(),
            label,
            bytes: bytes.into(),
        })
    }
}

impl PartialEq for Embedded {
    fn eq(&self, other: &Self) -> bool {
        self.hash == other.hash
    }
}
impl Eq for Embedded {}
impl std::hash::Hash for Embedded {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.hash.hash(state);
    }
}
impl PartialOrd for Embedded {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Embedded {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.hash.cmp(&other.hash)
    }
}

/// A texture as a material uses it: which source, encoded for which role.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct TextureUse {
    pub source: TextureSource,
    pub role: Role,
}

/// One channel of a used texture (channel numbers as stored in the pack: 0 for BC4 masks).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ChannelUse {
    pub texture: TextureUse,
    pub channel: u8,
}

/// A material before its textures have pack indices. The texture fields of `params` are ignored.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MaterialDesc {
    pub params: Material,
    pub base_color: Option<TextureUse>,
    pub normal: Option<TextureUse>,
    pub emissive: Option<TextureUse>,
    pub metallic: Option<ChannelUse>,
    pub roughness: Option<ChannelUse>,
    pub occlusion: Option<ChannelUse>,
}

impl MaterialDesc {
    /// Roughness and metallic from one texture in the ORM layout (G = roughness, B = metallic), as
    /// glTF's metallicRoughness and converted Unity MetallicSmoothness maps both store them.
    pub fn set_metal_rough(&mut self, texture: TextureUse) {
        self.roughness = Some(ChannelUse {
            texture: texture.clone(),
            channel: 1,
        });
        self.metallic = Some(ChannelUse {
            texture,
            channel: 2,
        });
    }

    pub fn textures(&self) -> impl Iterator<Item = &TextureUse> {
        let channels = [&self.metallic, &self.roughness, &self.occlusion];
        [&self.base_color, &self.normal, &self.emissive]
            .into_iter()
            .flatten()
            .chain(channels.into_iter().flatten().map(|c| &c.texture))
    }
}

/// A perspective camera of a model, in model space (looking down its -Z, +Y up, as glTF's).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelCamera {
    pub name: String,
    #[serde(with = "columns")]
    pub model_from_camera: glam::Mat4,
    /// Vertical field of view, degrees.
    pub fov_y: f32,
}

/// A light of a model (glTF's `KHR_lights_punctual`), in model space and the pack's units (a colour
/// over the runtime's per-unit scales, `formats::limits`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelLight {
    pub name: String,
    /// Model space from the light's node: the light stands at its origin.
    #[serde(with = "columns")]
    pub model_from_light: glam::Mat4,
    /// The light, its direction (directional and spot) in model space.
    pub light: formats::pack::Light,
}

/// A matrix as its 16 column-major values.
mod columns {
    use serde::{Deserialize, Serialize};

    pub fn serialize<S: serde::Serializer>(m: &glam::Mat4, s: S) -> Result<S::Ok, S::Error> {
        m.to_cols_array().serialize(s)
    }

    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<glam::Mat4, D::Error> {
        <[f32; 16]>::deserialize(d).map(|c| glam::Mat4::from_cols_array(&c))
    }
}

thread_local! {
    /// Files [`read_limited`] opened on this thread inside [`reading`], when one is running.
    static READS: std::cell::RefCell<Option<Vec<PathBuf>>> = const { std::cell::RefCell::new(None) };
}

/// Runs `import` and returns, with its result, every file it read through [`read_limited`] (the model
/// and what it pulled in: buffers, material libraries, images), in order, once each. The bake cache
/// keys an imported mesh by these files. Nested calls keep their own lists.
pub fn reading<T>(import: impl FnOnce() -> T) -> (T, Vec<PathBuf>) {
    let outer = READS.with(|r| r.borrow_mut().replace(Vec::new()));
    let result = import();
    let read = READS.with(|r| std::mem::replace(&mut *r.borrow_mut(), outer));
    (result, read.unwrap_or_default())
}

/// Largest model file (glTF JSON, glb, FBX) or external buffer an importer reads.
pub const MAX_FILE_BYTES: u64 = 2 << 30;

/// Reads a file an importer needs, refusing one over [`MAX_FILE_BYTES`] before allocating for it.
pub fn read_limited(path: &std::path::Path) -> Result<Vec<u8>, String> {
    let len = std::fs::metadata(path).map_err(|e| e.to_string())?.len();
    if len > MAX_FILE_BYTES {
        return Err(format!(
            "{len} bytes is over the {MAX_FILE_BYTES}-byte limit"
        ));
    }
    READS.with(|r| {
        if let Some(read) = r
            .borrow_mut()
            .as_mut()
            .filter(|read| !read.iter().any(|p| p == path))
        {
            read.push(path.to_owned());
        }
    });
    std::fs::read(path).map_err(|e| e.to_string())
}

/// The space a model file is taken in, which depends on who placed it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ModelSpace {
    /// As its author saw it: right-handed, +Y up, metres (ufbx converts an FBX's axes and units; glTF
    /// and OBJ are so already). A model baked on its own.
    Authored,
    /// As Unity's importer holds it, for an object of a Unity scene whose Transform carries the rest:
    /// an FBX keeps its file's axes and units, and every format is turned by
    /// [`formats::unity::object_from_unity_model`] (Unity's X mirror, seen in our axes).
    Unity,
}

/// A node of a model imported node by node: an object of its own in the pack, drawing one part
/// (a glTF mesh, shared by every node that names it) in the node's space.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelNode {
    pub name: String,
    #[serde(with = "columns")]
    pub model_from_node: glam::Mat4,
    /// Index into the parts ([`Primitive::part`]).
    pub part: usize,
}

/// What an importer returns.
#[derive(Clone, Debug, Default)]
pub struct ImportedModel {
    pub primitives: Vec<Primitive>,
    /// Empty for a flattened import: every primitive is in model space, part 0, drawn by one object.
    /// Otherwise the nodes that draw the parts, each primitive in its part's own space.
    pub nodes: Vec<ModelNode>,
    pub materials: Vec<MaterialDesc>,
    pub cameras: Vec<ModelCamera>,
    pub lights: Vec<ModelLight>,
    pub warnings: Vec<String>,
    /// External textures the model names but the bake root lacks, e.g. `"wood.png" (material Table,
    /// base colour)`. Their slots are empty, a base colour a checker; bake refuses the model unless
    /// `--allow-missing` is given.
    pub missing: Vec<String>,
    /// Bytes of the model file and the buffers it loaded (embedded images included, external ones not).
    pub source_bytes: u64,
}

/// A texture slot whose file is not found: recorded in `missing`; a base colour becomes a checker, so
/// the gap shows.
pub fn missing_texture(
    missing: &mut Vec<String>,
    written: &str,
    material: &str,
    slot: &str,
    role: crate::texture::Role,
) -> Option<TextureUse> {
    let entry = format!("texture \"{written}\" (material {material}, {slot})");
    if !missing.contains(&entry) {
        missing.push(entry);
    }
    (role == crate::texture::Role::Albedo).then_some(TextureUse {
        source: TextureSource::Checker,
        role,
    })
}

impl ImportedModel {
    /// Applies a new-model-from-model transform to every primitive (or node), camera and light.
    pub fn transform(&mut self, transform: Mat4) {
        if self.nodes.is_empty() {
            for primitive in &mut self.primitives {
                primitive.transform(transform);
            }
        }
        for node in &mut self.nodes {
            node.model_from_node = transform * node.model_from_node;
        }
        for camera in &mut self.cameras {
            camera.model_from_camera = transform * camera.model_from_camera;
        }
        for light in &mut self.lights {
            light.model_from_light = transform * light.model_from_light;
            light.light = transformed_light(&light.light, transform);
        }
    }
}

/// `light` with its direction carried by `transform` (and kept unit).
pub fn transformed_light(light: &formats::pack::Light, transform: Mat4) -> formats::pack::Light {
    use formats::pack::LightKind;
    let carry = |d: [f32; 3]| {
        transform
            .transform_vector3(glam::Vec3::from(d))
            .normalize_or(glam::Vec3::NEG_Y)
            .to_array()
    };
    let kind = match light.kind {
        LightKind::Point => LightKind::Point,
        LightKind::Directional { direction } => LightKind::Directional {
            direction: carry(direction),
        },
        LightKind::Spot {
            direction,
            cos_inner,
            cos_outer,
        } => LightKind::Spot {
            direction: carry(direction),
            cos_inner,
            cos_outer,
        },
    };
    formats::pack::Light {
        kind,
        ..light.clone()
    }
}

/// The triangles of one material of one part, ready for the pack.
#[derive(Clone, Debug, PartialEq)]
pub struct BuiltSubMesh {
    pub part: usize,
    pub material: Option<usize>,
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
}

/// Groups primitives by part, then by material (ascending, the default material last), and completes
/// their vertices.
pub fn build(primitives: Vec<Primitive>) -> Result<Vec<BuiltSubMesh>, String> {
    let mut groups: Vec<BuiltSubMesh> = Vec::new();
    let mut sorted: Vec<Primitive> = primitives
        .into_iter()
        .filter(|p| !p.indices.is_empty())
        .collect();
    sorted.sort_by_key(|p| (p.part, p.material.map_or(usize::MAX, |m| m)));
    for primitive in sorted {
        let (part, material) = (primitive.part, primitive.material);
        let (vertices, indices) = complete(primitive)?;
        if groups
            .last()
            .is_none_or(|g| (g.part, g.material) != (part, material))
        {
            groups.push(BuiltSubMesh {
                part,
                material,
                vertices: Vec::new(),
                indices: Vec::new(),
            });
        }
        let group = groups.last_mut().expect("pushed above");
        let base = u32::try_from(group.vertices.len())
            .map_err(|_| "more than 2^32 vertices".to_string())?;
        group.indices.extend(indices.iter().map(|i| i + base));
        group.vertices.extend(vertices);
    }
    Ok(groups)
}

fn check_finite<const N: usize>(values: &[[f32; N]], what: &str) -> Result<(), String> {
    match values.iter().position(|v| v.iter().any(|x| !x.is_finite())) {
        Some(i) => Err(format!("{what} {i} is not finite")),
        None => Ok(()),
    }
}

/// Fills normals and tangents of one primitive and returns its vertices and indices.
fn complete(mut p: Primitive) -> Result<(Vec<Vertex>, Vec<u32>), String> {
    check_finite(&p.positions, "position")?;
    if let Some(uvs) = &p.uvs {
        check_finite(uvs, "texture coordinate")?;
    }
    if p.normals.is_none() {
        // glTF: "When normals are not specified, client implementations MUST calculate flat normals."
        p = unweld(&p);
        let mut normals = vec![[0.0; 3]; p.positions.len()];
        for tri in p.indices.chunks_exact(3) {
            let n = face_normal(&p.positions, tri);
            for &i in tri {
                normals[i as usize] = n.into();
            }
        }
        p.normals = Some(normals);
    }
    repair_normals(&mut p);
    let tangents_valid = p.tangents.as_ref().is_some_and(|t| {
        t.iter().all(|t| {
            t.iter().all(|x| x.is_finite()) && Vec3::new(t[0], t[1], t[2]).length_squared() > 1e-12
        })
    });
    if !tangents_valid {
        p.tangents = None;
    }
    if p.tangents.is_none() && p.uvs.is_some() {
        return Ok(mikktspace(&p));
    }
    let normals = p.normals.as_ref().expect("filled above");
    let vertices = (0..p.positions.len())
        .map(|i| {
            let normal = normals[i];
            let tangent = match &p.tangents {
                Some(t) => {
                    let xyz = Vec3::new(t[i][0], t[i][1], t[i][2]).normalize();
                    [xyz.x, xyz.y, xyz.z, if t[i][3] < 0.0 { -1.0 } else { 1.0 }]
                }
                None => any_tangent(Vec3::from(normal)),
            };
            Vertex {
                position: p.positions[i],
                normal,
                tangent,
                uv: p.uvs.as_ref().map_or([0.0; 2], |uv| uv[i]),
            }
        })
        .collect();
    Ok((vertices, p.indices))
}

fn face_normal(positions: &[[f32; 3]], tri: &[u32]) -> Vec3 {
    let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(positions[tri[k] as usize]));
    (b - a).cross(c - a).normalize_or_zero()
}

/// Normalises normals; a zero or non-finite one takes the normal of a triangle that uses the vertex,
/// and +Y when every such triangle is degenerate too.
fn repair_normals(p: &mut Primitive) {
    let normals = p.normals.as_mut().expect("filled by the caller");
    let mut broken = vec![false; normals.len()];
    for (n, broken) in normals.iter_mut().zip(&mut broken) {
        let v = Vec3::from(*n);
        match v.is_finite() && v.length_squared() > 1e-20 {
            true => *n = v.normalize().into(),
            false => *broken = true,
        }
    }
    if !broken.contains(&true) {
        return;
    }
    for tri in p.indices.chunks_exact(3) {
        let face = face_normal(&p.positions, tri);
        for &i in tri {
            if broken[i as usize] && face != Vec3::ZERO {
                normals[i as usize] = face.into();
                broken[i as usize] = false;
            }
        }
    }
    for (n, broken) in normals.iter_mut().zip(broken) {
        if broken {
            *n = [0.0, 1.0, 0.0];
        }
    }
}

/// A unit tangent perpendicular to `normal` (for meshes without UVs, where any frame is as good).
fn any_tangent(normal: Vec3) -> [f32; 4] {
    let t = normal.any_orthonormal_vector();
    [t.x, t.y, t.z, 1.0]
}

/// One vertex per triangle corner.
fn unweld(p: &Primitive) -> Primitive {
    let pick = |i: &u32| *i as usize;
    Primitive {
        material: p.material,
        part: p.part,
        positions: p.indices.iter().map(|i| p.positions[pick(i)]).collect(),
        normals: p
            .normals
            .as_ref()
            .map(|n| p.indices.iter().map(|i| n[pick(i)]).collect()),
        tangents: p
            .tangents
            .as_ref()
            .map(|t| p.indices.iter().map(|i| t[pick(i)]).collect()),
        uvs: p
            .uvs
            .as_ref()
            .map(|uv| p.indices.iter().map(|i| uv[pick(i)]).collect()),
        indices: (0..p.indices.len() as u32).collect(),
    }
}

struct MikkGeometry<'a> {
    p: &'a Primitive,
    /// One per triangle corner.
    tangents: Vec<[f32; 4]>,
}

impl bevy_mikktspace::Geometry for MikkGeometry<'_> {
    fn num_faces(&self) -> usize {
        self.p.indices.len() / 3
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.p.positions[self.p.indices[face * 3 + vert] as usize]
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.p.normals.as_ref().expect("filled before tangents")
            [self.p.indices[face * 3 + vert] as usize]
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.p.uvs.as_ref().expect("only called with UVs")[self.p.indices[face * 3 + vert] as usize]
    }
    fn set_tangent(
        &mut self,
        tangent_space: Option<bevy_mikktspace::TangentSpace>,
        face: usize,
        vert: usize,
    ) {
        if let Some(ts) = tangent_space {
            self.tangents[face * 3 + vert] = ts.tangent_encoded();
        }
    }
}

/// MikkTSpace tangents (the convention normal maps are baked with), computed per triangle corner and
/// welded back: corners with identical attributes share a vertex again, in first-use order.
fn mikktspace(p: &Primitive) -> (Vec<Vertex>, Vec<u32>) {
    let mut geometry = MikkGeometry {
        p,
        tangents: vec![[0.0; 4]; p.indices.len()],
    };
    // A failure leaves zero tangents, which the fallback below replaces.
    let _ = bevy_mikktspace::generate_tangents(&mut geometry);
    let normals = p.normals.as_ref().expect("filled before tangents");
    let uvs = p.uvs.as_ref().expect("only called with UVs");
    let mut vertices = Vec::new();
    let mut indices = Vec::with_capacity(p.indices.len());
    let mut seen = std::collections::HashMap::new();
    for (corner, &i) in p.indices.iter().enumerate() {
        let normal = normals[i as usize];
        let t = geometry.tangents[corner];
        let xyz = Vec3::new(t[0], t[1], t[2]);
        let tangent = match xyz.is_finite() && xyz.length_squared() > 1e-12 {
            true => {
                let xyz = xyz.normalize();
                [xyz.x, xyz.y, xyz.z, if t[3] < 0.0 { -1.0 } else { 1.0 }]
            }
            false => any_tangent(Vec3::from(normal)),
        };
        let vertex = Vertex {
            position: p.positions[i as usize],
            normal,
            tangent,
            uv: uvs[i as usize],
        };
        let key: [u32; 12] = bytemuck::cast(vertex);
        let index = *seen.entry(key).or_insert_with(|| {
            vertices.push(vertex);
            vertices.len() as u32 - 1
        });
        indices.push(index);
    }
    (vertices, indices)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad(uvs: bool) -> Primitive {
        Primitive {
            material: Some(0),
            part: 0,
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
            ],
            normals: Some(vec![[0.0, 0.0, 1.0]; 4]),
            tangents: None,
            uvs: uvs.then(|| vec![[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]]),
            indices: vec![0, 1, 2, 0, 2, 3],
        }
    }

    #[test]
    fn mikktspace_tangent_follows_u() {
        let built = build(vec![quad(true)]).unwrap();
        assert_eq!(built.len(), 1);
        assert_eq!(
            built[0].vertices.len(),
            4,
            "corners weld back to the 4 shared vertices"
        );
        for v in &built[0].vertices {
            assert!(
                (Vec3::from_slice(&v.tangent[..3]) - Vec3::X).length() < 1e-5,
                "{:?}",
                v.tangent
            );
            // V grows downward in glTF while Y grows upward: bitangent (0,-1,0)... sign = w.
            assert!(v.tangent[3].abs() == 1.0);
        }
    }

    #[test]
    fn missing_normals_become_flat_and_no_uvs_still_gives_a_frame() {
        let mut p = quad(false);
        p.normals = None;
        let built = build(vec![p]).unwrap();
        assert_eq!(
            built[0].vertices.len(),
            6,
            "flat normals unweld the triangles"
        );
        for v in &built[0].vertices {
            assert_eq!(v.normal, [0.0, 0.0, 1.0]);
            assert!(
                Vec3::from(v.normal)
                    .dot(Vec3::from_slice(&v.tangent[..3]))
                    .abs()
                    < 1e-6
            );
        }
    }

    #[test]
    fn broken_normals_are_repaired_and_non_finite_positions_refused() {
        let mut p = quad(true);
        p.normals = Some(vec![
            [0.0; 3],
            [f32::NAN, 0.0, 0.0],
            [0.0, 0.0, 5.0],
            [0.0, 0.0, 1.0],
        ]);
        let built = build(vec![p]).unwrap();
        assert!(
            built[0]
                .vertices
                .iter()
                .all(|v| v.normal == [0.0, 0.0, 1.0])
        );
        let mut p = quad(true);
        p.positions[2][1] = f32::INFINITY;
        assert!(build(vec![p]).unwrap_err().contains("position 2"));
    }

    #[test]
    fn mirroring_transform_rewinds_and_flips_handedness() {
        let mut p = quad(false);
        p.tangents = Some(vec![[1.0, 0.0, 0.0, 1.0]; 4]);
        p.transform(Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)));
        assert_eq!(&p.indices[..3], &[0, 2, 1]);
        assert_eq!(p.tangents.as_ref().unwrap()[0], [-1.0, 0.0, 0.0, -1.0]);
        // The face normal of the rewound triangle still agrees with the vertex normal.
        assert!(
            face_normal(&p.positions, &p.indices[..3])
                .dot(Vec3::from(p.normals.as_ref().unwrap()[0]))
                > 0.99
        );
    }

    #[test]
    fn primitives_group_by_material_with_default_last() {
        let mut a = quad(false);
        a.material = None;
        let mut b = quad(false);
        b.material = Some(2);
        let c = quad(false);
        let built = build(vec![a, b, c.clone(), c]).unwrap();
        let materials: Vec<_> = built.iter().map(|s| s.material).collect();
        assert_eq!(materials, vec![Some(0), Some(2), None]);
        assert_eq!(
            built[0].indices[6..],
            [4, 5, 6, 4, 6, 7],
            "second quad's indices are offset"
        );
    }
}
