//! The scene's terrain and sky files (the original's `settings/terrain.json` and `settings/sky.json`),
//! and our ocean and clouds files.
//!
//! Terrain: its `heightMap` folder holds `heightMap.png` (grey, 8 or 16 bits; stored as its 16-bit
//! samples, see `formats::pack::HeightMap`) and, optionally, `normalMap.png` (a normal texture), or
//! `procedural` asks for a generated map (see [`crate::terrain`]); `sampleSpacing`, `heightScale`,
//! `heightOffset` and `center` place it (see `formats::scene`); its `material` slots are read like a
//! MeshRenderer's; `grass` is the original's string flag. Sky: its
//! `skybox` folder holds six face images named `right`, `left`, `top`, `bottom`, `front`, `back` (the
//! original's names, for +X, -X, +Y, -Y, +Z, -Z) or ending in `px`, `nx`/`mx`, `py`, `ny`/`my`, `pz`,
//! `nz`/`mz` (as cube-map exports and the Tycho star map name them), any case.
//!
//! Ocean: its settings go into the manifest as they are (see `formats::scene`); it names no other files.
//! Clouds: likewise, and bake makes their noise (see [`crate::clouds`]).
//!
//! A missing folder or image is an error naming the file that refers to it; under `--allow-missing` the
//! terrain or skybox is left out instead and listed as missing. A missing settings file is an error
//! either way.

use std::path::{Path, PathBuf};

use formats::scene;

use crate::BakeError;
use crate::mesh::MaterialDesc;
use crate::paths::Root;
use crate::plan::{Plan, unity_material};
use crate::terrain;
use crate::texture::{self, Limits};

#[derive(Clone, Debug)]
pub struct PlannedTerrain {
    pub name: String,
    pub file: PathBuf,
    pub heights: HeightSource,
    pub material: MaterialDesc,
    pub grass: bool,
    pub scale: terrain::Scale,
    /// World x and z of the map's centre, metres.
    pub center_m: [f64; 2],
}

/// Where a terrain's samples come from.
#[derive(Clone, Debug, PartialEq)]
pub enum HeightSource {
    /// `heightMap.png`.
    Image(PathBuf),
    Procedural(scene::ProceduralTerrain),
}

#[derive(Clone, Debug)]
pub struct PlannedSky {
    pub name: String,
    pub file: PathBuf,
    /// +X, -X, +Y, -Y, +Z, -Z.
    pub skybox: Option<[PathBuf; 6]>,
    pub sun: Option<formats::time_of_day::SunAngles>,
}

/// Face names of the skybox in cube order: the original's word, then the suffixes cube exports use.
const FACES: [(&str, &[&str]); 6] = [
    ("right", &["px"]),
    ("left", &["nx", "mx"]),
    ("top", &["py"]),
    ("bottom", &["ny", "my"]),
    ("front", &["pz"]),
    ("back", &["nz", "mz"]),
];
const IMAGE_EXTENSIONS: [&str; 3] = ["png", "jpg", "jpeg"];

/// Reads a settings file named by the scene (`raw` as written there).
fn read_settings(raw: &str, root: &Root, plan: &mut Plan) -> Result<(PathBuf, Vec<u8>), BakeError> {
    let path = root
        .resolve_raw_any_case(raw, &mut plan.warnings)
        .map_err(BakeError::message)?;
    let bytes = std::fs::read(&path).map_err(|e| BakeError::new(&path, e).in_root(root))?;
    plan.description_bytes += bytes.len() as u64;
    Ok((path, bytes))
}

/// The folder a settings file names, or why it is missing.
fn folder(
    raw: Option<&str>,
    key: &str,
    root: &Root,
    warnings: &mut Vec<String>,
) -> Result<PathBuf, String> {
    let raw = raw.ok_or_else(|| format!("no \"{key}\" folder is given"))?;
    let dir = root.resolve_raw_any_case(raw, warnings)?;
    match dir.is_dir() {
        true => Ok(dir),
        false => Err(format!(
            "\"{key}\" folder {} is missing",
            root.display(&dir)
        )),
    }
}

