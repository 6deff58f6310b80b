use super::*;

/// A small but complete pack: one triangle mesh, one BC4 texture with its mip chain, one material and
/// one object with a light. Returns the file's bytes.
fn sample_pack() -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sample.pack");
    let mut writer = PackWriter::create(&path).unwrap();
    let vertices: Vec<Vertex> = (0..3)
        .map(|i| Vertex {
            position: [i as f32, (i * i) as f32, 0.0],
            normal: [0.0, 0.0, 1.0],
            tangent: [1.0, 0.0, 0.0, 1.0],
            uv: [i as f32 * 0.5, 0.0],
        })
        .collect();
    let vertex_blob = writer.add_blob(bytemuck::cast_slice(&vertices)).unwrap();
    let index_blob = writer
        .add_blob(bytemuck::cast_slice(&[0u16, 1, 2, 0]))
        .unwrap();
    // 8x4 texels: mips 8x4, 4x2, 2x1, 1x1 -> 2, 1, 1, 1 BC4 blocks.
    let format = TextureFormat::Bc4RUnorm;
    let mut texels = Vec::new();
    let mut mips = Vec::new();
    for (w, h) in [(8, 4), (4, 2), (2, 1), (1, 1)] {
        let length = format.level_bytes(w, h);
        mips.push(MipLevel {
            offset: texels.len() as u64,
            length,
        });
        texels.extend((0..length).map(|b| b as u8));
    }
    let texture_blob = writer.add_blob(&texels).unwrap();
    let terrain = sample_terrain(&mut writer);
    let clouds = sample_clouds(&mut writer);
    let manifest = Manifest {
        generator: "test".into(),
        objects: vec![Object {
            name: "tri".into(),
            world_from_object: [
                1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.,
            ],
            mesh: Some(MeshInstance {
                mesh: 0,
                materials: vec![0],
            }),
            lights: vec![Light {
                color: [1.0, 0.5, 0.25],
                kind: LightKind::Directional {
                    direction: [0.0, -1.0, 0.0],
                },
                cast_shadows: true,
            }],
            deferred: true,
        }],
        meshes: vec![Mesh {
            name: "tri".into(),
            vertex_blob,
            index_blob,
            index_format: IndexFormat::U16,
            submeshes: vec![SubMesh {
                base_vertex: 0,
                vertex_count: 3,
                first_index: 0,
                index_count: 3,
                aabb_min: [0.0; 3],
                aabb_max: [2.0, 4.0, 0.0],
            }],
            aabb_min: [0.0; 3],
            aabb_max: [2.0, 4.0, 0.0],
        }],
        materials: vec![Material {
            name: "m".into(),
            roughness: Some(TextureChannel {
                texture: 0,
                channel: 0,
            }),
            ..Material::default()
        }],
        textures: vec![Texture {
            name: "rough.png".into(),
            format,
            width: 8,
            height: 4,
            has_alpha: false,
            blob: texture_blob,
            mips,
        }],
        // One with its own time of day, so the round trip carries it.
        cameras: vec![Camera {
            sun: Some(crate::time_of_day::SunAngles {
                elevation_deg: -12.0,
                azimuth_deg: 80.0,
            }),
            time: Some(crate::time_of_day::SkyTime {
                hour: 20.5,
                day_of_year: 172.0,
                latitude_deg: 47.6,
            }),
            ..camera("sample")
        }],
        terrain: Some(terrain),
        sky: Some(Sky {
            name: "s".into(),
            skybox: None,
            sun: Some(crate::time_of_day::SunAngles {
                elevation_deg: 30.0,
                azimuth_deg: 200.0,
            }),
            time: None,
        }),
        ocean: Some(crate::ocean::Ocean::default()),
        clouds: Some(clouds),
        ambient: Some([1.0, 2.0, 3.0]),
        blobs: Vec::new(),
    };
    writer.finish(manifest).unwrap();
    std::fs::read(&path).unwrap()
}

