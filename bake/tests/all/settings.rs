//! The scene's terrain and sky files (the original's `settings/terrain.json` and `settings/sky.json`)
//! go into the pack: the height samples unchanged (the real Puget Sound map is in `terrain.rs`), the
//! material's textures (not the source's normal map: normals come from the heights), the grass flag, and the six skybox faces in cube order; missing folders are
//! errors naming the file, or, under `--allow-missing`, left out and listed. The ocean file's settings go
//! into the manifest as written (a terrain's `"ocean": "true"` gives the default ocean when the scene
//! names no ocean file); a bad one is an error naming the file and the key. So do the clouds
//! file's, with three noise blobs that only a scene with clouds gets.

use std::path::Path;

use formats::clouds::Clouds;
use formats::ocean::{Ocean, Spectrum};
use formats::pack::{Pack, TextureFormat};

fn options(allow_missing: bool) -> bake::BakeOptions {
    bake::BakeOptions {
        quality: bake::Quality::Fast,
        threads: Some(1),
        allow_missing,
        ..bake::BakeOptions::default()
    }
}

fn save_grey16(path: &Path, width: u32, height: u32, sample: impl Fn(u32, u32) -> u16) {
    image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_fn(width, height, |x, y| {
        image::Luma([sample(x, y)])
    })
    .save(path)
    .unwrap();
}

fn save_colour(path: &Path, rgb: [u8; 3]) {
    image::RgbImage::from_pixel(8, 8, image::Rgb(rgb))
        .save_with_format(path, image::ImageFormat::Png)
        .unwrap();
}

/// A scene folder: `scene.json` naming `terrain.json` and `sky.json`, one cube object, and the
/// terrain's and sky's folders as `files` makes them.
fn scene(dir: &Path, terrain: &str, sky: &str) -> std::path::PathBuf {
    std::fs::write(dir.join("terrain.json"), terrain).unwrap();
    std::fs::write(dir.join("sky.json"), sky).unwrap();
    std::fs::write(
        dir.join("cube.json"),
        r#"{"name":"Cube","components":{"Transform":{"position":[0,0,0],"rotation":[0,0,0],"scale":[1,1,1]},
            "MeshFilter":{"shape":"cube"}}}"#,
    )
    .unwrap();
    let scene = dir.join("scene.json");
    std::fs::write(
        &scene,
        r#"{"objects":{"Cube":"cube.json"},"terrain":".\\terrain.json","sky":"./sky.json"}"#,
    )
    .unwrap();
    scene
}

const TERRAIN: &str = r#"{"name":"terrain","heightMap":"./Heights/",
    "material":{"material.albedo":"./Heights/albedo.png"},"shader":"pbr","grass":"true"}"#;
const SKY: &str = r#"{"name":"sky","skybox":".\\skybox\\"}"#;

/// Faces as the original names them, some in another case, each its own colour.
const FACES: [(&str, [u8; 3]); 6] = [
    ("Right.PNG", [255, 0, 0]),
    ("left.png", [0, 255, 0]),
    ("top.png", [0, 0, 255]),
    ("BOTTOM.png", [255, 255, 0]),
    ("front.png", [0, 255, 255]),
    ("back.png", [255, 0, 255]),
];

fn heights(x: u32, y: u32) -> u16 {
    (x * 1000 + y * 37) as u16
}

