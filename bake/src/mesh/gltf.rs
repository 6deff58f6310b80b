//! glTF 2.0 import (`.gltf` + external `.bin`, `.glb`, embedded base64).
//!
//! The `gltf` crate parses and validates the JSON (indices between objects); buffers and images are
//! loaded here so every URI is resolved inside the bake root and every size is bounded before anything is
//! allocated. A model baked on its own is imported node by node (each node with a mesh becomes an object
//! at its world transform from the hierarchy, each glTF mesh one pack mesh that its nodes share); one
//! that a scene's object places is flattened into model space. Skinned meshes are taken in their bind
//! pose (the mesh's own vertices, node transform ignored as the spec requires for skinned nodes).
//!
//! Validation policy: what this importer reads must be valid, or the model is refused — the asset version,
//! the GLB container, buffer views against their buffers and the stride rules, the node graph (a forest,
//! scenes listing roots), node transforms (a matrix or TRS, never both; unit rotations), and every accessor
//! it reads (see `accessor`). Errors in parts it does not read (skins, animations, unused images,
//! accessor min/max metadata) do not stop the bake; a camera it cannot use is left out with a warning.

use std::path::Path;

use base64::Engine;
use formats::pack::AlphaMode;
use glam::Mat4;

use super::{
    ChannelUse, ImportedModel, MaterialDesc, ModelCamera, Primitive, TextureSource, TextureUse,
    accessor,
};
use crate::paths::{Root, percent_decode};
use crate::texture::Role;

/// Deeper node hierarchies are refused (it also stops cycles, which validation does not catch).
const MAX_NODE_DEPTH: usize = 128;

type Result<T> = std::result::Result<T, String>;

/// Imports the model at `path` (inside `root`): flattened into model space, or `by_node`, each node
/// with a mesh a [`super::ModelNode`] and each glTF mesh a part in its own space (shared by the nodes
/// that name it). Errors are messages without the file name; the caller adds it.
pub fn import(path: &Path, root: &Root, by_node: bool) -> Result<ImportedModel> {
    let bytes = super::read_limited(path)?;
    let gltf = parse(&bytes)?;
    let base = path.parent().unwrap_or(root.dir());
    let label = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let mut warnings = Vec::new();
    let buffers = load_buffers(&gltf, base, root, &mut warnings)?;
    let mut model = ImportedModel {
        source_bytes: bytes.len() as u64,
        warnings,
        ..ImportedModel::default()
    };
    let external: u64 = gltf
        .buffers()
        .filter(|b| matches!(b.source(), gltf::buffer::Source::Uri(u) if !u.starts_with("data:")))
        .map(|b| b.length() as u64)
        .sum();
    model.source_bytes += external;
    for material in gltf.materials() {
        model.materials.push(import_material(
            &material,
            &buffers,
            base,
            root,
            &label,
            &mut model.warnings,
        )?);
    }
    let scene = gltf.default_scene().or_else(|| gltf.scenes().next());
    let roots: Vec<gltf::Node> = match &scene {
        Some(scene) => scene.nodes().collect(),
        // No scene: every node that is nobody's child is a root.
        None => {
            let children: std::collections::HashSet<usize> = gltf
                .nodes()
                .flat_map(|n| n.children().map(|c| c.index()).collect::<Vec<_>>())
                .collect();
            gltf.nodes()
                .filter(|n| !children.contains(&n.index()))
                .collect()
        }
    };
    let mut skinned = false;
    // By node: the glTF mesh of each part.
    let mut parts: Vec<usize> = Vec::new();
    let mut stack: Vec<(gltf::Node, Mat4, usize)> = roots
        .into_iter()
        .rev()
        .map(|n| (n, Mat4::IDENTITY, 0))
        .collect();
    while let Some((node, parent, depth)) = stack.pop() {
        if depth > MAX_NODE_DEPTH {
            return Err(format!(
                "node hierarchy deeper than {MAX_NODE_DEPTH} (a cycle?) at node {}",
                node.index()
            ));
        }
        let local = Mat4::from_cols_array_2d(&node.transform().matrix());
        let model_from_node = parent * local;
        if let Some(camera) = node.camera() {
            let json = &gltf.as_json().cameras[camera.index()];
            import_camera(&node, camera.index(), json, model_from_node, &mut model);
        }
        if let Some(light) = node.light() {
            import_light(&node, &light, model_from_node, &mut model)?;
        }
        if let Some(mesh) = node.mesh() {
            let transform = match node.skin() {
                Some(_) => {
                    skinned = true;
                    Mat4::IDENTITY
                }
                None => model_from_node,
            };
            if !transform.is_finite() {
                return Err(format!("node {} has a non-finite transform", node.index()));
            }
            // By node: each glTF mesh is one part, imported once, in its own space.
            let part = match by_node {
                true => match parts.iter().position(|&m| m == mesh.index()) {
                    Some(part) => Some((part, false)),
                    None => {
                        parts.push(mesh.index());
                        Some((parts.len() - 1, true))
                    }
                },
                false => None,
            };
            if let Some((part, _)) = part {
                let name = node
                    .name()
                    .or(mesh.name())
                    .map_or_else(|| format!("node {}", node.index()), str::to_owned);
                model.nodes.push(super::ModelNode {
                    name,
                    model_from_node: transform,
                    part,
                });
            }
            if part.is_none_or(|(_, first)| first) {
                for primitive in mesh.primitives() {
                    let context = |e: String| {
                        format!("mesh {} primitive {}: {e}", mesh.index(), primitive.index())
                    };
                    if let Some(mut p) = import_primitive(&primitive, &buffers, &mut model.warnings)
                        .map_err(context)?
                    {
                        match part {
                            Some((part, _)) => p.part = part,
                            None => p.transform(transform),
                        }
                        model.primitives.push(p);
                    }
                }
            }
        }
        let children: Vec<_> = node.children().collect();
        stack.extend(
            children
                .into_iter()
                .rev()
                .map(|c| (c, model_from_node, depth + 1)),
        );
    }
    if skinned {
        model.warnings.push(
            "skinned mesh imported in its bind pose; skins and animations are ignored".into(),
        );
    }
    Ok(model)
}

