//! The ocean: Tessendorf's FFT waves on the GPU and their surface.
//!
//! At start the modes of every cascade (`formats::ocean::modes`, in f64, rounded to f32) go to a storage
//! buffer. Each frame, in one compute pass (`ocean.simulate`, `shaders/ocean/`): `ocean_spectrum` turns
//! them into the spectra of eight fields at the frame's time, two real fields to a complex number;
//! `ocean_fft_rows` and `ocean_fft_columns` run the inverse FFT, the second also storing the fields in
//! two texture arrays (a layer a cascade). After the deferred lighting, the surface pass
//! (`ocean.surface`) copies the HDR target and depth, then draws a warped grid around the camera over
//! them, displaced by the fields and shaded forward, reflecting the sky-view LUT (or the frame's ambient
//! without a sky); the sky's aerial perspective then lies over it as over any surface.
//!
//! Created only when the pack has an ocean and the settings do not turn it off.

pub mod shader;

use glam::DVec3;
use std::cell::Cell;

use crate::Gpu;
use crate::camera::Camera;
use crate::gpu::{buffer, read_buffer};
use crate::shaders::Program;
use crate::shadows::ShadowMaps;
use formats::ocean::{self as physics, Cascade, MAX_FFT_SIZE, Ocean as OceanFile};
use shader::OceanMode;

/// The planet's radius (m), for the surface's curvature (the sky's Earth).
const PLANET_RADIUS_M: f32 = 6_360_000.0;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OceanSettings {
    /// False: no ocean even where the pack has one.
    pub enabled: bool,
    /// FFT size N: samples along each cascade's patch (rounded up to a power of two, 16 to 512).
    pub fft_size: u32,
    /// At most this many of the pack's cascades (its largest first), 1 to 4.
    pub max_cascades: u32,
    /// Quads along the side of the surface's grid.
    pub grid_quads: u32,
    /// Metres between the grid's vertices under the camera.
    pub grid_spacing_m: f32,
    /// Metres from the camera to the grid's edge at least; higher up it reaches past the horizon
    /// (1.5 times its distance, `sqrt(2 h R)`), so the sea covers the planet below a camera in space.
    pub grid_extent_m: f32,
    /// GGX alpha of the water where every wave is drawn (the glint's smallest spread).
    pub min_roughness: f32,
    /// Draw foam, the Jacobian and the normal's length as colours (tests).
    pub debug_jacobian: bool,
}

impl Default for OceanSettings {
    fn default() -> Self {
        OceanSettings {
            enabled: true,
            fft_size: 256,
            max_cascades: 4,
            grid_quads: 256,
            grid_spacing_m: 0.5,
            grid_extent_m: 80_000.0,
            min_roughness: 0.03,
            debug_jacobian: false,
        }
    }
}

pub struct Ocean {
    pub file: OceanFile,
    pub settings: OceanSettings,
    pub cascades: Vec<Cascade>,
    uniform: wgpu::Buffer,
    /// The FFT's working buffer: per cascade two planes of `N x N` vec4 (the fields after a frame).
    fft: wgpu::Buffer,
    spectrum: wgpu::ComputePipeline,
    rows: wgpu::ComputePipeline,
    columns: wgpu::ComputePipeline,
    simulate_group: wgpu::BindGroup,
    displacement_texture: wgpu::Texture,
    displacement: wgpu::TextureView,
    derivatives: wgpu::TextureView,
    sampler: wgpu::Sampler,
    /// The surface's motion for temporal anti-aliasing ([`Ocean::set_motion`]), when asked for.
    motion: Option<Motion>,
    /// The layouts of the surface's groups after the frame's (to build the moving variant).
    shadow_layout: Option<wgpu::BindGroupLayout>,
    sky_layout: Option<wgpu::BindGroupLayout>,
    /// The split sum's BRDF table (`crate::ibl::dfg_table`).
    dfg: wgpu::TextureView,
    surface_layout: wgpu::BindGroupLayout,
    surface_group: wgpu::BindGroup,
    /// The sky it reflects, when the scene has one.
    sky_group: Option<wgpu::BindGroup>,
    pipeline: wgpu::RenderPipeline,
    /// Copies of the HDR target and the depth under the surface.
    copies: SceneCopies,
    /// Each cascade's mean square slope (for the roughness of what is too fine to draw).
    slope_variance: [f32; 4],
    /// Bytes of buffers and textures the ocean holds.
    pub gpu_bytes: u64,
    /// The time the fields hold (none yet), and whether this frame's simulation still has to run:
    /// the waves depend on the time alone, so a frame at the same time (a still headless capture)
    /// reuses them.
    simulated_for: Cell<Option<f64>>,
    pending: Cell<bool>,
}

