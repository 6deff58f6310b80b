//! Terrain baking end to end, read back through the validating reader: the Puget Sound height map keeps
//! its known range (the acceptance check of the terrain issue), the procedural recipe bakes the same
//! bytes every time, and bad terrain settings or height maps are clear errors naming the file, with
//! nothing written.

use std::path::{Path, PathBuf};
use std::time::Instant;

use formats::pack::Pack;

fn options(threads: usize) -> bake::BakeOptions {
    bake::BakeOptions {
        quality: bake::Quality::Fast,
        threads: Some(threads),
        ..bake::BakeOptions::default()
    }
}

/// A scene folder holding only `terrain.json` with `terrain` as its text.
fn scene(dir: &Path, terrain: &str) -> PathBuf {
    std::fs::write(dir.join("terrain.json"), terrain).unwrap();
    let scene = dir.join("scene.json");
    std::fs::write(&scene, r#"{"objects":{},"terrain":"./terrain.json"}"#).unwrap();
    scene
}

/// Puts `image` in the scene's `heightMap` folder as `heightMap.png`.
fn height_map(dir: &Path, write: impl FnOnce(&Path)) {
    let folder = dir.join("heightMap");
    std::fs::create_dir_all(&folder).unwrap();
    write(&folder.join("heightMap.png"));
}

#[test]
fn puget_sound_bakes_with_its_known_range() {
    let dir = tempfile::tempdir().unwrap();
    let puget = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/testdata/terrain/Tutorials/Tutorial08_Tessellation/assets/ps_height_1k.png"
    );
    height_map(dir.path(), |to| {
        std::fs::copy(puget, to).unwrap();
    });
    let input = scene(
        dir.path(),
        r#"{"name":"puget","heightMap":"heightMap","heightScale":0.1,"sampleSpacing":160}"#,
    );
    let out = dir.path().join("out.pack");
    let start = Instant::now();
    let summary = bake::bake(&input, &out, &options(0)).unwrap();
    println!(
        "Puget Sound 1025x1025 baked in {:.2} s ({summary})",
        start.elapsed().as_secs_f64()
    );

    let pack = Pack::open(&out).unwrap();
    pack.verify_contents().unwrap();
    let t = pack.manifest().terrain.as_ref().unwrap();
    let h = &t.height_map;
    assert_eq!(
        (h.width, h.height, h.tile_size, h.tiles.len()),
        (1025, 1025, 256, 25)
    );
    assert_eq!(
        (t.spacing_m, t.height_scale_m, t.height_offset_m),
        (160.0, 0.1, 0.0)
    );
    // Centred on the origin: 1024 intervals of 160 m.
    assert_eq!(t.origin_m, [-81920.0, -81920.0]);
    let grid: Vec<(u32, u32)> = t
        .lod
        .levels
        .iter()
        .map(|l| (l.nodes_x, l.nodes_z))
        .collect();
    assert_eq!(t.lod.patch_quads, 16);
    assert_eq!(
        grid,
        [(64, 64), (32, 32), (16, 16), (8, 8), (4, 4), (2, 2), (1, 1)]
    );

    // 0.1 m per unit: sea level and Mount Rainier's 4379.8 m, in the samples and in the root node.
    let samples = pack.height_samples(t).unwrap();
    let (min, max) = (samples.iter().min(), samples.iter().max());
    assert_eq!((min, max), (Some(&0), Some(&43798)));
    let root = pack.lod_nodes(t.lod.levels.last().unwrap()).unwrap()[0];
    assert_eq!(root[0], 0.0);
    assert!((root[1] - 4379.8).abs() <= 0.05, "highest {} m", root[1]);
    assert!(root[2] > 0.0 && root[3] == 0.0, "{root:?}");
    // The finest level draws every sample; every coarser one errs, and never less than below it.
    let level_error = |l: usize| {
        let nodes = pack.lod_nodes(&t.lod.levels[l]).unwrap();
        nodes.iter().map(|n| n[2]).fold(0.0f32, f32::max)
    };
    assert_eq!(level_error(0), 0.0);
    for l in 1..grid.len() {
        assert!(level_error(l) >= level_error(l - 1), "level {l}");
    }

    let dump = bake::dump::to_text(&pack, false);
    let line = dump.lines().find(|l| l.contains("terrain[0]")).unwrap();
    println!("{line}");
    for needle in [
        "height_map=\"1025x1025\"",
        "height_range_m=[0 4379.8003]",
        "height_scale_m=0.1",
        "levels=[\"64x64\" \"32x32\" \"16x16\" \"8x8\" \"4x4\" \"2x2\" \"1x1\"]",
        "origin_m=[-81920.0 -81920.0]",
        "spacing_m=160",
        "tiles=25",
    ] {
        assert!(line.contains(needle), "{needle} in {line}");
    }
}

