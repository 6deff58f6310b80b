//! Wavefront OBJ import, with its MTL materials, through [tobj](https://github.com/Twinklebear/tobj).
//!
//! Conventions. OBJ records neither units nor axes: positions are taken as given, as right-handed, +Y up,
//! metres (what Blender's and Maya's exporters write by default), so no transform is applied. UV set 0 is
//! flipped to our top-left origin (`v' = 1 - v`; OBJ's origin is bottom-left, like FBX's). MTL colours
//! are taken as linear.
//!
//! Steps. A pre-pass checks every face index against the file's vertex, texture-coordinate and normal
//! counts (so a bad index is an error naming its line, and tobj never sees one). tobj then triangulates
//! (fans) and welds each (vertex, UV, normal) triple of an object into one index (`single_index`); points
//! and lines are dropped. Every tobj model (an `o`/`g` group, split again at each `usemtl`) is one
//! primitive; [`super::build`] merges those that share a material into one sub-mesh. Normals are taken
//! when every corner has one (else the flat-normal path of [`super::build`] fills them), UVs likewise.
//!
//! Materials. `mtllib` names are resolved inside the bake root relative to the OBJ (a name leaving the
//! root is an error; a library not found is a warning and its materials stay default). Only materials a
//! face uses are converted:
//! - `Kd` -> base colour factor (white when absent), multiplied by `map_Kd` as the MTL spec says;
//! - `norm`, else `map_Bump` / `bump` -> normal map, `-bm` -> normal scale. Exporters (Blender among them)
//!   write tangent-space normal maps into `map_Bump`; a true height map there will shade wrongly;
//! - roughness: `Pr` (the PBR extension) when present, else from the Blinn-Phong exponent `Ns` (see
//!   [`roughness_from_exponent`]), else 1; metalness: `Pm`, else 0; `map_Pr` / `map_Pm` -> one-channel
//!   (R) maps with their factor set to 1;
//! - `Ke` -> emissive factor, `map_Ke` -> emissive texture (factor white when `Ke` is absent);
//! - `d` (else `1 - Tr`) below 1, or a `map_d`: a warning; transparency is not baked yet (opaque).
//!
//! `Ka`, `Ks` and their maps are ignored.
//!
//! Textures. A map's options (`-o`, `-s`, `-bm`, ...) are skipped; its file name is resolved inside the
//! root relative to the MTL, then by its bare name beside the MTL (exporters often store the artist's
//! absolute path). A name leaving the root is an error; a file not found is listed as missing (an error
//! unless `--allow-missing`, which leaves the slot empty and a base colour a checker). TGA maps are not transcoded here (the texture pipeline reads PNG, JPEG and DDS): a warning,
//! slot empty.
//!
//! Limits: vertex colours, free-form geometry (curves, surfaces) and smoothing groups are ignored; the
//! file must be text (a NUL byte is refused; invalid UTF-8 is replaced, with a warning).

use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::{ChannelUse, ImportedModel, MaterialDesc, Primitive, TextureSource, TextureUse};
use crate::paths::Root;
use crate::texture::Role;

type Result<T> = std::result::Result<T, String>;

