//! Temporal anti-aliasing (`shaders/taa/resolve.wgsl`): every frame is drawn with its projection
//! shifted by a sub-pixel jitter (the Halton (2, 3) sequence, [`TaaSettings::phases`] long), and
//! blended into the history of the frames before it, reprojected by the camera's motion from the
//! depth, with the history clipped to the current neighbourhood's colour spread so what moved or
//! appeared does not linger. With a still camera the history converges to the average of the
//! jittered frames: a supersampled frame.
//!
//! It sits between the lit scene and the post-process: after `lighting.forward`, before bloom, on the
//! HDR target, which the resolve's result replaces (so bloom, exposure and the tonemap read it as
//! before). Created only when [`TaaSettings::enabled`]; without it nothing is jittered.
//!
//! Surfaces that move of themselves, the grass in the wind and the ocean's waves, write how far they
//! moved since the previous frame into the `taa.motion` target ([`MOTION_FORMAT`], camera-relative
//! metres, 0 where nothing moved): the grass in its own pass over the G-buffer's depth
//! (`shaders/grass/motion.wgsl`), the ocean beside its colour (`vs_ocean_moving`, from the previous
//! frame's displacement kept for it). The resolve moves each pixel's surface back by it before
//! reprojecting. The target, the pass and the ocean's copy exist only when the frame has such
//! surfaces and [`TaaSettings::grass_motion`] or [`TaaSettings::ocean_motion`] asks for them;
//! without, the resolve's variant reads none. (The ocean's is off by default; with the grass's alone
//! the water over grass keeps the blades' motion, which no view of the demo has.)

pub mod shader;

use glam::{DVec3, Mat4, Vec2};

use crate::Gpu;
use crate::camera::Camera;
use crate::gpu::HDR_FORMAT;
use crate::shaders::Program;
use shader::{TAA, TAA_MOTION, Taa as TaaUniform};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaaSettings {
    pub enabled: bool,
    /// The current frame's share of the blend (0 to 1): lower converges to more samples, and lags
    /// more where the clip cannot tell.
    pub blend: f32,
    /// The clip box's half size, in standard deviations of the neighbourhood's colours (1.5: the
    /// demo's main view 0.0489 against the supersampled frame, 0.0506 at 1.0, with less flicker and
    /// no longer trail behind a moving camera in the render test).
    pub gamma: f32,
    /// Jitter positions before the sequence repeats.
    pub phases: u32,
    /// The grass's own motion in the wind reprojected too (else the clip alone bounds its ghosts):
    /// on by default, 5% nearer the frame without TAA in a strong wind at 10 frames a second (the
    /// render test `taa::the_waves_and_the_grass_write_their_own_motion_and_taa_follows_it`).
    pub grass_motion: bool,
    /// The ocean's displacement reprojected too: off by default, because it made the same test's
    /// waves 4% farther from their own frame. The sea's look moves with the waves' phase (a
    /// spectrum of speeds and directions, metres a second), not with the water the displacement
    /// follows (orbits of centimetres), so the water's motion does not say where its look was.
    pub ocean_motion: bool,
}

/// The surfaces' motion target: camera-relative metres moved since the previous frame (xyz).
pub const MOTION_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

impl Default for TaaSettings {
    fn default() -> Self {
        TaaSettings {
            enabled: false,
            blend: 0.1,
            gamma: 1.5,
            phases: 8,
            grass_motion: true,
            ocean_motion: false,
        }
    }
}

/// The radical inverse of `i` in `base`: the Halton sequence's coordinate.
fn halton(mut i: u32, base: u32) -> f32 {
    let mut f = 1.0;
    let mut r = 0.0;
    while i > 0 {
        f /= base as f32;
        r += f * (i % base) as f32;
        i /= base;
    }
    r
}

/// The sub-pixel offset of frame `index` (pixels, each axis in [-0.5, 0.5)): Halton (2, 3) from its
/// first point, repeating after `phases`.
pub fn jitter(index: u64, phases: u32) -> Vec2 {
    let i = (index % u64::from(phases.max(1))) as u32 + 1;
    Vec2::new(halton(i, 2), halton(i, 3)) - 0.5
}

/// `clip_from_world` shifted by `offset` pixels on a frame of `size` (x right, y down).
pub fn jittered(clip_from_world: Mat4, offset: Vec2, size: (u32, u32)) -> Mat4 {
    let ndc = Vec2::new(
        2.0 * offset.x / size.0 as f32,
        -2.0 * offset.y / size.1 as f32,
    );
    Mat4::from_translation(ndc.extend(0.0)) * clip_from_world
}

/// The history of a frame before: where its camera stood and its unjittered clip space.
#[derive(Clone, Copy)]
struct Previous {
    position: DVec3,
    clip_from_world: Mat4,
}

