//! Renderers of one device share their pipelines and bind group layouts (`runtime::shared`).

use runtime::shared;
use runtime::{Camera, Gpu, Renderer, headless};

use crate::common;

#[test]
fn a_second_renderer_shares_the_first_ones_pipelines() {
    let Some(tests_gpu) = common::gpu() else {
        return;
    };
    // A device of this test's own (the other tests' renderers share the common one meanwhile), from
    // the common one's instance: devices of two instances may compare equal, and then share nothing.
    let gpu = Gpu::new(tests_gpu.instance.clone(), None).unwrap();
    let dir = tempfile::tempdir().unwrap();
    // A box on a floor under a uniform ambient (the floor's pixels around the box's foot are
    // occluded).
    let pack = common::build_pack(dir.path(), &common::box_on_floor(), &[]);
    let mut settings = common::unit_exposure(1.0);
    settings.ambient = runtime::settings::Ambient::Uniform([0.5; 3]);
    let camera = Camera::parse("0,3,5,0,-30").unwrap();
    let render = |settings: &runtime::RenderSettings| {
        let mut renderer = Renderer::new(
            &gpu,
            &pack,
            settings.clone(),
            headless::OUTPUT_FORMAT,
            (96, 64),
        )
        .unwrap();
        headless::render(&gpu, &mut renderer, &camera, 1)
    };

    let first = render(&settings);
    let made = shared::counts(&gpu.device);
    assert!(
        made.0 > 0 && made.1 > 0,
        "the first renderer shared nothing: {made:?}"
    );
    let second = render(&settings);
    assert_eq!(
        shared::counts(&gpu.device),
        made,
        "the second renderer made layouts or pipelines of its own"
    );
    assert!(
        first.rgba8 == second.rgba8,
        "a renderer on shared pipelines draws another frame"
    );

    // Other settings add only the pipelines that differ (the lighting without occlusion).
    let mut no_ao = settings.clone();
    no_ao.ao.enabled = false;
    let third = render(&no_ao);
    let after = shared::counts(&gpu.device);
    assert!(
        after.1 > made.1 && after.1 < 2 * made.1,
        "{made:?} shared, then {after:?} with the occlusion off"
    );
    assert!(
        third.rgba8 != first.rgba8,
        "the occlusion made no difference"
    );

    // What the device shared goes with it.
    let device = gpu.device.clone();
    drop(gpu);
    assert_eq!(shared::counts(&device), (0, 0));
}
