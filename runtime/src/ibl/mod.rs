//! Image-based light from the sky: a radiance cube of the atmosphere around the observer whose mips
//! average the sky over their texels (`shaders/ibl/prefilter.wgsl`), which the lighting integrates
//! against the GGX BRDF per pixel by filtered importance sampling for the ambient's specular lobe
//! (`shaders/ibl/ibl.wgsl`: each sample reads the mip of its share of the sphere, and the sky
//! itself where that is finer than the first mip); the lobe's directional albedo comes from the
//! split sum's table, and the diffuse lobe stays on the sky's harmonics. Made again only when the
//! sun or the camera's altitude moves (after that frame's sky LUTs).
//!
//! Created only when the pack has a sky whose light is the ambient (not a uniform ambient of the
//! scene's or the settings'), and [`IblSettings::enabled`]; without it the lighting is built with the
//! harmonics' fallback (`shaders/ibl/none.wgsl`) and no cube exists.

pub mod shader;

use std::cell::Cell;

use crate::Gpu;
use crate::shaders::Program;
use crate::sky::{SkyLuts, SkyView};
use shader::{IBL, IBL_PREFILTER, IblBake, IblLight};

#[cfg(test)]
mod tests {
    #[test]
    fn the_brdf_table_conserves_energy_where_it_should() {
        let table = super::dfg_table();
        let n = super::DFG_SIZE;
        for row in 0..n {
            for column in 0..n {
                let [a, b] = table[row * n + column];
                assert!(
                    a >= 0.0 && b >= 0.0 && a + b <= 1.0 + 1e-3,
                    "{row} {column}: {a} {b}"
                );
            }
        }
        // Smooth and seen head on: all of F0 reflected (A + B = 1), B small.
        let [a, b] = table[n - 1];
        assert!((a + b - 1.0).abs() < 0.02 && b < 0.01, "{a} {b}");
        // Rough loses energy to single scattering (the compensation's job).
        let [a, b] = table[(n - 1) * n + n / 2];
        assert!(a + b < 0.8, "{a} {b}");
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IblSettings {
    pub enabled: bool,
    /// Texels across a face of the cube's first mip (roughness 0).
    pub size: u32,
    /// Mips, each half the one before (at most what the size allows).
    pub mips: u32,
    /// Samples of the specular lobe per pixel in the lighting.
    pub lobe_samples: u32,
    /// Points of the sky across a texel of the first mip (samples^2 a texel, averaged); the further
    /// mips average the one before.
    pub samples: u32,
}

impl Default for IblSettings {
    fn default() -> Self {
        IblSettings {
            enabled: true,
            size: 64,
            mips: 6,
            lobe_samples: 32,
            samples: 4,
        }
    }
}

/// The part of a lobe sample's share of the sphere the lighting's read of the cube averages over:
/// the whole share blurs the sky across the horizon (ground light leaks into the lobe), much less
/// leaves the samples' pattern in the result. Chosen from the report's `ibl` cases (0.25: 2.5%,
/// 0.5: 2.5%, 1: 3.2% at 32 samples).
const LOBE_SHARE: f32 = 0.5;

struct Mip {
    size: u32,
    group: wgpu::BindGroup,
}

pub struct Ibl {
    pub settings: IblSettings,
    pub layout: wgpu::BindGroupLayout,
    pub group: wgpu::BindGroup,
    cube: wgpu::Texture,
    ground: (wgpu::ComputePipeline, wgpu::BindGroup),
    prefilter: wgpu::ComputePipeline,
    mips: Vec<Mip>,
    /// The view the cube holds.
    made_for: Cell<Option<SkyView>>,
}

impl Ibl {
    /// The cube of `settings` over the sky's `luts`; `layout` is [`IBL`]'s, which the lighting was
    /// built with.
    pub fn new(
        gpu: &Gpu,
        settings: IblSettings,
        luts: &SkyLuts,
        layout: wgpu::BindGroupLayout,
    ) -> Self {
        let device = &gpu.device;
        let size = settings.size.clamp(4, 1024);
        let mips = settings.mips.clamp(1, 32 - size.leading_zeros());
        let settings = IblSettings {
            size,
            mips,
            samples: settings.samples.max(1),
            lobe_samples: settings.lobe_samples.max(1),
            ..settings
        };
        let cube = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("ibl.cube"),
            size: wgpu::Extent3d {
                width: size,
                height: size,
                depth_or_array_layers: 6,
            },
            mip_level_count: mips,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: crate::gpu::HDR_FORMAT,
            usage: wgpu::TextureUsages::STORAGE_BINDING | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let light = wgpu::util::DeviceExt::create_buffer_init(
            device,
            &wgpu::util::BufferInitDescriptor {
                label: Some("ibl.light"),
                contents: bytemuck::bytes_of(&IblLight {
                    ground: [0.0; 4],
                    samples: settings.lobe_samples,
                    share: LOBE_SHARE,
                    _pad0: 0,
                    _pad1: 0,
                }),
                usage: wgpu::BufferUsages::STORAGE,
            },
        );
        let prefilter_layout = IBL_PREFILTER.create(device, wgpu::ShaderStages::COMPUTE);
        let program = Program::ibl_prefilter();
        let prefilter = program.compute_pipeline(device, &[&prefilter_layout], "cs_prefilter");
        let ground_pipeline = program.compute_pipeline(device, &[&prefilter_layout], "cs_ground");
        let mut ground_group = None;
        // Mip 0 reads the sky, not a mip before it: its group binds a placeholder there.
        let placeholder = crate::gpu::texture_2d(
            device,
            "ibl.placeholder",
            (1, 1),
            crate::gpu::HDR_FORMAT,
            wgpu::TextureUsages::TEXTURE_BINDING,
        )
        .create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        let mip_view = |mip: u32| {
            cube.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2Array),
                base_mip_level: mip,
                mip_level_count: Some(1),
                ..Default::default()
            })
        };
        let mips: Vec<Mip> = (0..mips)
            .map(|mip| {
                let mip_size = (size >> mip).max(1);
                let bake = IblBake {
                    size: mip_size,
                    mip,
                    mips,
                    samples: settings.samples,
                };
                let uniform = wgpu::util::DeviceExt::create_buffer_init(
                    device,
                    &wgpu::util::BufferInitDescriptor {
                        label: Some("ibl.bake"),
                        contents: bytemuck::bytes_of(&bake),
                        usage: wgpu::BufferUsages::STORAGE,
                    },
                );
                let view = mip_view(mip);
                let previous = match mip {
                    0 => placeholder.clone(),
                    _ => mip_view(mip - 1),
                };
                let group = IBL_PREFILTER.bind_group(
                    device,
                    &prefilter_layout,
                    &[
                        luts.uniform.as_entire_binding(),
                        wgpu::BindingResource::TextureView(&luts.skyview),
                        wgpu::BindingResource::TextureView(luts.transmittance()),
                        light.as_entire_binding(),
                        uniform.as_entire_binding(),
                        wgpu::BindingResource::TextureView(&view),
                        wgpu::BindingResource::TextureView(&previous),
                    ],
                );
                if mip == 0 {
                    ground_group = Some(group.clone());
                }
                Mip {
                    size: mip_size,
                    group,
                }
            })
            .collect();
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("ibl"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        let cube_view = cube.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::Cube),
            ..Default::default()
        });
        let dfg = dfg_texture(gpu);
        let group = IBL.bind_group(
            device,
            &layout,
            &[
                wgpu::BindingResource::TextureView(&cube_view),
                wgpu::BindingResource::Sampler(&sampler),
                wgpu::BindingResource::TextureView(&dfg),
                luts.uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(&luts.skyview),
                light.as_entire_binding(),
            ],
        );
        Ibl {
            settings,
            layout,
            group,
            cube,
            ground: (ground_pipeline, ground_group.expect("at least one mip")),
            prefilter,
            mips,
            made_for: Cell::new(None),
        }
    }

    /// The layout the lighting reads the cube with.
    pub fn layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
        IBL.create(
            device,
            wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::COMPUTE,
        )
    }

    /// Bytes of the cube.
    pub fn bytes(&self) -> u64 {
        (0..self.cube.mip_level_count())
            .map(|m| u64::from((self.settings.size >> m).max(1)).pow(2) * 6 * 8)
            .sum()
    }

    /// Makes the cube again when the sky's `view` moved since it was made (after the frame's sky
    /// LUTs, which it reads).
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, view: &SkyView) {
        if self.made_for.get() == Some(*view) {
            return;
        }
        self.made_for.set(Some(*view));
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("ibl.prefilter"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.ground.0);
        pass.set_bind_group(0, &self.ground.1, &[]);
        pass.dispatch_workgroups(1, 1, 1);
        pass.set_pipeline(&self.prefilter);
        for mip in &self.mips {
            pass.set_bind_group(0, &mip.group, &[]);
            let n = mip.size.div_ceil(8);
            pass.dispatch_workgroups(n, n, 6);
        }
    }
}