/// Imports the model at `path` (inside `root`). Errors are messages without the file name; the caller
/// adds it.
pub fn import(path: &Path, root: &Root) -> Result<ImportedModel> {
    let bytes = super::read_limited(path)?;
    let base = path.parent().unwrap_or(root.dir());
    let mut model = ImportedModel {
        source_bytes: bytes.len() as u64,
        ..ImportedModel::default()
    };
    let text = text(bytes, &mut model.warnings)?;
    let used_names = check_faces(&text)?;
    let libraries = RefCell::new(Libraries {
        root,
        base,
        folders: Vec::new(),
        warnings: Vec::new(),
        error: None,
        source_bytes: 0,
    });
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let parsed = tobj::load_obj_buf(&mut text.as_bytes(), &options, |name| {
        libraries.borrow_mut().load(name)
    });
    let libraries = libraries.into_inner();
    if let Some(error) = libraries.error {
        return Err(error);
    }
    model.warnings.extend(libraries.warnings);
    model.source_bytes += libraries.source_bytes;
    let (objects, materials) = parsed.map_err(|e| format!("OBJ: {e}"))?;
    let materials = materials.unwrap_or_else(|e| {
        model
            .warnings
            .push(format!("material libraries: {e}; default materials used"));
        Vec::new()
    });
    for name in used_names {
        if !materials.iter().any(|m| m.name == name) {
            model.warnings.push(format!(
                "usemtl \"{name}\": no such material in the material libraries; the default material is used"
            ));
        }
    }

    let mut converted: HashMap<usize, usize> = HashMap::new();
    let mut vertex_colours = false;
    for object in objects {
        if object.mesh.indices.is_empty() {
            continue;
        }
        vertex_colours |= !object.mesh.vertex_color.is_empty();
        let material = match object.mesh.material_id {
            Some(id) if id < materials.len() => Some(match converted.get(&id) {
                Some(&index) => index,
                None => {
                    let folder = libraries.folders.get(id).map_or(base, PathBuf::as_path);
                    let desc = material(
                        &materials[id],
                        folder,
                        root,
                        &mut model.warnings,
                        &mut model.missing,
                    )?;
                    model.materials.push(desc);
                    converted.insert(id, model.materials.len() - 1);
                    model.materials.len() - 1
                }
            }),
            _ => None,
        };
        let primitive = primitive(object, material, &mut model.warnings)?;
        model.primitives.push(primitive);
    }
    if model.primitives.is_empty() {
        return Err("no triangles (no `f` line with 3 or more vertices)".into());
    }
    if vertex_colours {
        model.warnings.push("vertex colours are ignored".into());
    }
    Ok(model)
}

/// Whether `path` names an OBJ file (by extension, any case).
pub fn is_obj(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("obj"))
}

/// The file as text: a NUL byte is refused (binary data), invalid UTF-8 replaced with a warning.
fn text(bytes: Vec<u8>, warnings: &mut Vec<String>) -> Result<String> {
    if let Some(at) = bytes.iter().position(|&b| b == 0) {
        return Err(format!(
            "binary data (a NUL byte at offset {at}); OBJ and MTL files are text"
        ));
    }
    String::from_utf8(bytes).or_else(|e| {
        warnings.push("not valid UTF-8; invalid bytes were replaced".into());
        Ok(String::from_utf8_lossy(e.as_bytes()).into_owned())
    })
}

/// Checks every index of every `f` and `l` line (1-based, or negative: relative to the elements defined
/// so far) against what the file defines, and returns the `usemtl` names in first-use order.
fn check_faces(text: &str) -> Result<Vec<String>> {
    const WHAT: [&str; 3] = ["vertex", "texture coordinate", "normal"];
    let kind = |word: Option<&str>| match word {
        Some("v") => Some(0),
        Some("vt") => Some(1),
        Some("vn") => Some(2),
        _ => None,
    };
    let mut totals = [0u64; 3];
    for line in text.lines() {
        if let Some(k) = kind(line.split_whitespace().next()) {
            totals[k] += 1;
        }
    }
    let mut so_far = [0u64; 3];
    let mut used_names: Vec<String> = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let number = number + 1;
        let mut words = line.split_whitespace();
        let first = words.next();
        if let Some(k) = kind(first) {
            so_far[k] += 1;
            continue;
        }
        if first == Some("usemtl") {
            let name = line.split_once(' ').unwrap_or_default().1.trim();
            if !name.is_empty() && !used_names.iter().any(|n| n == name) {
                used_names.push(name.to_owned());
            }
            continue;
        }
        if !matches!(first, Some("f" | "l")) {
            continue;
        }
        for corner in words {
            for (k, part) in corner.split('/').enumerate() {
                if part.is_empty() {
                    continue;
                }
                let Some(what) = WHAT.get(k) else {
                    return Err(format!(
                        "line {number}: face corner \"{corner}\" has more than 3 indices"
                    ));
                };
                let index: i64 = part
                    .parse()
                    .map_err(|_| format!("line {number}: face index \"{part}\" is not a number"))?;
                let (valid, defined) = match index {
                    1.. => (index.unsigned_abs() <= totals[k], totals[k]),
                    0 => (false, totals[k]),
                    _ => (index.unsigned_abs() <= so_far[k], so_far[k]),
                };
                if !valid {
                    return Err(format!(
                        "line {number}: face refers to {what} {index}, but {defined} {what} entries are defined{}",
                        if index < 0 { " before it" } else { "" }
                    ));
                }
            }
        }
    }
    Ok(used_names)
}

