//! FBX import (binary and ASCII, 6.x and 7.x) through [ufbx](https://github.com/ufbx/ufbx).
//!
//! Conventions. For [`ModelSpace::Authored`] (a model baked on its own) ufbx converts the file's own
//! axes and units when it loads: to right-handed, +Y up, +Z front, metres (`target_axes =
//! right_handed_y_up`, `target_unit_meters = 1`), with `SpaceConversion::ModifyGeometry`, so vertices
//! and node transforms are rewritten and no extra root transform is left to apply. Left-handed files are
//! mirrored in Z (`handedness_conversion_axis`), with the winding fixed by ufbx. Such a model stands
//! upright in our right-handed, Y-up world, at the size it was authored. For [`ModelSpace::Unity`] (an
//! object of a Unity scene) nothing is converted: the file's axes and units are what the object's
//! Transform was made for (see `formats::unity`), and a file whose mesh sits in one node is taken in
//! that node's space; a file with several mesh nodes keeps their placement in the file, with a warning.
//!
//! Steps. Every node with a mesh is one instance (a mesh shared by several nodes is emitted once per
//! node), taken in model space by its `geometry_to_world` (geometric transform included); a mirroring
//! transform rewinds its triangles (see [`Primitive::transform`]). Faces are triangulated by ufbx; each
//! material part of the mesh is one primitive, its material looked up in the node's material list (a
//! per-instance override) before the mesh's. Normals are taken when the file has them, otherwise the
//! flat-normal path of [`super::build`] fills them. UV set 0 is flipped to our top-left origin
//! (`v' = 1 - v`; FBX's origin is bottom-left, glTF's and ours top-left).
//!
//! Materials come from ufbx's PBR view, which it fills for every shading model (Lambert and Phong
//! included, Phong's shininess mapped to roughness): base colour = colour (white when a texture replaces
//! it) x base factor, normal map (the PBR or FBX normal-map slot; bump maps are height maps and are
//! left out with a warning), roughness and metalness values and maps (one channel, R), emission.
//! Transparency is not baked: such a material stays opaque, with a warning.
//!
//! Textures. Embedded content becomes an embedded texture; otherwise the file name is resolved inside the
//! bake root, first as written relative to the model, then by its bare name next to the model (exporters
//! often store the artist's absolute path). A texture not found is listed as missing (an error unless
//! `--allow-missing`, which leaves the slot empty and a base colour a checker).
//! TGA (common in FBX, no magic bytes for the texture pipeline to recognise) is transcoded to PNG here.
//!
//! Limits: skinning, blend shapes and animation are ignored (the bind pose is baked); ufbx's allocator is
//! capped so hostile files fail cleanly; out-of-range indices are clamped by ufbx (`IndexErrorHandling`).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{DMat4, DVec4, Mat4};

use super::{
    ChannelUse, ImportedModel, MaterialDesc, ModelSpace, Primitive, TextureSource, TextureUse,
};
use crate::paths::Root;
use crate::texture::{self, Role};

/// Memory ufbx may allocate for the loaded scene, and for its temporary parse state.
const MAX_UFBX_BYTES: usize = 4 << 30;
/// Deeper node hierarchies are refused.
const MAX_NODE_DEPTH: u32 = 128;

type Result<T> = std::result::Result<T, String>;

/// Imports the model at `path` (inside `root`). Errors are messages without the file name; the caller
/// adds it.
pub fn import(path: &Path, root: &Root, space: ModelSpace) -> Result<ImportedModel> {
    let bytes = super::read_limited(path)?;
    let scene = load(&bytes, space)?;
    let base = path.parent().unwrap_or(root.dir());
    let label = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let mut importer = Importer {
        root,
        base,
        label: &label,
        model: ImportedModel {
            source_bytes: bytes.len() as u64,
            ..ImportedModel::default()
        },
        materials: HashMap::new(),
    };
    for warning in scene.metadata.warnings.iter() {
        importer
            .model
            .warnings
            .push(format!("ufbx: {}", warning.description));
    }
    let mesh_nodes = scene.nodes.iter().filter(|n| n.mesh.is_some()).count();
    let in_node_space = space == ModelSpace::Unity && mesh_nodes == 1;
    if space == ModelSpace::Unity && mesh_nodes > 1 {
        importer.model.warnings.push(format!(
            "{mesh_nodes} mesh nodes: placed by their transforms in the file, under the object's \
             Transform (Unity may have held some of them in the object itself)"
        ));
    }
    let mut skinned = false;
    for node in scene.nodes.iter() {
        let Some(mesh) = &node.mesh else { continue };
        skinned |= !mesh.skin_deformers.is_empty() || !mesh.blend_deformers.is_empty();
        let model_from_geometry = match in_node_space {
            true => &node.geometry_to_node,
            false => &node.geometry_to_world,
        };
        importer.instance(node, mesh, matrix(model_from_geometry))?;
    }
    if skinned {
        importer
            .model
            .warnings
            .push("skinning and blend shapes are ignored; the bind pose is baked".into());
    }
    Ok(importer.model)
}

