//! The windowed viewer (being written).

use std::time::{Duration, Instant};

use crate::{Camera, Pack, RenderSettings};

pub fn run(_pack: Pack<memmap2::Mmap>, _settings: RenderSettings, _camera: Camera, _size: (u32, u32), _launch: Instant, _open: Duration) -> anyhow::Result<()> {
    anyhow::bail!("the windowed viewer is not built yet; use --headless")
}
