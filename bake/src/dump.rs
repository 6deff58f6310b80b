//! `bake dump`: a pack's manifest as stable text or JSON, for diffs and tests.
//!
//! Objects come in pack order (itself deterministic) with their position (the JSON adds the whole
//! `world_from_object`, column-major) and, per sub-mesh, vertex and index counts, the material and the
//! world-space AABB. Meshes and textures are identified by the blake3 of their data, and
//! their source names appear only with `sources`, so the same content baked from different containers
//! (`.gltf`, `.glb`, embedded) dumps identically. The terrain shows its size, tiles, placement and scale,
//! LOD levels (`nodes_x x nodes_z`), short hashes of its tiles, LOD levels and normals, and its height
//! range in metres (the root node's lowest and highest). The ocean shows its settings, the spectrum by
//! the ocean file's word with its own parameters only. The clouds show their settings and, for the shape
//! volume, the detail volume and the weather map, the texels, the bytes and a short hash of each.

use formats::ocean::{Ocean, Spectrum};
use formats::pack::{CloudLayer, LightKind, Material, Pack, Terrain, TextureChannel};
use glam::{Mat4, Vec3};
use serde_json::{Value, json};

fn short(hash: &[u8; 32]) -> String {
    hash[..6].iter().map(|b| format!("{b:02x}")).collect()
}

/// The world-space box around an object-space box.
fn world_aabb(world_from_object: &Mat4, min: [f32; 3], max: [f32; 3]) -> ([f32; 3], [f32; 3]) {
    let (min, max) = (Vec3::from(min), Vec3::from(max));
    let mut lo = Vec3::INFINITY;
    let mut hi = Vec3::NEG_INFINITY;
    for corner in 0..8 {
        let pick = |bit: u32, a: f32, b: f32| if corner & bit == 0 { a } else { b };
        let c = Vec3::new(
            pick(1, min.x, max.x),
            pick(2, min.y, max.y),
            pick(4, min.z, max.z),
        );
        let w = world_from_object.transform_point3(c);
        lo = lo.min(w);
        hi = hi.max(w);
    }
    (lo.into(), hi.into())
}

fn channel(c: &Option<TextureChannel>) -> Value {
    c.map_or(
        Value::Null,
        |c| json!({ "texture": c.texture, "channel": c.channel }),
    )
}

fn material_json(m: &Material) -> Value {
    json!({
        "name": m.name,
        "base_color_factor": m.base_color_factor,
        "base_color": m.base_color,
        "normal": m.normal,
        "normal_scale": m.normal_scale,
        "metallic_factor": m.metallic_factor,
        "roughness_factor": m.roughness_factor,
        "metallic": channel(&m.metallic),
        "roughness": channel(&m.roughness),
        "occlusion": channel(&m.occlusion),
        "occlusion_strength": m.occlusion_strength,
        "emissive_factor": m.emissive_factor,
        "emissive": m.emissive,
        "alpha_mode": format!("{:?}", m.alpha_mode),
        "double_sided": m.double_sided,
    })
}

