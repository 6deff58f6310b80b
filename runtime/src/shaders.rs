//! WGSL sources and bind-group layouts, each defined once.
//!
//! A [`GroupLayout`] lists its bindings in order (binding number = position); both the wgpu layout and
//! the WGSL declarations are generated from that list, so no binding number is kept in sync by hand.
//! WGSL has no includes: a [`Program`] names the files it is built from (under `shaders/`: its entry
//! points and the variants it picks, such as shadows or none), each file declares what it uses of
//! others with `// import PATH` lines at its top, and the program's source is those files and all they
//! import, each once, followed by the generated declarations ([`Program::resolved_files`]). `build.rs`
//! embeds every file under `shaders/`. Every program is validated by naga in a unit test, which also
//! catches a missing import.
//!
//! A [`Resource::Uniform`] (a pass's or frame's parameters, the same for every invocation) is declared
//! as a read-only storage buffer, not `var<uniform>`: Mesa's lavapipe (the software Vulkan of CI and
//! of machines without a GPU, up to Mesa 23.0) specialises every shader whose branches or loop bounds
//! read a uniform buffer on the values bound at each draw and compiles it again with LLVM whenever they
//! change: 20-45 shaders a frame, 54% of a steady frame's time (measured, issue 24). Storage buffers are
//! not specialised. WGSL lays a struct out alike in both address spaces (the uniform space only adds
//! constraints), so the layout tests still hold, and on real GPUs a read-only storage read of uniform
//! data costs about what a uniform read does.

