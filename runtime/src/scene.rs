//! The scene on the GPU: meshes, BC textures and materials uploaded straight from slices of the pack's
//! mapping (no decode, no intermediate copy of blob data), the draw lists, and the lights in physical
//! units. Only what the pack holds is created. Without a GPU budget everything drawn is uploaded here at
//! start; with one, nothing is, and [`crate::residency`] uploads and evicts meshes and texture levels as
//! the view needs them (through [`GpuScene::upload_mesh`], [`GpuScene::set_texture_levels`] and
//! [`GpuScene::rebuild_materials`]).

use formats::pack::{self, LightKind, Pack, TextureFormat};
use glam::{DVec3, Mat3, Mat4, Vec3};

use crate::frame_data;
use crate::shaders;

/// Bytes handed to the GPU, for the upload-without-copy check and the stats overlay: every write since
/// the start (with a budget, streaming writes levels and meshes again as they come back).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct UploadStats {
    /// Vertex and index bytes written to buffers.
    pub mesh_bytes: u64,
    /// BC bytes written to textures, every level written.
    pub texture_bytes: u64,
}

/// A mesh's vertex and index buffers, while it is resident.
pub struct MeshBuffers {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
}

pub struct GpuMesh {
    /// `None` while the mesh is not resident (under a budget): its draws are skipped.
    pub buffers: Option<MeshBuffers>,
    pub index_format: wgpu::IndexFormat,
    pub submeshes: Vec<pack::SubMesh>,
}

/// One sub-mesh of one object with one material.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Draw {
    pub object: u32,
    pub mesh: u32,
    pub submesh: u32,
    pub material: u32,
}

/// A directional light in physical units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Directional {
    /// Unit, world space, towards the light.
    pub to_light: Vec3,
    /// Lux per RGB channel.
    pub illuminance: Vec3,
    pub cast_shadows: bool,
}

/// A point or spot light in physical units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Local {
    /// Metres, world space.
    pub position: DVec3,
    /// Candela per RGB channel.
    pub intensity: Vec3,
    /// Metres.
    pub range: f32,
    /// Spot: unit direction the light travels, cos(outer), cos(inner).
    pub spot: Option<(Vec3, f32, f32)>,
    pub cast_shadows: bool,
}

pub struct GpuScene {
    pub meshes: Vec<GpuMesh>,
    /// By pack texture index; `None` for textures nothing draws (and, under a budget, not resident).
    pub textures: Vec<Option<wgpu::Texture>>,
    /// By pack texture index: the pack level that is `textures[i]`'s level 0 (coarser levels follow).
    pub texture_levels: Vec<Option<u32>>,
    pub material_layout: wgpu::BindGroupLayout,
    /// By pack material. A texture that is not resident is bound as the placeholder and its flag
    /// cleared, so the material shades with its factor alone.
    pub materials: Vec<wgpu::BindGroup>,
    material_uniforms: Vec<wgpu::Buffer>,
    sampler: wgpu::Sampler,
    placeholder: wgpu::TextureView,
    /// By pack material: how it blends (shadow casters skip `Blend` and cut `Mask`).
    pub alpha_modes: Vec<pack::AlphaMode>,
    pub deferred_draws: Vec<Draw>,
    pub forward_draws: Vec<Draw>,
    /// World from object, per pack object, in f64 so camera-relative matrices stay exact far away.
    pub objects: Vec<glam::DMat4>,
    pub directional: Vec<Directional>,
    pub local: Vec<Local>,
    pub stats: UploadStats,
    pub warnings: Vec<String>,
}

fn wgpu_format(format: TextureFormat) -> wgpu::TextureFormat {
    match format {
        TextureFormat::Bc7RgbaUnormSrgb => wgpu::TextureFormat::Bc7RgbaUnormSrgb,
        TextureFormat::Bc1RgbaUnormSrgb => wgpu::TextureFormat::Bc1RgbaUnormSrgb,
        TextureFormat::Bc3RgbaUnormSrgb => wgpu::TextureFormat::Bc3RgbaUnormSrgb,
        TextureFormat::Bc7RgbaUnorm => wgpu::TextureFormat::Bc7RgbaUnorm,
        TextureFormat::Bc5RgUnorm => wgpu::TextureFormat::Bc5RgUnorm,
        TextureFormat::Bc4RUnorm => wgpu::TextureFormat::Bc4RUnorm,
    }
}

