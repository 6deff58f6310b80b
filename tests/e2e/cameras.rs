//! Named cameras: glTF camera nodes become the pack's cameras (position, yaw, pitch, field of view in
//! world space), which the viewer picks by name; a scene's camera objects may carry their own time of
//! day, which the renderer shows when it views the scene from them.

use std::path::{Path, PathBuf};

use crate::common;

use formats::pack::Pack;
use formats::time_of_day::{SkyTime, SunAngles, SunSetting};

/// BoxTextured with four camera nodes added: one at the root, one under a turned and moved parent, an
/// orthographic one (left out) and a second use of the first camera (renamed).
fn model_with_cameras(dir: &Path) -> PathBuf {
    let source = common::testdata("gltf/assimp/test/models/glTF2/BoxTextured-glTF");
    for file in ["BoxTextured0.bin", "CesiumLogoFlat.png"] {
        std::fs::copy(source.join(file), dir.join(file)).unwrap();
    }
    let mut json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(source.join("BoxTextured.gltf")).unwrap()).unwrap();
    let half = (-10f64).to_radians();
    json["cameras"] = serde_json::json!([
        {"name": "Front", "type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}},
        {"type": "perspective", "perspective": {"yfov": 1.2, "znear": 0.1, "aspectRatio": 1.5}},
        {"type": "orthographic", "orthographic": {"xmag": 1.0, "ymag": 1.0, "znear": 0.1, "zfar": 10.0}}
    ]);
    let nodes = json["nodes"].as_array_mut().unwrap();
    let first = nodes.len();
    nodes.extend([
        serde_json::json!({"name": "FrontNode", "camera": 0, "translation": [0.0, 1.0, 5.0], "rotation": [half.sin(), 0.0, 0.0, half.cos()]}),
        serde_json::json!({"name": "Turned", "translation": [2.0, 0.0, 0.0], "rotation": [0.0, 45f64.to_radians().sin(), 0.0, 45f64.to_radians().cos()], "children": [first + 2]}),
        serde_json::json!({"name": "Side", "camera": 1, "translation": [0.0, 0.0, 3.0]}),
        serde_json::json!({"name": "Ortho", "camera": 2}),
        serde_json::json!({"name": "Again", "camera": 0}),
    ]);
    let roots = json["scenes"][0]["nodes"].as_array_mut().unwrap();
    roots.extend([first, first + 1, first + 3, first + 4].map(serde_json::Value::from));
    let path = dir.join("BoxTextured.gltf");
    std::fs::write(&path, serde_json::to_vec(&json).unwrap()).unwrap();
    path
}

#[test]
fn gltf_cameras_become_named_pack_cameras() {
    let dir = tempfile::tempdir().unwrap();
    let model = model_with_cameras(dir.path());
    let out = dir.path().join("box.pack");
    let summary = common::bake(&model, &out, 1, bake::Quality::Fast);
    assert!(
        summary
            .warnings
            .iter()
            .any(|w| w.contains("camera \"Ortho\" is orthographic")),
        "{:?}",
        summary.warnings
    );
    let pack = Pack::open(&out).unwrap();
    let cameras = &pack.manifest().cameras;
    let names: Vec<&str> = cameras.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["Front", "Side", "Front (2)"]);
    assert!(
        cameras.iter().all(|c| c.sun.is_none() && c.time.is_none()),
        "glTF cameras have no time of day: {cameras:?}"
    );

    let close = |a: f32, b: f32| (a - b).abs() < 1e-3;
    let front = &cameras[0];
    assert_eq!(front.position, [0.0, 1.0, 5.0]);
    assert!(
        close(front.yaw, 0.0) && close(front.pitch, -20.0),
        "{front:?}"
    );
    assert!(close(front.fov_y, 0.8f32.to_degrees()));
    // Parent turned 90 degrees about +Y and moved to x = 2: the child 3 m down its +Z sits at x = 5 and
    // looks toward -X.
    let side = &cameras[1];
    assert!(
        side.position
            .iter()
            .zip([5.0, 0.0, 0.0])
            .all(|(a, b)| close(*a, b)),
        "{side:?}"
    );
    assert!(close(side.yaw, 90.0) && close(side.pitch, 0.0), "{side:?}");

    let camera = runtime::Camera::named(&pack, "Side").unwrap();
    assert_eq!((camera.yaw, camera.fov_y), (side.yaw, side.fov_y));
    let error = runtime::Camera::named(&pack, "Back").unwrap_err();
    assert!(
        error.contains("\"Front\", \"Side\", \"Front (2)\""),
        "{error}"
    );
    assert!(runtime::Camera::from_arg(&pack, "0,1,2,3,4").is_ok());
}