/// What a binding holds.
#[derive(Clone, Copy, Debug)]
pub enum Resource {
    /// Parameters of the named WGSL type read alike by every invocation, declared
    /// `var<storage, read>` (see the module doc for why not `var<uniform>`).
    Uniform(&'static str),
    /// `var<storage, read>` of the named WGSL type.
    Storage(&'static str),
    /// `texture_2d<f32>`, filterable.
    Texture,
    /// `texture_depth_2d`, read with `textureLoad`.
    DepthTexture,
    /// `texture_cube<f32>`, filterable.
    TextureCube,
    /// A filtering `sampler`.
    Sampler,
    /// `texture_3d<f32>`, filterable.
    Texture3d,
    /// `texture_storage_2d<rgba16float, write>`.
    StorageTexture,
    /// `texture_storage_3d<rgba16float, write>`.
    StorageTexture3d,
    /// A sky LUT: `texture_2d<f32>` of Rgba32Float, unfilterable (read with `lut_sample`,
    /// `shaders/sky/lut_sample.wgsl`).
    Lut,
    /// `texture_storage_2d<rgba32float, write>`: a sky LUT written in compute.
    LutStorage,
    /// `var<storage, read_write>` of the named WGSL type.
    StorageReadWrite(&'static str),
    /// `texture_depth_2d_array`: shadow maps, compared with `ComparisonSampler` or read with `textureLoad`.
    DepthTextureArray,
    /// A `sampler_comparison` (shadow maps' hardware 2x2 PCF).
    ComparisonSampler,
    /// `texture_2d<u32>`, read with `textureLoad` (terrain heights, the LOD map).
    UintTexture,
    /// `texture_storage_2d<r32uint, write>` (the terrain's LOD map, written in compute).
    UintStorageTexture,
    /// `texture_2d_array<f32>`, filterable (the ocean's cascades).
    TextureArray,
    /// `texture_storage_2d_array<rgba16float, write>`.
    StorageTextureArray,
}

#[derive(Clone, Copy, Debug)]
pub struct Binding {
    pub name: &'static str,
    pub resource: Resource,
}

const fn binding(name: &'static str, resource: Resource) -> Binding {
    Binding { name, resource }
}

/// The bindings of one bind group, numbered by position.
#[derive(Clone, Copy, Debug)]
pub struct GroupLayout {
    pub label: &'static str,
    pub bindings: &'static [Binding],
}

/// Per-frame data and per-object transforms; the light list only when the scene has local lights.
pub const FRAME: GroupLayout = GroupLayout {
    label: "frame",
    bindings: &[
        binding("frame", Resource::Uniform("Frame")),
        binding("objects", Resource::Storage("array<Object>")),
    ],
};
pub const FRAME_WITH_LOCAL_LIGHTS: GroupLayout = GroupLayout {
    label: "frame.local_lights",
    bindings: &[
        binding("frame", Resource::Uniform("Frame")),
        binding("objects", Resource::Storage("array<Object>")),
        binding("local_lights", Resource::Storage("array<LocalLight>")),
    ],
};
pub const MATERIAL: GroupLayout = GroupLayout {
    label: "material",
    bindings: &[
        binding("material", Resource::Uniform("Material")),
        binding("material_sampler", Resource::Sampler),
        binding("base_color_texture", Resource::Texture),
        binding("normal_texture", Resource::Texture),
        binding("metallic_texture", Resource::Texture),
        binding("roughness_texture", Resource::Texture),
        binding("occlusion_texture", Resource::Texture),
        binding("emissive_texture", Resource::Texture),
    ],
};
pub const GBUFFER: GroupLayout = GroupLayout {
    label: "gbuffer",
    bindings: &[
        binding("gbuffer_base_color", Resource::Texture),
        binding("gbuffer_normal", Resource::Texture),
        binding("gbuffer_material", Resource::Texture),
        binding("gbuffer_emissive", Resource::Texture),
        binding("gbuffer_depth", Resource::DepthTexture),
    ],
};
pub const SKY_TRANSMITTANCE: GroupLayout = GroupLayout {
    label: "sky.transmittance",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("transmittance_out", Resource::LutStorage),
    ],
};
pub const SKY_MULTISCATTERING: GroupLayout = GroupLayout {
    label: "sky.multiscattering",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("transmittance_lut", Resource::Lut),
        binding("previous_order", Resource::Lut),
        binding("previous_sum", Resource::Lut),
        binding("order_out", Resource::LutStorage),
        binding("sum_out", Resource::LutStorage),
    ],
};
pub const SKY_VIEW: GroupLayout = GroupLayout {
    label: "sky.skyview",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("transmittance_lut", Resource::Lut),
        binding("multiscattering_lut", Resource::Lut),
        binding("skyview_out", Resource::LutStorage),
        binding("skyview_gain_out", Resource::LutStorage),
        binding("skyview_arriving_out", Resource::LutStorage),
    ],
};
pub const SKY_VIEW_RESIDUAL: GroupLayout = GroupLayout {
    label: "sky.skyview_residual",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("transmittance_lut", Resource::Lut),
        binding("multiscattering_lut", Resource::Lut),
        binding("skyview_arriving", Resource::Lut),
        binding("residual_out", Resource::LutStorage),
    ],
};
pub const SKY_VIEW_RESOLVE: GroupLayout = GroupLayout {
    label: "sky.skyview_resolve",
    bindings: &[
        binding("skyview_raw", Resource::Lut),
        binding("skyview_gain", Resource::Lut),
        binding("skyview_residual", Resource::Lut),
        binding("skyview_out", Resource::LutStorage),
    ],
};
pub const SKY_BACKGROUND: GroupLayout = GroupLayout {
    label: "sky.background",
    bindings: &[
        binding("frame", Resource::Uniform("Frame")),
        binding("sky", Resource::Uniform("Sky")),
        binding("skyview_lut", Resource::Lut),
        binding("transmittance_lut", Resource::Lut),
        binding("lut_sampler", Resource::Sampler),
        binding("gbuffer_depth", Resource::DepthTexture),
        binding("star_map", Resource::TextureCube),
        binding("aerial_volume", Resource::Texture3d),
    ],
};
pub const SKY_AERIAL: GroupLayout = GroupLayout {
    label: "sky.aerial",
    bindings: &[
        binding("frame", Resource::Uniform("Frame")),
        binding("sky", Resource::Uniform("Sky")),
        binding("transmittance_lut", Resource::Lut),
        binding("multiscattering_lut", Resource::Lut),
        binding("aerial_out", Resource::StorageTexture3d),
    ],
};
pub const SKY_AMBIENT: GroupLayout = GroupLayout {
    label: "sky.ambient",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("skyview_lut", Resource::Lut),
        binding("transmittance_lut", Resource::Lut),
        binding(
            "sky_ambient",
            Resource::StorageReadWrite("array<vec4<f32>, 9>"),
        ),
    ],
};
pub const SKY_PROBE: GroupLayout = GroupLayout {
    label: "sky.probe",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("skyview_lut", Resource::Lut),
        binding("probe_directions", Resource::Storage("array<vec4<f32>>")),
        binding(
            "probe_radiance",
            Resource::StorageReadWrite("array<vec4<f32>>"),
        ),
    ],
};
/// What the lighting reads of the shadows (only when some light casts).
pub const SHADOWS: GroupLayout = GroupLayout {
    label: "shadows",
    bindings: &[
        binding("shadows", Resource::Uniform("Shadows")),
        binding("sun_shadow_maps", Resource::DepthTextureArray),
        binding("local_shadow_maps", Resource::DepthTextureArray),
        binding("shadow_sampler", Resource::ComparisonSampler),
    ],
};
/// One shadow map layer's view and the objects' transforms, for the caster pass.
pub const SHADOW_CASTER: GroupLayout = GroupLayout {
    label: "shadows.caster",
    bindings: &[
        binding("shadow_view", Resource::Uniform("ShadowView")),
        binding("objects", Resource::Storage("array<Object>")),
    ],
};
/// The terrain's LOD selection and patch generation (compute).
pub const TERRAIN_LOD: GroupLayout = GroupLayout {
    label: "terrain.lod",
    bindings: &[
        binding("terrain", Resource::Uniform("Terrain")),
        binding("terrain_nodes", Resource::Storage("array<vec4<f32>>")),
        binding(
            "lod_counts",
            Resource::StorageReadWrite("array<atomic<u32>, 4>"),
        ),
        binding(
            "lod_lists",
            Resource::StorageReadWrite("array<TerrainNode>"),
        ),
        binding(
            "lod_final",
            Resource::StorageReadWrite("array<TerrainNode>"),
        ),
        binding(
            "patches_visible",
            Resource::StorageReadWrite("array<TerrainNode>"),
        ),
        binding(
            "patches_all",
            Resource::StorageReadWrite("array<TerrainNode>"),
        ),
        binding("lod_draws", Resource::StorageReadWrite("LodDraws")),
    ],
};
/// Between the selection's passes: the counters and the dispatches they size.
pub const TERRAIN_LOD_FINISH: GroupLayout = GroupLayout {
    label: "terrain.lod_finish",
    bindings: &[
        binding("terrain", Resource::Uniform("Terrain")),
        binding(
            "lod_counts",
            Resource::StorageReadWrite("array<atomic<u32>, 4>"),
        ),
        binding(
            "lod_dispatch",
            Resource::StorageReadWrite("array<vec4<u32>, 4>"),
        ),
    ],
};
/// The LOD map as the selection writes it.
pub const TERRAIN_LOD_MAP_OUT: GroupLayout = GroupLayout {
    label: "terrain.lod_map_out",
    bindings: &[binding("lod_map_out", Resource::UintStorageTexture)],
};
/// The LOD map as patch generation reads it.
pub const TERRAIN_LOD_MAP_IN: GroupLayout = GroupLayout {
    label: "terrain.lod_map_in",
    bindings: &[binding("lod_map_in", Resource::UintTexture)],
};
/// What the terrain's draw reads after the frame and material groups.
pub const TERRAIN_DRAW: GroupLayout = GroupLayout {
    label: "terrain.draw",
    bindings: &[
        binding("terrain", Resource::Uniform("Terrain")),
        binding("terrain_heights", Resource::UintTexture),
        binding("terrain_normals", Resource::Texture),
        binding("patches", Resource::Storage("array<TerrainNode>")),
        binding("terrain_sampler", Resource::Sampler),
    ],
};
/// The terrain's draw into one sun shadow-map layer.
pub const TERRAIN_CASTER: GroupLayout = GroupLayout {
    label: "terrain.caster",
    bindings: &[
        binding("shadow_view", Resource::Uniform("ShadowView")),
        binding("terrain", Resource::Uniform("Terrain")),
        binding("terrain_heights", Resource::UintTexture),
        binding("patches", Resource::Storage("array<TerrainNode>")),
    ],
};
/// Grass blades generated around the camera (compute).
pub const GRASS_GENERATE: GroupLayout = GroupLayout {
    label: "grass.generate",
    bindings: &[
        binding("grass", Resource::Uniform("Grass")),
        binding("terrain", Resource::Uniform("Terrain")),
        binding("terrain_heights", Resource::UintTexture),
        binding("terrain_normals", Resource::Texture),
        binding("blades_out", Resource::StorageReadWrite("array<Blade>")),
        binding("grass_draw", Resource::StorageReadWrite("GrassDraw")),
        binding("grass_exclusions", Resource::Storage("array<vec4<f32>>")),
    ],
};
/// What the blades' draw reads after the frame group.
pub const GRASS_DRAW: GroupLayout = GroupLayout {
    label: "grass.draw",
    bindings: &[
        binding("grass", Resource::Uniform("Grass")),
        binding("terrain", Resource::Uniform("Terrain")),
        binding("blades", Resource::Storage("array<Blade>")),
    ],
};
/// The ocean's simulation: modes to spectra, spectra to fields (`shaders/ocean/spectrum.wgsl`, `fft.wgsl`).
pub const OCEAN_SIMULATE: GroupLayout = GroupLayout {
    label: "ocean.simulate",
    bindings: &[
        binding("ocean", Resource::Uniform("Ocean")),
        binding("modes", Resource::Storage("array<OceanMode>")),
        binding("twiddles", Resource::Storage("array<vec2<f32>>")),
        binding("fft", Resource::StorageReadWrite("array<vec4<f32>>")),
        binding("displacement_out", Resource::StorageTextureArray),
        binding("derivatives_out", Resource::StorageTextureArray),
    ],
};
/// The ocean's surface: its fields, and the scene it lies over (copies of the HDR target and depth).
pub const OCEAN_SURFACE: GroupLayout = GroupLayout {
    label: "ocean.surface",
    bindings: &[
        binding("ocean", Resource::Uniform("Ocean")),
        binding("ocean_displacement", Resource::TextureArray),
        binding("ocean_derivatives", Resource::TextureArray),
        binding("ocean_sampler", Resource::Sampler),
        binding("ocean_scene_color", Resource::Texture),
        binding("ocean_scene_depth", Resource::DepthTexture),
    ],
};
/// The sky the ocean reflects: its uniform and sky-view LUT.
pub const OCEAN_SKY: GroupLayout = GroupLayout {
    label: "ocean.sky",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("skyview_lut", Resource::Lut),
    ],
};
/// The clouds' march: the layer's noise, the scene's depth, and the low-resolution targets it writes.
pub const CLOUDS_MARCH: GroupLayout = GroupLayout {
    label: "clouds.march",
    bindings: &[
        binding("clouds", Resource::Uniform("Clouds")),
        binding("frame", Resource::Uniform("Frame")),
        binding("cloud_shape", Resource::Texture3d),
        binding("cloud_detail", Resource::Texture3d),
        binding("cloud_weather_map", Resource::Texture),
        binding("cloud_sampler", Resource::Sampler),
        binding("cloud_scene_depth", Resource::DepthTexture),
        binding("cloud_march_out", Resource::StorageTexture),
        binding("cloud_depth_out", Resource::StorageTexture),
    ],
};
/// The sky the clouds are lit by and seen through.
pub const CLOUDS_SKY: GroupLayout = GroupLayout {
    label: "clouds.sky",
    bindings: &[
        binding("sky", Resource::Uniform("Sky")),
        binding("transmittance_lut", Resource::Lut),
        binding("skyview_lut", Resource::Lut),
        binding("aerial_volume", Resource::Texture3d),
        binding("lut_sampler", Resource::Sampler),
    ],
};
/// The clouds' temporal resolve: this frame's march and the history it reprojects (one group per
/// direction of the ping-pong).
pub const CLOUDS_RESOLVE: GroupLayout = GroupLayout {
    label: "clouds.resolve",
    bindings: &[
        binding("clouds", Resource::Uniform("Clouds")),
        binding("frame", Resource::Uniform("Frame")),
        binding("cloud_current", Resource::Texture),
        binding("cloud_current_depth", Resource::Texture),
        binding("cloud_history", Resource::Texture),
        binding("cloud_history_depth", Resource::Texture),
        binding("cloud_history_sampler", Resource::Sampler),
        binding("cloud_history_out", Resource::StorageTexture),
        binding("cloud_history_depth_out", Resource::StorageTexture),
    ],
};
/// The clouds over the frame: the resolved low-resolution clouds, upsampled against the scene's depth.
pub const CLOUDS_COMPOSITE: GroupLayout = GroupLayout {
    label: "clouds.composite",
    bindings: &[
        binding("clouds", Resource::Uniform("Clouds")),
        binding("frame", Resource::Uniform("Frame")),
        binding("cloud_scene_depth", Resource::DepthTexture),
        binding("cloud_depth", Resource::Texture),
        binding("cloud_resolved", Resource::Texture),
    ],
};
/// The march along given rays (the measurement against the f64 reference).
pub const CLOUDS_MEASURE: GroupLayout = GroupLayout {
    label: "clouds.measure",
    bindings: &[
        binding("clouds", Resource::Uniform("Clouds")),
        binding("frame", Resource::Uniform("Frame")),
        binding("cloud_shape", Resource::Texture3d),
        binding("cloud_detail", Resource::Texture3d),
        binding("cloud_weather_map", Resource::Texture),
        binding("cloud_sampler", Resource::Sampler),
        binding("cloud_rays", Resource::Storage("array<vec4<f32>>")),
        binding(
            "cloud_results",
            Resource::StorageReadWrite("array<vec4<f32>>"),
        ),
    ],
};
/// The reflective shadow map's pass: its view and the sun's light (after the frame and material groups).
pub const RSM_VIEW: GroupLayout = GroupLayout {
    label: "rsm.view",
    bindings: &[binding("rsm", Resource::Uniform("Rsm"))],
};
/// The reflective shadow map's gather: the map, the G-buffer's surfaces, the gathered target it writes.
pub const RSM_GATHER: GroupLayout = GroupLayout {
    label: "rsm.gather",
    bindings: &[
        binding("rsm", Resource::Uniform("Rsm")),
        binding("frame", Resource::Uniform("Frame")),
        binding("gbuffer_depth", Resource::DepthTexture),
        binding("gbuffer_normal", Resource::Texture),
        binding("rsm_radiosity", Resource::Texture),
        binding("rsm_normal", Resource::Texture),
        binding("rsm_depth", Resource::DepthTexture),
        binding("rsm_gathered_out", Resource::StorageTexture),
    ],
};
/// One direction of the reflective shadow map's blur at the gathered resolution.
pub const RSM_BLUR: GroupLayout = GroupLayout {
    label: "rsm.blur",
    bindings: &[
        binding("rsm", Resource::Uniform("Rsm")),
        binding("frame", Resource::Uniform("Frame")),
        binding("gbuffer_depth", Resource::DepthTexture),
        binding("gbuffer_normal", Resource::Texture),
        binding("rsm_blur_in", Resource::Texture),
        binding("rsm_blur_out", Resource::StorageTexture),
    ],
};
/// The reflective shadow map's resolve: the gathered target filtered and upsampled over the frame.
pub const RSM_RESOLVE: GroupLayout = GroupLayout {
    label: "rsm.resolve",
    bindings: &[
        binding("rsm", Resource::Uniform("Rsm")),
        binding("frame", Resource::Uniform("Frame")),
        binding("gbuffer_depth", Resource::DepthTexture),
        binding("gbuffer_normal", Resource::Texture),
        binding("rsm_gathered", Resource::Texture),
        binding("rsm_indirect_out", Resource::StorageTexture),
    ],
};
/// What the deferred lighting reads of the bounce light (only with a reflective shadow map).
pub const LIGHTING_INDIRECT: GroupLayout = GroupLayout {
    label: "lighting.indirect",
    bindings: &[binding("rsm_indirect", Resource::Texture)],
};
pub const TONEMAP: GroupLayout = GroupLayout {
    label: "tonemap",
    bindings: &[
        binding("tonemap", Resource::Uniform("Tonemap")),
        binding("hdr_texture", Resource::Texture),
    ],
};

