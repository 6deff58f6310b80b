//! The shadows on the GPU: the depth maps, the caster passes that fill them each frame, and the group the
//! lighting reads. Created only when some light casts; a kind of map the scene lacks (no casting sun, or
//! no casting point or spot light) is a single 1x1 layer the shader never reads, so the group's layout
//! stays one.

use glam::Vec3;

use super::shader::{
    MAX_CASCADES, MAX_LOCAL_SHADOW_LAYERS, MAX_SHADOW_TAPS, ShadowCascade, ShadowView,
};
use crate::camera::Camera;
use crate::gbuffer;
use crate::scene::{Draw, GpuScene};
use crate::shaders::Program;

use super::{ShadowSettings, cascades, local, pcss};

pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The Poisson disk's seed (any fixed one; the taps are part of the build).
const TAP_SEED: u64 = 0x5AD0;

/// One array of depth maps: the whole array for the lighting, a view, uniform and caster group per layer.
struct Maps {
    texture: wgpu::Texture,
    array_view: wgpu::TextureView,
    layers: Vec<Layer>,
}

struct Layer {
    view: wgpu::TextureView,
    uniform: wgpu::Buffer,
    group: wgpu::BindGroup,
}

impl Maps {
    fn new(
        device: &wgpu::Device,
        label: &str,
        resolution: u32,
        layers: u32,
        caster_layout: &wgpu::BindGroupLayout,
        objects: &wgpu::Buffer,
    ) -> Self {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: resolution,
                height: resolution,
                depth_or_array_layers: layers,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: SHADOW_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let array_view = texture.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        let layers = (0..layers)
            .map(|layer| {
                let uniform = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(&format!("{label}.view{layer}")),
                    size: std::mem::size_of::<ShadowView>() as u64,
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(super::shader::SHADOW_CASTER.label),
                    layout: caster_layout,
                    entries: &super::shader::SHADOW_CASTER
                        .bind(&[uniform.as_entire_binding(), objects.as_entire_binding()]),
                });
                Layer {
                    view: texture.create_view(&wgpu::TextureViewDescriptor {
                        dimension: Some(wgpu::TextureViewDimension::D2),
                        base_array_layer: layer,
                        array_layer_count: Some(1),
                        ..Default::default()
                    }),
                    uniform,
                    group,
                }
            })
            .collect();
        Maps {
            texture,
            array_view,
            layers,
        }
    }

    /// A 1x1 map of one layer, bound where the scene has no map of a kind.
    fn unused(device: &wgpu::Device, label: &str) -> wgpu::TextureView {
        crate::gpu::texture_2d(
            device,
            label,
            (1, 1),
            SHADOW_FORMAT,
            wgpu::TextureUsages::TEXTURE_BINDING,
        )
        .create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        })
    }
}

/// What this frame's maps hold, as [`Shadows::prepare`] laid them out.
#[derive(Clone, Debug, Default)]
pub struct ShadowFrame {
    /// Per local light: its first layer and whether it is a cube.
    pub local_layers: Vec<Option<(u32, bool)>>,
    /// The layers to draw this frame, in order.
    pub passes: Vec<LayerPass>,
}

/// One layer drawn this frame: which, and the casters inside its view (by index into the opaque and
/// masked lists).
#[derive(Clone, Debug)]
pub struct LayerPass {
    /// A sun cascade (else a point or spot layer).
    pub sun: bool,
    pub layer: usize,
    pub opaque: Vec<usize>,
    pub masked: Vec<usize>,
}

impl ShadowFrame {
    /// Caster draws recorded this frame, all layers together.
    pub fn draws(&self) -> usize {
        self.passes
            .iter()
            .map(|p| p.opaque.len() + p.masked.len())
            .sum()
    }
}

/// The draws that cast: every opaque and alpha-masked one (blended ones let the light through).
pub(crate) fn casting_draws(scene: &GpuScene) -> impl Iterator<Item = Draw> + '_ {
    scene
        .deferred_draws
        .iter()
        .chain(&scene.forward_draws)
        .filter(|d| scene.alpha_modes[d.material as usize] != formats::pack::AlphaMode::Blend)
        .copied()
}

