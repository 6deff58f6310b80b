//! GPU timestamps around every pass, labelled as the pass, when the adapter has `TIMESTAMP_QUERY`.

/// The passes of a frame, in order; each gets a begin and an end query.
pub const PASSES: [&str; 15] = [
    "sky.luts",
    "ocean.simulate",
    "terrain.lod",
    "grass.generate",
    "shadows",
    "rsm.map",
    "gbuffer",
    "rsm.gather",
    "lighting.deferred",
    "ocean.surface",
    "sky.background",
    "clouds.march",
    "clouds.composite",
    "lighting.forward",
    "tonemap",
];

pub struct GpuTimer {
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    /// Nanoseconds per timestamp tick.
    period: f32,
}

impl GpuTimer {
    pub fn new(gpu: &crate::Gpu) -> Option<Self> {
        if !gpu.timestamps {
            return None;
        }
        let count = PASSES.len() as u32 * 2;
        let bytes = u64::from(count) * 8;
        let buffer = |label, usage| {
            gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: bytes,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(GpuTimer {
            queries: gpu.device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("timing.queries"),
                ty: wgpu::QueryType::Timestamp,
                count,
            }),
            resolve: buffer(
                "timing.resolve",
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            ),
            readback: buffer(
                "timing.readback",
                wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            ),
            period: gpu.queue.get_timestamp_period(),
        })
    }

    /// The timestamp writes for pass `label` (one of [`PASSES`]).
    pub fn pass(&self, label: &str) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        let index = PASSES.iter().position(|p| *p == label)? as u32;
        Some(wgpu::RenderPassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(index * 2),
            end_of_pass_write_index: Some(index * 2 + 1),
        })
    }

    /// The timestamp writes for compute pass `label` (one of [`PASSES`]).
    pub fn compute_pass(&self, label: &str) -> Option<wgpu::ComputePassTimestampWrites<'_>> {
        let index = PASSES.iter().position(|p| *p == label)? as u32;
        Some(wgpu::ComputePassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(index * 2),
            end_of_pass_write_index: Some(index * 2 + 1),
        })
    }

    /// Copies this frame's timestamps where [`GpuTimer::read`] finds them.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.queries, 0..PASSES.len() as u32 * 2, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, self.resolve.size());
    }

    /// Milliseconds per pass of the last submitted frame (waits for it). Passes that did not run
    /// (no forward draws) are left out.
    pub fn read(&self, device: &wgpu::Device) -> Vec<(&'static str, f32)> {
        let slice = self.readback.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        if device.poll(wgpu::PollType::wait_indefinitely()).is_err() {
            return Vec::new();
        }
        let Ok(mapped) = slice.get_mapped_range() else {
            return Vec::new();
        };
        let ticks: Vec<u64> = bytemuck::pod_collect_to_vec(&mapped);
        drop(mapped);
        self.readback.unmap();
        PASSES
            .iter()
            .enumerate()
            .filter_map(|(i, &label)| {
                let (begin, end) = (ticks[i * 2], ticks[i * 2 + 1]);
                (end > begin).then(|| (label, (end - begin) as f32 * self.period / 1e6))
            })
            .collect()
    }
}
