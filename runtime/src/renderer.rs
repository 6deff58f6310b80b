//! The renderer: the scene on the GPU, the features it needs, and [`Renderer::render`], the one function
//! that wires a frame:
//!
//! ```text
//! (with a GPU budget, before the frame: [`Renderer::stream`] uploads and evicts what the view needs)
//! frame data -> sky LUTs (if a sky) -> ocean FFT (if an ocean) -> terrain LOD (if a terrain)
//!   -> grass blades (if it grows) -> shadow maps (if a light casts) -> reflective shadow map (if the
//!   sun casts) -> gbuffer (meshes, terrain, grass) -> ambient occlusion (if meshes) -> bounce
//!   gather (if a reflective shadow map)
//!   -> lighting.deferred -> ocean surface (if an ocean) -> sky background and aerial perspective (if a
//!   sky) -> clouds march, resolve and composite (if clouds) -> lighting.forward (if any) -> bloom
//!   (if on) -> auto exposure's measure (if on) -> tonemap -> FXAA (if on) -> output
//! ```

use std::time::{Duration, Instant};

use formats::pack::Pack;
use glam::{Mat3, Mat4, Vec3};

use crate::Gpu;
use crate::antialias::Antialias;
use crate::ao::Ao;
use crate::bloom::Bloom;
use crate::camera::{Camera, Shot};
use crate::clouds::{CloudLayerPass, CloudSky};
use crate::exposure::AutoExposure;
use crate::frame::{FrameBuffers, FrameContext, HdrTarget, SceneTargets, Sun};
use crate::frame_data::{self, FiniteSite, MAX_DIRECTIONAL_LIGHTS};
use crate::gbuffer::{GBuffer, GBufferDraw, Targets as GBufferTargets};
use crate::gpu::HDR_FORMAT;
use crate::grass::Grass;
use crate::lighting::{Lighting, SourceLayouts};
use crate::ocean::Ocean;
use crate::residency::{Residency, Streaming};
use crate::rsm::Rsm;
use crate::scene::{GpuScene, UploadStats};
use crate::settings::RenderSettings;
use crate::shaders;
use crate::shadows::Shadows;
use crate::shadows::pass::SunCaster;
use crate::sky::{SkyPass, SkyView};
use crate::terrain::Terrain;
use crate::timing::{Laps, Pass, PassTimer};
use crate::tonemap::Tonemap;

/// Counts of one frame, for the stats overlay.
#[derive(Clone, Debug, Default)]
pub struct FrameStats {
    pub draws: usize,
    pub triangles: u64,
    /// Shadow-caster draws, every map layer together (each layer draws the casters in its view).
    pub shadow_draws: usize,
    /// Milliseconds per pass, when the renderer times them (GPU timestamps, or wall-clock laps on
    /// a CPU adapter: [`crate::timing`]).
    pub gpu_passes: Vec<(Pass, f32)>,
    /// In the checking mode ([`RenderSettings::check_finite`]), the non-finite values each place that
    /// clamps to the HDR ceiling met this frame (waits for the GPU); `None` otherwise.
    pub non_finite: Option<Vec<(FiniteSite, u32)>>,
}

impl FrameStats {
    /// The places that met a non-finite value this frame, with their counts (none outside the
    /// checking mode).
    pub fn non_finite_sites(&self) -> Vec<(FiniteSite, u32)> {
        self.non_finite
            .iter()
            .flatten()
            .copied()
            .filter(|&(_, count)| count > 0)
            .collect()
    }
}

impl std::fmt::Display for FrameStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} draws, {} triangles, {} shadow draws; GPU: ",
            self.draws, self.triangles, self.shadow_draws
        )?;
        if self.gpu_passes.is_empty() {
            return write!(f, "no timestamps");
        }
        let passes: Vec<String> = self
            .gpu_passes
            .iter()
            .map(|(label, ms)| format!("{label} {ms:.2} ms"))
            .collect();
        write!(f, "{}", passes.join(", "))
    }
}

/// A frame recorded by [`Renderer::record`], for [`Renderer::submitted`].
#[derive(Clone, Copy, Debug)]
#[must_use = "the frame's counts come from Renderer::submitted"]
pub struct Recorded {
    shadow_draws: usize,
}

/// Wall time of each start-up step (launch to first frame is their sum plus the frame).
#[derive(Clone, Debug, Default)]
pub struct StartupTimes {
    pub upload: Duration,
    pub pipelines: Duration,
}

pub struct Renderer {
    settings: RenderSettings,
    pub scene: GpuScene,
    frame_layout: wgpu::BindGroupLayout,
    frame_uniform: wgpu::Buffer,
    /// One counter per `FiniteSite` of the non-finite values met (the checking mode).
    finite_counters: wgpu::Buffer,
    objects: wgpu::Buffer,
    /// Only when the scene has point or spot lights.
    local_lights: Option<wgpu::Buffer>,
    frame_group: wgpu::BindGroup,
    gbuffer: GBuffer,
    lighting: Lighting,
    /// The frame's HDR target, which the lighting, ocean, sky and clouds draw into and the tonemap
    /// reads.
    hdr: HdrTarget,
    /// The G-buffer's targets (remade only with the frame's size).
    gbuffer_targets: GBufferTargets,
    tonemap: Tonemap,
    /// Only when the settings keep it; it writes the display's HDR target the tonemap reads (else
    /// the tonemap reads `hdr`).
    bloom: Option<Bloom>,
    /// Only when the settings ask for it.
    auto_exposure: Option<AutoExposure>,
    /// Only when the settings keep it: the tonemap then writes its input.
    antialias: Option<Antialias>,
    /// Only when the settings ask for it: the frame is then jittered.
    taa: Option<crate::taa::Taa>,
    /// The clip space of the last frame recorded, where TAA jittered it (for reading its surfaces).
    drawn_clip_from_world: Option<Mat4>,
    /// The format frames are rendered into (the anti-aliasing's, or else the tonemap's, target).
    output_format: wgpu::TextureFormat,
    /// The renderer's clock at the last frame (auto exposure's time step).
    last_frame_s: Option<f64>,
    /// Only when the pack has a sky.
    sky: Option<SkyPass>,
    /// Only when the pack has a sky whose light is the ambient.
    ibl: Option<crate::ibl::Ibl>,
    /// Only when some light casts shadows.
    shadows: Option<Shadows>,
    /// Only when the sun casts onto meshes and the settings keep the bounce light.
    pub rsm: Option<Rsm>,
    /// Only when the scene draws meshes into the G-buffer and the settings keep the occlusion.
    pub ao: Option<Ao>,
    /// Only when the pack has a terrain.
    pub terrain: Option<Terrain>,
    /// Only when the terrain grows grass.
    pub grass: Option<Grass>,
    /// Only when the pack has an ocean.
    pub ocean: Option<Ocean>,
    /// Only when the pack has a cloud layer.
    pub clouds: Option<CloudLayerPass>,
    /// Only when the settings give a GPU budget.
    streaming: Option<Streaming>,
    /// Without a budget: the pack's content uploaded at start (the sky's star faces left out).
    uploaded: Residency,
    /// Seconds since the start, for what moves (the wind in the grass and the clouds, the waves); 0
    /// unless the viewer sets it (f64: the ocean keeps its phases precise for hours).
    time_s: f64,
    /// The scene's own sun, when its sky places it.
    scene_sun: Option<Vec3>,
    /// The sky's star map rotation to the world (its `time`'s, identity without one).
    scene_stars: Mat3,
    /// The sun of the camera's own time of day ([`Renderer::set_shot`]), over the scene's.
    camera_sun: Option<Vec3>,
    /// The settings' sun as the renderer was made (the command line's `--sun`), which a camera's time
    /// of day goes back to.
    settings_sun: Option<formats::time_of_day::SunAngles>,
    /// The exposure the renderer was made with, which a shot without one goes back to.
    settings_ev100: f32,
    /// The uniform ambient the pack asks for, when it does (`Manifest::ambient`).
    scene_ambient: Option<[f32; 3]>,
    timer: Option<PassTimer>,
    size: (u32, u32),
    pub startup: StartupTimes,
}