/// The manifest as a JSON document (keys sorted).
pub fn to_json<B: AsRef<[u8]>>(pack: &Pack<B>, sources: bool) -> Value {
    let m = pack.manifest();
    let objects: Vec<Value> = m
        .objects
        .iter()
        .map(|o| {
            let world = Mat4::from_cols_array(&o.world_from_object);
            let submeshes: Vec<Value> = o.mesh.iter().flat_map(|instance| {
                let mesh = &m.meshes[instance.mesh as usize];
                mesh.submeshes.iter().zip(&instance.materials).map(move |(s, material)| {
                    let (aabb_min, aabb_max) = world_aabb(&world, s.aabb_min, s.aabb_max);
                    json!({ "vertices": s.vertex_count, "indices": s.index_count, "material": material, "aabb_min": aabb_min, "aabb_max": aabb_max })
                })
            }).collect();
            let lights: Vec<Value> = o
                .lights
                .iter()
                .map(|l| match &l.kind {
                    LightKind::Point => json!({ "kind": "point", "color": l.color, "cast_shadows": l.cast_shadows }),
                    LightKind::Directional { direction } => json!({ "kind": "directional", "color": l.color, "direction": direction, "cast_shadows": l.cast_shadows }),
                    LightKind::Spot { direction, cos_inner, cos_outer } => json!({ "kind": "spot", "color": l.color, "direction": direction, "cos_inner": cos_inner, "cos_outer": cos_outer, "cast_shadows": l.cast_shadows }),
                })
                .collect();
            json!({
                "name": o.name,
                "mesh": o.mesh.as_ref().map(|i| i.mesh),
                "deferred": o.deferred,
                "position": world.w_axis.truncate().to_array(),
                "world_from_object": o.world_from_object,
                "submeshes": submeshes,
                "lights": lights,
            })
        })
        .collect();
    let meshes: Vec<Value> = m
        .meshes
        .iter()
        .map(|mesh| {
            let mut v = json!({
                "submeshes": mesh.submeshes.len(),
                "index_format": format!("{:?}", mesh.index_format),
                "vertices": mesh.submeshes.iter().map(|s| s.vertex_count).sum::<u32>(),
                "indices": mesh.submeshes.iter().map(|s| s.index_count).sum::<u32>(),
                "vertex_hash": short(&m.blobs[mesh.vertex_blob as usize].hash),
                "index_hash": short(&m.blobs[mesh.index_blob as usize].hash),
            });
            if sources {
                v["source"] = json!(mesh.name);
            }
            v
        })
        .collect();
    let textures: Vec<Value> = m
        .textures
        .iter()
        .map(|t| {
            let blob = &m.blobs[t.blob as usize];
            let mut v = json!({
                "format": format!("{:?}", t.format),
                "width": t.width,
                "height": t.height,
                "mips": t.mips.len(),
                "bytes": blob.length,
                "has_alpha": t.has_alpha,
                "hash": short(&blob.hash),
            });
            if sources {
                v["source"] = json!(t.name);
            }
            v
        })
        .collect();
    let mut doc = json!({
        "generator": m.generator,
        "objects": objects,
        "meshes": meshes,
        "materials": m.materials.iter().map(material_json).collect::<Vec<_>>(),
        "textures": textures,
    });
    // Only packs with cameras list them, so older dumps stay as they were.
    if !m.cameras.is_empty() {
        doc["cameras"] = serde_json::to_value(&m.cameras).expect("cameras serialise");
    }
    if let Some(t) = &m.terrain {
        doc["terrain"] = json!([terrain_json(pack, t)]);
    }
    if let Some(sky) = &m.sky {
        doc["sky"] = json!([{"name": sky.name, "skybox": sky.skybox, "sun": sky.sun}]);
    }
    if let Some(ocean) = &m.ocean {
        doc["ocean"] = json!([ocean_json(ocean)]);
    }
    if let Some(nits) = m.ambient {
        doc["ambient"] = json!([{ "radiance_nits": nits }]);
    }
    if let Some(clouds) = &m.clouds {
        doc["clouds"] = json!([clouds_json(pack, clouds)]);
    }
    doc
}

/// One short hash over several blobs (the blake3 of their hashes in order).
fn short_over<B: AsRef<[u8]>>(pack: &Pack<B>, blobs: impl IntoIterator<Item = u32>) -> String {
    let mut hasher = blake3::Hasher::new();
    for blob in blobs {
        hasher.update(&pack.manifest().blobs[blob as usize].hash);
    }
    short(hasher.finalize().as_bytes())
}

/// A float as its shortest f32 text ("0.1", not 0.10000000149011612).
fn float(v: f32) -> Value {
    v.to_string()
        .parse()
        .map(Value::Number)
        .unwrap_or(Value::Null)
}

fn terrain_json<B: AsRef<[u8]>>(pack: &Pack<B>, t: &Terrain) -> Value {
    let h = &t.height_map;
    let levels: Vec<String> = t
        .lod
        .levels
        .iter()
        .map(|l| format!("{}x{}", l.nodes_x, l.nodes_z))
        .collect();
    // The root node holds the whole map's range (the reader checked that the level exists).
    let root = t.lod.levels.last().and_then(|l| pack.lod_nodes(l).ok());
    let range = root.and_then(|nodes| nodes.first().map(|n| [float(n[0]), float(n[1])]));
    json!({
        "name": t.name,
        "height_map": format!("{}x{}", h.width, h.height),
        "tile_size": h.tile_size,
        "tiles": h.tiles.len(),
        "tiles_hash": short_over(pack, h.tiles.iter().copied()),
        "spacing_m": float(t.spacing_m),
        "height_scale_m": float(t.height_scale_m),
        "height_offset_m": float(t.height_offset_m),
        "origin_m": t.origin_m,
        "patch_quads": t.lod.patch_quads,
        "levels": levels,
        "lod_hash": short_over(pack, t.lod.levels.iter().map(|l| l.blob)),
        "normals_hash": short(&pack.manifest().blobs[t.normals as usize].hash),
        "height_range_m": range,
        "material": t.material,
        "grass": t.grass,
    })
}

