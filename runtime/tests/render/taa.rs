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

/// The surface motion TAA read in the frame at `times[1]` after one at `times[0]`: per pixel the
/// metres moved (xyz) and 1 where a moving surface wrote it (w).
fn motion_between(renderer: &mut Renderer, camera: &Camera, times: [f64; 2]) -> Vec<[f32; 4]> {
    let gpu = common::gpu().expect("checked by the caller");
    renderer.reset_history();
    for t in times {
        renderer.set_time(t);
        headless::render(gpu, renderer, camera, 1);
    }
    renderer
        .read_surface_motion(gpu)
        .expect("a frame with moving surfaces has a motion target")
}

/// Mean metres moved over the pixels a moving surface wrote, and their share of the frame.
fn moved(motion: &[[f32; 4]]) -> (f32, f32) {
    let written: Vec<f32> = motion
        .iter()
        .filter(|m| m[3] > 0.5)
        .map(|m| Vec3::new(m[0], m[1], m[2]).length())
        .collect();
    let mean = written.iter().sum::<f32>() / written.len().max(1) as f32;
    (mean, written.len() as f32 / motion.len() as f32)
}

/// Checks a renderer's surface motion: none at a still time, and over a short step in proportion
/// to the step (the waves' and the blades' motion is smooth in time); returns the share of the
/// frame written.
fn motion_follows_the_time(what: &str, renderer: &mut Renderer, camera: &Camera) -> f32 {
    let still = motion_between(renderer, camera, [2.0, 2.0]);
    let largest = still
        .iter()
        .map(|m| m[0].abs().max(m[1].abs()).max(m[2].abs()))
        .fold(0.0f32, f32::max);
    assert_eq!(largest, 0.0, "{what}: motion at a still time");
    let (step, share) = moved(&motion_between(renderer, camera, [2.0, 2.05]));
    let (half_step, _) = moved(&motion_between(renderer, camera, [2.0, 2.025]));
    eprintln!(
        "{what}: {share:.3} of the frame moving, mean {step:.5} m over 50 ms, {half_step:.5} m over 25 ms"
    );
    assert!(step > 1e-5, "{what}: {step} m in 50 ms");
    let ratio = half_step / step;
    assert!(
        (0.4..0.6).contains(&ratio),
        "{what}: half the step moved {ratio} as far"
    );
    share
}

#[test]
fn the_waves_and_the_grass_write_their_own_motion_and_taa_follows_it() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    // The sky's exposure (the unit one would leave the sea white).
    let sea_settings = |taa: bool| {
        let mut s = RenderSettings::default();
        s.antialias.enabled = false;
        s.bloom.enabled = false;
        s.ao.enabled = false;
        s.ocean.grid_quads = 64;
        s.ocean.fft_size = 64;
        s.taa.enabled = taa;
        s.taa.ocean_motion = true;
        s
    };
    let s = sea_settings(true);
    let sea = common::ocean_pack(
        dir.path(),
        Some(common::plain_sky()),
        formats::ocean::Ocean::default(),
    );
    let over_sea = Camera::parse("0,2,10,0,-30").unwrap();
    let mut renderer = Renderer::new(gpu, &sea, s.clone(), headless::OUTPUT_FORMAT, SIZE).unwrap();
    assert!(renderer.features().contains(&"taa.motion"));
    let share = motion_follows_the_time("ocean", &mut renderer, &over_sea);
    assert!(share > 0.3, "the sea covers {share} of the frame");

    // Without anything moving of itself, or with the setting off, there is no motion target.
    let still_pack = common::build_pack(dir.path(), &common::box_on_floor(), &[]);
    let still = Renderer::new(gpu, &still_pack, s.clone(), headless::OUTPUT_FORMAT, SIZE).unwrap();
    assert!(!still.features().contains(&"taa.motion"));
    let mut off = s.clone();
    off.taa.ocean_motion = false;
    let unmoved = Renderer::new(gpu, &sea, off.clone(), headless::OUTPUT_FORMAT, SIZE).unwrap();
    assert!(!unmoved.features().contains(&"taa.motion"));

    let meadow = image::ImageBuffer::from_fn(129, 129, |x, y| {
        image::Luma([10_000 + ((x * 7 + y * 3) % 50) as u16])
    });
    let field = common::terrain_pack(
        dir.path(),
        &common::TerrainScene {
            heights: &meadow,
            spacing: 1.0,
            height_scale: 0.01,
            grass: true,
            sun_and_sky: false,
        },
    );
    let over_grass = Camera::parse("0,101.2,0,0,-30").unwrap();
    let mut grass = Renderer::new(gpu, &field, s.clone(), headless::OUTPUT_FORMAT, SIZE).unwrap();
    let share = motion_follows_the_time("grass", &mut grass, &over_grass);
    assert!(share > 0.1, "the blades cover {share} of the frame");

    // TAA's last frame of a sequence at 10 frames a second against the frame without it at that
    // time, with the surfaces' motion reprojected and without.
    let lag = |pack: &runtime::Pack<memmap2::Mmap>, camera: &Camera, settings: RenderSettings| {
        let own = {
            let mut without = settings.clone();
            without.taa.enabled = false;
            let mut r = Renderer::new(gpu, pack, without, headless::OUTPUT_FORMAT, SIZE).unwrap();
            r.set_time(2.0 + 11.0 * 0.1);
            // Two frames: the sky's ambient is measured from the first.
            linear_rgb(&headless::render(gpu, &mut r, camera, 2))
        };
        let mut r = Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, SIZE).unwrap();
        let mut last = Vec::new();
        for i in 0..12 {
            r.set_time(2.0 + f64::from(i) * 0.1);
            last = linear_rgb(&headless::render(gpu, &mut r, camera, 1));
        }
        mean_abs(&last, &own)
    };
    let near_grass = Camera::parse("0,100.6,0,0,-20").unwrap();
    let mut windy = s.clone();
    windy.grass.wind_strength = 1.0;
    windy.grass.gust_speed = 6.0;
    let mut windy_off = windy.clone();
    windy_off.taa.grass_motion = false;
    let grass_lag = (
        lag(&field, &near_grass, windy),
        lag(&field, &near_grass, windy_off),
    );
    let sea_lag = (lag(&sea, &over_sea, s), lag(&sea, &over_sea, off));
    eprintln!(
        "10 fps, mean |error| against the frame without TAA: grass in a strong wind {:.5} with its \
         motion, {:.5} without; waves {:.5} with, {:.5} without",
        grass_lag.0, grass_lag.1, sea_lag.0, sea_lag.1
    );
    // The blades' motion brings TAA 5% nearer (0.00634 against 0.00669). The sea's makes it 4%
    // worse (0.01695 against 0.01633): its look moves with its waves' phase (metres a second), not
    // with its water (the displacement's orbits, centimetres), which is why it is off by default.
    assert!(grass_lag.0 < 0.97 * grass_lag.1, "grass: {grass_lag:?}");
    assert!(sea_lag.0 < 1.057 * sea_lag.1, "waves: {sea_lag:?}");
}