/// `texture`'s levels from `first` on, as a texture whose level 0 is pack level `first`.
fn upload_texture<B: AsRef<[u8]>>(
    gpu: &crate::Gpu,
    pack: &Pack<B>,
    texture: &pack::Texture,
    first: u32,
    stats: &mut UploadStats,
) -> Result<wgpu::Texture, pack::PackError> {
    let gpu_texture = bc_texture_from(gpu, texture, &texture.name, 1, first);
    write_levels(gpu, pack, texture, &gpu_texture, 0, first, stats)?;
    Ok(gpu_texture)
}

/// A sampled BC texture shaped like `texture`, with `layers` array layers (6 for a cube).
pub(crate) fn bc_texture(
    gpu: &crate::Gpu,
    texture: &pack::Texture,
    label: &str,
    layers: u32,
) -> wgpu::Texture {
    bc_texture_from(gpu, texture, label, layers, 0)
}

/// [`bc_texture`] holding `texture`'s levels from `first` on (its level 0 is pack level `first`).
fn bc_texture_from(
    gpu: &crate::Gpu,
    texture: &pack::Texture,
    label: &str,
    layers: u32,
    first: u32,
) -> wgpu::Texture {
    gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: (texture.width >> first).max(1),
            height: (texture.height >> first).max(1),
            depth_or_array_layers: layers,
        },
        mip_level_count: texture.mips.len() as u32 - first,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu_format(texture.format),
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    })
}

/// Writes every mip level of pack `texture` into array layer `layer` of `target`, straight from the
/// mapping.
pub(crate) fn write_mips<B: AsRef<[u8]>>(
    gpu: &crate::Gpu,
    pack: &Pack<B>,
    texture: &pack::Texture,
    target: &wgpu::Texture,
    layer: u32,
    stats: &mut UploadStats,
) -> Result<(), pack::PackError> {
    write_levels(gpu, pack, texture, target, layer, 0, stats)
}

/// [`write_mips`] of pack levels `first..` into `target`'s levels `0..`.
fn write_levels<B: AsRef<[u8]>>(
    gpu: &crate::Gpu,
    pack: &Pack<B>,
    texture: &pack::Texture,
    target: &wgpu::Texture,
    layer: u32,
    first: u32,
    stats: &mut UploadStats,
) -> Result<(), pack::PackError> {
    for level in first as usize..texture.mips.len() {
        let blocks = pack.mip(texture, level)?;
        let (w, h) = (
            (texture.width >> level).max(1),
            (texture.height >> level).max(1),
        );
        let (blocks_x, blocks_y) = (w.div_ceil(4), h.div_ceil(4));
        gpu.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: target,
                mip_level: level as u32 - first,
                origin: wgpu::Origin3d {
                    x: 0,
                    y: 0,
                    z: layer,
                },
                aspect: wgpu::TextureAspect::All,
            },
            blocks,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(blocks_x * texture.format.block_bytes() as u32),
                rows_per_image: Some(blocks_y),
            },
            // Compressed copies cover whole blocks: the physical size of the level.
            wgpu::Extent3d {
                width: blocks_x * 4,
                height: blocks_y * 4,
                depth_or_array_layers: 1,
            },
        );
        stats.texture_bytes += blocks.len() as u64;
    }
    Ok(())
}

fn upload_buffer(
    gpu: &crate::Gpu,
    label: &str,
    bytes: &[u8],
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes.len().max(4) as u64,
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    gpu.queue.write_buffer(&buffer, 0, bytes);
    buffer
}