/// Texels of the split sum's BRDF table along n.v and along roughness.
pub const DFG_SIZE: usize = 32;
/// GGX samples per texel of the table.
const DFG_SAMPLES: usize = 512;

/// The split sum's BRDF term (Karis 2013): per n.v (columns, 0 to 1 at texel centres' ends) and
/// perceptual roughness (rows), the scale A and bias B of F0 in the directional albedo of the GGX
/// BRDF with the height-correlated Smith term and Schlick's Fresnel, integrated by importance
/// sampling in f64.
pub fn dfg_table() -> Vec<[f32; 2]> {
    let radical = |i: u32| f64::from(i.reverse_bits()) / 4_294_967_296.0;
    let mut out = Vec::with_capacity(DFG_SIZE * DFG_SIZE);
    for row in 0..DFG_SIZE {
        let roughness = (row as f64 / (DFG_SIZE - 1) as f64).max(0.045);
        let a = roughness * roughness;
        for column in 0..DFG_SIZE {
            let n_dot_v = (column as f64 / (DFG_SIZE - 1) as f64).max(1e-4);
            let v = glam::DVec3::new((1.0 - n_dot_v * n_dot_v).sqrt(), 0.0, n_dot_v);
            let (mut scale, mut bias) = (0.0, 0.0);
            for i in 0..DFG_SAMPLES {
                let u = (i as f64 + 0.5) / DFG_SAMPLES as f64;
                let phi = 2.0 * std::f64::consts::PI * radical(i as u32);
                let cos_theta = ((1.0 - u) / (1.0 + (a * a - 1.0) * u)).sqrt();
                let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
                let h = glam::DVec3::new(phi.cos() * sin_theta, phi.sin() * sin_theta, cos_theta);
                let v_dot_h = v.dot(h);
                let l = 2.0 * v_dot_h * h - v;
                if l.z <= 0.0 || v_dot_h <= 0.0 {
                    continue;
                }
                let a2 = a * a;
                let gv = l.z * (n_dot_v * n_dot_v * (1.0 - a2) + a2).sqrt();
                let gl = n_dot_v * (l.z * l.z * (1.0 - a2) + a2).sqrt();
                let g2 = 2.0 * l.z * n_dot_v / (gv + gl);
                let visible = g2 * v_dot_h / (cos_theta * n_dot_v);
                let fc = (1.0 - v_dot_h).powi(5);
                scale += (1.0 - fc) * visible;
                bias += fc * visible;
            }
            let n = DFG_SAMPLES as f64;
            // The albedo is at most 1; at n.v near 0 the estimator's spread passes it by a percent.
            let total = ((scale + bias) / n).max(1.0);
            out.push([(scale / n / total) as f32, (bias / n / total) as f32]);
        }
    }
    out
}

