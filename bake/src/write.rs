//! The bake stages after planning: import meshes, bake the terrain and the cloud noise, assemble the
//! manifest (materials and textures interned in order of first use, so only what objects, the terrain
//! and the sky draw goes in), encode textures, write the pack.

use std::path::PathBuf;

use formats::pack::{
    Camera, CloudLayer, GroundLayers, HeightMap, IndexFormat, LodLevel, Manifest, Material, Mesh,
    MeshInstance, Object, PackWriter, Sky, SubMesh, Terrain, TerrainLod, TextureChannel, Vertex,
};
use formats::time_of_day::SunSetting;
use glam::{Mat4, Vec3};
use rayon::prelude::*;

use crate::BakeError;
use crate::cache::Cache;
use crate::cached;
use crate::mesh::{
    self, BuiltSubMesh, ChannelUse, ImportedModel, MaterialDesc, ModelCamera, ModelLight,
    ModelNode, ModelSpace, TextureSource, TextureUse,
};
use crate::paths::Root;
use crate::plan::{MeshKey, Plan};
use crate::progress::Progress;
use crate::settings::{self, HeightSource};
use crate::texture::Role;
use crate::{ground, terrain};

pub struct ImportedMesh {
    /// Textures the model names but the root lacks (baked without them under `--allow-missing`).
    pub missing: Vec<String>,
    /// Every part's sub-meshes, by part.
    pub submeshes: Vec<BuiltSubMesh>,
    pub materials: Vec<MaterialDesc>,
    pub cameras: Vec<ModelCamera>,
    pub lights: Vec<ModelLight>,
    /// Empty: one object draws part 0 (a flattened import). Otherwise an object per node.
    pub nodes: Vec<ModelNode>,
    pub warnings: Vec<String>,
    pub source_bytes: u64,
}

fn key_label(key: &MeshKey, root: &Root) -> String {
    match key {
        MeshKey::Model(path, _) => root.display(path),
        MeshKey::Shape(shape) => format!("shape:{}", format!("{shape:?}").to_lowercase()),
        MeshKey::Placeholder(half_size) => {
            format!("placeholder:{}", f32::from_bits(*half_size) * 2.0)
        }
    }
}

/// A missing model's stand-in: the unit cube shape (+-1) scaled to `half_size`.
fn placeholder(half_size: f32) -> ImportedModel {
    let mut cube =
        mesh::shapes::primitive(formats::scene::Shape::Cube).expect("the cube has triangles");
    cube.transform(Mat4::from_scale(Vec3::splat(half_size)));
    ImportedModel {
        primitives: vec![cube],
        ..ImportedModel::default()
    }
}