/// One tobj model (already triangulated, one index for all attributes) as a primitive.
fn primitive(
    object: tobj::Model,
    material: Option<usize>,
    warnings: &mut Vec<String>,
) -> Result<Primitive> {
    let name = object.name;
    let mesh = object.mesh;
    let positions: Vec<[f32; 3]> = mesh
        .positions
        .chunks_exact(3)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    let count = positions.len();
    if !mesh.indices.len().is_multiple_of(3) || mesh.indices.iter().any(|&i| i as usize >= count) {
        return Err(format!("object \"{name}\": tobj returned invalid indices"));
    }
    let mut complete = |len: usize, what: &str| match len {
        0 => false,
        _ if len == count => true,
        _ => {
            warnings.push(format!(
                "object \"{name}\": some face corners have no {what}; {what}s are left out"
            ));
            false
        }
    };
    let has_normals = complete(mesh.normals.len() / 3, "normal");
    let has_uvs = complete(mesh.texcoords.len() / 2, "texture coordinate");
    let normals = has_normals.then(|| {
        mesh.normals
            .chunks_exact(3)
            .map(|n| [n[0], n[1], n[2]])
            .collect()
    });
    let uvs = has_uvs.then(|| {
        mesh.texcoords
            .chunks_exact(2)
            .map(|t| [t[0], 1.0 - t[1]])
            .collect()
    });
    Ok(Primitive {
        material,
        part: 0,
        positions,
        normals,
        tangents: None,
        uvs,
        indices: mesh.indices,
    })
}

/// tobj's material loader: resolves `mtllib` names inside the root and remembers each material's folder.
struct Libraries<'a> {
    root: &'a Root,
    /// The OBJ's folder, which `mtllib` names are relative to.
    base: &'a Path,
    /// The folder of each material tobj has been given, in its order (it appends each library's).
    folders: Vec<PathBuf>,
    warnings: Vec<String>,
    /// A `mtllib` leaving the root: the import fails with it.
    error: Option<String>,
    source_bytes: u64,
}

impl Libraries<'_> {
    /// One `mtllib` statement. tobj keeps its whole rest of line as one name; several names separated by
    /// spaces (which the format allows) are tried when that name is not a file.
    fn load(&mut self, statement: &Path) -> tobj::MTLLoadResult {
        let statement = statement.to_string_lossy();
        let whole = self.resolve(&statement)?;
        let names: Vec<&str> = match whole.is_file() {
            true => vec![&*statement],
            false => statement.split_whitespace().collect(),
        };
        let mut materials = Vec::new();
        let mut map = Vec::new();
        for name in names {
            let path = match name == statement {
                true => whole.clone(),
                false => self.resolve(name)?,
            };
            let label = self.root.display(&path);
            if !path.is_file() {
                self.warnings.push(format!(
                    "material library \"{label}\" not found; default materials used"
                ));
                continue;
            }
            let loaded = super::read_limited(&path)
                .and_then(|bytes| {
                    self.source_bytes += bytes.len() as u64;
                    text(bytes, &mut self.warnings)
                })
                .map(|text| spell_out_colours(&text, &label, &mut self.warnings))
                .and_then(|text| {
                    tobj::load_mtl_buf(&mut text.as_bytes()).map_err(|e| e.to_string())
                });
            match loaded {
                Ok((mut library, names)) => {
                    let offset = materials.len();
                    map.extend(names.into_iter().map(|(name, i)| (name, i + offset)));
                    let folder = path.parent().unwrap_or(self.base).to_path_buf();
                    self.folders
                        .extend(std::iter::repeat_n(folder, library.len()));
                    materials.append(&mut library);
                }
                Err(e) => self.warnings.push(format!(
                    "material library \"{label}\": {e}; its materials are left out"
                )),
            }
        }
        Ok((materials, map.into_iter().collect()))
    }

    fn resolve(&mut self, name: &str) -> std::result::Result<PathBuf, tobj::LoadError> {
        let relative = formats::scene::normalize_path(name);
        self.root
            .resolve_any_case(self.base, &relative, &mut self.warnings)
            .map_err(|e| {
                self.error.get_or_insert(format!("mtllib \"{name}\": {e}"));
                tobj::LoadError::OpenFileFailed
            })
    }
}

