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
            "ao",
            "lighting.deferred",
            "lighting.directional",
            "bloom",
            "tonemap",
            "antialias.fxaa"
        ]
    );

    // A sky brings its passes and a sun (casting, as the scene's sun does unless it says otherwise)
    // even without a directional light; without one, nothing.
    let sky = common::plain_sky();
    let with_sky = common::build_pack_with_sky(dir.path(), &[sphere()], &[], Some(sky.clone()));
    assert_eq!(
        features(&with_sky),
        [
            "shadows.sun",
            "rsm",
            "gbuffer",
            "ao",
            "lighting.deferred",
            "sky",
            "bloom",
            "tonemap",
            "antialias.fxaa"
        ]
    );
    // The scene's own sun decides for the sky's.
    let quiet_sky = common::build_pack_with_sky(
        dir.path(),
        &[sphere()],
        std::slice::from_ref(&sun),
        Some(sky),
    );
    assert_eq!(
        features(&quiet_sky),
        [
            "gbuffer",
            "ao",
            "lighting.deferred",
            "lighting.directional",
            "sky",
            "bloom",
            "tonemap",
            "antialias.fxaa"
        ]
    );

    let unlit = common::build_pack(dir.path(), &[sphere()], &[]);
    assert_eq!(
        features(&unlit),
        [
            "gbuffer",
            "ao",
            "lighting.deferred",
            "bloom",
            "tonemap",
            "antialias.fxaa"
        ]
    );

    let lamp = common::build_pack(
        dir.path(),
        &[sphere()],
        &[sun.clone(), common::point_light(Vec3::new(0.0, 2.0, 0.0))],
    );
    assert_eq!(
        features(&lamp),
        [
            "gbuffer",
            "ao",
            "lighting.deferred",
            "lighting.directional",
            "lighting.local_lights",
            "bloom",
            "tonemap",
            "antialias.fxaa"
        ]
    );

    // Casting lights bring their maps, each kind alone.
    let casting_sun = common::build_pack(
        dir.path(),
        &[sphere()],
        &[common::shadowing_sun(Vec3::new(0.0, -1.0, -0.3))],
    );
    assert_eq!(features(&casting_sun)[..2], ["shadows.sun", "rsm"]);
    assert!(!features(&casting_sun).contains(&"shadows.local"));
    let casting_lamp = common::build_pack(
        dir.path(),
        &[sphere()],
        &[
            sun.clone(),
            common::shadowing_point_light(Vec3::new(0.0, 2.0, 0.0)),
        ],
    );
    assert_eq!(features(&casting_lamp)[0], "shadows.local");
    assert!(!features(&casting_lamp).contains(&"shadows.sun"));
    assert!(!features(&casting_lamp).contains(&"rsm"));

    let forward = Item {
        deferred: false,
        ..sphere()
    };
    let with_forward = common::build_pack(dir.path(), &[sphere(), forward], &[]);
    assert_eq!(
        features(&with_forward),
        [
            "gbuffer",
            "gbuffer.forward_prepass",
            "ao",
            "lighting.deferred",
            "lighting.forward",
            "bloom",
            "tonemap",
            "antialias.fxaa"
        ]
    );
    // Meshes drawn forward alone give the ambient occlusion nothing to read: no pass.
    let forward_only = common::build_pack(
        dir.path(),
        &[Item {
            deferred: false,
            ..sphere()
        }],
        &[],
    );
    assert_eq!(
        features(&forward_only),
        [
            "gbuffer",
            "lighting.deferred",
            "lighting.forward",
            "bloom",
            "tonemap",
            "antialias.fxaa"
        ]
    );
}