fn ocean_json(o: &Ocean) -> Value {
    let mut v = json!({
        "name": o.name,
        "spectrum": formats::scene::spectrum_name(&o.spectrum),
        "wind_speed_ms": o.wind_speed_ms,
        "wind_direction_deg": o.wind_direction_deg,
        "depth_m": o.depth_m,
        "choppiness": o.choppiness,
        "sea_level_m": o.sea_level_m,
        "patch_sizes_m": o.patch_sizes_m,
        "seed": o.seed,
        "absorption_per_m": o.absorption_per_m,
        "scattering_per_m": o.scattering_per_m,
    });
    match o.spectrum {
        Spectrum::Phillips { amplitude } => v["amplitude"] = json!(amplitude),
        Spectrum::Jonswap { fetch_m, gamma } => {
            v["fetch_m"] = json!(fetch_m);
            v["gamma"] = json!(gamma);
        }
        Spectrum::PiersonMoskowitz => {}
    }
    v
}

fn clouds_json<B: AsRef<[u8]>>(pack: &Pack<B>, c: &CloudLayer) -> Value {
    let mut v = serde_json::to_value(&c.settings).expect("cloud settings serialise");
    let s = &c.settings;
    for (key, blob, texels) in [
        ("shape", c.shape, format!("{0}x{0}x{0}", s.shape_size)),
        ("detail", c.detail, format!("{0}x{0}x{0}", s.detail_size)),
        ("weather", c.weather, format!("{0}x{0}", s.weather_size)),
    ] {
        let blob = &pack.manifest().blobs[blob as usize];
        v[format!("{key}_texels")] = json!(texels);
        v[format!("{key}_bytes")] = json!(blob.length);
        v[format!("{key}_hash")] = json!(short(&blob.hash));
    }
    v
}

fn text_value(v: &Value) -> String {
    match v {
        Value::Array(items) => format!(
            "[{}]",
            items.iter().map(text_value).collect::<Vec<_>>().join(" ")
        ),
        Value::Object(map) => {
            let fields: Vec<String> = map
                .iter()
                .filter(|(_, v)| !v.is_null())
                .map(|(k, v)| format!("{k}={}", text_value(v)))
                .collect();
            format!("{{{}}}", fields.join(" "))
        }
        Value::String(s) => format!("{s:?}"),
        other => other.to_string(),
    }
}

/// One line per field group, keys sorted, nulls left out.
pub fn to_text<B: AsRef<[u8]>>(pack: &Pack<B>, sources: bool) -> String {
    let doc = to_json(pack, sources);
    let mut out = format!(
        "generator {}\n",
        doc["generator"].as_str().unwrap_or_default()
    );
    let sections = [
        "objects",
        "meshes",
        "materials",
        "textures",
        "cameras",
        "terrain",
        "sky",
        "ocean",
        "clouds",
        "ambient",
    ];
    for section in sections {
        let Some(items) = doc.get(section).and_then(Value::as_array) else {
            continue;
        };
        out.push_str(&format!("{section} {}\n", items.len()));
        for (i, item) in items.iter().enumerate() {
            let Value::Object(map) = item else { continue };
            let scalars: Vec<String> = map
                .iter()
                .filter(|(k, v)| {
                    !v.is_null()
                        && !matches!(k.as_str(), "submeshes" | "lights" | "world_from_object")
                        || (k.as_str() == "submeshes" && v.is_number())
                })
                .map(|(k, v)| format!("{k}={}", text_value(v)))
                .collect();
            out.push_str(&format!("  {section}[{i}] {}\n", scalars.join(" ")));
            for list in ["submeshes", "lights"] {
                for (j, sub) in map
                    .get(list)
                    .and_then(Value::as_array)
                    .into_iter()
                    .flatten()
                    .enumerate()
                {
                    out.push_str(&format!("    {list}[{j}] {}\n", text_value(sub)));
                }
            }
        }
    }
    out
}
