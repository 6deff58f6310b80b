//! Pipelines from [`Program`]s: every compute and render pipeline of the runtime is made here, a
//! render pipeline through one builder ([`RenderPipeline`]) that starts from the common case (no vertex
//! buffers, no colour targets, no depth, wgpu's default primitive state) and names what differs. Each
//! is shared with the device's other renderers ([`crate::shared`]).

use crate::shaders::Program;

/// A pipeline layout of `groups`, bind group `i` being `groups[i]`.
pub fn pipeline_layout(
    device: &wgpu::Device,
    label: &str,
    groups: &[&wgpu::BindGroupLayout],
) -> wgpu::PipelineLayout {
    let groups: Vec<Option<&wgpu::BindGroupLayout>> = groups.iter().copied().map(Some).collect();
    device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &groups,
        immediate_size: 0,
    })
}

/// A render pipeline of one program, described from [`Program::render_pipeline`] and made with
/// [`RenderPipeline::build`].
#[derive(Clone)]
pub struct RenderPipeline<'a> {
    program: &'a Program,
    label: &'a str,
    vertex: &'a str,
    buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    fragment: Option<(&'a str, &'a [Option<wgpu::ColorTargetState>])>,
    primitive: wgpu::PrimitiveState,
    depth: Option<wgpu::DepthStencilState>,
}

impl<'a> RenderPipeline<'a> {
    /// Labelled otherwise than by its program (one program, several pipelines).
    pub fn label(mut self, label: &'a str) -> Self {
        self.label = label;
        self
    }

    /// The vertex buffers its vertex stage reads.
    pub fn buffers(mut self, buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>]) -> Self {
        self.buffers = buffers;
        self
    }

    /// A fragment stage, `entry`, writing `targets` (none for a depth-only pass with a fragment stage,
    /// such as alpha-masked shadow casters).
    pub fn fragment(
        mut self,
        entry: &'a str,
        targets: &'a [Option<wgpu::ColorTargetState>],
    ) -> Self {
        self.fragment = Some((entry, targets));
        self
    }

    pub fn primitive(mut self, primitive: wgpu::PrimitiveState) -> Self {
        self.primitive = primitive;
        self
    }

    pub fn depth(mut self, depth: wgpu::DepthStencilState) -> Self {
        self.depth = Some(depth);
        self
    }

    /// The pipeline, its bind groups laid out as `groups` (group `i` is `groups[i]`).
    pub fn build(
        &self,
        device: &wgpu::Device,
        groups: &[&wgpu::BindGroupLayout],
    ) -> wgpu::RenderPipeline {
        let key = format!(
            "{} {:x} {} {:?} {:?} {:?} {:?}",
            self.label,
            crate::shared::source_hash(&self.program.source()),
            self.vertex,
            self.buffers,
            self.fragment,
            self.primitive,
            self.depth
        );
        crate::shared::render_pipeline(device, &key, groups, || self.make(device, groups))
    }

    fn make(
        &self,
        device: &wgpu::Device,
        groups: &[&wgpu::BindGroupLayout],
    ) -> wgpu::RenderPipeline {
        let module = self.program.module(device);
        let layout = pipeline_layout(device, self.label, groups);
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(self.label),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some(self.vertex),
                compilation_options: Default::default(),
                buffers: self.buffers,
            },
            primitive: self.primitive,
            depth_stencil: self.depth.clone(),
            multisample: Default::default(),
            fragment: self.fragment.map(|(entry, targets)| wgpu::FragmentState {
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                targets,
            }),
            multiview_mask: None,
            cache: None,
        })
    }
}

impl Program {
    /// A render pipeline of this program whose vertex stage is `vertex`, to describe further.
    pub fn render_pipeline<'a>(&'a self, vertex: &'a str) -> RenderPipeline<'a> {
        RenderPipeline {
            program: self,
            label: self.label,
            vertex,
            buffers: &[],
            fragment: None,
            primitive: Default::default(),
            depth: None,
        }
    }

    /// A compute pass of this one-group program: the pipeline of `entry` and its group bound to
    /// `resources` (in binding order).
    pub fn compute_stage(
        &self,
        device: &wgpu::Device,
        entry: &str,
        resources: &[wgpu::BindingResource<'_>],
    ) -> (wgpu::ComputePipeline, wgpu::BindGroup) {
        let (pipeline, mut groups) = self.compute_stage_groups(device, entry, &[resources]);
        (pipeline, groups.remove(0))
    }

    /// [`Program::compute_stage`] with one bind group per set of resources (e.g. ping-pong passes).
    pub fn compute_stage_groups(
        &self,
        device: &wgpu::Device,
        entry: &str,
        sets: &[&[wgpu::BindingResource<'_>]],
    ) -> (wgpu::ComputePipeline, Vec<wgpu::BindGroup>) {
        let [group] = &self.groups[..] else {
            panic!(
                "{} has {} bind groups, not one",
                self.label,
                self.groups.len()
            )
        };
        let layout = group.create(device, wgpu::ShaderStages::COMPUTE);
        let pipeline = self.compute_pipeline(device, &[&layout], entry);
        let groups = sets
            .iter()
            .map(|resources| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(group.label),
                    layout: &layout,
                    entries: &group.bind(resources),
                })
            })
            .collect();
        (pipeline, groups)
    }

    /// A compute pipeline of this program's `entry`, its groups laid out as `groups`.
    pub fn compute_pipeline(
        &self,
        device: &wgpu::Device,
        groups: &[&wgpu::BindGroupLayout],
        entry: &str,
    ) -> wgpu::ComputePipeline {
        let key = format!(
            "{} {:x} {entry}",
            self.label,
            crate::shared::source_hash(&self.source())
        );
        crate::shared::compute_pipeline(device, &key, groups, || {
            let module = self.module(device);
            let layout = pipeline_layout(device, self.label, groups);
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(self.label),
                layout: Some(&layout),
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        })
    }

    /// A full-screen pass of this program (which includes `common/fullscreen.wgsl`): `vs_fullscreen`, then
    /// `fragment` writing one `target`, no depth, no blending.
    pub fn fullscreen_pipeline(
        &self,
        device: &wgpu::Device,
        groups: &[&wgpu::BindGroupLayout],
        fragment: &str,
        target: wgpu::TextureFormat,
    ) -> wgpu::RenderPipeline {
        self.fullscreen_pipeline_blended(device, groups, fragment, target, None)
    }

    /// [`Program::fullscreen_pipeline`] blending into the target with `blend`.
    pub fn fullscreen_pipeline_blended(
        &self,
        device: &wgpu::Device,
        groups: &[&wgpu::BindGroupLayout],
        fragment: &str,
        target: wgpu::TextureFormat,
        blend: Option<wgpu::BlendState>,
    ) -> wgpu::RenderPipeline {
        let targets = [Some(wgpu::ColorTargetState {
            format: target,
            blend,
            write_mask: wgpu::ColorWrites::ALL,
        })];
        self.render_pipeline("vs_fullscreen")
            .fragment(fragment, &targets)
            .build(device, groups)
    }

    pub fn module(&self, device: &wgpu::Device) -> wgpu::ShaderModule {
        device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(self.label),
            source: wgpu::ShaderSource::Wgsl(self.source().into()),
        })
    }
}