impl GroupLayout {
    /// The WGSL declarations of this group's bindings as group `group`.
    pub fn wgsl(&self, group: u32) -> String {
        let mut out = String::new();
        for (index, b) in self.bindings.iter().enumerate() {
            let declaration = match b.resource {
                Resource::Uniform(ty) | Resource::Storage(ty) => {
                    format!("var<storage, read> {}: {ty};", b.name)
                }
                Resource::Texture => format!("var {}: texture_2d<f32>;", b.name),
                Resource::DepthTexture => format!("var {}: texture_depth_2d;", b.name),
                Resource::TextureCube => format!("var {}: texture_cube<f32>;", b.name),
                Resource::Texture3d => format!("var {}: texture_3d<f32>;", b.name),
                Resource::Sampler => format!("var {}: sampler;", b.name),
                Resource::StorageTexture => {
                    format!("var {}: texture_storage_2d<rgba16float, write>;", b.name)
                }
                Resource::StorageTexture3d => {
                    format!("var {}: texture_storage_3d<rgba16float, write>;", b.name)
                }
                Resource::Lut => format!("var {}: texture_2d<f32>;", b.name),
                Resource::LutStorage => {
                    format!("var {}: texture_storage_2d<rgba32float, write>;", b.name)
                }
                Resource::StorageReadWrite(ty) => {
                    format!("var<storage, read_write> {}: {ty};", b.name)
                }
                Resource::DepthTextureArray => {
                    format!("var {}: texture_depth_2d_array;", b.name)
                }
                Resource::ComparisonSampler => format!("var {}: sampler_comparison;", b.name),
                Resource::UintTexture => format!("var {}: texture_2d<u32>;", b.name),
                Resource::UintStorageTexture => {
                    format!("var {}: texture_storage_2d<r32uint, write>;", b.name)
                }
                Resource::TextureArray => format!("var {}: texture_2d_array<f32>;", b.name),
                Resource::StorageTextureArray => {
                    format!(
                        "var {}: texture_storage_2d_array<rgba16float, write>;",
                        b.name
                    )
                }
            };
            out.push_str(&format!(
                "@group({group}) @binding({index}) {declaration}\n"
            ));
        }
        out
    }

