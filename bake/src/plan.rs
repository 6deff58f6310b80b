//! From an input (scene JSON of the original project, or a single glTF model) to a [`Plan`]: the objects
//! with their transforms and lights, and the distinct meshes they reference, each resolved inside the root.
//!
//! Scene semantics (transforms, light directions and cones) are `formats::unity`'s. Model-space axes of
//! meshes are the importer's (glTF is already right-handed, Y up).

use std::path::{Path, PathBuf};

use formats::ambient::AmbientChoice;
use formats::pack::{AlphaMode, Light, LightKind, Material};
use formats::scene::{self, MeshSource, ObjectFile, Shape, TextureSlot};
use formats::unity;
use glam::{Mat4, Vec3};

use crate::BakeError;
use crate::mesh::{ChannelUse, MaterialDesc, ModelSpace, TextureSource, TextureUse};
use crate::paths::Root;
use crate::settings::{self, PlannedSky, PlannedTerrain};
use crate::texture::Role;

/// A distinct mesh source; objects referring to the same one share it.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MeshKey {
    /// A model file, taken in the space its placer expects.
    Model(PathBuf, ModelSpace),
    Shape(Shape),
    /// A missing model under `--allow-missing`: a cube of this half-size (f32 bits) in model space, chosen
    /// so that it stands 1 m across in the world under its object's scale.
    Placeholder(u32),
}

#[derive(Clone, Debug)]
pub struct PlannedObject {
    pub name: String,
    /// The file that described it (for messages).
    pub file: PathBuf,
    pub world_from_object: Mat4,
    /// Index into `Plan::meshes`, with the object's own material if it sets one (the original's
    /// MeshRenderer textures replace every material of the mesh).
    pub mesh: Option<(usize, Option<MaterialDesc>)>,
    pub lights: Vec<Light>,
    pub deferred: bool,
}

#[derive(Clone, Debug, Default)]
pub struct Plan {
    pub objects: Vec<PlannedObject>,
    /// Distinct meshes in order of first reference.
    pub meshes: Vec<MeshKey>,
    pub warnings: Vec<String>,
    /// Scene and object files read, with their sizes in bytes.
    pub description_bytes: u64,
    /// Under `--allow-missing`: missing files replaced by a placeholder, e.g. "mesh asset/model/Bed.FBX".
    pub missing: Vec<String>,
    pub terrain: Option<PlannedTerrain>,
    pub sky: Option<PlannedSky>,
    pub ocean: Option<formats::ocean::Ocean>,
    pub clouds: Option<formats::clouds::Clouds>,
    /// The uniform ambient radiance the pack asks for, nits (`bake --ambient`).
    pub ambient: Option<[f32; 3]>,
    /// The scene's own viewpoints: its main camera first, then objects with a Camera, in scene order.
    pub cameras: Vec<PlannedCamera>,
}

#[derive(Clone, Debug)]
pub struct PlannedCamera {
    pub name: String,
    /// The file that described it (for messages).
    pub file: PathBuf,
    /// Looking down its -Z (Unity's forward), +Y up.
    pub world_from_camera: Mat4,
    /// Vertical, degrees.
    pub fov_y: f32,
    /// The camera's own time of day (its Camera component's `sun` or `time`); `None` keeps the
    /// scene's.
    pub sun: Option<formats::time_of_day::SunSetting>,
    /// Its component's `exposure`, EV100.
    pub exposure_ev100: Option<f32>,
}

impl Plan {
    /// Objects that use mesh `index`, for messages.
    pub fn users_of(&self, index: usize) -> Vec<&str> {
        let users = self
            .objects
            .iter()
            .filter(|o| o.mesh.as_ref().is_some_and(|(m, _)| *m == index));
        users.map(|o| o.name.as_str()).collect()
    }

    fn mesh_index(&mut self, key: MeshKey) -> usize {
        match self.meshes.iter().position(|k| *k == key) {
            Some(i) => i,
            None => {
                self.meshes.push(key);
                self.meshes.len() - 1
            }
        }
    }
}

/// True for the single-model inputs (`.gltf`, `.glb`, `.fbx`, `.obj`, any case).
pub fn is_model(path: &Path) -> bool {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    matches!(ext.as_deref(), Some("gltf" | "glb" | "fbx" | "obj"))
}

