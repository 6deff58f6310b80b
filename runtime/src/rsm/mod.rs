//! Reflective shadow maps (Dachsbacher and Stamminger 2005): one bounce of the sun's light off the
//! scene's meshes and terrain onto everything the deferred lighting shades.
//!
//! Each frame, after the shadow maps and the G-buffer:
//! - `rsm.map`: the meshes and the terrain seen from the sun, orthographic over `extent_m` around the
//!   camera (snapped to whole texels of a world-fixed grid, like the cascades): per texel the
//!   radiosity of the surface nearest the sun (its illuminance across the beam times its diffuse albedo), its normal and its
//!   depth (`shaders/rsm/map.wgsl`). A texel's flux is that radiosity times its area across the beam,
//!   the same for every texel of an orthographic view (the original's RSM left that area out, then
//!   hid the error under a 0.4 gain and a clamp to 1; nothing is scaled or clamped here). Drawn again
//!   only when the camera or the sun moves.
//! - `rsm.gather` (compute, `shaders/rsm/gather.wgsl`): at `1 / resolution_divisor` of the frame's
//!   resolution, the irradiance at each pixel's surface from `samples` texels of the paper's pattern
//!   within `radius_m` of the surface's projection (density falling and weight growing outward, the
//!   estimate unbiased within the radius), the pattern turned per pixel.
//!   Then (`blur`) a geometry-aware blur at that resolution, nine pixels across then down
//!   (`shaders/rsm/blur.wgsl`), which averages the neighbours' differently turned patterns.
//! - `rsm.resolve` (compute, `shaders/rsm/resolve.wgsl`): a geometry-aware filter and upsample to the
//!   full resolution (tent over two gathered pixels, weighted by plane distance and normals), which the
//!   deferred lighting reflects by each surface's diffuse lobe (`shaders/lighting/indirect.wgsl`).
//!
//! The bounce is measured against `reference::rsm`'s brute force, which gathers every texel of the same
//! map read back ([`Rsm::read_map`]). Made only when the sun casts shadows onto meshes and
//! [`RsmSettings::enabled`]; without, nothing of it exists and the lighting is built without its
//! read. What the bounce leaves out: grass does not reflect into the map (it receives), point and spot
//! lights have no map, and, as in the paper, the bounce is not shadowed.

pub mod shader;

use glam::{DVec3, Vec3};

use crate::Gpu;
use crate::camera::Camera;
use crate::frame::FrameBuffers;
use crate::gbuffer::{self, Targets as GBufferTargets};
use crate::gpu::storage_target;
use crate::scene::Draw;
use crate::scene::GpuScene;
use crate::shaders::Program;
use crate::shadows::cascades::SunView;
use crate::shadows::pass::{Caster, casting_draws};
use shader::MAX_RSM_SAMPLES;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RsmSettings {
    /// False: no bounce light, and nothing of it allocated.
    pub enabled: bool,
    /// Texels across the map (16 to 4096).
    pub resolution: u32,
    /// The map's width and height around the camera, metres (at least a millimetre).
    pub extent_m: f32,
    /// Gather samples per gathered pixel (0 to [`MAX_RSM_SAMPLES`]; 0 gathers nothing).
    pub samples: u32,
    /// The gather's radius around a surface's projection into the map, metres.
    pub radius_m: f32,
    /// Full-resolution pixels per gathered pixel along each axis (1 to 8).
    pub resolution_divisor: u32,
    /// Blur the gathered bounce at its resolution (geometry-aware, nine pixels across then down)
    /// before the upsample.
    pub blur: bool,
}

impl Default for RsmSettings {
    /// A 512-texel map over 40 m (8 cm texels), 64 samples within 8 m, gathered at a third of the
    /// resolution along each axis and blurred (the report's `rsm` section: 4.0% relative L1, against
    /// 3.3% at a half for more than twice the gathered pixels, 4.7% at a quarter).
    fn default() -> Self {
        RsmSettings {
            enabled: true,
            resolution: 512,
            extent_m: 40.0,
            samples: 64,
            radius_m: 8.0,
            resolution_divisor: 3,
            blur: true,
        }
    }
}