pub struct Taa {
    settings: TaaSettings,
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
    sampler: wgpu::Sampler,
    uniform: wgpu::Buffer,
    /// Two histories: each frame reads one and writes the other.
    histories: [wgpu::Texture; 2],
    groups: [wgpu::BindGroup; 2],
    size: (u32, u32),
    /// Frames resolved since the last reset; which history is written next.
    frame: u64,
    previous: Option<Previous>,
    /// The surfaces' motion target, where the frame has surfaces that move and the setting is on.
    motion: Option<Motion>,
}

/// The surfaces' motion target and the resolve's group that reads it.
struct Motion {
    layout: wgpu::BindGroupLayout,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    group: wgpu::BindGroup,
}

impl Motion {
    fn new(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, size: (u32, u32)) -> Self {
        let texture = crate::gpu::texture_2d(
            device,
            "taa.motion",
            size,
            MOTION_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
        );
        let view = texture.create_view(&Default::default());
        let group =
            TAA_MOTION.bind_group(device, layout, &[wgpu::BindingResource::TextureView(&view)]);
        Motion {
            layout: layout.clone(),
            texture,
            view,
            group,
        }
    }
}

/// What the resolve reads from the frame: its parameters, counters, HDR target and depth.
#[derive(Clone, Copy)]
pub struct TaaInputs<'a> {
    pub frame: crate::frame::FrameBuffers<'a>,
    pub hdr: &'a wgpu::TextureView,
    pub depth: &'a wgpu::TextureView,
}

