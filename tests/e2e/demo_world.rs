//! The demo's world as its cameras show it (`scenes::coverage`, at the gallery's measuring size): the
//! main camera sees sky and sea over textured ground, and no camera's view is flat, untextured
//! terrain. `docs/gallery/coverage.md` holds the figures these bounds back.

use crate::common;

use scenes::coverage::Class;
use scenes::gallery::{self, WALL_CONTRAST};

/// The floor the main camera's terrain contrast must clear: the issue asks three times the old
/// terrain wall's; this is 3.2 times, two thirds of the 0.0089 measured.
const CONTRAST_FLOOR: f64 = 3.2 * WALL_CONTRAST;
/// The main camera's least shares of sky and ocean: the issue asks 30% and 5%; the ocean's bound is
/// two thirds of the 9.5% measured.
const MIN_SKY: f64 = 0.30;
const MIN_OCEAN: f64 = 0.065;
/// Largest share of a view that may be flat terrain (the 10%; the worst view measures 6.7%).
const MAX_FLAT: f64 = 0.10;

#[test]
fn every_camera_shows_its_world_and_no_flat_terrain() {
    let Some(gpu) = common::gpu() else { return };
    let pack = common::demo_pack();
    let views = gallery::coverage(&gpu, &pack).unwrap();
    assert!(views.len() >= 6, "{} cameras", views.len());

    let (name, main) = &views[0];
    assert_eq!(name, "House_At_Noon", "the main camera comes first");
    let sky = main.share(Class::Sky);
    let ocean = main.share(Class::Ocean);
    assert!(
        sky >= MIN_SKY,
        "the main camera sees {:.1}% sky",
        100.0 * sky
    );
    assert!(
        ocean >= MIN_OCEAN,
        "the main camera sees {:.1}% ocean",
        100.0 * ocean
    );
    let contrast = main.terrain_contrast();
    assert!(
        contrast >= CONTRAST_FLOOR,
        "the main camera's terrain has contrast {contrast:.4}, under the floor {CONTRAST_FLOOR:.4}"
    );
    for (name, coverage) in &views {
        let flat = coverage.flat_terrain();
        assert!(
            flat <= MAX_FLAT,
            "{name}: {:.1}% of the frame is flat terrain ({})",
            100.0 * flat,
            coverage.summary()
        );
    }
    // The views show what they are named for.
    let share = |name: &str, class| {
        let (_, c) = views.iter().find(|(n, _)| n == name).unwrap();
        c.share(class)
    };
    assert!(share("Sea_Glints", Class::Ocean) > 0.4);
    assert!(share("Night_Stars", Class::Sky) > 0.6);
    assert!(
        share("Wide_From_400m", Class::Terrain) > 0.3
            && share("Wide_From_400m", Class::Ocean) > 0.2
    );
}

/// The measure sees what it claims: a pack without the terrain's ground layers measures the
/// untextured terrain as flat where the demo's textured terrain is not.
#[test]
fn the_contrast_measure_tells_textured_from_plain_terrain() {
    let Some(gpu) = common::gpu() else { return };
    let pack = common::demo_pack();
    let dir = tempfile::tempdir().unwrap();
    let (_, camera, shot) = gallery::views(&pack).unwrap().remove(0);
    let measure = |pack: &runtime::Pack<runtime::Mmap>| {
        let settings = runtime::RenderSettings::default();
        let size = gallery::COVERAGE_SIZE;
        scenes::coverage::measure(&gpu, pack, &settings, &camera, shot, size, 2).unwrap()
    };
    let textured = measure(&pack);
    // The same pack with its terrain's layers taken out of the manifest: the shader's plain colours.
    let plain_path = dir.path().join("plain.pack");
    let mut writer = formats::pack::PackWriter::create(&plain_path).unwrap();
    for blob in 0..pack.manifest().blobs.len() as u32 {
        writer.add_blob(pack.blob(blob).unwrap()).unwrap();
    }
    let mut manifest = pack.manifest().clone();
    manifest.terrain.as_mut().unwrap().layers = None;
    writer.finish(manifest).unwrap();
    let plain = measure(&runtime::Pack::open(&plain_path).unwrap());
    println!(
        "textured: {}\nplain: {}",
        textured.summary(),
        plain.summary()
    );
    assert!(
        textured.terrain_contrast() > 1.5 * plain.terrain_contrast(),
        "textured {:.4} vs plain {:.4}",
        textured.terrain_contrast(),
        plain.terrain_contrast()
    );
    assert!(plain.flat_terrain() > textured.flat_terrain());
}