/// The previous frame's displacement and the surface's variant that writes its motion beside its
/// colour.
struct Motion {
    previous: wgpu::Texture,
    pipeline: wgpu::RenderPipeline,
}

fn field_array(device: &wgpu::Device, label: &str, n: u32, layers: u32) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: n,
            height: n,
            depth_or_array_layers: layers,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba16Float,
        // Copied from and to: the displacement is kept a frame for the surface's motion.
        usage: wgpu::TextureUsages::STORAGE_BINDING
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC
            | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    })
}

fn array_view(texture: &wgpu::Texture) -> wgpu::TextureView {
    texture.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        ..Default::default()
    })
}

/// Copies of the frame's HDR target and depth, which the surface reads while it draws over them.
struct SceneCopies {
    color: wgpu::Texture,
    depth: wgpu::Texture,
}

impl SceneCopies {
    fn new(
        device: &wgpu::Device,
        size: (u32, u32),
        hdr: wgpu::TextureFormat,
        depth: wgpu::TextureFormat,
    ) -> Self {
        let usage = wgpu::TextureUsages::COPY_DST | wgpu::TextureUsages::TEXTURE_BINDING;
        // The depth is read back too, by tests that ask where the ocean drew.
        let depth_usage = usage | wgpu::TextureUsages::COPY_SRC;
        SceneCopies {
            color: crate::gpu::texture_2d(device, "ocean.scene_color", size, hdr, usage),
            depth: crate::gpu::texture_2d(device, "ocean.scene_depth", size, depth, depth_usage),
        }
    }
}

/// What the surface pass reads: the uniform, the fields (displacement, derivatives) and their sampler,
/// the scene's copies, the split sum's BRDF table (the reflectance of the waves too fine to draw), and
/// the previous frame's displacement (this frame's where no motion is drawn).
fn surface_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    uniform: &wgpu::Buffer,
    fields: [&wgpu::TextureView; 4],
    sampler: &wgpu::Sampler,
    copies: &SceneCopies,
) -> wgpu::BindGroup {
    let color = copies.color.create_view(&Default::default());
    let depth = copies.depth.create_view(&Default::default());
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(shader::OCEAN_SURFACE.label),
        layout,
        entries: &shader::OCEAN_SURFACE.bind(&[
            uniform.as_entire_binding(),
            wgpu::BindingResource::TextureView(fields[0]),
            wgpu::BindingResource::TextureView(fields[1]),
            wgpu::BindingResource::Sampler(sampler),
            wgpu::BindingResource::TextureView(&color),
            wgpu::BindingResource::TextureView(&depth),
            wgpu::BindingResource::TextureView(fields[2]),
            wgpu::BindingResource::TextureView(fields[3]),
        ]),
    })
}