#[test]
fn terrain_and_sky_go_into_the_pack() {
    let dir = tempfile::tempdir().unwrap();
    let heights_dir = dir.path().join("heights");
    std::fs::create_dir_all(&heights_dir).unwrap();
    save_grey16(&heights_dir.join("heightMap.png"), 33, 17, heights);
    save_colour(&heights_dir.join("normalMap.png"), [128, 128, 255]);
    save_colour(&heights_dir.join("albedo.png"), [90, 140, 60]);
    let sky_dir = dir.path().join("skybox");
    std::fs::create_dir_all(&sky_dir).unwrap();
    for (name, rgb) in FACES {
        save_colour(&sky_dir.join(name), rgb);
    }
    let out = dir.path().join("out.pack");
    let summary = bake::bake(&scene(dir.path(), TERRAIN, SKY), &out, &options(false)).unwrap();
    assert!(
        summary
            .warnings
            .iter()
            .any(|w| w.contains("Heights") && w.contains("by case only")),
        "{:?}",
        summary.warnings
    );

    let pack = Pack::open(&out).unwrap();
    let m = pack.manifest();
    let terrain = m.terrain.as_ref().expect("a terrain");
    assert_eq!((terrain.name.as_str(), terrain.grass), ("terrain", true));
    let h = &terrain.height_map;
    assert_eq!((h.width, h.height), (33, 17));
    let expected: Vec<u16> = (0..17)
        .flat_map(|y| (0..33).map(move |x| heights(x, y)))
        .collect();
    assert!(
        pack.height_samples(terrain).unwrap() == expected,
        "height samples unchanged"
    );
    assert_eq!((h.tile_size, h.tiles.len()), (256, 1));
    let material = &m.materials[terrain.material as usize];
    let albedo = &m.textures[material.base_color.expect("the terrain's albedo") as usize];
    assert!(albedo.name.ends_with("albedo.png"), "{}", albedo.name);

    let faces = m.sky.as_ref().and_then(|s| s.skybox).expect("six faces");
    for (face, (name, _)) in faces.iter().zip(FACES) {
        let texture = &m.textures[*face as usize];
        assert!(texture.name.ends_with(name), "{} for {name}", texture.name);
        assert_eq!(
            (texture.width, texture.format),
            (8, TextureFormat::Bc7RgbaUnormSrgb)
        );
    }
    // The terrain's and sky's textures are in the pack, and the ground's layers bake made; the
    // source's normal map is not (the runtime derives normals from the heights).
    assert_eq!(
        m.textures.len(),
        1 + 6 + 2 * formats::pack::GROUND_LAYER_COUNT,
        "albedo, six faces, the ground's albedo and normal layers"
    );
    assert!(
        m.textures.iter().all(|t| !t.name.contains("normalMap")),
        "no normal map"
    );
    assert_eq!(m.ocean, None, "no ocean key, no ocean");
}

/// A scene folder: `scene.json` naming one cube object and `settings/ocean.json` holding `ocean`.
fn ocean_scene(dir: &Path, ocean: &str) -> std::path::PathBuf {
    std::fs::create_dir_all(dir.join("settings")).unwrap();
    std::fs::write(dir.join("settings/ocean.json"), ocean).unwrap();
    std::fs::write(
        dir.join("cube.json"),
        r#"{"name":"Cube","components":{"MeshFilter":{"shape":"cube"}}}"#,
    )
    .unwrap();
    let scene = dir.join("scene.json");
    std::fs::write(
        &scene,
        r#"{"objects":{"Cube":"cube.json"},"ocean":".\\settings\\ocean.json"}"#,
    )
    .unwrap();
    scene
}

#[test]
fn the_ocean_goes_into_the_pack() {
    let dir = tempfile::tempdir().unwrap();
    let input = ocean_scene(
        dir.path(),
        r#"{"name":"sea","spectrum":"jonswap","windSpeed":7,"windDirection":30,"fetch":"100000",
            "depth":60,"choppiness":1.0,"seaLevel":-2.5,"patchSizes":[256,41,7.3],"seed":7}"#,
    );
    let out = dir.path().join("out.pack");
    let summary = bake::bake(&input, &out, &options(false)).unwrap();
    assert!(
        summary
            .warnings
            .iter()
            .any(|w| w.contains("ocean.json")
                && w.contains("`fetch` is a number written as a string")),
        "{:?}",
        summary.warnings
    );
    let pack = Pack::open(&out).unwrap();
    let expected = Ocean {
        name: "sea".into(),
        spectrum: Spectrum::Jonswap {
            fetch_m: 100_000.0,
            gamma: 3.3,
        },
        wind_speed_ms: 7.0,
        wind_direction_deg: 30.0,
        depth_m: 60.0,
        choppiness: 1.0,
        sea_level_m: -2.5,
        patch_sizes_m: vec![256.0, 41.0, 7.3],
        seed: 7,
        ..Ocean::default()
    };
    assert_eq!(pack.manifest().ocean, Some(expected));
    let dump = bake::dump::to_text(&pack, false);
    let line = dump.lines().find(|l| l.contains("ocean[0]")).unwrap();
    assert_eq!(
        line,
        "  ocean[0] absorption_per_m=[0.45 0.065 0.05] choppiness=1.0 depth_m=60.0 fetch_m=100000.0 \
         gamma=3.3 name=\"sea\" patch_sizes_m=[256.0 41.0 7.3] scattering_per_m=[0.0008 0.0025 0.0025] \
         sea_level_m=-2.5 seed=7 spectrum=\"jonswap\" wind_direction_deg=30.0 wind_speed_ms=7.0"
    );
}