/// The scene's sky: noon at midsummer, 47.6 N.
const NOON: SkyTime = SkyTime {
    hour: 12.0,
    day_of_year: 172.0,
    latitude_deg: 47.6,
};
/// The "Midnight" camera's time: the same night's midnight, the sun 19 degrees down.
const MIDNIGHT: SkyTime = SkyTime { hour: 0.0, ..NOON };

/// A scene in the original's format: a sky at [`NOON`] with six star faces (each its own colour), a
/// cube, a main camera without a time of day, a "Midnight" camera at [`MIDNIGHT`] and a "Morning"
/// camera with the sun's angles, all 2 m up looking north along the horizon.
fn scene_with_timed_cameras(dir: &Path) -> PathBuf {
    let write = |name: &str, json: &str| std::fs::write(dir.join(name), json).unwrap();
    std::fs::create_dir_all(dir.join("skybox")).unwrap();
    for (face, rgb) in [
        ("right", [255, 0, 0]),
        ("left", [0, 255, 0]),
        ("top", [0, 0, 255]),
        ("bottom", [255, 255, 0]),
        ("front", [0, 255, 255]),
        ("back", [255, 0, 255]),
    ] {
        image::RgbImage::from_pixel(8, 8, image::Rgb(rgb))
            .save(dir.join(format!("skybox/{face}.png")))
            .unwrap();
    }
    write(
        "sky.json",
        r#"{"name":"sky","skybox":"./skybox/","time":{"hour":12,"dayOfYear":172,"latitude":47.6}}"#,
    );
    write(
        "cube.json",
        r#"{"name":"Cube","components":{"Transform":{"position":[0,0,-20]},"MeshFilter":{"shape":"cube"}}}"#,
    );
    let camera = |name: &str, component: &str| {
        format!(
            r#"{{"name":"{name}","components":{{"Transform":{{"position":[0,2,0]}},"Camera":{component}}}}}"#
        )
    };
    write("main.json", &camera("Main", "{}"));
    write(
        "midnight.json",
        &camera(
            "Midnight",
            r#"{"fieldOfView":50,"time":{"hour":0,"dayOfYear":172,"latitude":47.6}}"#,
        ),
    );
    write(
        "morning.json",
        &camera("Morning", r#"{"sun":{"elevation":20,"azimuth":270}}"#),
    );
    let scene = dir.join("scene.json");
    std::fs::write(
        &scene,
        r#"{"objects":{"Cube":"cube.json","Midnight":"midnight.json","Morning":"morning.json"},
            "sky":"sky.json","main_camera":"main.json"}"#,
    )
    .unwrap();
    scene
}

/// Mean pre-exposed luminance of the frame's upper half (the sky above the horizon).
fn sky_luminance(frame: &runtime::headless::Frame) -> f64 {
    let upper = &frame.hdr[..(frame.width * frame.height / 2) as usize];
    let sum: f64 = upper
        .iter()
        .map(|p| 0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2]))
        .sum();
    sum / upper.len() as f64
}