/// Imports every distinct mesh of the plan in parallel, in plan order.
/// A model naming textures the root lacks is an error unless `allow_missing`.
pub fn import_meshes(
    plan: &Plan,
    root: &Root,
    allow_missing: bool,
    cache: &Cache,
    progress: &Progress,
) -> Result<Vec<ImportedMesh>, BakeError> {
    progress.stage_items("import", plan.meshes.len());
    let results: Vec<Result<ImportedMesh, BakeError>> = plan
        .meshes
        .par_iter()
        .enumerate()
        .map(|(index, key)| {
            let fail = |e: String| {
                let path = match key {
                    MeshKey::Model(path, _) => path.clone(),
                    MeshKey::Shape(_) | MeshKey::Placeholder(_) => key_label(key, root).into(),
                };
                BakeError::new(&path, e)
                    .in_root(root)
                    .referenced_by(&plan.users_of(index))
            };
            let label = key_label(key, root);
            let model_path = match key {
                MeshKey::Model(path, _) => Some(path),
                MeshKey::Shape(_) | MeshKey::Placeholder(_) => None,
            };
            let model_bytes = match model_path {
                Some(path) => {
                    let bytes = mesh::read_limited(path).map_err(fail)?;
                    cache.note_source(path, &blake3::hash(&bytes));
                    Some(bytes)
                }
                None => None,
            };
            let cache_key = cached::mesh_key(key, model_bytes.as_deref());
            drop(model_bytes);
            if let Some(reused) = cache.fetch("mesh", &label, &cache_key, |entry| {
                cached::load_mesh(cache, entry)
            }) {
                progress.item(&label);
                return Ok(reused);
            }
            let (model, reads) = mesh::reading(|| match key {
                MeshKey::Model(path, space) if mesh::fbx::is_fbx(path) => {
                    mesh::fbx::import(path, root, *space)
                }
                MeshKey::Model(path, _) if mesh::obj::is_obj(path) => mesh::obj::import(path, root),
                MeshKey::Model(path, space) => {
                    mesh::gltf::import(path, root, *space == ModelSpace::Authored)
                }
                MeshKey::Shape(shape) => Ok(ImportedModel {
                    primitives: mesh::shapes::primitive(*shape).into_iter().collect(),
                    ..ImportedModel::default()
                }),
                MeshKey::Placeholder(half_size) => Ok(placeholder(f32::from_bits(*half_size))),
            });
            let mut model = model.map_err(fail)?;
            if let MeshKey::Model(_, ModelSpace::Unity) = key {
                model.transform(formats::unity::object_from_unity_model());
            }
            if !model.missing.is_empty() && !allow_missing {
                return Err(fail(format!(
                    "not found in the bake root: {} (--allow-missing bakes without them)",
                    model.missing.join(", ")
                )));
            }
            let submeshes = mesh::build(model.primitives).map_err(fail)?;
            let warnings = model
                .warnings
                .iter()
                .map(|w| format!("{label}: {w}"))
                .collect();
            let imported = ImportedMesh {
                missing: model
                    .missing
                    .iter()
                    .map(|m| format!("{m} in {label}"))
                    .collect(),
                submeshes,
                materials: model.materials,
                cameras: model.cameras,
                lights: model.lights,
                nodes: model.nodes,
                warnings,
                source_bytes: model.source_bytes,
            };
            // The files the model pulled in (the model itself is in the key).
            let reads = reads
                .into_iter()
                .filter(|read| Some(read) != model_path)
                .map(|read| {
                    let hash = cached::file_hash(&read).map_err(fail)?;
                    cache.note_source(&read, &hash);
                    Ok((read, hash))
                })
                .collect::<Result<Vec<_>, BakeError>>()?;
            cached::store_mesh(cache, &label, &cache_key, &imported, &reads)?;
            progress.item(&label);
            Ok(imported)
        })
        .collect();
    results.into_iter().collect()
}

/// A terrain's samples as laid out in the pack (no blobs yet) and what was baked from them.
pub struct BakedTerrain {
    pub height_map: HeightMap,
    pub baked: terrain::Baked,
}

/// Reads or generates the plan's height map and bakes its tiles, LOD pyramid and normals.
pub fn bake_terrain(
    plan: &Plan,
    root: &Root,
    cache: &Cache,
    progress: &Progress,
) -> Result<Option<BakedTerrain>, BakeError> {
    let Some(t) = &plan.terrain else {
        return Ok(None);
    };
    progress.stage_items("terrain", 1);
    let heights = match &t.heights {
        HeightSource::Image(path) => {
            let hash = cached::file_hash(path).map_err(|e| {
                BakeError::new(path, e)
                    .in_root(root)
                    .referenced_by(&[&root.display(&t.file)])
            })?;
            cache.note_source(path, &hash);
            hash.as_bytes().to_vec()
        }
        HeightSource::Procedural(recipe) => {
            format!("{recipe:?} recipe {}", terrain::PROCEDURAL_VERSION).into_bytes()
        }
    };
    let key = cached::terrain_key(&heights, &t.scale);
    let name = format!("\"{}\"", t.name);
    if let Some(reused) = cache.fetch("terrain", &name, &key, cached::load_terrain) {
        progress.item(&format!("terrain {name} (cached)"));
        return Ok(Some(reused));
    }
    let samples = match &t.heights {
        HeightSource::Image(path) => settings::read_height_map(path).map_err(|e| {
            BakeError::new(path, e)
                .in_root(root)
                .referenced_by(&[&root.display(&t.file)])
        })?,
        HeightSource::Procedural(recipe) => terrain::procedural(*recipe, t.scale.spacing_m),
    };
    let baked = terrain::bake(&samples, t.scale);
    progress.item(&format!(
        "terrain \"{}\": {}x{} samples, {} LOD levels",
        t.name,
        samples.width,
        samples.height,
        baked.lod.len()
    ));
    let baked = BakedTerrain {
        height_map: samples.layout(),
        baked,
    };
    cached::store_terrain(cache, &name, &key, &baked)?;
    Ok(Some(baked))
}

