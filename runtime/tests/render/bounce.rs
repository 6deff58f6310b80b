//! The reflective shadow map of the demo scene: what goes into it (the bounce itself is measured in the
//! root package's `tests/e2e/bounce.rs`).

use runtime::{Camera, Renderer, headless};

use crate::common;

/// The terrain reflects into the map beside the meshes: over the demo's grass the map holds green
/// texels (the meshes are brick, white, gold and glass), facing up.
#[test]
fn the_terrain_reflects_the_sun_into_the_map() {
    let Some(gpu) = common::gpu() else { return };
    let pack = common::demo_pack();
    let mut renderer = Renderer::new(
        gpu,
        &pack,
        runtime::RenderSettings::default(),
        headless::OUTPUT_FORMAT,
        (128, 72),
    )
    .unwrap();
    let camera = Camera::parse("-1,2.2,7,10,-12").unwrap();
    headless::render(gpu, &mut renderer, &camera, 1);
    let map = renderer.rsm.as_ref().unwrap().read_map(gpu);
    let green = map
        .texels
        .iter()
        .filter(|t| t.flux.y > 1.3 * t.flux.x && t.flux.y > 2.0 * t.flux.z && t.normal.y > 0.5)
        .count();
    eprintln!("{green} green texels of {}", map.texels.len());
    assert!(
        green * 4 > map.texels.len(),
        "{green} green texels of {}",
        map.texels.len()
    );
    assert!(
        map.texels
            .iter()
            .all(|t| t.flux.is_finite() && t.flux.min_element() >= 0.0),
        "a texel of negative or non-finite flux"
    );
}