/// A 1x1 white texture bound where a material has no texture (its flag tells the shader to ignore it).
fn placeholder_texture(gpu: &crate::Gpu) -> wgpu::Texture {
    let texture = crate::gpu::texture_2d(
        &gpu.device,
        "scene.placeholder_texture",
        (1, 1),
        wgpu::TextureFormat::Rgba8Unorm,
        wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
    );
    gpu.queue.write_texture(
        texture.as_image_copy(),
        &[255; 4],
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(4),
            rows_per_image: Some(1),
        },
        wgpu::Extent3d {
            width: 1,
            height: 1,
            depth_or_array_layers: 1,
        },
    );
    texture
}

fn material_data(m: &pack::Material) -> frame_data::Material {
    use frame_data::*;
    let mut flags = 0;
    let mut set = |present: bool, flag: u32| {
        if present {
            flags |= flag;
        }
    };
    set(m.base_color.is_some(), MATERIAL_HAS_BASE_COLOR);
    set(m.normal.is_some(), MATERIAL_HAS_NORMAL);
    set(m.metallic.is_some(), MATERIAL_HAS_METALLIC);
    set(m.roughness.is_some(), MATERIAL_HAS_ROUGHNESS);
    set(m.occlusion.is_some(), MATERIAL_HAS_OCCLUSION);
    set(m.emissive.is_some(), MATERIAL_HAS_EMISSIVE);
    let channel = |c: Option<pack::TextureChannel>| c.map_or(0, |c| u32::from(c.channel));
    frame_data::Material {
        base_color_factor: m.base_color_factor,
        emissive_factor: [
            m.emissive_factor[0],
            m.emissive_factor[1],
            m.emissive_factor[2],
            0.0,
        ],
        metallic_factor: m.metallic_factor,
        roughness_factor: m.roughness_factor,
        normal_scale: m.normal_scale,
        occlusion_strength: m.occlusion_strength,
        alpha_cutoff: match m.alpha_mode {
            pack::AlphaMode::Mask { cutoff } => cutoff,
            pack::AlphaMode::Opaque | pack::AlphaMode::Blend => 0.0,
        },
        flags,
        metallic_channel: channel(m.metallic),
        roughness_channel: channel(m.roughness),
        occlusion_channel: channel(m.occlusion),
        _pad: [0; 3],
    }
}

/// The flag of each of a material's texture slots ([`material_textures`]' order).
const SLOT_FLAGS: [u32; 6] = [
    frame_data::MATERIAL_HAS_BASE_COLOR,
    frame_data::MATERIAL_HAS_NORMAL,
    frame_data::MATERIAL_HAS_METALLIC,
    frame_data::MATERIAL_HAS_ROUGHNESS,
    frame_data::MATERIAL_HAS_OCCLUSION,
    frame_data::MATERIAL_HAS_EMISSIVE,
];

fn index_format(format: pack::IndexFormat) -> wgpu::IndexFormat {
    match format {
        pack::IndexFormat::U16 => wgpu::IndexFormat::Uint16,
        pack::IndexFormat::U32 => wgpu::IndexFormat::Uint32,
    }
}

/// Illuminance where a point or spot light's influence ends, lux (sets its range).
pub const LOCAL_LIGHT_CUTOFF_LUX: f32 = 0.05;

/// Distance where a light of `intensity` candela falls to [`LOCAL_LIGHT_CUTOFF_LUX`], metres.
pub fn local_light_range(intensity: f32) -> f32 {
    (intensity.max(0.0) / LOCAL_LIGHT_CUTOFF_LUX)
        .sqrt()
        .max(0.01)
}

/// What the scene's upload takes from the render settings
/// ([`crate::RenderSettings::scene_upload`]).
#[derive(Clone, Copy, Debug)]
pub struct Upload {
    /// A GPU budget streams the meshes and textures ([`crate::residency`]): none is uploaded at start.
    pub streamed: bool,
    /// Illuminance of a directional light of colour (1, 1, 1), lux.
    pub sun_illuminance: f32,
    /// Intensity of a point or spot light of colour (1, 1, 1), candela.
    pub local_light_intensity: f32,
}