/// Bakes the noise of the plan's cloud layer, when the scene has one.
pub fn bake_clouds(
    plan: &Plan,
    cache: &Cache,
    progress: &Progress,
) -> Result<Option<crate::clouds::Noise>, BakeError> {
    let Some(clouds) = plan.clouds.as_ref() else {
        return Ok(None);
    };
    progress.stage_items("clouds", 1);
    let key = cached::clouds_key(clouds);
    let name = format!("\"{}\"", clouds.name);
    if let Some(reused) = cache.fetch("clouds", &name, &key, cached::load_clouds) {
        progress.item(&format!("clouds {name} (cached)"));
        return Ok(Some(reused));
    }
    let noise = crate::clouds::bake_noise(clouds);
    progress.item(&format!(
        "clouds \"{}\": {}^3 shape, {}^3 detail, {}^2 weather",
        clouds.name, clouds.shape_size, clouds.detail_size, clouds.weather_size
    ));
    cached::store_clouds(cache, &name, &key, &noise)?;
    Ok(Some(noise))
}

/// The manifest without textures, the texture work list, and the mesh blobs.
pub struct Assembled {
    pub manifest: Manifest,
    /// Distinct textures in order of first use, each with the objects that use it (for messages).
    pub textures: Vec<(TextureUse, Vec<String>)>,
    /// (vertex bytes, index bytes) per manifest mesh.
    pub mesh_blobs: Vec<(Vec<u8>, Vec<u8>)>,
    /// The terrain's tiles, LOD levels and normals, when the scene has a terrain.
    pub terrain: Option<terrain::Baked>,
    /// The cloud layer's noise, when the scene has clouds.
    pub clouds: Option<crate::clouds::Noise>,
    pub warnings: Vec<String>,
    pub source_bytes: u64,
}

fn bounds(vertices: &[Vertex]) -> ([f32; 3], [f32; 3]) {
    let (min, max) = vertices
        .iter()
        .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), v| {
            (
                lo.min(Vec3::from(v.position)),
                hi.max(Vec3::from(v.position)),
            )
        });
    match vertices.is_empty() {
        true => ([0.0; 3], [0.0; 3]),
        false => (min.into(), max.into()),
    }
}

/// Concatenates sub-meshes into one vertex and one index blob; 16-bit indices when every sub-mesh fits.
/// The index blob is padded to a multiple of 4 bytes (GPU copies need it).
fn pack_mesh(name: String, submeshes: &[&BuiltSubMesh]) -> (Mesh, Vec<u8>, Vec<u8>) {
    let wide = submeshes.iter().any(|s| s.vertices.len() > 1 << 16);
    let index_format = if wide {
        IndexFormat::U32
    } else {
        IndexFormat::U16
    };
    let (mut vertices, mut indices, mut subs) = (Vec::new(), Vec::new(), Vec::new());
    for s in submeshes {
        let (aabb_min, aabb_max) = bounds(&s.vertices);
        subs.push(SubMesh {
            base_vertex: (vertices.len() / std::mem::size_of::<Vertex>()) as u32,
            vertex_count: s.vertices.len() as u32,
            first_index: (indices.len() as u64 / index_format.size()) as u32,
            index_count: s.indices.len() as u32,
            aabb_min,
            aabb_max,
        });
        vertices.extend_from_slice(bytemuck::cast_slice(&s.vertices));
        for &i in &s.indices {
            match index_format {
                IndexFormat::U16 => indices.extend_from_slice(&(i as u16).to_le_bytes()),
                IndexFormat::U32 => indices.extend_from_slice(&i.to_le_bytes()),
            }
        }
    }
    indices.resize(indices.len().next_multiple_of(4), 0);
    let (aabb_min, aabb_max) = subs.iter().fold(
        ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]),
        |(lo, hi), s| {
            (
                std::array::from_fn(|k| lo[k].min(s.aabb_min[k])),
                std::array::from_fn(|k| hi[k].max(s.aabb_max[k])),
            )
        },
    );
    let mesh = Mesh {
        name,
        vertex_blob: 0,
        index_blob: 0,
        index_format,
        submeshes: subs,
        aabb_min,
        aabb_max,
    };
    (mesh, vertices, indices)
}