/// MTL text with one-value colours (`Kd 0.5`: the spec lets g and b default to r) spelled out as three,
/// and colour statements with no or two values dropped with a warning (tobj cannot read either).
fn spell_out_colours(text: &str, label: &str, warnings: &mut Vec<String>) -> String {
    let mut out = String::with_capacity(text.len() + 64);
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if let Some(key @ ("Ka" | "Kd" | "Ks" | "Ke")) = words.next() {
            let values: Vec<&str> = words.collect();
            match values[..] {
                [r] => {
                    out.push_str(&format!("{key} {r} {r} {r}\n"));
                    continue;
                }
                [] | [_, _] => {
                    warnings.push(format!(
                        "material library \"{label}\" line {}: \"{key}\" needs 1 or 3 values; ignored",
                        number + 1
                    ));
                    continue;
                }
                _ => {}
            }
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// Perceptual roughness for a Blinn-Phong exponent `Ns`: the microfacet alpha of the same highlight width,
/// `alpha = sqrt(2 / (Ns + 2))` (Walter et al. 2007, "Microfacet Models for Refraction through Rough
/// Surfaces", section 5.2), then `roughness = sqrt(alpha)`, as the renderer squares perceptual roughness.
/// Ns 0 gives 1; Ns 10 gives 0.64; Ns 1000 gives 0.21.
pub fn roughness_from_exponent(ns: f32) -> f32 {
    (2.0 / (ns.max(0.0) + 2.0)).sqrt().sqrt()
}

/// An MTL statement tobj keeps as an unknown parameter (`Pr`, `norm`, `map_Ke`, ...), any case.
fn param<'m>(m: &'m tobj::Material, key: &str) -> Option<&'m str> {
    match m.unknown_param.get(key) {
        Some(value) => Some(value),
        None => m
            .unknown_param
            .iter()
            .find(|(k, _)| k.eq_ignore_ascii_case(key))
            .map(|(_, v)| v.as_str()),
    }
}

/// A scalar statement's value, if it is a finite number.
fn scalar(m: &tobj::Material, key: &str) -> Option<f32> {
    param(m, key)?
        .split_whitespace()
        .next()?
        .parse::<f32>()
        .ok()
        .filter(|v| v.is_finite())
}

