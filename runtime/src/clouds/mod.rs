//! The cloud layer: a ray march through the baked noise at reduced resolution, resolved over time and
//! upsampled over the frame.
//!
//! At start the pack's shape volume, detail volume and weather map become two 3D textures and a 2D one
//! (sampled trilinearly, tiling). Each frame, after the sky's background (so the clouds lie over the
//! sky and over distant surfaces, and under the forward pass):
//! - `clouds.march` (compute, `shaders/clouds/march.wgsl`): a ray per block of `resolution_divisor^2`
//!   pixels through the layer up to the scene's surface, steps growing with distance, jittered per
//!   pixel and frame, a light march toward the sun at each sample (`shaders/clouds/common.wgsl`), and
//!   with a sky the air in front of the clouds;
//! - `clouds.resolve` (compute): reprojects last frame's result at the clouds' distance, clamps it to
//!   this frame's neighbourhood and blends (a ping-pong pair of history targets);
//! - `clouds.composite` (full screen): the joint bilateral upsample, blended over the HDR target.
//!
//! Created only when the pack has clouds and the settings do not turn them off; without, nothing of
//! this exists.

pub mod shader;
pub mod shadow;

use glam::{DVec3, Mat4, Vec3};

use crate::Gpu;
use crate::camera::Camera;
use crate::frame::FrameBuffers;
use crate::frame_data;
use crate::gpu::{buffer, read_buffer};
use crate::shaders::Program;
use formats::clouds::Clouds as CloudsFile;
use formats::pack::{CloudLayer, CloudNoise};

/// The ambient's harmonics: 9 RGB coefficients as vec4.
const AMBIENT_BYTES: u64 = 9 * 16;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CloudSettings {
    /// False: no clouds even where the pack has them.
    pub enabled: bool,
    /// Full-resolution pixels per low-resolution pixel along each axis (1 to 8).
    pub resolution_divisor: u32,
    /// Steps of the view march along each ray's span through the layer.
    pub steps: u32,
    /// Steps of the light march toward the sun, each twice the last.
    pub light_steps: u32,
    /// Length of the light march (m).
    pub light_distance_m: f32,
    /// Distance the step growth starts from (m): rays starting nearer step as if from here.
    pub near_step_m: f32,
    /// Longest step over the shortest along a ray, at most.
    pub max_step_growth: f32,
    /// Longest path marched through the layer from where a ray enters it (m).
    pub max_distance_m: f32,
    /// Frames the temporal resolve remembers at most (1: none, every frame stands alone).
    pub history_frames: u32,
    /// Jitter the steps per pixel and frame (off: each sample at its step's middle).
    pub jitter: bool,
    /// The shadow the layer casts on what lies below it.
    pub shadow: shadow::CloudShadowSettings,
    /// The layer dims the sky's ambient below it (and adds its own light to it), with a sky:
    /// `clouds.ambient`, 256 directions marched whenever the sun, the camera or the time moves.
    pub ambient: bool,
}

impl Default for CloudSettings {
    fn default() -> Self {
        CloudSettings {
            enabled: true,
            resolution_divisor: 2,
            steps: 96,
            light_steps: 6,
            light_distance_m: 1500.0,
            near_step_m: 100.0,
            max_step_growth: 16.0,
            max_distance_m: 120_000.0,
            history_frames: 16,
            jitter: true,
            shadow: shadow::CloudShadowSettings::default(),
            ambient: true,
        }
    }
}

/// The pack's noise as textures, and the sampler that tiles them.
pub struct NoiseTextures {
    shape: wgpu::TextureView,
    detail: wgpu::TextureView,
    weather: wgpu::TextureView,
    sampler: wgpu::Sampler,
    pub bytes: u64,
}

fn upload(
    gpu: &Gpu,
    label: &str,
    size: wgpu::Extent3d,
    dimension: wgpu::TextureDimension,
    format: wgpu::TextureFormat,
    texel_bytes: u32,
    bytes: &[u8],
) -> wgpu::TextureView {
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    gpu.queue.write_texture(
        texture.as_image_copy(),
        bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(size.width * texel_bytes),
            rows_per_image: Some(size.height),
        },
        size,
    );
    texture.create_view(&Default::default())
}

