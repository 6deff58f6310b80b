//! The scene file and object files: their components, transforms, meshes and materials.

use super::read::*;
use super::*;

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
        let is_deferred = top.or(cx, "isDeferred", boolean, true)?;
        let object = top.section(cx, "components", |cx, c| {
            Ok(ObjectFile {
                name,
                transform: c.section(cx, "Transform", transform)?.unwrap_or_default(),
                mesh: c.section(cx, "MeshFilter", mesh_filter)?.flatten(),
                renderer: c.section(cx, "MeshRenderer", mesh_renderer)?,
                point_light: c.section(cx, "PointLight", |cx, f| {
                    let color = light_colour(cx, f, false)?;
                    let cast_shadows = f.opt(cx, "castShadows", boolean)?;
                    Ok(PointLight {
                        color,
                        cast_shadows,
                    })
                })?,
                spot_light: c.section(cx, "SpotLight", |cx, f| {
                    Ok(SpotLight {
                        color: light_colour(cx, f, false)?,
                        direction: f.req(cx, "direction", vec3)?,
                        cut_off: f.opt(cx, "cutOff", number)?,
                        outer_cut_off: f.opt(cx, "outerCutOff", number)?,
                        cast_shadows: f.opt(cx, "castShadows", boolean)?,
                    })
                })?,
                direction_light: c.section(cx, "DirectionLight", |cx, f| {
                    let color = light_colour(cx, f, true)?;
                    let direction = f.req(cx, "direction", vec3)?;
                    let cast_shadows = f.opt(cx, "castShadows", boolean)?;
                    Ok(DirectionLight {
                        color,
                        direction,
                        cast_shadows,
                    })
                })?,
                camera: c.section(cx, "Camera", |cx, f| {
                    let field_of_view = f.or(cx, "fieldOfView", number, DEFAULT_FIELD_OF_VIEW)?;
                    if !(field_of_view > 0.0 && field_of_view < 180.0) {
                        return Err(cx.invalid(
                            "components.Camera.fieldOfView",
                            format!("{field_of_view} is outside (0, 180) degrees"),
                        ));
                    }
                    let sun = super::environment::time_of_day(cx, f)?;
                    let exposure_ev100 = f.opt(cx, "exposure", number)?;
                    let (lo, hi) = EXPOSURE_RANGE_EV100;
                    if let Some(ev) = exposure_ev100.filter(|ev| !(lo..=hi).contains(ev)) {
                        return Err(cx.invalid(
                            "components.Camera.exposure",
                            format!("EV100 {ev} is outside [{lo}, {hi}]"),
                        ));
                    }
                    Ok(CameraComponent {
                        field_of_view,
                        sun,
                        exposure_ev100,
                    })
                })?,
                is_deferred,
            })
        })?;
        object.ok_or_else(|| cx.missing("components"))
    })
}

/// A light's `color`, refused where it cannot render sanely (`crate::limits`, in lux or candela).
fn light_colour(cx: &mut Ctx, f: &mut Fields, directional: bool) -> Result<[f32; 3]> {
    let colour = f.req(cx, "color", vec3)?;
    match crate::limits::light_colour_problem(colour, directional) {
        Some(problem) => Err(cx.invalid(&format!("{}.color", f.path), problem)),
        None => Ok(colour),
    }
}

pub(super) fn transform(cx: &mut Ctx, f: &mut Fields) -> Result<Transform> {
    let d = Transform::default();
    let transform = Transform {
        position: f.or(cx, "position", vec3, d.position)?,
        rotation_deg: f.or(cx, "rotation", vec3, d.rotation_deg)?,
        scale: f.or(cx, "scale", vec3, d.scale)?,
    };
    let position = transform.position.map(f64::from);
    if let Some(problem) = crate::limits::position_problem(position) {
        return Err(cx.invalid(&format!("{}.position", f.path), problem));
    }
    if let Some(problem) = crate::limits::scale_problem(transform.scale) {
        return Err(cx.invalid(&format!("{}.scale", f.path), problem));
    }
    Ok(transform)
}

pub(super) fn mesh_filter(cx: &mut Ctx, f: &mut Fields) -> Result<Option<MeshSource>> {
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

pub(super) fn mesh_renderer(cx: &mut Ctx, f: &mut Fields) -> Result<MeshRenderer> {
    let material = f.section(cx, "material", |cx, m| {
        let textures = m.section(cx, "textures", texture_map)?.unwrap_or_default();
        Ok((textures, m.or(cx, "hasSubSurface", boolean, false)?))
    })?;
    let (textures, has_subsurface) = material.unwrap_or_default();
    Ok(MeshRenderer {
        textures,
        shader: f.opt(cx, "shader", string)?,
        drawmode: f.opt(cx, "drawmode", string)?,
        has_subsurface,
    })
}

pub(super) fn texture_map(cx: &mut Ctx, f: &mut Fields) -> Result<BTreeMap<TextureSlot, String>> {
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

pub(super) fn shape(cx: &mut Ctx, key: &str, v: &Json) -> Result<Shape> {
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
