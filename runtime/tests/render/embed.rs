//! The embedding example (`examples/embed.rs`): an application's own device, encoder and submit
//! give the frame the runtime's own headless path gives.

use formats::scene::Shape;
use glam::{Mat4, Vec3};
use runtime::{Camera, RenderSettings};

use crate::common::{self, Item};

// Its window and `main` are the example's own; the test drives its offscreen frame.
#[allow(dead_code)]
#[path = "../../examples/embed.rs"]
mod example;

#[test]
fn an_app_owning_its_device_renders_what_the_runtime_renders() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let items = [
        Item::new(
            Shape::Plane,
            Mat4::from_scale(Vec3::splat(20.0)),
            common::material(0.7, 0.0, 0.8),
        ),
        Item::new(
            Shape::Cube,
            Mat4::from_translation(Vec3::new(0.0, 1.0, -4.0)),
            common::material(0.5, 1.0, 0.3),
        ),
    ];
    let sun = common::shadowing_sun(Vec3::new(-1.0, -2.0, -0.5));
    let pack = common::build_pack(dir.path(), &items, &[sun]);
    let camera = Camera::parse("2,2.5,3,20,-20").unwrap();
    let size = (128, 72);

    let embedded = example::render_offscreen(&pack, &camera, size).unwrap();
    let own = common::render(gpu, &pack, RenderSettings::default(), &camera, size);
    assert_eq!(embedded.len(), own.rgba8.len());
    let worst = embedded
        .iter()
        .zip(&own.rgba8)
        .map(|(a, b)| a.abs_diff(*b))
        .max()
        .unwrap();
    assert!(
        worst <= 1,
        "the embedded frame differs from the runtime's by {worst}/255"
    );
    let first = &own.rgba8[..4];
    assert!(
        own.rgba8.chunks(4).any(|p| p != first),
        "the frame is not one flat colour"
    );
}