/// The original's `"ocean": "true"` on the terrain gives the scene an ocean of the default settings;
/// a scene that names its own ocean file as well takes the file's, with a warning naming both.
#[test]
fn the_terrains_ocean_flag_gives_a_default_ocean_unless_the_scene_has_one() {
    let dir = tempfile::tempdir().unwrap();
    let input = ocean_scene(dir.path(), r#"{"name":"sea","windSpeed":4}"#);
    std::fs::write(
        dir.path().join("terrain.json"),
        r#"{"name":"island","procedural":{"samples":9},"ocean":"true"}"#,
    )
    .unwrap();
    let bake_scene = |scene: &str| {
        std::fs::write(&input, scene).unwrap();
        let out = dir.path().join("out.pack");
        let summary = bake::bake(&input, &out, &options(false)).unwrap();
        let pack = Pack::open(&out).unwrap();
        (
            pack.manifest().ocean.clone(),
            bake::dump::to_text(&pack, false),
            summary.warnings,
        )
    };

    let (ocean, dump, warnings) =
        bake_scene(r#"{"objects":{"Cube":"cube.json"},"terrain":"./terrain.json"}"#);
    assert_eq!(ocean, Some(Ocean::default()));
    assert!(
        dump.contains("ocean[0]") && dump.contains("name=\"ocean\""),
        "{dump}"
    );
    assert!(
        warnings.iter().all(|w| !w.contains("ocean")),
        "{warnings:?}"
    );

    let (ocean, _, warnings) = bake_scene(
        r#"{"objects":{"Cube":"cube.json"},"terrain":"./terrain.json","ocean":"settings/ocean.json"}"#,
    );
    let ocean = ocean.unwrap();
    assert_eq!((ocean.name.as_str(), ocean.wind_speed_ms), ("sea", 4.0));
    assert!(
        warnings.iter().any(|w| w.starts_with(
            "terrain.json: \"ocean\": \"true\" is overridden by the scene's ocean file"
        )),
        "{warnings:?}"
    );

    // No flag, no ocean.
    std::fs::write(
        dir.path().join("terrain.json"),
        r#"{"name":"island","procedural":{"samples":9},"ocean":"false"}"#,
    )
    .unwrap();
    let (ocean, _, _) =
        bake_scene(r#"{"objects":{"Cube":"cube.json"},"terrain":"./terrain.json"}"#);
    assert_eq!(ocean, None);
}

#[test]
fn a_bad_or_missing_ocean_file_fails_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let input = ocean_scene(dir.path(), r#"{"windSpeed":-3,"patchSizes":[10,20]}"#);
    let out = dir.path().join("out.pack");
    let error = bake::bake(&input, &out, &options(false))
        .unwrap_err()
        .to_string();
    for needle in [
        "settings/ocean.json",
        "windSpeed -3 is not within 0 to 60 m/s",
        "patchSizes [10.0, 20.0] are not positive and decreasing",
    ] {
        assert!(error.contains(needle), "{needle} in: {error}");
    }
    assert!(!out.exists(), "nothing written");

    let root = bake::resolve_root(&input, None).unwrap();
    let report = bake::check::check(&input, &root).unwrap().to_string();
    let line = report.lines().find(|l| l.contains("ocean.json")).unwrap();
    assert!(
        line.starts_with("INVALID") && line.contains("windSpeed"),
        "{report}"
    );

    // A missing ocean file is an error like a missing sky file, under --allow-missing too.
    std::fs::remove_file(dir.path().join("settings/ocean.json")).unwrap();
    for allow_missing in [false, true] {
        let error = bake::bake(&input, &out, &options(allow_missing))
            .unwrap_err()
            .to_string();
        assert!(error.contains("ocean.json"), "{error}");
        assert!(!out.exists(), "nothing written");
    }
}

/// A scene folder: `scene.json` naming one cube object and, when `clouds` is given, the clouds file
/// `settings/clouds.json` holding it.
fn clouds_scene(dir: &Path, clouds: Option<&str>) -> std::path::PathBuf {
    std::fs::create_dir_all(dir.join("settings")).unwrap();
    std::fs::write(
        dir.join("cube.json"),
        r#"{"name":"Cube","components":{"MeshFilter":{"shape":"cube"}}}"#,
    )
    .unwrap();
    let scene = dir.join("scene.json");
    let key = match clouds {
        Some(clouds) => {
            std::fs::write(dir.join("settings/clouds.json"), clouds).unwrap();
            r#","clouds":"settings/clouds.json""#
        }
        None => "",
    };
    std::fs::write(
        &scene,
        format!(r#"{{"objects":{{"Cube":"cube.json"}}{key}}}"#),
    )
    .unwrap();
    scene
}

#[test]
fn only_a_scene_with_clouds_gets_their_settings_and_noise() {
    let dir = tempfile::tempdir().unwrap();
    let without = dir.path().join("without.pack");
    bake::bake(&clouds_scene(dir.path(), None), &without, &options(false)).unwrap();
    let input = clouds_scene(
        dir.path(),
        Some(
            r#"{"name":"cumulus","coverage":"0.6","shapeSize":16,"detailSize":8,"weatherSize":32,
                "seed":3}"#,
        ),
    );
    let with = dir.path().join("with.pack");
    let summary = bake::bake(&input, &with, &options(false)).unwrap();
    assert!(
        summary.warnings.iter().any(|w| w.contains("clouds.json")
            && w.contains("`coverage` is a number written as a string")),
        "{:?}",
        summary.warnings
    );
    assert!(summary.stages.iter().any(|(stage, _)| *stage == "clouds"));

    let without = Pack::open(&without).unwrap();
    let plain = without.manifest();
    assert_eq!(plain.clouds, None, "no clouds key, no clouds");
    let pack = Pack::open(&with).unwrap();
    pack.verify_contents().unwrap();
    let m = pack.manifest();
    let layer = m.clouds.as_ref().expect("the scene has clouds");
    let expected = Clouds {
        name: "cumulus".into(),
        coverage: 0.6,
        shape_size: 16,
        detail_size: 8,
        weather_size: 32,
        seed: 3,
        ..Clouds::default()
    };
    assert_eq!(layer.settings, expected);
    // Exactly three more blobs, of the settings' sizes, holding the noise bake makes for them; every
    // other blob is as it was.
    let noise_blobs = [layer.shape, layer.detail, layer.weather];
    assert_eq!(m.blobs.len(), plain.blobs.len() + 3);
    let lengths = noise_blobs.map(|b| m.blobs[b as usize].length);
    assert_eq!(lengths, [16 * 16 * 16, 8 * 8 * 8, 32 * 32 * 2]);
    assert_eq!(lengths, expected.noise_bytes());
    let others: Vec<_> = (0..m.blobs.len() as u32)
        .filter(|b| !noise_blobs.contains(b))
        .map(|b| &m.blobs[b as usize].hash)
        .collect();
    let before: Vec<_> = plain.blobs.iter().map(|b| &b.hash).collect();
    assert_eq!(others, before);
    let total = |m: &formats::pack::Manifest| m.blobs.iter().map(|b| b.length).sum::<u64>();
    assert_eq!(total(m), total(plain) + lengths.iter().sum::<u64>());
    let baked = bake::clouds::bake_noise(&expected);
    let stored = pack.cloud_noise(layer).unwrap();
    assert!(
        stored.shape == baked.shape.as_slice()
            && stored.detail == baked.detail.as_slice()
            && stored.weather == baked.weather.as_slice()
    );

    let dump = bake::dump::to_text(&pack, false);
    let line = dump.lines().find(|l| l.contains("clouds[0]")).unwrap();
    for field in [
        "name=\"cumulus\"",
        "coverage=0.6",
        "seed=3",
        "shape_size=16",
        "shape_texels=\"16x16x16\"",
        "shape_bytes=4096",
        "detail_texels=\"8x8x8\"",
        "detail_bytes=512",
        "weather_texels=\"32x32\"",
        "weather_bytes=2048",
        "weather_hash=",
    ] {
        assert!(line.contains(field), "{field} in {line}");
    }
    assert!(!bake::dump::to_text(&without, false).contains("clouds"));
}

#[test]
fn a_bad_or_missing_clouds_file_fails_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let input = clouds_scene(dir.path(), Some(r#"{"coverage":2,"shapeSize":100}"#));
    let out = dir.path().join("out.pack");
    let error = bake::bake(&input, &out, &options(false))
        .unwrap_err()
        .to_string();
    for needle in [
        "settings/clouds.json",
        "coverage 2 is not within 0 to 1",
        "shapeSize 100 is not a power of two from 4 to 512",
    ] {
        assert!(error.contains(needle), "{needle} in: {error}");
    }
    assert!(!out.exists(), "nothing written");

    let root = bake::resolve_root(&input, None).unwrap();
    let report = bake::check::check(&input, &root).unwrap().to_string();
    let line = report.lines().find(|l| l.contains("clouds.json")).unwrap();
    assert!(
        line.starts_with("INVALID") && line.contains("coverage"),
        "{report}"
    );

    // A missing clouds file is an error like a missing ocean file, under --allow-missing too.
    std::fs::remove_file(dir.path().join("settings/clouds.json")).unwrap();
    for allow_missing in [false, true] {
        let error = bake::bake(&input, &out, &options(allow_missing))
            .unwrap_err()
            .to_string();
        assert!(error.contains("clouds.json"), "{error}");
        assert!(!out.exists(), "nothing written");
    }
    let report = bake::check::check(&input, &root).unwrap().to_string();
    let line = report.lines().find(|l| l.contains("clouds.json")).unwrap();
    assert!(line.starts_with("MISSING"), "{report}");
}

#[test]
fn shapes_packs_bake_noise_only_with_clouds() {
    let dir = tempfile::tempdir().unwrap();
    let cube = bake::shapes::Item::new(
        formats::scene::Shape::Cube,
        glam::Mat4::IDENTITY,
        formats::pack::Material::default(),
    );
    let plain = dir.path().join("plain.pack");
    bake::shapes::write(&plain, std::slice::from_ref(&cube), &[], None).unwrap();
    let clouds = Clouds {
        shape_size: 8,
        detail_size: 4,
        weather_size: 16,
        ..Clouds::default()
    };
    let environment = bake::shapes::Environment {
        ocean: Some(Ocean::default()),
        clouds: Some(clouds.clone()),
        ..bake::shapes::Environment::default()
    };
    let cloudy = dir.path().join("cloudy.pack");
    bake::shapes::write_with(&cloudy, &[cube], &[], &environment).unwrap();
    let plain = Pack::open(&plain).unwrap();
    let cloudy = Pack::open(&cloudy).unwrap();
    cloudy.verify_contents().unwrap();
    assert_eq!(plain.manifest().clouds, None);
    assert_eq!(cloudy.manifest().ocean, Some(Ocean::default()));
    let layer = cloudy.manifest().clouds.as_ref().unwrap();
    assert_eq!(layer.settings, clouds);
    assert_eq!(
        cloudy.manifest().blobs.len(),
        plain.manifest().blobs.len() + 3
    );
    let noise = cloudy.cloud_noise(layer).unwrap();
    assert_eq!(
        (noise.shape.len(), noise.detail.len(), noise.weather.len()),
        (512, 64, 512)
    );

    let bad = bake::shapes::Environment {
        clouds: Some(Clouds {
            detail_size: 3,
            ..clouds
        }),
        ..bake::shapes::Environment::default()
    };
    let error = bake::shapes::write_with(&dir.path().join("bad.pack"), &[], &[], &bad)
        .unwrap_err()
        .to_string();
    assert_eq!(
        error,
        "clouds (clouds): detailSize 3 is not a power of two from 4 to 512"
    );
    assert!(!dir.path().join("bad.pack").exists());
}

/// A scene whose terrain folder is missing and whose skybox lacks its top face.
fn scene_missing_heights_and_top() -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let sky_dir = dir.path().join("skybox");
    std::fs::create_dir_all(&sky_dir).unwrap();
    for (name, rgb) in FACES.iter().filter(|(n, _)| *n != "top.png") {
        save_colour(&sky_dir.join(name), *rgb);
    }
    let input = scene(dir.path(), TERRAIN, SKY);
    (dir, input)
}

#[test]
fn missing_folders_are_errors_or_listed_under_allow_missing() {
    let (dir, input) = scene_missing_heights_and_top();
    let out = dir.path().join("out.pack");
    let error = bake::bake(&input, &out, &options(false))
        .unwrap_err()
        .to_string();
    for needle in [
        "terrain.json",
        "heightMap",
        "Heights",
        "sky.json",
        "\"top\"",
    ] {
        assert!(error.contains(needle), "{needle} in: {error}");
    }
    assert!(!out.exists(), "nothing written");

    let summary = bake::bake(&input, &out, &options(true)).unwrap();
    let listed = summary.missing.join("\n");
    assert!(
        listed.contains("terrain") && listed.contains("skybox") && listed.contains("\"top\""),
        "{listed}"
    );
    let pack = Pack::open(&out).unwrap();
    assert_eq!(pack.manifest().terrain, None);
    assert_eq!(pack.manifest().sky.as_ref().unwrap().skybox, None);
}

#[test]
fn check_follows_the_terrain_and_sky_files() {
    let (_dir, input) = scene_missing_heights_and_top();
    let root = bake::resolve_root(&input, None).unwrap();
    let report = bake::check::check(&input, &root).unwrap();
    let text = report.to_string();
    println!("{text}");
    let line = |path: &str| text.lines().find(|l| l.contains(path)).unwrap_or_default();
    assert!(
        line("Heights/heightMap.png").starts_with("MISSING"),
        "{text}"
    );
    assert!(line("Heights/albedo.png").starts_with("MISSING"), "{text}");
    assert!(
        line("skybox").starts_with("INVALID") && line("skybox").contains("\"top\""),
        "{text}"
    );
    assert!(line("terrain.json").starts_with("ok"), "{text}");
}
