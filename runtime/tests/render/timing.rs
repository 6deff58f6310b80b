//! Per-pass times are this frame's: a pass that did not run is not reported (its query slots keep an
//! older frame's values), and on a CPU adapter, where each pass is a wall-clock lap, they add up to no
//! more than the frame.

use std::time::Instant;

use runtime::timing::Pass;
use runtime::{Camera, RenderSettings, Renderer, headless};

use crate::common;

fn passes(stats: &runtime::renderer::FrameStats) -> Vec<Pass> {
    stats.gpu_passes.iter().map(|(pass, _)| *pass).collect()
}

#[test]
fn pass_times_name_only_the_passes_that_ran() {
    let Some(gpu) = common::gpu() else {
        return;
    };
    let pack = common::demo_pack();
    let mut renderer = Renderer::new(
        gpu,
        &pack,
        RenderSettings::default(),
        headless::OUTPUT_FORMAT,
        (64, 36),
    )
    .unwrap();
    if !renderer.features().contains(&"timing") {
        return;
    }
    let camera = Camera::parse("-1,2.2,7,10,-12").unwrap();
    let first = headless::render(gpu, &mut renderer, &camera, 1).stats;
    for pass in [
        Pass::Shadows,
        Pass::RsmMap,
        Pass::GBuffer,
        Pass::LightingDeferred,
        Pass::Tonemap,
    ] {
        assert!(
            passes(&first).contains(&pass),
            "the first frame has no {pass}: {first}"
        );
    }

    // The camera and sun stay: the shadow maps and the bounce map are not drawn again.
    let start = Instant::now();
    let still = headless::render(gpu, &mut renderer, &camera, 1).stats;
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    assert_eq!(still.shadow_draws, 0, "{still}");
    for pass in [Pass::Shadows, Pass::RsmMap] {
        assert!(
            !passes(&still).contains(&pass),
            "{pass} did not run: {still}"
        );
    }
    assert!(passes(&still).contains(&Pass::GBuffer), "{still}");
    if gpu.adapter.get_info().device_type == wgpu::DeviceType::Cpu {
        let laps: f64 = still.gpu_passes.iter().map(|(_, ms)| f64::from(*ms)).sum();
        assert!(
            laps <= wall_ms,
            "the laps add up to {laps:.1} ms in a frame of {wall_ms:.1} ms"
        );
    }

    let moved = Camera {
        yaw: camera.yaw + 30.0,
        ..camera
    };
    let again = headless::render(gpu, &mut renderer, &moved, 1).stats;
    assert!(passes(&again).contains(&Pass::Shadows), "{again}");
}
