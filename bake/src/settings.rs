//! The scene's terrain and sky files (the original's `settings/terrain.json` and `settings/sky.json`),
//! and our ocean and clouds files.
//!
//! Terrain: its `heightMap` folder holds `heightMap.png` (grey, 8 or 16 bits; stored as its 16-bit
//! samples, see `formats::pack::HeightMap`) or `heightMap.txt` (the original's final format, used
//! when present: see [`read_height_map`]) and, optionally, `normalMap.png` (a normal texture), or
//! `procedural` asks for a generated map (see [`crate::terrain`]); `sampleSpacing`, `heightScale`,
//! `heightOffset` and `center` place it, with defaults per kind of map (see `formats::scene`); its
//! `material` slots are read like a MeshRenderer's; `grass` is the original's string flag, and so is
//! `ocean`, which gives the scene a default ocean unless it names an ocean file. Sky: its
//! `skybox` folder holds six face images named `right`, `left`, `top`, `bottom`, `front`, `back` (the
//! original's names, for +X, -X, +Y, -Y, +Z, -Z) or ending in `px`, `nx`/`mx`, `py`, `ny`/`my`, `pz`,
//! `nz`/`mz` (as cube-map exports and the Tycho star map name them), any case.
//!
//! Ocean: its settings go into the manifest as they are (see `formats::scene`); it names no other files.
//! A scene with both an ocean file and a terrain saying `"ocean": "true"` takes the file's settings.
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
    /// The terrain file's `sandTop` and `snowLine`, metres.
    pub sand_top_m: Option<f32>,
    pub snow_line_m: Option<f32>,
}