/// Whether `path` names an FBX file (by extension, any case).
pub fn is_fbx(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fbx"))
}

/// Loads FBX `bytes` with the conversions of the module doc.
fn load(bytes: &[u8], space: ModelSpace) -> Result<ufbx::SceneRoot> {
    let limits = || ufbx::AllocatorOpts {
        memory_limit: MAX_UFBX_BYTES,
        ..Default::default()
    };
    let raw = ufbx::LoadOpts {
        temp_allocator: limits(),
        result_allocator: limits(),
        file_format: ufbx::FileFormat::Fbx,
        node_depth_limit: MAX_NODE_DEPTH,
        ignore_animation: true,
        ..Default::default()
    };
    let options = match space {
        ModelSpace::Unity => raw,
        ModelSpace::Authored => ufbx::LoadOpts {
            target_axes: ufbx::CoordinateAxes::right_handed_y_up(),
            target_unit_meters: 1.0,
            space_conversion: ufbx::SpaceConversion::ModifyGeometry,
            handedness_conversion_axis: ufbx::MirrorAxis::Z,
            ..raw
        },
    };
    ufbx::load_memory(bytes, options).map_err(|e| format!("FBX: {}", e.description))
}

struct Importer<'a> {
    root: &'a Root,
    base: &'a Path,
    label: &'a str,
    model: ImportedModel,
    /// ufbx material element id -> index into `model.materials`.
    materials: HashMap<u32, usize>,
}