/// A caster draw and its world bounds (f64, absolute), for culling against each layer's view.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Caster {
    pub(crate) draw: Draw,
    lo: glam::DVec3,
    hi: glam::DVec3,
}

impl Caster {
    pub(crate) fn new(draw: Draw, scene: &GpuScene) -> Self {
        let (lo, hi) = scene.world_bounds(&draw);
        Caster { draw, lo, hi }
    }

    /// Whether any of the box can fall inside clip space `clip_from_world` (camera-relative, the
    /// camera at `camera`): false when all eight corners are outside one of its planes (x and y in
    /// [-w, w], depth in [0, w]; reversed depth keeps everything beyond a perspective's near plane).
    pub(crate) fn visible(&self, clip_from_world: &glam::DMat4, camera: glam::DVec3) -> bool {
        let corners = crate::scene::corners(self.lo, self.hi)
            .map(|p| *clip_from_world * (p - camera).extend(1.0));
        // Depth below 0 is past an orthographic view's far side; a perspective view (reversed, infinite
        // far plane) has depth above 0 everywhere in front of it.
        let planes: [fn(&glam::DVec4) -> bool; 6] = [
            |c| c.x < -c.w,
            |c| c.x > c.w,
            |c| c.y < -c.w,
            |c| c.y > c.w,
            |c| c.z > c.w,
            |c| c.z < 0.0,
        ];
        !planes.iter().any(|outside| corners.iter().all(outside))
    }
}

/// What the lighting reads of the shadows: the maps and their parameters, bound as the group
/// `SHADOWS` (`Shadows::record` when it drew them this frame, else `Shadows::maps`: as the last frame
/// that drew them left them).
#[derive(Clone, Copy)]
pub struct ShadowMaps<'a> {
    pub group: &'a wgpu::BindGroup,
}

pub struct Shadows {
    settings: ShadowSettings,
    uniform: wgpu::Buffer,
    pub layout: wgpu::BindGroupLayout,
    group: wgpu::BindGroup,
    sun: Option<Maps>,
    local: Option<Maps>,
    opaque_pipeline: wgpu::RenderPipeline,
    masked_pipeline: wgpu::RenderPipeline,
    opaque: Vec<Caster>,
    masked: Vec<Caster>,
    sun_tan_radius: f32,
    /// The uniform's tap arrays, made once for the settings' counts.
    taps: [[f32; 4]; MAX_SHADOW_TAPS],
    local_tap_pairs: [[f32; 4]; MAX_SHADOW_TAPS / 2],
    /// Per local layer: the light and view whose depth it holds. The scene does not move and a local
    /// map's depth does not depend on the camera, so a layer is drawn again only when the budget gives
    /// it to another light.
    local_contents: Vec<Option<(usize, usize)>>,
    /// The camera, aspect and sun the cascades were last drawn for: the same again draws nothing.
    sun_contents: Option<(Camera, f32, Vec3)>,
    frame: ShadowFrame,
    /// The terrain's shadow past the cascades (only with a terrain and a casting sun).
    far: Option<super::far::FarShadow>,
    /// The clouds' shadow map, when the pack has a cloud layer.
    clouds: Option<wgpu::TextureView>,
    /// Where the clouds' map lies this frame (`shaders/shadows/sample.wgsl` `cloud_lookup`), set by
    /// the renderer before [`Shadows::prepare`].
    pub cloud_lookup: [f32; 4],
    /// What the group is remade from when the far or cloud map arrives.
    unused: Unused,
    sampler: wgpu::Sampler,
}

/// The lighting's group: the uniform, the sun's and local lights' maps, the comparison sampler, the
/// far map and the terrain's heights, the clouds' shadow map.
fn shadows_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    uniform: &wgpu::Buffer,
    [sun, local, far, heights, clouds]: [&wgpu::TextureView; 5],
    sampler: &wgpu::Sampler,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(super::shader::SHADOWS.label),
        layout,
        entries: &super::shader::SHADOWS.bind(&[
            uniform.as_entire_binding(),
            wgpu::BindingResource::TextureView(sun),
            wgpu::BindingResource::TextureView(local),
            wgpu::BindingResource::Sampler(sampler),
            wgpu::BindingResource::TextureView(far),
            wgpu::BindingResource::TextureView(heights),
            wgpu::BindingResource::TextureView(clouds),
        ]),
    })
}

