//! The clouds' shadow on the ground, the sea and the objects (`shaders/clouds/shadow.wgsl`): a map
//! centred on the camera lying on the layer's bottom, each texel the sun's transmittance through
//! the layer above it, made from the same density the view march samples each frame the sun, the
//! camera or the time moves (so it follows the wind; a still headless capture makes it once). The
//! lighting reads it through the shadows' group (`crate::shadows`, `cloud_shadow` in
//! `shaders/shadows/sample.wgsl`).

use glam::{DVec3, Vec3};

use super::shader::{CLOUDS_SHADOW, CloudShadow};
use crate::shaders::Program;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CloudShadowSettings {
    /// False: the clouds cast no shadow.
    pub enabled: bool,
    /// Texels across the map.
    pub resolution: u32,
    /// Metres the map spans, centred on the camera (past it, no cloud shadow).
    pub extent_m: f32,
    /// Steps of each texel's march through the layer.
    pub steps: u32,
}

impl Default for CloudShadowSettings {
    fn default() -> Self {
        CloudShadowSettings {
            enabled: true,
            resolution: 512,
            extent_m: 12_000.0,
            steps: 16,
        }
    }
}

pub struct CloudShadowMap {
    pub settings: CloudShadowSettings,
    pub view: wgpu::TextureView,
    uniform: wgpu::Buffer,
    pipeline: wgpu::ComputePipeline,
    group: wgpu::BindGroup,
    /// This frame's sun (None: it is down, nothing to make).
    to_sun: Option<Vec3>,
    /// What the map was last made for: the sun, the camera (the map is centred on it) and the time
    /// (the wind); a frame with all three unchanged (a still headless capture) keeps it.
    made_for: Option<(Vec3, DVec3, f64)>,
    /// The map is to be made this frame.
    pending: bool,
}

impl CloudShadowMap {
    /// The map of `settings` over the layer (its uniform, frame and noise resources in
    /// [`CLOUDS_SHADOW`]'s order, less the map's own two).
    pub fn new(
        device: &wgpu::Device,
        settings: CloudShadowSettings,
        layer: [wgpu::BindingResource<'_>; 6],
    ) -> Self {
        let settings = CloudShadowSettings {
            resolution: settings.resolution.clamp(1, 4096),
            steps: settings.steps.max(1),
            extent_m: settings.extent_m.max(1.0),
            ..settings
        };
        let n = settings.resolution;
        let texture = crate::gpu::texture_2d(
            device,
            "clouds.shadow",
            (n, n),
            crate::gpu::HDR_FORMAT,
            wgpu::TextureUsages::STORAGE_BINDING | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let view = texture.create_view(&Default::default());
        let uniform = crate::gpu::buffer(
            device,
            "clouds.shadow.uniform",
            std::mem::size_of::<CloudShadow>() as u64,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        );
        let [a, b, c, d, e, f] = layer;
        let (pipeline, group) = Program::clouds_shadow().compute_stage(
            device,
            "cs_cloud_shadow",
            &[
                a,
                b,
                c,
                d,
                e,
                f,
                uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(&view),
            ],
        );
        debug_assert_eq!(CLOUDS_SHADOW.bindings.len(), 8);
        CloudShadowMap {
            settings,
            view,
            uniform,
            pipeline,
            group,
            to_sun: None,
            made_for: None,
            pending: false,
        }
    }

    /// Bytes of the map.
    pub fn bytes(&self) -> u64 {
        u64::from(self.settings.resolution).pow(2) * 8
    }

    /// This frame's sun (unit, toward it; `None` when it is down), for a camera at `camera` (world)
    /// after `time_s` seconds of wind.
    pub fn prepare(
        &mut self,
        queue: &wgpu::Queue,
        to_sun: Option<Vec3>,
        camera: DVec3,
        time_s: f64,
    ) {
        self.to_sun = to_sun.filter(|_| self.settings.enabled);
        let Some(to_sun) = self.to_sun else {
            self.pending = false;
            return;
        };
        let key = (to_sun, camera, time_s);
        self.pending = self.made_for != Some(key);
        if self.pending {
            let data = CloudShadow {
                to_sun: to_sun.to_array(),
                extent_m: self.settings.extent_m,
                size: self.settings.resolution,
                steps: self.settings.steps,
                ..Default::default()
            };
            queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&data));
            self.made_for = Some(key);
        }
    }

    /// Makes this frame's map (nothing while the sun is down, the shadow is off, or the map already
    /// holds this frame's sun, camera and time).
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        if !self.pending {
            return;
        }
        let n = self.settings.resolution.div_ceil(8);
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("clouds.shadow"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        pass.dispatch_workgroups(n, n, 1);
    }

    /// What the lighting reads of the map this frame (`cloud_lookup`): 1 / its extent, the layer's
    /// bottom relative to the camera at `camera_y` (metres), 1 when made this frame, the layer's
    /// thickness.
    pub fn lookup(&self, camera_y: f64, bottom_m: f64, top_m: f64) -> [f32; 4] {
        [
            1.0 / self.settings.extent_m,
            (bottom_m - camera_y.max(0.0)) as f32,
            f32::from(u8::from(self.to_sun.is_some())),
            (top_m - bottom_m) as f32,
        ]
    }
}