/// Lights that do not cast (a sun saying so, point and spot lights by default) make no shadow map,
/// pipeline or pass; a casting light with nothing to shadow makes none either.
#[test]
fn scenes_without_casting_lights_allocate_no_shadow_maps() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let sphere = Item::new(Shape::Sphere, Mat4::IDENTITY, material(0.5, 0.0, 0.5));
    let spot = (
        Vec3::new(0.0, 2.0, 0.0),
        formats::pack::Light {
            color: [1.0; 3],
            kind: formats::pack::LightKind::Spot {
                direction: [0.0, -1.0, 0.0],
                cos_inner: 0.9,
                cos_outer: 0.8,
            },
            cast_shadows: false,
        },
    );
    let quiet = common::build_pack(
        dir.path(),
        std::slice::from_ref(&sphere),
        &[
            common::sun(Vec3::new(0.0, -1.0, -0.3)),
            common::point_light(Vec3::new(1.0, 2.0, 0.0)),
            spot,
        ],
    );
    let empty_with_sun = common::build_pack(dir.path(), &[], &[common::shadowing_sun(Vec3::NEG_Y)]);
    let casting = common::build_pack(
        dir.path(),
        &[sphere],
        &[common::shadowing_point_light(Vec3::new(1.0, 2.0, 0.0))],
    );
    let renderer = |pack| {
        Renderer::new(
            gpu,
            pack,
            common::unit_exposure(1.0),
            headless::OUTPUT_FORMAT,
            (64, 64),
        )
        .unwrap()
    };
    for (name, pack) in [
        ("non-casting lights", &quiet),
        ("nothing to shadow", &empty_with_sun),
    ] {
        let r = renderer(pack);
        assert_eq!(r.shadow_map_bytes(), 0, "{name}");
        assert!(
            !r.features().iter().any(|f| f.starts_with("shadows")),
            "{name}: {:?}",
            r.features()
        );
    }
    // One casting point light: six 512-texel layers of 4 bytes.
    assert_eq!(renderer(&casting).shadow_map_bytes(), 6 * 512 * 512 * 4);
}

/// The bounce light exists only for a sun that casts onto meshes, and only while the settings keep it:
/// otherwise no map, target, pipeline or pass, and the lighting reads none.
#[test]
fn only_a_casting_sun_over_meshes_gets_a_bounce() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let sphere = Item::new(Shape::Sphere, Mat4::IDENTITY, material(0.5, 0.0, 0.5));
    let casting = common::build_pack(
        dir.path(),
        std::slice::from_ref(&sphere),
        &[common::shadowing_sun(Vec3::new(0.0, -1.0, -0.3))],
    );
    let quiet = common::build_pack(
        dir.path(),
        std::slice::from_ref(&sphere),
        &[common::sun(Vec3::new(0.0, -1.0, -0.3))],
    );
    let nothing_to_reflect =
        common::build_pack(dir.path(), &[], &[common::shadowing_sun(Vec3::NEG_Y)]);
    let renderer = |pack, bounce: bool| {
        let mut settings = common::unit_exposure(1.0);
        settings.rsm.enabled = bounce;
        Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, (64, 64)).unwrap()
    };
    let on = renderer(&casting, true);
    assert!(on.features().contains(&"rsm"));
    let rsm = on.rsm.as_ref().unwrap();
    // The 512-texel map (radiosity 8 bytes, normal 4, depth 4), the gathered and blurred (22x22: a
    // third of the frame, rounded up) and resolved (64x64) targets of 8 bytes, and the uniform.
    let uniform = std::mem::size_of::<runtime::rsm::shader::Rsm>() as u64;
    assert_eq!(
        rsm.gpu_bytes(),
        512 * 512 * 16 + (2 * 22 * 22 + 64 * 64) * 8 + uniform
    );
    for (name, r) in [
        ("turned off", renderer(&casting, false)),
        ("a sun that does not cast", renderer(&quiet, true)),
        ("nothing to reflect", renderer(&nothing_to_reflect, true)),
    ] {
        assert!(r.rsm.is_none(), "{name}");
        assert!(!r.features().contains(&"rsm"), "{name}: {:?}", r.features());
    }
}