impl RsmSettings {
    /// The settings the passes run with: every value within its documented range.
    fn clamped(&self) -> Self {
        RsmSettings {
            resolution: self.resolution.clamp(16, 4096),
            extent_m: self.extent_m.max(1e-3),
            samples: self.samples.min(MAX_RSM_SAMPLES as u32),
            radius_m: self.radius_m.max(0.0),
            resolution_divisor: self.resolution_divisor.clamp(1, 8),
            ..*self
        }
    }
}

/// The gather pattern of `count` samples (Dachsbacher and Stamminger 2005): polar coordinates
/// `(xi1, 2 pi xi2)` in the unit disc, `xi1` stratified and `xi2` van der Corput's sequence, so the
/// density falls as `1 / r`; each sample weighs `2 pi xi1 / count` of the disc (x, y offset; z weight;
/// the weights sum to the disc's area, pi). `reference::rsm::pattern` is the same in f64.
pub fn pattern(count: u32) -> Vec<[f32; 4]> {
    let n = f64::from(count);
    (0..count)
        .map(|i| {
            let r = (f64::from(i) + 0.5) / n;
            let turn = f64::from(i.reverse_bits()) / 4_294_967_296.0;
            let (s, c) = (std::f64::consts::TAU * turn).sin_cos();
            [r * c, r * s, std::f64::consts::TAU * r / n, 0.0].map(|v| v as f32)
        })
        .collect()
}

/// The map's view this frame: over the sphere of radius `extent / 2` centred a quarter of the extent
/// ahead of the camera (more of the map where the camera looks).
fn map_view(camera: &Camera, to_sun: Vec3, settings: &RsmSettings) -> SunView {
    let radius = 0.5 * f64::from(settings.extent_m);
    let to_sun = to_sun.as_dvec3().try_normalize().unwrap_or(DVec3::Y);
    let centre = camera.position + camera.forward().as_dvec3() * (0.5 * radius);
    SunView::around(
        camera.position,
        centre,
        radius,
        f64::from(settings.resolution),
        to_sun,
        // Casters as far toward the sun as the map is wide.
        2.0 * radius,
    )
}

/// The uniform's pattern array: `settings`' samples, the rest zero.
fn pattern_array(settings: &RsmSettings) -> [[f32; 4]; MAX_RSM_SAMPLES] {
    let mut samples = [[0.0; 4]; MAX_RSM_SAMPLES];
    for (slot, sample) in samples.iter_mut().zip(pattern(settings.samples)) {
        *slot = sample;
    }
    samples
}

/// The frame's uniform: `view` of the map under a sun of pre-exposed `illuminance`, gathered at
/// `low` pixels for a frame of `full`, with the pattern `samples` ([`pattern_array`]).
fn uniform(
    settings: &RsmSettings,
    view: &SunView,
    illuminance: Vec3,
    (low, full): ((u32, u32), (u32, u32)),
    samples: &[[f32; 4]; MAX_RSM_SAMPLES],
) -> shader::Rsm {
    let texel = view.texel as f32;
    shader::Rsm {
        clip_from_world: view.clip_from_world.to_cols_array_2d(),
        world_from_clip: view.clip_from_world.inverse().to_cols_array_2d(),
        illuminance: illuminance.max(Vec3::ZERO).to_array(),
        texel_area_m2: texel * texel,
        radius_texels: settings.radius_m / texel,
        min_distance_m: texel.max(1e-3),
        _pad0: [0.0; 2],
        resolution: settings.resolution,
        sample_count: settings.samples,
        resolution_divisor: settings.resolution_divisor,
        _pad1: 0,
        low_size: [low.0, low.1],
        full_size: [full.0, full.1],
        samples: *samples,
    }
}

const RADIOSITY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
const NORMAL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg16Float;
const DEPTH_FORMAT: wgpu::TextureFormat = gbuffer::DEPTH_FORMAT;