/// Plans the terrain file `raw`; `None` when it is missing under `allow_missing`.
pub fn plan_terrain(
    raw: &str,
    root: &Root,
    allow_missing: bool,
    plan: &mut Plan,
) -> Result<Option<PlannedTerrain>, BakeError> {
    let (path, bytes) = read_settings(raw, root, plan)?;
    let err = |message: String| BakeError::new(&path, message).in_root(root);
    let (file, warnings) =
        scene::parse_terrain(&bytes, &path).map_err(|e| BakeError::message(e.to_string()))?;
    plan.warnings
        .extend(warnings.iter().map(ToString::to_string));
    let mut planned = PlannedTerrain {
        name: file.name.clone(),
        file: path.clone(),
        heights: HeightSource::Procedural(file.procedural.unwrap_or_default()),
        material: MaterialDesc::default(),
        grass: file.grass,
        scale: terrain::Scale {
            spacing_m: file.sample_spacing_m,
            height_scale_m: file.height_scale_m,
            height_offset_m: file.height_offset_m,
        },
        center_m: file.center_m,
    };
    if file.procedural.is_none() {
        match height_map_files(&file, &path, root, allow_missing, plan)? {
            Some(height_map) => planned.heights = HeightSource::Image(height_map),
            None => return Ok(None),
        }
    }
    if file.shader.as_deref().is_some_and(|s| s != "pbr") {
        plan.warnings.push(format!(
            "{}: terrain shader \"{}\" is drawn as plain PBR",
            root.display(&path),
            file.shader.as_deref().unwrap_or_default()
        ));
    }
    let mut missing = allow_missing.then(Vec::new);
    planned.material = unity_material(
        &file.name,
        &file.material,
        root,
        &mut missing,
        &mut plan.warnings,
    )
    .map_err(err)?;
    plan.missing.extend(missing.into_iter().flatten());
    Ok(Some(planned))
}

/// The terrain's `heightMap.png`; `None` when missing under `allow_missing`. A `normalMap.png` beside
/// it is noted and left out: the runtime's normals come from the heights.
fn height_map_files(
    file: &scene::TerrainFile,
    path: &Path,
    root: &Root,
    allow_missing: bool,
    plan: &mut Plan,
) -> Result<Option<PathBuf>, BakeError> {
    let err = |message: String| BakeError::new(path, message).in_root(root);
    let height_map = folder(
        file.height_map.as_deref(),
        "heightMap",
        root,
        &mut plan.warnings,
    )
    .and_then(|dir| {
        let image = root.resolve_any_case(&dir, "heightMap.png", &mut plan.warnings)?;
        match image.is_file() {
            true => Ok((dir, image)),
            false => Err(format!("{} is missing", root.display(&image))),
        }
    });
    let (dir, height_map) = match height_map {
        Ok(found) => found,
        Err(problem) if allow_missing => {
            plan.missing.push(format!(
                "terrain {}: {problem}; the terrain is left out",
                root.display(path)
            ));
            return Ok(None);
        }
        Err(problem) => return Err(err(problem)),
    };
    let normal_map = root
        .resolve_any_case(&dir, "normalMap.png", &mut plan.warnings)
        .map_err(err)?;
    if normal_map.is_file() {
        plan.warnings.push(format!(
            "{}: {} is not baked; the terrain's normals come from its heights",
            root.display(path),
            root.display(&normal_map)
        ));
    }
    Ok(Some(height_map))
}

/// Plans the sky file `raw`. Under `allow_missing` a missing skybox is left out (the sky stays).
pub fn plan_sky(
    raw: &str,
    root: &Root,
    allow_missing: bool,
    plan: &mut Plan,
) -> Result<PlannedSky, BakeError> {
    let (path, bytes) = read_settings(raw, root, plan)?;
    let err = |message: String| BakeError::new(&path, message).in_root(root);
    let (file, warnings) =
        scene::parse_sky(&bytes, &path).map_err(|e| BakeError::message(e.to_string()))?;
    plan.warnings
        .extend(warnings.iter().map(ToString::to_string));
    let skybox = match file.skybox.as_deref() {
        None => Ok(None),
        Some(raw) => folder(Some(raw), "skybox", root, &mut plan.warnings)
            .and_then(|dir| skybox_faces(&dir, root).map(Some)),
    };
    let skybox = match skybox {
        Ok(faces) => faces,
        Err(problem) if allow_missing => {
            plan.missing.push(format!(
                "skybox {}: {problem}; the night sky is left out",
                root.display(&path)
            ));
            None
        }
        Err(problem) => return Err(err(problem)),
    };
    Ok(PlannedSky {
        name: file.name,
        file: path,
        skybox,
        sun: file.sun.map(|s| s.angles()),
    })
}

