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
    let (lowest, highest) = bake::terrain::PROCEDURAL_RANGE_M;
    let sea = bake::terrain::PROCEDURAL_SEA_LEVEL_M;
    assert!(
        f64::from(root[0]) == lowest && f64::from(root[0]) < sea,
        "a sea: {root:?}"
    );
    assert!(root[1] > 0.0 && f64::from(root[1]) <= highest, "{root:?}");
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

/// Samples along a side of `heightMap.txt`.
const RAW_SIDE: u64 = formats::scene::RAW_HEIGHT_MAP_SIDE as u64;

/// Writes the scene's `heightMap/heightMap.txt`: `bytes` long (a full map is `RAW_SIDE^2 * 4`),
/// zeroes but for `samples` (sample index, value), little-endian f32. Sparse: the zeroes take no disk.
fn raw_height_map(dir: &Path, bytes: u64, samples: &[(u64, f32)]) -> PathBuf {
    use std::io::{Seek, SeekFrom, Write};
    let folder = dir.join("heightMap");
    std::fs::create_dir_all(&folder).unwrap();
    let path = folder.join("heightMap.txt");
    let mut file = std::fs::File::create(&path).unwrap();
    file.set_len(bytes).unwrap();
    for &(index, value) in samples {
        file.seek(SeekFrom::Start(index * 4)).unwrap();
        file.write_all(&value.to_le_bytes()).unwrap();
    }
    path
}

