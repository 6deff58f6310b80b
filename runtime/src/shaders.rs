//! How a technique declares its shaders: bind-group layouts and programs (each technique's own are
//! in its `shader.rs`; the groups every mesh pass shares, [`FRAME`] and [`MATERIAL`], are here).
//!
//! A [`GroupLayout`] lists its bindings in order (binding number = position); both the wgpu layout and
//! the WGSL declarations are generated from that list, so no binding number is kept in sync by hand.
//! WGSL has no includes: a [`Program`] names the files it is built from (under `shaders/`: its entry
//! points and the variants it picks, such as shadows or none), each file declares what it uses of
//! others with `// import PATH` lines at its top, and the program's source is those files and all they
//! import, each once, followed by the generated declarations ([`Program::resolved_files`]). `build.rs`
//! embeds every file under `shaders/`. Every program (`crate::programs::all`) is validated by naga in a
//! unit test, which also catches a missing import.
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
    /// `var<storage, read_write> NAME: array<atomic<u32>>`, written in the fragment and compute stages
    /// alone (so a vertex-visible group may hold it): the non-finite counters of `common/finite.wgsl`.
    Counters,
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

pub(crate) const fn binding(name: &'static str, resource: Resource) -> Binding {
    Binding { name, resource }
}

/// The bindings of one bind group, numbered by position.
#[derive(Clone, Copy, Debug)]
pub struct GroupLayout {
    pub label: &'static str,
    pub bindings: &'static [Binding],
}

/// Per-frame data and per-object transforms; the light list only when the scene has local lights, last,
/// so a program declared with [`FRAME`] runs in a pipeline laid out with [`FRAME_WITH_LOCAL_LIGHTS`].
pub const FRAME: GroupLayout = GroupLayout {
    label: "frame",
    bindings: &[
        binding("frame", Resource::Uniform("Frame")),
        binding("objects", Resource::Storage("array<Object>")),
        FINITE_COUNTERS,
    ],
};
pub const FRAME_WITH_LOCAL_LIGHTS: GroupLayout = GroupLayout {
    label: "frame.local_lights",
    bindings: &[
        binding("frame", Resource::Uniform("Frame")),
        binding("objects", Resource::Storage("array<Object>")),
        FINITE_COUNTERS,
        binding("local_lights", Resource::Storage("array<LocalLight>")),
    ],
};

/// The non-finite counters (`common/finite.wgsl`), last in every group whose passes clamp to the HDR
/// ceiling.
pub const FINITE_COUNTERS: Binding = binding("finite_counters", Resource::Counters);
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
                Resource::Counters => {
                    format!("var<storage, read_write> {}: array<atomic<u32>>;", b.name)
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
                visibility: match b.resource {
                    Resource::Counters => {
                        visibility & (wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::COMPUTE)
                    }
                    _ => visibility,
                },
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
                    Resource::StorageReadWrite(_) | Resource::Counters => {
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
        crate::shared::bind_group_layout(
            device,
            &wgpu::BindGroupLayoutDescriptor {
                label: Some(self.label),
                entries: &self.entries(visibility),
            },
        )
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

/// A file under `shaders/`: its path there and its text.
pub type ShaderFile = (&'static str, &'static str);

/// `shaders/{path}`; a path that names no file fails the build (every use is a `const`).
pub(crate) const fn shader_file(path: &'static str) -> ShaderFile {
    let mut i = 0;
    while i < SHADER_FILES.len() {
        if same(SHADER_FILES[i].0, path) {
            return SHADER_FILES[i];
        }
        i += 1;
    }
    panic!("no such file under shaders/")
}

/// The WGSL constants shared by every technique whose values Rust uses too, written from the Rust
/// constants so the two never disagree (the WGSL files use them and do not declare them). A
/// technique's own constants are declared in its WGSL and checked against Rust in its `shader.rs`.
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
    ];
    let sites = crate::frame_data::FiniteSite::ALL.map(|site| (site.wgsl_name(), site.index()));
    constants
        .iter()
        .map(|&(name, value)| (name.to_owned(), value))
        .chain(sites)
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
pub(crate) const CONSTANTS: ShaderFile = shader_file("common/constants.wgsl");

/// One shader module: its source files and its bind groups (group number = position).
#[derive(Clone, Debug)]
pub struct Program {
    pub label: &'static str,
    pub files: Vec<ShaderFile>,
    pub groups: Vec<GroupLayout>,
}

impl Program {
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
}

/// The value of the `u32` constant `name` as `program`'s WGSL declares it (for the tests that check a
/// technique's WGSL constants against its Rust ones).
#[cfg(test)]
pub(crate) fn wgsl_constant(program: &Program, name: &str) -> Option<u32> {
    let source = program.source();
    let module = naga::front::wgsl::parse_str(&source).ok()?;
    let (_, constant) = module
        .constants
        .iter()
        .find(|(_, c)| c.name.as_deref() == Some(name))?;
    match module.global_expressions[constant.init] {
        naga::Expression::Literal(naga::Literal::U32(value)) => Some(value),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_frame_group_is_a_prefix_of_the_one_with_local_lights() {
        let names = |g: &GroupLayout| g.bindings.iter().map(|b| b.name).collect::<Vec<_>>();
        let with_lights = names(&FRAME_WITH_LOCAL_LIGHTS);
        assert_eq!(names(&FRAME), with_lights[..FRAME.bindings.len()]);
    }
}