/// The map's colour targets (radiosity, normal; `RsmOut` of `shaders/rsm/uniform.wgsl`), for every
/// pipeline drawing into it; its depth is [`gbuffer::DEPTH_FORMAT`].
pub const MAP_TARGETS: [Option<wgpu::ColorTargetState>; 2] = [
    Some(wgpu::ColorTargetState {
        format: RADIOSITY_FORMAT,
        blend: None,
        write_mask: wgpu::ColorWrites::ALL,
    }),
    Some(wgpu::ColorTargetState {
        format: NORMAL_FORMAT,
        blend: None,
        write_mask: wgpu::ColorWrites::ALL,
    }),
];

/// Something beyond the pack's meshes that reflects the sun into the map (the terrain).
pub trait RsmCaster {
    /// Draws into the map's pass (begun, nothing bound): `frame_group` is the frame's group 0,
    /// `view_group` the map's view (group 3 after material and the caster's own).
    fn draw_rsm(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        scene: &GpuScene,
        frame_group: &wgpu::BindGroup,
        view_group: &wgpu::BindGroup,
    );
}

/// The map: radiosity, normal and depth per texel.
struct Map {
    radiosity: wgpu::Texture,
    normal: wgpu::Texture,
    depth: wgpu::Texture,
    views: [wgpu::TextureView; 3],
}

impl Map {
    fn new(device: &wgpu::Device, resolution: u32) -> Self {
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC;
        let size = (resolution, resolution);
        let t = |label, format| crate::gpu::texture_2d(device, label, size, format, usage);
        let radiosity = t("rsm.radiosity", RADIOSITY_FORMAT);
        let normal = t("rsm.normal", NORMAL_FORMAT);
        let depth = t("rsm.depth", DEPTH_FORMAT);
        let views = [&radiosity, &normal, &depth].map(|t| t.create_view(&Default::default()));
        Map {
            radiosity,
            normal,
            depth,
            views,
        }
    }

    fn bytes(&self) -> u64 {
        let size = self.radiosity.size();
        u64::from(size.width) * u64::from(size.height) * (8 + 4 + 4)
    }
}

/// The frame-sized targets: the gathered irradiance and the blur's half-way result (reduced), the
/// resolved irradiance (full).
struct Targets {
    low: (u32, u32),
    full: (u32, u32),
    gathered: wgpu::TextureView,
    blurred: wgpu::TextureView,
    indirect: wgpu::TextureView,
}

impl Targets {
    fn new(device: &wgpu::Device, full: (u32, u32), divisor: u32) -> Self {
        let low = (full.0.div_ceil(divisor), full.1.div_ceil(divisor));
        Targets {
            low,
            full,
            gathered: storage_target(device, "rsm.gathered", low),
            blurred: storage_target(device, "rsm.blurred", low),
            indirect: storage_target(device, "rsm.indirect", full),
        }
    }

    /// Two reduced targets and one full one, 8 bytes a pixel.
    fn bytes(&self) -> u64 {
        let pixels = |(w, h): (u32, u32)| u64::from(w) * u64::from(h);
        (2 * pixels(self.low) + pixels(self.full)) * 8
    }
}

/// The compute passes' groups (rebuilt with the targets).
struct Groups {
    gather: wgpu::BindGroup,
    /// Across (gathered to blurred), then down (blurred to gathered).
    blur: [wgpu::BindGroup; 2],
    resolve: wgpu::BindGroup,
    /// What the deferred lighting reads.
    lighting: wgpu::BindGroup,
}

/// The last frame's map as the CPU reads it back (camera-relative world space of that frame).
#[derive(Clone, Debug)]
pub struct MapReadback {
    pub resolution: u32,
    /// One texel's width across the sun's beam, metres.
    pub texel_m: f32,
    /// The nearest a texel is taken to be from a receiver, metres.
    pub min_distance_m: f32,
    /// Every texel a surface was drawn into: position, unit normal, flux (pre-exposed), and its
    /// (column, row).
    pub texels: Vec<MapTexel>,
}

