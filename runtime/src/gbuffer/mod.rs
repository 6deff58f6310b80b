//! The G-buffer: every deferred sub-mesh (and the terrain) writes its surface into four colour targets and a reversed-Z
//! depth buffer (cleared to 0 = infinitely far, compare `Greater`).
//!
//! | target | format | contents |
//! |---|---|---|
//! | `gbuffer.base_color` | Rgba8UnormSrgb | base colour |
//! | `gbuffer.normal` | Rg16Float | octahedral normal, camera-relative world space |
//! | `gbuffer.material` | Rgba8Unorm | metallic, roughness, occlusion |
//! | `gbuffer.emissive` | Rgba16Float | emitted radiance, pre-exposed |
//! | `gbuffer.depth` | Depth32Float | reversed Z, infinite far plane |

pub mod shader;

use crate::scene::{Draw, GpuScene};
use crate::shaders::Program;

pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
pub const COLOR_FORMATS: [(&str, wgpu::TextureFormat); 4] = [
    ("gbuffer.base_color", wgpu::TextureFormat::Rgba8UnormSrgb),
    ("gbuffer.normal", wgpu::TextureFormat::Rg16Float),
    ("gbuffer.material", wgpu::TextureFormat::Rgba8Unorm),
    ("gbuffer.emissive", wgpu::TextureFormat::Rgba16Float),
];

/// The vertex layout of `formats::pack::Vertex`: position, normal, tangent, uv.
pub const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4, 3 => Float32x2];

pub fn vertex_layout() -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<formats::pack::Vertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &VERTEX_ATTRIBUTES,
    }
}

/// The G-buffer targets at one size.
pub struct Targets {
    pub color: Vec<wgpu::TextureView>,
    pub depth: wgpu::TextureView,
    /// The depth target itself (copyable, for tests and measurements).
    pub depth_texture: wgpu::Texture,
}

impl Targets {
    pub fn new(device: &wgpu::Device, (width, height): (u32, u32)) -> Self {
        let make = |label, format| {
            crate::gpu::texture_2d(
                device,
                label,
                (width, height),
                format,
                wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING
                    | wgpu::TextureUsages::COPY_SRC,
            )
        };
        let depth_texture = make("gbuffer.depth", DEPTH_FORMAT);
        Targets {
            color: COLOR_FORMATS
                .iter()
                .map(|&(label, format)| make(label, format).create_view(&Default::default()))
                .collect(),
            depth: depth_texture.create_view(&Default::default()),
            depth_texture,
        }
    }
}

/// Records draws of `scene` with `pipeline`, the frame group at 0 and materials at 1. Every pass draws
/// the pack's meshes through here, so a mesh that is not resident (under a GPU budget,
/// [`crate::residency`]) is skipped by all of them.
pub fn draw_meshes(pass: &mut wgpu::RenderPass<'_>, scene: &GpuScene, draws: &[Draw]) {
    for draw in draws {
        let mesh = &scene.meshes[draw.mesh as usize];
        let Some(buffers) = &mesh.buffers else {
            continue;
        };
        let sub = &mesh.submeshes[draw.submesh as usize];
        pass.set_bind_group(1, &scene.materials[draw.material as usize], &[]);
        pass.set_vertex_buffer(0, buffers.vertices.slice(..));
        pass.set_index_buffer(buffers.indices.slice(..), mesh.index_format);
        let indices = sub.first_index..sub.first_index + sub.index_count;
        pass.draw_indexed(
            indices,
            sub.base_vertex as i32,
            draw.object..draw.object + 1,
        );
    }
}

/// Something beyond the pack's meshes that writes the G-buffer (the terrain, grass): it draws into the
/// G-buffer pass, binding what it needs (`frame_group` is the frame's group 0).
pub trait GBufferDraw {
    fn draw(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        scene: &GpuScene,
        frame_group: &wgpu::BindGroup,
    );
}

/// The G-buffer pass of the pack's deferred meshes (and of what else draws into it: the terrain,
/// the grass). Its targets are the renderer's ([`Targets`]).
pub struct GBuffer {
    pipeline: wgpu::RenderPipeline,
    /// The forward objects' depth and normals, for the occlusion pass (with `forward_prepass`).
    prepass: Option<wgpu::RenderPipeline>,
}