/// The split sum's BRDF table ([`dfg_table`]) as a texture (rg: scale and bias of F0).
pub(crate) fn dfg_texture(gpu: &Gpu) -> wgpu::TextureView {
    let texels: Vec<u16> = dfg_table()
        .iter()
        .flat_map(|&[a, b]| [a, b, 0.0, 1.0].map(|v| half::f16::from_f32(v).to_bits()))
        .collect();
    let size = DFG_SIZE as u32;
    let texture = crate::gpu::texture_2d(
        &gpu.device,
        "ibl.dfg",
        (size, size),
        crate::gpu::HDR_FORMAT,
        wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
    );
    gpu.queue.write_texture(
        texture.as_image_copy(),
        bytemuck::cast_slice(&texels),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(size * 8),
            rows_per_image: Some(size),
        },
        texture.size(),
    );
    texture.create_view(&Default::default())
}

/// One surface the measurement evaluates the lighting's ambient specular reflection for: a metal of
/// reflectance `f0` (grey) with unit `normal`, perceptual `roughness`, seen from unit `view` (toward
/// the viewer).
#[derive(Clone, Copy, Debug)]
pub struct SpecularCase {
    pub normal: glam::Vec3,
    pub roughness: f32,
    pub view: glam::Vec3,
    pub f0: f32,
}

