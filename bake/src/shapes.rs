//! Packs of procedural shapes written straight from code, without a scene folder: the renderer's tests
//! and the report's experiments build their scenes with these.

use std::path::Path;

use formats::clouds::Clouds;
use formats::ocean::Ocean;
use formats::pack::{
    self, CloudLayer, Light, Manifest, Material, Mesh, MeshInstance, Object, PackWriter, Vertex,
};
use formats::scene::Shape;
use glam::{Mat4, Vec3};

/// An object of a shapes pack: a procedural shape with a material.
#[derive(Clone, Debug)]
pub struct Item {
    pub shape: Shape,
    pub world_from_object: Mat4,
    pub material: Material,
    /// Drawn by the deferred path (false: forward).
    pub deferred: bool,
}

impl Item {
    /// A deferred object.
    pub fn new(shape: Shape, world_from_object: Mat4, material: Material) -> Self {
        Item {
            shape,
            world_from_object,
            material,
            deferred: true,
        }
    }
}

/// What a shapes pack holds besides its objects: the sky, the ocean and the cloud layer, each when given.
#[derive(Clone, Debug, Default)]
pub struct Environment {
    pub sky: Option<pack::Sky>,
    pub ocean: Option<Ocean>,
    /// Its noise is baked when the pack is written (see [`crate::clouds`]).
    pub clouds: Option<Clouds>,
}

/// Writes a pack of `items` and `lights` (each light at a world position) with `sky` to `path`.
pub fn write(
    path: &Path,
    items: &[Item],
    lights: &[(Vec3, Light)],
    sky: Option<pack::Sky>,
) -> anyhow::Result<()> {
    let environment = Environment {
        sky,
        ..Environment::default()
    };
    write_with(path, items, lights, &environment)
}

/// [`write`] with the scene's ocean.
pub fn write_with_ocean(
    path: &Path,
    items: &[Item],
    lights: &[(Vec3, Light)],
    sky: Option<pack::Sky>,
    ocean: Option<Ocean>,
) -> anyhow::Result<()> {
    let environment = Environment {
        sky,
        ocean,
        ..Environment::default()
    };
    write_with(path, items, lights, &environment)
}

/// Writes a pack of `items` and `lights` (each light at a world position) in `environment` to `path`,
/// baking the cloud layer's noise when it has one.
pub fn write_with(
    path: &Path,
    items: &[Item],
    lights: &[(Vec3, Light)],
    environment: &Environment,
) -> anyhow::Result<()> {
    if let Some(clouds) = &environment.clouds {
        let problems = clouds.problems();
        anyhow::ensure!(
            problems.is_empty(),
            "clouds ({}): {}",
            clouds.name,
            problems.join("; ")
        );
    }
    let mut writer = PackWriter::create(path)?;
    let mut manifest = Manifest {
        generator: "bake::shapes".into(),
        ..Manifest::default()
    };
    for (i, item) in items.iter().enumerate() {
        let primitive = crate::mesh::shapes::primitive(item.shape)
            .ok_or_else(|| anyhow::anyhow!("{:?} has no triangles", item.shape))?;
        let built = crate::mesh::build(vec![primitive]).map_err(anyhow::Error::msg)?;
        let sub = &built[0];
        let vertex_blob = writer.add_blob(bytemuck::cast_slice::<Vertex, u8>(&sub.vertices))?;
        let index_blob = writer.add_blob(bytemuck::cast_slice(&sub.indices))?;
        let (lo, hi) = sub
            .vertices
            .iter()
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v.position.into()), hi.max(v.position.into()))
            });
        manifest.meshes.push(Mesh {
            name: format!("mesh{i}"),
            vertex_blob,
            index_blob,
            index_format: pack::IndexFormat::U32,
            submeshes: vec![pack::SubMesh {
                base_vertex: 0,
                vertex_count: sub.vertices.len() as u32,
                first_index: 0,
                index_count: sub.indices.len() as u32,
                aabb_min: lo.into(),
                aabb_max: hi.into(),
            }],
            aabb_min: lo.into(),
            aabb_max: hi.into(),
        });
        manifest.materials.push(Material {
            name: format!("material{i}"),
            ..item.material.clone()
        });
        manifest.objects.push(Object {
            name: format!("item{i}"),
            world_from_object: item.world_from_object.to_cols_array(),
            mesh: Some(MeshInstance {
                mesh: i as u32,
                materials: vec![i as u32],
            }),
            lights: Vec::new(),
            deferred: item.deferred,
        });
    }
    for (i, (position, light)) in lights.iter().enumerate() {
        manifest.objects.push(Object {
            name: format!("light{i}"),
            world_from_object: Mat4::from_translation(*position).to_cols_array(),
            mesh: None,
            lights: vec![light.clone()],
            deferred: false,
        });
    }
    manifest.sky = environment.sky.clone();
    manifest.ocean = environment.ocean.clone();
    if let Some(settings) = &environment.clouds {
        let noise = crate::clouds::bake_noise(settings);
        manifest.clouds = Some(CloudLayer {
            settings: settings.clone(),
            shape: writer.add_blob(&noise.shape)?,
            detail: writer.add_blob(&noise.detail)?,
            weather: writer.add_blob(&noise.weather)?,
        });
    }
    writer.finish(manifest)?;
    Ok(())
}
