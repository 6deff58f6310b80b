//! Ambient occlusion (`scenes::ao`): GTAO in the wall box with its panel against the obscurance
//! ray-traced over the box's triangles; the bound is 1.5 times the quick report's figure
//! (docs/report/quick, section `ao`).

use runtime::Gpu;
use runtime::ao::AoSettings;
use scenes::ao;

/// Mean |visibility - traced| over the occluded pixels at the defaults: 0.0352 measured
/// (docs/report/issue29, the quick settings).
const AO_ABS_MEAN: f64 = 0.050;
/// The same after 8 frames with TAA and the temporal filter: 0.0339 measured (docs/report/quick).
const AO_TEMPORAL_ABS_MEAN: f64 = 0.050;

#[test]
fn gtao_follows_the_ray_traced_occlusion_of_the_wall_box() {
    let Some(gpu) = Gpu::for_tests() else { return };
    let scratch = tempfile::tempdir().unwrap();
    let pack = ao::pack(scratch.path()).unwrap();
    let c = ao::measure(
        gpu,
        &pack,
        AoSettings::default(),
        (256, 144),
        (3, 1024),
        None,
    )
    .unwrap();
    eprintln!("{c:?}");
    assert!(c.occluded > 100, "too few occluded pixels: {c:?}");
    assert!(c.abs_mean <= AO_ABS_MEAN, "{c:?}");
    // It finds the creases: at least half the traced occlusion there, and open ground stays open.
    assert!(c.gpu_occlusion > 0.5 * c.traced_occlusion, "{c:?}");
    assert!(c.abs_mean_all < c.abs_mean, "{c:?}");
}

#[test]
fn the_temporal_filter_runs_with_taa_alone_and_keeps_the_occlusion() {
    let Some(gpu) = Gpu::for_tests() else { return };
    let scratch = tempfile::tempdir().unwrap();
    let pack = ao::pack(scratch.path()).unwrap();
    for taa in [false, true] {
        let mut settings = runtime::RenderSettings::default();
        settings.taa.enabled = taa;
        let renderer = runtime::Renderer::new(
            gpu,
            &pack,
            settings,
            runtime::headless::OUTPUT_FORMAT,
            (64, 36),
        )
        .unwrap();
        assert_eq!(renderer.features().contains(&"ao.temporal"), taa);
    }
    let c = ao::measure(
        gpu,
        &pack,
        AoSettings::default(),
        (256, 144),
        (3, 1024),
        Some(8),
    )
    .unwrap();
    eprintln!("{c:?}");
    assert!(c.occluded > 100, "too few occluded pixels: {c:?}");
    assert!(c.abs_mean <= AO_TEMPORAL_ABS_MEAN, "{c:?}");
    assert!(c.gpu_occlusion > 0.5 * c.traced_occlusion, "{c:?}");
}