impl NoiseTextures {
    /// Uploads `noise` (the layout `formats::pack::CloudLayer` documents) from the mapping.
    pub fn upload(gpu: &Gpu, file: &CloudsFile, noise: &CloudNoise<'_>) -> Self {
        let cube = |n: u32| wgpu::Extent3d {
            width: n,
            height: n,
            depth_or_array_layers: n,
        };
        let d3 = wgpu::TextureDimension::D3;
        let r8 = wgpu::TextureFormat::R8Unorm;
        let shape = upload(
            gpu,
            "clouds.shape",
            cube(file.shape_size),
            d3,
            r8,
            1,
            noise.shape,
        );
        let detail = upload(
            gpu,
            "clouds.detail",
            cube(file.detail_size),
            d3,
            r8,
            1,
            noise.detail,
        );
        let weather = upload(
            gpu,
            "clouds.weather",
            wgpu::Extent3d {
                width: file.weather_size,
                height: file.weather_size,
                depth_or_array_layers: 1,
            },
            wgpu::TextureDimension::D2,
            wgpu::TextureFormat::Rg8Unorm,
            2,
            noise.weather,
        );
        let sampler = gpu.device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("clouds.noise"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            address_mode_w: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        NoiseTextures {
            shape,
            detail,
            weather,
            sampler,
            bytes: (noise.shape.len() + noise.detail.len() + noise.weather.len()) as u64,
        }
    }

    fn resources(&self) -> [wgpu::BindingResource<'_>; 4] {
        [
            wgpu::BindingResource::TextureView(&self.shape),
            wgpu::BindingResource::TextureView(&self.detail),
            wgpu::BindingResource::TextureView(&self.weather),
            wgpu::BindingResource::Sampler(&self.sampler),
        ]
    }
}

/// Where the camera is this frame and was last frame, for the uniform.
#[derive(Clone, Copy, Debug)]
pub struct CloudView {
    /// World position (m).
    pub position: DVec3,
    /// Clip space from camera-relative world space.
    pub clip_from_world: Mat4,
}

/// The layer as the shaders see it: its file, the march's settings and the planet it curves over.
#[derive(Clone, Debug, PartialEq)]
pub struct LayerModel {
    pub file: CloudsFile,
    pub settings: CloudSettings,
    pub planet_radius_m: f64,
}

impl LayerModel {
    /// The uniform for a camera at `view` after `time_s` seconds of wind, with `previous` the last
    /// frame's view when its history holds (None: no history), on a low-resolution target of `low`
    /// pixels; `frame` numbers the frame (for the jitter).
    pub fn uniform(
        &self,
        view: &CloudView,
        previous: Option<&CloudView>,
        time_s: f64,
        low: (u32, u32),
        frame: u64,
    ) -> shader::Clouds {
        let (file, settings) = (&self.file, &self.settings);
        let camera = view.position.to_array();
        let origin = |scale: f64| file.noise_origin(camera, time_s, scale).map(|v| v as f32);
        // The weather map lies on the ground plane (x, z).
        let weather = origin(file.weather_scale_m);
        let (previous_clip, delta) = match previous {
            Some(p) => (p.clip_from_world, (view.position - p.position).as_vec3()),
            None => (view.clip_from_world, Vec3::ZERO),
        };
        let jitter = (frame as f64 * 0.618_033_988_749_895).fract() as f32;
        shader::Clouds {
            bottom_m: file.bottom_m as f32,
            top_m: file.top_m as f32,
            planet_radius_m: self.planet_radius_m as f32,
            camera_altitude_m: view.position.y.max(0.0) as f32,
            coverage: file.coverage as f32,
            cloud_type: file.cloud_type as f32,
            extinction_per_m: file.extinction_per_m as f32,
            albedo: file.albedo as f32,
            g_forward: file.phase_forward as f32,
            g_backward: file.phase_backward as f32,
            forward_weight: file.phase_blend as f32,
            detail_strength: file.detail_strength as f32,
            shape_per_m: (1.0 / file.shape_scale_m) as f32,
            detail_per_m: (1.0 / file.detail_scale_m) as f32,
            weather_per_m: (1.0 / file.weather_scale_m) as f32,
            max_distance_m: settings.max_distance_m.max(1.0),
            shape_origin: origin(file.shape_scale_m),
            light_march_m: settings.light_distance_m.max(0.0),
            detail_origin: origin(file.detail_scale_m),
            near_step_m: settings.near_step_m.max(1.0),
            weather_origin: [weather[0], weather[2]],
            jitter,
            max_step_growth: settings.max_step_growth.max(1.0),
            view_steps: settings.steps.max(1),
            light_steps: settings.light_steps.clamp(1, 16),
            low_size: [low.0, low.1],
            resolution_divisor: settings.resolution_divisor.clamp(1, 8),
            history_valid: u32::from(previous.is_some()),
            history_frames: settings.history_frames.max(1),
            jitter_steps: u32::from(settings.jitter),
            previous_clip_from_world: previous_clip.to_cols_array_2d(),
            camera_delta: delta.to_array(),
            _pad: 0.0,
        }
    }
}

fn low_target(device: &wgpu::Device, label: &str, size: (u32, u32)) -> wgpu::TextureView {
    crate::gpu::texture_2d(
        device,
        label,
        size,
        wgpu::TextureFormat::Rgba16Float,
        wgpu::TextureUsages::STORAGE_BINDING | wgpu::TextureUsages::TEXTURE_BINDING,
    )
    .create_view(&Default::default())
}

/// The low-resolution targets: this frame's march (radiance and transmittance; the clouds' and the
/// surface's distance in km) and the two histories (resolved clouds; their distance and frame count).
struct Targets {
    size: (u32, u32),
    march: wgpu::TextureView,
    march_depth: wgpu::TextureView,
    history: [wgpu::TextureView; 2],
    history_depth: [wgpu::TextureView; 2],
}

impl Targets {
    fn new(device: &wgpu::Device, full: (u32, u32), divisor: u32) -> Self {
        let size = (full.0.div_ceil(divisor), full.1.div_ceil(divisor));
        let t = |label| low_target(device, label, size);
        Targets {
            size,
            march: t("clouds.march"),
            march_depth: t("clouds.march_depth"),
            history: [t("clouds.history0"), t("clouds.history1")],
            history_depth: [t("clouds.history_depth0"), t("clouds.history_depth1")],
        }
    }