/// A Camera component's `time` or `sun` goes into its pack camera as the sky's does (`sun` from either
/// form, `time` only when given); the main camera without one keeps the scene's. Rendered from a
/// camera at midnight the sky is far darker than from the main camera at the sky's noon, the stars
/// turn to the camera's time, going back to the scene's time of day draws exactly the first frame
/// again, and a `--sun` override wins over the camera's.
#[test]
fn scene_cameras_carry_and_show_their_time_of_day() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_with_timed_cameras(dir.path());
    let out = dir.path().join("timed.pack");
    let summary = common::bake(&scene, &out, 1, bake::Quality::Fast);
    assert!(
        !summary.warnings.iter().any(|w| w.contains("Camera")),
        "{:?}",
        summary.warnings
    );
    let pack = Pack::open(&out).unwrap();
    let m = pack.manifest();
    let sky = m.sky.as_ref().unwrap();
    assert_eq!(
        (sky.sun, sky.time),
        (Some(SunSetting::Time(NOON).angles()), Some(NOON))
    );
    let names: Vec<&str> = m.cameras.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["Main", "Midnight", "Morning"]);
    let [main, midnight, morning] = &m.cameras[..] else {
        unreachable!()
    };
    assert_eq!((main.sun, main.time), (None, None), "{main:?}");
    assert_eq!(
        (midnight.sun, midnight.time, midnight.fov_y),
        (
            Some(SunSetting::Time(MIDNIGHT).angles()),
            Some(MIDNIGHT),
            50.0
        )
    );
    assert!(midnight.sun.unwrap().elevation_deg < -18.0, "{midnight:?}");
    let morning_sun = SunAngles {
        elevation_deg: 20.0,
        azimuth_deg: 270.0,
    };
    assert_eq!((morning.sun, morning.time), (Some(morning_sun), None));
    let dump = bake::dump::to_text(&pack, false);
    let line = |name: &str| {
        dump.lines()
            .find(|l| l.contains("cameras[") && l.contains(&format!("name=\"{name}\"")))
            .unwrap_or_else(|| panic!("no camera {name} in the dump:\n{dump}"))
    };
    assert!(
        line("Midnight").contains("sun={") && line("Midnight").contains("time={"),
        "{dump}"
    );
    assert!(!line("Main").contains("sun="), "{dump}");

    let Some(gpu) = common::gpu() else { return };
    let size = (64, 36);
    let new_renderer = |settings| {
        runtime::Renderer::new(
            &gpu,
            &pack,
            settings,
            runtime::headless::OUTPUT_FORMAT,
            size,
        )
        .unwrap()
    };
    let view = |name: &str| runtime::Camera::named(&pack, name).unwrap();
    let shot = runtime::Shot::of;
    let mut renderer = new_renderer(runtime::RenderSettings::default());
    let render = |renderer: &mut runtime::Renderer, camera: &str, time| {
        renderer.set_shot(&gpu, time);
        let frame = runtime::headless::render(&gpu, renderer, &view(camera), 1);
        assert_eq!(frame.first_non_finite(), None, "{camera}");
        frame
    };
    let noon = render(&mut renderer, "Main", shot(main));
    let night = render(&mut renderer, "Midnight", shot(midnight));
    let (day_sky, night_sky) = (sky_luminance(&noon), sky_luminance(&night));
    assert!(
        night_sky < day_sky / 100.0,
        "midnight's sky {night_sky} is not much darker than noon's {day_sky}"
    );
    let close = |a: SunAngles, b: SunAngles| {
        a.toward_sun().angle_between(b.toward_sun()).to_degrees() < 0.01
    };
    assert!(close(renderer.sun(), midnight.sun.unwrap()));
    // The stars stand where the camera's time puts them, not where the sun's angles alone would.
    let unturned = runtime::Shot {
        time: None,
        ..shot(midnight)
    };
    let unturned = render(&mut renderer, "Midnight", unturned);
    assert_ne!(night.hdr, unturned.hdr, "the stars did not turn");
    // The sun keys move the sun from the camera's; a camera without a time of day brings the scene's
    // back, exactly.
    renderer.set_sun(morning_sun);
    assert!(close(renderer.sun(), morning_sun));
    let again = render(&mut renderer, "Main", runtime::Shot::SCENE);
    assert!(close(renderer.sun(), sky.sun.unwrap()));
    assert_eq!(
        noon.hdr, again.hdr,
        "the scene's time of day did not come back"
    );

    // An explicit `--sun` wins over the camera's: at the sky's own noon, Midnight's view is lit.
    let mut pinned = new_renderer(runtime::RenderSettings {
        sun: sky.sun,
        ..runtime::RenderSettings::default()
    });
    let lit = render(&mut pinned, "Midnight", shot(midnight));
    let unpinned = render(&mut renderer, "Midnight", runtime::Shot::SCENE);
    assert!(close(pinned.sun(), sky.sun.unwrap()));
    assert!(
        (sky_luminance(&lit) - sky_luminance(&unpinned)).abs() < 1e-3 * sky_luminance(&unpinned),
        "--sun did not win: {} vs {}",
        sky_luminance(&lit),
        sky_luminance(&unpinned)
    );
}