impl GpuScene {
    /// The scene of `pack`: unless `upload.streamed`, every mesh and every drawn texture uploaded now;
    /// streamed, none yet (see [`crate::residency`]).
    pub fn upload<B: AsRef<[u8]>>(
        gpu: &crate::Gpu,
        pack: &Pack<B>,
        upload: Upload,
    ) -> Result<Self, pack::PackError> {
        let m = pack.manifest();
        let streamed = upload.streamed;
        let material_layout = shaders::MATERIAL.create(&gpu.device, wgpu::ShaderStages::FRAGMENT);
        let sampler = gpu.device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("scene.material_sampler"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            anisotropy_clamp: 8,
            ..Default::default()
        });
        let material_uniforms = m
            .materials
            .iter()
            .map(|material| {
                gpu.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(&format!("{}.uniform", material.name)),
                    size: std::mem::size_of::<frame_data::Material>() as u64,
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                })
            })
            .collect();
        let mut scene = GpuScene {
            meshes: m
                .meshes
                .iter()
                .map(|mesh| GpuMesh {
                    buffers: None,
                    index_format: index_format(mesh.index_format),
                    submeshes: mesh.submeshes.clone(),
                })
                .collect(),
            textures: m.textures.iter().map(|_| None).collect(),
            texture_levels: vec![None; m.textures.len()],
            material_layout,
            materials: Vec::with_capacity(m.materials.len()),
            material_uniforms,
            sampler,
            placeholder: placeholder_texture(gpu).create_view(&Default::default()),
            alpha_modes: m.materials.iter().map(|m| m.alpha_mode).collect(),
            deferred_draws: Vec::new(),
            forward_draws: Vec::new(),
            objects: Vec::with_capacity(m.objects.len()),
            directional: Vec::new(),
            local: Vec::new(),
            stats: UploadStats::default(),
            warnings: Vec::new(),
        };
        if !streamed {
            let mut stats = UploadStats::default();
            for mesh in 0..m.meshes.len() {
                scene.upload_mesh(gpu, pack, mesh, &mut stats)?;
            }
            for texture in crate::stats::drawn_textures(m) {
                scene.set_texture_levels(gpu, pack, texture, Some(0), &mut stats)?;
            }
            scene.stats = stats;
        }
        scene.materials = (0..m.materials.len())
            .map(|i| scene.material_group(gpu, &m.materials[i], i))
            .collect();
        let local_intensity = upload.local_light_intensity;
        for (index, object) in m.objects.iter().enumerate() {
            let world = Mat4::from_cols_array(&object.world_from_object).as_dmat4();
            scene.objects.push(world);
            if let Some(instance) = &object.mesh {
                for (submesh, &material) in instance.materials.iter().enumerate() {
                    let draw = Draw {
                        object: index as u32,
                        mesh: instance.mesh,
                        submesh: submesh as u32,
                        material,
                    };
                    match object.deferred {
                        true => scene.deferred_draws.push(draw),
                        false => scene.forward_draws.push(draw),
                    }
                }
            }
            for light in &object.lights {
                let color = Vec3::from(light.color);
                let position = world.w_axis.truncate();
                let local = |spot| Local {
                    position,
                    intensity: color * local_intensity,
                    range: local_light_range(color.max_element() * local_intensity),
                    spot,
                    cast_shadows: light.cast_shadows,
                };
                match light.kind {
                    LightKind::Directional { direction } => scene.directional.push(Directional {
                        to_light: -Vec3::from(direction),
                        illuminance: color * upload.sun_illuminance,
                        cast_shadows: light.cast_shadows,
                    }),
                    LightKind::Point => scene.local.push(local(None)),
                    LightKind::Spot {
                        direction,
                        cos_inner,
                        cos_outer,
                    } => {
                        scene
                            .local
                            .push(local(Some((Vec3::from(direction), cos_outer, cos_inner))))
                    }
                }
            }
        }
        if scene.directional.len() > frame_data::MAX_DIRECTIONAL_LIGHTS {
            scene.warnings.push(format!(
                "{} directional lights; the first {} are shaded",
                scene.directional.len(),
                frame_data::MAX_DIRECTIONAL_LIGHTS
            ));
        }
        Ok(scene)
    }

    /// Uploads mesh `index`'s vertices and indices straight from `pack`'s mapping (it is resident
    /// after).
    pub fn upload_mesh<B: AsRef<[u8]>>(
        &mut self,
        gpu: &crate::Gpu,
        pack: &Pack<B>,
        index: usize,
        stats: &mut UploadStats,
    ) -> Result<(), pack::PackError> {
        let mesh = &pack.manifest().meshes[index];
        let vertices = pack.blob(mesh.vertex_blob)?;
        let indices = pack.index_bytes(mesh)?;
        stats.mesh_bytes += (vertices.len() + indices.len()) as u64;
        self.meshes[index].buffers = Some(MeshBuffers {
            vertices: upload_buffer(
                gpu,
                &format!("{}.vertices", mesh.name),
                vertices,
                wgpu::BufferUsages::VERTEX,
            ),
            indices: upload_buffer(
                gpu,
                &format!("{}.indices", mesh.name),
                indices,
                wgpu::BufferUsages::INDEX,
            ),
        });
        Ok(())
    }

    /// Makes pack texture `index` hold its levels from `first` on (a new texture, written from
    /// `pack`'s mapping), or nothing (`None`). The materials using it keep the old texture until
    /// [`GpuScene::rebuild_materials`].
    pub fn set_texture_levels<B: AsRef<[u8]>>(
        &mut self,
        gpu: &crate::Gpu,
        pack: &Pack<B>,
        index: u32,
        first: Option<u32>,
        stats: &mut UploadStats,
    ) -> Result<(), pack::PackError> {
        let texture = &pack.manifest().textures[index as usize];
        let first = first.filter(|&f| (f as usize) < texture.mips.len());
        self.textures[index as usize] = first
            .map(|f| upload_texture(gpu, pack, texture, f, stats))
            .transpose()?;
        self.texture_levels[index as usize] = first;
        Ok(())
    }

    /// Rebuilds the bind groups (and flags) of the materials that sample any of `textures`.
    pub fn rebuild_materials(
        &mut self,
        gpu: &crate::Gpu,
        m: &formats::pack::Manifest,
        textures: &[u32],
    ) {
        if textures.is_empty() {
            return;
        }
        for (i, material) in m.materials.iter().enumerate() {
            let slots = material_textures(material);
            if slots.iter().flatten().any(|t| textures.contains(t)) {
                self.materials[i] = self.material_group(gpu, material, i);
            }
        }
    }

    /// Material `index`'s bind group over the textures resident now, its uniform's flags cleared for
    /// those that are not.
    fn material_group(
        &self,
        gpu: &crate::Gpu,
        material: &pack::Material,
        index: usize,
    ) -> wgpu::BindGroup {
        let slots = material_textures(material);
        let views: Vec<Option<wgpu::TextureView>> = slots
            .iter()
            .map(|t| {
                let texture = self.textures[(*t)? as usize].as_ref()?;
                Some(texture.create_view(&Default::default()))
            })
            .collect();
        let mut data = material_data(material);
        for (view, flag) in views.iter().zip(SLOT_FLAGS) {
            if view.is_none() {
                data.flags &= !flag;
            }
        }
        let uniform = &self.material_uniforms[index];
        gpu.queue
            .write_buffer(uniform, 0, bytemuck::bytes_of(&data));
        let mut resources = vec![
            uniform.as_entire_binding(),
            wgpu::BindingResource::Sampler(&self.sampler),
        ];
        resources.extend(
            views.iter().map(|v| {
                wgpu::BindingResource::TextureView(v.as_ref().unwrap_or(&self.placeholder))
            }),
        );
        gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(&material.name),
            layout: &self.material_layout,
            entries: &shaders::MATERIAL.bind(&resources),
        })
    }

    /// Whether `draw`'s mesh is on the GPU (every pass skips the draws whose mesh is not).
    pub fn is_resident(&self, draw: &Draw) -> bool {
        self.meshes[draw.mesh as usize].buffers.is_some()
    }

    /// World-space bounds (lowest and highest corner, metres) of `draw`'s sub-mesh as placed.
    pub fn world_bounds(&self, draw: &Draw) -> (glam::DVec3, glam::DVec3) {
        let sub = &self.meshes[draw.mesh as usize].submeshes[draw.submesh as usize];
        let world = self.objects[draw.object as usize];
        corners(
            glam::Vec3::from(sub.aabb_min).as_dvec3(),
            glam::Vec3::from(sub.aabb_max).as_dvec3(),
        )
        .iter()
        .map(|&c| world.transform_point3(c))
        .fold(
            (glam::DVec3::INFINITY, glam::DVec3::NEG_INFINITY),
            |(lo, hi), p| (lo.min(p), hi.max(p)),
        )
    }

    /// Per-object data relative to `camera` (metres): translation subtracted in f64, then narrowed.
    pub fn object_data(&self, camera: DVec3) -> Vec<frame_data::Object> {
        self.objects
            .iter()
            .map(|world| {
                let mut relative = *world;
                relative.w_axis -= camera.extend(0.0);
                let relative = relative.as_mat4();
                let linear = Mat3::from_mat4(relative);
                // A zero scale has no normal matrix; its triangles are degenerate anyway.
                let determinant = linear.determinant();
                let normal = match determinant.abs() > 1e-30 {
                    true => linear.inverse().transpose(),
                    false => Mat3::IDENTITY,
                };
                let mut normal_from_object = Mat4::from_mat3(normal);
                normal_from_object.w_axis.w = if determinant < 0.0 { -1.0 } else { 1.0 };
                frame_data::Object {
                    world_from_object: relative.to_cols_array_2d(),
                    normal_from_object: normal_from_object.to_cols_array_2d(),
                }
            })
            .collect()
    }

    /// Local lights relative to `camera`, in the shader's layout; `shadow_layers[i]` is light `i`'s
    /// first shadow-map layer this frame and whether it has six (a cube), if it casts.
    pub fn local_light_data(
        &self,
        camera: DVec3,
        shadow_layers: &[Option<(u32, bool)>],
    ) -> Vec<frame_data::LocalLight> {
        self.local
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let p = (l.position - camera).as_vec3();
                let (direction, spot, cos_outer, inv_cone_width) = match l.spot {
                    Some((d, cos_outer, cos_inner)) => {
                        (d, 1, cos_outer, 1.0 / (cos_inner - cos_outer).max(1e-4))
                    }
                    None => (Vec3::ZERO, 0, 0.0, 0.0),
                };
                let (first_layer, cube) = match shadow_layers.get(i).copied().flatten() {
                    Some((layer, cube)) => (layer as i32, u32::from(cube)),
                    None => (-1, 0),
                };
                frame_data::LocalLight {
                    position: p.to_array(),
                    range_m: l.range,
                    intensity: l.intensity.to_array(),
                    _pad: 0.0,
                    direction: direction.to_array(),
                    spot,
                    cos_outer,
                    inv_cone_width,
                    first_layer,
                    cube,
                }
            })
            .collect()
    }

    /// Triangles of the resident ones of `draws`.
    pub fn triangles(&self, draws: &[Draw]) -> u64 {
        draws
            .iter()
            .filter(|d| self.is_resident(d))
            .map(|d| {
                u64::from(
                    self.meshes[d.mesh as usize].submeshes[d.submesh as usize].index_count / 3,
                )
            })
            .sum()
    }
}

/// The eight corners of box `[lo, hi]`.
pub fn corners(lo: glam::DVec3, hi: glam::DVec3) -> [glam::DVec3; 8] {
    std::array::from_fn(|k| {
        glam::DVec3::new(
            if k & 1 == 0 { lo.x } else { hi.x },
            if k & 2 == 0 { lo.y } else { hi.y },
            if k & 4 == 0 { lo.z } else { hi.z },
        )
    })
}

/// The material's texture slots, in the bind group's order.
pub(crate) fn material_textures(material: &pack::Material) -> [Option<u32>; 6] {
    [
        material.base_color,
        material.normal,
        material.metallic.map(|c| c.texture),
        material.roughness.map(|c| c.texture),
        material.occlusion.map(|c| c.texture),
        material.emissive,
    ]
}