impl Taa {
    /// The resolve at `settings` for a frame of `size` with (or without) `grass` and an `ocean`,
    /// whose motion it then reads where the settings ask.
    pub fn new(
        gpu: &Gpu,
        settings: TaaSettings,
        inputs: TaaInputs,
        size: (u32, u32),
        (grass, ocean): (bool, bool),
    ) -> Self {
        let device = &gpu.device;
        let moving = (grass && settings.grass_motion) || (ocean && settings.ocean_motion);
        let layout = TAA.create(device, wgpu::ShaderStages::COMPUTE);
        let motion_layout = TAA_MOTION.create(device, wgpu::ShaderStages::COMPUTE);
        let layouts: &[&wgpu::BindGroupLayout] = match moving {
            true => &[&layout, &motion_layout],
            false => &[&layout],
        };
        let pipeline = Program::taa(moving).compute_pipeline(device, layouts, "cs_taa");
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("taa"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let uniform = crate::gpu::buffer(
            device,
            "taa.uniform",
            std::mem::size_of::<TaaUniform>() as u64,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        );
        let motion = moving.then(|| Motion::new(device, &motion_layout, size));
        let (histories, groups) = Self::targets(gpu, &layout, &sampler, &uniform, inputs, size);
        Taa {
            settings,
            layout,
            pipeline,
            sampler,
            uniform,
            histories,
            groups,
            size,
            frame: 0,
            previous: None,
            motion,
        }
    }

    fn targets(
        gpu: &Gpu,
        layout: &wgpu::BindGroupLayout,
        sampler: &wgpu::Sampler,
        uniform: &wgpu::Buffer,
        inputs: TaaInputs,
        size: (u32, u32),
    ) -> ([wgpu::Texture; 2], [wgpu::BindGroup; 2]) {
        let history = || {
            crate::gpu::texture_2d(
                &gpu.device,
                "taa.history",
                size,
                HDR_FORMAT,
                wgpu::TextureUsages::STORAGE_BINDING
                    | wgpu::TextureUsages::TEXTURE_BINDING
                    | wgpu::TextureUsages::COPY_SRC,
            )
        };
        let histories = [history(), history()];
        let views = histories
            .each_ref()
            .map(|t| t.create_view(&Default::default()));
        // Group i writes history i and reads the other.
        let group = |i: usize| {
            TAA.bind_group(
                &gpu.device,
                layout,
                &[
                    inputs.frame.uniform.as_entire_binding(),
                    inputs.frame.finite_counters.as_entire_binding(),
                    uniform.as_entire_binding(),
                    wgpu::BindingResource::TextureView(inputs.hdr),
                    wgpu::BindingResource::TextureView(inputs.depth),
                    wgpu::BindingResource::TextureView(&views[1 - i]),
                    wgpu::BindingResource::Sampler(sampler),
                    wgpu::BindingResource::TextureView(&views[i]),
                ],
            )
        };
        (histories, [group(0), group(1)])
    }

    pub fn settings(&self) -> &TaaSettings {
        &self.settings
    }

    /// New targets for a frame of `size` (the history starts again).
    pub fn resize(&mut self, gpu: &Gpu, inputs: TaaInputs, size: (u32, u32)) {
        if let Some(motion) = &mut self.motion {
            *motion = Motion::new(&gpu.device, &motion.layout, size);
        }
        (self.histories, self.groups) = Self::targets(
            gpu,
            &self.layout,
            &self.sampler,
            &self.uniform,
            inputs,
            size,
        );
        self.size = size;
        self.reset();
    }

    /// Forgets the history (a cut: the next frame keeps nothing of the ones before).
    pub fn reset(&mut self) {
        self.previous = None;
    }

    /// Its parameters' buffer (this frame's matrices, and whether the history restarts), which the
    /// occlusion's temporal filter reprojects with too.
    pub fn uniform(&self) -> &wgpu::Buffer {
        &self.uniform
    }

    /// The surfaces' motion target the grass's and the ocean's passes write, when there is one.
    pub fn motion(&self) -> Option<&wgpu::TextureView> {
        self.motion.as_ref().map(|m| &m.view)
    }

    /// The last submitted frame's surface motion, metres per pixel row by row (xyz; w 1 where a
    /// moving surface wrote it), when there is a target for it (waits for the GPU).
    pub fn read_motion(&self, gpu: &Gpu) -> Option<Vec<[f32; 4]>> {
        Some(crate::capture::read_hdr(
            gpu,
            &self.motion.as_ref()?.texture,
        ))
    }

    /// This frame's jitter, pixels.
    pub fn jitter(&self) -> Vec2 {
        jitter(self.frame, self.settings.phases)
    }

    /// Writes the resolve's parameters for the frame from `camera` whose unjittered clip space is
    /// `clip_from_world` and jittered one `jittered` (both from the camera-relative world).
    pub fn prepare(
        &mut self,
        queue: &wgpu::Queue,
        camera: &Camera,
        clip_from_world: Mat4,
        jittered: Mat4,
    ) {
        let previous = self.previous.map(|p| {
            // The previous frame's clip space from this frame's camera-relative world: a point
            // here at x is at x + (now - then) relative to the previous camera.
            let moved = (camera.position - p.position).as_vec3();
            p.clip_from_world * Mat4::from_translation(moved)
        });
        let uniform = TaaUniform {
            world_from_clip: jittered.inverse().to_cols_array_2d(),
            clip_from_world: clip_from_world.to_cols_array_2d(),
            previous_clip_from_world: previous.unwrap_or(clip_from_world).to_cols_array_2d(),
            blend: self.settings.blend.clamp(0.0, 1.0),
            gamma: self.settings.gamma.max(0.0),
            reset: u32::from(previous.is_none()),
            _pad0: 0,
        };
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&uniform));
        self.previous = Some(Previous {
            position: camera.position,
            clip_from_world,
        });
    }

    /// The resolve into the next history, copied back into `hdr` (the HDR target the frame was
    /// drawn into, which the resolve read).
    pub fn record(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        hdr: &wgpu::Texture,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let i = (self.frame % 2) as usize;
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("taa.resolve"),
                timestamp_writes: timestamps,
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.groups[i], &[]);
            if let Some(motion) = &self.motion {
                pass.set_bind_group(1, &motion.group, &[]);
            }
            pass.dispatch_workgroups(self.size.0.div_ceil(8), self.size.1.div_ceil(8), 1);
        }
        encoder.copy_texture_to_texture(
            self.histories[i].as_image_copy(),
            hdr.as_image_copy(),
            wgpu::Extent3d {
                width: self.size.0,
                height: self.size.1,
                depth_or_array_layers: 1,
            },
        );
        self.frame += 1;
    }

    /// Bytes of its targets.
    pub fn bytes(&self) -> u64 {
        let targets = 2 + u64::from(self.motion.is_some());
        targets * u64::from(self.size.0) * u64::from(self.size.1) * 8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_jitter_covers_the_pixel_evenly_and_repeats() {
        let points: Vec<Vec2> = (0..8).map(|i| jitter(i, 8)).collect();
        for p in &points {
            assert!(p.x >= -0.5 && p.x < 0.5 && p.y >= -0.5 && p.y < 0.5, "{p}");
        }
        // Each half of the pixel gets half of the points, along both axes.
        assert_eq!(points.iter().filter(|p| p.x < 0.0).count(), 4);
        assert_eq!(points.iter().filter(|p| p.y < 0.0).count(), 4);
        // Their mean is near the pixel's centre.
        let mean = points.iter().sum::<Vec2>() / 8.0;
        assert!(mean.length() < 0.07, "{mean}");
        assert_eq!(jitter(3, 8), jitter(11, 8));
    }

    #[test]
    fn the_jitter_moves_a_point_by_that_many_pixels() {
        let clip = Mat4::perspective_rh(1.0, 16.0 / 9.0, 0.1, 100.0);
        let size = (256, 144);
        let point = glam::Vec4::new(0.3, -0.2, -5.0, 1.0);
        let pixel = |m: Mat4| {
            let c = m * point;
            let ndc = c.truncate() / c.w;
            Vec2::new(
                (ndc.x * 0.5 + 0.5) * size.0 as f32,
                (0.5 - ndc.y * 0.5) * size.1 as f32,
            )
        };
        let offset = Vec2::new(0.25, -0.4);
        let moved = pixel(jittered(clip, offset, size)) - pixel(clip);
        assert!((moved - offset).length() < 1e-3, "{moved}");
    }
}