impl GBuffer {
    /// The G-buffer pass; with `forward_prepass` (the scene has forward objects and an occlusion pass
    /// reads the G-buffer), it also draws the forward objects' depth and normals, their depth biased a
    /// few steps farther so the forward pass's own depth test still passes where they are.
    pub fn new(
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        scene: &GpuScene,
        forward_prepass: bool,
    ) -> Self {
        let targets: Vec<Option<wgpu::ColorTargetState>> = COLOR_FORMATS
            .iter()
            .map(|&(_, format)| Some(format.into()))
            .collect();
        let program = Program::gbuffer();
        let layouts = [frame_layout, &scene.material_layout];
        let pipeline = mesh_pipeline(device, &program, layouts, "fs_gbuffer", &targets);
        let prepass = (forward_prepass && !scene.forward_draws.is_empty()).then(|| {
            // The normal alone of the colour targets.
            let targets: Vec<Option<wgpu::ColorTargetState>> = COLOR_FORMATS
                .iter()
                .map(|&(label, format)| {
                    Some(wgpu::ColorTargetState {
                        format,
                        blend: None,
                        write_mask: match label {
                            "gbuffer.normal" => wgpu::ColorWrites::ALL,
                            _ => wgpu::ColorWrites::empty(),
                        },
                    })
                })
                .collect();
            program
                .render_pipeline("vs_main")
                .buffers(&[Some(vertex_layout())])
                .fragment("fs_gbuffer", &targets)
                .primitive(mesh_primitive())
                .depth(wgpu::DepthStencilState {
                    bias: wgpu::DepthBiasState {
                        constant: -4,
                        slope_scale: -1.0,
                        clamp: 0.0,
                    },
                    ..depth_state(true)
                })
                .build(device, &layouts)
        });
        GBuffer { pipeline, prepass }
    }

    /// Whether it draws the forward objects' depth and normals too.
    pub fn has_forward_prepass(&self) -> bool {
        self.prepass.is_some()
    }

    /// Clears `targets` and draws every deferred surface into them.
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &Targets,
        frame_group: &wgpu::BindGroup,
        scene: &GpuScene,
        extra: &[&dyn GBufferDraw],
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let attachments: Vec<Option<wgpu::RenderPassColorAttachment>> = targets
            .color
            .iter()
            .map(|view| {
                Some(crate::gpu::attachment(
                    view,
                    wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                ))
            })
            .collect();
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("gbuffer"),
            color_attachments: &attachments,
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(0.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, frame_group, &[]);
        draw_meshes(&mut pass, scene, &scene.deferred_draws);
        if let Some(prepass) = &self.prepass {
            pass.set_pipeline(prepass);
            draw_meshes(&mut pass, scene, &scene.forward_draws);
        }
        for draw in extra {
            draw.draw(&mut pass, scene, frame_group);
        }
    }
}

/// A pipeline drawing the pack's meshes with `program` (`vs_main` of `gbuffer/material.wgsl`, then
/// `fragment`): the frame group at 0, materials at 1, depth tested and written.
pub fn mesh_pipeline(
    device: &wgpu::Device,
    program: &Program,
    [frame_layout, material_layout]: [&wgpu::BindGroupLayout; 2],
    fragment: &str,
    targets: &[Option<wgpu::ColorTargetState>],
) -> wgpu::RenderPipeline {
    mesh_pipeline_with(
        device,
        program,
        &[frame_layout, material_layout],
        fragment,
        targets,
    )
}

/// [`mesh_pipeline`] with groups after the material's (`groups` starts with frame and material).
pub fn mesh_pipeline_with(
    device: &wgpu::Device,
    program: &Program,
    groups: &[&wgpu::BindGroupLayout],
    fragment: &str,
    targets: &[Option<wgpu::ColorTargetState>],
) -> wgpu::RenderPipeline {
    mesh_pipeline_stages(device, program, groups, ("vs_main", fragment), targets)
}