impl Ibl {
    /// The lighting's ambient specular radiance (nits) for each case, as `lighting/ambient.wgsl`
    /// computes it from this cube (waits for the GPU). `frame` is the frame's uniform, objects and
    /// counters (the program declares the frame's group).
    pub fn measure(
        &self,
        gpu: &Gpu,
        frame: [&wgpu::Buffer; 3],
        cases: &[SpecularCase],
    ) -> Vec<glam::Vec3> {
        let device = &gpu.device;
        let data: Vec<[f32; 4]> = cases
            .iter()
            .flat_map(|c| {
                [
                    [c.normal.x, c.normal.y, c.normal.z, c.roughness],
                    [c.view.x, c.view.y, c.view.z, c.f0],
                ]
            })
            .collect();
        let input = wgpu::util::DeviceExt::create_buffer_init(
            device,
            &wgpu::util::BufferInitDescriptor {
                label: Some("ibl.measure.cases"),
                contents: bytemuck::cast_slice(&data),
                usage: wgpu::BufferUsages::STORAGE,
            },
        );
        let bytes = (cases.len().max(1) * 16) as u64;
        let output = crate::gpu::buffer(
            device,
            "ibl.measure.results",
            bytes,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        );
        let frame_layout = crate::shaders::FRAME.create(device, wgpu::ShaderStages::COMPUTE);
        let measure_layout = shader::IBL_MEASURE.create(device, wgpu::ShaderStages::COMPUTE);
        let pipeline = Program::ibl_measure().compute_pipeline(
            device,
            &[&frame_layout, &self.layout, &measure_layout],
            "cs_ibl_measure",
        );
        let frame_group = crate::shaders::FRAME.bind_group(
            device,
            &frame_layout,
            &frame.map(|b| b.as_entire_binding()),
        );
        let measure_group = shader::IBL_MEASURE.bind_group(
            device,
            &measure_layout,
            &[input.as_entire_binding(), output.as_entire_binding()],
        );
        let readback = crate::gpu::readback_buffer(device, "ibl.measure.readback", bytes);
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &frame_group, &[]);
            pass.set_bind_group(1, &self.group, &[]);
            pass.set_bind_group(2, &measure_group, &[]);
            pass.dispatch_workgroups((cases.len() as u32).div_ceil(64), 1, 1);
        }
        encoder.copy_buffer_to_buffer(&output, 0, &readback, 0, bytes);
        let values: Vec<[f32; 4]> =
            bytemuck::pod_collect_to_vec(&crate::gpu::submit_and_read(gpu, encoder, &readback));
        values
            .iter()
            .take(cases.len())
            .map(|v| glam::Vec3::new(v[0], v[1], v[2]))
            .collect()
    }
}