/// A 17x5 terrain in tiles of 16 samples (a 16x5 tile and a 1x5 one), one LOD level of one node, and
/// its normals' mip chain (17x5, 8x2, 4x1, 2x1, 1x1); its blobs are added after the others.
fn sample_terrain(writer: &mut PackWriter) -> Terrain {
    let samples = |w: usize, h: usize| -> Vec<u8> {
        (0..w * h)
            .flat_map(|i| (i as u16 * 7).to_le_bytes())
            .collect()
    };
    let tiles = vec![
        writer.add_blob(&samples(16, 5)).unwrap(),
        writer.add_blob(&samples(1, 5)).unwrap(),
    ];
    let node: Vec<u8> = [0.0f32, 0.6, 0.01, 0.0]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let lod_blob = writer.add_blob(&node).unwrap();
    let normals = writer.add_blob(&[0u8; (85 + 16 + 4 + 2 + 1) * 2]).unwrap();
    Terrain {
        name: "t".into(),
        height_map: HeightMap {
            width: 17,
            height: 5,
            tile_size: 16,
            tiles,
        },
        material: 0,
        grass: true,
        spacing_m: 2.0,
        height_scale_m: 0.001,
        height_offset_m: -1.0,
        origin_m: [-16.0, -4.0],
        lod: TerrainLod {
            patch_quads: 16,
            levels: vec![LodLevel {
                nodes_x: 1,
                nodes_z: 1,
                blob: lod_blob,
            }],
        },
        normals,
        layers: None,
        sand_top_m: None,
        snow_line_m: None,
    }
}

/// A cloud layer with the smallest noise (a 4^3 shape volume, an 8^3 detail volume and a 4^2 weather
/// map), each texel its index; its blobs are added after the terrain's.
fn sample_clouds(writer: &mut PackWriter) -> CloudLayer {
    let settings = crate::clouds::Clouds {
        shape_size: 4,
        detail_size: 8,
        weather_size: 4,
        ..crate::clouds::Clouds::default()
    };
    let [shape, detail, weather] = settings.noise_bytes().map(|len| {
        writer
            .add_blob(&(0..len).map(|i| i as u8).collect::<Vec<_>>())
            .unwrap()
    });
    CloudLayer {
        settings,
        shape,
        detail,
        weather,
    }
}

/// Rewrites the manifest of a valid pack (keeping a correct hash) to reach the semantic checks.
fn with_manifest(bytes: &[u8], edit: impl FnOnce(&mut Manifest)) -> Vec<u8> {
    let mut manifest = Pack::from_bytes(bytes).unwrap().manifest().clone();
    edit(&mut manifest);
    let encoded = rmp_serde::to_vec_named(&manifest).unwrap();
    let mut header: Header = bytemuck::pod_read_unaligned(&bytes[..HEADER_SIZE]);
    let mut out = bytes[..header.manifest_offset as usize].to_vec();
    out.extend_from_slice(&encoded);
    header.manifest_len = encoded.len() as u64;
    header.total_len = out.len() as u64;
    header.manifest_hash = short_hash(&encoded);
    out[..HEADER_SIZE].copy_from_slice(bytemuck::bytes_of(&header));
    out
}

#[test]
fn round_trip_keeps_manifest_and_blobs() {
    let bytes = sample_pack();
    let pack = Pack::from_bytes(bytes.as_slice()).unwrap();
    pack.verify_contents().unwrap();
    let m = pack.manifest();
    assert_eq!(
        m.blobs.len(),
        3 + 4 + 3,
        "mesh, texture, terrain and cloud blobs"
    );
    assert!(m.blobs.iter().all(|b| b.offset % BLOB_ALIGN == 0));
    let mesh = &m.meshes[0];
    assert_eq!(pack.indices_u32(mesh).unwrap(), vec![0, 1, 2, 0]);
    let vertices = pack.vertices(mesh).unwrap();
    assert_eq!(vertices[2].position, [2.0, 4.0, 0.0]);
    assert_eq!(pack.mip(&m.textures[0], 0).unwrap().len(), 16);
    assert_eq!(
        pack.mip(&m.textures[0], 3).unwrap(),
        &[0, 1, 2, 3, 4, 5, 6, 7]
    );
    assert!(pack.mip(&m.textures[0], 4).is_err());
    assert_eq!(m.ocean, Some(crate::ocean::Ocean::default()));
    let clouds = m.clouds.as_ref().unwrap();
    assert_eq!((clouds.settings.shape_size, clouds.settings.seed), (4, 1));
    let noise = pack.cloud_noise(clouds).unwrap();
    assert_eq!(
        (noise.shape.len(), noise.detail.len(), noise.weather.len()),
        (64, 512, 32)
    );
    assert_eq!(
        (noise.shape[63], noise.detail[300], noise.weather[31]),
        (63, 44, 31)
    );
    let terrain = m.terrain.as_ref().unwrap();
    let samples = pack.height_samples(terrain).unwrap();
    // Sample (16, 2) is the third of the narrow tile; (3, 1) the 20th of the wide one.
    assert_eq!((samples[2 * 17 + 16], samples[17 + 3]), (2 * 7, 19 * 7));
    assert_eq!(
        pack.lod_nodes(&terrain.lod.levels[0]).unwrap(),
        [[0.0, 0.6, 0.01, 0.0]]
    );
}