/// [`mesh_pipeline_with`] with a vertex entry of its own (a light's view of the meshes).
pub fn mesh_pipeline_stages(
    device: &wgpu::Device,
    program: &Program,
    groups: &[&wgpu::BindGroupLayout],
    (vertex, fragment): (&str, &str),
    targets: &[Option<wgpu::ColorTargetState>],
) -> wgpu::RenderPipeline {
    program
        .render_pipeline(vertex)
        .buffers(&[Some(vertex_layout())])
        .fragment(fragment, targets)
        .primitive(mesh_primitive())
        .depth(depth_state(true))
        .build(device, groups)
}

/// A pipeline into the G-buffer's targets whose vertex stage `vertex` builds its vertices from
/// `vertex_index` / `instance_index` alone (no vertex buffers), drawn as `topology` with no culling.
pub fn generated_pipeline(
    device: &wgpu::Device,
    program: &Program,
    layouts: &[&wgpu::BindGroupLayout],
    entries: (&str, &str),
    topology: wgpu::PrimitiveTopology,
) -> wgpu::RenderPipeline {
    let targets: Vec<Option<wgpu::ColorTargetState>> = COLOR_FORMATS
        .iter()
        .map(|&(_, format)| Some(format.into()))
        .collect();
    generated_pipeline_into(device, program, layouts, entries, topology, &targets)
}

/// [`generated_pipeline`] into `targets` (and a depth target of [`DEPTH_FORMAT`]) instead of the
/// G-buffer's.
pub fn generated_pipeline_into(
    device: &wgpu::Device,
    program: &Program,
    layouts: &[&wgpu::BindGroupLayout],
    (vertex, fragment): (&str, &str),
    topology: wgpu::PrimitiveTopology,
    targets: &[Option<wgpu::ColorTargetState>],
) -> wgpu::RenderPipeline {
    program
        .render_pipeline(vertex)
        .fragment(fragment, targets)
        .primitive(wgpu::PrimitiveState {
            topology,
            ..mesh_primitive()
        })
        .depth(depth_state(true))
        .build(device, layouts)
}

/// Triangle lists, counter-clockwise front faces; no culling, because glTF's double-sided materials and
/// the original's open meshes are both common and the G-buffer flips back-face normals.
pub fn mesh_primitive() -> wgpu::PrimitiveState {
    wgpu::PrimitiveState {
        topology: wgpu::PrimitiveTopology::TriangleList,
        front_face: wgpu::FrontFace::Ccw,
        cull_mode: None,
        ..Default::default()
    }
}

/// Reversed Z: nearer is greater.
pub fn depth_state(write: bool) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(wgpu::CompareFunction::GreaterEqual),
        stencil: Default::default(),
        bias: Default::default(),
    }
}

/// The unit vector of octahedral code `(x, y)` (`shaders/common/octahedral.wgsl`).
pub fn oct_decode(x: f32, y: f32) -> glam::Vec3 {
    let mut n = glam::Vec3::new(x, y, 1.0 - x.abs() - y.abs());
    let t = (-n.z).max(0.0);
    n.x += if n.x >= 0.0 { -t } else { t };
    n.y += if n.y >= 0.0 { -t } else { t };
    n.normalize_or(glam::Vec3::Z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn octahedral_codes_decode_to_their_vectors() {
        for n in [
            Vec3::Y,
            -Vec3::Z,
            Vec3::new(0.3, -0.5, 0.81).normalize(),
            Vec3::new(-0.7, 0.1, -0.7).normalize(),
        ] {
            // The encoding of shaders/common/octahedral.wgsl.
            let p = n / (n.x.abs() + n.y.abs() + n.z.abs());
            let sign = |v: f32| if v >= 0.0 { 1.0 } else { -1.0 };
            let (x, y) = match n.z >= 0.0 {
                true => (p.x, p.y),
                false => ((1.0 - p.y.abs()) * sign(p.x), (1.0 - p.x.abs()) * sign(p.y)),
            };
            assert!((oct_decode(x, y) - n).length() < 1e-5, "{n}");
        }
    }
}