impl Importer<'_> {
    /// One node's instance of `mesh`: a primitive per material part, in model space.
    fn instance(
        &mut self,
        node: &ufbx::Node,
        mesh: &ufbx::Mesh,
        model_from_geometry: Mat4,
    ) -> Result<()> {
        if !model_from_geometry.is_finite() {
            return Err(format!(
                "node \"{}\" has a non-finite transform",
                node.element.name
            ));
        }
        let mut corners = vec![0u32; mesh.max_face_triangles * 3];
        for part in mesh.material_parts.iter() {
            let material = node
                .materials
                .get(part.index as usize)
                .or_else(|| mesh.materials.get(part.index as usize));
            let material = material.map(|m| self.material(m));
            let mut primitive = Primitive {
                material,
                part: 0,
                normals: mesh.vertex_normal.exists.then(Vec::new),
                uvs: mesh.vertex_uv.exists.then(Vec::new),
                ..Primitive::default()
            };
            let mut welded: HashMap<[u32; 8], u32> = HashMap::new();
            for &face in part.face_indices.iter() {
                let Some(&face) = mesh.faces.get(face as usize) else {
                    continue;
                };
                if face.num_indices < 3 {
                    continue;
                }
                let triangles = mesh.triangulate_face(&mut corners, face) as usize;
                for &corner in &corners[..triangles * 3] {
                    let index = corner_vertex(mesh, corner as usize, &mut primitive, &mut welded)?;
                    primitive.indices.push(index);
                }
            }
            primitive.transform(model_from_geometry);
            self.model.primitives.push(primitive);
        }
        Ok(())
    }

    /// The index of `material` in the import, converting it on first use.
    fn material(&mut self, material: &ufbx::Material) -> usize {
        if let Some(&index) = self.materials.get(&material.element.element_id) {
            return index;
        }
        let desc = self.convert_material(material);
        self.model.materials.push(desc);
        let index = self.model.materials.len() - 1;
        self.materials.insert(material.element.element_id, index);
        index
    }

    fn convert_material(&mut self, material: &ufbx::Material) -> MaterialDesc {
        let name = material.element.name.to_string();
        let pbr = &material.pbr;
        let mut desc = MaterialDesc::default();
        desc.params.name = name.clone();

        desc.base_color = self.texture_use(&name, "base colour", &pbr.base_color, Role::Albedo);
        let color = match desc.base_color {
            Some(_) => [1.0; 3],
            None if pbr.base_color.has_value => vec3(&pbr.base_color.value_vec4),
            None => [1.0; 3],
        };
        let factor = scalar(&pbr.base_factor).unwrap_or(1.0);
        let [r, g, b] = color.map(|c| (c * factor).clamp(0.0, 1.0));
        desc.params.base_color_factor = [r, g, b, 1.0];

        let normal_map = match pbr.normal_map.texture.is_some() {
            true => &pbr.normal_map,
            false => &material.fbx.normal_map,
        };
        desc.normal = self.texture_use(&name, "normal", normal_map, Role::Normal);
        if desc.normal.is_none() && material.fbx.bump.texture.is_some() {
            self.model.warnings.push(format!(
                "material {name}: bump (height) map left out; only normal maps are baked"
            ));
        }

        desc.params.metallic_factor = scalar(&pbr.metalness).unwrap_or(0.0).clamp(0.0, 1.0);
        desc.params.roughness_factor = scalar(&pbr.roughness).unwrap_or(0.5).clamp(0.0, 1.0);
        let mask = Role::Mask { channel: 0 };
        desc.metallic = self
            .texture_use(&name, "metalness", &pbr.metalness, mask)
            .map(|texture| ChannelUse {
                texture,
                channel: 0,
            });
        if material.features.roughness_as_glossiness.enabled && pbr.roughness.texture.is_some() {
            self.model.warnings.push(format!(
                "material {name}: glossiness map left out (roughness maps only)"
            ));
        } else {
            desc.roughness = self
                .texture_use(&name, "roughness", &pbr.roughness, mask)
                .map(|texture| ChannelUse {
                    texture,
                    channel: 0,
                });
        }
        if desc.metallic.is_some() {
            desc.params.metallic_factor = 1.0;
        }
        if desc.roughness.is_some() {
            desc.params.roughness_factor = 1.0;
        }

        desc.emissive = self.texture_use(&name, "emission", &pbr.emission_color, Role::Emissive);
        let emission = match desc.emissive {
            Some(_) => [1.0; 3],
            None if pbr.emission_color.has_value => vec3(&pbr.emission_color.value_vec4),
            None => [0.0; 3],
        };
        let strength = scalar(&pbr.emission_factor).unwrap_or(1.0);
        desc.params.emissive_factor = emission.map(|c| (c * strength).max(0.0));

        if scalar(&pbr.opacity).is_some_and(|o| o < 0.999) || pbr.opacity.texture.is_some() {
            self.model.warnings.push(format!(
                "material {name}: transparency is not baked; the material is opaque"
            ));
        }
        let p = &mut desc.params;
        let factors = p
            .base_color_factor
            .iter()
            .chain(&p.emissive_factor)
            .chain([&p.metallic_factor, &p.roughness_factor]);
        if factors.into_iter().any(|f| !f.is_finite()) {
            self.model.warnings.push(format!(
                "material {name}: a non-finite factor; defaults used"
            ));
            *p = formats::pack::Material {
                name,
                ..Default::default()
            };
        }
        desc
    }

    /// The texture of a material map, if it has one that can be found (else a warning).
    fn texture_use(
        &mut self,
        material: &str,
        slot: &str,
        map: &ufbx::MaterialMap,
        role: Role,
    ) -> Option<TextureUse> {
        let texture = map.texture.as_ref()?;
        let file = match texture.type_ {
            ufbx::TextureType::File => texture,
            _ => match texture.file_textures.first() {
                Some(file) => {
                    self.model.warnings.push(format!(
                        "material {material}: {slot} texture \"{}\" is {:?}; its first file is used",
                        texture.element.name, texture.type_
                    ));
                    file
                }
                None => return None,
            },
        };
        match self.texture_source(file) {
            Ok(Ok(source)) => Some(TextureUse { source, role }),
            Ok(Err(written)) => {
                super::missing_texture(&mut self.model.missing, &written, material, slot, role)
            }
            Err(e) => {
                self.model.warnings.push(format!(
                    "material {material}: {slot} texture left empty: {e}"
                ));
                None
            }
        }
    }

    /// The texture's source; the inner error is the file name as written when it is not found.
    fn texture_source(
        &mut self,
        texture: &ufbx::Texture,
    ) -> Result<std::result::Result<TextureSource, String>> {
        let written = match texture.relative_filename.is_empty() {
            true => texture.filename.to_string(),
            false => texture.relative_filename.to_string(),
        }
        .replace('\\', "/");
        let name = written.rsplit('/').next().unwrap_or_default().to_owned();
        let content: &[u8] = &texture.content;
        if !content.is_empty() {
            self.model.source_bytes += content.len() as u64;
            let label = format!(
                "{}#{}",
                self.label,
                if name.is_empty() {
                    texture.element.name.to_string()
                } else {
                    name.clone()
                }
            );
            let bytes = transcode_tga(&name, content.to_vec())?;
            return Ok(Ok(TextureSource::embedded(label, bytes)));
        }
        let Some(path) = self.find_file(&written, &name)? else {
            return Ok(Err(written));
        };
        if is_tga(&name) {
            let label = self.root.display(&path);
            let bytes = super::read_limited(&path).map_err(|e| format!("{label}: {e}"))?;
            let bytes = transcode_tga(&name, bytes).map_err(|e| format!("{label}: {e}"))?;
            return Ok(Ok(TextureSource::embedded(label, bytes)));
        }
        Ok(Ok(TextureSource::File(path)))
    }

    /// An external texture inside the root: as written relative to the model, else by name beside it;
    /// `None` when it is not there.
    fn find_file(&self, written: &str, name: &str) -> Result<Option<PathBuf>> {
        if written.is_empty() {
            return Err("the texture names no file".into());
        }
        let candidates = [written, name].map(|c| self.root.resolve(self.base, c));
        Ok(candidates.iter().flatten().find(|p| p.is_file()).cloned())
    }
}