/// `name`, or with " (2)", " (3)", ... after it where one of `items` (named by `name_of`) has it.
fn unique_name<T>(items: &[T], name_of: fn(&T) -> &str, name: String) -> String {
    let taken = |n: &str| items.iter().any(|c| name_of(c) == n);
    if !taken(&name) {
        return name;
    }
    (2..)
        .map(|i| format!("{name} ({i})"))
        .find(|n| !taken(n))
        .expect("a free name")
}

/// A camera at `world_from_camera` (looking down its -Z) as position, yaw and pitch, with its own
/// time of day if it has one. Roll is dropped (the viewer has none); a camera whose view direction
/// collapses under the transform is refused.
fn place_camera(
    name: String,
    world_from_camera: Mat4,
    fov_y: f32,
    time_of_day: Option<SunSetting>,
    exposure_ev100: Option<f32>,
) -> Result<Camera, String> {
    let forward = world_from_camera
        .transform_vector3(Vec3::NEG_Z)
        .normalize_or_zero();
    let position = world_from_camera.w_axis.truncate();
    if forward == Vec3::ZERO || !position.is_finite() {
        return Err(format!(
            "camera \"{name}\" has a degenerate transform; left out"
        ));
    }
    Ok(Camera {
        name,
        position: position.to_array(),
        yaw: (-forward.x).atan2(-forward.z).to_degrees(),
        pitch: forward.y.clamp(-1.0, 1.0).asin().to_degrees(),
        fov_y,
        sun: time_of_day.map(|s| s.angles()),
        time: time_of_day.and_then(|s| s.time()),
        exposure_ev100,
    })
}

/// A ground layer's generated texture, as a texture made in memory (see [`ground`]).
fn ground_texture(layer: ground::Layer, map: &str, png: Vec<u8>, role: Role) -> TextureUse {
    TextureUse {
        source: TextureSource::embedded(format!("ground {} {map} (generated)", layer.name()), png),
        role,
    }
}

/// Interns `item` into `list` by equality, returning its index.
fn intern<T: PartialEq>(list: &mut Vec<T>, item: T) -> u32 {
    match list.iter().position(|x| *x == item) {
        Some(i) => i as u32,
        None => {
            list.push(item);
            list.len() as u32 - 1
        }
    }
}