/// Where a terrain's samples come from.
#[derive(Clone, Debug, PartialEq)]
pub enum HeightSource {
    /// `heightMap.png`, or `heightMap.txt` (raw floats); [`read_height_map`] tells them apart by
    /// extension.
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
    /// The sky file's `time`, which turns the stars (when `sun` does not override it).
    pub time: Option<formats::time_of_day::SkyTime>,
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
/// The original's final height map: raw little-endian f32, text only in name.
const RAW_HEIGHT_MAP: &str = "heightMap.txt";
/// Bytes of `heightMap.txt` read at a time (the file, 256 MiB, is never held whole).
const RAW_CHUNK_BYTES: usize = 1 << 20;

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
    if file.ocean {
        terrain_ocean(&path, root, plan);
    }
    let spacing_m = |default: f32| file.sample_spacing_m.unwrap_or(default);
    let mut planned = PlannedTerrain {
        name: file.name.clone(),
        file: path.clone(),
        heights: HeightSource::Procedural(file.procedural.unwrap_or_default()),
        material: MaterialDesc::default(),
        grass: file.grass,
        scale: terrain::Scale {
            spacing_m: spacing_m(1.0),
            height_scale_m: scene::PROCEDURAL_HEIGHT_SCALE_M,
            height_offset_m: scene::PROCEDURAL_HEIGHT_OFFSET_M,
        },
        center_m: file.center_m,
        sand_top_m: file.sand_top_m,
        snow_line_m: file.snow_line_m,
    };
    if file.procedural.is_none() {
        let Some(height_map) = height_map_files(&file, &path, root, allow_missing, plan)? else {
            return Ok(None);
        };
        planned.scale = match is_raw(&height_map) {
            false => terrain::Scale {
                spacing_m: spacing_m(1.0),
                height_scale_m: file.height_scale_m.unwrap_or(scene::DEFAULT_HEIGHT_SCALE_M),
                height_offset_m: file.height_offset_m.unwrap_or(0.0),
            },
            true => {
                let range = raw_range(&height_map).map_err(|e| {
                    BakeError::new(&height_map, e)
                        .in_root(root)
                        .referenced_by(&[&root.display(&path)])
                })?;
                range.scale(
                    spacing_m(scene::RAW_SAMPLE_SPACING_M),
                    file.height_scale_m.unwrap_or(scene::RAW_HEIGHT_SCALE_M),
                    file.height_offset_m.unwrap_or(scene::RAW_HEIGHT_OFFSET_M),
                )
            }
        };
        planned.heights = HeightSource::Image(height_map);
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

/// The terrain's `"ocean": "true"`: a default ocean, unless the scene's own ocean file came first
/// (it wins either way: [`plan_ocean`] replaces this one).
fn terrain_ocean(terrain: &Path, root: &Root, plan: &mut Plan) {
    match plan.ocean {
        Some(_) => plan.warnings.push(ocean_twice(&root.display(terrain))),
        None => plan.ocean = Some(formats::ocean::Ocean::default()),
    }
}

/// The warning when both the terrain (`terrain`, as shown) and an ocean file give the scene an ocean.
fn ocean_twice(terrain: &str) -> String {
    format!(
        "{terrain}: \"ocean\": \"true\" is overridden by the scene's ocean file, whose settings are used"
    )
}

/// The terrain's `heightMap.txt`, else its `heightMap.png`; `None` when neither is there under
/// `allow_missing`. A `normalMap.png` beside it is noted and left out: the runtime's normals come
/// from the heights.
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
        let raw = root.resolve_any_case(&dir, RAW_HEIGHT_MAP, &mut plan.warnings)?;
        let image = root.resolve_any_case(&dir, "heightMap.png", &mut plan.warnings)?;
        match (raw.is_file(), image.is_file()) {
            (true, png) => {
                if png {
                    plan.warnings.push(format!(
                        "{}: {} is not baked; {} is (as the original's loader read it)",
                        root.display(path),
                        root.display(&image),
                        root.display(&raw)
                    ));
                }
                Ok((dir, raw))
            }
            (false, true) => Ok((dir, image)),
            (false, false) => Err(format!("{} is missing", root.display(&image))),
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
        time: file.sun.and_then(|s| s.time()),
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
    // Only a terrain's `"ocean": "true"` plans an ocean before this file.
    if plan.ocean.is_some() {
        let terrain = plan
            .terrain
            .as_ref()
            .map_or("the terrain file".into(), |t| root.display(&t.file));
        plan.warnings.push(ocean_twice(&terrain));
    }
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

/// A height map's samples. An image (`heightMap.png`): 16-bit grey as it is, 8-bit grey widened by
/// 257 (255 -> 65535). A `.txt` (`heightMap.txt`): [`read_raw_height_map`].
pub fn read_height_map(path: &Path) -> Result<terrain::Samples, String> {
    if is_raw(path) {
        return read_raw_height_map(path, raw_range(path)?);
    }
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

/// Whether `path` is a raw height map (`heightMap.txt`) rather than an image.
fn is_raw(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("txt"))
}

/// The 16-bit grid a raw height map is stored on: `[lowest, highest]` sample values, the original's
/// [0, 1] widened to every sample the file holds, in 65535 steps. A map within [0, 1] is stored as
/// `heightMap.png` would hold it (sample 1.0 is 65535), and no sample is ever clamped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RawRange {
    pub lowest: f32,
    pub highest: f32,
}

impl RawRange {
    /// The stored samples' scale: `spacing_m`, and `height_scale_m` metres per 1.0 of a raw sample
    /// from `height_offset_m` at 0, per 16-bit step.
    pub fn scale(
        &self,
        spacing_m: f32,
        height_scale_m: f32,
        height_offset_m: f32,
    ) -> terrain::Scale {
        let (lowest, span) = (f64::from(self.lowest), self.span());
        let metres_per_unit = f64::from(height_scale_m);
        terrain::Scale {
            spacing_m,
            height_scale_m: (metres_per_unit * span / 65535.0) as f32,
            height_offset_m: (f64::from(height_offset_m) + metres_per_unit * lowest) as f32,
        }
    }

    fn span(&self) -> f64 {
        f64::from(self.highest) - f64::from(self.lowest)
    }

    /// The 16-bit sample nearest `value` (within the range).
    fn quantise(&self, value: f32) -> u16 {
        let unit = (f64::from(value) - f64::from(self.lowest)) / self.span();
        (unit * 65535.0).round().clamp(0.0, 65535.0) as u16
    }
}

/// Reads `heightMap.txt` chunk by chunk, calling `each` with each chunk's samples in file order,
/// after checking its size (exactly `RAW_HEIGHT_MAP_SIDE^2` little-endian f32) and that every sample
/// is finite (an error names the first that is not).
fn for_each_raw_chunk(path: &Path, mut each: impl FnMut(&[f32])) -> Result<(), String> {
    use std::io::Read;
    let side = u64::from(scene::RAW_HEIGHT_MAP_SIDE);
    let expected = side * side * 4;
    let mut file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let found = file.metadata().map_err(|e| e.to_string())?.len();
    if found != expected {
        return Err(format!(
            "{found} bytes; a raw height map is {side} x {side} little-endian f32 samples, {expected} bytes"
        ));
    }
    let mut samples = vec![0f32; RAW_CHUNK_BYTES / 4];
    for chunk in 0..expected / RAW_CHUNK_BYTES as u64 {
        file.read_exact(bytemuck::cast_slice_mut(&mut samples))
            .map_err(|e| e.to_string())?;
        // The file is little-endian: a no-op on a little-endian host.
        for s in &mut samples {
            *s = f32::from_bits(u32::from_le(s.to_bits()));
        }
        if let Some(k) = samples.iter().position(|s| !s.is_finite()) {
            let at = chunk * samples.len() as u64 + k as u64;
            return Err(format!(
                "sample {at} (row {}, column {}) is {}; height samples must be finite",
                at / side,
                at % side,
                samples[k]
            ));
        }
        each(&samples);
    }
    Ok(())
}

/// The grid `heightMap.txt`'s samples are stored on (one pass over the file, checking it).
pub fn raw_range(path: &Path) -> Result<RawRange, String> {
    let mut range = RawRange {
        lowest: 0.0,
        highest: 1.0,
    };
    for_each_raw_chunk(path, |samples| {
        for &s in samples {
            range.lowest = range.lowest.min(s);
            range.highest = range.highest.max(s);
        }
    })?;
    Ok(range)
}

/// `heightMap.txt`, the original's final height map: `RAW_HEIGHT_MAP_SIDE` rows of as many
/// little-endian f32 samples, row 0 first, each row's samples along +x and the rows along +z (as an
/// image's), no header; each sample stored as the nearest step of `range` (at most half a step off:
/// 0.53 mm at the original's 70 m per unit over [0, 1]). Streamed: only the 16-bit samples (128 MiB)
/// are held.
pub fn read_raw_height_map(path: &Path, range: RawRange) -> Result<terrain::Samples, String> {
    let side = scene::RAW_HEIGHT_MAP_SIDE;
    let mut data = Vec::with_capacity(side as usize * side as usize);
    for_each_raw_chunk(path, |samples| {
        data.extend(samples.iter().map(|&s| range.quantise(s)))
    })?;
    Ok(terrain::Samples {
        width: side,
        height: side,
        data,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The original's [0, 1] lands on the 16-bit range as `heightMap.png`'s would, at its 70 m and
    /// -20 m; wider files widen the grid instead of clamping, with heights kept.
    #[test]
    fn raw_samples_keep_their_heights_on_the_16_bit_grid() {
        let original = RawRange {
            lowest: 0.0,
            highest: 1.0,
        };
        let scale = original.scale(scene::RAW_SAMPLE_SPACING_M, 70.0, -20.0);
        assert_eq!(scale.height_scale_m, (70.0f64 / 65535.0) as f32);
        assert_eq!(scale.height_offset_m, -20.0);
        assert_eq!([0.0, 1.0].map(|s| original.quantise(s)), [0, 65535]);
        let wide = RawRange {
            lowest: -0.5,
            highest: 2.0,
        };
        let scale = wide.scale(1.0, 70.0, -20.0);
        for (range, scale) in [(original, original.scale(1.0, 70.0, -20.0)), (wide, scale)] {
            let step = f64::from(scale.height_scale_m);
            for s in [range.lowest, 0.25, 0.5, 0.999_9, range.highest] {
                let stored = f64::from(scale.height_offset_m) + step * f64::from(range.quantise(s));
                let exact = 70.0 * f64::from(s) - 20.0;
                assert!(
                    (stored - exact).abs() <= 0.5 * step + 1e-5,
                    "{s}: {stored} m, not {exact} m"
                );
            }
        }
    }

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