    fn bytes(&self) -> u64 {
        u64::from(self.size.0) * u64::from(self.size.1) * 8 * 6
    }
}

/// The bind groups that name the targets and the scene's depth (rebuilt with them).
struct Groups {
    march: wgpu::BindGroup,
    /// Resolve `i` reads history `i` and writes history `1 - i`.
    resolve: [wgpu::BindGroup; 2],
    /// Composite `i` reads history `i`.
    composite: [wgpu::BindGroup; 2],
}

/// What every bind group of the passes is made from, besides the targets and the frame's buffers.
struct Bindings {
    march: wgpu::BindGroupLayout,
    resolve: wgpu::BindGroupLayout,
    composite: wgpu::BindGroupLayout,
    noise: NoiseTextures,
    uniform: wgpu::Buffer,
    history_sampler: wgpu::Sampler,
}

impl Bindings {
    fn groups(
        &self,
        device: &wgpu::Device,
        t: &Targets,
        frame: FrameBuffers<'_>,
        depth: &wgpu::TextureView,
    ) -> Groups {
        let view = wgpu::BindingResource::TextureView;
        let [shape, detail, weather, sampler] = self.noise.resources();
        let march = shader::CLOUDS_MARCH.bind_group(
            device,
            &self.march,
            &[
                self.uniform.as_entire_binding(),
                frame.uniform.as_entire_binding(),
                shape,
                detail,
                weather,
                sampler,
                view(depth),
                view(&t.march),
                view(&t.march_depth),
                frame.finite_counters.as_entire_binding(),
            ],
        );
        let resolve = |i: usize| {
            shader::CLOUDS_RESOLVE.bind_group(
                device,
                &self.resolve,
                &[
                    self.uniform.as_entire_binding(),
                    frame.uniform.as_entire_binding(),
                    view(&t.march),
                    view(&t.march_depth),
                    view(&t.history[i]),
                    view(&t.history_depth[i]),
                    wgpu::BindingResource::Sampler(&self.history_sampler),
                    view(&t.history[1 - i]),
                    view(&t.history_depth[1 - i]),
                ],
            )
        };
        let composite = |i: usize| {
            shader::CLOUDS_COMPOSITE.bind_group(
                device,
                &self.composite,
                &[
                    self.uniform.as_entire_binding(),
                    frame.uniform.as_entire_binding(),
                    view(depth),
                    view(&t.march_depth),
                    view(&t.history[i]),
                ],
            )
        };
        Groups {
            march,
            resolve: [resolve(0), resolve(1)],
            composite: [composite(0), composite(1)],
        }
    }
}

pub struct CloudLayerPass {
    pub model: LayerModel,
    bindings: Bindings,
    march: wgpu::ComputePipeline,
    resolve: wgpu::ComputePipeline,
    composite: wgpu::RenderPipeline,
    sky_group: Option<wgpu::BindGroup>,
    targets: Targets,
    groups: Groups,
    /// Frames prepared so far, and the last one's view (None after a resize: no history).
    frame: u64,
    previous: Option<CloudView>,
    /// The layer's shadow on the sun's light (when its settings keep it).
    pub shadow: Option<shadow::CloudShadowMap>,
    /// Its share of the ambient (with a sky, when its settings keep it).
    ambient: Option<CloudAmbient>,
    /// The camera and time `prepare` was given last.
    prepared: (DVec3, f64),
}

/// What the march reads of the sky, when the scene has one.
pub struct CloudSky<'a> {
    pub luts: &'a crate::sky::SkyLuts,
    pub aerial_volume: &'a wgpu::TextureView,
    /// The sky's clear ambient ([`crate::sky::SkyPass::ambient_buffer`]).
    pub ambient: &'a wgpu::Buffer,
}