/// The viewer's F7: turning the bounce off frees it and changes the frame; on again renders as before.
#[test]
fn the_bounce_turns_off_and_on_again() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let items = [
        Item::new(
            Shape::Sphere,
            Mat4::from_translation(Vec3::Y),
            material(0.8, 0.0, 0.5),
        ),
        Item::new(
            Shape::Plane,
            Mat4::from_scale(Vec3::new(4.0, 1.0, 4.0)),
            material(0.8, 0.0, 0.5),
        ),
    ];
    let pack = common::build_pack(
        dir.path(),
        &items,
        &[common::shadowing_sun(Vec3::new(0.3, -0.6, -0.4))],
    );
    let mut renderer = Renderer::new(
        gpu,
        &pack,
        common::unit_exposure(0.0),
        headless::OUTPUT_FORMAT,
        (64, 64),
    )
    .unwrap();
    let camera = runtime::Camera::parse("0,1.5,4,0,-15").unwrap();
    let before = headless::render(gpu, &mut renderer, &camera, 1).hdr;
    renderer.set_bounce(gpu, false);
    assert!(renderer.rsm.is_none() && !renderer.features().contains(&"rsm"));
    let off = headless::render(gpu, &mut renderer, &camera, 1).hdr;
    renderer.set_bounce(gpu, true);
    assert!(renderer.rsm.is_some());
    let again = headless::render(gpu, &mut renderer, &camera, 1).hdr;
    assert_eq!(again, before, "on again renders as before");
    let brighter = before
        .iter()
        .zip(&off)
        .filter(|(a, b)| a[0] > b[0] * 1.001)
        .count();
    assert!(
        brighter > 100,
        "the bounce brightens only {brighter} pixels"
    );
    assert!(
        before.iter().zip(&off).all(|(a, b)| a[0] >= b[0]),
        "the bounce darkened a pixel"
    );
    // A new size brings new targets over the new G-buffer.
    renderer.resize(gpu, (48, 30));
    let frame = headless::render(gpu, &mut renderer, &camera, 1);
    assert_eq!(frame.first_non_finite(), None);
    assert_eq!(
        renderer.rsm.as_ref().unwrap().read_indirect(gpu).len(),
        48 * 30
    );
}

/// Bloom and auto exposure follow their settings: bloom (on by default) writes the display's target
/// the tonemap reads; off, neither exists and the tonemap reads the HDR target; the viewer's F8 and
/// F9 (`Renderer::set_post`) make and free them.
#[test]
fn bloom_and_auto_exposure_follow_their_switches() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let sphere = Item::new(Shape::Sphere, Mat4::IDENTITY, material(0.5, 0.0, 0.5));
    let pack = common::build_pack(
        dir.path(),
        &[sphere],
        &[common::sun(Vec3::new(0.0, -1.0, -0.3))],
    );
    let mut settings = common::unit_exposure(1.0);
    settings.bloom.enabled = false;
    let mut renderer =
        Renderer::new(gpu, &pack, settings, headless::OUTPUT_FORMAT, (64, 64)).unwrap();
    let has = |r: &Renderer, f: &str| r.features().contains(&f);
    assert!(!has(&renderer, "bloom") && !has(&renderer, "exposure.auto"));
    assert!(renderer.display_hdr() == renderer.hdr());
    // Without a sky, a terrain or clouds: no radiance cube, far map or cloud shadow map.
    for f in ["ibl", "shadows.far", "clouds.shadow"] {
        assert!(!has(&renderer, f), "{f} in {:?}", renderer.features());
    }
    let sky = common::build_pack_with_sky(
        dir.path(),
        &[Item::new(
            Shape::Sphere,
            Mat4::IDENTITY,
            material(0.5, 0.0, 0.5),
        )],
        &[],
        Some(common::plain_sky()),
    );
    let lit_by_sky = Renderer::new(
        gpu,
        &sky,
        runtime::RenderSettings::default(),
        headless::OUTPUT_FORMAT,
        (64, 64),
    )
    .unwrap();
    assert!(has(&lit_by_sky, "ibl"), "{:?}", lit_by_sky.features());
    let uniform = runtime::RenderSettings {
        ambient: runtime::settings::Ambient::Uniform([1000.0; 3]),
        ..runtime::RenderSettings::default()
    };
    let lit_uniformly =
        Renderer::new(gpu, &sky, uniform, headless::OUTPUT_FORMAT, (64, 64)).unwrap();
    assert!(!has(&lit_uniformly, "ibl"), "a uniform ambient has no cube");
    let bloom = runtime::bloom::BloomSettings::default();
    let auto = runtime::exposure::AutoExposureSettings {
        enabled: true,
        ..Default::default()
    };
    renderer.set_post(gpu, bloom, auto);
    assert!(has(&renderer, "bloom") && has(&renderer, "exposure.auto"));
    assert!(renderer.display_hdr() != renderer.hdr());
    let camera = runtime::Camera::parse("0,0,3,0,0").unwrap();
    let ev = renderer.exposure_ev100();
    for _ in 0..4 {
        headless::render(gpu, &mut renderer, &camera, 1);
    }
    assert!(
        renderer.measured_log2_nits().is_some(),
        "no measure came back"
    );
    assert_ne!(renderer.exposure_ev100(), ev, "the exposure did not move");
    renderer.set_post(
        gpu,
        runtime::bloom::BloomSettings {
            enabled: false,
            ..bloom
        },
        runtime::exposure::AutoExposureSettings::default(),
    );
    assert!(!has(&renderer, "bloom") && !has(&renderer, "exposure.auto"));
    let settled = renderer.exposure_ev100();
    headless::render(gpu, &mut renderer, &camera, 1);
    assert_eq!(
        renderer.exposure_ev100(),
        settled,
        "off keeps the EV it reached"
    );
}