/// 1x1 stand-ins bound where a map does not exist.
struct Unused {
    sun: wgpu::TextureView,
    local: wgpu::TextureView,
    far: wgpu::TextureView,
    heights: wgpu::TextureView,
    clouds: wgpu::TextureView,
}

impl Unused {
    fn new(device: &wgpu::Device) -> Self {
        let plain = |label, format| {
            crate::gpu::texture_2d(
                device,
                label,
                (1, 1),
                format,
                wgpu::TextureUsages::TEXTURE_BINDING,
            )
            .create_view(&Default::default())
        };
        Unused {
            sun: Maps::unused(device, "shadows.sun_maps.unused"),
            local: Maps::unused(device, "shadows.local_maps.unused"),
            far: plain("shadows.far.unused", wgpu::TextureFormat::Rgba32Float),
            heights: plain("shadows.far_heights.unused", wgpu::TextureFormat::R16Uint),
            clouds: plain("shadows.clouds.unused", crate::gpu::HDR_FORMAT),
        }
    }
}

/// Whether the scene's sun casts: its first directional light says so, or, without one, the sky's sun
/// does (the original always shadowed it).
pub fn sun_casts(scene: &GpuScene, has_sky: bool) -> bool {
    match scene.directional.first() {
        Some(light) => light.cast_shadows,
        None => has_sky,
    }
}

/// Something beyond the pack's meshes that casts into the sun's shadow maps (the terrain).
pub trait SunCaster {
    /// Draws into sun map layer `layer` (its pass begun, nothing bound).
    fn draw_sun_layer(&self, pass: &mut wgpu::RenderPass<'_>, layer: usize);
}

/// What a shadow caster pipeline draws: its program's vertex entry (and vertex buffers) and, for
/// alpha-masked casters, a fragment entry.
pub struct CasterStages<'a> {
    pub label: &'a str,
    pub program: &'a Program,
    pub layouts: &'a [&'a wgpu::BindGroupLayout],
    pub vertex: &'a str,
    pub buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    pub fragment: Option<&'a str>,
}

/// A depth-only pipeline into a shadow map layer, biased by `slope_bias` along the depth slope.
pub fn caster_pipeline(
    device: &wgpu::Device,
    stages: CasterStages<'_>,
    slope_bias: f32,
) -> wgpu::RenderPipeline {
    let pipeline = stages
        .program
        .render_pipeline(stages.vertex)
        .label(stages.label)
        .buffers(stages.buffers)
        .primitive(gbuffer::mesh_primitive())
        .depth(wgpu::DepthStencilState {
            format: SHADOW_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::GreaterEqual),
            stencil: Default::default(),
            // Reversed depth: away from the light is smaller, so the bias is negative.
            bias: wgpu::DepthBiasState {
                constant: 0,
                slope_scale: -slope_bias,
                clamp: 0.0,
            },
        });
    match stages.fragment {
        Some(entry) => pipeline.fragment(entry, &[]),
        None => pipeline,
    }
    .build(device, stages.layouts)
}

/// The pack's meshes into a shadow map layer (`masked`: with alpha-masked materials' holes).
fn mesh_caster_pipeline(
    device: &wgpu::Device,
    layouts: [&wgpu::BindGroupLayout; 2],
    slope_bias: f32,
    masked: bool,
) -> wgpu::RenderPipeline {
    let stages = CasterStages {
        label: match masked {
            true => "shadows.caster.masked",
            false => "shadows.caster",
        },
        program: &Program::shadow_caster(),
        layouts: &layouts,
        vertex: "vs_caster",
        buffers: &[Some(gbuffer::vertex_layout())],
        fragment: masked.then_some("fs_caster_masked"),
    };
    caster_pipeline(device, stages, slope_bias)
}