    pub fn entries(&self, visibility: wgpu::ShaderStages) -> Vec<wgpu::BindGroupLayoutEntry> {
        let buffer = |ty| wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: None,
        };
        self.bindings
            .iter()
            .enumerate()
            .map(|(index, b)| wgpu::BindGroupLayoutEntry {
                binding: index as u32,
                visibility,
                ty: match b.resource {
                    Resource::Uniform(_) | Resource::Storage(_) => {
                        buffer(wgpu::BufferBindingType::Storage { read_only: true })
                    }
                    Resource::Texture => wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    Resource::DepthTexture => wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Depth,
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    Resource::TextureCube => wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::Cube,
                        multisampled: false,
                    },
                    Resource::Texture3d => wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D3,
                        multisampled: false,
                    },
                    Resource::Sampler => {
                        wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering)
                    }
                    Resource::StorageTexture => wgpu::BindingType::StorageTexture {
                        access: wgpu::StorageTextureAccess::WriteOnly,
                        format: wgpu::TextureFormat::Rgba16Float,
                        view_dimension: wgpu::TextureViewDimension::D2,
                    },
                    Resource::StorageTexture3d => wgpu::BindingType::StorageTexture {
                        access: wgpu::StorageTextureAccess::WriteOnly,
                        format: wgpu::TextureFormat::Rgba16Float,
                        view_dimension: wgpu::TextureViewDimension::D3,
                    },
                    Resource::Lut => wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    Resource::LutStorage => wgpu::BindingType::StorageTexture {
                        access: wgpu::StorageTextureAccess::WriteOnly,
                        format: wgpu::TextureFormat::Rgba32Float,
                        view_dimension: wgpu::TextureViewDimension::D2,
                    },
                    Resource::StorageReadWrite(_) => {
                        buffer(wgpu::BufferBindingType::Storage { read_only: false })
                    }
                    Resource::DepthTextureArray => wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Depth,
                        view_dimension: wgpu::TextureViewDimension::D2Array,
                        multisampled: false,
                    },
                    Resource::ComparisonSampler => {
                        wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison)
                    }
                    Resource::UintTexture => wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Uint,
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    Resource::UintStorageTexture => wgpu::BindingType::StorageTexture {
                        access: wgpu::StorageTextureAccess::WriteOnly,
                        format: wgpu::TextureFormat::R32Uint,
                        view_dimension: wgpu::TextureViewDimension::D2,
                    },
                    Resource::TextureArray => wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2Array,
                        multisampled: false,
                    },
                    Resource::StorageTextureArray => wgpu::BindingType::StorageTexture {
                        access: wgpu::StorageTextureAccess::WriteOnly,
                        format: wgpu::TextureFormat::Rgba16Float,
                        view_dimension: wgpu::TextureViewDimension::D2Array,
                    },
                },
                count: None,
            })
            .collect()
    }

    pub fn create(
        &self,
        device: &wgpu::Device,
        visibility: wgpu::ShaderStages,
    ) -> wgpu::BindGroupLayout {
        device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(self.label),
            entries: &self.entries(visibility),
        })
    }

    /// A bind group of this layout (created as `layout`) over `resources`, in binding order.
    pub fn bind_group(
        &self,
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        resources: &[wgpu::BindingResource<'_>],
    ) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(self.label),
            layout,
            entries: &self.bind(resources),
        })
    }

    /// Bind-group entries for `resources`, given in binding order.
    pub fn bind<'a>(
        &self,
        resources: &[wgpu::BindingResource<'a>],
    ) -> Vec<wgpu::BindGroupEntry<'a>> {
        assert_eq!(
            resources.len(),
            self.bindings.len(),
            "group {} takes {} resources",
            self.label,
            self.bindings.len()
        );
        resources
            .iter()
            .enumerate()
            .map(|(index, resource)| wgpu::BindGroupEntry {
                binding: index as u32,
                resource: resource.clone(),
            })
            .collect()
    }
}

include!(concat!(env!("OUT_DIR"), "/shader_files.rs"));

/// Whether `a` and `b` are the same string (usable in a `const`).
const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// `shaders/{path}` as (path, text); a path that names no file fails the build.
const fn shader_file(path: &'static str) -> (&'static str, &'static str) {
    let mut i = 0;
    while i < SHADER_FILES.len() {
        if same(SHADER_FILES[i].0, path) {
            return SHADER_FILES[i];
        }
        i += 1;
    }
    panic!("no such file under shaders/")
}

macro_rules! shader_file {
    ($path:literal) => {
        shader_file($path)
    };
}

/// Points Mesa's on-disk shader cache at a folder of this build's shaders, unless
/// `MESA_SHADER_CACHE_DIR` is set already. Mesa 22.3's lavapipe (Debian 12's) handed back, from its
/// shared cache (`~/.cache/mesa_shader_cache`), shaders an earlier build of this project had compiled,
/// and drew materials wrong: the demo frame differed by up to 154/255 over most of its pixels with that
/// cache and was identical to the right one with an empty cache. The folder is named by a hash of every
/// program's source, bindings included, so a build whose shaders or layouts changed starts empty.
///
/// # Safety
/// It sets an environment variable: call it at the start of `main`, before any other thread exists
/// and before the first GPU instance is made.
pub unsafe fn isolate_mesa_shader_cache() {
    use std::hash::{Hash, Hasher};
    if std::env::var_os("MESA_SHADER_CACHE_DIR").is_some() {
        return;
    }
    let base = std::env::var_os("XDG_CACHE_HOME")
        .map(std::path::PathBuf::from)
        .or_else(|| {
            std::env::var_os("HOME").map(|home| std::path::Path::new(&home).join(".cache"))
        });
    let Some(base) = base else {
        return;
    };
    let mut hasher = std::hash::DefaultHasher::new();
    for program in Program::all() {
        program.source().hash(&mut hasher);
    }
    let dir = base
        .join("scenes")
        .join("mesa-shader-cache")
        .join(format!("{:016x}", hasher.finish()));
    // Mesa makes only the last folder of the path; without the folder it caches nothing (and stays
    // right, only slower).
    let _ = std::fs::create_dir_all(&dir);
    // SAFETY: the caller guarantees no other thread runs yet (see above).
    unsafe { std::env::set_var("MESA_SHADER_CACHE_DIR", dir) };
}

/// The WGSL constants whose values Rust uses too, written from the Rust constants so the two never
/// disagree (the WGSL files use them and do not declare them).
fn rust_constants() -> String {
    use crate::frame_data as f;
    let constants = [
        ("LOBE_DIFFUSE", f::LOBE_DIFFUSE),
        ("LOBE_SPECULAR", f::LOBE_SPECULAR),
        ("MATERIAL_HAS_BASE_COLOR", f::MATERIAL_HAS_BASE_COLOR),
        ("MATERIAL_HAS_NORMAL", f::MATERIAL_HAS_NORMAL),
        ("MATERIAL_HAS_METALLIC", f::MATERIAL_HAS_METALLIC),
        ("MATERIAL_HAS_ROUGHNESS", f::MATERIAL_HAS_ROUGHNESS),
        ("MATERIAL_HAS_OCCLUSION", f::MATERIAL_HAS_OCCLUSION),
        ("MATERIAL_HAS_EMISSIVE", f::MATERIAL_HAS_EMISSIVE),
        ("RSM_MAX_SAMPLES", f::MAX_RSM_SAMPLES as u32),
        ("FIELD_TERMS", f::FIELD_TERMS),
    ];
    constants
        .iter()
        .map(|(name, value)| format!("const {name}: u32 = {value}u;\n"))
        .collect()
}

/// The files `text` imports: its `// import PATH` lines (paths under `shaders/`).
fn imports(text: &str) -> impl Iterator<Item = &str> {
    text.lines()
        .filter_map(|line| line.strip_prefix("// import "))
        .map(str::trim)
}