/// The ambient occlusion follows its switch (the viewer's O, `Renderer::set_ao`): off, no pass and a
/// brighter crease under the same ambient; on again, the pass and the darker crease come back. It
/// dims the ambient alone: with no ambient the frame is the same either way.
#[test]
fn ambient_occlusion_follows_its_switch_and_dims_the_ambient_alone() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    // A box on a floor: the floor's pixels around the box's foot are occluded.
    let pack = common::build_pack(dir.path(), &common::box_on_floor(), &[]);
    let camera = runtime::Camera::parse("0,3,5,0,-30").unwrap();
    let mut settings = common::unit_exposure(1.0);
    settings.ambient = runtime::settings::Ambient::Uniform([0.5; 3]);
    settings.bloom.enabled = false;
    settings.antialias.enabled = false;
    let mut renderer = Renderer::new(
        gpu,
        &pack,
        settings.clone(),
        headless::OUTPUT_FORMAT,
        (96, 64),
    )
    .unwrap();
    assert!(renderer.features().contains(&"ao") && renderer.ao.is_some());
    let luminance = |r: &mut Renderer| -> f64 {
        let frame = headless::render(gpu, r, &camera, 1);
        let hdr = runtime::capture::read_hdr(gpu, r.hdr());
        assert_eq!(frame.rgba8.len(), hdr.len() * 4);
        hdr.iter().map(|p| f64::from(p[1])).sum::<f64>()
    };
    let with = luminance(&mut renderer);
    let visibility = renderer.ao.as_ref().unwrap().read_visibility(gpu);
    let hidden = visibility.iter().filter(|&&v| v < 0.7).count();
    assert!(hidden > 20, "only {hidden} pixels occluded");
    assert!(
        visibility
            .iter()
            .all(|v| v.is_finite() && (0.0..=1.0).contains(v))
    );
    renderer.set_ao(gpu, false);
    assert!(!renderer.features().contains(&"ao") && renderer.ao.is_none());
    let without = luminance(&mut renderer);
    assert!(
        without > with * 1.01,
        "no dimming: {with} against {without}"
    );
    renderer.set_ao(gpu, true);
    assert!(renderer.ao.is_some());
    assert_eq!(
        luminance(&mut renderer),
        with,
        "on again is not the same frame"
    );

    settings.ambient = runtime::settings::Ambient::Uniform([0.0; 3]);
    settings.sun_illuminance = 1000.0;
    let lit = common::build_pack(
        dir.path(),
        &common::box_on_floor(),
        &[common::sun(Vec3::new(0.3, -1.0, -0.4))],
    );
    let mut direct = Renderer::new(gpu, &lit, settings, headless::OUTPUT_FORMAT, (96, 64)).unwrap();
    let on = luminance(&mut direct);
    direct.set_ao(gpu, false);
    assert_eq!(luminance(&mut direct), on, "the occlusion dimmed the sun");
}

