//! Temporal anti-aliasing (`runtime::taa`): with a still camera its frames converge toward a
//! supersampled render of the view; when the camera moves, the history follows it (no trail of the
//! old view); without it nothing is jittered and no history is made.

use glam::Vec3;
use runtime::taa::TaaSettings;
use runtime::{Camera, RenderSettings, Renderer, headless};

use crate::common;

const SIZE: (u32, u32) = (96, 64);
/// Samples along each axis of the supersampled reference.
const FACTOR: u32 = 4;

fn linear(v: u8) -> f32 {
    let c = f32::from(v) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// A frame's linear RGB per pixel.
fn linear_rgb(frame: &headless::Frame) -> Vec<Vec3> {
    frame
        .rgba8
        .chunks(4)
        .map(|p| Vec3::new(linear(p[0]), linear(p[1]), linear(p[2])))
        .collect()
}

/// `frame` (of `SIZE` times `FACTOR`) box-filtered down to `SIZE`, in linear light.
fn downsample(frame: &headless::Frame) -> Vec<Vec3> {
    let big = linear_rgb(frame);
    let (w, f) = (SIZE.0 as usize, FACTOR as usize);
    let mut out = vec![Vec3::ZERO; w * SIZE.1 as usize];
    for (i, p) in big.iter().enumerate() {
        let (x, y) = (i % (w * f), i / (w * f));
        out[(y / f) * w + x / f] += *p / (f * f) as f32;
    }
    out
}

fn mean_abs(a: &[Vec3], b: &[Vec3]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (*a - *b).abs().element_sum())
        .sum::<f32>()
        / (3 * a.len()) as f32
}

fn settings(taa: bool) -> RenderSettings {
    let mut s = common::unit_exposure(0.5);
    s.antialias.enabled = false;
    s.bloom.enabled = false;
    s.ao.enabled = false;
    s.taa = TaaSettings {
        enabled: taa,
        ..TaaSettings::default()
    };
    s
}

#[test]
fn a_still_view_converges_toward_its_supersampled_self_and_a_moving_one_leaves_no_trail() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    // A white box on a dark floor: high-contrast edges.
    let items = [
        common::Item::new(
            formats::scene::Shape::Plane,
            glam::Mat4::from_scale(Vec3::new(4.0, 1.0, 4.0)),
            common::material(0.03, 0.0, 1.0),
        ),
        common::Item::new(
            formats::scene::Shape::Cube,
            glam::Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0)),
            common::material(0.9, 0.0, 1.0),
        ),
    ];
    let pack = common::build_pack(dir.path(), &items, &[]);
    let camera = Camera::parse("0.3,2.5,4.5,8,-25").unwrap();
    let renderer = |settings: RenderSettings, size| {
        Renderer::new(gpu, &pack, settings, headless::OUTPUT_FORMAT, size).unwrap()
    };
    let reference = {
        let mut r = renderer(settings(false), (SIZE.0 * FACTOR, SIZE.1 * FACTOR));
        downsample(&headless::render(gpu, &mut r, &camera, 1))
    };
    let none = {
        let mut r = renderer(settings(false), SIZE);
        assert!(!r.has_taa() && !r.features().contains(&"taa"));
        linear_rgb(&headless::render(gpu, &mut r, &camera, 1))
    };
    let mut taa = renderer(settings(true), SIZE);
    assert!(taa.has_taa() && taa.features().contains(&"taa"));
    let first = linear_rgb(&headless::render(gpu, &mut taa, &camera, 1));
    let converged = linear_rgb(&headless::render(gpu, &mut taa, &camera, 15));
    let (e_none, e_first, e_taa) = (
        mean_abs(&none, &reference),
        mean_abs(&first, &reference),
        mean_abs(&converged, &reference),
    );
    eprintln!(
        "mean |error| against 16x supersampled: none {e_none:.5}, TAA first frame {e_first:.5}, after 16 {e_taa:.5}"
    );
    // The first frame has no history: it is the jittered frame itself.
    assert!(e_first > 0.8 * e_none, "{e_first} {e_none}");
    assert!(e_taa < 0.75 * e_none, "TAA {e_taa} against none {e_none}");

    // The camera moves sideways by 0.4 m and turns by 8 degrees over 8 frames: the last frame is near
    // that view's own frame without TAA, not a mix with where the camera was.
    let mut moved = camera;
    let mut now = Vec::new();
    for _ in 0..8 {
        moved.position.x += 0.05;
        moved.yaw += 1.0;
        now = linear_rgb(&headless::render(gpu, &mut taa, &moved, 1));
    }
    let own = {
        let mut r = renderer(settings(false), SIZE);
        linear_rgb(&headless::render(gpu, &mut r, &moved, 1))
    };
    let (trail, apart) = (mean_abs(&now, &own), mean_abs(&converged, &own));
    eprintln!("moved: {trail:.5} from its own view, {apart:.5} between the views");
    assert!(
        trail < 0.5 * apart,
        "moving: {trail} from its own view, {apart} between the views"
    );
}