/// The taps of `settings`' counts: the sun's (filter xy, blocker zw) and the local lights' (in pairs).
fn tap_arrays(
    settings: &ShadowSettings,
) -> ([[f32; 4]; MAX_SHADOW_TAPS], [[f32; 4]; MAX_SHADOW_TAPS / 2]) {
    let filter = pcss::equal_area_taps(settings.filter_taps as usize, TAP_SEED);
    let blocker = pcss::equal_area_taps(settings.blocker_taps as usize, TAP_SEED + 1);
    let local = pcss::equal_area_taps(settings.local_taps as usize, TAP_SEED + 2);
    let mut sun = [[0.0; 4]; MAX_SHADOW_TAPS];
    for (k, slot) in sun.iter_mut().enumerate() {
        let f = filter.get(k).copied().unwrap_or_default();
        let b = blocker.get(k).copied().unwrap_or_default();
        *slot = [f.x, f.y, b.x, b.y];
    }
    let mut pairs = [[0.0; 4]; MAX_SHADOW_TAPS / 2];
    for (slot, pair) in pairs.iter_mut().zip(local.chunks(2)) {
        let second = pair.get(1).copied().unwrap_or_default();
        *slot = [pair[0].x, pair[0].y, second.x, second.y];
    }
    (sun, pairs)
}