/// First in every program (`Program::source`).
const CONSTANTS: (&str, &str) = shader_file!("common/constants.wgsl");
const FRAME_WGSL: (&str, &str) = shader_file!("common/frame.wgsl");
const OBJECT_WGSL: (&str, &str) = shader_file!("common/object.wgsl");
const OCTAHEDRAL: (&str, &str) = shader_file!("common/octahedral.wgsl");
const FULLSCREEN: (&str, &str) = shader_file!("common/fullscreen.wgsl");
const SHADOW_VIEW: (&str, &str) = shader_file!("shadows/view.wgsl");
const SHADOW_CASTER_WGSL: (&str, &str) = shader_file!("shadows/caster.wgsl");
const SHADOW_SAMPLE: (&str, &str) = shader_file!("shadows/sample.wgsl");
const NO_SHADOWS: (&str, &str) = shader_file!("shadows/none.wgsl");
const GBUFFER_WGSL: (&str, &str) = shader_file!("gbuffer/gbuffer.wgsl");
const TERRAIN_COMMON: (&str, &str) = shader_file!("terrain/common.wgsl");
const TERRAIN_STATE: (&str, &str) = shader_file!("terrain/state.wgsl");
const TERRAIN_SELECT: (&str, &str) = shader_file!("terrain/select.wgsl");
const TERRAIN_FINISH: (&str, &str) = shader_file!("terrain/finish.wgsl");
const TERRAIN_PATCHES: (&str, &str) = shader_file!("terrain/patches.wgsl");
const TERRAIN_WGSL: (&str, &str) = shader_file!("terrain/terrain.wgsl");
const TERRAIN_CASTER_WGSL: (&str, &str) = shader_file!("terrain/caster.wgsl");
const TERRAIN_RSM: (&str, &str) = shader_file!("terrain/rsm.wgsl");
const GRASS_COMMON: (&str, &str) = shader_file!("grass/common.wgsl");
const GRASS_GENERATE_WGSL: (&str, &str) = shader_file!("grass/generate.wgsl");
const GRASS_BLADE: (&str, &str) = shader_file!("grass/blade.wgsl");
const OCEAN_COMMON: (&str, &str) = shader_file!("ocean/common.wgsl");
const OCEAN_SPECTRUM: (&str, &str) = shader_file!("ocean/spectrum.wgsl");
const OCEAN_FFT: (&str, &str) = shader_file!("ocean/fft.wgsl");
const OCEAN_SURFACE_WGSL: (&str, &str) = shader_file!("ocean/surface.wgsl");
const OCEAN_SKY_LIGHT: (&str, &str) = shader_file!("ocean/sky_light.wgsl");
const OCEAN_AMBIENT_LIGHT: (&str, &str) = shader_file!("ocean/ambient_light.wgsl");
const CLOUDS_SKY_LIGHT: (&str, &str) = shader_file!("clouds/sky_light.wgsl");
const CLOUDS_PLAIN_LIGHT: (&str, &str) = shader_file!("clouds/plain_light.wgsl");
const CLOUDS_MARCH_WGSL: (&str, &str) = shader_file!("clouds/march.wgsl");
const CLOUDS_RESOLVE_WGSL: (&str, &str) = shader_file!("clouds/resolve.wgsl");
const CLOUDS_COMPOSITE_WGSL: (&str, &str) = shader_file!("clouds/composite.wgsl");
const CLOUDS_MEASURE_WGSL: (&str, &str) = shader_file!("clouds/measure.wgsl");
const RSM_MAP: (&str, &str) = shader_file!("rsm/map.wgsl");
const RSM_GATHER_WGSL: (&str, &str) = shader_file!("rsm/gather.wgsl");
const RSM_RESOLVE_WGSL: (&str, &str) = shader_file!("rsm/resolve.wgsl");
const RSM_BLUR_WGSL: (&str, &str) = shader_file!("rsm/blur.wgsl");
const INDIRECT: (&str, &str) = shader_file!("lighting/indirect.wgsl");
const NO_INDIRECT: (&str, &str) = shader_file!("lighting/no_indirect.wgsl");
const LOCAL_LIGHTS: (&str, &str) = shader_file!("lighting/local_lights.wgsl");
const NO_LOCAL_LIGHTS: (&str, &str) = shader_file!("lighting/no_local_lights.wgsl");
const DEFERRED: (&str, &str) = shader_file!("lighting/deferred.wgsl");
const FORWARD: (&str, &str) = shader_file!("lighting/forward.wgsl");
const TONEMAP_WGSL: (&str, &str) = shader_file!("tonemap/tonemap.wgsl");
const TRANSMITTANCE: (&str, &str) = shader_file!("sky/transmittance.wgsl");
const MULTISCATTERING: (&str, &str) = shader_file!("sky/multiscattering.wgsl");
const SKYVIEW_LUT: (&str, &str) = shader_file!("sky/skyview_lut.wgsl");
const SKYVIEW_RESIDUAL: (&str, &str) = shader_file!("sky/skyview_residual.wgsl");
const SKYVIEW_RESOLVE: (&str, &str) = shader_file!("sky/skyview_resolve.wgsl");
const AERIAL: (&str, &str) = shader_file!("sky/aerial.wgsl");
const SKY_PROBE_WGSL: (&str, &str) = shader_file!("sky/probe.wgsl");
const SKY_BACKGROUND_WGSL: (&str, &str) = shader_file!("sky/background.wgsl");
const SKY_AMBIENT_WGSL: (&str, &str) = shader_file!("sky/ambient.wgsl");

/// One shader module: its source files and its bind groups (group number = position).
#[derive(Clone, Debug)]
pub struct Program {
    pub label: &'static str,
    pub files: Vec<(&'static str, &'static str)>,
    pub groups: Vec<GroupLayout>,
}

impl Program {
    pub fn gbuffer() -> Self {
        Program {
            label: "gbuffer",
            files: vec![OBJECT_WGSL, GBUFFER_WGSL],
            groups: vec![FRAME, MATERIAL],
        }
    }

    /// Depth from a light's view (`vs_caster`; `fs_caster_masked` for alpha-masked materials).
    pub fn shadow_caster() -> Self {
        Program {
            label: "shadows.caster",
            files: vec![OBJECT_WGSL, SHADOW_VIEW, SHADOW_CASTER_WGSL],
            groups: vec![SHADOW_CASTER, MATERIAL],
        }
    }

    /// Between the terrain's LOD passes: `lod_finish`.
    pub fn terrain_lod_finish() -> Self {
        Program {
            label: "terrain.lod_finish",
            files: vec![TERRAIN_COMMON, TERRAIN_FINISH],
            groups: vec![TERRAIN_LOD_FINISH],
        }
    }

    /// The terrain's LOD selection: `lod_select`, `lod_map`.
    pub fn terrain_lod() -> Self {
        Program {
            label: "terrain.lod",
            files: vec![TERRAIN_STATE, TERRAIN_SELECT],
            groups: vec![TERRAIN_LOD, TERRAIN_LOD_MAP_OUT],
        }
    }

    /// The terrain's patch generation: `lod_patches`.
    pub fn terrain_patches() -> Self {
        Program {
            label: "terrain.patches",
            files: vec![TERRAIN_STATE, TERRAIN_PATCHES],
            groups: vec![TERRAIN_LOD, TERRAIN_LOD_MAP_IN],
        }
    }

    /// The terrain into the G-buffer (`vs_terrain`, `fs_terrain`): frame, material, terrain groups.
    pub fn terrain() -> Self {
        Program {
            label: "terrain",
            files: vec![FRAME_WGSL, OBJECT_WGSL, TERRAIN_WGSL],
            groups: vec![FRAME, MATERIAL, TERRAIN_DRAW],
        }
    }