impl Plan {
    /// Sets the ambient `bake --ambient` chose: `Sky` adds the default sky where the scene has none
    /// (`file` names the input, for messages).
    pub fn set_ambient(&mut self, ambient: AmbientChoice, file: &Path) {
        match ambient {
            AmbientChoice::None => self.ambient = Some([0.0; 3]),
            AmbientChoice::Uniform(nits) => self.ambient = Some(nits),
            AmbientChoice::Sky => {
                self.sky.get_or_insert_with(|| PlannedSky {
                    name: "sky".into(),
                    file: file.to_owned(),
                    skybox: None,
                    sun: None,
                    time: None,
                });
            }
        }
    }
}

/// A one-object scene: the model at the origin.
pub fn plan_model(path: &Path, root: &Root) -> Result<Plan, BakeError> {
    let real = path.canonicalize().map_err(|e| BakeError::new(path, e))?;
    if !real.starts_with(root.dir()) {
        let problem = format!(
            "the model is outside the bake root {}",
            root.dir().display()
        );
        return Err(BakeError::new(path, problem));
    }
    let path = real;
    let name = path
        .file_stem()
        .map_or_else(|| "model".into(), |s| s.to_string_lossy().into_owned());
    let mut plan = Plan::default();
    let mesh = plan.mesh_index(MeshKey::Model(path.clone(), ModelSpace::Authored));
    plan.objects.push(PlannedObject {
        name,
        file: path,
        world_from_object: Mat4::IDENTITY,
        mesh: Some((mesh, None)),
        lights: Vec::new(),
        deferred: true,
    });
    Ok(plan)
}

fn read(path: &Path, root: &Root) -> Result<Vec<u8>, BakeError> {
    std::fs::read(path).map_err(|e| BakeError::new(path, e.to_string()).in_root(root))
}

/// Parses a scene file and every object file it lists. Object files that fail are all reported.
/// With `allow_missing`, a missing model becomes a placeholder box and a missing albedo texture a
/// checker (other missing texture slots are left empty), each listed in `Plan::missing`.
pub fn plan_scene(scene_path: &Path, root: &Root, allow_missing: bool) -> Result<Plan, BakeError> {
    let bytes = read(scene_path, root)?;
    let (scene_file, warnings) =
        scene::parse_scene(&bytes, scene_path).map_err(|e| BakeError::message(e.to_string()))?;
    let mut plan = Plan {
        description_bytes: bytes.len() as u64,
        ..Plan::default()
    };
    plan.warnings
        .extend(warnings.iter().map(ToString::to_string));
    let mut errors = Vec::new();
    if let Some(raw) = &scene_file.main_camera
        && let Err(e) = plan_main_camera(&mut plan, raw, root)
    {
        errors.push(e);
    }
    for (name, raw) in &scene_file.objects {
        let result = root
            .resolve_raw_any_case(raw, &mut plan.warnings)
            .map_err(|e| {
                BakeError::new(scene_path, format!("object \"{name}\": {e}")).in_root(root)
            })
            .and_then(|path| {
                let bytes = read(&path, root)?;
                plan.description_bytes += bytes.len() as u64;
                let (object, warnings) = scene::parse_object(&bytes, &path)
                    .map_err(|e| BakeError::message(e.to_string()))?;
                plan.warnings
                    .extend(warnings.iter().map(ToString::to_string));
                Ok((path, object))
            })
            .and_then(|(path, object)| {
                plan_object(&mut plan, name, &path, &object, root, allow_missing)
            });
        if let Err(e) = result {
            errors.push(e);
        }
    }
    if let Some(raw) = &scene_file.terrain {
        match settings::plan_terrain(raw, root, allow_missing, &mut plan) {
            Ok(terrain) => plan.terrain = terrain,
            Err(e) => errors.push(e),
        }
    }
    if let Some(raw) = &scene_file.sky {
        match settings::plan_sky(raw, root, allow_missing, &mut plan) {
            Ok(sky) => plan.sky = Some(sky),
            Err(e) => errors.push(e),
        }
    }
    if let Some(raw) = &scene_file.ocean {
        match settings::plan_ocean(raw, root, &mut plan) {
            Ok(ocean) => plan.ocean = Some(ocean),
            Err(e) => errors.push(e),
        }
    }
    if let Some(raw) = &scene_file.clouds {
        match settings::plan_clouds(raw, root, &mut plan) {
            Ok(clouds) => plan.clouds = Some(clouds),
            Err(e) => errors.push(e),
        }
    }
    match errors.len() {
        0 => Ok(plan),
        1 => Err(errors.remove(0)),
        _ => Err(BakeError::message(
            errors
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join("\n"),
        )),
    }
}

