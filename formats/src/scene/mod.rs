//! Reader for the scene description of the original (Unity-exported) project.
//!
//! Four kinds of file, all JSON objects:
//! - the scene, `{"objects": {name: path}, "terrain": path, "sky": path, "ocean": path, "clouds":
//!   path, "main_camera": path}`;
//! - an object, `{"name", "components": {"Transform", "MeshFilter", "MeshRenderer", "PointLight",
//!   "SpotLight", "DirectionLight", "Camera"}, "isDeferred"}`;
//! - the terrain `{"name", "heightMap": folder, "material": {slot: path}, "shader", "grass", "ocean"}`
//!   and the sky `{"name", "skybox": folder, "sun", "time"}`;
//! - the ocean and the clouds (ours, see below).
//!
//! Our additions, all optional, so every file of the original still loads:
//! - `main_camera` (which the original never read) names an object file whose Transform places the
//!   scene's first camera; any object with a `"Camera": {"fieldOfView": degrees}` component (Unity's
//!   vertical field of view, default 60) is a named camera too. Cameras look along the object's Unity
//!   +Z (forward), +Y up. A Camera may also give its own time of day, `"sun"` or `"time"` with the
//!   sky's keys, ranges and rule (below): the viewer, the gallery and the window's number keys show
//!   that camera at that time (the sun, and the stars with `time`), and a camera without one at the
//!   scene's.
//! - The sky's time of day, either `"sun": {"elevation": degrees, "azimuth": degrees}` (azimuth as
//!   the headless `--sun` reads it: 0 toward Unity's +Z, north, and 90 toward Unity's -X, west) or
//!   `"time": {"hour": local solar time 0..24, "dayOfYear": 1..366, "latitude": degrees, north
//!   positive}`; see [`crate::time_of_day`], which also turns the star map with `time`. `sun` wins
//!   when both are given (with a warning).
//! - `"castShadows": bool` on `PointLight`, `SpotLight` and `DirectionLight`. Absent, the sun casts
//!   (the original always shadowed it) and point and spot lights do not (a lamp costs nothing unless
//!   asked for).
//! - The terrain's placement and scale: `"sampleSpacing"` (metres between adjacent samples),
//!   `"heightScale"` (metres per unit of a sample), `"heightOffset"` (metres of sample value 0) and
//!   `"center"` (`[x, z]`, world metres of the map's centre, default `[0, 0]`). Spacing and scale must
//!   be finite and > 0, offset and centre finite. What is left out takes the height map's defaults:
//!   for `heightMap.png`, spacing 1 and scale 70 / 65535 per 16-bit step (the original's 70 m over the
//!   full range), offset 0; for `heightMap.txt` (the original's final loader: [`RAW_HEIGHT_MAP_SIDE`]
//!   squared raw floats), the original's placement: spacing [`RAW_SAMPLE_SPACING_M`] (a 400 m square),
//!   scale [`RAW_HEIGHT_SCALE_M`] per 1.0 of a sample and offset [`RAW_HEIGHT_OFFSET_M`], so a height
//!   is `70 * sample - 20` m. A folder holding both uses `heightMap.txt`, as the original did.
//! - `"ocean": "true"` on the terrain (a string, like the original's `grass`): the scene has an ocean
//!   of `Ocean::default()`'s settings. A scene that also names an ocean file takes that file's
//!   settings (with a warning).
//! - `"procedural": {"seed": u32 (default 1), "samples": n (a power of two plus one in [3, 8193],
//!   default 2049)}` instead of `heightMap`: bake generates an `n x n` height map from a documented
//!   recipe (see `bake::terrain`). The recipe stores heights at [`PROCEDURAL_HEIGHT_SCALE_M`] per unit
//!   from [`PROCEDURAL_HEIGHT_OFFSET_M`] (so 0 m is a sample value exactly); a `heightScale` or
//!   `heightOffset` that says otherwise is an error, and so is giving both `procedural` and
//!   `heightMap`.
//! - The terrain's ground layers: `"sandTop"` (sand below this height, metres) and `"snowLine"` (snow
//!   above it on gentle slopes, metres, above `sandTop`); left out, the renderer's defaults apply.
//!   Between them grass, and rock on steep slopes. The terrain's `material` slots (`material.albedo`,
//!   `material.roughness`, `material.occlusion`; the rest are read but unused) detail every layer at
//!   once, as a tiled multiplier around 0.5 (albedo and roughness) or an occlusion map; bake makes
//!   each layer's own textures (see `bake::ground`).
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