#[derive(Clone, Copy, Debug)]
pub struct MapTexel {
    pub position: Vec3,
    pub normal: Vec3,
    pub flux: Vec3,
    pub texel: [u32; 2],
}

/// The layouts and fixed resources every group is made from.
struct Bindings {
    uniform: wgpu::Buffer,
    gather: wgpu::BindGroupLayout,
    blur: wgpu::BindGroupLayout,
    resolve: wgpu::BindGroupLayout,
    lighting: wgpu::BindGroupLayout,
}

impl Bindings {
    fn groups(
        &self,
        device: &wgpu::Device,
        map: &Map,
        targets: &Targets,
        frame: FrameBuffers<'_>,
        gbuffer: &GBufferTargets,
    ) -> Groups {
        let view = wgpu::BindingResource::TextureView;
        let [radiosity, normal, depth] = &map.views;
        let gbuffer_normal = &gbuffer.color[1];
        let gather = shader::RSM_GATHER.bind_group(
            device,
            &self.gather,
            &[
                self.uniform.as_entire_binding(),
                frame.uniform.as_entire_binding(),
                view(&gbuffer.depth),
                view(gbuffer_normal),
                view(radiosity),
                view(normal),
                view(depth),
                view(&targets.gathered),
                frame.finite_counters.as_entire_binding(),
            ],
        );
        let blur = |from: &wgpu::TextureView, to: &wgpu::TextureView| {
            shader::RSM_BLUR.bind_group(
                device,
                &self.blur,
                &[
                    self.uniform.as_entire_binding(),
                    frame.uniform.as_entire_binding(),
                    view(&gbuffer.depth),
                    view(gbuffer_normal),
                    wgpu::BindingResource::TextureView(from),
                    wgpu::BindingResource::TextureView(to),
                ],
            )
        };
        let blur = [
            blur(&targets.gathered, &targets.blurred),
            blur(&targets.blurred, &targets.gathered),
        ];
        let resolve = shader::RSM_RESOLVE.bind_group(
            device,
            &self.resolve,
            &[
                self.uniform.as_entire_binding(),
                frame.uniform.as_entire_binding(),
                view(&gbuffer.depth),
                view(gbuffer_normal),
                view(&targets.gathered),
                view(&targets.indirect),
            ],
        );
        let lighting = shader::LIGHTING_INDIRECT.bind_group(
            device,
            &self.lighting,
            &[view(&targets.indirect)],
        );
        Groups {
            gather,
            blur,
            resolve,
            lighting,
        }
    }
}

/// The frame's bounce light, as [`Rsm::record_gather`] leaves it: the resolved irradiance at full
/// resolution, bound as the group `LIGHTING_INDIRECT` the deferred lighting reads.
#[derive(Clone, Copy)]
pub struct BounceLight<'a> {
    pub group: &'a wgpu::BindGroup,
}

pub struct Rsm {
    settings: RsmSettings,
    /// The gather pattern as the uniform holds it (made once: it depends on the settings alone).
    samples: [[f32; 4]; MAX_RSM_SAMPLES],
    bindings: Bindings,
    view_layout: wgpu::BindGroupLayout,
    view_group: wgpu::BindGroup,
    map_pipeline: wgpu::RenderPipeline,
    gather: wgpu::ComputePipeline,
    /// Across, then down.
    blur: [wgpu::ComputePipeline; 2],
    resolve: wgpu::ComputePipeline,
    map: Map,
    targets: Targets,
    groups: Groups,
    casters: Vec<Caster>,
    /// This frame's casters inside the map's view (empty when the map holds this view already).
    draws: Vec<Draw>,
    /// The camera, sun and illuminance the map was last drawn for.
    contents: Option<(Camera, Vec3, Vec3)>,
    /// This frame's view of the map and its uniform.
    frame: Option<(SunView, shader::Rsm)>,
}