#[test]
fn the_procedural_terrain_bakes_the_same_bytes_on_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let input = scene(
        dir.path(),
        r#"{"name":"demo","procedural":{"seed":3,"samples":257},"sampleSpacing":40,"center":[500,-250]}"#,
    );
    let (one, two) = (dir.path().join("one.pack"), dir.path().join("two.pack"));
    bake::bake(&input, &one, &options(1)).unwrap();
    bake::bake(&input, &two, &options(2)).unwrap();
    assert!(std::fs::read(&one).unwrap() == std::fs::read(&two).unwrap());

    let pack = Pack::open(&one).unwrap();
    pack.verify_contents().unwrap();
    let t = pack.manifest().terrain.as_ref().unwrap();
    assert_eq!((t.height_map.width, t.height_map.height), (257, 257));
    assert_eq!((t.height_scale_m, t.height_offset_m), (1.0 / 64.0, -64.0));
    assert_eq!(t.origin_m, [500.0 - 128.0 * 40.0, -250.0 - 128.0 * 40.0]);
    let root = pack.lod_nodes(t.lod.levels.last().unwrap()).unwrap()[0];
    assert!(root[0] >= -40.0 && root[0] < 0.0, "a sea: {root:?}");
    assert!(root[1] > 0.0 && root[1] <= 600.0, "{root:?}");
    // The centre sample stands on the pad at exactly 0 m: 64 * 64 units above -64 m.
    let samples = pack.height_samples(t).unwrap();
    assert_eq!(samples[128 * 257 + 128], 4096);
}

#[test]
fn a_2049_sample_procedural_map_bakes_quickly() {
    let dir = tempfile::tempdir().unwrap();
    let input = scene(
        dir.path(),
        r#"{"name":"demo","procedural":{},"sampleSpacing":5}"#,
    );
    let out = dir.path().join("out.pack");
    let start = Instant::now();
    let summary = bake::bake(&input, &out, &options(0)).unwrap();
    let seconds = start.elapsed().as_secs_f64();
    println!("procedural 2049x2049 baked in {seconds:.2} s ({summary})");
    let t = Pack::open(&out)
        .unwrap()
        .manifest()
        .terrain
        .clone()
        .unwrap();
    assert_eq!((t.height_map.width, t.lod.levels.len()), (2049, 8));
}

/// Writes a height map image to the path given.
type WriteImage<'a> = Option<&'a dyn Fn(&Path)>;

/// Bakes `terrain` (with a height map `image` writes, if any) and returns the error, checking that
/// nothing was written.
fn bake_error(terrain: &str, image: WriteImage) -> String {
    let dir = tempfile::tempdir().unwrap();
    if let Some(image) = image {
        height_map(dir.path(), image);
    }
    let input = scene(dir.path(), terrain);
    let out = dir.path().join("out.pack");
    let error = bake::bake(&input, &out, &options(1))
        .unwrap_err()
        .to_string();
    assert!(!out.exists(), "nothing written for {terrain}");
    error
}

#[test]
fn bad_terrain_input_is_a_clear_error_naming_the_file() {
    let rgb = |path: &Path| {
        image::RgbImage::from_pixel(8, 8, image::Rgb([10, 20, 30]))
            .save(path)
            .unwrap()
    };
    let tiny = |path: &Path| {
        image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_pixel(1, 1, image::Luma([7]))
            .save(path)
            .unwrap()
    };
    let grey = |path: &Path| {
        image::GrayImage::from_pixel(4, 4, image::Luma([9]))
            .save(path)
            .unwrap()
    };
    let image_terrain = r#"{"name":"t","heightMap":"heightMap"}"#;
    let cases: [(&str, WriteImage, &str); 7] = [
        (
            image_terrain,
            Some(&rgb),
            "heightMap/heightMap.png: a Rgb8 height map; grey (8 or 16 bits) is expected (referenced by terrain.json)",
        ),
        (
            image_terrain,
            Some(&tiny),
            "heightMap/heightMap.png: a 1x1 height map; at least 2x2 samples are needed (referenced by terrain.json)",
        ),
        (
            r#"{"name":"t","heightMap":"heightMap","sampleSpacing":0}"#,
            Some(&grey),
            "terrain.json: `sampleSpacing` is 0; it must be > 0",
        ),
        (
            r#"{"name":"t","heightMap":"heightMap","sampleSpacing":-5}"#,
            Some(&grey),
            "terrain.json: `sampleSpacing` is -5; it must be > 0",
        ),
        (
            r#"{"name":"t","heightMap":"heightMap","sampleSpacing":"wide"}"#,
            Some(&grey),
            "terrain.json: `sampleSpacing` must be a number, found the string \"wide\"",
        ),
        (
            r#"{"name":"t","procedural":{"samples":1000}}"#,
            None,
            "terrain.json: `procedural.samples` is 1000; it must be a power of two plus one",
        ),
        (
            r#"{"name":"t","procedural":{},"heightOffset":0}"#,
            None,
            "terrain.json: `heightOffset` is 0, but a `procedural` height map is stored with heightOffset -64",
        ),
    ];
    for (terrain, image, expected) in cases {
        let error = bake_error(terrain, image);
        assert!(error.contains(expected), "{terrain}: {error}");
    }
}

#[test]
fn the_cli_exits_non_zero_on_a_bad_terrain() {
    let dir = tempfile::tempdir().unwrap();
    let input = scene(dir.path(), r#"{"name":"t","procedural":{"samples":2048}}"#);
    let out = dir.path().join("out.pack");
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_bake"))
        .arg(&input)
        .arg("-o")
        .arg(&out)
        .arg("--no-cache")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    let last = stderr.lines().last().unwrap_or_default();
    assert!(
        last.starts_with("error: ")
            && last.contains("terrain.json")
            && last.contains("procedural.samples"),
        "{stderr}"
    );
    assert!(!out.exists());
}
