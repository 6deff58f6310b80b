//! The reflective shadow map of the demo scene: what goes into it (the bounce itself is measured in the
//! root package's `tests/e2e/bounce.rs`).

use runtime::{Camera, Renderer, headless};

use crate::common;

/// The terrain reflects into the map beside the meshes: around the house the demo's meadow fills
/// most of the map with green texels facing up (the meshes are brick, white, gold and glass; the
/// garden patch under them is a mesh too, 8 m across in a map about 60 m wide). The meadow's plain
/// colour, dry patches mixed in, under the sun: green over red by 1.2 to 1.4.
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
        .filter(|t| t.flux.y > 1.1 * t.flux.x && t.flux.y > 2.0 * t.flux.z && t.normal.y > 0.5)
        .count();
    eprintln!("{green} green texels of {}", map.texels.len());
    // 96% measure so; the bound is two thirds.
    assert!(
        green * 3 > 2 * map.texels.len(),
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