#[test]
fn writer_replaces_the_target_only_on_finish() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.pack");
    std::fs::write(&path, b"previous").unwrap();
    let mut writer = PackWriter::create(&path).unwrap();
    writer.add_blob(&[1, 2, 3]).unwrap();
    drop(writer); // an abandoned bake
    assert_eq!(std::fs::read(&path).unwrap(), b"previous");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "the temporary file is removed"
    );
}

#[test]
fn every_truncation_is_an_error() {
    let bytes = sample_pack();
    for len in (0..bytes.len()).step_by(3).chain([bytes.len() - 1]) {
        assert!(
            Pack::from_bytes(&bytes[..len]).is_err(),
            "truncated to {len} bytes was accepted"
        );
    }
}

/// A small xorshift generator: the corruption test must be reproducible.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

#[test]
fn random_byte_flips_never_panic() {
    let bytes = sample_pack();
    let header: Header = bytemuck::pod_read_unaligned(&bytes[..HEADER_SIZE]);
    let manifest_start = header.manifest_offset as usize;
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut rejected, mut accepted) = (0, 0);
    for round in 0..3000 {
        let mut corrupt = bytes.clone();
        for _ in 0..1 + rng.next() % 4 {
            // Aim a third of the flips at the header and the manifest, where structure lives.
            let at = match round % 3 {
                0 => (rng.next() % HEADER_SIZE as u64) as usize,
                1 => manifest_start + (rng.next() as usize % (bytes.len() - manifest_start)),
                _ => (rng.next() as usize) % bytes.len(),
            };
            corrupt[at] ^= 1 << (rng.next() % 8);
        }
        match Pack::from_bytes(corrupt.as_slice()) {
            Err(_) => rejected += 1,
            Ok(pack) => {
                accepted += 1;
                // Whatever was accepted must be safe to use.
                let _ = pack.verify_contents();
                for mesh in &pack.manifest().meshes {
                    let _ = pack.vertices(mesh);
                    let _ = pack.indices_u32(mesh);
                }
                for texture in &pack.manifest().textures {
                    for level in 0..texture.mips.len() {
                        pack.mip(texture, level).unwrap();
                    }
                }
                if let Some(clouds) = &pack.manifest().clouds {
                    pack.cloud_noise(clouds).unwrap();
                }
                if let Some(terrain) = &pack.manifest().terrain {
                    pack.height_samples(terrain).unwrap();
                    for level in &terrain.lod.levels {
                        pack.lod_nodes(level).unwrap();
                    }
                }
            }
        }
    }
    // Header and manifest flips are always caught (magic, lengths, or the manifest hash).
    assert!(
        rejected >= 2000,
        "only {rejected} of 3000 corruptions rejected ({accepted} accepted)"
    );
}

#[test]
fn blob_corruption_is_caught_by_verify() {
    let mut bytes = sample_pack();
    let pack = Pack::from_bytes(bytes.as_slice()).unwrap();
    let at = pack.manifest().blobs[2].offset as usize + 5;
    bytes[at] ^= 0x40;
    let pack = Pack::from_bytes(bytes.as_slice()).unwrap();
    assert!(matches!(
        pack.verify_contents(),
        Err(PackError::BlobHash { blob: 2 })
    ));
}

fn camera(name: &str) -> Camera {
    Camera {
        name: name.into(),
        position: [0.0, 1.0, 2.0],
        yaw: 30.0,
        pitch: -10.0,
        fov_y: 45.0,
        sun: None,
        time: None,
        exposure_ev100: None,
    }
}