/// A camera node: perspective cameras are kept (named after the camera, else the node); orthographic
/// ones, inconsistent ones and degenerate transforms are left out with a warning. The JSON is read
/// directly: `gltf::Camera::projection` panics on a camera whose type names the projection it lacks.
fn import_camera(
    node: &gltf::Node,
    index: usize,
    json: &gltf::json::camera::Camera,
    model_from_camera: Mat4,
    model: &mut ImportedModel,
) {
    use gltf::json::camera::Type;
    use gltf::json::validation::Checked;
    let name = json
        .name
        .as_deref()
        .or(node.name())
        .map_or_else(|| format!("camera {index}"), str::to_owned);
    let fov_y = match (&json.type_, &json.perspective) {
        (Checked::Valid(Type::Perspective), Some(perspective)) => perspective.yfov.to_degrees(),
        (Checked::Valid(Type::Orthographic), _) => {
            model.warnings.push(format!(
                "camera \"{name}\" is orthographic; only perspective cameras are kept"
            ));
            return;
        }
        _ => {
            model.warnings.push(format!(
                "camera \"{name}\" has no perspective projection; left out"
            ));
            return;
        }
    };
    if !(model_from_camera.is_finite() && fov_y > 0.0 && fov_y < 180.0) {
        model.warnings.push(format!(
            "camera \"{name}\" has a non-finite transform or a field of view outside (0, 180) degrees; left out"
        ));
        return;
    }
    model.cameras.push(ModelCamera {
        name,
        model_from_camera,
        fov_y,
    });
}