/// What the bounce light and the lighting are made from.
struct LightingInputs<'a> {
    device: &'a wgpu::Device,
    scene: &'a GpuScene,
    frame_layout: &'a wgpu::BindGroupLayout,
    frame: FrameBuffers<'a>,
    gbuffer: &'a crate::gbuffer::Targets,
    size: (u32, u32),
    /// The sky's radiance cube's layout, when there is one.
    ibl: Option<&'a wgpu::BindGroupLayout>,
    /// The ambient occlusion's layout, when there is one.
    ao: Option<&'a wgpu::BindGroupLayout>,
}

impl LightingInputs<'_> {
    /// The bounce light (where `rsm` keeps it and the sun casts onto meshes; the terrain then reflects
    /// into it too) and the lighting reading it and `shadows`.
    fn build(
        &self,
        rsm: &crate::rsm::RsmSettings,
        shadows: Option<&Shadows>,
        terrain: Option<&mut Terrain>,
    ) -> (Option<Rsm>, Lighting) {
        let rsm = Rsm::new(
            self.device,
            self.scene,
            rsm,
            shadows.is_some_and(Shadows::sun_casts),
            self.frame_layout,
            self.frame,
            self.gbuffer,
            self.size,
        );
        if let (Some(terrain), Some(rsm)) = (terrain, &rsm) {
            terrain.attach_rsm(
                self.device,
                self.frame_layout,
                &self.scene.material_layout,
                rsm.view_layout(),
            );
        }
        let lighting = Lighting::new(
            self.device,
            self.frame_layout,
            self.scene,
            self.gbuffer,
            SourceLayouts {
                shadows: shadows.map(|s| &s.layout),
                indirect: rsm.as_ref().map(Rsm::lighting_layout),
                ibl: self.ibl,
                ao: self.ao,
            },
        );
        (rsm, lighting)
    }
}

/// Whether the ambient occlusion can be made: the scene draws meshes into the G-buffer, and the GPU
/// binds the deferred lighting's six groups (frame, G-buffer, shadows, bounce, radiance cube,
/// occlusion; every Vulkan, Metal and D3D12 GPU binds 8).
fn ao_possible(device: &wgpu::Device, scene: &GpuScene) -> bool {
    if scene.deferred_draws.is_empty() {
        return false;
    }
    let enough = device.limits().max_bind_groups >= 6;
    if !enough {
        eprintln!("warning: this GPU binds fewer than 6 groups: no ambient occlusion");
    }
    enough
}