impl Shadows {
    /// The shadows of `scene`, or `None` when no light casts (or nothing is drawn to cast).
    /// `objects` is the frame's per-object buffer; `sun_angular_radius` the sky's sun disk, radians.
    pub fn new(
        device: &wgpu::Device,
        scene: &GpuScene,
        settings: &ShadowSettings,
        has_sky: bool,
        sun_angular_radius: f32,
        objects: &wgpu::Buffer,
    ) -> Option<Self> {
        let settings = ShadowSettings {
            blocker_taps: settings.blocker_taps.clamp(1, MAX_SHADOW_TAPS as u32),
            filter_taps: settings.filter_taps.clamp(1, MAX_SHADOW_TAPS as u32),
            local_taps: settings.local_taps.clamp(1, MAX_SHADOW_TAPS as u32),
            cascades: cascades::CascadeSettings {
                count: settings.cascades.count.clamp(1, MAX_CASCADES as u32),
                resolution: settings.cascades.resolution.clamp(16, 8192),
                ..settings.cascades
            },
            local_resolution: settings.local_resolution.clamp(16, 4096),
            ..*settings
        };
        let (opaque_draws, masked_draws): (Vec<Draw>, Vec<Draw>) =
            casting_draws(scene).partition(|d| {
                !matches!(
                    scene.alpha_modes[d.material as usize],
                    formats::pack::AlphaMode::Mask { .. }
                )
            });
        if opaque_draws.is_empty() && masked_draws.is_empty() {
            return None;
        }
        let local_layers = local::capacity(
            &scene.local,
            settings.max_point_lights,
            settings.max_spot_lights,
        );
        let sun = sun_casts(scene, has_sky);
        if !sun && local_layers == 0 {
            return None;
        }

        let caster_layout = super::shader::SHADOW_CASTER.create(device, wgpu::ShaderStages::VERTEX);
        let sun_maps = sun.then(|| {
            Maps::new(
                device,
                "shadows.sun_maps",
                settings.cascades.resolution,
                settings.cascades.count,
                &caster_layout,
                objects,
            )
        });
        let local_maps = (local_layers > 0).then(|| {
            Maps::new(
                device,
                "shadows.local_maps",
                settings.local_resolution,
                local_layers,
                &caster_layout,
                objects,
            )
        });
        let unused = Unused::new(device);
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadows.uniform"),
            size: std::mem::size_of::<super::shader::Shadows>() as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadows.sampler"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::GreaterEqual),
            ..Default::default()
        });
        let layout = super::shader::SHADOWS.create(device, wgpu::ShaderStages::FRAGMENT);
        let group = shadows_group(
            device,
            &layout,
            &uniform,
            [
                sun_maps.as_ref().map_or(&unused.sun, |m| &m.array_view),
                local_maps.as_ref().map_or(&unused.local, |m| &m.array_view),
                &unused.far,
                &unused.heights,
                &unused.clouds,
            ],
            &sampler,
        );
        let layouts = [&caster_layout, &scene.material_layout];
        let sun_tan_radius = settings
            .sun_angular_radius_deg
            .map_or(sun_angular_radius, f32::to_radians)
            .clamp(0.0, 0.5)
            .tan();
        Some(Shadows {
            opaque_pipeline: mesh_caster_pipeline(device, layouts, settings.slope_bias, false),
            masked_pipeline: mesh_caster_pipeline(device, layouts, settings.slope_bias, true),
            settings,
            uniform,
            layout,
            group,
            sun: sun_maps,
            local: local_maps,
            opaque: opaque_draws
                .into_iter()
                .map(|d| Caster::new(d, scene))
                .collect(),
            masked: masked_draws
                .into_iter()
                .map(|d| Caster::new(d, scene))
                .collect(),
            sun_tan_radius,
            taps: tap_arrays(&settings).0,
            local_tap_pairs: tap_arrays(&settings).1,
            local_contents: vec![None; local_layers as usize],
            sun_contents: None,
            frame: ShadowFrame::default(),
            far: None,
            clouds: None,
            cloud_lookup: [0.0; 4],
            unused,
            sampler,
        })
    }

    /// Shadows the terrain casts past the cascades (when its sun casts and `settings` keep them):
    /// makes the far map and binds it.
    pub fn attach_far(
        &mut self,
        device: &wgpu::Device,
        terrain: &super::far::FarTerrain<'_>,
        settings: super::far::FarShadowSettings,
    ) {
        if !settings.enabled || self.sun.is_none() {
            return;
        }
        self.far = Some(super::far::FarShadow::new(device, terrain, settings));
        self.rebind(device);
    }

    /// The clouds' shadow on the sun's light (`crate::clouds` makes the map each frame).
    pub fn attach_clouds(&mut self, device: &wgpu::Device, map: &wgpu::TextureView) {
        if self.sun.is_none() {
            return;
        }
        self.clouds = Some(map.clone());
        self.rebind(device);
    }

    fn rebind(&mut self, device: &wgpu::Device) {
        let u = &self.unused;
        self.group = shadows_group(
            device,
            &self.layout,
            &self.uniform,
            [
                self.sun.as_ref().map_or(&u.sun, |m| &m.array_view),
                self.local.as_ref().map_or(&u.local, |m| &m.array_view),
                self.far.as_ref().map_or(&u.far, |f| &f.view),
                self.far.as_ref().map_or(&u.heights, |f| &f.heights),
                self.clouds.as_ref().unwrap_or(&u.clouds),
            ],
            &self.sampler,
        );
    }

    /// The far map, when there is one.
    pub fn far(&self) -> Option<&super::far::FarShadow> {
        self.far.as_ref()
    }

    /// Turns the far map's shadow off or on (the viewer's F10) where there is a far map; off, the
    /// terrain's shadows end with the cascades again.
    pub fn set_far_enabled(&mut self, enabled: bool) {
        self.settings.far.enabled = enabled;
        if let Some(far) = &mut self.far {
            far.settings.enabled = enabled;
        }
    }

    /// Bakes the far map when the sun moved since it was made.
    pub fn record_far(&mut self, encoder: &mut wgpu::CommandEncoder) {
        if let Some(far) = &mut self.far {
            far.record(encoder);
        }
    }

    /// The kinds of map this scene has, for the feature list.
    pub fn features(&self) -> Vec<&'static str> {
        let mut out = Vec::new();
        if self.sun.is_some() {
            out.push("shadows.sun");
        }
        if self.local.is_some() {
            out.push("shadows.local");
        }
        if self.far.is_some() {
            out.push("shadows.far");
        }
        out
    }

    /// Whether the sun has cascades (it casts, and something is drawn to cast).
    pub fn sun_casts(&self) -> bool {
        self.sun.is_some()
    }

    /// Bytes of shadow maps allocated (the unused 1x1 stand-ins not counted).
    pub fn map_bytes(&self) -> u64 {
        [&self.sun, &self.local]
            .into_iter()
            .flatten()
            .map(|m| {
                let size = m.texture.size();
                u64::from(size.width)
                    * u64::from(size.height)
                    * u64::from(size.depth_or_array_layers)
                    * 4
            })
            .sum()
    }

    pub fn settings(&self) -> &ShadowSettings {
        &self.settings
    }

    /// Forgets what the maps hold, so the next frame draws every layer again (the casters' meshes or
    /// textures changed: [`crate::residency`]).
    pub fn invalidate(&mut self) {
        self.sun_contents = None;
        self.local_contents.fill(None);
    }

    pub fn set_debug(&mut self, debug: super::ShadowDebug) {
        self.settings.debug = debug;
    }

    /// Lays out this frame's maps and writes their views: the sun's cascades for `camera` (aspect
    /// `aspect`) when `to_sun` is given (the sun casts and is up), and the most important point and spot
    /// lights. Returns each local light's layer, for the light buffer.
    pub fn prepare(
        &mut self,
        queue: &wgpu::Queue,
        camera: &Camera,
        aspect: f32,
        to_sun: Option<Vec3>,
        scene: &GpuScene,
    ) -> &ShadowFrame {
        let s = &self.settings;
        let mut data = super::shader::Shadows {
            cascades: [ShadowCascade::default(); MAX_CASCADES],
            view_forward: camera.forward().to_array(),
            blend_band: s.cascades.blend.clamp(0.0, 1.0),
            cascade_count: 0,
            blocker_taps: s.blocker_taps,
            filter_taps: s.filter_taps,
            local_taps: s.local_taps,
            sun_tan_radius: self.sun_tan_radius,
            blocker_range: s.blocker_range.max(0.0),
            min_filter_texels: s.min_filter_texels.max(0.0),
            normal_offset_texels: s.normal_offset_texels.max(0.0),
            local_filter_texels: s.local_filter_texels.max(0.0),
            local_resolution: s.local_resolution as f32,
            debug: s.debug.code(),
            sun_casts: 0,
            local_from_world: [[[0.0; 4]; 4]; MAX_LOCAL_SHADOW_LAYERS],
            local_params: [[0.0; 4]; MAX_LOCAL_SHADOW_LAYERS],
            taps: self.taps,
            local_tap_pairs: self.local_tap_pairs,
            far_lookup: [0.0; 4],
            far_params: [0.0; 4],
            far_terrain: [0.0; 4],
            cloud_lookup: match (self.clouds.is_some(), to_sun) {
                (true, Some(_)) => self.cloud_lookup,
                _ => [0.0; 4],
            },
        };
        if let (Some(far), Some(to_sun)) =
            (self.far.as_mut().filter(|f| f.settings.enabled), to_sun)
        {
            far.prepare(queue, to_sun);
            (data.far_lookup, data.far_params, data.far_terrain) = far.lookup(camera.position);
        }

        let mut frame = ShadowFrame::default();
        if let (Some(maps), Some(to_sun)) = (&self.sun, to_sun) {
            let fitted = cascades::fit_cascades(camera, aspect, to_sun, &s.cascades);
            let unchanged = self.sun_contents == Some((*camera, aspect, to_sun));
            self.sun_contents = Some((*camera, aspect, to_sun));
            for ((slot, cascade), layer) in data.cascades.iter_mut().zip(&fitted).zip(&maps.layers)
            {
                *slot = ShadowCascade {
                    clip_from_world: cascade.clip_from_world.to_cols_array_2d(),
                    far: cascade.far,
                    uv_per_metre: 1.0 / cascade.width,
                    metres_per_depth: cascade.depth_range,
                    texel_size: cascade.texel_size,
                };
                let view = ShadowView {
                    clip_from_world: slot.clip_from_world,
                };
                if unchanged {
                    continue;
                }
                queue.write_buffer(&layer.uniform, 0, bytemuck::bytes_of(&view));
                frame.passes.push(self.cull(
                    true,
                    frame.passes.len(),
                    &cascade.clip_from_world,
                    camera.position,
                ));
            }
            data.cascade_count = fitted.len() as u32;
            data.sun_casts = 1;
        }
        if let Some(maps) = &self.local {
            frame.local_layers = local::assign(
                &scene.local,
                camera.position,
                s.max_point_lights,
                s.max_spot_lights,
                maps.layers.len() as u32,
                s.cascades.max_distance,
            );
            let margin = s.local_filter_texels + 1.5;
            let mut passes = Vec::new();
            for (index, (light, assigned)) in
                scene.local.iter().zip(&frame.local_layers).enumerate()
            {
                let Some((first, _)) = *assigned else {
                    continue;
                };
                let relative = (light.position - camera.position).as_vec3();
                let views = local::views(light, relative, s.local_resolution, margin, s.local_near);
                for (k, (clip_from_world, tan_half)) in views.into_iter().enumerate() {
                    let layer = first as usize + k;
                    data.local_from_world[layer] = clip_from_world.to_cols_array_2d();
                    data.local_params[layer] = [tan_half, 0.0, 0.0, 0.0];
                    let view = ShadowView {
                        clip_from_world: data.local_from_world[layer],
                    };
                    if self.local_contents[layer] == Some((index, k)) {
                        continue;
                    }
                    self.local_contents[layer] = Some((index, k));
                    queue.write_buffer(&maps.layers[layer].uniform, 0, bytemuck::bytes_of(&view));
                    passes.push(self.cull(false, layer, &clip_from_world, camera.position));
                }
            }
            frame.passes.extend(passes);
        }
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&data));
        self.frame = frame;
        &self.frame
    }

    /// The pass of `layer` with the casters inside its clip space `clip_from_world` (camera-relative).
    fn cull(
        &self,
        sun: bool,
        layer: usize,
        clip_from_world: &glam::Mat4,
        camera: glam::DVec3,
    ) -> LayerPass {
        let m = clip_from_world.as_dmat4();
        let inside = |list: &[Caster]| {
            (0..list.len())
                .filter(|&i| list[i].visible(&m, camera))
                .collect()
        };
        LayerPass {
            sun,
            layer,
            opaque: inside(&self.opaque),
            masked: inside(&self.masked),
        }
    }

    /// Fills this frame's maps (as [`Shadows::prepare`] laid them out): each layer's casters.
    /// The view uniform of each sun map layer (for other casters' groups).
    pub fn sun_layer_views(&self) -> Vec<&wgpu::Buffer> {
        self.sun
            .iter()
            .flat_map(|maps| maps.layers.iter().map(|l| &l.uniform))
            .collect()
    }

    /// Whether this frame draws any map (the last `prepare` found a layer to fill).
    pub fn draws_maps(&self) -> bool {
        !self.frame.passes.is_empty()
    }

    /// The maps as the last frame that drew them left them (for a frame that draws none).
    pub fn maps(&self) -> ShadowMaps<'_> {
        ShadowMaps { group: &self.group }
    }

    /// Draws this frame's maps (those `prepare` found to fill: [`Shadows::draws_maps`]).
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        scene: &GpuScene,
        sun_casters: &[&dyn SunCaster],
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) -> ShadowMaps<'_> {
        let passes = &self.frame.passes;
        for (k, p) in passes.iter().enumerate() {
            let maps = match p.sun {
                true => &self.sun,
                false => &self.local,
            };
            let Some(layer) = maps.as_ref().map(|m| &m.layers[p.layer]) else {
                continue;
            };
            // One span over all the layers' passes: it begins with the first and ends with the last.
            let (first, last) = (k == 0, k + 1 == passes.len());
            let span = timestamps.as_ref().filter(|_| first || last).map(|t| {
                wgpu::RenderPassTimestampWrites {
                    query_set: t.query_set,
                    beginning_of_pass_write_index: t
                        .beginning_of_pass_write_index
                        .filter(|_| first),
                    end_of_pass_write_index: t.end_of_pass_write_index.filter(|_| last),
                }
            });
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("shadows"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &layer.view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(0.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: span,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &layer.group, &[]);
            for (pipeline, list, indices) in [
                (&self.opaque_pipeline, &self.opaque, &p.opaque),
                (&self.masked_pipeline, &self.masked, &p.masked),
            ] {
                if indices.is_empty() {
                    continue;
                }
                let draws: Vec<Draw> = indices.iter().map(|&i| list[i].draw).collect();
                pass.set_pipeline(pipeline);
                gbuffer::draw_meshes(&mut pass, scene, &draws);
            }
            if p.sun {
                for caster in sun_casters {
                    caster.draw_sun_layer(&mut pass, p.layer);
                }
            }
        }
        self.maps()
    }
}