#[test]
fn semantic_errors_name_the_problem() {
    let bytes = sample_pack();
    type Edit = Box<dyn FnOnce(&mut Manifest)>;
    let cases: Vec<(Edit, &str)> = vec![
        (
            Box::new(|m| {
                m.materials[0].roughness = Some(TextureChannel {
                    texture: 0,
                    channel: 1,
                })
            }),
            "channel 1",
        ),
        (
            Box::new(|m| m.materials[0].base_color = Some(0)),
            "base colour texture has format",
        ),
        (
            Box::new(|m| m.meshes[0].submeshes[0].vertex_count = 4),
            "vertices up to 4",
        ),
        (
            Box::new(|m| m.meshes[0].submeshes[0].index_count = 6),
            "indices up to 6",
        ),
        (
            Box::new(|m| m.objects[0].mesh.as_mut().unwrap().materials[0] = 7),
            "material 7 does not exist",
        ),
        (
            Box::new(|m| {
                m.objects[0].mesh = Some(MeshInstance {
                    mesh: 3,
                    materials: vec![],
                })
            }),
            "mesh 3",
        ),
        (
            Box::new(|m| m.objects[0].mesh.as_mut().unwrap().materials.push(0)),
            "2 materials for 1 sub-meshes",
        ),
        (
            Box::new(|m| m.objects[0].world_from_object[3] = f32::NAN),
            "transform is not finite",
        ),
        (
            Box::new(|m| m.textures[0].mips.clear()),
            "0 mip levels, expected 1 to a full chain of 4",
        ),
        (
            Box::new(|m| m.textures[0].mips[1].offset = 1 << 40),
            "mip 1",
        ),
        (
            Box::new(|m| m.blobs[1].offset = m.blobs[0].offset),
            "overlapping",
        ),
        (
            Box::new(|m| m.blobs[2].length = 1 << 50),
            "outside the blob area",
        ),
        (
            Box::new(|m| {
                m.objects[0].lights[0].kind = LightKind::Directional {
                    direction: [0.0; 3],
                }
            }),
            "not unit length",
        ),
        (
            Box::new(|m| {
                m.cameras.push(Camera {
                    pitch: 91.0,
                    ..camera("a")
                })
            }),
            "pitch 91 is outside",
        ),
        (
            Box::new(|m| {
                m.cameras.push(Camera {
                    fov_y: 0.0,
                    ..camera("a")
                })
            }),
            "field of view 0 is outside",
        ),
        (
            Box::new(|m| {
                m.cameras.push(Camera {
                    position: [f32::INFINITY, 0.0, 0.0],
                    ..camera("a")
                })
            }),
            "position is not finite",
        ),
        (
            Box::new(|m| {
                m.cameras.push(Camera {
                    time: Some(crate::time_of_day::SkyTime {
                        hour: 25.0,
                        day_of_year: 1.0,
                        latitude_deg: 0.0,
                    }),
                    ..camera("a")
                })
            }),
            "camera 1 (a): time: hour 25 is outside",
        ),
        (
            Box::new(|m| m.cameras.extend([camera("a"), camera("a")])),
            "\"a\" is used twice",
        ),
        (
            Box::new(|m| m.terrain.as_mut().unwrap().height_map.width = 1),
            "terrain (t): a 1x5 height map (each side 2 to 65537 samples)",
        ),
        (
            Box::new(|m| m.terrain.as_mut().unwrap().height_map.width = 33),
            "terrain (t): 2 height tiles for a grid of 3x1",
        ),
        (
            Box::new(|m| m.terrain.as_mut().unwrap().height_map.tile_size = 24),
            "tile size 24 is not a power of two in [16, 65536]",
        ),
        (
            Box::new(|m| m.terrain.as_mut().unwrap().height_map.tiles.push(0)),
            "3 height tiles for a grid of 2x1",
        ),
        (
            Box::new(|m| {
                let tile = m.terrain.as_ref().unwrap().height_map.tiles[1];
                m.blobs[tile as usize].length -= 2;
            }),
            "height tile 1 (1x5 samples at 16, 0) is a blob of 8 bytes, expected 10",
        ),
        (
            Box::new(|m| m.terrain.as_mut().unwrap().height_map.tiles[0] = 99),
            "height tile 0: blob 99 does not exist",
        ),
        (
            Box::new(|m| m.terrain.as_mut().unwrap().lod.patch_quads = 12),
            "LOD patch of 12 quads is not a power of two in [2, 256]",
        ),
        (
            Box::new(|m| {
                m.terrain.as_mut().unwrap().layers = Some(crate::pack::GroundLayers {
                    albedo: [0; 4],
                    normal: [0, 0, 0, 7],
                })
            }),
            "terrain (t): ground layer texture 0 is",
        ),
        (
            Box::new(|m| m.terrain.as_mut().unwrap().snow_line_m = Some(f32::NAN)),
            "terrain (t): sand top and snow line is not finite",
        ),
        (
            Box::new(|m| {
                let lod = &mut m.terrain.as_mut().unwrap().lod;
                lod.levels.push(lod.levels[0].clone());
            }),
            "terrain (t): 2 LOD levels, expected 1 for a 17x5 map in patches of 16 quads",
        ),
        (
            Box::new(|m| m.terrain.as_mut().unwrap().lod.patch_quads = 4),
            "1 LOD levels, expected 3 for a 17x5 map in patches of 4 quads",
        ),
        (
            Box::new(|m| m.terrain.as_mut().unwrap().lod.levels[0].nodes_x = 2),
            "LOD level 0 has 2x1 nodes, expected 1x1",
        ),
        (
            Box::new(|m| {
                let blob = m.terrain.as_ref().unwrap().lod.levels[0].blob;
                m.blobs[blob as usize].length = 32;
            }),
            "LOD level 0 is a blob of 32 bytes, expected 16 (1x1 nodes)",
        ),
        (
            Box::new(|m| {
                let blob = m.terrain.as_ref().unwrap().normals;
                m.blobs[blob as usize].length -= 2;
            }),
            "normals are a blob of 214 bytes, expected 216",
        ),
        (
            Box::new(|m| m.terrain.as_mut().unwrap().spacing_m = 0.0),
            "spacing 0 m and height scale 0.001 m must be finite and > 0",
        ),
        (
            Box::new(|m| m.terrain.as_mut().unwrap().height_scale_m = f32::NAN),
            "height scale NaN m must be finite",
        ),
        (
            Box::new(|m| m.terrain.as_mut().unwrap().height_offset_m = f32::INFINITY),
            "height offset is not finite",
        ),
        (
            Box::new(|m| m.terrain.as_mut().unwrap().origin_m[1] = f64::NAN),
            "origin is not finite",
        ),
        (
            Box::new(|m| m.terrain.as_mut().unwrap().material = 5),
            "terrain (t): material 5 does not exist",
        ),
        (
            Box::new(|m| m.sky.as_mut().unwrap().skybox = Some([4, 0, 0, 0, 0, 0])),
            "skybox texture 4 does not exist",
        ),
        (
            Box::new(|m| m.sky.as_mut().unwrap().skybox = Some([0; 6])),
            "the skybox faces are not squares",
        ),
        (
            Box::new(|m| m.sky.as_mut().unwrap().sun.as_mut().unwrap().elevation_deg = f32::NAN),
            "sun: elevation NaN",
        ),
        (
            Box::new(|m| m.ocean.as_mut().unwrap().wind_speed_ms = -3.0),
            "ocean (ocean): windSpeed -3 is not within 0 to 60 m/s",
        ),
        (
            Box::new(|m| m.ocean.as_mut().unwrap().patch_sizes_m = vec![10.0, 20.0]),
            "patchSizes [10.0, 20.0] are not positive and decreasing",
        ),
        (
            Box::new(|m| m.clouds.as_mut().unwrap().settings.coverage = 2.0),
            "clouds (clouds): coverage 2 is not within 0 to 1",
        ),
        (
            Box::new(|m| {
                let settings = &mut m.clouds.as_mut().unwrap().settings;
                (settings.top_m, settings.shape_size) = (1000.0, 6);
            }),
            "clouds (clouds): top 1000 is not above bottom 1500; shapeSize 6 is not a power of two",
        ),
        (
            Box::new(|m| m.clouds.as_mut().unwrap().detail = 99),
            "clouds (clouds): detail volume: blob 99 does not exist",
        ),
        (
            Box::new(|m| {
                let blob = m.clouds.as_ref().unwrap().shape;
                m.blobs[blob as usize].length -= 1;
            }),
            "clouds (clouds): the shape volume is a blob of 63 bytes, expected 64 (4x4x4 R8Unorm texels)",
        ),
        (
            // Settings that ask for a larger volume than was baked.
            Box::new(|m| m.clouds.as_mut().unwrap().settings.detail_size = 16),
            "clouds (clouds): the detail volume is a blob of 512 bytes, expected 4096 (16x16x16 R8Unorm texels)",
        ),
        (
            Box::new(|m| {
                let clouds = m.clouds.as_mut().unwrap();
                clouds.weather = clouds.shape;
            }),
            "clouds (clouds): the weather map is a blob of 64 bytes, expected 32 (4x4 Rg8Unorm texels)",
        ),
    ];
    for (edit, expected) in cases {
        let corrupt = with_manifest(&bytes, edit);
        let error = Pack::from_bytes(corrupt.as_slice())
            .unwrap_err()
            .to_string();
        assert!(
            error.contains(expected),
            "expected {expected:?} in {error:?}"
        );
    }
}

#[test]
fn header_errors_are_specific() {
    let bytes = sample_pack();
    let mut wrong_version = bytes.clone();
    wrong_version[8] = 99;
    assert!(matches!(
        Pack::from_bytes(wrong_version.as_slice()),
        Err(PackError::Version { found: 99 })
    ));
    let mut extended = bytes.clone();
    extended.push(0);
    assert!(matches!(
        Pack::from_bytes(extended.as_slice()),
        Err(PackError::Length { .. })
    ));
    assert!(matches!(
        Pack::from_bytes(&b"PNG....."[..]),
        Err(PackError::NotAPack(_))
    ));
}