/// A `KHR_lights_punctual` light at a node: its colour times its intensity (directional lux, point
/// and spot candela) over the runtime's per-unit scale (`formats::limits`), shining down the node's -Z,
/// casting shadows (glTF says nothing of shadows, and a sun that casts none looks wrong). A light past
/// the limits refuses the model; a range is not kept (the renderer windows the inverse-square falloff
/// at its own cutoff), with a warning.
fn import_light(
    node: &gltf::Node,
    light: &gltf::khr_lights_punctual::Light,
    model_from_light: Mat4,
    model: &mut ImportedModel,
) -> Result<()> {
    use formats::pack::LightKind;
    use gltf::khr_lights_punctual::Kind;
    let name = light
        .name()
        .or(node.name())
        .map_or_else(|| format!("light {}", light.index()), str::to_owned);
    if !model_from_light.is_finite() {
        return Err(format!("light \"{name}\" has a non-finite transform"));
    }
    let directional = matches!(light.kind(), Kind::Directional);
    let per_unit = match directional {
        true => f64::from(formats::limits::DIRECTIONAL_LUX_PER_UNIT),
        false => formats::limits::intensity_per_unit_cd(),
    };
    let intensity = f64::from(light.intensity());
    if !intensity.is_finite() || intensity < 0.0 {
        return Err(format!(
            "light \"{name}\" has an intensity of {intensity}; it must be finite and not negative"
        ));
    }
    let color = light
        .color()
        .map(|c| (f64::from(c) * intensity / per_unit) as f32);
    if let Some(problem) = formats::limits::light_colour_problem(color, directional) {
        let unit = if directional { "lx" } else { "cd" };
        return Err(format!(
            "light \"{name}\" (intensity {intensity} {unit}) {problem}"
        ));
    }
    if let Some(range) = light.range() {
        model.warnings.push(format!(
            "light \"{name}\": its range ({range} m) is not kept; the renderer fades inverse-square light at its own cutoff"
        ));
    }
    let down = [0.0, 0.0, -1.0];
    let kind = match light.kind() {
        Kind::Directional => LightKind::Directional { direction: down },
        Kind::Point => LightKind::Point,
        Kind::Spot {
            inner_cone_angle,
            outer_cone_angle,
        } => LightKind::Spot {
            direction: down,
            cos_inner: inner_cone_angle.cos(),
            cos_outer: outer_cone_angle.cos(),
        },
    };
    let light = formats::pack::Light {
        color,
        kind,
        cast_shadows: true,
    };
    model.lights.push(super::ModelLight {
        name,
        model_from_light,
        light: super::transformed_light(&light, model_from_light),
    });
    Ok(())
}

/// `gltf::Gltf::from_slice`, with two inputs that crash gltf 1.4 refused first: a GLB header whose
/// length is below the header's own size (an integer underflow) and a POSITION attribute naming a missing
/// accessor (its validation hook indexes before checking).
fn parse(bytes: &[u8]) -> Result<gltf::Gltf> {
    const GLB_HEADER_BYTES: u32 = 12;
    if bytes.starts_with(b"glTF") {
        let length = bytes
            .get(8..12)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
        if length.is_none_or(|l| l < GLB_HEADER_BYTES) {
            return Err(format!(
                "invalid GLB: header length {length:?} is shorter than the {GLB_HEADER_BYTES}-byte header"
            ));
        }
    }
    let unchecked = gltf::Gltf::from_slice_without_validation(bytes)
        .map_err(|e| format!("invalid glTF: {e}"))?;
    let json = unchecked.document.into_json();
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let position = primitive
                .attributes
                .get(&gltf::json::validation::Checked::Valid(
                    gltf::Semantic::Positions,
                ));
            if let Some(index) = position
                && index.value() >= json.accessors.len()
            {
                return Err(format!(
                    "invalid glTF: mesh {m} primitive {p}: POSITION accessor {} does not exist",
                    index.value()
                ));
            }
        }
    }
    // gltf's own message starts with "invalid glTF".
    let document = gltf::Document::from_json(json).map_err(|e| e.to_string())?;
    check_structure(bytes, document.as_json()).map_err(|e| format!("invalid glTF: {e}"))?;
    Ok(gltf::Gltf {
        document,
        blob: unchecked.blob,
    })
}

