//! Auto exposure: a histogram of the frame's luminance in compute (`shaders/exposure/histogram.wgsl`),
//! its mean log2 luminance over a percentile window, read back without waiting (a frame or two
//! late), and the exposure moved toward the EV100 that puts that mean at middle grey, at a stated
//! speed, within stated limits.
//!
//! ```text
//! HDR (after bloom) -> histogram (128 bins, log2 nits -12..20) -> windowed mean -> copy to a
//!   read-back buffer -> (a later frame) EV100 target = log2(mean / (1.2 * key)) + compensation
//!   -> EV100 += (target - EV100) * (1 - exp(-dt / adaptation_s)), within [min_ev100, max_ev100]
//! ```
//!
//! The time step is the renderer's clock's (`Renderer::set_time`) since the last frame; where the
//! clock stands still (headless frames) the exposure goes to its target at once, so a headless
//! capture with auto exposure is converged from the third frame or so (the measure comes back a
//! frame or two late).
//!
//! Created only when [`AutoExposureSettings::enabled`]; off, the exposure is the settings' fixed
//! EV100 (headless captures, goldens and the report keep it off unless they say otherwise).

pub mod shader;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::Gpu;
use crate::shaders::Program;
use shader::{BINS, Exposure, ExposureResult};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AutoExposureSettings {
    pub enabled: bool,
    /// Seconds for the exposure to cover 63% of the way to its target (an exponential approach).
    pub adaptation_s: f32,
    /// The EV100 range the exposure stays in.
    pub min_ev100: f32,
    pub max_ev100: f32,
    /// EV added to the measured target (positive: a darker picture).
    pub compensation_ev: f32,
    /// The window of pixels, by brightness (darkest 0, brightest 1), whose mean is measured: the
    /// darkest half is left out (shadows do not brighten a day scene) and the brightest 5% (the sun,
    /// glints).
    pub low: f32,
    pub high: f32,
}

impl Default for AutoExposureSettings {
    fn default() -> Self {
        AutoExposureSettings {
            enabled: false,
            adaptation_s: 1.0,
            min_ev100: -4.0,
            max_ev100: 18.0,
            compensation_ev: 0.0,
            low: 0.5,
            high: 0.95,
        }
    }
}

/// The pixel value the measured mean is put at (middle grey).
pub const KEY: f32 = 0.18;
/// log2 nits at the histogram's lower edge, and each bin's width: -12 to 20 (starlight to beyond
/// the sun's glints' clamp).
pub const MIN_LOG2_NITS: f32 = -12.0;
pub const BIN_LOG2: f32 = 32.0 / BINS as f32;

impl AutoExposureSettings {
    /// The EV100 that puts a mean luminance of `2^mean_log2` nits at [`KEY`], with the compensation,
    /// within the limits.
    pub fn target_ev100(&self, mean_log2: f32) -> f32 {
        let ev = mean_log2 - (1.2 * KEY).log2() + self.compensation_ev;
        ev.clamp(self.min_ev100, self.max_ev100)
    }

    /// `ev100` after `dt_s` seconds of adapting toward `target` (`None`: the clock stood still, go
    /// there at once).
    pub fn adapt(&self, ev100: f32, target: f32, dt_s: Option<f64>) -> f32 {
        let Some(dt_s) = dt_s else {
            return target.clamp(self.min_ev100, self.max_ev100);
        };
        let rate = match self.adaptation_s > 0.0 {
            true => 1.0 - (-dt_s / f64::from(self.adaptation_s)).exp(),
            false => 1.0,
        };
        let ev = ev100 + (target - ev100) * rate as f32;
        ev.clamp(self.min_ev100, self.max_ev100)
    }
}

/// A read-back buffer and whether its copy has landed.
struct Slot {
    buffer: wgpu::Buffer,
    /// Copied into this frame, map not yet asked for.
    copied: bool,
    /// Mapping asked for; `ready` says when it is done.
    mapping: bool,
    ready: Arc<AtomicBool>,
}

pub struct AutoExposure {
    settings: AutoExposureSettings,
    uniform: wgpu::Buffer,
    bins: wgpu::Buffer,
    result: wgpu::Buffer,
    histogram: (wgpu::ComputePipeline, wgpu::BindGroup),
    mean: (wgpu::ComputePipeline, wgpu::BindGroup),
    slots: Vec<Slot>,
    size: (u32, u32),
    /// The last measured mean, log2 nits (for the overlay).
    pub measured_log2: Option<f32>,
}

impl AutoExposure {
    pub fn new(
        gpu: &Gpu,
        settings: AutoExposureSettings,
        hdr: &wgpu::TextureView,
        size: (u32, u32),
    ) -> Self {
        let device = &gpu.device;
        let storage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
        let uniform = crate::gpu::buffer(
            device,
            "exposure.uniform",
            std::mem::size_of::<Exposure>() as u64,
            storage,
        );
        let bins = crate::gpu::buffer(device, "exposure.bins", u64::from(BINS) * 4, storage);
        let result = crate::gpu::buffer(
            device,
            "exposure.result",
            std::mem::size_of::<ExposureResult>() as u64,
            storage | wgpu::BufferUsages::COPY_SRC,
        );
        let (histogram, mean) = Self::stages(device, &uniform, hdr, &bins, &result);
        let slots = (0..3)
            .map(|_| Slot {
                buffer: crate::gpu::readback_buffer(
                    device,
                    "exposure.readback",
                    std::mem::size_of::<ExposureResult>() as u64,
                ),
                copied: false,
                mapping: false,
                ready: Arc::new(AtomicBool::new(false)),
            })
            .collect();
        AutoExposure {
            settings,
            uniform,
            bins,
            result,
            histogram,
            mean,
            slots,
            size,
            measured_log2: None,
        }
    }

