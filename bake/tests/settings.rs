//! The scene's terrain and sky files (the original's `settings/terrain.json` and `settings/sky.json`)
//! go into the pack: the height samples unchanged (the real Puget Sound map is in `terrain.rs`), the
//! material's textures (not the source's normal map: normals come from the heights), the grass flag, and the six skybox faces in cube order; missing folders are
//! errors naming the file, or, under `--allow-missing`, left out and listed. The ocean file's settings go
//! into the manifest as written; a bad one is an error naming the file and the key.

use std::path::Path;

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
    // The terrain's and sky's textures are in the pack; the source's normal map is not (the runtime
    // derives normals from the heights).
    assert_eq!(m.textures.len(), 1 + 6, "albedo, six faces");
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