pub fn assemble(
    plan: &Plan,
    imported: Vec<ImportedMesh>,
    terrain: Option<BakedTerrain>,
    clouds: Option<crate::clouds::Noise>,
    root: &Root,
) -> Result<Assembled, BakeError> {
    let mut warnings: Vec<String> = imported
        .iter()
        .flat_map(|m| m.warnings.iter().cloned())
        .collect();
    let source_bytes = imported.iter().map(|m| m.source_bytes).sum();
    let mut manifest = Manifest {
        generator: format!("bake {}", env!("CARGO_PKG_VERSION")),
        ..Manifest::default()
    };
    let mut mesh_blobs = Vec::new();
    // (Plan mesh index, part) -> manifest mesh index (meshes without triangles are left out).
    let mut mesh_index = std::collections::HashMap::new();
    let mut descs: Vec<MaterialDesc> = Vec::new();
    for camera in &plan.cameras {
        let name = unique_name(&manifest.cameras, |c| &c.name, camera.name.clone());
        match place_camera(
            name,
            camera.world_from_camera,
            camera.fov_y,
            camera.sun,
            camera.exposure_ev100,
        ) {
            Ok(placed) => manifest.cameras.push(placed),
            Err(problem) => warnings.push(format!("{}: {problem}", root.display(&camera.file))),
        }
    }
    for object in &plan.objects {
        let by_node = object
            .mesh
            .as_ref()
            .is_some_and(|(m, _)| !imported[*m].nodes.is_empty());
        let mut instance = |part: usize| -> Option<MeshInstance> {
            let (m, material_override) = object.mesh.as_ref()?;
            let source = &imported[*m];
            let submeshes: Vec<&BuiltSubMesh> =
                source.submeshes.iter().filter(|s| s.part == part).collect();
            if submeshes.is_empty() {
                warnings.push(format!(
                    "{}: object \"{}\" has a mesh without triangles; it is left out",
                    root.display(&object.file),
                    object.name
                ));
                return None;
            }
            let index = *mesh_index.entry((*m, part)).or_insert_with(|| {
                let label = key_label(&plan.meshes[*m], root);
                let name = match by_node {
                    true => format!("{label}#{part}"),
                    false => label,
                };
                let (mesh, vertices, indices) = pack_mesh(name, &submeshes);
                manifest.meshes.push(mesh);
                mesh_blobs.push((vertices, indices));
                manifest.meshes.len() as u32 - 1
            });
            let materials = submeshes
                .iter()
                .map(|sub| {
                    let desc = match (material_override, sub.material) {
                        (Some(desc), _) => desc.clone(),
                        (None, Some(i)) => source.materials[i].clone(),
                        (None, None) => MaterialDesc {
                            params: Material {
                                name: "default".into(),
                                ..Material::default()
                            },
                            ..MaterialDesc::default()
                        },
                    };
                    intern(&mut descs, desc)
                })
                .collect();
            Some(MeshInstance {
                mesh: index,
                materials,
            })
        };
        // A model baked node by node: an object per node, named as the node (after the object too
        // in a scene of several).
        let mut placed = Vec::new();
        match object.mesh.as_ref().map(|(m, _)| &imported[*m].nodes) {
            Some(nodes) if by_node => {
                for node in nodes {
                    let name = match plan.objects.len() {
                        1 => node.name.clone(),
                        _ => format!("{}/{}", object.name, node.name),
                    };
                    let world = object.world_from_object * node.model_from_node;
                    placed.push((name, world, instance(node.part)));
                }
            }
            _ => placed.push((object.name.clone(), object.world_from_object, instance(0))),
        }
        if let Some((m, _)) = &object.mesh {
            for camera in &imported[*m].cameras {
                // A model baked alone names its cameras as it does; in a scene, after the object too.
                let name = match plan.objects.len() {
                    1 => camera.name.clone(),
                    _ => format!("{}/{}", object.name, camera.name),
                };
                let world_from_camera = object.world_from_object * camera.model_from_camera;
                // glTF has no time of day or exposure: a model's cameras keep the scene's.
                let placed = place_camera(
                    unique_name(&manifest.cameras, |c| &c.name, name),
                    world_from_camera,
                    camera.fov_y,
                    None,
                    None,
                );
                match placed {
                    Ok(placed) => manifest.cameras.push(placed),
                    Err(problem) => {
                        warnings.push(format!("{}: {problem}", root.display(&object.file)))
                    }
                }
            }
        }
        for (i, (name, world_from_object, mesh)) in placed.into_iter().enumerate() {
            manifest.objects.push(Object {
                name: unique_name(&manifest.objects, |o| &o.name, name),
                world_from_object: world_from_object.to_cols_array(),
                mesh,
                // The object's own lights (a scene object's components) go with its first node.
                lights: match i {
                    0 => object.lights.clone(),
                    _ => Vec::new(),
                },
                deferred: object.deferred,
            });
        }
        if let Some((m, _)) = &object.mesh {
            // A model's lights: an object each, at the light's world position.
            for light in &imported[*m].lights {
                let world_from_light = object.world_from_object * light.model_from_light;
                let position = world_from_light.w_axis.truncate();
                if let Some(problem) =
                    formats::limits::position_problem(position.as_dvec3().to_array())
                {
                    return Err(BakeError::new(
                        &object.file,
                        format!("light \"{}\" {problem}", light.name),
                    ));
                }
                let name = match plan.objects.len() {
                    1 => light.name.clone(),
                    _ => format!("{}/{}", object.name, light.name),
                };
                manifest.objects.push(Object {
                    name: unique_name(&manifest.objects, |o| &o.name, name),
                    world_from_object: Mat4::from_translation(position).to_cols_array(),
                    mesh: None,
                    lights: vec![mesh::transformed_light(
                        &light.light,
                        object.world_from_object,
                    )],
                    deferred: true,
                });
            }
        }
    }
    let terrain_material = plan
        .terrain
        .as_ref()
        .map(|t| intern(&mut descs, t.material.clone()));
    let mut textures: Vec<(TextureUse, Vec<String>)> = Vec::new();
    let mut texture_index = |use_: &TextureUse| -> u32 {
        match textures.iter().position(|(t, _)| t == use_) {
            Some(i) => i as u32,
            None => {
                textures.push((use_.clone(), Vec::new()));
                textures.len() as u32 - 1
            }
        }
    };
    for desc in &descs {
        let mut material = desc.params.clone();
        let channel = |c: &ChannelUse, index: &mut dyn FnMut(&TextureUse) -> u32| TextureChannel {
            texture: index(&c.texture),
            channel: c.channel,
        };
        material.base_color = desc.base_color.as_ref().map(&mut texture_index);
        material.normal = desc.normal.as_ref().map(&mut texture_index);
        material.emissive = desc.emissive.as_ref().map(&mut texture_index);
        material.metallic = desc
            .metallic
            .as_ref()
            .map(|c| channel(c, &mut texture_index));
        material.roughness = desc
            .roughness
            .as_ref()
            .map(|c| channel(c, &mut texture_index));
        material.occlusion = desc
            .occlusion
            .as_ref()
            .map(|c| channel(c, &mut texture_index));
        manifest.materials.push(material);
    }
    let file_texture = |path: &PathBuf, role| TextureUse {
        source: TextureSource::File(path.clone()),
        role,
    };
    let mut terrain_blobs = None;
    if let (Some(t), Some(material), Some(baked)) = (&plan.terrain, terrain_material, terrain) {
        let h = &baked.height_map;
        let spacing = f64::from(t.scale.spacing_m);
        let corner = |center: f64, samples: u32| center - f64::from(samples - 1) / 2.0 * spacing;
        let levels = baked.baked.lod.iter();
        manifest.terrain = Some(Terrain {
            name: t.name.clone(),
            height_map: baked.height_map.clone(),
            material,
            grass: t.grass,
            spacing_m: t.scale.spacing_m,
            height_scale_m: t.scale.height_scale_m,
            height_offset_m: t.scale.height_offset_m,
            origin_m: [
                corner(t.center_m[0], h.width),
                corner(t.center_m[1], h.height),
            ],
            lod: TerrainLod {
                patch_quads: terrain::PATCH_QUADS,
                levels: levels
                    .map(|l| LodLevel {
                        nodes_x: l.nodes_x,
                        nodes_z: l.nodes_z,
                        blob: 0,
                    })
                    .collect(),
            },
            normals: 0,
            layers: Some(GroundLayers {
                albedo: ground::LAYERS.map(|layer| {
                    texture_index(&ground_texture(
                        layer,
                        "albedo",
                        layer.albedo_png(),
                        Role::Albedo,
                    ))
                }),
                normal: ground::LAYERS.map(|layer| {
                    texture_index(&ground_texture(
                        layer,
                        "normal",
                        layer.normal_png(),
                        Role::Normal,
                    ))
                }),
            }),
            sand_top_m: t.sand_top_m,
            snow_line_m: t.snow_line_m,
        });
        terrain_blobs = Some(baked.baked);
    }
    manifest.sky = plan.sky.as_ref().map(|sky| Sky {
        name: sky.name.clone(),
        skybox: sky.skybox.as_ref().map(|faces| {
            faces
                .each_ref()
                .map(|p| texture_index(&file_texture(p, Role::Emissive)))
        }),
        sun: sky.sun,
        time: sky.time,
    });
    manifest.ocean = plan.ocean.clone();
    manifest.ambient = plan.ambient;
    let mut cloud_blobs = None;
    if let (Some(settings), Some(noise)) = (&plan.clouds, clouds) {
        manifest.clouds = Some(CloudLayer {
            settings: settings.clone(),
            shape: 0,
            detail: 0,
            weather: 0,
        });
        cloud_blobs = Some(noise);
    }
    // Who uses each texture, for error messages.
    let mut user = |texture: u32, name: String| {
        let users = &mut textures[texture as usize].1;
        if !users.contains(&name) {
            users.push(name);
        }
    };
    if let Some(t) = &manifest.terrain {
        let material = &manifest.materials[t.material as usize];
        for texture in material_textures(material) {
            user(texture, format!("terrain \"{}\"", t.name));
        }
    }
    for &face in manifest.sky.iter().flat_map(|s| s.skybox.iter().flatten()) {
        user(face, "skybox".into());
    }
    for object in &manifest.objects {
        for &m in object.mesh.iter().flat_map(|i| &i.materials) {
            for (t, (_, users)) in textures.iter_mut().enumerate() {
                if material_uses(&manifest.materials[m as usize], t as u32)
                    && !users.contains(&object.name)
                {
                    users.push(object.name.clone());
                }
            }
        }
    }
    Ok(Assembled {
        manifest,
        textures,
        mesh_blobs,
        terrain: terrain_blobs,
        clouds: cloud_blobs,
        warnings,
        source_bytes,
    })
}