fn material(
    m: &tobj::Material,
    folder: &Path,
    root: &Root,
    warnings: &mut Vec<String>,
    missing: &mut Vec<String>,
) -> Result<MaterialDesc> {
    let name = m.name.as_str();
    let mut desc = MaterialDesc::default();
    desc.params.name = name.to_owned();
    let mut finite = |colour: Option<[f32; 3]>, key: &str| {
        let colour = colour?;
        if colour.iter().all(|c| c.is_finite()) {
            return Some(colour);
        }
        warnings.push(format!("material {name}: \"{key}\" is not finite; ignored"));
        None
    };
    let diffuse = finite(m.diffuse, "Kd");
    let emission = finite(m.emissive, "Ke");

    let mut textures = Textures {
        root,
        folder,
        material: name,
        warnings,
        missing,
    };
    let diffuse_map = m.diffuse_texture.as_deref().or(param(m, "map_Kd"));
    desc.base_color = textures.get("base colour", diffuse_map, Role::Albedo)?;
    let normal_map = param(m, "norm")
        .or(m.normal_texture.as_deref())
        .or(param(m, "map_bump"))
        .or(param(m, "bump"));
    desc.normal = textures.get("normal", normal_map, Role::Normal)?;
    if desc.normal.is_some() {
        desc.params.normal_scale = normal_map.and_then(|s| map_statement(s).1).unwrap_or(1.0);
    }
    desc.emissive = textures.get("emission", param(m, "map_Ke"), Role::Emissive)?;
    let mask = Role::Mask { channel: 0 };
    let channel = |texture: TextureUse| ChannelUse {
        texture,
        channel: 0,
    };
    desc.metallic = textures
        .get("metalness", param(m, "map_Pm"), mask)?
        .map(channel);
    desc.roughness = textures
        .get("roughness", param(m, "map_Pr"), mask)?
        .map(channel);
    let warnings = textures.warnings;

    let [r, g, b] = diffuse.unwrap_or([1.0; 3]).map(|c| c.clamp(0.0, 1.0));
    desc.params.base_color_factor = [r, g, b, 1.0];
    desc.params.roughness_factor = match (&desc.roughness, scalar(m, "Pr"), m.shininess) {
        (Some(_), _, _) => 1.0,
        (None, Some(pr), _) => pr,
        (None, None, Some(ns)) if ns.is_finite() => roughness_from_exponent(ns),
        (None, None, _) => 1.0,
    }
    .clamp(0.0, 1.0);
    desc.params.metallic_factor = match desc.metallic {
        Some(_) => 1.0,
        None => scalar(m, "Pm").unwrap_or(0.0).clamp(0.0, 1.0),
    };
    let white_under_map = desc.emissive.is_some().then_some([1.0; 3]);
    desc.params.emissive_factor = emission
        .or(white_under_map)
        .unwrap_or([0.0; 3])
        .map(|c| c.max(0.0));

    let alpha = m
        .dissolve
        .filter(|d| d.is_finite())
        .or_else(|| scalar(m, "Tr").map(|t| 1.0 - t));
    if alpha.is_some_and(|a| a < 0.999) || m.dissolve_texture.is_some() {
        warnings.push(format!(
            "material {name}: transparency is not baked; the material is opaque"
        ));
    }
    Ok(desc)
}

/// Resolves a material's texture maps (see the module doc).
struct Textures<'a> {
    root: &'a Root,
    /// The MTL's folder, which map names are relative to.
    folder: &'a Path,
    material: &'a str,
    warnings: &'a mut Vec<String>,
    missing: &'a mut Vec<String>,
}

/// Where a map statement's file is.
enum Lookup {
    Found(PathBuf),
    /// It is there but cannot be used; the slot stays empty with this warning.
    Unusable(String),
    /// Not in the bake root: the name as written.
    Missing(String),
}

impl Textures<'_> {
    /// The texture of a map statement: `None` when there is none or it cannot be used (a warning); a
    /// file not found is recorded as missing (see [`super::missing_texture`]).
    fn get(
        &mut self,
        slot: &str,
        statement: Option<&str>,
        role: Role,
    ) -> Result<Option<TextureUse>> {
        let Some(statement) = statement else {
            return Ok(None);
        };
        match self.find(slot, statement)? {
            Lookup::Found(path) => Ok(Some(TextureUse {
                source: TextureSource::File(path),
                role,
            })),
            Lookup::Missing(written) => Ok(super::missing_texture(
                self.missing,
                &written,
                self.material,
                slot,
                role,
            )),
            Lookup::Unusable(why) => {
                self.warnings.push(format!(
                    "material {}: {slot} texture left empty: {why}",
                    self.material
                ));
                Ok(None)
            }
        }
    }

    /// The file of a map statement.
    fn find(&mut self, slot: &str, statement: &str) -> Result<Lookup> {
        let (written, _) = map_statement(statement);
        if written.is_empty() {
            return Ok(Lookup::Unusable(format!("\"{statement}\" names no file")));
        }
        let relative = formats::scene::normalize_path(written);
        let bare = relative.rsplit('/').next().unwrap_or_default().to_owned();
        for candidate in [&relative, &bare] {
            let path = self
                .root
                .resolve_any_case(self.folder, candidate, self.warnings)
                .map_err(|e| format!("material {}: {slot} texture: {e}", self.material))?;
            if !path.is_file() {
                continue;
            }
            if bare.to_ascii_lowercase().ends_with(".tga") {
                return Ok(Lookup::Unusable(format!(
                    "\"{written}\" is TGA, which OBJ import does not convert yet"
                )));
            }
            return Ok(Lookup::Found(path));
        }
        Ok(Lookup::Missing(written.to_owned()))
    }
}