    /// The terrain into the reflective shadow map (`vs_terrain_rsm`, `fs_terrain_rsm`): the terrain's
    /// groups, then the map's view.
    pub fn terrain_rsm() -> Self {
        Program {
            label: "terrain.rsm",
            files: vec![OBJECT_WGSL, TERRAIN_RSM],
            groups: vec![FRAME, MATERIAL, TERRAIN_DRAW, RSM_VIEW],
        }
    }

    /// Grass blades around the camera: `grass_generate`.
    pub fn grass_generate() -> Self {
        Program {
            label: "grass.generate",
            files: vec![GRASS_GENERATE_WGSL],
            groups: vec![GRASS_GENERATE],
        }
    }

    /// Grass blades into the G-buffer (`vs_blade`, `fs_blade`): frame and grass groups.
    pub fn grass() -> Self {
        Program {
            label: "grass",
            files: vec![
                FRAME_WGSL,
                OBJECT_WGSL,
                TERRAIN_COMMON,
                GRASS_COMMON,
                GRASS_BLADE,
            ],
            groups: vec![FRAME, GRASS_DRAW],
        }
    }

    /// The terrain into a sun shadow-map layer (`vs_terrain_caster`, depth alone).
    pub fn terrain_caster() -> Self {
        Program {
            label: "terrain.caster",
            files: vec![SHADOW_VIEW, TERRAIN_CASTER_WGSL],
            groups: vec![TERRAIN_CASTER],
        }
    }

    /// The ocean's simulation: `ocean_spectrum`, `ocean_fft_rows`, `ocean_fft_columns`.
    pub fn ocean_simulate() -> Self {
        Program {
            label: "ocean.simulate",
            files: vec![OCEAN_COMMON, OCEAN_SPECTRUM, OCEAN_FFT],
            groups: vec![OCEAN_SIMULATE],
        }
    }

    /// The ocean's surface (`vs_ocean`, `fs_ocean`); its groups are frame, ocean, then with `shadows`
    /// the shadows and with `sky` the sky's (whose sky-view LUT it reflects; without, the frame's
    /// ambient harmonics).
    pub fn ocean_surface(shadows: bool, sky: bool) -> Self {
        let (shadow_file, shadow_group) = Self::shadow_files(shadows);
        let mut files = vec![OBJECT_WGSL, OCTAHEDRAL, shadow_file];
        match sky {
            true => files.extend([OCEAN_SKY_LIGHT]),
            false => files.push(OCEAN_AMBIENT_LIGHT),
        }
        files.extend([OCEAN_SURFACE_WGSL]);
        Program {
            label: "ocean.surface",
            files,
            groups: [FRAME, OCEAN_SURFACE]
                .into_iter()
                .chain(shadow_group)
                .chain(sky.then_some(OCEAN_SKY))
                .collect(),
        }
    }

    /// The clouds' march (`cs_march`); its groups are the march's and, with `sky`, the sky's (the sun
    /// through the atmosphere, the air in front); without, the frame's first light and ambient.
    pub fn clouds_march(sky: bool) -> Self {
        let light = if sky {
            CLOUDS_SKY_LIGHT
        } else {
            CLOUDS_PLAIN_LIGHT
        };
        let files = vec![light, CLOUDS_MARCH_WGSL];
        Program {
            label: "clouds.march",
            files,
            groups: [CLOUDS_MARCH]
                .into_iter()
                .chain(sky.then_some(CLOUDS_SKY))
                .collect(),
        }
    }

    /// The clouds' temporal resolve (`cs_resolve`).
    pub fn clouds_resolve() -> Self {
        Program {
            label: "clouds.resolve",
            files: vec![FRAME_WGSL, CLOUDS_RESOLVE_WGSL],
            groups: vec![CLOUDS_RESOLVE],
        }
    }

    /// The clouds' upsample over the frame (`vs_fullscreen`, `fs_clouds`).
    pub fn clouds_composite() -> Self {
        Program {
            label: "clouds.composite",
            files: vec![FRAME_WGSL, FULLSCREEN, CLOUDS_COMPOSITE_WGSL],
            groups: vec![CLOUDS_COMPOSITE],
        }
    }

    /// The clouds' march along given rays under the frame's plain light (`cs_measure`).
    pub fn clouds_measure() -> Self {
        Program {
            label: "clouds.measure",
            files: vec![CLOUDS_PLAIN_LIGHT, CLOUDS_MEASURE_WGSL],
            groups: vec![CLOUDS_MEASURE],
        }
    }

    /// The shadow functions and, with `shadows`, their group.
    fn shadow_files(shadows: bool) -> ((&'static str, &'static str), Option<GroupLayout>) {
        match shadows {
            true => (SHADOW_SAMPLE, Some(SHADOWS)),
            false => (NO_SHADOWS, None),
        }
    }

    fn frame_group(local_lights: bool) -> (GroupLayout, (&'static str, &'static str)) {
        match local_lights {
            true => (FRAME_WITH_LOCAL_LIGHTS, LOCAL_LIGHTS),
            false => (FRAME, NO_LOCAL_LIGHTS),
        }
    }

    /// The deferred lighting; its groups are frame, G-buffer and, with `shadows`, the shadows, then
    /// with `indirect` (which needs `shadows`: only a sun that casts has a reflective shadow map) the
    /// bounce light.
    pub fn deferred(local_lights: bool, shadows: bool, indirect: bool) -> Self {
        assert!(
            shadows || !indirect,
            "bounce light without the sun's shadows"
        );
        let (frame, lights) = Self::frame_group(local_lights);
        let (shadow_file, shadow_group) = Self::shadow_files(shadows);
        Program {
            label: "lighting.deferred",
            files: vec![
                OBJECT_WGSL,
                FULLSCREEN,
                shadow_file,
                lights,
                if indirect { INDIRECT } else { NO_INDIRECT },
                DEFERRED,
            ],
            groups: [frame, GBUFFER]
                .into_iter()
                .chain(shadow_group)
                .chain(indirect.then_some(LIGHTING_INDIRECT))
                .collect(),
        }
    }

    /// The reflective shadow map's pass (`vs_rsm`, `fs_rsm`): frame, material, then its view.
    pub fn rsm_map() -> Self {
        Program {
            label: "rsm.map",
            files: vec![OBJECT_WGSL, RSM_MAP],
            groups: vec![FRAME, MATERIAL, RSM_VIEW],
        }
    }

    /// The reflective shadow map's gather (`cs_gather`).
    pub fn rsm_gather() -> Self {
        Program {
            label: "rsm.gather",
            files: vec![RSM_GATHER_WGSL],
            groups: vec![RSM_GATHER],
        }
    }

    /// The reflective shadow map's blur (`cs_blur_across`, `cs_blur_down`).
    pub fn rsm_blur() -> Self {
        Program {
            label: "rsm.blur",
            files: vec![RSM_BLUR_WGSL],
            groups: vec![RSM_BLUR],
        }
    }

    /// The reflective shadow map's resolve (`cs_resolve`).
    pub fn rsm_resolve() -> Self {
        Program {
            label: "rsm.resolve",
            files: vec![RSM_RESOLVE_WGSL],
            groups: vec![RSM_RESOLVE],
        }
    }

    /// The forward lighting; its groups are frame, material and, with `shadows`, the shadows.
    pub fn forward(local_lights: bool, shadows: bool) -> Self {
        let (frame, lights) = Self::frame_group(local_lights);
        let (shadow_file, shadow_group) = Self::shadow_files(shadows);
        Program {
            label: "lighting.forward",
            files: vec![OBJECT_WGSL, OCTAHEDRAL, shadow_file, lights, FORWARD],
            groups: [frame, MATERIAL].into_iter().chain(shadow_group).collect(),
        }
    }

    pub fn tonemap() -> Self {
        Program {
            label: "tonemap",
            files: vec![FULLSCREEN, TONEMAP_WGSL],
            groups: vec![TONEMAP],
        }
    }