/// Plans the ocean file `raw`: its settings, checked (`formats::ocean::Ocean::problems`).
pub fn plan_ocean(
    raw: &str,
    root: &Root,
    plan: &mut Plan,
) -> Result<formats::ocean::Ocean, BakeError> {
    let (path, bytes) = read_settings(raw, root, plan)?;
    let (ocean, warnings) =
        scene::parse_ocean(&bytes, &path).map_err(|e| BakeError::message(e.to_string()))?;
    plan.warnings
        .extend(warnings.iter().map(ToString::to_string));
    Ok(ocean)
}

/// Plans the clouds file `raw`: its settings, checked (`formats::clouds::Clouds::problems`).
pub fn plan_clouds(
    raw: &str,
    root: &Root,
    plan: &mut Plan,
) -> Result<formats::clouds::Clouds, BakeError> {
    let (path, bytes) = read_settings(raw, root, plan)?;
    let (clouds, warnings) =
        scene::parse_clouds(&bytes, &path).map_err(|e| BakeError::message(e.to_string()))?;
    plan.warnings
        .extend(warnings.iter().map(ToString::to_string));
    Ok(clouds)
}

/// Whether a lower-case file stem names the face `(word, suffixes)`.
fn names_face(stem: &str, (word, suffixes): (&str, &[&str])) -> bool {
    stem == word || suffixes.iter().any(|s| stem.ends_with(s))
}

/// The six face images of a skybox folder, in cube order.
pub(crate) fn skybox_faces(dir: &Path, root: &Root) -> Result<[PathBuf; 6], String> {
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", root.display(dir)))?;
    let mut images: Vec<(String, PathBuf)> = entries
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.extension().is_some_and(|e| {
                IMAGE_EXTENSIONS.contains(&e.to_string_lossy().to_lowercase().as_str())
            })
        })
        .filter_map(|p| Some((p.file_stem()?.to_string_lossy().to_lowercase(), p)))
        .collect();
    images.sort();
    let mut faces = Vec::with_capacity(6);
    for face in FACES {
        let found: Vec<&PathBuf> = images
            .iter()
            .filter(|(stem, _)| names_face(stem, face))
            .map(|(_, p)| p)
            .collect();
        match found[..] {
            [one] => faces.push(one.clone()),
            [] => {
                return Err(format!(
                    "skybox folder {} has no \"{}\" image",
                    root.display(dir),
                    face.0
                ));
            }
            _ => {
                return Err(format!(
                    "skybox folder {} has several \"{}\" images",
                    root.display(dir),
                    face.0
                ));
            }
        }
    }
    Ok(faces.try_into().expect("six faces"))
}

/// A height map image's samples: 16-bit grey as it is, 8-bit grey widened by 257 (255 -> 65535).
pub fn read_height_map(path: &Path) -> Result<terrain::Samples, String> {
    let bytes = crate::mesh::read_limited(path)?;
    let image = texture::decode(&bytes, &Limits::default()).map_err(|e| e.to_string())?;
    let (width, height) = (image.width(), image.height());
    if width < 2 || height < 2 {
        return Err(format!(
            "a {width}x{height} height map; at least 2x2 samples are needed"
        ));
    }
    let data = match image {
        image::DynamicImage::ImageLuma16(grey) => grey.into_raw(),
        image::DynamicImage::ImageLuma8(grey) => grey
            .into_raw()
            .into_iter()
            .map(|v| u16::from(v) * 257)
            .collect(),
        other if other.color().has_color() => {
            return Err(format!(
                "a {:?} height map; grey (8 or 16 bits) is expected",
                other.color()
            ));
        }
        other => other.into_luma16().into_raw(),
    };
    Ok(terrain::Samples {
        width,
        height,
        data,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_export_names_find_their_faces() {
        let stars = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../shared/testdata/stars/stars/TychoSkymapII.t3_08192x04096");
        let root = Root::new(&stars).unwrap();
        let faces = skybox_faces(root.dir(), &root).unwrap();
        let suffixes: Vec<String> = faces
            .iter()
            .map(|p| {
                p.file_stem()
                    .unwrap()
                    .to_string_lossy()
                    .rsplit_once('_')
                    .unwrap()
                    .1
                    .to_owned()
            })
            .collect();
        assert_eq!(suffixes, ["px", "mx", "py", "my", "pz", "mz"]);
    }
}