/// The original's final terrain, `heightMap.txt` (8192^2 raw f32), with no placement of ours: the
/// plan places it where the original drew it, a 400 m square centred on the origin (its corner at
/// -200 m), heights `70 * sample - 20` m on the 16-bit grid of [0, 1] as `heightMap.png` would be,
/// and the samples bake reads (`read_height_map`, what the terrain stage calls) keep their heights to
/// half a step; `bake check` lists the .txt. A whole bake of the map takes 28-54 s in the test
/// profile on two cores (10 s in release; the LOD pyramid is most of it), so this checks the plan and
/// the read, and the bake path runs on the bad maps below, which fail before the terrain stage.
#[test]
fn the_originals_raw_height_map_is_placed_where_the_original_drew_it() {
    let dir = tempfile::tempdir().unwrap();
    let (row, column) = (4000, 123);
    let samples = [
        (0, 1.0),
        (row * RAW_SIDE + column, 0.5),
        (RAW_SIDE * RAW_SIDE - 1, 0.25),
    ];
    let raw = raw_height_map(dir.path(), RAW_SIDE * RAW_SIDE * 4, &samples);
    // A heightMap.png beside it is left for the .txt, as the original's loader did.
    height_map(dir.path(), |to| {
        image::GrayImage::from_pixel(4, 4, image::Luma([9]))
            .save(to)
            .unwrap()
    });
    let input = scene(dir.path(), r#"{"name":"island","heightMap":"heightMap"}"#);
    let root = bake::paths::Root::new(dir.path()).unwrap();
    let start = Instant::now();
    let plan = bake::plan::plan_scene(&input, &root, false).unwrap();
    let planned = start.elapsed().as_secs_f64();
    assert!(
        plan.warnings
            .iter()
            .any(|w| w.contains("heightMap/heightMap.png is not baked")),
        "{:?}",
        plan.warnings
    );
    let t = plan.terrain.unwrap();
    assert_eq!(
        t.heights,
        bake::settings::HeightSource::Image(raw.canonicalize().unwrap())
    );
    let scale = t.scale;
    assert_eq!(scale.spacing_m, 400.0 / 8191.0);
    assert_eq!(
        (scale.height_scale_m, scale.height_offset_m),
        (70.0 / 65535.0, -20.0)
    );
    assert_eq!(t.center_m, [0.0; 2]);
    // The pack's corner (bake::write::assemble): the centre less half the map.
    let corner = t.center_m[0] - 8191.0 / 2.0 * f64::from(scale.spacing_m);
    assert!((corner + 200.0).abs() < 1e-4, "{corner}");
    let report = bake::check::check(&input, &root).unwrap();
    assert_eq!(
        report
            .files
            .get("heightMap/heightMap.txt")
            .map(|r| &r.status),
        Some(&bake::check::Status::Ok),
        "{report}"
    );

    let start = Instant::now();
    let read = bake::settings::read_height_map(&raw).unwrap();
    println!(
        "heightMap.txt 8192x8192: planned in {planned:.2} s, read in {:.2} s",
        start.elapsed().as_secs_f64()
    );
    assert_eq!((read.width, read.height), (8192, 8192));
    let metres = |i: u64| {
        f64::from(scale.height_offset_m)
            + f64::from(scale.height_scale_m) * f64::from(read.data[i as usize])
    };
    let half_step = 0.5 * 70.0 / 65535.0 + 1e-5;
    for (i, sample) in samples.into_iter().chain([(1, 0.0)]) {
        let expected = 70.0 * f64::from(sample) - 20.0;
        assert!(
            (metres(i) - expected).abs() <= half_step,
            "sample {i}: {} m, not {expected} m",
            metres(i)
        );
    }
}

/// Sample index and value pairs a `heightMap.txt` is written with.
type Samples<'a> = &'a [(u64, f32)];

/// A `heightMap.txt` of the wrong size or with a non-finite sample is refused, naming the file, the
/// sizes or the sample, and nothing is written.
#[test]
fn a_bad_raw_height_map_is_refused_naming_it() {
    let full = RAW_SIDE * RAW_SIDE * 4;
    let terrain = r#"{"name":"t","heightMap":"heightMap"}"#;
    // (file bytes, samples set, the error).
    let cases: [(u64, Samples, String); 3] = [
        (
            1000,
            &[],
            format!(
                "heightMap/heightMap.txt: 1000 bytes; a raw height map is 8192 x 8192 little-endian f32 samples, {full} bytes (referenced by terrain.json)"
            ),
        ),
        (
            full + 4,
            &[],
            format!("heightMap/heightMap.txt: {} bytes;", full + 4),
        ),
        (
            full,
            &[(3 * RAW_SIDE + 7, f32::NAN)],
            format!(
                "heightMap/heightMap.txt: sample {} (row 3, column 7) is NaN; height samples must be finite (referenced by terrain.json)",
                3 * RAW_SIDE + 7
            ),
        ),
    ];
    for (bytes, samples, expected) in cases {
        let dir = tempfile::tempdir().unwrap();
        raw_height_map(dir.path(), bytes, samples);
        let input = scene(dir.path(), terrain);
        let out = dir.path().join("out.pack");
        let error = bake::bake(&input, &out, &options(1))
            .unwrap_err()
            .to_string();
        assert!(error.contains(&expected), "{error}\nexpected {expected}");
        assert!(!out.exists());
    }
}

/// The raw map's grid widens to a file's samples past the original's [0, 1] (here 2 and -1) instead
/// of clamping them, and the terrain file's `heightScale`, `heightOffset` and `sampleSpacing` count
/// per 1.0 of a raw sample.
#[test]
fn a_raw_height_map_past_the_unit_range_keeps_its_heights() {
    let dir = tempfile::tempdir().unwrap();
    let raw = raw_height_map(dir.path(), RAW_SIDE * RAW_SIDE * 4, &[(5, 2.0), (6, -1.0)]);
    let input = scene(
        dir.path(),
        r#"{"name":"t","heightMap":"heightMap","heightScale":10,"heightOffset":5,"sampleSpacing":2}"#,
    );
    let root = bake::paths::Root::new(dir.path()).unwrap();
    let plan = bake::plan::plan_scene(&input, &root, false).unwrap();
    let scale = plan.terrain.unwrap().scale;
    // 10 m per unit over [-1, 2], from 5 - 10 m.
    assert_eq!(scale.spacing_m, 2.0);
    assert_eq!(scale.height_offset_m, -5.0);
    assert!((scale.height_scale_m - 30.0 / 65535.0).abs() < 1e-9);
    let samples = bake::settings::read_height_map(&raw).unwrap();
    let metres =
        |i: usize| scale.height_offset_m + scale.height_scale_m * f32::from(samples.data[i]);
    let half_step = 0.5 * scale.height_scale_m + 1e-4;
    for (i, expected) in [(5, 25.0), (6, -5.0), (7, 5.0)] {
        assert!(
            (metres(i) - expected).abs() <= half_step,
            "{i}: {} m",
            metres(i)
        );
    }
}