/// The warp `b` of the grid: `half sinh(b s) / sinh(b)` reaches `extent` at `s = 1` with steps of
/// `spacing` at the centre, i.e. `b / sinh(b) = spacing quads / (2 extent)` (bisection); an even grid
/// (b near 0) when even spacing already reaches the extent.
fn grid_warp(spacing: f64, extent: f64, quads: u32) -> f64 {
    let target = spacing * quads as f64 / (2.0 * extent);
    if target >= 1.0 {
        return 1e-3;
    }
    let (mut lo, mut hi) = (1e-3_f64, 50.0_f64);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if mid / mid.sinh() > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The modes of `cascade` as the GPU gets them: `formats::ocean::modes` rounded to f32 (kept in f64,
/// so a reference can start from exactly what the GPU starts from), but for `w`, which the GPU holds
/// exactly as whole cycles per repeat period.
pub fn uploaded_modes(
    file: &OceanFile,
    cascade_index: usize,
    cascade: &Cascade,
    n: u32,
) -> Vec<physics::Mode> {
    let round = |v: f64| v as f32 as f64;
    physics::modes(file, cascade_index, cascade, n)
        .into_iter()
        .map(|m| physics::Mode {
            h0: m.h0.map(round),
            h0_minus_conj: m.h0_minus_conj.map(round),
            k: m.k.map(round),
            omega: m.omega,
        })
        .collect()
}

/// Field `field` (in the order of `reference::ocean::FIELDS`: plane 0's four, then plane 1's) of
/// `cascade` from [`Ocean::read_fields`], row-major.
pub fn field(fields: &[[f32; 4]], n: usize, cascade: usize, field: usize) -> Vec<f64> {
    let plane = cascade * 2 + field / 4;
    fields[plane * n * n..(plane + 1) * n * n]
        .iter()
        .map(|v| f64::from(v[field % 4]))
        .collect()
}

/// The FFT's twiddles `exp(2 pi i j / n)` for `j < n / 2`, computed in f64.
pub fn twiddles(n: u32) -> Vec<[f32; 2]> {
    (0..n / 2)
        .map(|j| {
            let (s, c) = (std::f64::consts::TAU * j as f64 / n as f64).sin_cos();
            [c as f32, s as f32]
        })
        .collect()
}

/// The mean square slope `integral of k^2 Psi` over `cascade`'s band at size `n`.
fn slope_variance(file: &OceanFile, cascade: &Cascade, n: u32) -> f64 {
    let dk = std::f64::consts::TAU / cascade.patch_m;
    let half = n as i64 / 2;
    let mut sum = 0.0;
    for nz in (1 - half)..half {
        for nx in (1 - half)..half {
            let k = [nx as f64 * dk, nz as f64 * dk];
            let k2 = k[0] * k[0] + k[1] * k[1];
            let kl = k2.sqrt();
            if kl > 0.0 && kl >= cascade.min_k && kl < cascade.max_k {
                sum += k2 * file.psi(k) * dk * dk;
            }
        }
    }
    sum
}

impl Ocean {
    /// The ocean of the pack's `file` at `settings`, over a frame of `size` whose HDR target and depth
    /// have these formats, reflecting `sky`'s sky-view LUT when there is one.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        gpu: &Gpu,
        file: &OceanFile,
        settings: &OceanSettings,
        frame_layout: &wgpu::BindGroupLayout,
        shadow_layout: Option<&wgpu::BindGroupLayout>,
        sky: Option<&crate::sky::SkyLuts>,
        size: (u32, u32),
        formats: (wgpu::TextureFormat, wgpu::TextureFormat),
    ) -> Self {
        let (hdr_format, depth_format) = formats;
        let device = &gpu.device;
        let settings = &OceanSettings {
            fft_size: settings
                .fft_size
                .clamp(16, MAX_FFT_SIZE)
                .next_power_of_two(),
            ..*settings
        };
        let n = settings.fft_size;
        let count = (settings.max_cascades.clamp(1, 4) as usize).min(file.patch_sizes_m.len());
        let cascades: Vec<Cascade> = physics::cascades(&file.patch_sizes_m[..count], n);
        let layers = cascades.len() as u32;
        let texels = u64::from(n) * u64::from(n);

        let mut modes: Vec<OceanMode> = Vec::with_capacity((texels * u64::from(layers)) as usize);
        let mut variances = [0.0f32; 4];
        for (index, cascade) in cascades.iter().enumerate() {
            modes.extend(
                uploaded_modes(file, index, cascade, n)
                    .iter()
                    .map(|m| OceanMode {
                        h0: [m.h0[0], m.h0[1], m.h0_minus_conj[0], m.h0_minus_conj[1]]
                            .map(|v| v as f32),
                        k_omega: [
                            m.k[0] as f32,
                            m.k[1] as f32,
                            m.omega as f32,
                            m.cycles_per_repeat() as f32,
                        ],
                    }),
            );
            variances[index] = slope_variance(file, cascade, n) as f32;
        }
        let storage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
        let mode_buffer = buffer(
            device,
            "ocean.modes",
            (modes.len() * std::mem::size_of::<OceanMode>()) as u64,
            storage,
        );
        gpu.queue
            .write_buffer(&mode_buffer, 0, bytemuck::cast_slice(&modes));
        let twiddle_buffer = buffer(device, "ocean.twiddles", u64::from(n / 2) * 8, storage);
        gpu.queue
            .write_buffer(&twiddle_buffer, 0, bytemuck::cast_slice(&twiddles(n)));
        let fft_bytes = texels * 2 * u64::from(layers) * 16;
        let fft = buffer(
            device,
            "ocean.fft",
            fft_bytes,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        );
        let uniform = buffer(
            device,
            "ocean.uniform",
            std::mem::size_of::<shader::Ocean>() as u64,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        );
        let displacement_texture = field_array(device, "ocean.displacement", n, layers);
        let displacement = array_view(&displacement_texture);
        let derivatives = array_view(&field_array(device, "ocean.derivatives", n, layers));

        let program = Program::ocean_simulate();
        let simulate_layout = shader::OCEAN_SIMULATE.create(device, wgpu::ShaderStages::COMPUTE);
        let simulate_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(shader::OCEAN_SIMULATE.label),
            layout: &simulate_layout,
            entries: &shader::OCEAN_SIMULATE.bind(&[
                uniform.as_entire_binding(),
                mode_buffer.as_entire_binding(),
                twiddle_buffer.as_entire_binding(),
                fft.as_entire_binding(),
                wgpu::BindingResource::TextureView(&displacement),
                wgpu::BindingResource::TextureView(&derivatives),
            ]),
        });
        let stage = |entry| program.compute_pipeline(device, &[&simulate_layout], entry);

        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("ocean.sampler"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let surface_layout =
            shader::OCEAN_SURFACE.create(device, wgpu::ShaderStages::VERTEX_FRAGMENT);
        let copies = SceneCopies::new(device, size, hdr_format, depth_format);
        let sky_layout = shader::OCEAN_SKY.create(device, wgpu::ShaderStages::VERTEX_FRAGMENT);
        let sky_group = sky.map(|luts| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(shader::OCEAN_SKY.label),
                layout: &sky_layout,
                entries: &shader::OCEAN_SKY.bind(&[
                    luts.uniform.as_entire_binding(),
                    wgpu::BindingResource::TextureView(&luts.skyview),
                ]),
            })
        });
        let mut groups: Vec<&wgpu::BindGroupLayout> = vec![frame_layout, &surface_layout];
        groups.extend(shadow_layout);
        if sky.is_some() {
            groups.push(&sky_layout);
        }
        let pipeline = surface_pipeline(
            device,
            &Program::ocean_surface(shadow_layout.is_some(), sky.is_some()),
            &groups,
            ("vs_ocean", "fs_ocean"),
            &[Some(wgpu::ColorTargetState {
                format: hdr_format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
            depth_format,
        );
        let dfg = crate::ibl::dfg_texture(gpu);
        let surface_group = surface_group(
            device,
            &surface_layout,
            &uniform,
            [&displacement, &derivatives, &dfg, &displacement],
            &sampler,
            &copies,
        );
        Ocean {
            file: file.clone(),
            settings: *settings,
            cascades,
            spectrum: stage("ocean_spectrum"),
            rows: stage("ocean_fft_rows"),
            columns: stage("ocean_fft_columns"),
            simulate_group,
            surface_group,
            sky_group,
            surface_layout,
            pipeline,
            copies,
            displacement_texture,
            displacement,
            derivatives,
            dfg,
            sampler,
            motion: None,
            shadow_layout: shadow_layout.cloned(),
            sky_layout: sky.map(|_| sky_layout),
            uniform,
            fft,
            slope_variance: variances,
            gpu_bytes: (modes.len() * std::mem::size_of::<OceanMode>()) as u64
                + fft_bytes
                + 2 * texels * u64::from(layers) * 8,
            simulated_for: Cell::new(None),
            pending: Cell::new(false),
        }
    }

    /// Follows the frame's new size (the copies of what lies under the surface).
    pub fn resize(&mut self, device: &wgpu::Device, size: (u32, u32)) {
        self.copies = SceneCopies::new(
            device,
            size,
            self.copies.color.format(),
            self.copies.depth.format(),
        );
        self.rebind(device);
    }

    /// The frame's uniform for `camera` at `time_s`.
    pub fn uniform_data(&self, camera: DVec3, time_s: f64) -> shader::Ocean {
        let n = self.settings.fft_size;
        let mut patch = [1.0f32; 4];
        let mut uv = [0.0f32; 8];
        for (c, cascade) in self.cascades.iter().enumerate() {
            patch[c] = cascade.patch_m as f32;
            uv[2 * c] = (camera.x / cascade.patch_m).rem_euclid(1.0) as f32;
            uv[2 * c + 1] = (camera.z / cascade.patch_m).rem_euclid(1.0) as f32;
        }
        // The grid's centre snaps to twice its spacing so its inner vertices stay put in the world.
        let snap = 2.0 * f64::from(self.settings.grid_spacing_m.max(1e-3));
        let centre = |v: f64| ((v / snap).round() * snap - v) as f32;
        let s = &self.settings;
        // Modulo the period every mode repeats with, split so the GPU's phases stay precise (see
        // `shaders/ocean/spectrum.wgsl`).
        let time = time_s.rem_euclid(physics::REPEAT_S);
        let height = (camera.y - self.file.sea_level_m).max(0.0);
        let horizon = (2.0 * height * f64::from(PLANET_RADIUS_M)).sqrt();
        let extent = f64::from(s.grid_extent_m.max(1.0)).max(1.5 * horizon);
        let warp = grid_warp(
            f64::from(s.grid_spacing_m.max(1e-3)),
            extent,
            s.grid_quads.max(1),
        );
        shader::Ocean {
            fft_size: n,
            cascade_count: self.cascades.len() as u32,
            log2_fft_size: n.trailing_zeros(),
            grid_quads: s.grid_quads.max(1),
            patch_m: patch,
            slope_variance: self.slope_variance,
            camera_uv: [[uv[0], uv[1], uv[2], uv[3]], [uv[4], uv[5], uv[6], uv[7]]],
            time_whole_s: time.floor() as u32,
            choppiness: self.file.choppiness as f32,
            surface_height_m: (self.file.sea_level_m - camera.y) as f32,
            planet_radius_m: PLANET_RADIUS_M,
            grid_centre_m: [centre(camera.x), centre(camera.z)],
            grid_extent_m: extent as f32,
            grid_warp: warp as f32,
            absorption_per_m: self.file.absorption_per_m.map(|a| a as f32),
            debug_view: if s.debug_jacobian { 1.0 } else { 0.0 },
            time_fraction_s: time.fract() as f32,
            scattering_per_m: self.file.scattering_per_m.map(|a| a as f32),
            min_roughness: s.min_roughness.clamp(1e-3, 1.0),
            _pad: [0.0; 3],
        }
    }

    pub fn prepare(&self, queue: &wgpu::Queue, camera: &Camera, time_s: f64) {
        let data = self.uniform_data(camera.position, time_s);
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&data));
        if self.simulated_for.replace(Some(time_s)) != Some(time_s) {
            self.pending.set(true);
        }
    }

    /// Whether this frame needs the simulation (the time moved since the fields were made); asking
    /// answers once per [`Ocean::prepare`].
    pub fn simulation_due(&self) -> bool {
        self.pending.replace(false)
    }

    /// Records the simulation: spectra, then the inverse FFT of rows and of columns.
    pub fn record_simulation(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let n = self.settings.fft_size;
        let layers = self.cascades.len() as u32;
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("ocean.simulate"),
            timestamp_writes: timestamps,
        });
        pass.set_bind_group(0, &self.simulate_group, &[]);
        pass.set_pipeline(&self.spectrum);
        pass.dispatch_workgroups(n.div_ceil(8), n.div_ceil(8), layers);
        pass.set_pipeline(&self.rows);
        pass.dispatch_workgroups(n, 2, layers);
        pass.set_pipeline(&self.columns);
        pass.dispatch_workgroups(n, 2, layers);
    }

    /// Keeps the previous frame's displacement and draws the surface's motion beside its colour
    /// (`on`; the frame's group has `frame_layout`), or neither.
    pub fn set_motion(
        &mut self,
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        on: bool,
    ) {
        let size = self.displacement_texture.size();
        let field_bytes = u64::from(size.width)
            * u64::from(size.height)
            * u64::from(size.depth_or_array_layers)
            * 8;
        if self.motion.is_some() {
            self.gpu_bytes -= field_bytes;
        }
        self.motion = on.then(|| {
            let previous = field_array(
                device,
                "ocean.previous_displacement",
                size.width,
                size.depth_or_array_layers,
            );
            let mut groups: Vec<&wgpu::BindGroupLayout> = vec![frame_layout, &self.surface_layout];
            groups.extend(&self.shadow_layout);
            groups.extend(&self.sky_layout);
            let target = |format: wgpu::TextureFormat| {
                Some(wgpu::ColorTargetState {
                    format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })
            };
            let targets = [
                target(self.copies.color.format()),
                target(crate::taa::MOTION_FORMAT),
            ];
            let pipeline = surface_pipeline(
                device,
                &Program::ocean_surface(self.shadow_layout.is_some(), self.sky_layout.is_some()),
                &groups,
                ("vs_ocean_moving", "fs_ocean_moving"),
                &targets,
                self.copies.depth.format(),
            );
            Motion { previous, pipeline }
        });
        if self.motion.is_some() {
            self.gpu_bytes += field_bytes;
        }
        self.rebind(device);
    }

    /// The surface group again, over the current copies and fields.
    fn rebind(&mut self, device: &wgpu::Device) {
        let previous = self.motion.as_ref().map(|m| array_view(&m.previous));
        self.surface_group = surface_group(
            device,
            &self.surface_layout,
            &self.uniform,
            [
                &self.displacement,
                &self.derivatives,
                &self.dfg,
                previous.as_ref().unwrap_or(&self.displacement),
            ],
            &self.sampler,
            &self.copies,
        );
    }

    /// Records the copy of this frame's displacement, before the simulation moves it on, as the
    /// previous frame's (where the motion is drawn; at a still time the two are then the same).
    pub fn record_keep_previous(&self, encoder: &mut wgpu::CommandEncoder) {
        if let Some(motion) = &self.motion {
            encoder.copy_texture_to_texture(
                self.displacement_texture.as_image_copy(),
                motion.previous.as_image_copy(),
                self.displacement_texture.size(),
            );
        }
    }

    /// Records the surface over the lit scene: copies `hdr` and `depth` (whose views `hdr_view` and
    /// `depth_view` it then draws into, depth-tested and writing depth); with `motion` (where
    /// [`Ocean::set_motion`] is on), writes the surface's motion there too, after `load`ing it.
    #[allow(clippy::too_many_arguments)]
    pub fn record_surface(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        frame_group: &wgpu::BindGroup,
        shadows: Option<ShadowMaps<'_>>,
        (hdr, hdr_view): (&wgpu::Texture, &wgpu::TextureView),
        (depth, depth_view): (&wgpu::Texture, &wgpu::TextureView),
        motion: Option<(&wgpu::TextureView, wgpu::LoadOp<wgpu::Color>)>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let moving = self.motion.as_ref().zip(motion);
        encoder.copy_texture_to_texture(
            hdr.as_image_copy(),
            self.copies.color.as_image_copy(),
            hdr.size(),
        );
        encoder.copy_texture_to_texture(
            depth.as_image_copy(),
            self.copies.depth.as_image_copy(),
            depth.size(),
        );
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("ocean.surface"),
            color_attachments: &[
                Some(crate::gpu::attachment(hdr_view, wgpu::LoadOp::Load)),
                moving.map(|(_, (view, load))| crate::gpu::attachment(view, load)),
            ][..1 + usize::from(moving.is_some())],
            depth_stencil_attachment: Some(crate::gpu::depth_attachment(
                depth_view,
                wgpu::LoadOp::Load,
            )),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(moving.map_or(&self.pipeline, |(m, _)| &m.pipeline));
        pass.set_bind_group(0, frame_group, &[]);
        pass.set_bind_group(1, &self.surface_group, &[]);
        for (index, group) in (2..).zip(
            shadows
                .map(|maps| maps.group)
                .into_iter()
                .chain(&self.sky_group),
        ) {
            pass.set_bind_group(index, group, &[]);
        }
        let quads = self.settings.grid_quads.max(1);
        pass.draw(0..6 * quads * quads, 0..1);
    }

    /// The fields of every cascade after the last submitted frame, as the FFT left them (f32; per
    /// cascade, plane 0 then plane 1, each `N x N` vec4 row-major; waits for the GPU).
    pub fn read_fields(&self, gpu: &Gpu) -> Vec<[f32; 4]> {
        bytemuck::pod_collect_to_vec(&read_buffer(gpu, &self.fft))
    }

    /// The depth under the surface in the last submitted frame (what the scene drew before the
    /// ocean; reversed Z, row-major; waits for the GPU): where the frame's depth differs, the ocean
    /// drew.
    pub fn read_depth_under(&self, gpu: &Gpu) -> Vec<f32> {
        bytemuck::pod_collect_to_vec(&crate::capture::read_texture(gpu, &self.copies.depth, 4))
    }
}