/// Objects drawn forward (`isDeferred: false`) are occluded as the deferred ones are: their depth
/// and normals go into the G-buffer before the occlusion pass (a prepass, only with the pass), so
/// the floor around a forward box is occluded by it and the box's own ambient is dimmed; the prepass
/// leaves the forward pass's own depth test passing (no hole: with no ambient the frame is the same
/// with and without it).
#[test]
fn forward_objects_occlude_and_are_occluded() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let [floor, mut cube] = common::box_on_floor();
    cube.deferred = false;
    let pack = common::build_pack(dir.path(), &[floor, cube], &[]);
    let camera = runtime::Camera::parse("0,3,5,0,-30").unwrap();
    let mut settings = common::unit_exposure(1.0);
    settings.ambient = runtime::settings::Ambient::Uniform([0.5; 3]);
    settings.bloom.enabled = false;
    settings.antialias.enabled = false;
    let hdr = |r: &mut Renderer| -> Vec<f32> {
        headless::render(gpu, r, &camera, 1);
        runtime::capture::read_hdr(gpu, r.hdr())
            .iter()
            .map(|p| p[1])
            .collect()
    };
    let mut renderer = Renderer::new(
        gpu,
        &pack,
        settings.clone(),
        headless::OUTPUT_FORMAT,
        (96, 64),
    )
    .unwrap();
    assert!(renderer.features().contains(&"gbuffer.forward_prepass"));
    let with = hdr(&mut renderer);
    let visibility = renderer.ao.as_ref().unwrap().read_visibility(gpu);
    let hidden = visibility.iter().filter(|&&v| v < 0.7).count();
    assert!(
        hidden > 20,
        "only {hidden} pixels occluded around the forward box"
    );
    renderer.set_ao(gpu, false);
    assert!(!renderer.features().contains(&"gbuffer.forward_prepass"));
    let without = hdr(&mut renderer);
    // Where the occlusion dims the frame, both on the floor and on the box.
    let depth_of_floor = {
        let floor_only = common::build_pack(dir.path(), &[common::box_on_floor()[0].clone()], &[]);
        let mut r = Renderer::new(
            gpu,
            &floor_only,
            settings.clone(),
            headless::OUTPUT_FORMAT,
            (96, 64),
        )
        .unwrap();
        headless::render(gpu, &mut r, &camera, 1);
        r.read_depth(gpu)
    };
    let depth = renderer.read_depth(gpu);
    let on_box: Vec<usize> = (0..depth.len())
        .filter(|&k| depth[k] > depth_of_floor[k] + 1e-6)
        .collect();
    assert!(on_box.len() > 100, "the box covers {} pixels", on_box.len());
    let dimmed_on_box = on_box
        .iter()
        .filter(|&&k| with[k] < 0.95 * without[k])
        .count();
    eprintln!(
        "{hidden} pixels occluded; {dimmed_on_box} of the box's {} dimmed by 5% or more",
        on_box.len()
    );
    assert!(
        dimmed_on_box > 20,
        "{dimmed_on_box} of the box's pixels dimmed"
    );

    // No ambient: the occlusion changes nothing, so the frame is the same with the prepass and
    // without (the forward pass drew every pixel of the box either way).
    settings.ambient = runtime::settings::Ambient::Uniform([0.0; 3]);
    settings.sun_illuminance = 1000.0;
    let [floor, mut cube] = common::box_on_floor();
    cube.deferred = false;
    let lit = common::build_pack(
        dir.path(),
        &[floor, cube],
        &[common::sun(Vec3::new(0.3, -1.0, -0.4))],
    );
    let mut direct = Renderer::new(gpu, &lit, settings, headless::OUTPUT_FORMAT, (96, 64)).unwrap();
    let on = hdr(&mut direct);
    direct.set_ao(gpu, false);
    assert_eq!(hdr(&mut direct), on, "the prepass changed the sunlit frame");
}
