//! What a pack asks the GPU for, from the manifest alone (the figures the stats overlay shows).

use formats::pack::Pack;

/// What a pack asks the GPU for: the figures the stats overlay will show.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SceneStats {
    pub objects: usize,
    /// Draw calls: one per drawn sub-mesh instance.
    pub draws: usize,
    pub triangles: u64,
    pub lights: usize,
    pub textures: usize,
    /// Bytes of vertex and index data.
    pub mesh_bytes: u64,
    /// Bytes of BC blocks, all mip levels.
    pub texture_bytes: u64,
}

/// The textures the frame samples: those of the materials that objects and the terrain draw with. The
/// sky's star faces are uploaded by the sky itself.
pub fn drawn_textures(m: &formats::pack::Manifest) -> std::collections::BTreeSet<u32> {
    let materials: std::collections::BTreeSet<u32> = m
        .objects
        .iter()
        .flat_map(|o| o.mesh.iter().flat_map(|i| i.materials.iter().copied()))
        .chain(m.terrain.iter().map(|t| t.material))
        .collect();
    materials
        .into_iter()
        .flat_map(|i| {
            let mat = &m.materials[i as usize];
            let channels = [mat.metallic, mat.roughness, mat.occlusion];
            [mat.base_color, mat.normal, mat.emissive]
                .into_iter()
                .flatten()
                .chain(channels.into_iter().flatten().map(|c| c.texture))
        })
        .collect()
}

impl SceneStats {
    pub fn of<B: AsRef<[u8]>>(pack: &Pack<B>) -> Self {
        let m = pack.manifest();
        let blob_len = |b: u32| m.blobs[b as usize].length;
        let mut stats = SceneStats {
            objects: m.objects.len(),
            ..Self::default()
        };
        let textures = drawn_textures(m);
        stats.textures = textures.len();
        for object in &m.objects {
            stats.lights += object.lights.len();
            if let Some(instance) = &object.mesh {
                let mesh = &m.meshes[instance.mesh as usize];
                stats.draws += mesh.submeshes.len();
                stats.triangles += mesh
                    .submeshes
                    .iter()
                    .map(|s| u64::from(s.index_count / 3))
                    .sum::<u64>();
            }
        }
        stats.mesh_bytes = m
            .meshes
            .iter()
            .map(|mesh| blob_len(mesh.vertex_blob) + blob_len(mesh.index_blob))
            .sum();
        stats.texture_bytes = textures
            .iter()
            .map(|&t| blob_len(m.textures[t as usize].blob))
            .sum();
        stats
    }
}

impl std::fmt::Display for SceneStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mib = |b: u64| b as f64 / (1024.0 * 1024.0);
        write!(
            f,
            "{} objects, {} draws, {} triangles, {} lights, {} textures; meshes {:.2} MiB, textures {:.2} MiB",
            self.objects,
            self.draws,
            self.triangles,
            self.lights,
            self.textures,
            mib(self.mesh_bytes),
            mib(self.texture_bytes)
        )
    }
}

#[cfg(test)]
mod tests {
    use formats::pack::{HeightMap, Manifest, Material, MeshInstance, Object, Sky, Terrain};

    /// The objects' and the terrain's material textures are uploaded here, the star faces (uploaded by
    /// the sky) are not.
    #[test]
    fn only_drawn_materials_textures_are_uploaded() {
        let material = |base_color| Material {
            base_color: Some(base_color),
            ..Material::default()
        };
        let manifest = Manifest {
            objects: vec![Object {
                name: "cube".into(),
                world_from_object: glam::Mat4::IDENTITY.to_cols_array(),
                mesh: Some(MeshInstance {
                    mesh: 0,
                    materials: vec![0],
                }),
                lights: Vec::new(),
                deferred: true,
            }],
            materials: vec![material(0), material(1), material(9)],
            terrain: Some(Terrain {
                name: "terrain".into(),
                height_map: HeightMap {
                    width: 2,
                    height: 2,
                    tile_size: 256,
                    tiles: vec![0],
                },
                material: 1,
                grass: false,
                spacing_m: 1.0,
                height_scale_m: 1.0,
                height_offset_m: 0.0,
                origin_m: [0.0; 2],
                lod: formats::pack::TerrainLod {
                    patch_quads: 16,
                    levels: Vec::new(),
                },
                normals: 0,
                layers: None,
                sand_top_m: None,
                snow_line_m: None,
            }),
            sky: Some(Sky {
                name: "sky".into(),
                skybox: Some([3, 4, 5, 6, 7, 8]),
                sun: None,
                time: None,
            }),
            ..Manifest::default()
        };
        assert_eq!(
            super::drawn_textures(&manifest)
                .into_iter()
                .collect::<Vec<_>>(),
            [0, 1]
        );
    }
}