/// Every texture a material samples.
fn material_textures(m: &Material) -> impl Iterator<Item = u32> {
    let channels = [m.metallic, m.roughness, m.occlusion];
    [m.base_color, m.normal, m.emissive]
        .into_iter()
        .flatten()
        .chain(channels.into_iter().flatten().map(|c| c.texture))
}

fn material_uses(m: &Material, texture: u32) -> bool {
    material_textures(m).any(|t| t == texture)
}

/// Starts the pack at `output` and writes the blobs that come before the textures (meshes, the
/// terrain's tiles, LOD levels and normals, the cloud layer's shape volume, detail volume and weather
/// map), dropping each from `assembled` once written; returns the writer and the manifest to finish
/// (textures are streamed in by `encode`).
pub fn begin_pack(
    output: &std::path::Path,
    assembled: &mut Assembled,
) -> Result<(PackWriter, Manifest), BakeError> {
    let fail = |e: formats::pack::WriteError| BakeError::message(e.to_string());
    let mut writer = PackWriter::create(output).map_err(fail)?;
    let mut manifest = assembled.manifest.clone();
    let mesh_blobs = std::mem::take(&mut assembled.mesh_blobs);
    for (mesh, (vertices, indices)) in manifest.meshes.iter_mut().zip(mesh_blobs) {
        mesh.vertex_blob = writer.add_blob(&vertices).map_err(fail)?;
        mesh.index_blob = writer.add_blob(&indices).map_err(fail)?;
    }
    if let (Some(terrain), Some(baked)) = (&mut manifest.terrain, assembled.terrain.take()) {
        for tile in &baked.tiles {
            let blob = writer.add_blob(tile).map_err(fail)?;
            terrain.height_map.tiles.push(blob);
        }
        for (level, nodes) in terrain.lod.levels.iter_mut().zip(&baked.lod) {
            level.blob = writer.add_blob(&nodes.to_bytes()).map_err(fail)?;
        }
        terrain.normals = writer.add_blob(&baked.normals).map_err(fail)?;
    }
    if let (Some(layer), Some(noise)) = (&mut manifest.clouds, assembled.clouds.take()) {
        layer.shape = writer.add_blob(&noise.shape).map_err(fail)?;
        layer.detail = writer.add_blob(&noise.detail).map_err(fail)?;
        layer.weather = writer.add_blob(&noise.weather).map_err(fail)?;
    }
    Ok((writer, manifest))
}