/// Appends (or reuses) the vertex of one triangle corner (an index into the mesh's face corners).
fn corner_vertex(
    mesh: &ufbx::Mesh,
    corner: usize,
    primitive: &mut Primitive,
    welded: &mut HashMap<[u32; 8], u32>,
) -> Result<u32> {
    let attribute = |a: &ufbx::VertexVec3| {
        let value = a
            .indices
            .get(corner)
            .and_then(|&i| a.values.get(i as usize));
        value.map(|v| [v.x as f32, v.y as f32, v.z as f32])
    };
    let position = attribute(&mesh.vertex_position).ok_or("a face corner has no position")?;
    let normal = match mesh.vertex_normal.exists {
        true => attribute(&mesh.vertex_normal).unwrap_or_default(),
        false => [0.0; 3],
    };
    let uv = match mesh.vertex_uv.exists {
        true => {
            let a = &mesh.vertex_uv;
            let value = a
                .indices
                .get(corner)
                .and_then(|&i| a.values.get(i as usize));
            value.map_or([0.0; 2], |v| [v.x as f32, 1.0 - v.y as f32])
        }
        false => [0.0; 2],
    };
    let key = [
        position[0],
        position[1],
        position[2],
        normal[0],
        normal[1],
        normal[2],
        uv[0],
        uv[1],
    ]
    .map(f32::to_bits);
    let next = u32::try_from(primitive.positions.len())
        .map_err(|_| "more than 2^32 vertices".to_string())?;
    let index = *welded.entry(key).or_insert(next);
    if index == next {
        primitive.positions.push(position);
        if let Some(normals) = &mut primitive.normals {
            normals.push(normal);
        }
        if let Some(uvs) = &mut primitive.uvs {
            uvs.push(uv);
        }
    }
    Ok(index)
}

/// ufbx's affine 3x4 matrix (column-major columns `m_0` .. `m_3`) as a glam matrix.
fn matrix(m: &ufbx::Matrix) -> Mat4 {
    DMat4::from_cols(
        DVec4::new(m.m00, m.m10, m.m20, 0.0),
        DVec4::new(m.m01, m.m11, m.m21, 0.0),
        DVec4::new(m.m02, m.m12, m.m22, 0.0),
        DVec4::new(m.m03, m.m13, m.m23, 1.0),
    )
    .as_mat4()
}

fn vec3(v: &ufbx::Vec4) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// A map's scalar value, when the file sets one.
fn scalar(map: &ufbx::MaterialMap) -> Option<f32> {
    map.has_value.then_some(map.value_vec4.x as f32)
}

fn is_tga(name: &str) -> bool {
    name.to_ascii_lowercase().ends_with(".tga")
}

/// TGA bytes (by file name: TGA has no magic bytes) re-encoded as PNG, within the texture limits; other
/// bytes unchanged.
fn transcode_tga(name: &str, bytes: Vec<u8>) -> Result<Vec<u8>> {
    if !is_tga(name) {
        return Ok(bytes);
    }
    let limits = texture::Limits::default();
    let fail = |e: image::ImageError| format!("TGA decode failed: {e}");
    let mut image_limits = image::Limits::default();
    image_limits.max_alloc = Some(limits.max_alloc);
    image_limits.max_image_width = Some(limits.max_width);
    image_limits.max_image_height = Some(limits.max_height);
    let mut reader =
        image::ImageReader::with_format(std::io::Cursor::new(&bytes), image::ImageFormat::Tga);
    reader.limits(image_limits);
    let decoded = reader.decode().map_err(fail)?;
    let mut png = std::io::Cursor::new(Vec::new());
    decoded
        .write_to(&mut png, image::ImageFormat::Png)
        .map_err(|e| format!("TGA to PNG failed: {e}"))?;
    Ok(png.into_inner())
}
