//! The time of every pass, labelled as the pass: GPU timestamps around each pass when the adapter has
//! `TIMESTAMP_QUERY` and is a GPU; on a CPU adapter (Mesa's lavapipe) the wall time of each pass,
//! the frame's commands submitted and waited for after it ([`Laps`]).
//!
//! The demo's per-pass times on lavapipe once added up to more than its frame (issue 24). Read raw,
//! the stamps showed why: a pass that did not run in a frame (a shadow map or the bounce map not
//! redrawn) kept the values of the frame that last ran it, and they were read as this frame's. Every
//! adapter now reports only the passes that were handed their writes since the last resolve. Laps
//! are kept on CPU adapters all the same: lavapipe compiles shaders at the first draw that needs
//! them, on the thread that runs the commands, and shades fragments later on other threads when it
//! flushes its bins, so what lies between two of its stamps depends on its flushes; a lap is the wall
//! time the pass cost, compiles included, and the laps add up to the frame (the waits serialise what
//! lavapipe serialises anyway).

use std::time::Instant;

/// The passes of a frame, in the order the frame records them: the one list of them, which the timers,
/// the stats and the overlay's rows follow (each gets a begin and an end query).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Pass {
    SkyLuts,
    OceanSimulate,
    TerrainLod,
    GrassGenerate,
    Shadows,
    RsmMap,
    GBuffer,
    GrassMotion,
    Ao,
    RsmGather,
    LightingDeferred,
    OceanSurface,
    SkyBackground,
    CloudsMarch,
    CloudsComposite,
    LightingForward,
    Taa,
    Bloom,
    Exposure,
    Tonemap,
    Antialias,
}

impl Pass {
    /// Every pass, in frame order.
    pub const ALL: [Pass; 21] = [
        Pass::SkyLuts,
        Pass::OceanSimulate,
        Pass::TerrainLod,
        Pass::GrassGenerate,
        Pass::Shadows,
        Pass::RsmMap,
        Pass::GBuffer,
        Pass::GrassMotion,
        Pass::Ao,
        Pass::RsmGather,
        Pass::LightingDeferred,
        Pass::OceanSurface,
        Pass::SkyBackground,
        Pass::CloudsMarch,
        Pass::CloudsComposite,
        Pass::LightingForward,
        Pass::Taa,
        Pass::Bloom,
        Pass::Exposure,
        Pass::Tonemap,
        Pass::Antialias,
    ];

    /// The pass's name in reports, the overlay and the bench (its module, then what it does).
    pub const fn label(self) -> &'static str {
        match self {
            Pass::SkyLuts => "sky.luts",
            Pass::OceanSimulate => "ocean.simulate",
            Pass::TerrainLod => "terrain.lod",
            Pass::GrassGenerate => "grass.generate",
            Pass::Shadows => "shadows",
            Pass::RsmMap => "rsm.map",
            Pass::GBuffer => "gbuffer",
            Pass::GrassMotion => "grass.motion",
            Pass::Ao => "ao",
            Pass::RsmGather => "rsm.gather",
            Pass::LightingDeferred => "lighting.deferred",
            Pass::OceanSurface => "ocean.surface",
            Pass::SkyBackground => "sky.background",
            Pass::CloudsMarch => "clouds.march",
            Pass::CloudsComposite => "clouds.composite",
            Pass::LightingForward => "lighting.forward",
            Pass::Taa => "taa.resolve",
            Pass::Bloom => "bloom",
            Pass::Exposure => "exposure",
            Pass::Tonemap => "tonemap",
            Pass::Antialias => "antialias",
        }
    }

    /// Its place in [`Pass::ALL`].
    fn index(self) -> usize {
        self as usize
    }
}

impl std::fmt::Display for Pass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.label())
    }
}

pub struct GpuTimer {
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    /// Nanoseconds per timestamp tick.
    period: f32,
    /// Bit `i`: pass `Pass::ALL[i]` was handed its writes since the last resolve. A query set keeps the
    /// values of a pass that did not run this frame (a shadow map not redrawn): they are not this
    /// frame's.
    written: std::cell::Cell<u32>,
    /// `written` as it was at the last resolve: the passes [`GpuTimer::read`] reports.
    resolved: std::cell::Cell<u32>,
}

/// How a renderer times its passes.
pub enum PassTimer {
    /// GPU timestamps.
    Timestamps(GpuTimer),
    /// Wall-clock laps on a CPU adapter.
    Wall,
}