/// The clouds' share of the ambient: its pass, and the frame's ambient it writes.
struct CloudAmbient {
    pipeline: wgpu::ComputePipeline,
    group: wgpu::BindGroup,
    buffer: wgpu::Buffer,
    /// The camera, time and sun it was made for (it is kept while they stay).
    made_for: std::cell::Cell<Option<(DVec3, f64, Vec3)>>,
}

impl CloudLayerPass {
    /// The pack's cloud `layer` with its `noise`, marched at `settings` over a frame of `size` whose
    /// data is `frame_uniform` and whose depth is `depth`, lit by `sky` when the scene has one.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        gpu: &Gpu,
        layer: &CloudLayer,
        noise: &CloudNoise<'_>,
        settings: &CloudSettings,
        planet_radius_m: f64,
        frame: FrameBuffers<'_>,
        depth: &wgpu::TextureView,
        sky: Option<CloudSky<'_>>,
        size: (u32, u32),
        hdr_format: wgpu::TextureFormat,
    ) -> Self {
        let device = &gpu.device;
        let settings = CloudSettings {
            resolution_divisor: settings.resolution_divisor.clamp(1, 8),
            ..*settings
        };
        let noise = NoiseTextures::upload(gpu, &layer.settings, noise);
        let uniform = buffer(
            device,
            "clouds.uniform",
            std::mem::size_of::<shader::Clouds>() as u64,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        );
        let history_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("clouds.history"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let bindings = Bindings {
            march: shader::CLOUDS_MARCH.create(device, wgpu::ShaderStages::COMPUTE),
            resolve: shader::CLOUDS_RESOLVE.create(device, wgpu::ShaderStages::COMPUTE),
            composite: shader::CLOUDS_COMPOSITE.create(device, wgpu::ShaderStages::FRAGMENT),
            noise,
            uniform,
            history_sampler,
        };
        let sky_layout = shader::CLOUDS_SKY.create(device, wgpu::ShaderStages::COMPUTE);
        let sky_group = sky.as_ref().map(|s| {
            shader::CLOUDS_SKY.bind_group(
                device,
                &sky_layout,
                &[
                    s.luts.uniform.as_entire_binding(),
                    wgpu::BindingResource::TextureView(s.luts.transmittance()),
                    wgpu::BindingResource::TextureView(&s.luts.skyview),
                    wgpu::BindingResource::TextureView(s.aerial_volume),
                    wgpu::BindingResource::Sampler(&s.luts.sampler),
                    s.ambient.as_entire_binding(),
                ],
            )
        });
        let mut march_layouts = vec![&bindings.march];
        if sky.is_some() {
            march_layouts.push(&sky_layout);
        }
        let march = Program::clouds_march(sky.is_some()).compute_pipeline(
            device,
            &march_layouts,
            "cs_march",
        );
        let resolve =
            Program::clouds_resolve().compute_pipeline(device, &[&bindings.resolve], "cs_resolve");
        let composite = Program::clouds_composite().fullscreen_pipeline_blended(
            device,
            &[&bindings.composite],
            "fs_clouds",
            hdr_format,
            Some(crate::sky::OVER_BLEND),
        );
        let targets = Targets::new(device, size, settings.resolution_divisor);
        let groups = bindings.groups(device, &targets, frame, depth);
        let shadow = settings.shadow.enabled.then(|| {
            let [shape, detail, weather, sampler] = bindings.noise.resources();
            shadow::CloudShadowMap::new(
                device,
                settings.shadow,
                [
                    bindings.uniform.as_entire_binding(),
                    frame.uniform.as_entire_binding(),
                    shape,
                    detail,
                    weather,
                    sampler,
                ],
            )
        });
        let ambient = sky.as_ref().filter(|_| settings.ambient).map(|_| {
            let buffer = buffer(
                device,
                "clouds.ambient",
                AMBIENT_BYTES,
                wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            );
            let layout = shader::CLOUDS_AMBIENT.create(device, wgpu::ShaderStages::COMPUTE);
            let [shape, detail, weather, sampler] = bindings.noise.resources();
            let group = shader::CLOUDS_AMBIENT.bind_group(
                device,
                &layout,
                &[
                    bindings.uniform.as_entire_binding(),
                    frame.uniform.as_entire_binding(),
                    shape,
                    detail,
                    weather,
                    sampler,
                    buffer.as_entire_binding(),
                ],
            );
            CloudAmbient {
                pipeline: Program::clouds_ambient().compute_pipeline(
                    device,
                    &[&layout, &sky_layout],
                    "cs_cloud_ambient",
                ),
                group,
                buffer,
                made_for: std::cell::Cell::new(None),
            }
        });
        CloudLayerPass {
            ambient,
            prepared: (DVec3::ZERO, 0.0),
            model: LayerModel {
                file: layer.settings.clone(),
                settings,
                planet_radius_m,
            },
            bindings,
            march,
            resolve,
            composite,
            sky_group,
            targets,
            groups,
            frame: 0,
            previous: None,
            shadow,
        }
    }

    /// Bytes of textures and buffers the clouds hold.
    pub fn gpu_bytes(&self) -> u64 {
        self.bindings.noise.bytes
            + self.targets.bytes()
            + self
                .shadow
                .as_ref()
                .map_or(0, shadow::CloudShadowMap::bytes)
            + std::mem::size_of::<shader::Clouds>() as u64
    }

    /// Follows the frame's new size (new targets; the history starts over).
    pub fn resize(
        &mut self,
        device: &wgpu::Device,
        size: (u32, u32),
        frame: FrameBuffers<'_>,
        depth: &wgpu::TextureView,
    ) {
        self.targets = Targets::new(device, size, self.model.settings.resolution_divisor);
        self.groups = self.bindings.groups(device, &self.targets, frame, depth);
        self.previous = None;
    }

    /// This frame's uniform for `camera` (whose clip-from-world matrix is `clip_from_world`) at
    /// `time_s`.
    pub fn prepare(
        &mut self,
        queue: &wgpu::Queue,
        camera: &Camera,
        clip_from_world: Mat4,
        time_s: f64,
    ) {
        let view = CloudView {
            position: camera.position,
            clip_from_world,
        };
        let previous = self
            .previous
            .filter(|_| self.model.settings.history_frames > 1 && self.frame > 0);
        let data = self.model.uniform(
            &view,
            previous.as_ref(),
            time_s,
            self.targets.size,
            self.frame,
        );
        queue.write_buffer(&self.bindings.uniform, 0, bytemuck::bytes_of(&data));
        self.previous = Some(view);
        self.frame += 1;
        self.prepared = (camera.position, time_s);
    }

    /// Whether the layer dims the frame's ambient ([`CloudSettings::ambient`], with a sky).
    pub fn has_ambient(&self) -> bool {
        self.ambient.is_some()
    }

    /// Records the clouds' share of the ambient toward `to_sun` (after the sky's LUTs and its
    /// ambient, and `prepare`), made again only when the camera, the time or the sun moved, and its
    /// copy into the frame's ambient in `frame_uniform` at `offset`.
    pub fn record_ambient(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        sky_group: &wgpu::BindGroup,
        to_sun: Vec3,
        (frame_uniform, offset): (&wgpu::Buffer, u64),
    ) {
        let Some(ambient) = &self.ambient else {
            return;
        };
        let key = (self.prepared.0, self.prepared.1, to_sun);
        if ambient.made_for.replace(Some(key)) != Some(key) {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("clouds.ambient"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&ambient.pipeline);
            pass.set_bind_group(0, &ambient.group, &[]);
            pass.set_bind_group(1, sky_group, &[]);
            pass.dispatch_workgroups(1, 1, 1);
        }
        encoder.copy_buffer_to_buffer(&ambient.buffer, 0, frame_uniform, offset, AMBIENT_BYTES);
    }

    /// The group of the sky the clouds read (with a sky).
    pub fn sky_group(&self) -> Option<&wgpu::BindGroup> {
        self.sky_group.as_ref()
    }

    /// History `read` holds the last frame's result (`prepare` counted this frame).
    fn history_read(&self) -> usize {
        (self.frame % 2) as usize
    }

    /// Records the march and the resolve (one compute pass).
    pub fn record_march(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let (x, y) = self.targets.size;
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("clouds.march"),
            timestamp_writes: timestamps,
        });
        pass.set_pipeline(&self.march);
        pass.set_bind_group(0, &self.groups.march, &[]);
        if let Some(sky) = &self.sky_group {
            pass.set_bind_group(1, sky, &[]);
        }
        pass.dispatch_workgroups(x.div_ceil(8), y.div_ceil(8), 1);
        pass.set_pipeline(&self.resolve);
        pass.set_bind_group(0, &self.groups.resolve[self.history_read()], &[]);
        pass.dispatch_workgroups(x.div_ceil(8), y.div_ceil(8), 1);
    }

    /// Records the composite of the resolved clouds over `hdr`.
    pub fn record_composite(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        hdr: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("clouds.composite"),
            color_attachments: &[Some(crate::gpu::attachment(hdr, wgpu::LoadOp::Load))],
            depth_stencil_attachment: None,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.composite);
        pass.set_bind_group(0, &self.groups.composite[1 - self.history_read()], &[]);
        pass.draw(0..3, 0..1);
    }

    /// The composite of the last resolved frame over a target of the frame's `size` cleared to grey
    /// `background`, read back (waits for the GPU): the clouds exactly as the frame blends them, for
    /// measurements. Over black a pixel holds the clouds' light (pre-exposed); over white, that plus
    /// their transmittance.
    pub fn read_composite(&self, gpu: &Gpu, size: (u32, u32), background: f64) -> Vec<[f32; 4]> {
        let texture = crate::gpu::texture_2d(
            &gpu.device,
            "clouds.composite.read",
            size,
            crate::gpu::HDR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let view = texture.create_view(&Default::default());
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let clear = wgpu::Color {
            r: background,
            g: background,
            b: background,
            a: 1.0,
        };
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("clouds.composite.clear"),
            color_attachments: &[Some(crate::gpu::attachment(
                &view,
                wgpu::LoadOp::Clear(clear),
            ))],
            ..Default::default()
        });
        self.record_composite(&mut encoder, &view, None);
        gpu.queue.submit([encoder.finish()]);
        crate::capture::read_hdr(gpu, &texture)
    }
}