    pub fn sky_transmittance() -> Self {
        Program {
            label: "sky.transmittance",
            files: vec![TRANSMITTANCE],
            groups: vec![SKY_TRANSMITTANCE],
        }
    }

    pub fn sky_multiscattering() -> Self {
        Program {
            label: "sky.multiscattering",
            files: vec![MULTISCATTERING],
            groups: vec![SKY_MULTISCATTERING],
        }
    }

    pub fn sky_view() -> Self {
        Program {
            label: "sky.skyview",
            files: vec![SKYVIEW_LUT],
            groups: vec![SKY_VIEW],
        }
    }

    pub fn sky_view_residual() -> Self {
        Program {
            label: "sky.skyview_residual",
            files: vec![SKYVIEW_RESIDUAL],
            groups: vec![SKY_VIEW_RESIDUAL],
        }
    }

    pub fn sky_view_resolve() -> Self {
        Program {
            label: "sky.skyview_resolve",
            files: vec![SKYVIEW_RESOLVE],
            groups: vec![SKY_VIEW_RESOLVE],
        }
    }

    pub fn sky_aerial() -> Self {
        Program {
            label: "sky.aerial",
            files: vec![FRAME_WGSL, AERIAL],
            groups: vec![SKY_AERIAL],
        }
    }

    pub fn sky_probe() -> Self {
        Program {
            label: "sky.probe",
            files: vec![SKY_PROBE_WGSL],
            groups: vec![SKY_PROBE],
        }
    }

    pub fn sky_background() -> Self {
        Program {
            label: "sky.background",
            files: vec![FULLSCREEN, SKY_BACKGROUND_WGSL],
            groups: vec![SKY_BACKGROUND],
        }
    }

    pub fn sky_ambient() -> Self {
        Program {
            label: "sky.ambient",
            files: vec![SKY_AMBIENT_WGSL],
            groups: vec![SKY_AMBIENT],
        }
    }

    /// Every program variant the runtime can build (for validation tests).
    pub fn all() -> Vec<Program> {
        vec![
            Self::gbuffer(),
            Self::shadow_caster(),
            Self::terrain_lod(),
            Self::terrain_lod_finish(),
            Self::terrain_patches(),
            Self::terrain(),
            Self::terrain_caster(),
            Self::grass_generate(),
            Self::grass(),
            Self::ocean_simulate(),
            Self::ocean_surface(false, false),
            Self::ocean_surface(true, false),
            Self::ocean_surface(false, true),
            Self::ocean_surface(true, true),
            Self::clouds_march(false),
            Self::clouds_march(true),
            Self::clouds_resolve(),
            Self::clouds_composite(),
            Self::clouds_measure(),
            Self::deferred(false, false, false),
            Self::deferred(true, false, false),
            Self::deferred(false, true, false),
            Self::deferred(true, true, false),
            Self::deferred(false, true, true),
            Self::deferred(true, true, true),
            Self::rsm_map(),
            Self::terrain_rsm(),
            Self::rsm_gather(),
            Self::rsm_blur(),
            Self::rsm_resolve(),
            Self::forward(false, false),
            Self::forward(true, false),
            Self::forward(false, true),
            Self::forward(true, true),
            Self::tonemap(),
            Self::sky_transmittance(),
            Self::sky_multiscattering(),
            Self::sky_view(),
            Self::sky_view_residual(),
            Self::sky_view_resolve(),
            Self::sky_aerial(),
            Self::sky_probe(),
            Self::sky_background(),
            Self::sky_ambient(),
        ]
    }

    /// A compute pass of this one-group program: the pipeline of `entry` and its group bound to
    /// `resources` (in binding order).
    pub fn compute_stage(
        &self,
        device: &wgpu::Device,
        entry: &str,
        resources: &[wgpu::BindingResource<'_>],
    ) -> (wgpu::ComputePipeline, wgpu::BindGroup) {
        let (pipeline, mut groups) = self.compute_stage_groups(device, entry, &[resources]);
        (pipeline, groups.remove(0))
    }

    /// [`Program::compute_stage`] with one bind group per set of resources (e.g. ping-pong passes).
    pub fn compute_stage_groups(
        &self,
        device: &wgpu::Device,
        entry: &str,
        sets: &[&[wgpu::BindingResource<'_>]],
    ) -> (wgpu::ComputePipeline, Vec<wgpu::BindGroup>) {
        let [group] = &self.groups[..] else {
            panic!(
                "{} has {} bind groups, not one",
                self.label,
                self.groups.len()
            )
        };
        let layout = group.create(device, wgpu::ShaderStages::COMPUTE);
        let pipeline = self.compute_pipeline(device, &[&layout], entry);
        let groups = sets
            .iter()
            .map(|resources| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(group.label),
                    layout: &layout,
                    entries: &group.bind(resources),
                })
            })
            .collect();
        (pipeline, groups)
    }

