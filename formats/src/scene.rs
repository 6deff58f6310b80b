//! Reader for the scene description of the original (Unity-exported) project.
//!
//! Four kinds of file, all JSON objects:
//! - the scene, `{"objects": {name: path}, "terrain": path, "sky": path, "ocean": path, "clouds":
//!   path, "main_camera": path}`;
//! - an object, `{"name", "components": {"Transform", "MeshFilter", "MeshRenderer", "PointLight",
//!   "SpotLight", "DirectionLight", "Camera"}, "isDeferred"}`;
//! - the terrain `{"name", "heightMap": folder, "material": {slot: path}, "shader", "grass"}` and the sky
//!   `{"name", "skybox": folder, "sun", "time"}`;
//! - the ocean and the clouds (ours, see below).
//!
//! Our additions, all optional, so every file of the original still loads:
//! - `main_camera` (which the original never read) names an object file whose Transform places the
//!   scene's first camera; any object with a `"Camera": {"fieldOfView": degrees}` component (Unity's
//!   vertical field of view, default 60) is a named camera too. Cameras look along the object's Unity
//!   +Z (forward), +Y up.
//! - The sky's time of day, either `"sun": {"elevation": degrees, "azimuth": degrees}` (azimuth as
//!   the headless `--sun` reads it: 0 toward Unity's +Z, north, and 90 toward Unity's -X, west) or
//!   `"time": {"hour": local solar time 0..24, "dayOfYear": 1..366, "latitude": degrees, north
//!   positive}`; see [`crate::time_of_day`]. `sun` wins when both are given (with a warning).
//! - `"castShadows": bool` on `PointLight`, `SpotLight` and `DirectionLight`. Absent, the sun casts
//!   (the original always shadowed it) and point and spot lights do not (a lamp costs nothing unless
//!   asked for).
//! - The terrain's placement and scale: `"sampleSpacing"` (metres between adjacent samples, default 1),
//!   `"heightScale"` (metres per unit of a 16-bit sample, default 70 / 65535: the original's 70 m over
//!   the full 16-bit range), `"heightOffset"` (metres of sample value 0, default 0) and `"center"`
//!   (`[x, z]`, world metres of the map's centre, default `[0, 0]`). Spacing and scale must be finite
//!   and > 0, offset and centre finite.
//! - `"procedural": {"seed": u32 (default 1), "samples": n (a power of two plus one in [3, 8193],
//!   default 2049)}` instead of `heightMap`: bake generates an `n x n` height map from a documented
//!   recipe (see `bake::terrain`). The recipe stores heights at [`PROCEDURAL_HEIGHT_SCALE_M`] per unit
//!   from [`PROCEDURAL_HEIGHT_OFFSET_M`] (so 0 m is a sample value exactly); a `heightScale` or
//!   `heightOffset` that says otherwise is an error, and so is giving both `procedural` and
//!   `heightMap`.
//! - The scene's `"ocean"` file, read into [`crate::ocean::Ocean`]; every key is optional and a missing
//!   one takes `Ocean::default()`'s value: `"name"` (default `"ocean"`),
//!   `"spectrum"` (`"jonswap"`, the default, `"phillips"` or `"pierson-moskowitz"`), `"windSpeed"`
//!   (m/s at 10 m, 0 to 60, default 10), `"windDirection"` (degrees of yaw the wind blows toward, 0
//!   toward -Z and 90 toward -X, default 30), `"fetch"` (m, JONSWAP only, default 100000), `"gamma"`
//!   (JONSWAP only, 1 to 10, default 3.3), `"amplitude"` (Phillips only, >= 0, default 1.75e-3),
//!   `"depth"` (m, > 0, default 200), `"choppiness"` (0 to 4, default 1), `"seaLevel"` (world y, m,
//!   default 0), `"patchSizes"` (one to four cascades' patch sides in m, largest first and decreasing,
//!   default `[256, 41, 7.3]`), `"seed"` (a whole number up to 2^53, default 1), `"absorption"` and
//!   `"scattering"` (`[r, g, b]` in 1/m, >= 0, defaults `[0.45, 0.065, 0.05]` and `[0.0008, 0.0025,
//!   0.0025]`). `fetch` or `gamma` with another spectrum than JONSWAP, or `amplitude` with another
//!   than Phillips, is ignored with a warning. Values out of range are errors naming the key
//!   (`Ocean::problems`).
//! - The scene's `"clouds"` file, read into [`crate::clouds::Clouds`] (the density field those settings
//!   make is documented there); every key is optional and a missing one takes `Clouds::default()`'s
//!   value: `"name"` (default `"clouds"`), `"bottom"` and `"top"` (the layer's altitudes above the
//!   ground, m, 0 to 50000 and up to 60000 with the top above the bottom, defaults 1500 and 4000),
//!   `"coverage"` (0 clear to 1 overcast, 0.5 the weather map as baked, default 0.5), `"cloudType"` (0
//!   stratus to 1 cumulus, default 0.6), `"extinction"` (1/m at density 1, 1e-6 to 10, default 0.04),
//!   `"albedo"` (0 to 1, default 0.99), `"phaseForward"` and `"phaseBackward"` (the Henyey-Greenstein
//!   lobes' asymmetries, 0 to 0.99 and -0.99 to 0, defaults 0.8 and -0.3), `"phaseBlend"` (the forward
//!   lobe's weight, 0 to 1, default 0.7), `"windSpeed"` (m/s, 0 to 100, default 10), `"windDirection"`
//!   (degrees of yaw the wind blows toward, as the ocean's, default 60), `"shapeScale"`,
//!   `"detailScale"` and `"weatherScale"` (metres one tile of the shape volume, the detail volume and
//!   the weather map covers, defaults 6000, 600 and 40000), `"detailStrength"` (how much the detail
//!   erodes the shape, 0 to 0.9, default 0.35), `"shapeSize"`, `"detailSize"` and `"weatherSize"`
//!   (texels along a side of what bake makes: powers of two from 4 to
//!   [`crate::clouds::MAX_NOISE_SIZE`], defaults 128, 32 and 256) and `"seed"` (a whole number up to
//!   2^53, default 1). Values out of range are errors naming the key (`Clouds::problems`).
//!
//! Paths are kept exactly as written (relative to the project root, often `.\\asset\\...`);
//! [`normalize_path`] cleans them. Rotations are Euler angles in degrees; this module does not interpret
//! them, nor Unity's left-handed axes, nor what `MetallicSmoothness` textures hold.
//!
//! The exporter and hand edits left quirks that are real input and are accepted: a UTF-8 BOM, numbers
//! written as strings in C# style (`"1.5f"`, `"1,5"`, with a warning), booleans written as strings
//! (`"grass": "true"` is the original's own format), a missing `isDeferred` (true), renderers without a
//! material, materials with extra keys, and an object holding several lights. The original ignored what it
//! did not know, so unknown keys and texture slots are warnings, never errors. Wrong shapes, non-finite or
//! out-of-f32-range numbers, and empty files are errors that name the file and the key.
//!
//! The files are parsed by serde_json into a small value tree of our own rather than `serde_json::Value`,
//! because the scene's object order is meaningful and `Value`'s map (without `preserve_order`) sorts keys.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use serde::de::{Deserializer, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};

use crate::clouds::Clouds;
use crate::ocean::{Ocean, Spectrum};