/// The light of a measurement: the sun (toward it, and its illuminance in lux) and a uniform ambient
/// radiance (nits), as a scene without a sky has them.
#[derive(Clone, Copy, Debug)]
pub struct MeasureLight {
    pub to_sun: Vec3,
    pub sun_illuminance: Vec3,
    pub ambient: Vec3,
}

/// The march of `model` over `noise` from a camera at world `camera` after `time_s` seconds of wind,
/// along `rays` (direction xyz, surface distance w in metres), each sample mid-step: the radiance
/// (rgb, nits) and transmittance (a) of each (waits for the GPU).
pub fn measure(
    gpu: &Gpu,
    model: &LayerModel,
    noise: &CloudNoise<'_>,
    camera: DVec3,
    time_s: f64,
    light: &MeasureLight,
    rays: &[[f32; 4]],
) -> Vec<[f32; 4]> {
    let device = &gpu.device;
    let textures = NoiseTextures::upload(gpu, &model.file, noise);
    let view = CloudView {
        position: camera,
        clip_from_world: Mat4::IDENTITY,
    };
    let data = model.uniform(&view, None, time_s, (1, 1), 0);
    let mut frame = frame_data::Frame {
        directional_count: 1,
        exposure: 1.0,
        ambient: crate::frame_data::uniform_ambient(light.ambient.to_array()),
        ..Default::default()
    };
    frame.directional[0] = frame_data::DirectionalLight {
        to_light: light.to_sun.normalize_or(Vec3::Y).extend(0.0).to_array(),
        illuminance: light.sun_illuminance.extend(0.0).to_array(),
    };
    let uniform_usage = wgpu::BufferUsages::STORAGE;
    let initialised = |label, contents: &[u8], usage| {
        wgpu::util::DeviceExt::create_buffer_init(
            device,
            &wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            },
        )
    };
    let uniform = initialised(
        "clouds.measure.uniform",
        bytemuck::bytes_of(&data),
        uniform_usage,
    );
    let frame_buffer = initialised(
        "clouds.measure.frame",
        bytemuck::bytes_of(&frame),
        uniform_usage,
    );
    let padded: Vec<[f32; 4]> = if rays.is_empty() {
        vec![[0.0; 4]]
    } else {
        rays.to_vec()
    };
    let ray_buffer = initialised(
        "clouds.measure.rays",
        bytemuck::cast_slice(&padded),
        wgpu::BufferUsages::STORAGE,
    );
    let results = buffer(
        device,
        "clouds.measure.results",
        (rays.len().max(1) * 16) as u64,
        wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
    );
    let [shape, detail, weather, sampler] = textures.resources();
    let (pipeline, group) = Program::clouds_measure().compute_stage(
        device,
        "cs_measure",
        &[
            uniform.as_entire_binding(),
            frame_buffer.as_entire_binding(),
            shape,
            detail,
            weather,
            sampler,
            ray_buffer.as_entire_binding(),
            results.as_entire_binding(),
        ],
    );
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.dispatch_workgroups((rays.len() as u32).div_ceil(64).max(1), 1, 1);
    }
    gpu.queue.submit([encoder.finish()]);
    let mut out: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&read_buffer(gpu, &results));
    out.truncate(rays.len());
    out
}
