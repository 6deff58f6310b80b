//! A renderer creates only what its pack needs.

use formats::scene::Shape;
use glam::{Mat4, Vec3};
use runtime::{Renderer, headless};

use crate::common::{self, Item, material};

fn features(pack: &runtime::Pack<memmap2::Mmap>) -> Vec<&'static str> {
    let gpu = common::gpu().expect("checked by the caller");
    let renderer = Renderer::new(
        gpu,
        pack,
        common::unit_exposure(1.0),
        headless::OUTPUT_FORMAT,
        (64, 64),
    )
    .unwrap();
    renderer
        .features()
        .into_iter()
        .filter(|f| *f != "timing")
        .collect()
}

#[test]
fn features_follow_the_pack() {
    if common::gpu().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let sphere = || Item::new(Shape::Sphere, Mat4::IDENTITY, material(0.5, 0.0, 0.5));
    let sun = common::sun(Vec3::new(0.0, -1.0, -0.3));

    let sun_only = common::build_pack(dir.path(), &[sphere()], std::slice::from_ref(&sun));
    assert_eq!(
        features(&sun_only),
        [
            "gbuffer",
            "lighting.deferred",
            "lighting.directional",
            "tonemap"
        ]
    );

    // A sky brings its passes (and a sun) even without a directional light; without one, nothing.
    let sky = common::plain_sky();
    let with_sky = common::build_pack_with_sky(dir.path(), &[sphere()], &[], Some(sky));
    assert_eq!(
        features(&with_sky),
        ["gbuffer", "lighting.deferred", "sky", "tonemap"]
    );

    let unlit = common::build_pack(dir.path(), &[sphere()], &[]);
    assert_eq!(
        features(&unlit),
        ["gbuffer", "lighting.deferred", "tonemap"]
    );

    let lamp = common::build_pack(
        dir.path(),
        &[sphere()],
        &[sun, common::point_light(Vec3::new(0.0, 2.0, 0.0))],
    );
    assert_eq!(
        features(&lamp),
        [
            "gbuffer",
            "lighting.deferred",
            "lighting.directional",
            "lighting.local_lights",
            "tonemap"
        ]
    );

    let forward = Item {
        deferred: false,
        ..sphere()
    };
    let with_forward = common::build_pack(dir.path(), &[sphere(), forward], &[]);
    assert_eq!(
        features(&with_forward),
        [
            "gbuffer",
            "lighting.deferred",
            "lighting.forward",
            "tonemap"
        ]
    );
}