mod clouds;
mod environment;
mod objects;
mod ocean;
mod read;
#[cfg(test)]
mod tests;

pub use clouds::parse_clouds;
pub use environment::{parse_sky, parse_terrain};
pub use objects::{parse_object, parse_scene};
pub use ocean::{DEFAULT_PHILLIPS_AMPLITUDE, parse_ocean, spectrum_name};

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
    /// Our addition: the camera's own time of day, read as the sky's (see the module docs); `None`
    /// keeps the scene's.
    pub sun: Option<crate::time_of_day::SunSetting>,
    /// Our addition, `exposure`: the EV100 the camera is seen at, in [`EXPOSURE_RANGE_EV100`];
    /// `None` keeps the renderer's.
    pub exposure_ev100: Option<f32>,
}

/// EV100 a camera's `exposure` may take: a starlit night (-6) to the sun's disc (24).
pub const EXPOSURE_RANGE_EV100: (f32, f32) = (-6.0, 24.0);

/// Unity's default vertical field of view, degrees.
pub const DEFAULT_FIELD_OF_VIEW: f32 = 60.0;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TerrainFile {
    pub name: String,
    /// Folder holding heightMap.png (or heightMap.txt) and normalMap.png, as written.
    pub height_map: Option<String>,
    pub material: BTreeMap<TextureSlot, String>,
    pub shader: Option<String>,
    pub grass: bool,
    /// `"ocean": "true"` (a string, like `grass`): the scene gets an ocean of `Ocean::default()`'s
    /// settings unless it names an ocean file of its own.
    pub ocean: bool,
    /// Our addition, `sampleSpacing`: metres between adjacent samples along x and z, > 0; `None`
    /// takes the height map's default (see the module docs).
    pub sample_spacing_m: Option<f32>,
    /// Our addition, `heightScale`: metres per unit of a sample (a 16-bit step of `heightMap.png`,
    /// 1.0 of `heightMap.txt`), > 0; `None` takes the height map's default.
    pub height_scale_m: Option<f32>,
    /// Our addition, `heightOffset`: height of sample value 0, metres; `None` takes the height map's
    /// default.
    pub height_offset_m: Option<f32>,
    /// Our addition, `center`: world x and z of the map's centre, metres.
    pub center_m: [f64; 2],
    /// Our addition: a generated height map instead of `height_map`.
    pub procedural: Option<ProceduralTerrain>,
    /// Our addition, `sandTop`: sand below this height, metres; `None` leaves it to the renderer.
    pub sand_top_m: Option<f32>,
    /// Our addition, `snowLine`: snow above this height (on gentle slopes), metres, above `sandTop`;
    /// `None` leaves it to the renderer.
    pub snow_line_m: Option<f32>,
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
/// Samples along each side of `heightMap.txt`, the original's final height map (raw f32).
pub const RAW_HEIGHT_MAP_SIDE: u32 = 8192;
/// `heightMap.txt`'s default spacing, metres: the original drew its samples over [-1, 1] scaled by
/// 200, a 400 m square.
pub const RAW_SAMPLE_SPACING_M: f32 = 400.0 / (RAW_HEIGHT_MAP_SIDE - 1) as f32;
/// `heightMap.txt`'s default height scale, metres per 1.0 of a sample (the original's 70).
pub const RAW_HEIGHT_SCALE_M: f32 = 70.0;
/// `heightMap.txt`'s default height of sample value 0, metres (the original shifted it 20 m down).
pub const RAW_HEIGHT_OFFSET_M: f32 = -20.0;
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