/// The scene's `main_camera` object file (which the original never read, so a missing one is only a
/// warning): its Transform places the first camera, with its Camera's field of view or Unity's default.
fn plan_main_camera(plan: &mut Plan, raw: &str, root: &Root) -> Result<(), BakeError> {
    let path = root
        .resolve_raw_any_case(raw, &mut plan.warnings)
        .map_err(|e| BakeError::message(format!("main_camera: {e}")))?;
    if !path.exists() {
        plan.warnings.push(format!(
            "main camera {} is missing; the scene has no main camera",
            root.display(&path)
        ));
        return Ok(());
    }
    let bytes = read(&path, root)?;
    plan.description_bytes += bytes.len() as u64;
    let (object, warnings) =
        scene::parse_object(&bytes, &path).map_err(|e| BakeError::message(e.to_string()))?;
    plan.warnings
        .extend(warnings.iter().map(ToString::to_string));
    let fov_y = object
        .camera
        .map_or(scene::DEFAULT_FIELD_OF_VIEW, |c| c.field_of_view);
    plan.cameras.push(PlannedCamera {
        name: object.name,
        file: path,
        world_from_camera: unity::world_from_unity(&object.transform),
        fov_y,
        sun: object.camera.and_then(|c| c.sun),
        exposure_ev100: object.camera.and_then(|c| c.exposure_ev100),
    });
    Ok(())
}

fn plan_object(
    plan: &mut Plan,
    name: &str,
    path: &Path,
    object: &ObjectFile,
    root: &Root,
    allow_missing: bool,
) -> Result<(), BakeError> {
    let err = |message: String| BakeError::new(path, message).in_root(root);
    let world_from_object = unity::world_from_unity(&object.transform);
    if !world_from_object.is_finite() {
        return Err(err("Transform gives a non-finite matrix".into()));
    }
    if let Some(camera) = object.camera {
        plan.cameras.push(PlannedCamera {
            name: name.to_owned(),
            file: path.to_owned(),
            world_from_camera: world_from_object,
            fov_y: camera.field_of_view,
            sun: camera.sun,
            exposure_ev100: camera.exposure_ev100,
        });
    }
    let mut lights = Vec::new();
    if let Some(l) = &object.point_light {
        lights.push(Light {
            color: l.color,
            kind: LightKind::Point,
            cast_shadows: l.cast_shadows.unwrap_or(false),
        });
    }
    if let Some(l) = &object.direction_light {
        let direction = unity::direction_from_unity(l.direction)
            .ok_or_else(|| err("DirectionLight.direction is zero".into()))?
            .to_array();
        lights.push(Light {
            color: l.color,
            kind: LightKind::Directional { direction },
            cast_shadows: l.cast_shadows.unwrap_or(true),
        });
    }
    if let Some(l) = &object.spot_light {
        let direction = unity::direction_from_unity(l.direction)
            .ok_or_else(|| err("SpotLight.direction is zero".into()))?
            .to_array();
        let (cos_inner, cos_outer) = unity::spot_cone(l.cut_off, l.outer_cut_off);
        lights.push(Light {
            color: l.color,
            kind: LightKind::Spot {
                direction,
                cos_inner,
                cos_outer,
            },
            cast_shadows: l.cast_shadows.unwrap_or(false),
        });
    }
    let mesh = match &object.mesh {
        None | Some(MeshSource::Shape(Shape::Point)) => None,
        Some(MeshSource::Shape(shape)) => Some(MeshKey::Shape(*shape)),
        Some(MeshSource::Model(raw)) => {
            let model = root
                .resolve_raw_any_case(raw, &mut plan.warnings)
                .map_err(err)?;
            if allow_missing && !model.exists() {
                note_missing(&mut plan.missing, format!("mesh {}", root.display(&model)));
                let scale = Vec3::from(object.transform.scale).abs().max_element();
                let half_size = (0.5 / scale).clamp(1e-3, 1e6);
                Some(MeshKey::Placeholder(half_size.to_bits()))
            } else if !is_model(&model) {
                return Err(err(format!(
                    "mesh {}: unsupported format (this bake reads .gltf, .glb, .fbx and .obj)",
                    root.display(&model)
                )));
            } else {
                Some(MeshKey::Model(model, ModelSpace::Unity))
            }
        }
    };
    let mut missing = allow_missing.then(Vec::new);
    let material = match (&object.renderer, &mesh) {
        (Some(renderer), Some(_)) if !renderer.textures.is_empty() => Some(
            unity_material(
                name,
                &renderer.textures,
                root,
                &mut missing,
                &mut plan.warnings,
            )
            .map_err(err)?,
        ),
        // A shape or placeholder without textures gets the original's untextured look: white,
        // dielectric, mid-rough.
        (_, Some(MeshKey::Shape(_) | MeshKey::Placeholder(_))) => Some(
            unity_material(
                name,
                &Default::default(),
                root,
                &mut None,
                &mut plan.warnings,
            )
            .map_err(err)?,
        ),
        _ => None,
    };
    for entry in missing.into_iter().flatten() {
        note_missing(&mut plan.missing, entry);
    }
    if let (Some(renderer), Some(_)) = (&object.renderer, &mesh) {
        let notes = unity::shader_notes(renderer.shader.as_deref(), renderer.drawmode.as_deref());
        let file = root.display(path);
        plan.warnings.extend(
            notes
                .into_iter()
                .map(|note| format!("{file}: object \"{name}\": {note}")),
        );
    }
    let mesh = mesh.map(|key| (plan.mesh_index(key), material));
    plan.objects.push(PlannedObject {
        name: name.to_owned(),
        file: path.to_owned(),
        world_from_object,
        mesh,
        lights,
        deferred: object.is_deferred,
    });
    Ok(())
}