    /// A compute pipeline of this program's `entry`, its groups laid out as `groups`.
    pub fn compute_pipeline(
        &self,
        device: &wgpu::Device,
        groups: &[&wgpu::BindGroupLayout],
        entry: &str,
    ) -> wgpu::ComputePipeline {
        let module = self.module(device);
        let groups: Vec<Option<&wgpu::BindGroupLayout>> =
            groups.iter().copied().map(Some).collect();
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(self.label),
            bind_group_layouts: &groups,
            immediate_size: 0,
        });
        device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(self.label),
            layout: Some(&layout),
            module: &module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            cache: None,
        })
    }

    /// Its files and every file they import, each once and after the files it imports (WGSL's
    /// declarations may come in any order; this one keeps the source readable). `common/constants.wgsl`
    /// comes first in every program, not here.
    pub fn resolved_files(&self) -> Vec<(&'static str, &'static str)> {
        fn visit(
            file: (&'static str, &'static str),
            seen: &mut Vec<&'static str>,
            out: &mut Vec<(&'static str, &'static str)>,
        ) {
            if file.0 == CONSTANTS.0 || seen.contains(&file.0) {
                return;
            }
            seen.push(file.0);
            for path in imports(file.1) {
                let imported = SHADER_FILES
                    .iter()
                    .find(|(p, _)| *p == path)
                    .unwrap_or_else(|| {
                        panic!(
                            "shaders/{} imports shaders/{path}, which does not exist",
                            file.0
                        )
                    });
                visit(*imported, seen, out);
            }
            out.push(file);
        }
        let (mut seen, mut out) = (Vec::new(), Vec::new());
        for &file in &self.files {
            visit(file, &mut seen, &mut out);
        }
        out
    }

    /// The program's WGSL: the shared constants, those written from Rust's, its files with what they
    /// import, then its bindings' declarations.
    pub fn source(&self) -> String {
        let mut out = String::new();
        out.push_str(&format!(
            "// ---- shaders/{}\n{}\n",
            CONSTANTS.0, CONSTANTS.1
        ));
        out.push_str("// ---- constants from Rust (runtime/src/shaders.rs, rust_constants)\n");
        out.push_str(&rust_constants());
        for (path, text) in self.resolved_files() {
            out.push_str(&format!("// ---- shaders/{path}\n{text}\n"));
        }
        out.push_str("// ---- bindings (generated from runtime/src/shaders.rs)\n");
        for (group, layout) in self.groups.iter().enumerate() {
            out.push_str(&layout.wgsl(group as u32));
        }
        out
    }

    /// A full-screen pass of this program (which includes `common/fullscreen.wgsl`): `vs_fullscreen`, then
    /// `fragment` writing one `target`, no depth, no blending.
    pub fn fullscreen_pipeline(
        &self,
        device: &wgpu::Device,
        groups: &[&wgpu::BindGroupLayout],
        fragment: &str,
        target: wgpu::TextureFormat,
    ) -> wgpu::RenderPipeline {
        self.fullscreen_pipeline_blended(device, groups, fragment, target, None)
    }

    /// [`Program::fullscreen_pipeline`] blending into the target with `blend`.
    pub fn fullscreen_pipeline_blended(
        &self,
        device: &wgpu::Device,
        groups: &[&wgpu::BindGroupLayout],
        fragment: &str,
        target: wgpu::TextureFormat,
        blend: Option<wgpu::BlendState>,
    ) -> wgpu::RenderPipeline {
        let module = self.module(device);
        let groups: Vec<Option<&wgpu::BindGroupLayout>> =
            groups.iter().copied().map(Some).collect();
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(self.label),
            bind_group_layouts: &groups,
            immediate_size: 0,
        });
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(self.label),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_fullscreen"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(fragment),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: target,
                    blend,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        })
    }

    pub fn module(&self, device: &wgpu::Device) -> wgpu::ShaderModule {
        device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(self.label),
            source: wgpu::ShaderSource::Wgsl(self.source().into()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(program: &Program) -> (naga::Module, naga::valid::ModuleInfo) {
        let source = program.source();
        let module = naga::front::wgsl::parse_str(&source)
            .unwrap_or_else(|e| panic!("{}: {}", program.label, e.emit_to_string(&source)));
        let info = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}: {}", program.label, e.emit_to_string(&source)));
        (module, info)
    }

    #[test]
    fn every_program_validates_with_naga() {
        for program in Program::all() {
            parse(&program);
        }
    }

    #[test]
    fn programs_name_only_files_no_other_of_their_files_imports() {
        for program in Program::all() {
            for &(path, _) in &program.files {
                let others = Program {
                    files: program
                        .files
                        .iter()
                        .copied()
                        .filter(|f| f.0 != path)
                        .collect(),
                    ..program.clone()
                };
                assert!(
                    others.resolved_files().iter().all(|f| f.0 != path),
                    "{} names shaders/{path}, which its other files import already",
                    program.label
                );
            }
        }
    }

    #[test]
    fn every_wgsl_file_is_part_of_a_program() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shaders");
        let used: std::collections::HashSet<&str> = Program::all()
            .iter()
            .flat_map(|p| p.resolved_files().iter().map(|f| f.0).collect::<Vec<_>>())
            .chain([CONSTANTS.0])
            .collect();
        for folder in std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .filter(|e| e.path().is_dir())
        {
            for file in std::fs::read_dir(folder.path()).unwrap().flatten() {
                let relative = format!(
                    "{}/{}",
                    folder.file_name().to_string_lossy(),
                    file.file_name().to_string_lossy()
                );
                assert!(
                    used.contains(relative.as_str()),
                    "shaders/{relative} is in no program, so naga never checks it"
                );
            }
        }
    }

    #[test]
    fn every_program_fits_the_default_storage_buffer_limit() {
        // Parameters are storage buffers too (see the module doc): the device asks for wgpu's default
        // limits, so no stage may bind more than those allow.
        let limit = wgpu::Limits::default().max_storage_buffers_per_shader_stage as usize;
        for program in Program::all() {
            let buffers = program
                .groups
                .iter()
                .flat_map(|g| g.bindings)
                .filter(|b| {
                    matches!(
                        b.resource,
                        Resource::Uniform(_) | Resource::Storage(_) | Resource::StorageReadWrite(_)
                    )
                })
                .count();
            assert!(
                buffers <= limit,
                "{} binds {buffers} buffers",
                program.label
            );
        }
    }

    #[test]
    fn declared_bindings_are_the_layouts() {
        for program in Program::all() {
            let (module, _) = parse(&program);
            for (group, layout) in program.groups.iter().enumerate() {
                for (index, b) in layout.bindings.iter().enumerate() {
                    let found = module
                        .global_variables
                        .iter()
                        .find(|(_, v)| v.name.as_deref() == Some(b.name))
                        .map(|(_, v)| v.binding);
                    let expected = naga::ResourceBinding {
                        group: group as u32,
                        binding: index as u32,
                    };
                    assert_eq!(found, Some(Some(expected)), "{}: {}", program.label, b.name);
                }
            }
        }
    }
}

#[cfg(test)]
mod layout_tests {
    use super::Program;
    use crate::frame_data::GpuStruct;

    /// A struct's name, size and (field name, offset) in order.
    type Layout = (&'static str, usize, Vec<(&'static str, usize)>);

    /// A struct's layout, as its declaration gives it.
    fn layout<T: GpuStruct>() -> Layout {
        (T::NAME, std::mem::size_of::<T>(), T::fields())
    }

    /// Every struct the GPU reads, from its Rust declaration; the two the GPU alone fills (their
    /// buffers are only sized and cleared here) by hand.
    fn rust_layouts() -> Vec<Layout> {
        use crate::frame_data::*;
        vec![
            layout::<DirectionalLight>(),
            layout::<Frame>(),
            layout::<Object>(),
            layout::<LocalLight>(),
            layout::<Material>(),
            layout::<Tonemap>(),
            layout::<ShadowCascade>(),
            layout::<Shadows>(),
            layout::<ShadowView>(),
            layout::<Grass>(),
            (
                "Blade",
                BLADE_BYTES as usize,
                vec![("root", 0), ("shape", 16)],
            ),
            (
                "GrassDraw",
                std::mem::size_of::<GrassDraw>(),
                vec![
                    ("vertex_count", 0),
                    ("instance_count", 4),
                    ("first_vertex", 8),
                    ("first_instance", 12),
                ],
            ),
            layout::<DrawArgs>(),
            layout::<LodDraws>(),
            layout::<Terrain>(),
            layout::<Ocean>(),
            layout::<Clouds>(),
            layout::<Rsm>(),
            layout::<OceanMode>(),
            layout::<Sky>(),
        ]
    }

    #[test]
    fn rust_structs_match_the_wgsl_layouts() {
        let mut checked = std::collections::BTreeSet::new();
        for program in [
            Program::forward(true, true),
            Program::shadow_caster(),
            Program::terrain(),
            Program::terrain_lod(),
            Program::grass_generate(),
            Program::ocean_simulate(),
            Program::clouds_resolve(),
            Program::rsm_gather(),
            Program::tonemap(),
            Program::sky_transmittance(),
        ] {
            let source = program.source();
            let module = naga::front::wgsl::parse_str(&source).unwrap();
            for (name, size, fields) in rust_layouts() {
                let Some((_, ty)) = module
                    .types
                    .iter()
                    .find(|(_, t)| t.name.as_deref() == Some(name))
                else {
                    continue;
                };
                let naga::TypeInner::Struct { members, span } = &ty.inner else {
                    panic!("{name} is not a struct")
                };
                assert_eq!(
                    *span as usize, size,
                    "{name}: WGSL size {span}, Rust {size}"
                );
                // Padding is named and split as each language likes (`_pad: [u32; 3]` against
                // three scalars); every other field has the same name and offset on both sides.
                let named = |fields: Vec<(&str, usize)>| -> Vec<(String, usize)> {
                    fields
                        .into_iter()
                        .filter(|(n, _)| !n.starts_with('_'))
                        .map(|(n, o)| (n.to_owned(), o))
                        .collect()
                };
                let wgsl = named(
                    members
                        .iter()
                        .map(|m| (m.name.as_deref().unwrap_or("_"), m.offset as usize))
                        .collect(),
                );
                assert_eq!(wgsl, named(fields), "{name}: fields differ (name, offset)");
                checked.insert(name);
            }
        }
        assert_eq!(
            checked.len(),
            rust_layouts().len(),
            "every struct was found in a program"
        );
    }
}
