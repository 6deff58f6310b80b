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

/// A test box for one bounce of light: a white floor, a red wall standing on it, and a sun low over the
/// floor shining on the wall's face. The floor in front of the wall receives the wall's red light; how
/// much, a view factor says ([`WallBox::wall_view_factor`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallBox {
    /// Half the floor's side, metres (the floor is centred on the origin, at y = 0).
    pub floor_half_size: f32,
    /// Where the wall's lit face stands: the plane x = `wall_x`.
    pub wall_x: f32,
    /// Half the wall's width along z (centred on z = 0) and its height, metres.
    pub wall_half_width: f32,
    pub wall_height: f32,
    pub floor_albedo: [f32; 3],
    pub wall_albedo: [f32; 3],
    /// The sun's elevation over the floor, degrees; it shines along +x (onto the wall's face).
    pub sun_elevation_deg: f32,
    /// A grey panel standing on the floor between the wall and the camera's side of the floor
    /// ([`WallBox::OCCLUDER`]): it hides part of the wall from the floor behind it and shades the wall's
    /// foot, which a bounce without visibility does not see.
    pub occluder: bool,
}

impl Default for WallBox {
    fn default() -> Self {
        WallBox {
            floor_half_size: 6.0,
            wall_x: 2.0,
            wall_half_width: 3.0,
            wall_height: 3.0,
            floor_albedo: [0.8, 0.8, 0.8],
            wall_albedo: [0.8, 0.05, 0.05],
            sun_elevation_deg: 40.0,
            occluder: false,
        }
    }
}

impl WallBox {
    /// Unit vector toward the sun.
    pub fn to_sun(&self) -> Vec3 {
        let e = self.sun_elevation_deg.to_radians();
        Vec3::new(-e.cos(), e.sin(), 0.0)
    }

    /// The occluder: its distance in front of the wall's face, height, half width along z, half
    /// thickness (metres) and albedo.
    pub const OCCLUDER: (f32, f32, f32, f32, [f32; 3]) = (1.0, 1.2, 1.0, 0.05, [0.5, 0.5, 0.5]);

    /// Writes the box's pack to `path`: its [`WallBox::items`] and a casting directional light of
    /// colour white.
    pub fn write(&self, path: &Path) -> anyhow::Result<()> {
        let sun = Light {
            color: [1.0; 3],
            kind: pack::LightKind::Directional {
                direction: (-self.to_sun()).to_array(),
            },
            cast_shadows: true,
        };
        write(path, &self.items(), &[(Vec3::ZERO, sun)], None)
    }

    /// The floor, the wall (10 cm thick) and, with [`WallBox::occluder`], the panel.
    pub fn items(&self) -> Vec<Item> {
        let material = |[r, g, b]: [f32; 3]| Material {
            base_color_factor: [r, g, b, 1.0],
            metallic_factor: 0.0,
            roughness_factor: 1.0,
            ..Material::default()
        };
        let half_thickness = 0.05;
        let items = [
            Item::new(
                Shape::Plane,
                Mat4::from_scale(Vec3::new(self.floor_half_size, 1.0, self.floor_half_size)),
                material(self.floor_albedo),
            ),
            Item::new(
                Shape::Cube,
                Mat4::from_translation(Vec3::new(
                    self.wall_x + half_thickness,
                    0.5 * self.wall_height,
                    0.0,
                )) * Mat4::from_scale(Vec3::new(
                    half_thickness,
                    0.5 * self.wall_height,
                    self.wall_half_width,
                )),
                material(self.wall_albedo),
            ),
        ];
        let (distance, height, half_width, half_thickness, albedo) = Self::OCCLUDER;
        let occluder = Item::new(
            Shape::Cube,
            Mat4::from_translation(Vec3::new(
                self.wall_x - distance - half_thickness,
                0.5 * height,
                0.0,
            )) * Mat4::from_scale(Vec3::new(half_thickness, 0.5 * height, half_width)),
            material(albedo),
        );
        let mut items = items.to_vec();
        items.extend(self.occluder.then_some(occluder));
        items
    }

    /// The share of the light leaving the floor point `distance` metres in front of the wall (on
    /// z = `z`) that the wall's face intercepts, which is also the share of the wall's radiosity the point
    /// receives: a differential area facing up toward a rectangle standing perpendicular to it
    /// (Hottel's crossed form, summed over the rectangle's parts on either side of the point).
    pub fn wall_view_factor(&self, distance: f64, z: f64) -> f64 {
        let (h, s) = (f64::from(self.wall_height), distance.max(1e-9));
        // A rectangle of width `w` beginning straight in front of the point.
        let part = |w: f64| {
            let rim = (s * s + h * h).sqrt();
            ((w / s).atan() - s / rim * (w / rim).atan()) / std::f64::consts::TAU
        };
        let half = f64::from(self.wall_half_width);
        part(half - z) + part(half + z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wall_view_factor_is_the_integral_over_the_wall() {
        let b = WallBox::default();
        for (s, z) in [(0.1, 0.0), (0.5, 0.0), (1.0, 1.0), (3.0, -2.0)] {
            // cos(theta_floor) cos(theta_wall) / (pi d^2) over the face, midpoint rule.
            let (nz, ny) = (600, 300);
            let (dz, dy) = (
                2.0 * f64::from(b.wall_half_width) / nz as f64,
                f64::from(b.wall_height) / ny as f64,
            );
            let mut sum = 0.0;
            for i in 0..nz {
                for j in 0..ny {
                    let wz = -f64::from(b.wall_half_width) + (i as f64 + 0.5) * dz - z;
                    let wy = (j as f64 + 0.5) * dy;
                    let d2 = s * s + wz * wz + wy * wy;
                    sum +=
                        (wy / d2.sqrt()) * (s / d2.sqrt()) / (std::f64::consts::PI * d2) * dz * dy;
                }
            }
            let f = b.wall_view_factor(s, z);
            assert!((f - sum).abs() < 2e-3, "{s} {z}: {f} against {sum}");
        }
        // At the foot of the wall it fills a quarter of the sphere above the point: half the light.
        assert!((b.wall_view_factor(1e-6, 0.0) - 0.5).abs() < 1e-3);
    }
}