/// Whether an image file has an alpha channel, from its header alone.
fn has_alpha_channel(path: &Path) -> Result<bool, String> {
    let reader = image::ImageReader::open(path)
        .and_then(|r| r.with_guessed_format())
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let decoder = reader
        .into_decoder()
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(image::ImageDecoder::color_type(&decoder).has_alpha())
}

/// The material of an original-project MeshRenderer. Unity's metallic maps carry smoothness in alpha
/// (`_MetallicSmoothness`); a metallic map without alpha is a plain mask. Without a metallic map the
/// surface is a dielectric (metallic 0); without roughness or smoothness, roughness is 0.5.
/// Records a missing file once.
fn note_missing(list: &mut Vec<String>, entry: String) {
    if !list.contains(&entry) {
        list.push(entry);
    }
}

/// The material of a scene object. With `missing` (under `--allow-missing`), a missing albedo becomes a
/// checker and other missing slots are left empty, each recorded there.
pub(crate) fn unity_material(
    name: &str,
    textures: &std::collections::BTreeMap<TextureSlot, String>,
    root: &Root,
    missing: &mut Option<Vec<String>>,
    warnings: &mut Vec<String>,
) -> Result<MaterialDesc, String> {
    let missing = std::cell::RefCell::new(missing.as_mut());
    let mut file = |slot: TextureSlot| -> Result<Option<TextureSource>, String> {
        let Some(raw) = textures.get(&slot) else {
            return Ok(None);
        };
        let path = root.resolve_raw_any_case(raw, warnings)?;
        let mut missing = missing.borrow_mut();
        match missing.as_mut() {
            Some(list) if !path.exists() => {
                note_missing(list, format!("texture {}", root.display(&path)));
                Ok((slot == TextureSlot::Albedo).then_some(TextureSource::Checker))
            }
            _ => Ok(Some(TextureSource::File(path))),
        }
    };
    let mask = |source: TextureSource| ChannelUse {
        texture: TextureUse {
            source,
            role: Role::Mask { channel: 0 },
        },
        channel: 0,
    };
    let mut desc = MaterialDesc {
        params: Material {
            name: format!("{name}/material"),
            metallic_factor: 0.0,
            roughness_factor: 0.5,
            alpha_mode: AlphaMode::Opaque,
            ..Material::default()
        },
        base_color: file(TextureSlot::Albedo)?.map(|source| TextureUse {
            source,
            role: Role::Albedo,
        }),
        normal: file(TextureSlot::Normal)?.map(|source| TextureUse {
            source,
            role: Role::Normal,
        }),
        ..MaterialDesc::default()
    };
    if let Some(source) = file(TextureSlot::Metallic)? {
        desc.params.metallic_factor = 1.0;
        let TextureSource::File(path) = &source else {
            unreachable!("scene textures are files")
        };
        if has_alpha_channel(path)? {
            desc.params.roughness_factor = 1.0;
            desc.set_metal_rough(TextureUse {
                source,
                role: Role::MetallicSmoothness,
            });
        } else {
            desc.metallic = Some(mask(source));
        }
    }
    if let Some(source) = file(TextureSlot::Roughness)? {
        desc.params.roughness_factor = 1.0;
        desc.roughness = Some(mask(source));
    }
    desc.occlusion = file(TextureSlot::Ao)?.map(mask);
    Ok(desc)
}