/// A map statement's file name and its `-bm` (bump multiplier), past the options that may precede the
/// name: `-o`, `-s`, `-t` (1 to 3 numbers), `-mm` (2), any other (1).
fn map_statement(statement: &str) -> (&str, Option<f32>) {
    fn word(s: &str) -> (&str, &str) {
        let s = s.trim_start();
        s.split_once(char::is_whitespace).unwrap_or((s, ""))
    }
    let mut rest = statement.trim();
    let mut bump = None;
    while rest.starts_with('-') {
        let (option, after) = word(rest);
        rest = after;
        let (min, max) = match option {
            "-o" | "-s" | "-t" => (1, 3),
            "-mm" => (2, 2),
            _ => (1, 1),
        };
        for taken in 0..max {
            let (value, after) = word(rest);
            let number = value.parse::<f32>().ok();
            if taken >= min && number.is_none() {
                break;
            }
            if option == "-bm" {
                bump = number.filter(|b| b.is_finite());
            }
            rest = after;
        }
    }
    (rest.trim(), bump)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_options_are_skipped() {
        assert_eq!(map_statement("wood.png"), ("wood.png", None));
        assert_eq!(
            map_statement("-bm 0.5 -o 0 0 0 my normal.png"),
            ("my normal.png", Some(0.5))
        );
        assert_eq!(
            map_statement("-s 2 2 -blendu on -mm 0 1 tex.jpg"),
            ("tex.jpg", None)
        );
    }

    #[test]
    fn exponent_maps_to_perceptual_roughness() {
        assert_eq!(roughness_from_exponent(0.0), 1.0);
        assert!((roughness_from_exponent(1000.0) - 0.2114).abs() < 1e-3);
        assert!(roughness_from_exponent(-5.0) == 1.0);
    }

    #[test]
    fn face_indices_are_checked_with_line_numbers() {
        let ok = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 -1/-1\nusemtl a\n";
        assert_eq!(check_faces(ok).unwrap(), ["a"]);
        let bad = [
            ("v 0 0 0\nf 1 2 3\n", "line 2: face refers to vertex 2"),
            ("v 0 0 0\nf 1 1 0\n", "vertex 0"),
            ("f -1 1 1\nv 0 0 0\n", "before it"),
            ("v 0 0 0\nf 1/1 1/1 1/1\n", "texture coordinate 1"),
            ("v 0 0 0\nf 1/x 1 1\n", "\"x\" is not a number"),
            ("v 0 0 0\nf 1///1 1 1\n", "more than 3 indices"),
            ("v 0 0 0\nf 99999999999999999999 1 1\n", "not a number"),
        ];
        for (text, expected) in bad {
            let error = check_faces(text).unwrap_err();
            assert!(error.contains(expected), "{text:?}: {error}");
        }
    }

    #[test]
    fn short_colours_are_spelled_out_or_dropped() {
        let mut warnings = Vec::new();
        let text = spell_out_colours("Kd 0.5\nKs 1 1\nKa 1 0 0\n", "m.mtl", &mut warnings);
        assert_eq!(text, "Kd 0.5 0.5 0.5\nKa 1 0 0\n");
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        let text = spell_out_colours("newmtl a\nKd\nKe 2\n", "m.mtl", &mut warnings);
        let (materials, _) = tobj::load_mtl_buf(&mut text.as_bytes()).unwrap();
        assert_eq!(materials[0].diffuse, None);
        assert_eq!(materials[0].emissive, Some([2.0; 3]));
    }
}