fn surface_pipeline(
    device: &wgpu::Device,
    program: &Program,
    groups: &[&wgpu::BindGroupLayout],
    (vertex, fragment): (&str, &str),
    targets: &[Option<wgpu::ColorTargetState>],
    depth: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    program
        .render_pipeline(vertex)
        .fragment(fragment, targets)
        .primitive(wgpu::PrimitiveState {
            cull_mode: None,
            ..Default::default()
        })
        .depth(wgpu::DepthStencilState {
            format: depth,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Greater),
            stencil: Default::default(),
            bias: Default::default(),
        })
        .build(device, groups)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_warp_gives_its_spacing_and_extent() {
        for (spacing, extent, quads) in
            [(0.5, 80_000.0, 256), (0.25, 30_000.0, 64), (0.5, 100.0, 64)]
        {
            let b = grid_warp(spacing, extent, quads);
            let offset = |s: f64| extent * (b * s).sinh() / b.sinh();
            // The step at the centre: the warp's slope there over one quad.
            let step = (offset(1e-6) / 1e-6) * 2.0 / quads as f64;
            assert!(
                (step / spacing - 1.0).abs() < 1e-3,
                "{spacing} {extent}: {step}"
            );
            assert!((offset(1.0) - extent).abs() < 1e-6 * extent);
        }
    }
}