fn storage(device: &wgpu::Device, label: &str, bytes: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes.max(16),
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// The frame's ambient as a uniform radiance in nits, or `None` where the sky's light is it, for the
/// setting, the pack's own ambient and whether it has a sky (see [`crate::settings::Ambient`]).
fn uniform_ambient(
    setting: crate::settings::Ambient,
    scene: Option<[f32; 3]>,
    sky: bool,
) -> Option<[f32; 3]> {
    use crate::settings::{Ambient, DEFAULT_AMBIENT_NITS};
    match setting {
        Ambient::Scene if sky => None,
        Ambient::Scene => Some(scene.unwrap_or(DEFAULT_AMBIENT_NITS)),
        Ambient::Sky => (!sky).then_some([0.0; 3]),
        Ambient::Uniform(nits) => Some(nits),
    }
}

impl Renderer {
    /// Uploads `pack` and builds the features it needs, rendering to `output_format` at `size`.
    pub fn new<B: AsRef<[u8]>>(
        gpu: &Gpu,
        pack: &Pack<B>,
        settings: RenderSettings,
        output_format: wgpu::TextureFormat,
        size: (u32, u32),
    ) -> Result<Self, formats::pack::PackError> {
        let size = (size.0.max(1), size.1.max(1));
        let start = Instant::now();
        let mut scene = GpuScene::upload(gpu, pack, settings.scene_upload())?;
        let upload = start.elapsed();
        let uploaded = Residency::uploaded(&scene);

        let start = Instant::now();
        let device = &gpu.device;
        let has_local = !scene.local.is_empty();
        let frame_layout_desc = if has_local {
            shaders::FRAME_WITH_LOCAL_LIGHTS
        } else {
            shaders::FRAME
        };
        let frame_layout = frame_layout_desc.create(device, wgpu::ShaderStages::VERTEX_FRAGMENT);
        let frame_uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame.uniform"),
            size: std::mem::size_of::<frame_data::Frame>() as u64,
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_DST
                | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let finite_counters = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame.finite_counters"),
            size: 4 * frame_data::FiniteSite::ALL.len() as u64,
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_DST
                | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let frame_buffers = FrameBuffers {
            uniform: &frame_uniform,
            finite_counters: &finite_counters,
        };
        let objects = storage(
            device,
            "frame.objects",
            (scene.objects.len() * std::mem::size_of::<frame_data::Object>()) as u64,
        );
        let local_lights = has_local.then(|| {
            storage(
                device,
                "frame.local_lights",
                (scene.local.len() * std::mem::size_of::<frame_data::LocalLight>()) as u64,
            )
        });
        let mut resources = vec![
            frame_uniform.as_entire_binding(),
            objects.as_entire_binding(),
        ];
        resources.push(finite_counters.as_entire_binding());
        resources.extend(local_lights.iter().map(|b| b.as_entire_binding()));
        let frame_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(frame_layout_desc.label),
            layout: &frame_layout,
            entries: &frame_layout_desc.bind(&resources),
        });
        let atmosphere = formats::atmosphere::Atmosphere::default();
        let mut shadows = Shadows::new(
            device,
            &scene,
            &settings.shadows,
            pack.manifest().sky.is_some(),
            atmosphere.sun_angular_radius_deg.to_radians(),
            &objects,
        );
        let mut terrain = match &pack.manifest().terrain {
            Some(t) if settings.terrain.enabled => Some(Terrain::new(
                gpu,
                pack,
                t,
                &scene,
                &frame_layout,
                &settings.terrain,
            )?),
            _ => None,
        };
        if let Some(terrain) = &terrain {
            scene.stats.texture_bytes += terrain.ground_upload_bytes;
        }
        if let (Some(terrain), Some(shadows)) = (&mut terrain, &mut shadows) {
            let views = shadows.sun_layer_views();
            terrain.attach_sun_shadows(device, &views, shadows.settings().slope_bias);
            let p = &terrain.placement;
            let far = crate::shadows::far::FarTerrain {
                heights: &terrain.heights_view,
                size: p.size,
                spacing_m: p.spacing_m,
                height_scale_m: p.height_scale_m,
                height_offset_m: p.height_offset_m,
                highest_m: terrain.highest_m,
                origin_m: p.origin_m,
            };
            shadows.attach_far(device, &far, settings.shadows.far);
        }
        let grass = match (&terrain, &pack.manifest().terrain) {
            (Some(terrain), Some(t)) if t.grass && settings.grass.enabled => Some(Grass::new(
                gpu,
                terrain,
                &scene,
                &frame_layout,
                &settings.grass,
            )),
            _ => None,
        };
        // The forward objects go into the G-buffer's depth and normals where the occlusion pass reads
        // them.
        let occluded = settings.ao.enabled && ao_possible(device, &scene);
        let gbuffer = GBuffer::new(device, &frame_layout, &scene, occluded);
        let gbuffer_targets = GBufferTargets::new(device, size);
        let scene_sun = pack
            .manifest()
            .sky
            .as_ref()
            .and_then(|s| s.sun)
            .map(|sun| sun.toward_sun());
        let scene_stars = pack
            .manifest()
            .sky
            .as_ref()
            .and_then(|s| s.time)
            .map_or(Mat3::IDENTITY, |time| time.world_from_stars());
        let sky = match pack.manifest().sky {
            None => None,
            Some(_) => {
                let view = sky_view(&settings, scene_sun, &scene, None);
                let stars = crate::sky::star_map(gpu, pack, &mut scene.stats)?;
                let sky = SkyPass::new(
                    gpu,
                    atmosphere,
                    settings.sky,
                    &view,
                    frame_buffers,
                    &gbuffer_targets.depth,
                    stars,
                );
                sky.set_stars(&gpu.queue, scene_stars);
                Some(sky)
            }
        };
        // The sky's radiance cube, where the sky's light is the ambient.
        let ibl = match &sky {
            // Its group is the lighting's fifth (after the shadows and the bounce light).
            Some(_) if device.limits().max_bind_groups < 5 => {
                eprintln!(
                    "warning: this GPU binds 4 groups at most: no radiance cube from the sky"
                );
                None
            }
            Some(sky)
                if settings.ibl.enabled
                    && uniform_ambient(settings.ambient, pack.manifest().ambient, true)
                        .is_none() =>
            {
                Some(crate::ibl::Ibl::new(
                    gpu,
                    settings.ibl,
                    &sky.luts,
                    crate::ibl::Ibl::layout(device),
                ))
            }
            _ => None,
        };

        let mut ao = Ao::new(
            gpu,
            settings.ao,
            ao_possible(device, &scene),
            frame_buffers,
            &gbuffer_targets,
            size,
        );
        let (rsm, lighting) = LightingInputs {
            device,
            scene: &scene,
            frame_layout: &frame_layout,
            frame: frame_buffers,
            gbuffer: &gbuffer_targets,
            size,
            ibl: ibl.as_ref().map(|i| &i.layout),
            ao: ao.as_ref().map(Ao::lighting_layout),
        }
        .build(&settings.rsm, shadows.as_ref(), terrain.as_mut());
        let hdr = HdrTarget::new(device, size);
        let bloom = settings
            .bloom
            .enabled
            .then(|| Bloom::new(gpu, settings.bloom, &hdr.view, size));
        let display = bloom.as_ref().map_or(&hdr.view, |b| &b.display.view);
        let antialias = settings
            .antialias
            .enabled
            .then(|| Antialias::new(gpu, settings.antialias, output_format, size));
        let tonemap_format = match antialias {
            Some(_) => crate::antialias::INPUT_FORMAT,
            None => output_format,
        };
        let tonemap = Tonemap::new(gpu, tonemap_format, display, settings.tonemapper);
        let auto_exposure = settings
            .auto_exposure
            .enabled
            .then(|| AutoExposure::new(gpu, settings.auto_exposure, display, size));
        let ocean = match &pack.manifest().ocean {
            Some(file) if settings.ocean.enabled => Some(Ocean::new(
                gpu,
                file,
                &settings.ocean,
                &frame_layout,
                shadows.as_ref().map(|s| &s.layout),
                sky.as_ref().map(|s| &s.luts),
                size,
                (HDR_FORMAT, gbuffer_targets.depth_texture.format()),
            )),
            _ => None,
        };
        let clouds = match &pack.manifest().clouds {
            Some(layer) if settings.clouds.enabled => Some(CloudLayerPass::new(
                gpu,
                layer,
                &pack.cloud_noise(layer)?,
                &settings.clouds,
                f64::from(atmosphere.bottom_radius_km) * 1000.0,
                frame_buffers,
                &gbuffer_targets.depth,
                sky.as_ref().map(|s| CloudSky {
                    luts: &s.luts,
                    aerial_volume: s.aerial_volume(),
                    ambient: s.ambient_buffer(),
                }),
                size,
                HDR_FORMAT,
            )),
            _ => None,
        };
        if let (Some(clouds), Some(shadows)) = (&clouds, &mut shadows)
            && let Some(map) = &clouds.shadow
        {
            shadows.attach_clouds(device, &map.view);
        }
        let streaming = settings
            .gpu_budget
            .map(|budget| Streaming::new(pack, &scene, budget, settings.upload_bytes_per_frame));
        let mut grass = grass;
        let mut ocean = ocean;
        let taa = settings.taa.enabled.then(|| {
            crate::taa::Taa::new(
                gpu,
                settings.taa,
                crate::taa::TaaInputs {
                    frame: frame_buffers,
                    hdr: &hdr.view,
                    depth: &gbuffer_targets.depth,
                },
                size,
                (grass.is_some(), ocean.is_some()),
            )
        });
        connect_motion(
            device,
            &frame_layout,
            taa.as_ref(),
            grass.as_mut(),
            ocean.as_mut(),
        );
        if let Some(ao) = &mut ao {
            ao.set_temporal(
                gpu,
                taa.as_ref().map(crate::taa::Taa::uniform),
                frame_buffers,
                &gbuffer_targets,
            );
        }
        let timer = PassTimer::new(gpu);
        let pipelines = start.elapsed();
        let settings_sun = settings.sun;
        let settings_ev100 = settings.exposure_ev100;
        Ok(Renderer {
            settings,
            scene,
            frame_layout,
            frame_uniform,
            finite_counters,
            objects,
            local_lights,
            frame_group,
            gbuffer,
            gbuffer_targets,
            lighting,
            hdr,
            tonemap,
            bloom,
            auto_exposure,
            antialias,
            taa,
            drawn_clip_from_world: None,
            output_format,
            last_frame_s: None,
            sky,
            ibl,
            shadows,
            rsm,
            ao,
            terrain,
            grass,
            ocean,
            clouds,
            streaming,
            uploaded,
            time_s: 0.0,
            scene_sun,
            scene_stars,
            camera_sun: None,
            settings_sun,
            settings_ev100,
            scene_ambient: pack.manifest().ambient,
            timer,
            size,
            startup: StartupTimes { upload, pipelines },
        })
    }

    /// The features this pack made the renderer create, in frame order.
    pub fn features(&self) -> Vec<&'static str> {
        let mut out: Vec<&'static str> = self.terrain.iter().map(|_| "terrain").collect();
        out.extend(self.grass.iter().map(|_| "grass"));
        out.extend(self.ocean.iter().map(|_| "ocean"));
        out.extend(self.shadows.iter().flat_map(Shadows::features));
        out.extend(self.rsm.iter().map(|_| "rsm"));
        out.push("gbuffer");
        if self.gbuffer.has_forward_prepass() {
            out.push("gbuffer.forward_prepass");
        }
        out.extend(self.ao.iter().map(|_| "ao"));
        out.push("lighting.deferred");
        if !self.scene.directional.is_empty() {
            out.push("lighting.directional");
        }
        if self.local_lights.is_some() {
            out.push("lighting.local_lights");
        }
        if self.sky.is_some() {
            out.push("sky");
        }
        if self.ibl.is_some() {
            out.push("ibl");
        }
        if let Some(clouds) = &self.clouds {
            out.push("clouds");
            if clouds.shadow.is_some() {
                out.push("clouds.shadow");
            }
        }
        if self.lighting.has_forward() {
            out.push("lighting.forward");
        }
        if self.taa.is_some() {
            out.push("taa");
        }
        if self.taa.as_ref().is_some_and(|t| t.motion().is_some()) {
            out.push("taa.motion");
        }
        if self.ao.as_ref().is_some_and(Ao::is_temporal) {
            out.push("ao.temporal");
        }
        if self
            .clouds
            .as_ref()
            .is_some_and(CloudLayerPass::has_ambient)
        {
            out.push("clouds.ambient");
        }
        if self.bloom.is_some() {
            out.push("bloom");
        }
        if self.auto_exposure.is_some() {
            out.push("exposure.auto");
        }
        out.push("tonemap");
        if self.antialias.is_some() {
            out.push("antialias.fxaa");
        }
        if self.timer.is_some() {
            out.push("timing");
        }
        out
    }

    pub fn upload_stats(&self) -> UploadStats {
        self.scene.stats
    }

    /// What of the pack is on the GPU now, against the budget (without one, everything drawn).
    pub fn residency(&self) -> Residency {
        match &self.streaming {
            Some(streaming) => streaming.residency(),
            None => self.uploaded,
        }
    }

    /// With a GPU budget, uploads and evicts the pack's meshes and texture levels for a frame from
    /// `camera` (call it before each [`Renderer::render`]; [`crate::residency`] says how), straight
    /// from `pack`'s mapping; the shadow maps and the bounce light are drawn again when anything
    /// changed. Without a budget it does nothing. `pack` must be the one the renderer was made from.
    pub fn stream<B: AsRef<[u8]>>(
        &mut self,
        gpu: &Gpu,
        pack: &Pack<B>,
        camera: &Camera,
    ) -> Result<(), formats::pack::PackError> {
        let Some(streaming) = &mut self.streaming else {
            return Ok(());
        };
        let view = crate::residency::View {
            camera,
            size: self.size,
            shadow_reach: self
                .shadows
                .as_ref()
                .map(|s| f64::from(s.settings().cascades.max_distance)),
        };
        if streaming.prepare(gpu, pack, &mut self.scene, &view)? {
            if let Some(shadows) = &mut self.shadows {
                shadows.invalidate();
            }
            if let Some(rsm) = &mut self.rsm {
                rsm.invalidate();
            }
        }
        Ok(())
    }

    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    pub fn settings(&self) -> &RenderSettings {
        &self.settings
    }

    /// Bytes of shadow maps allocated (0 when no light casts).
    pub fn shadow_map_bytes(&self) -> u64 {
        self.shadows.as_ref().map_or(0, Shadows::map_bytes)
    }

    /// Sets the time (seconds) of what moves: the wind in the grass and the clouds, the waves.
    pub fn set_time(&mut self, seconds: f64) {
        self.time_s = seconds;
    }

    /// What writes the G-buffer besides the meshes, in drawing order.
    fn gbuffer_draws(&self) -> Vec<&dyn GBufferDraw> {
        let mut out: Vec<&dyn GBufferDraw> = Vec::new();
        out.extend(self.terrain.iter().map(|t| t as &dyn GBufferDraw));
        out.extend(self.grass.iter().map(|g| g as &dyn GBufferDraw));
        out
    }

    /// The sky's radiance (nits, the sun's disk left out) toward each unit direction for the last
    /// frame's view, as the sky pass reads it (its sky-view LUT); `None` without a sky.
    pub fn probe_sky(&self, gpu: &Gpu, directions: &[Vec3]) -> Option<Vec<Vec3>> {
        let sky = self.sky.as_ref()?;
        let scale = self.settings.sky.sun_illuminance_lux;
        Some(
            sky.luts
                .probe(gpu, directions)
                .into_iter()
                .map(|r| r * scale)
                .collect(),
        )
    }

    /// The lighting's ambient specular reflection for each case from the sky's radiance cube (after
    /// a frame); `None` without a cube.
    pub fn measure_ibl(&self, gpu: &Gpu, cases: &[crate::ibl::SpecularCase]) -> Option<Vec<Vec3>> {
        let ibl = self.ibl.as_ref()?;
        Some(ibl.measure(
            gpu,
            [&self.frame_uniform, &self.objects, &self.finite_counters],
            cases,
        ))
    }

    /// Turns the terrain's shadow past the cascades off or on (the viewer's F10; a pack without a
    /// terrain or a casting sun has none to turn on).
    pub fn set_far_shadows(&mut self, enabled: bool) {
        self.settings.shadows.far.enabled = enabled;
        if let Some(shadows) = &mut self.shadows {
            shadows.set_far_enabled(enabled);
        }
    }

    /// Whether the terrain casts shadows past the cascades in this renderer.
    pub fn has_far_shadows(&self) -> bool {
        self.shadows.as_ref().is_some_and(|s| s.far().is_some())
    }

    /// Forgets what the temporal passes kept of the frames before (a cut to another view): TAA's
    /// history.
    pub fn reset_history(&mut self) {
        if let Some(taa) = &mut self.taa {
            taa.reset();
        }
    }

    /// Turns TAA on or off (the viewer's Shift+F11); a new one starts without history.
    pub fn set_taa(&mut self, gpu: &Gpu, settings: crate::taa::TaaSettings) {
        self.settings.taa = settings;
        let inputs = crate::taa::TaaInputs {
            frame: FrameBuffers {
                uniform: &self.frame_uniform,
                finite_counters: &self.finite_counters,
            },
            hdr: &self.hdr.view,
            depth: &self.gbuffer_targets.depth,
        };
        let moving = (self.grass.is_some(), self.ocean.is_some());
        self.taa = settings
            .enabled
            .then(|| crate::taa::Taa::new(gpu, settings, inputs, self.size, moving));
        connect_motion(
            &gpu.device,
            &self.frame_layout,
            self.taa.as_ref(),
            self.grass.as_mut(),
            self.ocean.as_mut(),
        );
        if let Some(ao) = &mut self.ao {
            ao.set_temporal(
                gpu,
                self.taa.as_ref().map(crate::taa::Taa::uniform),
                FrameBuffers {
                    uniform: &self.frame_uniform,
                    finite_counters: &self.finite_counters,
                },
                &self.gbuffer_targets,
            );
        }
    }

    /// The ambient's harmonics the last submitted frame lit with (9 RGB coefficients, nits; waits for
    /// the GPU): the sky's, dimmed by the clouds where they are, or the settings' uniform ambient.
    pub fn read_ambient(&self, gpu: &Gpu) -> [[f32; 4]; 9] {
        let bytes = crate::gpu::read_buffer(gpu, &self.frame_uniform);
        let offset = std::mem::offset_of!(frame_data::Frame, ambient);
        bytemuck::pod_read_unaligned(&bytes[offset..offset + 9 * 16])
    }

    /// TAA's surface motion in the last submitted frame ([`crate::taa::Taa::read_motion`]).
    pub fn read_surface_motion(&self, gpu: &Gpu) -> Option<Vec<[f32; 4]>> {
        self.taa.as_ref()?.read_motion(gpu)
    }

    /// Whether the frames are temporally anti-aliased.
    pub fn has_taa(&self) -> bool {
        self.taa.is_some()
    }

    /// Turns FXAA on or off (the viewer's F11): the tonemap is made again for its new target.
    pub fn set_antialias(&mut self, gpu: &Gpu, settings: crate::antialias::AntialiasSettings) {
        self.settings.antialias = settings;
        self.antialias = settings
            .enabled
            .then(|| Antialias::new(gpu, settings, self.output_format, self.size));
        let format = match self.antialias {
            Some(_) => crate::antialias::INPUT_FORMAT,
            None => self.output_format,
        };
        let display = self
            .bloom
            .as_ref()
            .map_or(&self.hdr.view, |b| &b.display.view);
        self.tonemap = Tonemap::new(gpu, format, display, self.settings.tonemapper);
    }

    /// Changes bloom's and auto exposure's settings (the viewer's F8 and F9): each is made, remade
    /// or freed as its `enabled` says, and the tonemap reads the right target.
    pub fn set_post(
        &mut self,
        gpu: &Gpu,
        bloom: crate::bloom::BloomSettings,
        auto_exposure: crate::exposure::AutoExposureSettings,
    ) {
        if bloom != self.settings.bloom {
            self.settings.bloom = bloom;
            self.bloom = bloom
                .enabled
                .then(|| Bloom::new(gpu, bloom, &self.hdr.view, self.size));
        }
        let display = self
            .bloom
            .as_ref()
            .map_or(&self.hdr.view, |b| &b.display.view);
        self.tonemap.resize(&gpu.device, display);
        if auto_exposure != self.settings.auto_exposure || self.auto_exposure.is_some() {
            self.settings.auto_exposure = auto_exposure;
            self.auto_exposure = auto_exposure
                .enabled
                .then(|| AutoExposure::new(gpu, auto_exposure, display, self.size));
        }
    }

    /// Turns the sun's bounce light on or off (the viewer's F7): off frees its map and targets and
    /// builds the lighting without its read; on makes them again where the scene has a sun casting
    /// onto meshes.
    pub fn set_bounce(&mut self, gpu: &Gpu, enabled: bool) {
        if self.settings.rsm.enabled == enabled {
            return;
        }
        self.settings.rsm.enabled = enabled;
        // The old map and lighting go first: never both at once.
        self.rsm = None;
        (self.rsm, self.lighting) = LightingInputs {
            device: &gpu.device,
            scene: &self.scene,
            frame_layout: &self.frame_layout,
            frame: FrameBuffers {
                uniform: &self.frame_uniform,
                finite_counters: &self.finite_counters,
            },
            gbuffer: &self.gbuffer_targets,
            size: self.size,
            ibl: self.ibl.as_ref().map(|i| &i.layout),
            ao: self.ao.as_ref().map(Ao::lighting_layout),
        }
        .build(
            &self.settings.rsm,
            self.shadows.as_ref(),
            self.terrain.as_mut(),
        );
    }

    /// Turns the ambient occlusion on or off (the viewer's O): off frees its targets and builds the
    /// deferred lighting without its read; on makes them again where the scene draws meshes.
    pub fn set_ao(&mut self, gpu: &Gpu, enabled: bool) {
        if self.settings.ao.enabled == enabled {
            return;
        }
        self.settings.ao.enabled = enabled;
        self.ao = None;
        let possible = ao_possible(&gpu.device, &self.scene);
        let frame = FrameBuffers {
            uniform: &self.frame_uniform,
            finite_counters: &self.finite_counters,
        };
        self.ao = Ao::new(
            gpu,
            self.settings.ao,
            possible,
            frame,
            &self.gbuffer_targets,
            self.size,
        );
        if let Some(ao) = &mut self.ao {
            let taa = self.taa.as_ref().map(crate::taa::Taa::uniform);
            ao.set_temporal(gpu, taa, frame, &self.gbuffer_targets);
        }
        self.gbuffer = GBuffer::new(
            &gpu.device,
            &self.frame_layout,
            &self.scene,
            enabled && possible,
        );
        self.lighting = Lighting::new(
            &gpu.device,
            &self.frame_layout,
            &self.scene,
            &self.gbuffer_targets,
            SourceLayouts {
                shadows: self.shadows.as_ref().map(|s| &s.layout),
                indirect: self.rsm.as_ref().map(Rsm::lighting_layout),
                ibl: self.ibl.as_ref().map(|i| &i.layout),
                ao: self.ao.as_ref().map(Ao::lighting_layout),
            },
        );
    }

    /// Switches the shadow debug view (the viewer's F6).
    pub fn set_shadow_debug(&mut self, debug: crate::shadows::ShadowDebug) {
        self.settings.shadows.debug = debug;
        if let Some(shadows) = &mut self.shadows {
            shadows.set_debug(debug);
        }
    }

    /// The last frame's G-buffer depth (reversed Z, 0 where nothing was drawn), row-major (waits for
    /// the GPU).
    pub fn read_depth(&self, gpu: &Gpu) -> Vec<f32> {
        let bytes = crate::capture::read_texture(gpu, &self.gbuffer_targets.depth_texture, 4);
        bytemuck::pod_collect_to_vec(&bytes)
    }

    /// The last frame's surface at each pixel, row-major: its camera-relative world position and unit
    /// normal, or `None` where nothing was drawn (waits for the GPU). `camera` is the frame's.
    pub fn read_surfaces(&self, gpu: &Gpu, camera: &Camera) -> Vec<Option<(Vec3, Vec3)>> {
        let (width, height) = self.size;
        // The clip space the frame was drawn in (TAA's jittered one, where it runs).
        let world_from_clip = self
            .drawn_clip_from_world
            .unwrap_or_else(|| camera.clip_from_world(width as f32 / height as f32))
            .inverse();
        let normals = crate::capture::read_texture(gpu, self.gbuffer_targets.color[1].texture(), 4);
        let half = |k: usize| half::f16::from_le_bytes([normals[k], normals[k + 1]]).to_f32();
        self.read_depth(gpu)
            .into_iter()
            .enumerate()
            .map(|(k, depth)| {
                (depth > 0.0).then(|| {
                    let (x, y) = ((k as u32 % width) as f32, (k as u32 / width) as f32);
                    let ndc = Vec3::new(
                        (x + 0.5) / width as f32 * 2.0 - 1.0,
                        1.0 - (y + 0.5) / height as f32 * 2.0,
                        depth,
                    );
                    let normal = crate::gbuffer::oct_decode(half(4 * k), half(4 * k + 2));
                    (world_from_clip.project_point3(ndc), normal)
                })
            })
            .collect()
    }

    /// The HDR target (Rgba16Float, pre-exposed radiance) of the last frame: the scene's light,
    /// before bloom.
    pub fn hdr(&self) -> &wgpu::Texture {
        &self.hdr.texture
    }

    /// The HDR target the tonemap read in the last frame: [`Renderer::hdr`] with bloom, when it is
    /// on; the same texture otherwise.
    pub fn display_hdr(&self) -> &wgpu::Texture {
        self.bloom
            .as_ref()
            .map_or(&self.hdr.texture, |b| &b.display.texture)
    }

    /// The exposure of the next frame, EV100 (auto exposure's, when it is on).
    pub fn exposure_ev100(&self) -> f32 {
        self.settings.exposure_ev100
    }

    /// Auto exposure's last measure of the frame's mean luminance (log2 nits), when it is on and a
    /// measure has come back.
    pub fn measured_log2_nits(&self) -> Option<f32> {
        self.auto_exposure.as_ref().and_then(|e| e.measured_log2)
    }

    /// Moves the exposure toward auto exposure's newest measure (when it is on and one has come
    /// back), by the time since the last frame (all the way where the clock stood still).
    fn adapt_exposure(&mut self, gpu: &Gpu) {
        let Some(exposure) = &mut self.auto_exposure else {
            return;
        };
        let dt = match self.last_frame_s {
            Some(last) if self.time_s > last => Some(self.time_s - last),
            _ => None,
        };
        self.last_frame_s = Some(self.time_s);
        if let Some(mean_log2) = exposure.take_measure(gpu) {
            let s = exposure.settings();
            let target = s.target_ev100(mean_log2);
            self.settings.exposure_ev100 = s.adapt(self.settings.exposure_ev100, target, dt);
        }
    }

    pub fn resize(&mut self, gpu: &Gpu, size: (u32, u32)) {
        let size = (size.0.max(1), size.1.max(1));
        if size == self.size {
            return;
        }
        self.size = size;
        self.gbuffer_targets = GBufferTargets::new(&gpu.device, size);
        let frame = FrameBuffers {
            uniform: &self.frame_uniform,
            finite_counters: &self.finite_counters,
        };
        if let Some(rsm) = &mut self.rsm {
            rsm.resize(&gpu.device, size, frame, &self.gbuffer_targets);
        }
        if let Some(ao) = &mut self.ao {
            ao.resize(gpu, size, frame, &self.gbuffer_targets);
        }
        self.lighting.resize(&gpu.device, &self.gbuffer_targets);
        self.hdr = HdrTarget::new(&gpu.device, size);
        if let Some(taa) = &mut self.taa {
            let inputs = crate::taa::TaaInputs {
                frame,
                hdr: &self.hdr.view,
                depth: &self.gbuffer_targets.depth,
            };
            taa.resize(gpu, inputs, size);
        }
        if let Some(bloom) = &mut self.bloom {
            bloom.resize(&gpu.device, &self.hdr.view, size);
        }
        let display = self
            .bloom
            .as_ref()
            .map_or(&self.hdr.view, |b| &b.display.view);
        self.tonemap.resize(&gpu.device, display);
        if let Some(exposure) = &mut self.auto_exposure {
            exposure.resize(&gpu.device, display, size);
        }
        if let Some(antialias) = &mut self.antialias {
            antialias.resize(gpu, size);
        }
        if let Some(ocean) = &mut self.ocean {
            ocean.resize(&gpu.device, size);
        }
        if let Some(sky) = &mut self.sky {
            sky.resize(&gpu.device, frame, &self.gbuffer_targets.depth);
        }
        if let Some(clouds) = &mut self.clouds {
            clouds.resize(&gpu.device, size, frame, &self.gbuffer_targets.depth);
        }
    }

    /// The frame's uniform and its context, computed once from `camera` and the lights.
    fn frame_data<'a>(&self, camera: &'a Camera) -> (frame_data::Frame, FrameContext<'a>) {
        let (width, height) = self.size;
        let aspect = width as f32 / height as f32;
        // With TAA, what is drawn is shifted by this frame's sub-pixel jitter.
        let clip_from_world = match &self.taa {
            Some(taa) => {
                crate::taa::jittered(camera.clip_from_world(aspect), taa.jitter(), self.size)
            }
            None => camera.clip_from_world(aspect),
        };
        let mut directional = [frame_data::DirectionalLight::default(); MAX_DIRECTIONAL_LIGHTS];
        for (slot, light) in directional.iter_mut().zip(&self.scene.directional) {
            *slot = frame_data::DirectionalLight {
                to_light: light.to_light.normalize_or(Vec3::Y).extend(0.0).to_array(),
                illuminance: light.illuminance.extend(0.0).to_array(),
            };
        }
        let mut directional_count = self.scene.directional.len().min(MAX_DIRECTIONAL_LIGHTS);
        // With a sky, the first directional light is its sun (white when the scene has none): the
        // scene's colour as a tint, the sky's sun illuminance through the atmosphere to the camera.
        if let Some(sky) = &self.sky {
            let view = self.sky_view(camera);
            let tint = self
                .scene
                .directional
                .first()
                .map_or(Vec3::ONE, |l| l.illuminance / self.settings.sun_illuminance);
            let transmittance = crate::sky::sun_transmittance(
                &sky.atmosphere,
                view.altitude_km,
                view.sun_direction,
            );
            let illuminance = tint * sky.settings().sun_illuminance_lux * transmittance;
            directional[0] = frame_data::DirectionalLight {
                to_light: view.sun_direction.extend(0.0).to_array(),
                illuminance: illuminance.extend(0.0).to_array(),
            };
            directional_count = directional_count.max(1);
        }
        let first = directional[0];
        let context = FrameContext {
            camera,
            aspect,
            clip_from_world,
            exposure: self.settings.exposure(),
            sun: (directional_count > 0).then(|| Sun {
                toward: Vec3::from_slice(&first.to_light[..3]),
                illuminance: Vec3::from_slice(&first.illuminance[..3]),
            }),
        };
        let frame = frame_data::Frame {
            clip_from_world: clip_from_world.to_cols_array_2d(),
            world_from_clip: clip_from_world.inverse().to_cols_array_2d(),
            ambient: frame_data::uniform_ambient(self.uniform_ambient().unwrap_or([0.0; 3])),
            viewport: [width as f32, height as f32],
            inv_viewport: [1.0 / width as f32, 1.0 / height as f32],
            exposure: self.settings.exposure(),
            directional_count: directional_count as u32,
            local_count: self.scene.local.len() as u32,
            lobes: self.settings.lobes.mask(),
            directional,
            check_finite: u32::from(self.settings.check_finite),
            inject_nan: self.settings.inject_nan.map_or(0, |site| site.index() + 1),
            _pad: [0; 2],
        };
        (frame, context)
    }

    /// The frame's ambient as a uniform radiance in nits, or `None` where the sky's light is it.
    fn uniform_ambient(&self) -> Option<[f32; 3]> {
        uniform_ambient(
            self.settings.ambient,
            self.scene_ambient,
            self.sky.is_some(),
        )
    }

    /// Where the sun stands now (the settings' override, else the camera's time of day, else the
    /// scene's).
    pub fn sun(&self) -> formats::time_of_day::SunAngles {
        let view = sky_view(&self.settings, self.own_sun(), &self.scene, None);
        formats::time_of_day::SunAngles::from_toward_sun(view.sun_direction)
    }

    /// Moves the sun (the viewer's time-of-day keys), over the scene's and the camera's.
    pub fn set_sun(&mut self, sun: formats::time_of_day::SunAngles) {
        self.settings.sun = Some(sun);
    }

    /// Shows the scene at a camera's time of day ([`Shot::of`] a pack camera): its sun and its
    /// stars (turned to its `time`, unturned with a `sun` alone); [`Shot::SCENE`] goes back to
    /// the scene's own, the sky's sun and star rotation. The settings' sun the renderer was made with
    /// (`--sun`, a user's explicit choice) still wins over a camera's, while moves made since by
    /// [`Renderer::set_sun`] are dropped, so the sun keys go on from the camera's sun. Without a sky
    /// the scene's own lights light it and nothing changes. The shot's exposure replaces the
    /// settings' (a shot without one goes back to the exposure the renderer was made with).
    pub fn set_shot(&mut self, gpu: &Gpu, shot: Shot) {
        self.reset_history();
        self.settings.sun = self.settings_sun;
        self.settings.exposure_ev100 = shot.exposure_ev100.unwrap_or(self.settings_ev100);
        self.camera_sun = shot.sun.map(|sun| sun.toward_sun());
        if let Some(sky) = &self.sky {
            let world_from_stars = shot.world_from_stars().unwrap_or(self.scene_stars);
            sky.set_stars(&gpu.queue, world_from_stars);
        }
    }

    /// The sun under the settings' override: the camera's time of day's, else the scene's.
    fn own_sun(&self) -> Option<Vec3> {
        self.camera_sun.or(self.scene_sun)
    }

    /// Where the sky is seen from for `camera`.
    fn sky_view(&self, camera: &Camera) -> SkyView {
        sky_view(&self.settings, self.own_sun(), &self.scene, Some(camera))
    }

    /// Renders one frame from `camera` into `output` (a view of a target in the output format) and
    /// submits it. With `read_timings`, waits for the GPU and reports per-pass times (on a CPU adapter
    /// by submitting and waiting after each pass: [`crate::timing`]).
    pub fn render(
        &mut self,
        gpu: &Gpu,
        camera: &Camera,
        output: &wgpu::TextureView,
        read_timings: bool,
    ) -> FrameStats {
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        let mut laps = Laps::start(
            gpu,
            read_timings && matches!(self.timer, Some(PassTimer::Wall)),
        );
        let recorded = self.record_with(gpu, camera, &mut encoder, output, &mut laps);
        gpu.queue.submit([encoder.finish()]);
        let mut stats = self.submitted(gpu, recorded, read_timings);
        if stats.gpu_passes.is_empty() {
            stats.gpu_passes = laps.finish();
        }
        stats
    }

    /// Records one frame from `camera` into the caller's `encoder`, drawing into `output` (a view of a
    /// target in the output format), without submitting: for an application that owns the device and
    /// its submissions. Buffer writes go to the queue at once, so submit `encoder` before the next
    /// frame's `record`; then [`Renderer::submitted`] gives the frame's counts.
    pub fn record(
        &mut self,
        gpu: &Gpu,
        camera: &Camera,
        encoder: &mut wgpu::CommandEncoder,
        output: &wgpu::TextureView,
    ) -> Recorded {
        self.record_with(gpu, camera, encoder, output, &mut Laps::start(gpu, false))
    }

    /// The counts of a frame [`Renderer::record`] recorded, once its encoder is submitted; with
    /// `read_timings`, waits for the GPU and reads the passes' timestamps (where the adapter has them;
    /// a CPU adapter's laps need [`Renderer::render`]).
    pub fn submitted(&mut self, gpu: &Gpu, recorded: Recorded, read_timings: bool) -> FrameStats {
        if let Some(exposure) = &mut self.auto_exposure {
            exposure.submitted();
        }
        let scene = &self.scene;
        let resident =
            |draws: &[crate::scene::Draw]| draws.iter().filter(|d| scene.is_resident(d)).count();
        let timer = self.timer.as_ref().and_then(PassTimer::timestamps);
        FrameStats {
            draws: resident(&scene.deferred_draws) + resident(&scene.forward_draws),
            triangles: scene.triangles(&scene.deferred_draws)
                + scene.triangles(&scene.forward_draws),
            shadow_draws: recorded.shadow_draws,
            gpu_passes: match (timer, read_timings) {
                (Some(timer), true) => timer.read(&gpu.device),
                _ => Vec::new(),
            },
            non_finite: self.settings.check_finite.then(|| {
                let counts: Vec<u32> = bytemuck::pod_collect_to_vec(&crate::gpu::read_buffer(
                    gpu,
                    &self.finite_counters,
                ));
                FiniteSite::ALL.iter().copied().zip(counts).collect()
            }),
        }
    }

    /// The frame: uploads this frame's data, then records every pass into `encoder` in order (`laps`
    /// submits after each when timing on a CPU adapter).
    fn record_with(
        &mut self,
        gpu: &Gpu,
        camera: &Camera,
        encoder: &mut wgpu::CommandEncoder,
        output: &wgpu::TextureView,
        laps: &mut Laps<'_>,
    ) -> Recorded {
        self.adapt_exposure(gpu);
        let queue = &gpu.queue;
        let (frame, context) = self.frame_data(camera);
        queue.write_buffer(&self.frame_uniform, 0, bytemuck::bytes_of(&frame));
        self.drawn_clip_from_world = self.taa.is_some().then_some(context.clip_from_world);
        if let Some(taa) = &mut self.taa {
            let unjittered = camera.clip_from_world(context.aspect);
            taa.prepare(queue, camera, unjittered, context.clip_from_world);
        }
        if self.settings.check_finite {
            queue.write_buffer(
                &self.finite_counters,
                0,
                bytemuck::cast_slice(&[0u32; FiniteSite::ALL.len()]),
            );
        }
        queue.write_buffer(
            &self.objects,
            0,
            bytemuck::cast_slice(&self.scene.object_data(camera.position)),
        );
        // The sun casts while it lights the scene (the first directional light, the sky's sun).
        let to_sun = context.lit_sun().map(|sun| sun.toward);
        if let Some(ocean) = &self.ocean {
            ocean.prepare(queue, camera, self.time_s);
        }
        if let Some(ao) = &self.ao {
            ao.prepare(queue);
        }
        if let Some(clouds) = &mut self.clouds {
            clouds.prepare(queue, camera, context.clip_from_world, self.time_s);
        }
        if let Some(terrain) = &self.terrain {
            terrain.prepare(queue, camera, &context.clip_from_world, self.size.1);
            if let Some(grass) = &self.grass {
                grass.prepare(queue, camera, &terrain.placement, self.time_s as f32);
            }
        }
        if let Some(clouds) = &mut self.clouds
            && let Some(map) = &mut clouds.shadow
        {
            map.prepare(queue, to_sun, camera.position, self.time_s);
            if let Some(shadows) = &mut self.shadows {
                let f = &clouds.model.file;
                shadows.cloud_lookup = map.lookup(camera.position.y, f.bottom_m, f.top_m);
            }
        }
        let (local_layers, shadow_draws) = match &mut self.shadows {
            Some(shadows) => {
                let frame = shadows.prepare(queue, camera, context.aspect, to_sun, &self.scene);
                (frame.local_layers.clone(), frame.draws())
            }
            None => (Vec::new(), 0),
        };
        if let Some(rsm) = &mut self.rsm {
            // The sun's pre-exposed illuminance (none while it is down: no bounce).
            let illuminance = context
                .lit_sun()
                .map_or(Vec3::ZERO, |sun| sun.illuminance * context.exposure);
            let toward = context.sun.map_or(Vec3::ZERO, |sun| sun.toward);
            rsm.prepare(queue, camera, toward, illuminance);
        }
        if let Some(buffer) = &self.local_lights {
            queue.write_buffer(
                buffer,
                0,
                bytemuck::cast_slice(&self.scene.local_light_data(camera.position, &local_layers)),
            );
        }

        let timer = self.timer.as_ref().and_then(PassTimer::timestamps);
        let span = |label| timer.and_then(|t| t.pass(label));
        if let Some(sky) = &self.sky {
            sky.record_luts(
                gpu,
                encoder,
                &self.sky_view(camera),
                frame.world_from_clip,
                &self.frame_uniform,
                self.uniform_ambient()
                    .is_none()
                    .then_some(std::mem::offset_of!(frame_data::Frame, ambient) as u64),
                timer.and_then(|t| t.compute_pass(Pass::SkyLuts)),
            );
            // The clouds' share of the ambient, where the frame takes the sky's.
            let ambient_offset = std::mem::offset_of!(frame_data::Frame, ambient) as u64;
            if let Some(clouds) = &self.clouds
                && let Some(group) = clouds.sky_group()
                && self.uniform_ambient().is_none()
            {
                let toward = context.sun.map_or(Vec3::ZERO, |sun| sun.toward);
                clouds.record_ambient(
                    encoder,
                    group,
                    toward,
                    (&self.frame_uniform, ambient_offset),
                );
            }
            if let Some(ibl) = &self.ibl {
                ibl.record(encoder, &self.sky_view(camera));
            }
            laps.lap(encoder, Pass::SkyLuts);
        }
        if let Some(ocean) = &self.ocean {
            ocean.record_keep_previous(encoder);
        }
        if let Some(ocean) = self.ocean.as_ref().filter(|o| o.simulation_due()) {
            ocean.record_simulation(
                encoder,
                timer.and_then(|t| t.compute_pass(Pass::OceanSimulate)),
            );
            laps.lap(encoder, Pass::OceanSimulate);
        }
        if let Some(terrain) = &self.terrain {
            terrain.record_lod(
                encoder,
                timer.and_then(|t| t.compute_pass(Pass::TerrainLod)),
            );
            laps.lap(encoder, Pass::TerrainLod);
        }
        if let Some(grass) = &self.grass {
            grass.record_generate(
                encoder,
                timer.and_then(|t| t.compute_pass(Pass::GrassGenerate)),
            );
            laps.lap(encoder, Pass::GrassGenerate);
        }
        if let Some(shadows) = &mut self.shadows {
            shadows.record_far(encoder);
        }
        if let Some(map) = self.clouds.as_ref().and_then(|c| c.shadow.as_ref()) {
            map.record(encoder);
        }
        // The shadow maps: drawn this frame where a layer needs it, else as an earlier frame left them.
        let shadow_maps = self
            .shadows
            .as_ref()
            .map(|shadows| match shadows.draws_maps() {
                true => {
                    let casters: Vec<&dyn SunCaster> =
                        self.terrain.iter().map(|t| t as &dyn SunCaster).collect();
                    let maps = shadows.record(encoder, &self.scene, &casters, span(Pass::Shadows));
                    laps.lap(encoder, Pass::Shadows);
                    maps
                }
                false => shadows.maps(),
            });
        if let Some(rsm) = self.rsm.as_ref().filter(|r| r.draws_map()) {
            let casters: Vec<&dyn crate::rsm::RsmCaster> = self
                .terrain
                .iter()
                .map(|t| t as &dyn crate::rsm::RsmCaster)
                .collect();
            rsm.record_map(
                encoder,
                &self.scene,
                &casters,
                &self.frame_group,
                span(Pass::RsmMap),
            );
            laps.lap(encoder, Pass::RsmMap);
        }
        self.gbuffer.record(
            encoder,
            &self.gbuffer_targets,
            &self.frame_group,
            &self.scene,
            &self.gbuffer_draws(),
            span(Pass::GBuffer),
        );
        laps.lap(encoder, Pass::GBuffer);
        // The surfaces' own motion for TAA: the grass's over the G-buffer's depth, then the ocean's
        // beside its colour (each only where it won the depth test).
        let motion = self.taa.as_ref().and_then(|t| t.motion());
        let mut motion_load = wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT);
        if let (Some(motion), Some(grass)) = (motion, &self.grass) {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("grass.motion"),
                color_attachments: &[Some(crate::gpu::attachment(motion, motion_load))],
                depth_stencil_attachment: Some(crate::gpu::depth_attachment(
                    &self.gbuffer_targets.depth,
                    wgpu::LoadOp::Load,
                )),
                timestamp_writes: span(Pass::GrassMotion),
                occlusion_query_set: None,
                multiview_mask: None,
            });
            grass.record_motion(&mut pass, &self.frame_group);
            drop(pass);
            laps.lap(encoder, Pass::GrassMotion);
            motion_load = wgpu::LoadOp::Load;
        }
        let ao = self.ao.as_ref().map(|ao| {
            let occlusion = ao.record(encoder, timer.and_then(|t| t.compute_pass(Pass::Ao)));
            laps.lap(encoder, Pass::Ao);
            occlusion
        });
        let bounce = self.rsm.as_ref().map(|rsm| {
            let bounce =
                rsm.record_gather(encoder, timer.and_then(|t| t.compute_pass(Pass::RsmGather)));
            laps.lap(encoder, Pass::RsmGather);
            bounce
        });
        self.lighting.record_deferred(
            encoder,
            &self.hdr.view,
            crate::lighting::LightSources {
                frame: &self.frame_group,
                shadows: shadow_maps,
                bounce,
                ibl: self.ibl.as_ref().map(|i| &i.group),
                ao,
            },
            span(Pass::LightingDeferred),
        );
        laps.lap(encoder, Pass::LightingDeferred);
        if let Some(ocean) = &self.ocean {
            ocean.record_surface(
                encoder,
                &self.frame_group,
                shadow_maps,
                (&self.hdr.texture, &self.hdr.view),
                (
                    &self.gbuffer_targets.depth_texture,
                    &self.gbuffer_targets.depth,
                ),
                motion.map(|view| (view, motion_load)),
                span(Pass::OceanSurface),
            );
            laps.lap(encoder, Pass::OceanSurface);
        }
        if let Some(sky) = &self.sky {
            sky.record_background(encoder, &self.hdr.view, span(Pass::SkyBackground));
            laps.lap(encoder, Pass::SkyBackground);
        }
        if let Some(clouds) = &self.clouds {
            clouds.record_march(
                encoder,
                timer.and_then(|t| t.compute_pass(Pass::CloudsMarch)),
            );
            laps.lap(encoder, Pass::CloudsMarch);
            clouds.record_composite(encoder, &self.hdr.view, span(Pass::CloudsComposite));
            laps.lap(encoder, Pass::CloudsComposite);
        }
        if self.lighting.has_forward() {
            self.lighting.record_forward(
                encoder,
                SceneTargets {
                    hdr: &self.hdr.view,
                    depth: &self.gbuffer_targets.depth,
                },
                crate::lighting::LightSources {
                    frame: &self.frame_group,
                    shadows: shadow_maps,
                    bounce: None,
                    ibl: self.ibl.as_ref().map(|i| &i.group),
                    ao,
                },
                &self.scene,
                span(Pass::LightingForward),
            );
            laps.lap(encoder, Pass::LightingForward);
        }
        if let Some(taa) = &mut self.taa {
            taa.record(
                encoder,
                &self.hdr.texture,
                timer.and_then(|t| t.compute_pass(Pass::Taa)),
            );
            laps.lap(encoder, Pass::Taa);
        }
        if let Some(bloom) = &self.bloom {
            bloom.record(encoder, &self.hdr.texture, span(Pass::Bloom));
            laps.lap(encoder, Pass::Bloom);
        }
        if let Some(exposure) = &mut self.auto_exposure {
            exposure.record(
                queue,
                encoder,
                context.exposure,
                timer.and_then(|t| t.compute_pass(Pass::Exposure)),
            );
            laps.lap(encoder, Pass::Exposure);
        }
        match &self.antialias {
            Some(antialias) => {
                self.tonemap
                    .record(encoder, &antialias.input, span(Pass::Tonemap));
                laps.lap(encoder, Pass::Tonemap);
                antialias.record(encoder, output, span(Pass::Antialias));
                laps.lap(encoder, Pass::Antialias);
            }
            None => {
                self.tonemap.record(encoder, output, span(Pass::Tonemap));
                laps.lap(encoder, Pass::Tonemap);
            }
        }
        if let Some(timer) = timer {
            timer.resolve(encoder);
        }
        Recorded { shadow_draws }
    }
}