impl Rsm {
    /// The bounce light of `scene`, or `None` when the settings turn it off, the sun does not cast
    /// (`sun_casts`) or nothing would reflect it. `frame_layout` and `frame_uniform` are the frame's
    /// group 0 layout and uniform; `gbuffer` the G-buffer of a frame of `size`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        device: &wgpu::Device,
        scene: &GpuScene,
        settings: &RsmSettings,
        sun_casts: bool,
        frame_layout: &wgpu::BindGroupLayout,
        frame: FrameBuffers<'_>,
        gbuffer: &GBufferTargets,
        size: (u32, u32),
    ) -> Option<Self> {
        let settings = settings.clamped();
        if !settings.enabled || !sun_casts {
            return None;
        }
        let casters: Vec<Caster> = casting_draws(scene)
            .map(|d| Caster::new(d, scene))
            .collect();
        if casters.is_empty() {
            return None;
        }
        let uniform = crate::gpu::buffer(
            device,
            "rsm.uniform",
            std::mem::size_of::<shader::Rsm>() as u64,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        );
        let view_layout = shader::RSM_VIEW.create(device, wgpu::ShaderStages::VERTEX_FRAGMENT);
        let view_group =
            shader::RSM_VIEW.bind_group(device, &view_layout, &[uniform.as_entire_binding()]);
        let map_pipeline = gbuffer::mesh_pipeline_stages(
            device,
            &Program::rsm_map(),
            &[frame_layout, &scene.material_layout, &view_layout],
            ("vs_rsm", "fs_rsm"),
            &MAP_TARGETS,
        );
        let bindings = Bindings {
            uniform,
            gather: shader::RSM_GATHER.create(device, wgpu::ShaderStages::COMPUTE),
            blur: shader::RSM_BLUR.create(device, wgpu::ShaderStages::COMPUTE),
            resolve: shader::RSM_RESOLVE.create(device, wgpu::ShaderStages::COMPUTE),
            lighting: shader::LIGHTING_INDIRECT.create(device, wgpu::ShaderStages::FRAGMENT),
        };
        let gather =
            Program::rsm_gather().compute_pipeline(device, &[&bindings.gather], "cs_gather");
        let blur = ["cs_blur_across", "cs_blur_down"]
            .map(|entry| Program::rsm_blur().compute_pipeline(device, &[&bindings.blur], entry));
        let resolve =
            Program::rsm_resolve().compute_pipeline(device, &[&bindings.resolve], "cs_resolve");
        let map = Map::new(device, settings.resolution);
        let targets = Targets::new(device, size, settings.resolution_divisor);
        let groups = bindings.groups(device, &map, &targets, frame, gbuffer);
        Some(Rsm {
            settings,
            samples: pattern_array(&settings),
            bindings,
            view_layout,
            view_group,
            map_pipeline,
            gather,
            blur,
            resolve,
            map,
            targets,
            groups,
            casters,
            draws: Vec::new(),
            contents: None,
            frame: None,
        })
    }

    pub fn settings(&self) -> &RsmSettings {
        &self.settings
    }

    /// The layout of the map's view group, for other casters' pipelines ([`RsmCaster`]).
    pub fn view_layout(&self) -> &wgpu::BindGroupLayout {
        &self.view_layout
    }

    /// The layout of the group the deferred lighting reads ([`BounceLight`]).
    pub fn lighting_layout(&self) -> &wgpu::BindGroupLayout {
        &self.bindings.lighting
    }

    /// Bytes of textures and buffers the bounce light holds.
    pub fn gpu_bytes(&self) -> u64 {
        self.map.bytes() + self.targets.bytes() + std::mem::size_of::<shader::Rsm>() as u64
    }

    /// Follows the frame's new size (new targets over the new G-buffer).
    pub fn resize(
        &mut self,
        device: &wgpu::Device,
        size: (u32, u32),
        frame: FrameBuffers<'_>,
        gbuffer: &GBufferTargets,
    ) {
        self.targets = Targets::new(device, size, self.settings.resolution_divisor);
        self.groups = self
            .bindings
            .groups(device, &self.map, &self.targets, frame, gbuffer);
    }

    /// Forgets what the map holds, so the next frame draws it again (the casters' meshes or textures
    /// changed: [`crate::residency`]).
    pub fn invalidate(&mut self) {
        self.contents = None;
    }

    /// This frame's map view and uniform for `camera` under the sun toward `to_sun` of pre-exposed
    /// illuminance `illuminance` (zero: no bounce). The map is drawn again only when one of them
    /// changed.
    pub fn prepare(
        &mut self,
        queue: &wgpu::Queue,
        camera: &Camera,
        to_sun: Vec3,
        illuminance: Vec3,
    ) {
        let view = map_view(camera, to_sun, &self.settings);
        let data = uniform(
            &self.settings,
            &view,
            illuminance,
            (self.targets.low, self.targets.full),
            &self.samples,
        );
        queue.write_buffer(&self.bindings.uniform, 0, bytemuck::bytes_of(&data));
        let contents = (*camera, to_sun, illuminance);
        self.draws.clear();
        if self.contents != Some(contents) {
            self.contents = Some(contents);
            let m = view.clip_from_world.as_dmat4();
            self.draws.extend(
                self.casters
                    .iter()
                    .filter(|c| c.visible(&m, camera.position))
                    .map(|c| c.draw),
            );
            // An empty view still clears the map.
            if self.draws.is_empty() {
                self.contents = None;
            }
        }
        self.frame = Some((view, data));
    }

    /// Draws the map (when [`Rsm::prepare`] found it changed): the meshes, then `casters`;
    /// `frame_group` is the frame's group 0.
    /// Whether this frame draws the map (it is drawn again only when the view or the casters change).
    pub fn draws_map(&self) -> bool {
        self.contents.is_none() || !self.draws.is_empty()
    }

    pub fn record_map(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        scene: &GpuScene,
        casters: &[&dyn RsmCaster],
        frame_group: &wgpu::BindGroup,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        if !self.draws_map() {
            return;
        }
        let [radiosity, normal, depth] = &self.map.views;
        let clear = wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("rsm.map"),
            color_attachments: &[
                Some(crate::gpu::attachment(radiosity, clear)),
                Some(crate::gpu::attachment(normal, clear)),
            ],
            depth_stencil_attachment: Some(crate::gpu::depth_attachment(
                depth,
                wgpu::LoadOp::Clear(0.0),
            )),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.map_pipeline);
        pass.set_bind_group(0, frame_group, &[]);
        pass.set_bind_group(2, &self.view_group, &[]);
        gbuffer::draw_meshes(&mut pass, scene, &self.draws);
        for caster in casters {
            caster.draw_rsm(&mut pass, scene, frame_group, &self.view_group);
        }
    }

    /// Records the gather, the blur and the resolve (after the G-buffer, before the deferred
    /// lighting), which give this frame's bounce light.
    pub fn record_gather(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) -> BounceLight<'_> {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("rsm.gather"),
            timestamp_writes: timestamps,
        });
        let (low, full) = (self.targets.low, self.targets.full);
        pass.set_pipeline(&self.gather);
        pass.set_bind_group(0, &self.groups.gather, &[]);
        pass.dispatch_workgroups(low.0.div_ceil(8), low.1.div_ceil(8), 1);
        if self.settings.blur {
            for (pipeline, group) in self.blur.iter().zip(&self.groups.blur) {
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, group, &[]);
                pass.dispatch_workgroups(low.0.div_ceil(8), low.1.div_ceil(8), 1);
            }
        }
        pass.set_pipeline(&self.resolve);
        pass.set_bind_group(0, &self.groups.resolve, &[]);
        pass.dispatch_workgroups(full.0.div_ceil(8), full.1.div_ceil(8), 1);
        BounceLight {
            group: &self.groups.lighting,
        }
    }

    /// The last frame's map, read back (waits for the GPU); empty before the first frame.
    pub fn read_map(&self, gpu: &Gpu) -> MapReadback {
        let resolution = self.settings.resolution;
        let Some((view, data)) = &self.frame else {
            return MapReadback {
                resolution,
                texel_m: 0.0,
                min_distance_m: 0.0,
                texels: Vec::new(),
            };
        };
        let read = |t: &wgpu::Texture, bytes| crate::capture::read_texture(gpu, t, bytes);
        let (radiosity, normal, depth) = (
            read(&self.map.radiosity, 8),
            read(&self.map.normal, 4),
            read(&self.map.depth, 4),
        );
        let half = |b: &[u8], k: usize| half::f16::from_le_bytes([b[2 * k], b[2 * k + 1]]).to_f32();
        let world_from_clip = view.clip_from_world.inverse();
        let area = data.texel_area_m2;
        let mut texels = Vec::new();
        for row in 0..resolution {
            for column in 0..resolution {
                let k = (row * resolution + column) as usize;
                let d = f32::from_le_bytes(depth[4 * k..4 * k + 4].try_into().expect("4 bytes"));
                if d <= 0.0 {
                    continue;
                }
                let uv = (Vec3::new(column as f32, row as f32, 0.0) + 0.5) / resolution as f32;
                let ndc = Vec3::new(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, d);
                let r = &radiosity[8 * k..8 * k + 8];
                texels.push(MapTexel {
                    position: world_from_clip.project_point3(ndc),
                    normal: gbuffer::oct_decode(
                        half(&normal[4 * k..], 0),
                        half(&normal[4 * k..], 1),
                    ),
                    flux: Vec3::new(half(r, 0), half(r, 1), half(r, 2)) * area,
                    texel: [column, row],
                });
            }
        }
        MapReadback {
            resolution,
            texel_m: view.texel as f32,
            min_distance_m: data.min_distance_m,
            texels,
        }
    }

    /// The last frame's resolved bounce irradiance (pre-exposed), row-major over the frame.
    pub fn read_indirect(&self, gpu: &Gpu) -> Vec<[f32; 4]> {
        crate::capture::read_hdr(gpu, self.targets.indirect.texture())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pattern_is_the_reference_one() {
        for count in [0u32, 1, 16, 64, 256] {
            let ours = pattern(count);
            let reference = reference::rsm::pattern(count);
            assert_eq!(ours.len(), reference.len());
            for (a, b) in ours.iter().zip(&reference) {
                let expected = [b.offset[0], b.offset[1], b.weight];
                for (x, y) in a.iter().zip(expected) {
                    assert!((f64::from(*x) - y).abs() < 1e-6, "{count}: {a:?} {b:?}");
                }
            }
        }
    }

    #[test]
    fn the_uniform_holds_the_texel_area_and_no_nan_at_the_extremes() {
        let camera = Camera::default();
        for (extent, samples, sun) in [
            (40.0, 64, Vec3::new(0.3, 0.8, 0.1)),
            // No extent at all, no samples, the sun on the horizon or straight up or nowhere.
            (0.0, 0, Vec3::new(1.0, 1e-4, 0.0)),
            (40.0, 1000, Vec3::Y),
            (1e6, 64, Vec3::ZERO),
        ] {
            let settings = RsmSettings {
                extent_m: extent,
                samples,
                ..RsmSettings::default()
            }
            .clamped();
            let view = map_view(&camera, sun, &settings);
            let pattern = pattern_array(&settings);
            let data = uniform(
                &settings,
                &view,
                Vec3::splat(2.5),
                ((4, 4), (8, 8)),
                &pattern,
            );
            let floats = bytemuck::cast_slice::<_, f32>(std::slice::from_ref(&data));
            assert!(
                floats.iter().all(|v| v.is_finite()),
                "{extent} {samples} {sun}"
            );
            let texel = settings.extent_m / settings.resolution as f32;
            assert!((data.texel_area_m2 - texel * texel).abs() <= 1e-6 * texel * texel);
            assert!(data.sample_count <= MAX_RSM_SAMPLES as u32);
        }
    }
}
