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

impl SceneStats {
    pub fn of<B: AsRef<[u8]>>(pack: &Pack<B>) -> Self {
        let m = pack.manifest();
        let blob_len = |b: u32| m.blobs[b as usize].length;
        let mut stats = SceneStats {
            objects: m.objects.len(),
            textures: m.textures.len(),
            ..Self::default()
        };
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
        stats.texture_bytes = m.textures.iter().map(|t| blob_len(t.blob)).sum();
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