/// The sky's view: the sun from the settings' override, else `own_sun` (the camera's time of day or
/// the scene's sky), else the scene's first directional light, else 45 degrees up; the altitude is
/// the camera's height above y = 0 (the ground), in kilometres.
fn sky_view(
    settings: &RenderSettings,
    own_sun: Option<Vec3>,
    scene: &GpuScene,
    camera: Option<&Camera>,
) -> SkyView {
    let sun = settings
        .sun
        .map(|s| s.toward_sun())
        .or(own_sun)
        .or_else(|| scene.directional.first().map(|l| l.to_light))
        .and_then(|v| v.try_normalize())
        .unwrap_or(Vec3::new(0.0, 1.0, -1.0).normalize());
    SkyView {
        sun_direction: sun,
        altitude_km: camera.map_or(0.0, |c| (c.position.y / 1000.0) as f32),
    }
}

/// Turns on the grass's and the ocean's motion where TAA has a target for it and its settings ask
/// (and off elsewhere).
fn connect_motion(
    device: &wgpu::Device,
    frame_layout: &wgpu::BindGroupLayout,
    taa: Option<&crate::taa::Taa>,
    grass: Option<&mut Grass>,
    ocean: Option<&mut Ocean>,
) {
    let asked = taa
        .filter(|t| t.motion().is_some())
        .map(|t| (t.settings().grass_motion, t.settings().ocean_motion));
    if let Some(grass) = grass {
        grass.set_motion(device, frame_layout, asked.is_some_and(|a| a.0));
    }
    if let Some(ocean) = ocean {
        ocean.set_motion(device, frame_layout, asked.is_some_and(|a| a.1));
    }
}

#[cfg(test)]
mod tests {
    use super::uniform_ambient;
    use crate::settings::{Ambient, DEFAULT_AMBIENT_NITS};

    #[test]
    fn the_ambient_is_the_settings_over_the_packs_over_the_default() {
        let own = Some([7.0; 3]);
        // The scene's: its sky, else its own radiance, else the default.
        assert_eq!(uniform_ambient(Ambient::Scene, own, true), None);
        assert_eq!(uniform_ambient(Ambient::Scene, own, false), own);
        assert_eq!(
            uniform_ambient(Ambient::Scene, None, false),
            Some(DEFAULT_AMBIENT_NITS)
        );
        // The sky's light, or none without a sky.
        assert_eq!(uniform_ambient(Ambient::Sky, own, true), None);
        assert_eq!(uniform_ambient(Ambient::Sky, own, false), Some([0.0; 3]));
        // A uniform radiance over everything, under a sky too.
        for sky in [false, true] {
            assert_eq!(
                uniform_ambient(Ambient::Uniform([2.0; 3]), own, sky),
                Some([2.0; 3])
            );
        }
    }
}