impl PassTimer {
    /// Timestamps on a GPU that has them, laps on a CPU adapter, else nothing.
    pub fn new(gpu: &crate::Gpu) -> Option<Self> {
        match gpu.adapter.get_info().device_type {
            wgpu::DeviceType::Cpu => Some(PassTimer::Wall),
            _ => GpuTimer::new(gpu).map(PassTimer::Timestamps),
        }
    }

    /// The timestamp queries, when this timer uses them.
    pub fn timestamps(&self) -> Option<&GpuTimer> {
        match self {
            PassTimer::Timestamps(t) => Some(t),
            PassTimer::Wall => None,
        }
    }
}

/// A frame's wall-clock laps: after each pass, its commands are submitted and waited for.
pub struct Laps<'a> {
    /// Set while timing: laps are taken only on frames whose times are read.
    gpu: Option<&'a crate::Gpu>,
    last: Instant,
    passes: Vec<(Pass, f32)>,
}

impl<'a> Laps<'a> {
    /// Laps for this frame when `timing`, else a no-op. Waits for earlier frames' work first, so the
    /// first lap holds only its own.
    pub fn start(gpu: &'a crate::Gpu, timing: bool) -> Self {
        if timing {
            let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
        }
        Laps {
            gpu: timing.then_some(gpu),
            last: Instant::now(),
            passes: Vec::new(),
        }
    }

    /// Ends `pass`: what `encoder` holds is submitted and waited for, and `encoder` starts afresh.
    pub fn lap(&mut self, encoder: &mut wgpu::CommandEncoder, pass: Pass) {
        let Some(gpu) = self.gpu else {
            return;
        };
        let fresh = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        let done = std::mem::replace(encoder, fresh);
        gpu.queue.submit([done.finish()]);
        // A device lost here shows at the frame's own submit; the lap is then meaningless anyway.
        let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
        let now = Instant::now();
        self.passes
            .push((pass, (now - self.last).as_secs_f32() * 1e3));
        self.last = now;
    }

    /// Milliseconds per pass, in frame order.
    pub fn finish(self) -> Vec<(Pass, f32)> {
        self.passes
    }
}

impl GpuTimer {
    pub fn new(gpu: &crate::Gpu) -> Option<Self> {
        if !gpu.timestamps {
            return None;
        }
        let count = Pass::ALL.len() as u32 * 2;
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
            written: Default::default(),
            resolved: Default::default(),
        })
    }

    /// Marks `pass` as run this frame and gives its index.
    fn mark(&self, pass: Pass) -> u32 {
        let index = pass.index();
        self.written.set(self.written.get() | 1 << index);
        index as u32
    }

    /// The timestamp writes for render pass `pass`. Ask only for a pass that begins.
    pub fn pass(&self, pass: Pass) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        let index = self.mark(pass);
        Some(wgpu::RenderPassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(index * 2),
            end_of_pass_write_index: Some(index * 2 + 1),
        })
    }

    /// The timestamp writes for compute pass `pass`. Ask only for a pass that begins.
    pub fn compute_pass(&self, pass: Pass) -> Option<wgpu::ComputePassTimestampWrites<'_>> {
        let index = self.mark(pass);
        Some(wgpu::ComputePassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(index * 2),
            end_of_pass_write_index: Some(index * 2 + 1),
        })
    }

    /// Copies this frame's timestamps where [`GpuTimer::read`] finds them.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        self.resolved.set(self.written.take());
        encoder.resolve_query_set(
            &self.queries,
            0..Pass::ALL.len() as u32 * 2,
            &self.resolve,
            0,
        );
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, self.resolve.size());
    }

    /// Milliseconds per pass of the last submitted frame (waits for it). Passes that did not run
    /// are left out.
    pub fn read(&self, device: &wgpu::Device) -> Vec<(Pass, f32)> {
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
        Pass::ALL
            .iter()
            .filter(|pass| self.resolved.get() & 1 << pass.index() != 0)
            .filter_map(|&pass| {
                let i = pass.index();
                let (begin, end) = (ticks[i * 2], ticks[i * 2 + 1]);
                (end > begin).then(|| (pass, (end - begin) as f32 * self.period / 1e6))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::Pass;

    #[test]
    fn passes_are_listed_once_in_declaration_order_with_distinct_labels() {
        for (i, pass) in Pass::ALL.iter().enumerate() {
            assert_eq!(pass.index(), i, "{pass} is out of place in Pass::ALL");
        }
        let mut labels: Vec<&str> = Pass::ALL.iter().map(|p| p.label()).collect();
        labels.sort_unstable();
        labels.dedup();
        assert_eq!(labels.len(), Pass::ALL.len(), "two passes share a label");
        // The timers keep one bit a pass.
        assert!(Pass::ALL.len() <= 32);
    }
}