/// Something in a file that was ignored or repaired; loading went on.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    pub file: PathBuf,
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.file.display(), self.message)
    }
}

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("{}: empty file, expected a JSON object", .file.display())]
    Empty { file: PathBuf },
    #[error("{}: invalid JSON at line {line} column {column}: {message}", .file.display())]
    Json {
        file: PathBuf,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{}: expected a JSON object at the top level, found {found}", .file.display())]
    NotAnObject { file: PathBuf, found: String },
    #[error("{}: missing required key `{key}`", .file.display())]
    Missing { file: PathBuf, key: String },
    #[error("{}: `{key}` must be {expected}, found {found}", .file.display())]
    WrongType {
        file: PathBuf,
        key: String,
        expected: &'static str,
        found: String,
    },
    #[error("{}: `{key}` {problem}", .file.display())]
    Invalid {
        file: PathBuf,
        key: String,
        problem: String,
    },
    /// Settings that read well but do not fit together or are out of range; each problem names its key.
    #[error("{}: {}", .file.display(), .problems.join("; "))]
    Settings {
        file: PathBuf,
        problems: Vec<String>,
    },
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneFile {
    /// In file order: (object name, path of its file as written).
    pub objects: Vec<(String, String)>,
    pub terrain: Option<String>,
    pub sky: Option<String>,
    /// Our addition: the ocean's settings file.
    pub ocean: Option<String>,
    /// Our addition: the cloud layer's settings file.
    pub clouds: Option<String>,
    /// Never read by the original; kept so nothing is lost.
    pub main_camera: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    pub position: [f32; 3],
    /// Euler angles in degrees, as Unity shows them.
    pub rotation_deg: [f32; 3],
    pub scale: [f32; 3],
}

impl Default for Transform {
    fn default() -> Self {
        Self {
            position: [0.0; 3],
            rotation_deg: [0.0; 3],
            scale: [1.0; 3],
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Hash, PartialOrd, Ord)]
pub enum Shape {
    Sphere,
    Plane,
    Cube,
    Point,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum MeshSource {
    /// Path of a model file (FBX, OBJ, ...) as written.
    Model(String),
    Shape(Shape),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum TextureSlot {
    Albedo,
    Normal,
    Metallic,
    Roughness,
    Ao,
}

impl TextureSlot {
    pub const ALL: [TextureSlot; 5] = [
        Self::Albedo,
        Self::Normal,
        Self::Metallic,
        Self::Roughness,
        Self::Ao,
    ];

    /// The key naming this slot in the JSON (the original's shader uniform name).
    pub fn key(&self) -> &'static str {
        match self {
            Self::Albedo => "material.albedo",
            Self::Normal => "material.normal",
            Self::Metallic => "material.metallic",
            Self::Roughness => "material.roughness",
            Self::Ao => "material.ao",
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshRenderer {
    /// Texture paths as written.
    pub textures: BTreeMap<TextureSlot, String>,
    /// The original's shader name: "pbr", "pbr_sss", "light", ...
    pub shader: Option<String>,
    /// "triangles", "patches" or "point".
    pub drawmode: Option<String>,
    pub has_subsurface: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointLight {
    /// Linear RGB, no intensity (the original had none).
    pub color: [f32; 3],
    /// Our addition, `castShadows`; absent means the kind's default (see [`crate::pack::Light`]).
    pub cast_shadows: Option<bool>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpotLight {
    pub color: [f32; 3],
    pub direction: [f32; 3],
    /// As exported (the real data holds Unity angles such as 9 and 90).
    pub cut_off: Option<f32>,
    pub outer_cut_off: Option<f32>,
    pub cast_shadows: Option<bool>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DirectionLight {
    pub color: [f32; 3],
    /// Direction the light travels in.
    pub direction: [f32; 3],
    pub cast_shadows: Option<bool>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjectFile {
    pub name: String,
    pub transform: Transform,
    pub mesh: Option<MeshSource>,
    pub renderer: Option<MeshRenderer>,
    pub point_light: Option<PointLight>,
    pub spot_light: Option<SpotLight>,
    pub direction_light: Option<DirectionLight>,
    /// Our addition: the object is a viewpoint (see the module docs).
    pub camera: Option<CameraComponent>,
    pub is_deferred: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CameraComponent {
    /// Vertical field of view, degrees.
    pub field_of_view: f32,
}

/// Unity's default vertical field of view, degrees.
pub const DEFAULT_FIELD_OF_VIEW: f32 = 60.0;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TerrainFile {
    pub name: String,
    /// Folder holding heightMap.png and normalMap.png, as written.
    pub height_map: Option<String>,
    pub material: BTreeMap<TextureSlot, String>,
    pub shader: Option<String>,
    pub grass: bool,
    /// Our addition, `sampleSpacing`: metres between adjacent samples along x and z, > 0.
    pub sample_spacing_m: f32,
    /// Our addition, `heightScale`: metres per unit of a 16-bit sample, > 0.
    pub height_scale_m: f32,
    /// Our addition, `heightOffset`: height of sample value 0, metres.
    pub height_offset_m: f32,
    /// Our addition, `center`: world x and z of the map's centre, metres.
    pub center_m: [f64; 2],
    /// Our addition: a generated height map instead of `height_map`.
    pub procedural: Option<ProceduralTerrain>,
}

/// The parameters of bake's procedural height map (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ProceduralTerrain {
    /// Any value; each gives another landscape.
    pub seed: u32,
    /// Samples along each side: a power of two plus one in [3, `PROCEDURAL_MAX_SAMPLES`].
    pub samples: u32,
}

impl Default for ProceduralTerrain {
    fn default() -> Self {
        ProceduralTerrain {
            seed: 1,
            samples: 2049,
        }
    }
}

/// The original's height scale: 70 m over the full 16-bit range, metres per unit.
pub const DEFAULT_HEIGHT_SCALE_M: f32 = 70.0 / 65535.0;
/// Metres per unit of the procedural height map's samples (1/64 m: 1.6 cm steps, exact in binary).
pub const PROCEDURAL_HEIGHT_SCALE_M: f32 = 1.0 / 64.0;
/// Height of the procedural height map's sample value 0, metres: 0 m is sample 4096 exactly, and the
/// 16-bit range reaches from -64 m to 959.98 m.
pub const PROCEDURAL_HEIGHT_OFFSET_M: f32 = -64.0;
/// Largest procedural map side, samples (2^13 + 1: 134 M samples, 268 MB).
pub const PROCEDURAL_MAX_SAMPLES: u32 = 8193;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SkyFile {
    pub name: String,
    /// Folder holding right/left/top/bottom/front/back.png, as written.
    pub skybox: Option<String>,
    /// Our addition: where the sun stands.
    pub sun: Option<crate::time_of_day::SunSetting>,
}

type Result<T> = std::result::Result<T, SceneError>;

pub fn parse_scene(bytes: &[u8], file: &Path) -> Result<(SceneFile, Vec<Warning>)> {
    read(bytes, file, |cx, top| {
        let objects = top.section(cx, "objects", |cx, f| {
            f.drain()
                .map(|(key, name, v)| Ok((name.to_owned(), string(cx, &key, v)?)))
                .collect()
        })?;
        Ok(SceneFile {
            objects: objects.ok_or_else(|| cx.missing("objects"))?,
            terrain: top.opt(cx, "terrain", string)?,
            sky: top.opt(cx, "sky", string)?,
            ocean: top.opt(cx, "ocean", string)?,
            clouds: top.opt(cx, "clouds", string)?,
            main_camera: top.opt(cx, "main_camera", string)?,
        })
    })
}

pub fn parse_object(bytes: &[u8], file: &Path) -> Result<(ObjectFile, Vec<Warning>)> {
    read(bytes, file, |cx, top| {
        let name = top.req(cx, "name", string)?;
        let is_deferred = top.opt(cx, "isDeferred", boolean)?.unwrap_or(true);
        let object = top.section(cx, "components", |cx, c| {
            Ok(ObjectFile {
                name,
                transform: c.section(cx, "Transform", transform)?.unwrap_or_default(),
                mesh: c.section(cx, "MeshFilter", mesh_filter)?.flatten(),
                renderer: c.section(cx, "MeshRenderer", mesh_renderer)?,
                point_light: c.section(cx, "PointLight", |cx, f| {
                    let color = f.req(cx, "color", vec3)?;
                    let cast_shadows = f.opt(cx, "castShadows", boolean)?;
                    Ok(PointLight {
                        color,
                        cast_shadows,
                    })
                })?,
                spot_light: c.section(cx, "SpotLight", |cx, f| {
                    Ok(SpotLight {
                        color: f.req(cx, "color", vec3)?,
                        direction: f.req(cx, "direction", vec3)?,
                        cut_off: f.opt(cx, "cutOff", number)?,
                        outer_cut_off: f.opt(cx, "outerCutOff", number)?,
                        cast_shadows: f.opt(cx, "castShadows", boolean)?,
                    })
                })?,
                direction_light: c.section(cx, "DirectionLight", |cx, f| {
                    let color = f.req(cx, "color", vec3)?;
                    let direction = f.req(cx, "direction", vec3)?;
                    let cast_shadows = f.opt(cx, "castShadows", boolean)?;
                    Ok(DirectionLight {
                        color,
                        direction,
                        cast_shadows,
                    })
                })?,
                camera: c.section(cx, "Camera", |cx, f| {
                    let field_of_view = f
                        .opt(cx, "fieldOfView", number)?
                        .unwrap_or(DEFAULT_FIELD_OF_VIEW);
                    if !(field_of_view > 0.0 && field_of_view < 180.0) {
                        return Err(cx.invalid(
                            "components.Camera.fieldOfView",
                            format!("{field_of_view} is outside (0, 180) degrees"),
                        ));
                    }
                    Ok(CameraComponent { field_of_view })
                })?,
                is_deferred,
            })
        })?;
        object.ok_or_else(|| cx.missing("components"))
    })
}

pub fn parse_terrain(bytes: &[u8], file: &Path) -> Result<(TerrainFile, Vec<Warning>)> {
    read(bytes, file, |cx, top| {
        let name = top.req(cx, "name", string)?;
        let height_map = top.opt(cx, "heightMap", string)?;
        let material = top
            .section(cx, "material", texture_map)?
            .unwrap_or_default();
        let shader = top.opt(cx, "shader", string)?;
        let grass = top.opt(cx, "grass", boolean)?.unwrap_or(false);
        let positive = |cx: &mut Ctx, key: &str, value: f32| match value > 0.0 {
            true => Ok(value),
            false => Err(cx.invalid(key, format!("is {value}; it must be > 0"))),
        };
        let sample_spacing_m = top.opt(cx, "sampleSpacing", number)?.unwrap_or(1.0);
        let sample_spacing_m = positive(cx, "sampleSpacing", sample_spacing_m)?;
        let height_scale = top.opt(cx, "heightScale", number)?;
        if let Some(scale) = height_scale {
            positive(cx, "heightScale", scale)?;
        }
        let height_offset = top.opt(cx, "heightOffset", number)?;
        let center_m = top.opt(cx, "center", vec2_f64)?.unwrap_or([0.0; 2]);
        let procedural = top.section(cx, "procedural", procedural)?;
        let (height_scale_m, height_offset_m) = match procedural {
            None => (
                height_scale.unwrap_or(DEFAULT_HEIGHT_SCALE_M),
                height_offset.unwrap_or(0.0),
            ),
            Some(_) => {
                if height_map.is_some() {
                    return Err(cx.invalid(
                        "procedural",
                        "and `heightMap` are both given; a terrain has one height map".into(),
                    ));
                }
                for (key, given, recipe) in [
                    ("heightScale", height_scale, PROCEDURAL_HEIGHT_SCALE_M),
                    ("heightOffset", height_offset, PROCEDURAL_HEIGHT_OFFSET_M),
                ] {
                    if let Some(value) = given.filter(|v| *v != recipe) {
                        return Err(cx.invalid(
                            key,
                            format!(
                                "is {value}, but a `procedural` height map is stored with {key} {recipe}; leave it out"
                            ),
                        ));
                    }
                }
                (PROCEDURAL_HEIGHT_SCALE_M, PROCEDURAL_HEIGHT_OFFSET_M)
            }
        };
        Ok(TerrainFile {
            name,
            height_map,
            material,
            shader,
            grass,
            sample_spacing_m,
            height_scale_m,
            height_offset_m,
            center_m,
            procedural,
        })
    })
}

fn procedural(cx: &mut Ctx, f: &mut Fields) -> Result<ProceduralTerrain> {
    let defaults = ProceduralTerrain::default();
    let seed = f.opt(cx, "seed", unsigned)?.unwrap_or(defaults.seed);
    let samples = f.opt(cx, "samples", unsigned)?.unwrap_or(defaults.samples);
    let power_of_two_plus_one = samples >= 3 && (samples - 1).is_power_of_two();
    if !power_of_two_plus_one || samples > PROCEDURAL_MAX_SAMPLES {
        return Err(cx.invalid(
            &join(&f.path, "samples"),
            format!(
                "is {samples}; it must be a power of two plus one (e.g. 1025, 2049) in [3, {PROCEDURAL_MAX_SAMPLES}]"
            ),
        ));
    }
    Ok(ProceduralTerrain { seed, samples })
}

pub fn parse_sky(bytes: &[u8], file: &Path) -> Result<(SkyFile, Vec<Warning>)> {
    read(bytes, file, |cx, top| {
        let name = top.req(cx, "name", string)?;
        let skybox = top.opt(cx, "skybox", string)?;
        let angles = top.section(cx, "sun", |cx, f| {
            Ok(crate::time_of_day::SunSetting::Angles {
                elevation_deg: f.req(cx, "elevation", number)?,
                azimuth_deg: f.req(cx, "azimuth", number)?,
            })
        })?;
        let time = top.section(cx, "time", |cx, f| {
            Ok(crate::time_of_day::SunSetting::Time {
                hour: f.req(cx, "hour", number)?,
                day_of_year: f.req(cx, "dayOfYear", number)?,
                latitude_deg: f.req(cx, "latitude", number)?,
            })
        })?;
        if angles.is_some() && time.is_some() {
            cx.warn("both `sun` and `time` are given; `time` is ignored".into());
        }
        let sun = angles.or(time);
        if let Some(problem) = sun
            .as_ref()
            .and_then(crate::time_of_day::SunSetting::problem)
        {
            return Err(cx.invalid("sun", problem));
        }
        Ok(SkyFile { name, skybox, sun })
    })
}

/// Reads an ocean file (see the module docs): missing keys take [`Ocean::default`]'s values, and the
/// result has no [`Ocean::problems`].
pub fn parse_ocean(bytes: &[u8], file: &Path) -> Result<(Ocean, Vec<Warning>)> {
    read(bytes, file, |cx, top| {
        let d = Ocean::default();
        let name = top.opt(cx, "name", string)?.unwrap_or(d.name);
        let spectrum = top.opt(cx, "spectrum", spectrum_kind)?;
        let fetch = top.opt(cx, "fetch", number_f64)?;
        let gamma = top.opt(cx, "gamma", number_f64)?;
        let amplitude = top.opt(cx, "amplitude", number_f64)?;
        let Spectrum::Jonswap {
            fetch_m: default_fetch,
            gamma: default_gamma,
        } = d.spectrum
        else {
            unreachable!("the default ocean is JONSWAP")
        };
        let spectrum = match spectrum.unwrap_or(SpectrumKind::Jonswap) {
            SpectrumKind::Jonswap => Spectrum::Jonswap {
                fetch_m: fetch.unwrap_or(default_fetch),
                gamma: gamma.unwrap_or(default_gamma),
            },
            SpectrumKind::Phillips => Spectrum::Phillips {
                amplitude: amplitude.unwrap_or(DEFAULT_PHILLIPS_AMPLITUDE),
            },
            SpectrumKind::PiersonMoskowitz => Spectrum::PiersonMoskowitz,
        };
        let jonswap = matches!(spectrum, Spectrum::Jonswap { .. });
        let phillips = matches!(spectrum, Spectrum::Phillips { .. });
        for (key, given, used) in [
            ("fetch", fetch.is_some(), jonswap),
            ("gamma", gamma.is_some(), jonswap),
            ("amplitude", amplitude.is_some(), phillips),
        ] {
            if given && !used {
                cx.warn(format!(
                    "`{key}` is ignored: the spectrum is {}",
                    spectrum_name(&spectrum)
                ));
            }
        }
        let ocean = Ocean {
            name,
            spectrum,
            wind_speed_ms: top
                .opt(cx, "windSpeed", number_f64)?
                .unwrap_or(d.wind_speed_ms),
            wind_direction_deg: top
                .opt(cx, "windDirection", number_f64)?
                .unwrap_or(d.wind_direction_deg),
            depth_m: top.opt(cx, "depth", number_f64)?.unwrap_or(d.depth_m),
            choppiness: top
                .opt(cx, "choppiness", number_f64)?
                .unwrap_or(d.choppiness),
            sea_level_m: top
                .opt(cx, "seaLevel", number_f64)?
                .unwrap_or(d.sea_level_m),
            patch_sizes_m: top
                .opt(cx, "patchSizes", numbers_f64)?
                .unwrap_or(d.patch_sizes_m),
            seed: top.opt(cx, "seed", seed)?.unwrap_or(d.seed),
            absorption_per_m: top
                .opt(cx, "absorption", rgb_f64)?
                .unwrap_or(d.absorption_per_m),
            scattering_per_m: top
                .opt(cx, "scattering", rgb_f64)?
                .unwrap_or(d.scattering_per_m),
        };
        let problems = ocean.problems();
        match problems.is_empty() {
            true => Ok(ocean),
            false => Err(SceneError::Settings {
                file: cx.file.clone(),
                problems,
            }),
        }
    })
}

/// Reads a clouds file (see the module docs): missing keys take [`Clouds::default`]'s values, and the
/// result has no [`Clouds::problems`].
pub fn parse_clouds(bytes: &[u8], file: &Path) -> Result<(Clouds, Vec<Warning>)> {
    read(bytes, file, |cx, top| {
        let d = Clouds::default();
        let clouds = Clouds {
            name: top.opt(cx, "name", string)?.unwrap_or(d.name),
            bottom_m: top.opt(cx, "bottom", number_f64)?.unwrap_or(d.bottom_m),
            top_m: top.opt(cx, "top", number_f64)?.unwrap_or(d.top_m),
            coverage: top.opt(cx, "coverage", number_f64)?.unwrap_or(d.coverage),
            cloud_type: top
                .opt(cx, "cloudType", number_f64)?
                .unwrap_or(d.cloud_type),
            extinction_per_m: top
                .opt(cx, "extinction", number_f64)?
                .unwrap_or(d.extinction_per_m),
            albedo: top.opt(cx, "albedo", number_f64)?.unwrap_or(d.albedo),
            phase_forward: top
                .opt(cx, "phaseForward", number_f64)?
                .unwrap_or(d.phase_forward),
            phase_backward: top
                .opt(cx, "phaseBackward", number_f64)?
                .unwrap_or(d.phase_backward),
            phase_blend: top
                .opt(cx, "phaseBlend", number_f64)?
                .unwrap_or(d.phase_blend),
            wind_speed_ms: top
                .opt(cx, "windSpeed", number_f64)?
                .unwrap_or(d.wind_speed_ms),
            wind_direction_deg: top
                .opt(cx, "windDirection", number_f64)?
                .unwrap_or(d.wind_direction_deg),
            shape_scale_m: top
                .opt(cx, "shapeScale", number_f64)?
                .unwrap_or(d.shape_scale_m),
            detail_scale_m: top
                .opt(cx, "detailScale", number_f64)?
                .unwrap_or(d.detail_scale_m),
            weather_scale_m: top
                .opt(cx, "weatherScale", number_f64)?
                .unwrap_or(d.weather_scale_m),
            detail_strength: top
                .opt(cx, "detailStrength", number_f64)?
                .unwrap_or(d.detail_strength),
            shape_size: top.opt(cx, "shapeSize", unsigned)?.unwrap_or(d.shape_size),
            detail_size: top
                .opt(cx, "detailSize", unsigned)?
                .unwrap_or(d.detail_size),
            weather_size: top
                .opt(cx, "weatherSize", unsigned)?
                .unwrap_or(d.weather_size),
            seed: top.opt(cx, "seed", seed)?.unwrap_or(d.seed),
        };
        let problems = clouds.problems();
        match problems.is_empty() {
            true => Ok(clouds),
            false => Err(SceneError::Settings {
                file: cx.file.clone(),
                problems,
            }),
        }
    })
}

/// Tessendorf's Phillips amplitude `A` when the file gives none: the fully developed sea's height
/// (see `formats::ocean`'s tests).
pub const DEFAULT_PHILLIPS_AMPLITUDE: f64 = 1.75e-3;

/// The spectrum an ocean file names, before its parameters are read.
#[derive(Clone, Copy)]
enum SpectrumKind {
    Jonswap,
    Phillips,
    PiersonMoskowitz,
}

fn spectrum_kind(cx: &mut Ctx, key: &str, v: &Json) -> Result<SpectrumKind> {
    let name = string(cx, key, v)?;
    match name.to_ascii_lowercase().as_str() {
        "jonswap" => Ok(SpectrumKind::Jonswap),
        "phillips" => Ok(SpectrumKind::Phillips),
        "pierson-moskowitz" => Ok(SpectrumKind::PiersonMoskowitz),
        _ => Err(cx.invalid(
            key,
            format!(
                "names an unknown spectrum {name:?} (expected jonswap, phillips or pierson-moskowitz)"
            ),
        )),
    }
}

/// The word an ocean file uses for `spectrum`.
pub fn spectrum_name(spectrum: &Spectrum) -> &'static str {
    match spectrum {
        Spectrum::Jonswap { .. } => "jonswap",
        Spectrum::Phillips { .. } => "phillips",
        Spectrum::PiersonMoskowitz => "pierson-moskowitz",
    }
}

/// Turns a path as written by the original project into a clean relative path with '/' separators:
/// backslashes -> '/', leading "./" (repeated) removed, "//" collapsed, trailing '/' kept off. Does NOT resolve "..".
pub fn normalize_path(raw: &str) -> String {
    let unified = raw.replace('\\', "/");
    let segments: Vec<&str> = unified
        .split('/')
        .filter(|s| !s.is_empty())
        .skip_while(|s| *s == ".")
        .collect();
    let joined = segments.join("/");
    // An absolute path stays visibly absolute, so the caller can reject it instead of reading it as relative.
    if unified.starts_with('/') {
        format!("/{joined}")
    } else {
        joined
    }
}

fn transform(cx: &mut Ctx, f: &mut Fields) -> Result<Transform> {
    let d = Transform::default();
    Ok(Transform {
        position: f.opt(cx, "position", vec3)?.unwrap_or(d.position),
        rotation_deg: f.opt(cx, "rotation", vec3)?.unwrap_or(d.rotation_deg),
        scale: f.opt(cx, "scale", vec3)?.unwrap_or(d.scale),
    })
}

fn mesh_filter(cx: &mut Ctx, f: &mut Fields) -> Result<Option<MeshSource>> {
    let pack = f.opt(cx, "pack", string)?;
    let shape = f.opt(cx, "shape", shape)?;
    Ok(match (pack, shape) {
        (Some(pack), shape) => {
            if shape.is_some() {
                cx.warn(format!(
                    "`{}` has both `pack` and `shape`; the shape is ignored",
                    f.path
                ));
            }
            Some(MeshSource::Model(pack))
        }
        (None, Some(shape)) => Some(MeshSource::Shape(shape)),
        (None, None) => {
            cx.warn(format!(
                "`{}` has neither `pack` nor `shape`; the object has no mesh",
                f.path
            ));
            None
        }
    })
}

fn mesh_renderer(cx: &mut Ctx, f: &mut Fields) -> Result<MeshRenderer> {
    let material = f.section(cx, "material", |cx, m| {
        let textures = m.section(cx, "textures", texture_map)?.unwrap_or_default();
        Ok((
            textures,
            m.opt(cx, "hasSubSurface", boolean)?.unwrap_or(false),
        ))
    })?;
    let (textures, has_subsurface) = material.unwrap_or_default();
    Ok(MeshRenderer {
        textures,
        shader: f.opt(cx, "shader", string)?,
        drawmode: f.opt(cx, "drawmode", string)?,
        has_subsurface,
    })
}

fn texture_map(cx: &mut Ctx, f: &mut Fields) -> Result<BTreeMap<TextureSlot, String>> {
    let mut map = BTreeMap::new();
    for (key, name, v) in f.drain() {
        match TextureSlot::ALL.into_iter().find(|s| s.key() == name) {
            Some(slot) => {
                map.insert(slot, string(cx, &key, v)?);
            }
            None => cx.warn(format!("unknown texture slot {name:?} ignored")),
        }
    }
    Ok(map)
}

fn shape(cx: &mut Ctx, key: &str, v: &Json) -> Result<Shape> {
    let name = string(cx, key, v)?;
    match name.to_ascii_lowercase().as_str() {
        "sphere" => Ok(Shape::Sphere),
        "plane" => Ok(Shape::Plane),
        "cube" => Ok(Shape::Cube),
        "point" => Ok(Shape::Point),
        _ => Err(cx.invalid(
            key,
            format!("names an unknown shape {name:?} (expected sphere, plane, cube or point)"),
        )),
    }
}

fn string(cx: &mut Ctx, key: &str, v: &Json) -> Result<String> {
    match v {
        Json::Str(s) => Ok(s.clone()),
        other => Err(cx.wrong_type(key, "a string", other.describe())),
    }
}

fn boolean(cx: &mut Ctx, key: &str, v: &Json) -> Result<bool> {
    match v {
        Json::Bool(b) => Ok(*b),
        Json::Str(s) if s.trim().eq_ignore_ascii_case("true") => Ok(true),
        Json::Str(s) if s.trim().eq_ignore_ascii_case("false") => Ok(false),
        Json::Str(s) => Err(cx.wrong_type(key, "a boolean", format!("the string {s:?}"))),
        other => Err(cx.wrong_type(key, "a boolean", other.describe())),
    }
}

fn number(cx: &mut Ctx, key: &str, v: &Json) -> Result<f32> {
    let value = number_f64(cx, key, v)?;
    if value.abs() > f64::from(f32::MAX) {
        return Err(cx.invalid(key, format!("is {value:e}, outside the f32 range")));
    }
    Ok(value as f32)
}

/// A finite number, kept in f64 (world positions far from the origin).
fn number_f64(cx: &mut Ctx, key: &str, v: &Json) -> Result<f64> {
    let value = match v {
        Json::Num(n) => *n,
        Json::Str(s) => {
            let n = parse_cs_float(s)
                .ok_or_else(|| cx.wrong_type(key, "a number", format!("the string {s:?}")))?;
            cx.warn(format!("`{key}` is a number written as a string ({s:?})"));
            n
        }
        other => return Err(cx.wrong_type(key, "a number", other.describe())),
    };
    if !value.is_finite() {
        return Err(cx.invalid(key, format!("must be a finite number, found {value}")));
    }
    Ok(value)
}

/// A whole number in the u32 range.
fn unsigned(cx: &mut Ctx, key: &str, v: &Json) -> Result<u32> {
    let value = number_f64(cx, key, v)?;
    match value >= 0.0 && value <= f64::from(u32::MAX) && value.fract() == 0.0 {
        true => Ok(value as u32),
        false => Err(cx.invalid(
            key,
            format!("is {value}; it must be a whole number in [0, {}]", u32::MAX),
        )),
    }
}

/// The largest whole number every f64 below it holds exactly (2^53): JSON numbers are read as f64.
const MAX_SEED: f64 = 9_007_199_254_740_992.0;

/// A whole number in [0, 2^53].
fn seed(cx: &mut Ctx, key: &str, v: &Json) -> Result<u64> {
    let value = number_f64(cx, key, v)?;
    match (0.0..=MAX_SEED).contains(&value) && value.fract() == 0.0 {
        true => Ok(value as u64),
        false => Err(cx.invalid(
            key,
            format!("is {value}; it must be a whole number in [0, 2^53]"),
        )),
    }
}

/// An array of finite numbers, any length.
fn numbers_f64(cx: &mut Ctx, key: &str, v: &Json) -> Result<Vec<f64>> {
    match v {
        Json::Arr(items) => items
            .iter()
            .enumerate()
            .map(|(i, item)| number_f64(cx, &format!("{key}[{i}]"), item))
            .collect(),
        other => Err(cx.wrong_type(key, "an array of numbers", other.describe())),
    }
}

fn rgb_f64(cx: &mut Ctx, key: &str, v: &Json) -> Result<[f64; 3]> {
    match v {
        Json::Arr(items) if items.len() == 3 => Ok([
            number_f64(cx, &format!("{key}[0]"), &items[0])?,
            number_f64(cx, &format!("{key}[1]"), &items[1])?,
            number_f64(cx, &format!("{key}[2]"), &items[2])?,
        ]),
        other => Err(cx.wrong_type(key, "an array of 3 numbers", other.describe())),
    }
}

fn vec2_f64(cx: &mut Ctx, key: &str, v: &Json) -> Result<[f64; 2]> {
    match v {
        Json::Arr(items) if items.len() == 2 => Ok([
            number_f64(cx, &format!("{key}[0]"), &items[0])?,
            number_f64(cx, &format!("{key}[1]"), &items[1])?,
        ]),
        other => Err(cx.wrong_type(key, "an array of 2 numbers", other.describe())),
    }
}

/// Reads what C#'s `ToString()` and hand edits produce: "1.5", "1.5f", "-2E-05", and "1,5" from a
/// decimal-comma locale (only when there is no '.', so "1,000.5" is not misread).
fn parse_cs_float(s: &str) -> Option<f64> {
    let t = s.trim();
    let t = t.strip_suffix(['f', 'F']).unwrap_or(t);
    let t = if t.contains('.') {
        t.to_owned()
    } else {
        t.replacen(',', ".", 1)
    };
    t.parse().ok()
}

fn vec3(cx: &mut Ctx, key: &str, v: &Json) -> Result<[f32; 3]> {
    match v {
        Json::Arr(items) if items.len() == 3 => {
            let mut out = [0.0; 3];
            for (i, item) in items.iter().enumerate() {
                out[i] = number(cx, &format!("{key}[{i}]"), item)?;
            }
            Ok(out)
        }
        other => Err(cx.wrong_type(key, "an array of 3 numbers", other.describe())),
    }
}

/// Parses one file and reads its top-level object with `body`, warning about keys it left.
fn read<T>(
    bytes: &[u8],
    file: &Path,
    body: impl FnOnce(&mut Ctx, &mut Fields) -> Result<T>,
) -> Result<(T, Vec<Warning>)> {
    let root = parse_json(bytes, file)?;
    let mut cx = Ctx {
        file: file.to_owned(),
        warnings: Vec::new(),
    };
    let mut top = Fields::new(&mut cx, &root, "")?;
    let out = body(&mut cx, &mut top)?;
    top.finish(&mut cx);
    Ok((out, cx.warnings))
}

fn parse_json(bytes: &[u8], file: &Path) -> Result<Json> {
    // Windows tools write a BOM; serde_json would reject it.
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    if bytes.iter().all(u8::is_ascii_whitespace) {
        return Err(SceneError::Empty {
            file: file.to_owned(),
        });
    }
    serde_json::from_slice(bytes).map_err(|e| {
        let (line, column) = (e.line(), e.column());
        let full = e.to_string();
        let message = full
            .strip_suffix(&format!(" at line {line} column {column}"))
            .unwrap_or(&full)
            .to_owned();
        SceneError::Json {
            file: file.to_owned(),
            line,
            column,
            message,
        }
    })
}

/// A parsed JSON value whose objects keep their keys in file order (duplicates included).
enum Json {
    Null,
    Bool(bool),
    Num(f64),
    Str(String),
    Arr(Vec<Json>),
    Obj(Vec<(String, Json)>),
}

impl Json {
    fn describe(&self) -> String {
        match self {
            Json::Null => "null".into(),
            Json::Bool(_) => "a boolean".into(),
            Json::Num(_) => "a number".into(),
            Json::Str(_) => "a string".into(),
            Json::Arr(items) => format!("an array of {} items", items.len()),
            Json::Obj(_) => "an object".into(),
        }
    }
}

impl<'de> Deserialize<'de> for Json {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        d.deserialize_any(JsonVisitor)
    }
}

struct JsonVisitor;

impl<'de> Visitor<'de> for JsonVisitor {
    type Value = Json;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_unit<E>(self) -> std::result::Result<Json, E> {
        Ok(Json::Null)
    }
    fn visit_bool<E>(self, b: bool) -> std::result::Result<Json, E> {
        Ok(Json::Bool(b))
    }
    fn visit_i64<E>(self, n: i64) -> std::result::Result<Json, E> {
        Ok(Json::Num(n as f64))
    }
    fn visit_u64<E>(self, n: u64) -> std::result::Result<Json, E> {
        Ok(Json::Num(n as f64))
    }
    fn visit_f64<E>(self, n: f64) -> std::result::Result<Json, E> {
        Ok(Json::Num(n))
    }
    fn visit_str<E>(self, s: &str) -> std::result::Result<Json, E> {
        Ok(Json::Str(s.to_owned()))
    }
    fn visit_string<E>(self, s: String) -> std::result::Result<Json, E> {
        Ok(Json::Str(s))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<Json, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element()? {
            items.push(item);
        }
        Ok(Json::Arr(items))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> std::result::Result<Json, A::Error> {
        let mut entries = Vec::new();
        while let Some(entry) = map.next_entry()? {
            entries.push(entry);
        }
        Ok(Json::Obj(entries))
    }
}

/// The file being read and the warnings gathered so far.
struct Ctx {
    file: PathBuf,
    warnings: Vec<Warning>,
}

impl Ctx {
    fn warn(&mut self, message: String) {
        self.warnings.push(Warning {
            file: self.file.clone(),
            message,
        });
    }
    fn missing(&self, key: &str) -> SceneError {
        SceneError::Missing {
            file: self.file.clone(),
            key: key.to_owned(),
        }
    }
    fn wrong_type(&self, key: &str, expected: &'static str, found: String) -> SceneError {
        SceneError::WrongType {
            file: self.file.clone(),
            key: key.to_owned(),
            expected,
            found,
        }
    }
    fn invalid(&self, key: &str, problem: String) -> SceneError {
        SceneError::Invalid {
            file: self.file.clone(),
            key: key.to_owned(),
            problem,
        }
    }
}

/// One JSON object being read: keys are taken out as they are read, and those left at the end are
/// warned about, so an unknown key is never silently dropped.
struct Fields<'j> {
    /// Dotted key path of this object ("" at the top level).
    path: String,
    entries: Vec<(&'j str, &'j Json)>,
}

impl<'j> Fields<'j> {
    fn new(cx: &mut Ctx, v: &'j Json, path: &str) -> Result<Self> {
        let Json::Obj(pairs) = v else {
            return Err(match path {
                "" => SceneError::NotAnObject {
                    file: cx.file.clone(),
                    found: v.describe(),
                },
                _ => cx.wrong_type(path, "an object", v.describe()),
            });
        };
        let mut entries: Vec<(&str, &Json)> = Vec::with_capacity(pairs.len());
        for (key, value) in pairs {
            // The original's JSON library kept the last of duplicate keys; do the same, but say so.
            match entries.iter_mut().find(|e| e.0 == key) {
                Some(entry) => {
                    cx.warn(format!(
                        "duplicate key {:?}, the last one is used",
                        join(path, key)
                    ));
                    entry.1 = value;
                }
                None => entries.push((key, value)),
            }
        }
        Ok(Self {
            path: path.to_owned(),
            entries,
        })
    }

    fn take(&mut self, key: &str) -> Option<(String, &'j Json)> {
        let i = self.entries.iter().position(|e| e.0 == key)?;
        Some((join(&self.path, key), self.entries.remove(i).1))
    }

    /// Takes every remaining entry as (full key path, key, value), for objects used as maps.
    fn drain(&mut self) -> impl Iterator<Item = (String, &'j str, &'j Json)> + use<'j> {
        let path = self.path.clone();
        std::mem::take(&mut self.entries)
            .into_iter()
            .map(move |(k, v)| (join(&path, k), k, v))
    }

    fn opt<T>(
        &mut self,
        cx: &mut Ctx,
        key: &str,
        read: fn(&mut Ctx, &str, &Json) -> Result<T>,
    ) -> Result<Option<T>> {
        self.take(key)
            .map(|(path, v)| read(cx, &path, v))
            .transpose()
    }

    fn req<T>(
        &mut self,
        cx: &mut Ctx,
        key: &str,
        read: fn(&mut Ctx, &str, &Json) -> Result<T>,
    ) -> Result<T> {
        self.opt(cx, key, read)?
            .ok_or_else(|| cx.missing(&join(&self.path, key)))
    }

    /// Reads a nested object with `read`, then warns about whatever keys it left.
    fn section<T>(
        &mut self,
        cx: &mut Ctx,
        key: &str,
        read: impl FnOnce(&mut Ctx, &mut Fields<'j>) -> Result<T>,
    ) -> Result<Option<T>> {
        let Some((path, v)) = self.take(key) else {
            return Ok(None);
        };
        let mut inner = Fields::new(cx, v, &path)?;
        let out = read(cx, &mut inner)?;
        inner.finish(cx);
        Ok(Some(out))
    }

    fn finish(self, cx: &mut Ctx) {
        for (key, _) in self.entries {
            cx.warn(format!("unknown key {:?} ignored", join(&self.path, key)));
        }
    }
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_owned()
    } else {
        format!("{path}.{key}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const OBJECTS: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/testdata/seed-scene/asset/objects"
    );
    const ROOT: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/testdata/seed-scene"
    );

    fn read(rel: &str) -> (Vec<u8>, PathBuf) {
        let path = Path::new(OBJECTS).join(rel);
        (std::fs::read(&path).unwrap(), path)
    }

    fn object(rel: &str) -> (ObjectFile, Vec<Warning>) {
        let (bytes, path) = read(rel);
        parse_object(&bytes, &path).unwrap()
    }

    fn inline(json: &str) -> Result<(ObjectFile, Vec<Warning>)> {
        parse_object(json.as_bytes(), Path::new("asset/objects/inline.json"))
    }

    fn err(json: &str) -> String {
        inline(json).unwrap_err().to_string()
    }

    fn json_files(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                json_files(&path, out);
            } else if path.extension().is_some_and(|e| e == "json") {
                out.push(path);
            }
        }
    }

    #[test]
    fn every_seed_file_parses() {
        let mut files = Vec::new();
        json_files(Path::new(OBJECTS), &mut files);
        let mut parsed = 0;
        for path in &files {
            let bytes = std::fs::read(path).unwrap();
            let name = path.file_name().unwrap().to_str().unwrap();
            let warnings = match name {
                "test.json" => {
                    let e = parse_object(&bytes, path).unwrap_err();
                    assert!(e.to_string().contains("empty"), "{e}");
                    assert!(e.to_string().contains("test.json"), "{e}");
                    continue;
                }
                "terrain.json" => parse_terrain(&bytes, path).map(|r| r.1),
                "sky.json" => parse_sky(&bytes, path).map(|r| r.1),
                _ if name.starts_with("scene") => parse_scene(&bytes, path).map(|r| r.1),
                _ => parse_object(&bytes, path).map(|(o, w)| {
                    assert!(o.mesh.is_some(), "{}: no mesh", path.display());
                    w
                }),
            }
            .unwrap_or_else(|e| panic!("{e}"));
            // The only things the real data carries that we ignore are the extra material keys.
            for w in warnings {
                let m = &w.message;
                assert!(
                    m.contains("texture slot") || m.contains(".float\"") || m.contains(".vec3\""),
                    "{w}"
                );
            }
            parsed += 1;
        }
        assert_eq!(parsed + 1, files.len());
        assert!(parsed > 200, "only {parsed} files found");
    }

    #[test]
    fn scene_lists_objects_in_file_order() {
        // Counted with python3 (json.load(...)['objects']): scene.json 39, scene_.json 168, scene__.json 42.
        for (name, count) in [
            ("scene.json", 39),
            ("scene_.json", 168),
            ("scene__.json", 42),
        ] {
            let (bytes, path) = read(name);
            let (scene, warnings) = parse_scene(&bytes, &path).unwrap();
            assert_eq!(scene.objects.len(), count, "{name}");
            assert!(warnings.is_empty(), "{warnings:?}");
            assert_eq!(
                scene.main_camera.as_deref(),
                Some("./asset/objects/main_camera.json")
            );
            assert_eq!(
                (scene.terrain.as_deref(), scene.sky.as_deref()),
                (None, None)
            );
            for (_, raw) in &scene.objects {
                let file = Path::new(ROOT).join(normalize_path(raw));
                assert!(file.is_file(), "{name}: {raw} -> {}", file.display());
            }
        }
        let (bytes, path) = read("scene.json");
        let scene = parse_scene(&bytes, &path).unwrap().0;
        let first = (
            "Bed".to_owned(),
            ".\\asset\\objects\\settings\\Bed.json".to_owned(),
        );
        assert_eq!(
            scene.objects[..2],
            [
                first,
                (
                    "BedHead".into(),
                    ".\\asset\\objects\\settings\\BedHead.json".into()
                )
            ]
        );
    }

    #[test]
    fn lights_of_each_kind() {
        let (point, _) = object("lights/PointLight (3).json");
        assert_eq!(
            point.point_light,
            Some(PointLight {
                color: [1.0, 1.0, 1.0],
                cast_shadows: None,
            })
        );
        assert_eq!(point.transform.position, [-4.922, 1.8, 4.45]);
        assert_eq!(point.mesh, Some(MeshSource::Shape(Shape::Point)));
        assert!(!point.is_deferred);

        let (spot, _) = object("lights/SpotLight (3).json");
        let expected = SpotLight {
            color: [1.0; 3],
            direction: [0.0, -1.0, 2.497435e-5],
            cut_off: Some(9.0),
            outer_cut_off: Some(90.0),
            cast_shadows: None,
        };
        assert_eq!(spot.spot_light, Some(expected));

        let (sun, _) = object("lights/DirectionLight.json");
        let light = sun.direction_light.unwrap();
        assert_eq!(light.color, [1.0, 0.9870283, 0.9481132]);
        // Only x and z: clippy takes the y (-0.7071067) for a misspelt FRAC_1_SQRT_2.
        assert_eq!(
            [light.direction[0], light.direction[2]],
            [-0.2418446, -0.6644631]
        );
        assert_eq!(sun.transform.scale, [0.01; 3]);

        // light.json holds both a point and a directional light and a renderer without material.
        let (both, warnings) = object("settings/light.json");
        assert!(both.point_light.is_some() && warnings.is_empty());
        assert_eq!(both.direction_light.unwrap().direction, [-1.0; 3]);
        let renderer = both.renderer.unwrap();
        assert!(renderer.textures.is_empty());
        assert_eq!(renderer.shader.as_deref(), Some("light"));
    }

    #[test]
    fn materials_and_models() {
        let (bed, _) = object("settings/Bed.json");
        assert_eq!(
            bed.mesh,
            Some(MeshSource::Model(".\\asset\\model\\meshes\\Bed.FBX".into()))
        );
        let albedo = &bed.renderer.as_ref().unwrap().textures[&TextureSlot::Albedo];
        assert_eq!(
            normalize_path(albedo),
            "asset/model/textures/Bed_AlbedoTransparency.png"
        );
        assert!(bed.is_deferred);

        let (tiny, _) = object("settings/ 1.json");
        assert_eq!(tiny.name, " 1");
        assert_eq!(tiny.transform.position[1], -6.053341e-15);

        let (sss, warnings) = object("settings/sphere.json");
        let renderer = sss.renderer.unwrap();
        assert!(renderer.has_subsurface);
        assert_eq!(renderer.textures.len(), 5);
        let messages: Vec<_> = warnings.iter().map(|w| w.message.as_str()).collect();
        assert_eq!(
            messages,
            [
                "unknown key \"components.MeshRenderer.material.float\" ignored",
                "unknown key \"components.MeshRenderer.material.vec3\" ignored"
            ]
        );

        let (_, warnings) = object("backpack.json");
        assert_eq!(warnings.len(), 1);
        assert_eq!(
            warnings[0].message,
            "unknown texture slot \"material.clearCoatRoughness\" ignored"
        );
        assert!(
            warnings[0]
                .to_string()
                .starts_with(&format!("{}: ", warnings[0].file.display()))
        );
    }

    #[test]
    fn terrain_and_sky() {
        let (bytes, path) = read("settings/terrain.json");
        let (terrain, warnings) = parse_terrain(&bytes, &path).unwrap();
        assert!(terrain.grass && warnings.is_empty());
        assert_eq!(
            terrain.height_map.as_deref(),
            Some("./asset/heightmap/mountain/")
        );
        assert_eq!(
            terrain.material.keys().copied().collect::<Vec<_>>(),
            TextureSlot::ALL
        );
        assert_eq!(
            terrain.material[&TextureSlot::Metallic],
            "./asset/heightmap/mountain/metallic.jpg"
        );

        let (bytes, path) = read("settings/sky.json");
        let (sky, _) = parse_sky(&bytes, &path).unwrap();
        assert_eq!(
            normalize_path(sky.skybox.as_deref().unwrap()),
            "asset/skybox"
        );

        let (t, _) = parse_terrain(br#"{"name":"t","grass":"FALSE"}"#, &path).unwrap();
        assert!(!t.grass && t.material.is_empty());
    }

    #[test]
    fn terrain_settings_and_their_defaults() {
        let path = Path::new("asset/terrain.json");
        let parse = |json: &str| parse_terrain(json.as_bytes(), path).map(|(t, _)| t);
        let t = parse(r#"{"name":"t","heightMap":"h"}"#).unwrap();
        assert_eq!(
            (t.sample_spacing_m, t.height_scale_m, t.height_offset_m),
            (1.0, 70.0 / 65535.0, 0.0)
        );
        assert_eq!((t.center_m, t.procedural), ([0.0; 2], None));
        let t = parse(
            r#"{"name":"t","heightMap":"h","sampleSpacing":160,"heightScale":0.1,
                "heightOffset":-12.5,"center":[1e7,-250.25]}"#,
        )
        .unwrap();
        assert_eq!(
            (t.sample_spacing_m, t.height_scale_m, t.height_offset_m),
            (160.0, 0.1, -12.5)
        );
        assert_eq!(t.center_m, [1e7, -250.25]);

        let t = parse(r#"{"name":"t","procedural":{}}"#).unwrap();
        assert_eq!(t.procedural, Some(ProceduralTerrain::default()));
        assert_eq!(
            (t.height_scale_m, t.height_offset_m),
            (PROCEDURAL_HEIGHT_SCALE_M, PROCEDURAL_HEIGHT_OFFSET_M)
        );
        let t = parse(r#"{"name":"t","procedural":{"seed":7,"samples":129},"heightOffset":-64}"#)
            .unwrap();
        assert_eq!(
            t.procedural,
            Some(ProceduralTerrain {
                seed: 7,
                samples: 129
            })
        );

        for (json, expected) in [
            (
                r#"{"name":"t","sampleSpacing":0}"#,
                "asset/terrain.json: `sampleSpacing` is 0; it must be > 0",
            ),
            (
                r#"{"name":"t","sampleSpacing":-2}"#,
                "asset/terrain.json: `sampleSpacing` is -2; it must be > 0",
            ),
            (
                r#"{"name":"t","sampleSpacing":"wide"}"#,
                "asset/terrain.json: `sampleSpacing` must be a number, found the string \"wide\"",
            ),
            (
                r#"{"name":"t","heightScale":0}"#,
                "asset/terrain.json: `heightScale` is 0; it must be > 0",
            ),
            (
                r#"{"name":"t","center":[0]}"#,
                "asset/terrain.json: `center` must be an array of 2 numbers, found an array of 1 items",
            ),
            (
                r#"{"name":"t","procedural":{"samples":2048}}"#,
                "asset/terrain.json: `procedural.samples` is 2048; it must be a power of two plus one (e.g. 1025, 2049) in [3, 8193]",
            ),
            (
                r#"{"name":"t","procedural":{"samples":16385}}"#,
                "`procedural.samples` is 16385",
            ),
            (
                r#"{"name":"t","procedural":{"seed":-1}}"#,
                "`procedural.seed` is -1; it must be a whole number in [0, 4294967295]",
            ),
            (
                r#"{"name":"t","procedural":{},"heightMap":"h"}"#,
                "`procedural` and `heightMap` are both given",
            ),
            (
                r#"{"name":"t","procedural":{},"heightScale":0.1}"#,
                "`heightScale` is 0.1, but a `procedural` height map is stored with heightScale 0.015625",
            ),
        ] {
            let error = parse(json).unwrap_err().to_string();
            assert!(error.contains(expected), "{json}: {error}");
        }
    }

    #[test]
    fn our_optional_fields() {
        let path = Path::new("x.json");
        let (sky, _) = parse_sky(br#"{"name":"s"}"#, path).unwrap();
        assert_eq!(sky.sun, None, "the original's files have no sun");
        let (sky, warnings) = parse_sky(
            br#"{"name":"s","sun":{"elevation":20,"azimuth":"90"},
                 "time":{"hour":9,"dayOfYear":100,"latitude":40}}"#,
            path,
        )
        .unwrap();
        let sun = sky.sun.unwrap().angles();
        assert_eq!((sun.elevation_deg, sun.azimuth_deg), (20.0, 90.0));
        assert!(
            warnings
                .iter()
                .any(|w| w.message.contains("`time` is ignored"))
        );
        let (sky, _) = parse_sky(
            br#"{"name":"s","time":{"hour":9,"dayOfYear":100,"latitude":40}}"#,
            path,
        )
        .unwrap();
        let morning = sky.sun.unwrap().angles();
        assert!(
            morning.elevation_deg > 20.0 && morning.azimuth_deg > 180.0,
            "a spring morning sun in the south-east: {morning:?}"
        );
        let error = parse_sky(
            br#"{"name":"s","time":{"hour":30,"dayOfYear":1,"latitude":0}}"#,
            path,
        )
        .unwrap_err()
        .to_string();
        assert!(
            error.contains("x.json") && error.contains("hour 30"),
            "{error}"
        );

        let camera = |json: &str| parse_object(json.as_bytes(), path).map(|(o, _)| o.camera);
        assert_eq!(
            camera(r#"{"name":"c","components":{"Camera":{}}}"#).unwrap(),
            Some(CameraComponent {
                field_of_view: DEFAULT_FIELD_OF_VIEW
            })
        );
        assert_eq!(
            camera(r#"{"name":"c","components":{"Camera":{"fieldOfView":35}}}"#)
                .unwrap()
                .unwrap()
                .field_of_view,
            35.0
        );
        let error = camera(r#"{"name":"c","components":{"Camera":{"fieldOfView":0}}}"#)
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("fieldOfView") && error.contains("outside"),
            "{error}"
        );
    }

    fn ocean(json: &str) -> Result<(Ocean, Vec<Warning>)> {
        parse_ocean(json.as_bytes(), Path::new("settings/ocean.json"))
    }

    #[test]
    fn ocean_file_with_every_key() {
        let (o, warnings) = ocean(
            r#"{"name":"sea","spectrum":"JONSWAP","windSpeed":7,"windDirection":-45.5,
                "fetch":50000,"gamma":2,"depth":60,"choppiness":0.5,"seaLevel":-2.5,
                "patchSizes":[256,41,7.3],"seed":7,"absorption":[0.5,0.1,0.05],
                "scattering":[0.001,0.002,0.003]}"#,
        )
        .unwrap();
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(
            o,
            Ocean {
                name: "sea".into(),
                spectrum: Spectrum::Jonswap {
                    fetch_m: 50_000.0,
                    gamma: 2.0
                },
                wind_speed_ms: 7.0,
                wind_direction_deg: -45.5,
                depth_m: 60.0,
                choppiness: 0.5,
                sea_level_m: -2.5,
                patch_sizes_m: vec![256.0, 41.0, 7.3],
                seed: 7,
                absorption_per_m: [0.5, 0.1, 0.05],
                scattering_per_m: [0.001, 0.002, 0.003],
            }
        );
        let (o, _) = ocean(r#"{"spectrum":"phillips","amplitude":2e-3}"#).unwrap();
        assert_eq!(o.spectrum, Spectrum::Phillips { amplitude: 2e-3 });
        let (o, _) = ocean(r#"{"spectrum":"pierson-moskowitz","seed":9007199254740992}"#).unwrap();
        assert_eq!((o.spectrum, o.seed), (Spectrum::PiersonMoskowitz, 1 << 53));
    }

    #[test]
    fn ocean_defaults_and_quirks() {
        let (o, warnings) = ocean("{}").unwrap();
        assert_eq!(o, Ocean::default());
        assert!(warnings.is_empty());
        let (o, _) = ocean(r#"{"spectrum":"phillips"}"#).unwrap();
        assert_eq!(
            o.spectrum,
            Spectrum::Phillips {
                amplitude: DEFAULT_PHILLIPS_AMPLITUDE
            }
        );
        // A C#-style float, a parameter of another spectrum and an unknown key are warnings.
        let (o, warnings) = ocean(
            r#"{"windSpeed":"7,5","spectrum":"pierson-moskowitz","fetch":1000,"amplitude":1,"swell":3}"#,
        )
        .unwrap();
        assert_eq!(o.wind_speed_ms, 7.5);
        let messages: Vec<_> = warnings.iter().map(|w| w.to_string()).collect();
        assert_eq!(
            messages,
            [
                "settings/ocean.json: `fetch` is ignored: the spectrum is pierson-moskowitz",
                "settings/ocean.json: `amplitude` is ignored: the spectrum is pierson-moskowitz",
                "settings/ocean.json: `windSpeed` is a number written as a string (\"7,5\")",
                "settings/ocean.json: unknown key \"swell\" ignored",
            ]
        );
        let (_, warnings) = ocean(r#"{"spectrum":"phillips","gamma":3}"#).unwrap();
        assert_eq!(
            warnings[0].message,
            "`gamma` is ignored: the spectrum is phillips"
        );
    }

    #[test]
    fn bad_ocean_values_name_file_and_key() {
        for (json, expected) in [
            (
                r#"{"windSpeed":-3}"#,
                "settings/ocean.json: windSpeed -3 is not within 0 to 60 m/s",
            ),
            (
                r#"{"patchSizes":[10,20]}"#,
                "settings/ocean.json: patchSizes [10.0, 20.0] are not positive and decreasing",
            ),
            (
                r#"{"patchSizes":[]}"#,
                "settings/ocean.json: patchSizes has 0 entries, not 1 to 4",
            ),
            (
                r#"{"depth":0,"choppiness":5}"#,
                "settings/ocean.json: depth 0 is not a positive number; choppiness 5 is not within 0 to 4",
            ),
            (
                r#"{"gamma":0.5}"#,
                "settings/ocean.json: gamma 0.5 is not within 1 to 10",
            ),
            (
                r#"{"spectrum":"phillips","amplitude":-1}"#,
                "settings/ocean.json: amplitude -1 is not a number >= 0",
            ),
            (
                r#"{"scattering":[0,-1,0]}"#,
                "settings/ocean.json: scattering [0.0, -1.0, 0.0] is not three numbers >= 0",
            ),
            (
                r#"{"windSpeed":"fast"}"#,
                "settings/ocean.json: `windSpeed` must be a number, found the string \"fast\"",
            ),
            (
                r#"{"patchSizes":256}"#,
                "settings/ocean.json: `patchSizes` must be an array of numbers, found a number",
            ),
            (
                r#"{"patchSizes":[256,"x"]}"#,
                "settings/ocean.json: `patchSizes[1]` must be a number, found the string \"x\"",
            ),
            (
                r#"{"absorption":[1,1]}"#,
                "settings/ocean.json: `absorption` must be an array of 3 numbers, found an array of 2 items",
            ),
            (
                r#"{"seed":1.5}"#,
                "settings/ocean.json: `seed` is 1.5; it must be a whole number in [0, 2^53]",
            ),
            (
                r#"{"seed":-1}"#,
                "settings/ocean.json: `seed` is -1; it must be a whole number",
            ),
            (
                r#"{"spectrum":"tma"}"#,
                "settings/ocean.json: `spectrum` names an unknown spectrum \"tma\"",
            ),
            (
                r#"{"name":7}"#,
                "settings/ocean.json: `name` must be a string, found a number",
            ),
        ] {
            let error = ocean(json).unwrap_err().to_string();
            assert!(error.starts_with(expected), "{json}: {error}");
        }
        let (scene, _) = parse_scene(
            br#"{"objects":{},"ocean":".\\settings\\ocean.json"}"#,
            Path::new("s.json"),
        )
        .unwrap();
        assert_eq!(scene.ocean.as_deref(), Some(".\\settings\\ocean.json"));
        let e = parse_scene(br#"{"objects":{},"ocean":[]}"#, Path::new("s.json"))
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "s.json: `ocean` must be a string, found an array of 0 items"
        );
    }

    fn clouds(json: &str) -> Result<(Clouds, Vec<Warning>)> {
        parse_clouds(json.as_bytes(), Path::new("settings/clouds.json"))
    }

    #[test]
    fn clouds_file_with_every_key() {
        let (c, warnings) = clouds(
            r#"{"name":"sky","bottom":800,"top":2500.5,"coverage":0.4,"cloudType":0.2,
                "extinction":0.02,"albedo":0.95,"phaseForward":0.6,"phaseBackward":-0.2,
                "phaseBlend":0.5,"windSpeed":25,"windDirection":-90,"shapeScale":5000,
                "detailScale":450,"weatherScale":30000,"detailStrength":0.5,"shapeSize":64,
                "detailSize":16,"weatherSize":128,"seed":9007199254740992}"#,
        )
        .unwrap();
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(
            c,
            Clouds {
                name: "sky".into(),
                bottom_m: 800.0,
                top_m: 2500.5,
                coverage: 0.4,
                cloud_type: 0.2,
                extinction_per_m: 0.02,
                albedo: 0.95,
                phase_forward: 0.6,
                phase_backward: -0.2,
                phase_blend: 0.5,
                wind_speed_ms: 25.0,
                wind_direction_deg: -90.0,
                shape_scale_m: 5000.0,
                detail_scale_m: 450.0,
                weather_scale_m: 30_000.0,
                detail_strength: 0.5,
                shape_size: 64,
                detail_size: 16,
                weather_size: 128,
                seed: 1 << 53,
            }
        );
    }

    #[test]
    fn clouds_defaults_and_quirks() {
        let (c, warnings) = clouds("{}").unwrap();
        assert_eq!(c, Clouds::default());
        assert!(warnings.is_empty());
        // C#-style floats and an unknown key are warnings.
        let (c, warnings) =
            clouds(r#"{"coverage":"0,75","top":"5000f","shapeSize":"64","rain":1}"#).unwrap();
        assert_eq!((c.coverage, c.top_m, c.shape_size), (0.75, 5000.0, 64));
        let messages: Vec<_> = warnings.iter().map(|w| w.to_string()).collect();
        assert_eq!(
            messages,
            [
                "settings/clouds.json: `top` is a number written as a string (\"5000f\")",
                "settings/clouds.json: `coverage` is a number written as a string (\"0,75\")",
                "settings/clouds.json: `shapeSize` is a number written as a string (\"64\")",
                "settings/clouds.json: unknown key \"rain\" ignored",
            ]
        );
    }

    #[test]
    fn bad_clouds_values_name_file_and_key() {
        for (json, expected) in [
            (
                r#"{"coverage":1.5}"#,
                "settings/clouds.json: coverage 1.5 is not within 0 to 1",
            ),
            (
                r#"{"bottom":3000,"top":2000}"#,
                "settings/clouds.json: top 2000 is not above bottom 3000",
            ),
            (
                r#"{"phaseForward":1,"phaseBackward":0.5}"#,
                "settings/clouds.json: phaseForward 1 is not within 0 to 0.99; phaseBackward 0.5 is not within -0.99 to 0",
            ),
            (
                r#"{"extinction":0}"#,
                "settings/clouds.json: extinction 0 is not within 0.000001 to 10",
            ),
            (
                r#"{"windSpeed":-1}"#,
                "settings/clouds.json: windSpeed -1 is not within 0 to 100",
            ),
            (
                r#"{"detailStrength":0.95}"#,
                "settings/clouds.json: detailStrength 0.95 is not within 0 to 0.9",
            ),
            (
                r#"{"shapeSize":100}"#,
                "settings/clouds.json: shapeSize 100 is not a power of two from 4 to 512",
            ),
            (
                r#"{"weatherSize":1024}"#,
                "settings/clouds.json: weatherSize 1024 is not a power of two from 4 to 512",
            ),
            (
                r#"{"detailSize":2.5}"#,
                "settings/clouds.json: `detailSize` is 2.5; it must be a whole number in [0, 4294967295]",
            ),
            (
                r#"{"albedo":"white"}"#,
                "settings/clouds.json: `albedo` must be a number, found the string \"white\"",
            ),
            (
                r#"{"shapeScale":[6000]}"#,
                "settings/clouds.json: `shapeScale` must be a number, found an array of 1 items",
            ),
            (
                r#"{"seed":-1}"#,
                "settings/clouds.json: `seed` is -1; it must be a whole number",
            ),
            (
                r#"{"name":false}"#,
                "settings/clouds.json: `name` must be a string, found a boolean",
            ),
        ] {
            let error = clouds(json).unwrap_err().to_string();
            assert!(error.starts_with(expected), "{json}: {error}");
        }
        let (scene, _) = parse_scene(
            br#"{"objects":{},"clouds":".\\settings\\clouds.json"}"#,
            Path::new("s.json"),
        )
        .unwrap();
        assert_eq!(scene.clouds.as_deref(), Some(".\\settings\\clouds.json"));
        let e = parse_scene(br#"{"objects":{},"clouds":true}"#, Path::new("s.json"))
            .unwrap_err()
            .to_string();
        assert_eq!(e, "s.json: `clouds` must be a string, found a boolean");
    }

    #[test]
    fn normalize_paths() {
        for (raw, clean) in [
            (
                ".\\asset\\objects\\settings\\Bed.json",
                "asset/objects/settings/Bed.json",
            ),
            ("./asset/skybox/", "asset/skybox"),
            ("././asset//model\\\\a b.FBX", "asset/model/a b.FBX"),
            ("../outside/./x.png", "../outside/./x.png"),
            ("/abs/x", "/abs/x"),
        ] {
            assert_eq!(normalize_path(raw), clean, "{raw}");
        }
    }

    #[test]
    fn quirks_are_accepted_with_warnings() {
        let json = "\u{feff}{\"name\":\"q\",\"components\":{\"Transform\":{\"position\":[\"1.5\",\"1.5f\",\"1,5\"],\
            \"scale\":[\"-2E-05\",2,3]},\"MeshFilter\":{\"shape\":\"Cube\"},\"Foo\":{}},\"isDeferred\":\"FALSE\",\"extra\":1}";
        let (o, warnings) = inline(json).unwrap();
        assert_eq!(o.transform.position, [1.5; 3]);
        assert_eq!(o.transform.scale, [-2e-5, 2.0, 3.0]);
        assert_eq!(o.transform.rotation_deg, [0.0; 3]);
        assert_eq!(o.mesh, Some(MeshSource::Shape(Shape::Cube)));
        assert!(!o.is_deferred && o.renderer.is_none());
        let messages: Vec<_> = warnings.iter().map(|w| w.message.as_str()).collect();
        assert_eq!(messages.len(), 6, "{messages:?}");
        assert_eq!(
            messages[0],
            "`components.Transform.position[0]` is a number written as a string (\"1.5\")"
        );
        assert_eq!(messages[4], "unknown key \"components.Foo\" ignored");
        assert_eq!(messages[5], "unknown key \"extra\" ignored");

        let (o, warnings) = inline(
            r#"{"name":"d","components":{"MeshFilter":{"shape":"plane","shape":"sphere"}}}"#,
        )
        .unwrap();
        assert!(o.is_deferred && o.transform == Transform::default());
        assert_eq!(o.mesh, Some(MeshSource::Shape(Shape::Sphere)));
        assert_eq!(
            warnings[0].message,
            "duplicate key \"components.MeshFilter.shape\", the last one is used"
        );

        let (o, warnings) = inline(r#"{"name":"m","components":{"MeshFilter":{}}}"#).unwrap();
        assert!(o.mesh.is_none() && warnings.len() == 1);
    }

    #[test]
    fn bad_input_names_file_and_key() {
        let e = err(r#"{"name":"x","components":{"Transform":{"position":"0,0,0"}}}"#);
        assert_eq!(
            e,
            "asset/objects/inline.json: `components.Transform.position` must be an array of 3 numbers, found a string"
        );
        let e = err(r#"{"name":"x","components":{"Transform":{"scale":[1,2]}}}"#);
        assert!(e.ends_with(
            "`components.Transform.scale` must be an array of 3 numbers, found an array of 2 items"
        ));
        let e = err(r#"{"name":"x","components":{"PointLight":{"color":[1,null,1]}}}"#);
        assert!(
            e.ends_with("`components.PointLight.color[1]` must be a number, found null"),
            "{e}"
        );
        // Our castShadows: a boolean (or a boolean written as a string) on each kind; anything else
        // names the key.
        let (o, _) = inline(
            r#"{"name":"l","components":{"PointLight":{"color":[1,1,1],"castShadows":true},"SpotLight":{"color":[1,1,1],"direction":[0,-1,0],"castShadows":"false"},"DirectionLight":{"color":[1,1,1],"direction":[0,-1,0]}}}"#,
        )
        .unwrap();
        assert_eq!(o.point_light.unwrap().cast_shadows, Some(true));
        assert_eq!(o.spot_light.unwrap().cast_shadows, Some(false));
        assert_eq!(o.direction_light.unwrap().cast_shadows, None);
        let e = err(
            r#"{"name":"x","components":{"DirectionLight":{"color":[1,1,1],"direction":[0,-1,0],"castShadows":1}}}"#,
        );
        assert!(
            e.contains("`components.DirectionLight.castShadows` must be a boolean"),
            "{e}"
        );
        let e = err(r#"{"name":"x","components":{"PointLight":{}}}"#);
        assert!(
            e.ends_with("missing required key `components.PointLight.color`"),
            "{e}"
        );
        let e = err(
            r#"{"name":"x","components":{"SpotLight":{"color":[1,1,1],"direction":[0,-1,0],"cutOff":"NaN"}}}"#,
        );
        assert!(
            e.ends_with("`components.SpotLight.cutOff` must be a finite number, found NaN"),
            "{e}"
        );
        let e = err(r#"{"name":"x","components":{"Transform":{"position":[1e39,0,0]}}}"#);
        assert!(
            e.contains("`components.Transform.position[0]` is 1e39, outside the f32 range"),
            "{e}"
        );
        let e = err(r#"{"name":"x","components":{"Transform":{"position":["abc",0,0]}}}"#);
        assert!(
            e.ends_with("must be a number, found the string \"abc\""),
            "{e}"
        );
        let e = err(r#"{"name":"x","components":{"MeshFilter":{"shape":"torus"}}}"#);
        assert!(
            e.contains("`components.MeshFilter.shape` names an unknown shape \"torus\""),
            "{e}"
        );
        let e = err(r#"{"name":"x","components":{},"isDeferred":"maybe"}"#);
        assert!(
            e.ends_with("`isDeferred` must be a boolean, found the string \"maybe\""),
            "{e}"
        );
        let e = err(r#"{"components":{}}"#);
        assert!(e.ends_with("missing required key `name`"), "{e}");
        let e = err(r#"{"name":"x","components":[]}"#);
        assert!(
            e.ends_with("`components` must be an object, found an array of 0 items"),
            "{e}"
        );
        assert!(
            err("[1]")
                .ends_with("expected a JSON object at the top level, found an array of 1 items")
        );
        let e = err("{\n  \"name\": \"x\",\n    oops\n}");
        assert!(
            e.starts_with("asset/objects/inline.json: invalid JSON at line 3 column 5: "),
            "{e}"
        );
        for empty in ["", " \n\t", "\u{feff}"] {
            assert_eq!(
                err(empty),
                "asset/objects/inline.json: empty file, expected a JSON object"
            );
        }
        let e = parse_scene(br#"{"objects":{"a":1}}"#, Path::new("s.json"))
            .unwrap_err()
            .to_string();
        assert_eq!(e, "s.json: `objects.a` must be a string, found a number");
    }
}