/// The GLB container: the declared length is the file's, chunks are 4-byte aligned and inside the file,
/// JSON comes first and neither JSON nor BIN repeats.
fn check_glb(bytes: &[u8]) -> Result<()> {
    let u32_at = |at: usize| {
        bytes
            .get(at..at + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    let declared = u32_at(8).unwrap_or(0) as usize;
    if declared != bytes.len() {
        return Err(format!(
            "GLB header says {declared} bytes, the file has {}",
            bytes.len()
        ));
    }
    const JSON: u32 = 0x4E4F_534A;
    const BIN: u32 = 0x004E_4942;
    let (mut at, mut seen_bin) = (12, false);
    while at < bytes.len() {
        let (Some(length), Some(kind)) = (u32_at(at), u32_at(at + 4)) else {
            return Err(format!("GLB chunk header at byte {at} is cut off"));
        };
        let length = length as usize;
        if !length.is_multiple_of(4) {
            return Err(format!(
                "GLB chunk at byte {at} has length {length}, not a multiple of 4"
            ));
        }
        if at + 8 + length > bytes.len() {
            return Err(format!(
                "GLB chunk at byte {at} ({length} bytes) runs past the end of the file"
            ));
        }
        match kind {
            JSON if at == 12 => {}
            JSON => return Err("GLB has a second JSON chunk".into()),
            _ if at == 12 => return Err("GLB does not start with its JSON chunk".into()),
            BIN if seen_bin => return Err("GLB has a second BIN chunk".into()),
            BIN => seen_bin = true,
            _ => {} // Unknown chunk types are skipped, as the spec allows.
        }
        at += 8 + length;
    }
    Ok(())
}

/// "major.minor" as numbers.
fn version(v: &str) -> Option<(u32, u32)> {
    let (major, minor) = v.split_once('.')?;
    Some((major.parse().ok()?, minor.parse().ok()?))
}

/// The parts of a document this importer relies on, checked beyond what `gltf` validates (see the module
/// doc for the policy).
fn check_structure(bytes: &[u8], json: &gltf::json::Root) -> Result<()> {
    let asset = &json.asset;
    let Some(asset_version @ (2, _)) = version(&asset.version) else {
        return Err(format!("asset version \"{}\" is not 2.x", asset.version));
    };
    if let Some(min) = &asset.min_version
        && version(min).is_none_or(|m| m > asset_version)
    {
        return Err(format!(
            "asset minVersion \"{min}\" is above the version \"{}\"",
            asset.version
        ));
    }
    if bytes.starts_with(b"glTF") {
        check_glb(bytes)?;
    }
    for (v, view) in json.buffer_views.iter().enumerate() {
        let buffer_len = json.buffers[view.buffer.value()].byte_length.0;
        let end = view
            .byte_offset
            .map_or(0, |o| o.0)
            .checked_add(view.byte_length.0);
        if end.is_none_or(|end| end > buffer_len) {
            return Err(format!(
                "buffer view {v} ends past its buffer's {buffer_len} bytes"
            ));
        }
        if let Some(stride) = view.byte_stride
            && (!(4..=252).contains(&stride.0) || stride.0 % 4 != 0)
        {
            return Err(format!(
                "buffer view {v}: byteStride {} is not a multiple of 4 in 4..=252",
                stride.0
            ));
        }
        if let Some(stride) = view.byte_stride
            && stride.0 as u64 > view.byte_length.0
        {
            return Err(format!(
                "buffer view {v}: byteStride {} exceeds its byteLength {}",
                stride.0, view.byte_length.0
            ));
        }
    }
    let mut parent = vec![None; json.nodes.len()];
    for (n, node) in json.nodes.iter().enumerate() {
        for child in node.children.iter().flatten() {
            if parent[child.value()].replace(n).is_some() {
                return Err(format!("node {} has more than one parent", child.value()));
            }
        }
        let trs = node.translation.is_some() || node.rotation.is_some() || node.scale.is_some();
        if node.matrix.is_some() && trs {
            return Err(format!("node {n} has both a matrix and TRS properties"));
        }
        if let Some(q) = &node.rotation {
            let len2: f32 = q.0.iter().map(|c| c * c).sum();
            // Exporters write 6 to 7 digits; anything further off than that is not a rotation.
            if (len2 - 1.0).abs() >= 1e-3 || len2.is_nan() {
                return Err(format!(
                    "node {n}: rotation {:?} is not a unit quaternion",
                    q.0
                ));
            }
        }
    }
    for n in 0..json.nodes.len() {
        // With at most one parent each, walking up from a node either reaches a root or loops.
        let mut at = n;
        for _ in 0..=json.nodes.len() {
            match parent[at] {
                Some(p) if p == n => return Err(format!("node {n} is its own ancestor (a cycle)")),
                Some(p) => at = p,
                None => break,
            }
        }
    }
    for (s, scene) in json.scenes.iter().enumerate() {
        if let Some(node) = scene.nodes.iter().find(|n| parent[n.value()].is_some()) {
            return Err(format!(
                "scene {s} lists node {}, which is not a root",
                node.value()
            ));
        }
    }
    Ok(())
}

/// Files a model references (external buffers, then images), resolved inside the root, for `bake check`.
pub fn external_files(
    path: &Path,
    root: &Root,
    warnings: &mut Vec<String>,
) -> Result<
    Vec<(
        ExternalKind,
        std::result::Result<std::path::PathBuf, String>,
    )>,
> {
    let gltf = parse(&super::read_limited(path)?)?;
    let base = path.parent().unwrap_or(root.dir());
    let buffers = gltf.buffers().filter_map(|b| match b.source() {
        gltf::buffer::Source::Uri(uri) if !uri.starts_with("data:") => {
            Some((ExternalKind::Buffer, uri))
        }
        _ => None,
    });
    let images = gltf.images().filter_map(|i| match i.source() {
        gltf::image::Source::Uri { uri, .. } if !uri.starts_with("data:") => {
            Some((ExternalKind::Image, uri))
        }
        _ => None,
    });
    let files = buffers.chain(images).map(|(kind, uri)| {
        let path = root.resolve_any_case(base, &percent_decode(uri), warnings);
        (kind, path)
    });
    Ok(files.collect())
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExternalKind {
    Buffer,
    Image,
}

/// Decodes a `data:` URI's payload (base64 or percent-encoded).
fn decode_data_uri(uri: &str) -> Option<Result<Vec<u8>>> {
    let rest = uri.strip_prefix("data:")?;
    let Some((meta, payload)) = rest.split_once(',') else {
        return Some(Err("data URI without a comma".into()));
    };
    Some(match meta.ends_with(";base64") {
        true => base64::engine::general_purpose::STANDARD
            .decode(payload.trim())
            .map_err(|e| format!("data URI is not valid base64: {e}")),
        false => Ok(percent_decode(payload).into_bytes()),
    })
}

/// Reads what a URI points at: a data URI, or a file relative to `base` that must stay in the root.
fn load_uri(uri: &str, base: &Path, root: &Root, warnings: &mut Vec<String>) -> Result<Vec<u8>> {
    if let Some(data) = decode_data_uri(uri) {
        return data;
    }
    if uri.contains("://") {
        return Err(format!("URI \"{uri}\" is not a relative file reference"));
    }
    let path = root.resolve_any_case(base, &percent_decode(uri), warnings)?;
    super::read_limited(&path)
        .map_err(|e| format!("{} (from URI \"{uri}\"): {e}", root.display(&path)))
}

fn load_buffers(
    gltf: &gltf::Gltf,
    base: &Path,
    root: &Root,
    warnings: &mut Vec<String>,
) -> Result<Vec<Vec<u8>>> {
    gltf.buffers()
        .map(|buffer| {
            let data = match buffer.source() {
                gltf::buffer::Source::Bin => gltf.blob.clone().ok_or_else(|| {
                    format!(
                        "buffer {} refers to a missing GLB binary chunk",
                        buffer.index()
                    )
                })?,
                gltf::buffer::Source::Uri(uri) => load_uri(uri, base, root, warnings)
                    .map_err(|e| format!("buffer {}: {e}", buffer.index()))?,
            };
            if data.len() < buffer.length() {
                return Err(format!(
                    "buffer {} has {} bytes but declares byteLength {}",
                    buffer.index(),
                    data.len(),
                    buffer.length()
                ));
            }
            Ok(data)
        })
        .collect()
}

fn import_primitive(
    primitive: &gltf::Primitive,
    buffers: &[Vec<u8>],
    warnings: &mut Vec<String>,
) -> Result<Option<Primitive>> {
    use gltf::mesh::Mode;
    let mode = primitive.mode();
    if !matches!(
        mode,
        Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
    ) {
        warnings.push(format!(
            "primitive with mode {mode:?} skipped (only triangles are drawn)"
        ));
        return Ok(None);
    }
    let positions_accessor = primitive
        .get(&gltf::Semantic::Positions)
        .ok_or("no POSITION attribute")?;
    let positions: Vec<[f32; 3]> = accessor::read_f32(&positions_accessor, buffers)?;
    let count = positions.len();
    let attribute = |semantic: gltf::Semantic| primitive.get(&semantic);
    let normals = attribute(gltf::Semantic::Normals)
        .map(|a| accessor::read_f32::<3>(&a, buffers))
        .transpose()?;
    let tangents = attribute(gltf::Semantic::Tangents)
        .map(|a| accessor::read_f32::<4>(&a, buffers))
        .transpose()?;
    let uvs = attribute(gltf::Semantic::TexCoords(0))
        .map(|a| accessor::read_f32::<2>(&a, buffers))
        .transpose()?;
    for (name, len) in [
        ("NORMAL", normals.as_ref().map(Vec::len)),
        ("TANGENT", tangents.as_ref().map(Vec::len)),
        ("TEXCOORD_0", uvs.as_ref().map(Vec::len)),
    ] {
        if let Some(len) = len
            && len != count
        {
            return Err(format!(
                "{name} has {len} elements but POSITION has {count}"
            ));
        }
    }
    let order = match primitive.indices() {
        Some(a) => accessor::read_indices(&a, buffers, count)?,
        None => (0..count as u32).collect(),
    };
    let indices = match mode {
        Mode::TriangleStrip => (2..order.len())
            .flat_map(|i| match i % 2 {
                0 => [order[i - 2], order[i - 1], order[i]],
                _ => [order[i - 1], order[i - 2], order[i]],
            })
            .collect(),
        Mode::TriangleFan => (2..order.len())
            .flat_map(|i| [order[0], order[i - 1], order[i]])
            .collect(),
        _ => {
            if order.len() % 3 != 0 {
                warnings.push(format!(
                    "{} indices is not a multiple of 3; the last partial triangle is dropped",
                    order.len()
                ));
            }
            order[..order.len() / 3 * 3].to_vec()
        }
    };
    Ok(Some(Primitive {
        material: primitive.material().index(),
        part: 0,
        positions,
        normals,
        tangents,
        uvs,
        indices,
    }))
}

/// Where an image's bytes are: an embedded buffer view or data URI, or a file in the root.
fn image_source(
    texture: gltf::Texture,
    buffers: &[Vec<u8>],
    base: &Path,
    root: &Root,
    label: &str,
    warnings: &mut Vec<String>,
) -> Result<TextureSource> {
    let image = texture.source();
    let context = |e: String| format!("image {}: {e}", image.index());
    match image.source() {
        gltf::image::Source::View { view, .. } => {
            let buffer = &buffers[view.buffer().index()];
            let bytes = view
                .offset()
                .checked_add(view.length())
                .and_then(|end| buffer.get(view.offset()..end))
                .ok_or_else(|| {
                    context(format!(
                        "buffer view {} is outside its buffer",
                        view.index()
                    ))
                })?;
            Ok(TextureSource::embedded(
                format!("{label}#image{}", image.index()),
                bytes.to_vec(),
            ))
        }
        gltf::image::Source::Uri { uri, .. } if uri.starts_with("data:") => {
            let bytes = load_uri(uri, base, root, warnings).map_err(context)?;
            Ok(TextureSource::embedded(
                format!("{label}#image{}", image.index()),
                bytes,
            ))
        }
        gltf::image::Source::Uri { uri, .. } => Ok(TextureSource::File(
            root.resolve_any_case(base, &percent_decode(uri), warnings)
                .map_err(context)?,
        )),
    }
}

fn import_material(
    material: &gltf::Material,
    buffers: &[Vec<u8>],
    base: &Path,
    root: &Root,
    label: &str,
    warnings: &mut Vec<String>,
) -> Result<MaterialDesc> {
    let name = material.name().map_or_else(
        || format!("material{}", material.index().unwrap_or(0)),
        str::to_owned,
    );
    let mut source = |texture: gltf::Texture, tex_coord: u32| -> Result<TextureSource> {
        if tex_coord != 0 {
            warnings.push(format!(
                "material {name}: TEXCOORD_{tex_coord} is not supported, TEXCOORD_0 is used"
            ));
        }
        image_source(texture, buffers, base, root, label, warnings)
    };
    let pbr = material.pbr_metallic_roughness();
    let mut desc = MaterialDesc::default();
    if let Some(info) = pbr.base_color_texture() {
        desc.base_color = Some(TextureUse {
            source: source(info.texture(), info.tex_coord())?,
            role: Role::Albedo,
        });
    }
    if let Some(info) = material.emissive_texture() {
        desc.emissive = Some(TextureUse {
            source: source(info.texture(), info.tex_coord())?,
            role: Role::Emissive,
        });
    }
    if let Some(normal) = material.normal_texture() {
        desc.normal = Some(TextureUse {
            source: source(normal.texture(), normal.tex_coord())?,
            role: Role::Normal,
        });
        desc.params.normal_scale = normal.scale();
    }
    let metal_rough = pbr
        .metallic_roughness_texture()
        .map(|info| source(info.texture(), info.tex_coord()))
        .transpose()?;
    if let Some(src) = &metal_rough {
        desc.set_metal_rough(TextureUse {
            source: src.clone(),
            role: Role::Orm,
        });
    }
    if let Some(occlusion) = material.occlusion_texture() {
        let src = source(occlusion.texture(), occlusion.tex_coord())?;
        // Occlusion packed with metallic-roughness (the common ORM layout) shares that texture's R channel.
        desc.occlusion = Some(match metal_rough.as_ref() == Some(&src) {
            true => ChannelUse {
                texture: TextureUse {
                    source: src,
                    role: Role::Orm,
                },
                channel: 0,
            },
            false => ChannelUse {
                texture: TextureUse {
                    source: src,
                    role: Role::Mask { channel: 0 },
                },
                channel: 0,
            },
        });
        desc.params.occlusion_strength = occlusion.strength();
    }
    let p = &mut desc.params;
    p.name = name;
    p.base_color_factor = pbr.base_color_factor();
    p.metallic_factor = pbr.metallic_factor();
    p.roughness_factor = pbr.roughness_factor();
    let strength = material.emissive_strength().unwrap_or(1.0);
    p.emissive_factor = material.emissive_factor().map(|c| c * strength);
    p.alpha_mode = match material.alpha_mode() {
        gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
        gltf::material::AlphaMode::Mask => AlphaMode::Mask {
            cutoff: material.alpha_cutoff().unwrap_or(0.5),
        },
        gltf::material::AlphaMode::Blend => AlphaMode::Blend,
    };
    p.double_sided = material.double_sided();
    let factors = p.base_color_factor.iter().chain(&p.emissive_factor).chain([
        &p.metallic_factor,
        &p.roughness_factor,
        &p.normal_scale,
        &p.occlusion_strength,
    ]);
    if factors.into_iter().any(|f| !f.is_finite()) {
        return Err(format!("material {}: a factor is not finite", p.name));
    }
    Ok(desc)
}