    fn stages(
        device: &wgpu::Device,
        uniform: &wgpu::Buffer,
        hdr: &wgpu::TextureView,
        bins: &wgpu::Buffer,
        result: &wgpu::Buffer,
    ) -> (
        (wgpu::ComputePipeline, wgpu::BindGroup),
        (wgpu::ComputePipeline, wgpu::BindGroup),
    ) {
        let program = Program::exposure();
        let resources = || {
            [
                uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(hdr),
                bins.as_entire_binding(),
                result.as_entire_binding(),
            ]
        };
        (
            program.compute_stage(device, "cs_histogram", &resources()),
            program.compute_stage(device, "cs_mean", &resources()),
        )
    }

    pub fn settings(&self) -> &AutoExposureSettings {
        &self.settings
    }

    pub fn resize(&mut self, device: &wgpu::Device, hdr: &wgpu::TextureView, size: (u32, u32)) {
        (self.histogram, self.mean) =
            Self::stages(device, &self.uniform, hdr, &self.bins, &self.result);
        self.size = size;
    }

    /// The newest measured mean that has come back (log2 nits), without waiting; frees its slot.
    pub fn take_measure(&mut self, gpu: &Gpu) -> Option<f32> {
        let _ = gpu.device.poll(wgpu::PollType::Poll);
        let mut newest = None;
        for slot in &mut self.slots {
            if slot.mapping && slot.ready.load(Ordering::Acquire) {
                let view = slot.buffer.slice(..).get_mapped_range();
                let result: ExposureResult = match view {
                    Ok(bytes) => *bytemuck::from_bytes(&bytes),
                    Err(_) => ExposureResult::default(),
                };
                slot.buffer.unmap();
                slot.mapping = false;
                slot.ready.store(false, Ordering::Release);
                if result.counted > 0.0 && result.mean_log2.is_finite() {
                    newest = Some(result.mean_log2);
                }
            }
        }
        if newest.is_some() {
            self.measured_log2 = newest;
        }
        newest
    }

    /// Records the measure of `hdr` (drawn with `exposure`) and its copy into a free read-back slot
    /// (none free: this frame is not measured).
    pub fn record(
        &mut self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        exposure: f32,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let s = &self.settings;
        queue.write_buffer(
            &self.uniform,
            0,
            bytemuck::bytes_of(&Exposure {
                exposure,
                min_log2: MIN_LOG2_NITS,
                bin_log2: BIN_LOG2,
                low: s.low.clamp(0.0, 1.0),
                high: s.high.clamp(s.low.clamp(0.0, 1.0), 1.0),
                ..Default::default()
            }),
        );
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("exposure"),
                timestamp_writes: timestamps,
            });
            pass.set_pipeline(&self.histogram.0);
            pass.set_bind_group(0, &self.histogram.1, &[]);
            pass.dispatch_workgroups(self.size.0.div_ceil(16), self.size.1.div_ceil(16), 1);
            pass.set_pipeline(&self.mean.0);
            pass.set_bind_group(0, &self.mean.1, &[]);
            pass.dispatch_workgroups(1, 1, 1);
        }
        if let Some(slot) = self.slots.iter_mut().find(|s| !s.copied && !s.mapping) {
            encoder.copy_buffer_to_buffer(&self.result, 0, &slot.buffer, 0, slot.buffer.size());
            slot.copied = true;
        }
    }

    /// After the frame's submission: asks for the copied slot's mapping.
    pub fn submitted(&mut self) {
        for slot in self.slots.iter_mut().filter(|s| s.copied) {
            slot.copied = false;
            slot.mapping = true;
            let ready = slot.ready.clone();
            slot.buffer
                .slice(..)
                .map_async(wgpu::MapMode::Read, move |result| {
                    ready.store(result.is_ok(), Ordering::Release);
                });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_target_puts_the_mean_at_middle_grey_within_the_limits() {
        let s = AutoExposureSettings::default();
        // A sunlit meadow's 7000 nits: EV100 about 15.
        let ev = s.target_ev100(7000f32.log2());
        let value = 7000.0 / (1.2 * 2f32.powf(ev));
        assert!((value - KEY).abs() < 1e-4, "{value}");
        assert_eq!(s.target_ev100(-40.0), s.min_ev100);
        assert_eq!(s.target_ev100(40.0), s.max_ev100);
        let darker = AutoExposureSettings {
            compensation_ev: 1.0,
            ..s
        };
        assert!((darker.target_ev100(10.0) - s.target_ev100(10.0) - 1.0).abs() < 1e-5);
    }

    #[test]
    fn adaptation_covers_63_percent_in_its_time_and_never_overshoots() {
        let s = AutoExposureSettings::default();
        let ev = s.adapt(10.0, 14.0, Some(f64::from(s.adaptation_s)));
        assert!(
            (ev - (10.0 + 4.0 * (1.0 - (-1f32).exp()))).abs() < 1e-4,
            "{ev}"
        );
        let mut ev = 0.0;
        for _ in 0..1000 {
            ev = s.adapt(ev, 12.0, Some(0.1));
            assert!(ev <= 12.0);
        }
        assert!((ev - 12.0).abs() < 1e-4);
        let instant = AutoExposureSettings {
            adaptation_s: 0.0,
            ..s
        };
        assert_eq!(instant.adapt(3.0, 9.0, Some(0.0)), 9.0);
        assert_eq!(s.adapt(3.0, 9.0, None), 9.0);
        assert_eq!(s.adapt(3.0, 90.0, None), s.max_ev100);
    }
}
