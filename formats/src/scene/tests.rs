use super::*;

const OBJECTS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../shared/testdata/seed-scene/asset/objects"
);
const ROOT: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../shared/testdata/seed-scene"
);

fn read(rel: &str) -> (Vec<u8>, PathBuf) {
    let path = Path::new(OBJECTS).join(rel);
    (std::fs::read(&path).unwrap(), path)
}

fn object(rel: &str) -> (ObjectFile, Vec<Warning>) {
    let (bytes, path) = read(rel);
    parse_object(&bytes, &path).unwrap()
}

fn inline(json: &str) -> Result<(ObjectFile, Vec<Warning>)> {
    parse_object(json.as_bytes(), Path::new("asset/objects/inline.json"))
}

fn err(json: &str) -> String {
    inline(json).unwrap_err().to_string()
}

fn json_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            json_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "json") {
            out.push(path);
        }
    }
}

#[test]
fn every_seed_file_parses() {
    let mut files = Vec::new();
    json_files(Path::new(OBJECTS), &mut files);
    let mut parsed = 0;
    for path in &files {
        let bytes = std::fs::read(path).unwrap();
        let name = path.file_name().unwrap().to_str().unwrap();
        let warnings = match name {
            "test.json" => {
                let e = parse_object(&bytes, path).unwrap_err();
                assert!(e.to_string().contains("empty"), "{e}");
                assert!(e.to_string().contains("test.json"), "{e}");
                continue;
            }
            "terrain.json" => parse_terrain(&bytes, path).map(|r| r.1),
            "sky.json" => parse_sky(&bytes, path).map(|r| r.1),
            _ if name.starts_with("scene") => parse_scene(&bytes, path).map(|r| r.1),
            _ => parse_object(&bytes, path).map(|(o, w)| {
                assert!(o.mesh.is_some(), "{}: no mesh", path.display());
                w
            }),
        }
        .unwrap_or_else(|e| panic!("{e}"));
        // The only things the real data carries that we ignore are the extra material keys.
        for w in warnings {
            let m = &w.message;
            assert!(
                m.contains("texture slot") || m.contains(".float\"") || m.contains(".vec3\""),
                "{w}"
            );
        }
        parsed += 1;
    }
    assert_eq!(parsed + 1, files.len());
    assert!(parsed > 200, "only {parsed} files found");
}

#[test]
fn scene_lists_objects_in_file_order() {
    // Counted with python3 (json.load(...)['objects']): scene.json 39, scene_.json 168, scene__.json 42.
    for (name, count) in [
        ("scene.json", 39),
        ("scene_.json", 168),
        ("scene__.json", 42),
    ] {
        let (bytes, path) = read(name);
        let (scene, warnings) = parse_scene(&bytes, &path).unwrap();
        assert_eq!(scene.objects.len(), count, "{name}");
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(
            scene.main_camera.as_deref(),
            Some("./asset/objects/main_camera.json")
        );
        assert_eq!(
            (scene.terrain.as_deref(), scene.sky.as_deref()),
            (None, None)
        );
        for (_, raw) in &scene.objects {
            let file = Path::new(ROOT).join(normalize_path(raw));
            assert!(file.is_file(), "{name}: {raw} -> {}", file.display());
        }
    }
    let (bytes, path) = read("scene.json");
    let scene = parse_scene(&bytes, &path).unwrap().0;
    let first = (
        "Bed".to_owned(),
        ".\\asset\\objects\\settings\\Bed.json".to_owned(),
    );
    assert_eq!(
        scene.objects[..2],
        [
            first,
            (
                "BedHead".into(),
                ".\\asset\\objects\\settings\\BedHead.json".into()
            )
        ]
    );
}

#[test]
fn lights_of_each_kind() {
    let (point, _) = object("lights/PointLight (3).json");
    assert_eq!(
        point.point_light,
        Some(PointLight {
            color: [1.0, 1.0, 1.0],
            cast_shadows: None,
        })
    );
    assert_eq!(point.transform.position, [-4.922, 1.8, 4.45]);
    assert_eq!(point.mesh, Some(MeshSource::Shape(Shape::Point)));
    assert!(!point.is_deferred);

    let (spot, _) = object("lights/SpotLight (3).json");
    let expected = SpotLight {
        color: [1.0; 3],
        direction: [0.0, -1.0, 2.497435e-5],
        cut_off: Some(9.0),
        outer_cut_off: Some(90.0),
        cast_shadows: None,
    };
    assert_eq!(spot.spot_light, Some(expected));

    let (sun, _) = object("lights/DirectionLight.json");
    let light = sun.direction_light.unwrap();
    assert_eq!(light.color, [1.0, 0.9870283, 0.9481132]);
    // Only x and z: clippy takes the y (-0.7071067) for a misspelt FRAC_1_SQRT_2.
    assert_eq!(
        [light.direction[0], light.direction[2]],
        [-0.2418446, -0.6644631]
    );
    assert_eq!(sun.transform.scale, [0.01; 3]);

    // light.json holds both a point and a directional light and a renderer without material.
    let (both, warnings) = object("settings/light.json");
    assert!(both.point_light.is_some() && warnings.is_empty());
    assert_eq!(both.direction_light.unwrap().direction, [-1.0; 3]);
    let renderer = both.renderer.unwrap();
    assert!(renderer.textures.is_empty());
    assert_eq!(renderer.shader.as_deref(), Some("light"));
}

#[test]
fn materials_and_models() {
    let (bed, _) = object("settings/Bed.json");
    assert_eq!(
        bed.mesh,
        Some(MeshSource::Model(".\\asset\\model\\meshes\\Bed.FBX".into()))
    );
    let albedo = &bed.renderer.as_ref().unwrap().textures[&TextureSlot::Albedo];
    assert_eq!(
        normalize_path(albedo),
        "asset/model/textures/Bed_AlbedoTransparency.png"
    );
    assert!(bed.is_deferred);

    let (tiny, _) = object("settings/ 1.json");
    assert_eq!(tiny.name, " 1");
    assert_eq!(tiny.transform.position[1], -6.053341e-15);

    let (sss, warnings) = object("settings/sphere.json");
    let renderer = sss.renderer.unwrap();
    assert!(renderer.has_subsurface);
    assert_eq!(renderer.textures.len(), 5);
    let messages: Vec<_> = warnings.iter().map(|w| w.message.as_str()).collect();
    assert_eq!(
        messages,
        [
            "unknown key \"components.MeshRenderer.material.float\" ignored",
            "unknown key \"components.MeshRenderer.material.vec3\" ignored"
        ]
    );

    let (_, warnings) = object("backpack.json");
    assert_eq!(warnings.len(), 1);
    assert_eq!(
        warnings[0].message,
        "unknown texture slot \"material.clearCoatRoughness\" ignored"
    );
    assert!(
        warnings[0]
            .to_string()
            .starts_with(&format!("{}: ", warnings[0].file.display()))
    );
}

#[test]
fn terrain_and_sky() {
    let (bytes, path) = read("settings/terrain.json");
    let (terrain, warnings) = parse_terrain(&bytes, &path).unwrap();
    assert!(terrain.grass && warnings.is_empty());
    assert_eq!(
        terrain.height_map.as_deref(),
        Some("./asset/heightmap/mountain/")
    );
    assert_eq!(
        terrain.material.keys().copied().collect::<Vec<_>>(),
        TextureSlot::ALL
    );
    assert_eq!(
        terrain.material[&TextureSlot::Metallic],
        "./asset/heightmap/mountain/metallic.jpg"
    );

    let (bytes, path) = read("settings/sky.json");
    let (sky, _) = parse_sky(&bytes, &path).unwrap();
    assert_eq!(
        normalize_path(sky.skybox.as_deref().unwrap()),
        "asset/skybox"
    );

    let (t, _) = parse_terrain(br#"{"name":"t","grass":"FALSE"}"#, &path).unwrap();
    assert!(!t.grass && t.material.is_empty());
}

/// The original's `"ocean": "true"` on the terrain, a string like its `grass`; a real boolean reads
/// too, absent is no ocean, and anything else is an error naming the key.
#[test]
fn the_terrains_ocean_flag() {
    let path = Path::new("settings/terrain.json");
    let ocean = |json: &str| parse_terrain(json.as_bytes(), path).map(|(t, w)| (t.ocean, w));
    let (on, warnings) = ocean(r#"{"name":"t","heightMap":"h","ocean":"true"}"#).unwrap();
    assert!(on && warnings.is_empty(), "{warnings:?}");
    assert!(ocean(r#"{"name":"t","ocean":true}"#).unwrap().0);
    assert!(!ocean(r#"{"name":"t","ocean":"false"}"#).unwrap().0);
    assert!(!ocean(r#"{"name":"t"}"#).unwrap().0);
    let error = ocean(r#"{"name":"t","ocean":"deep"}"#)
        .unwrap_err()
        .to_string();
    assert!(
        error.starts_with("settings/terrain.json: `ocean`"),
        "{error}"
    );
}

#[test]
fn terrain_settings_and_their_defaults() {
    let path = Path::new("asset/terrain.json");
    let parse = |json: &str| parse_terrain(json.as_bytes(), path).map(|(t, _)| t);
    // Left out, the height map's kind decides (bake: heightMap.png or heightMap.txt).
    let t = parse(r#"{"name":"t","heightMap":"h"}"#).unwrap();
    assert_eq!(
        (t.sample_spacing_m, t.height_scale_m, t.height_offset_m),
        (None, None, None)
    );
    assert_eq!((t.center_m, t.procedural), ([0.0; 2], None));
    assert_eq!(RAW_SAMPLE_SPACING_M, 400.0 / 8191.0);
    assert_eq!((RAW_HEIGHT_SCALE_M, RAW_HEIGHT_OFFSET_M), (70.0, -20.0));
    let t = parse(
        r#"{"name":"t","heightMap":"h","sampleSpacing":160,"heightScale":0.1,
            "heightOffset":-12.5,"center":[1e7,-250.25]}"#,
    )
    .unwrap();
    assert_eq!(
        (t.sample_spacing_m, t.height_scale_m, t.height_offset_m),
        (Some(160.0), Some(0.1), Some(-12.5))
    );
    assert_eq!(t.center_m, [1e7, -250.25]);
    assert_eq!((t.sand_top_m, t.snow_line_m), (None, None));
    let t = parse(r#"{"name":"t","sandTop":-16,"snowLine":"620"}"#).unwrap();
    assert_eq!((t.sand_top_m, t.snow_line_m), (Some(-16.0), Some(620.0)));

    let t = parse(r#"{"name":"t","procedural":{}}"#).unwrap();
    assert_eq!(t.procedural, Some(ProceduralTerrain::default()));
    assert_eq!((t.height_scale_m, t.height_offset_m), (None, None));
    let t =
        parse(r#"{"name":"t","procedural":{"seed":7,"samples":129},"heightOffset":-64}"#).unwrap();
    assert_eq!(t.height_offset_m, Some(PROCEDURAL_HEIGHT_OFFSET_M));
    assert_eq!(
        t.procedural,
        Some(ProceduralTerrain {
            seed: 7,
            samples: 129
        })
    );

    for (json, expected) in [
        (
            r#"{"name":"t","sampleSpacing":0}"#,
            "asset/terrain.json: `sampleSpacing` is 0; it must be > 0",
        ),
        (
            r#"{"name":"t","sampleSpacing":-2}"#,
            "asset/terrain.json: `sampleSpacing` is -2; it must be > 0",
        ),
        (
            r#"{"name":"t","sampleSpacing":"wide"}"#,
            "asset/terrain.json: `sampleSpacing` must be a number, found the string \"wide\"",
        ),
        (
            r#"{"name":"t","heightScale":0}"#,
            "asset/terrain.json: `heightScale` is 0; it must be > 0",
        ),
        (
            r#"{"name":"t","sandTop":5,"snowLine":5}"#,
            "asset/terrain.json: `snowLine` is 5; it must lie above `sandTop` (5)",
        ),
        (
            r#"{"name":"t","center":[0]}"#,
            "asset/terrain.json: `center` must be an array of 2 numbers, found an array of 1 items",
        ),
        (
            r#"{"name":"t","procedural":{"samples":2048}}"#,
            "asset/terrain.json: `procedural.samples` is 2048; it must be a power of two plus one (e.g. 1025, 2049) in [3, 8193]",
        ),
        (
            r#"{"name":"t","procedural":{"samples":16385}}"#,
            "`procedural.samples` is 16385",
        ),
        (
            r#"{"name":"t","procedural":{"seed":-1}}"#,
            "`procedural.seed` is -1; it must be a whole number in [0, 4294967295]",
        ),
        (
            r#"{"name":"t","procedural":{},"heightMap":"h"}"#,
            "`procedural` and `heightMap` are both given",
        ),
        (
            r#"{"name":"t","procedural":{},"heightScale":0.1}"#,
            "`heightScale` is 0.1, but a `procedural` height map is stored with heightScale 0.015625",
        ),
    ] {
        let error = parse(json).unwrap_err().to_string();
        assert!(error.contains(expected), "{json}: {error}");
    }
}

#[test]
fn our_optional_fields() {
    let path = Path::new("x.json");
    let (sky, _) = parse_sky(br#"{"name":"s"}"#, path).unwrap();
    assert_eq!(sky.sun, None, "the original's files have no sun");
    let (sky, warnings) = parse_sky(
        br#"{"name":"s","sun":{"elevation":20,"azimuth":"90"},
             "time":{"hour":9,"dayOfYear":100,"latitude":40}}"#,
        path,
    )
    .unwrap();
    let sun = sky.sun.unwrap().angles();
    assert_eq!((sun.elevation_deg, sun.azimuth_deg), (20.0, 90.0));
    assert!(
        warnings
            .iter()
            .any(|w| w.message.contains("`time` is ignored"))
    );
    let (sky, _) = parse_sky(
        br#"{"name":"s","time":{"hour":9,"dayOfYear":100,"latitude":40}}"#,
        path,
    )
    .unwrap();
    let morning = sky.sun.unwrap().angles();
    assert!(
        morning.elevation_deg > 20.0 && morning.azimuth_deg > 180.0,
        "a spring morning sun in the south-east: {morning:?}"
    );
    let error = parse_sky(
        br#"{"name":"s","time":{"hour":30,"dayOfYear":1,"latitude":0}}"#,
        path,
    )
    .unwrap_err()
    .to_string();
    assert!(
        error.contains("x.json") && error.contains("hour 30"),
        "{error}"
    );

    let camera = |json: &str| parse_object(json.as_bytes(), path).map(|(o, _)| o.camera);
    assert_eq!(
        camera(r#"{"name":"c","components":{"Camera":{}}}"#).unwrap(),
        Some(CameraComponent {
            field_of_view: DEFAULT_FIELD_OF_VIEW,
            sun: None,
            exposure_ev100: None,
        })
    );
    assert_eq!(
        camera(r#"{"name":"c","components":{"Camera":{"fieldOfView":35}}}"#)
            .unwrap()
            .unwrap()
            .field_of_view,
        35.0
    );
    let error = camera(r#"{"name":"c","components":{"Camera":{"fieldOfView":0}}}"#)
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("fieldOfView") && error.contains("outside"),
        "{error}"
    );
}

/// A Camera component reads `sun` and `time` as the sky file does: the same keys and ranges, `sun`
/// winning over `time` with a warning, and an error naming the file and the component's key.
#[test]
fn cameras_with_their_own_time_of_day() {
    let camera = |component: &str| {
        let json = format!(r#"{{"name":"c","components":{{"Camera":{component}}}}}"#);
        inline(&json).map(|(o, warnings)| (o.camera.unwrap(), warnings))
    };
    let (dusk, warnings) =
        camera(r#"{"fieldOfView":40,"time":{"hour":20.5,"dayOfYear":172,"latitude":47.6}}"#)
            .unwrap();
    let time = crate::time_of_day::SkyTime {
        hour: 20.5,
        day_of_year: 172.0,
        latitude_deg: 47.6,
    };
    assert_eq!(
        dusk,
        CameraComponent {
            field_of_view: 40.0,
            sun: Some(crate::time_of_day::SunSetting::Time(time)),
            exposure_ev100: None,
        }
    );
    assert!(warnings.is_empty(), "{warnings:?}");
    let sun = dusk.sun.unwrap().angles();
    assert!(
        sun.elevation_deg.abs() < 5.0 && sun.azimuth_deg < 180.0,
        "a summer sunset in the north-west: {sun:?}"
    );

    let (night, _) = camera(r#"{"exposure":-4}"#).unwrap();
    assert_eq!((night.sun, night.exposure_ev100), (None, Some(-4.0)));

    let (angles, _) = camera(r#"{"sun":{"elevation":-10,"azimuth":"45"}}"#).unwrap();
    assert_eq!(angles.field_of_view, DEFAULT_FIELD_OF_VIEW);
    assert_eq!(
        angles.sun,
        Some(crate::time_of_day::SunSetting::Angles {
            elevation_deg: -10.0,
            azimuth_deg: 45.0,
        })
    );

    let (both, warnings) = camera(
        r#"{"sun":{"elevation":30,"azimuth":200},
            "time":{"hour":9,"dayOfYear":100,"latitude":40}}"#,
    )
    .unwrap();
    assert_eq!(both.sun.unwrap().time(), None, "`sun` wins");
    let both_warning = "both `components.Camera.sun` and `components.Camera.time` are given; \
                        `components.Camera.time` is ignored";
    assert!(
        warnings.iter().any(|w| w.message == both_warning),
        "{warnings:?}"
    );

    for (component, key, problem) in [
        (
            r#"{"time":{"hour":25,"dayOfYear":1,"latitude":0}}"#,
            "components.Camera.time",
            "hour 25 is outside [0, 24]",
        ),
        (
            r#"{"time":{"hour":12,"dayOfYear":1,"latitude":-91}}"#,
            "components.Camera.time",
            "latitude -91 is outside [-90, 90]",
        ),
        (
            r#"{"sun":{"elevation":95,"azimuth":0}}"#,
            "components.Camera.sun",
            "elevation 95 is outside [-90, 90]",
        ),
        (
            r#"{"exposure":30}"#,
            "components.Camera.exposure",
            "EV100 30 is outside [-6, 24]",
        ),
    ] {
        let error = camera(component).unwrap_err().to_string();
        assert_eq!(
            error,
            format!("asset/objects/inline.json: `{key}` {problem}"),
            "{component}"
        );
    }
    let error = camera(r#"{"time":{"hour":12,"latitude":0}}"#)
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("inline.json") && error.contains("components.Camera.time.dayOfYear"),
        "{error}"
    );
}

fn ocean(json: &str) -> Result<(Ocean, Vec<Warning>)> {
    parse_ocean(json.as_bytes(), Path::new("settings/ocean.json"))
}

#[test]
fn ocean_file_with_every_key() {
    let (o, warnings) = ocean(
        r#"{"name":"sea","spectrum":"JONSWAP","windSpeed":7,"windDirection":-45.5,
            "fetch":50000,"gamma":2,"depth":60,"choppiness":0.5,"seaLevel":-2.5,
            "patchSizes":[256,41,7.3],"seed":7,"absorption":[0.5,0.1,0.05],
            "scattering":[0.001,0.002,0.003]}"#,
    )
    .unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(
        o,
        Ocean {
            name: "sea".into(),
            spectrum: Spectrum::Jonswap {
                fetch_m: 50_000.0,
                gamma: 2.0
            },
            wind_speed_ms: 7.0,
            wind_direction_deg: -45.5,
            depth_m: 60.0,
            choppiness: 0.5,
            sea_level_m: -2.5,
            patch_sizes_m: vec![256.0, 41.0, 7.3],
            seed: 7,
            absorption_per_m: [0.5, 0.1, 0.05],
            scattering_per_m: [0.001, 0.002, 0.003],
        }
    );
    let (o, _) = ocean(r#"{"spectrum":"phillips","amplitude":2e-3}"#).unwrap();
    assert_eq!(o.spectrum, Spectrum::Phillips { amplitude: 2e-3 });
    let (o, _) = ocean(r#"{"spectrum":"pierson-moskowitz","seed":9007199254740992}"#).unwrap();
    assert_eq!((o.spectrum, o.seed), (Spectrum::PiersonMoskowitz, 1 << 53));
}

#[test]
fn ocean_defaults_and_quirks() {
    let (o, warnings) = ocean("{}").unwrap();
    assert_eq!(o, Ocean::default());
    assert!(warnings.is_empty());
    let (o, _) = ocean(r#"{"spectrum":"phillips"}"#).unwrap();
    assert_eq!(
        o.spectrum,
        Spectrum::Phillips {
            amplitude: DEFAULT_PHILLIPS_AMPLITUDE
        }
    );
    // A C#-style float, a parameter of another spectrum and an unknown key are warnings.
    let (o, warnings) = ocean(
        r#"{"windSpeed":"7,5","spectrum":"pierson-moskowitz","fetch":1000,"amplitude":1,"swell":3}"#,
    )
    .unwrap();
    assert_eq!(o.wind_speed_ms, 7.5);
    let messages: Vec<_> = warnings.iter().map(|w| w.to_string()).collect();
    assert_eq!(
        messages,
        [
            "settings/ocean.json: `fetch` is ignored: the spectrum is pierson-moskowitz",
            "settings/ocean.json: `amplitude` is ignored: the spectrum is pierson-moskowitz",
            "settings/ocean.json: `windSpeed` is a number written as a string (\"7,5\")",
            "settings/ocean.json: unknown key \"swell\" ignored",
        ]
    );
    let (_, warnings) = ocean(r#"{"spectrum":"phillips","gamma":3}"#).unwrap();
    assert_eq!(
        warnings[0].message,
        "`gamma` is ignored: the spectrum is phillips"
    );
}

#[test]
fn bad_ocean_values_name_file_and_key() {
    for (json, expected) in [
        (
            r#"{"windSpeed":-3}"#,
            "settings/ocean.json: windSpeed -3 is not within 0 to 60 m/s",
        ),
        (
            r#"{"patchSizes":[10,20]}"#,
            "settings/ocean.json: patchSizes [10.0, 20.0] are not positive and decreasing",
        ),
        (
            r#"{"patchSizes":[]}"#,
            "settings/ocean.json: patchSizes has 0 entries, not 1 to 4",
        ),
        (
            r#"{"depth":0,"choppiness":5}"#,
            "settings/ocean.json: depth 0 is not a positive number; choppiness 5 is not within 0 to 4",
        ),
        (
            r#"{"gamma":0.5}"#,
            "settings/ocean.json: gamma 0.5 is not within 1 to 10",
        ),
        (
            r#"{"spectrum":"phillips","amplitude":-1}"#,
            "settings/ocean.json: amplitude -1 is not a number >= 0",
        ),
        (
            r#"{"scattering":[0,-1,0]}"#,
            "settings/ocean.json: scattering [0.0, -1.0, 0.0] is not three numbers >= 0",
        ),
        (
            r#"{"windSpeed":"fast"}"#,
            "settings/ocean.json: `windSpeed` must be a number, found the string \"fast\"",
        ),
        (
            r#"{"patchSizes":256}"#,
            "settings/ocean.json: `patchSizes` must be an array of numbers, found a number",
        ),
        (
            r#"{"patchSizes":[256,"x"]}"#,
            "settings/ocean.json: `patchSizes[1]` must be a number, found the string \"x\"",
        ),
        (
            r#"{"absorption":[1,1]}"#,
            "settings/ocean.json: `absorption` must be an array of 3 numbers, found an array of 2 items",
        ),
        (
            r#"{"seed":1.5}"#,
            "settings/ocean.json: `seed` is 1.5; it must be a whole number in [0, 2^53]",
        ),
        (
            r#"{"seed":-1}"#,
            "settings/ocean.json: `seed` is -1; it must be a whole number",
        ),
        (
            r#"{"spectrum":"tma"}"#,
            "settings/ocean.json: `spectrum` names an unknown spectrum \"tma\"",
        ),
        (
            r#"{"name":7}"#,
            "settings/ocean.json: `name` must be a string, found a number",
        ),
    ] {
        let error = ocean(json).unwrap_err().to_string();
        assert!(error.starts_with(expected), "{json}: {error}");
    }
    let (scene, _) = parse_scene(
        br#"{"objects":{},"ocean":".\\settings\\ocean.json"}"#,
        Path::new("s.json"),
    )
    .unwrap();
    assert_eq!(scene.ocean.as_deref(), Some(".\\settings\\ocean.json"));
    let e = parse_scene(br#"{"objects":{},"ocean":[]}"#, Path::new("s.json"))
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "s.json: `ocean` must be a string, found an array of 0 items"
    );
}

fn clouds(json: &str) -> Result<(Clouds, Vec<Warning>)> {
    parse_clouds(json.as_bytes(), Path::new("settings/clouds.json"))
}

#[test]
fn clouds_file_with_every_key() {
    let (c, warnings) = clouds(
        r#"{"name":"sky","bottom":800,"top":2500.5,"coverage":0.4,"cloudType":0.2,
            "extinction":0.02,"albedo":0.95,"phaseForward":0.6,"phaseBackward":-0.2,
            "phaseBlend":0.5,"windSpeed":25,"windDirection":-90,"shapeScale":5000,
            "detailScale":450,"weatherScale":30000,"detailStrength":0.5,"shapeSize":64,
            "detailSize":16,"weatherSize":128,"seed":9007199254740992}"#,
    )
    .unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(
        c,
        Clouds {
            name: "sky".into(),
            bottom_m: 800.0,
            top_m: 2500.5,
            coverage: 0.4,
            cloud_type: 0.2,
            extinction_per_m: 0.02,
            albedo: 0.95,
            phase_forward: 0.6,
            phase_backward: -0.2,
            phase_blend: 0.5,
            wind_speed_ms: 25.0,
            wind_direction_deg: -90.0,
            shape_scale_m: 5000.0,
            detail_scale_m: 450.0,
            weather_scale_m: 30_000.0,
            detail_strength: 0.5,
            shape_size: 64,
            detail_size: 16,
            weather_size: 128,
            seed: 1 << 53,
        }
    );
}

#[test]
fn clouds_defaults_and_quirks() {
    let (c, warnings) = clouds("{}").unwrap();
    assert_eq!(c, Clouds::default());
    assert!(warnings.is_empty());
    // C#-style floats and an unknown key are warnings.
    let (c, warnings) =
        clouds(r#"{"coverage":"0,75","top":"5000f","shapeSize":"64","rain":1}"#).unwrap();
    assert_eq!((c.coverage, c.top_m, c.shape_size), (0.75, 5000.0, 64));
    let messages: Vec<_> = warnings.iter().map(|w| w.to_string()).collect();
    assert_eq!(
        messages,
        [
            "settings/clouds.json: `top` is a number written as a string (\"5000f\")",
            "settings/clouds.json: `coverage` is a number written as a string (\"0,75\")",
            "settings/clouds.json: `shapeSize` is a number written as a string (\"64\")",
            "settings/clouds.json: unknown key \"rain\" ignored",
        ]
    );
}

#[test]
fn bad_clouds_values_name_file_and_key() {
    for (json, expected) in [
        (
            r#"{"coverage":1.5}"#,
            "settings/clouds.json: coverage 1.5 is not within 0 to 1",
        ),
        (
            r#"{"bottom":3000,"top":2000}"#,
            "settings/clouds.json: top 2000 is not above bottom 3000",
        ),
        (
            r#"{"phaseForward":1,"phaseBackward":0.5}"#,
            "settings/clouds.json: phaseForward 1 is not within 0 to 0.99; phaseBackward 0.5 is not within -0.99 to 0",
        ),
        (
            r#"{"extinction":0}"#,
            "settings/clouds.json: extinction 0 is not within 0.000001 to 10",
        ),
        (
            r#"{"windSpeed":-1}"#,
            "settings/clouds.json: windSpeed -1 is not within 0 to 100",
        ),
        (
            r#"{"detailStrength":0.95}"#,
            "settings/clouds.json: detailStrength 0.95 is not within 0 to 0.9",
        ),
        (
            r#"{"shapeSize":100}"#,
            "settings/clouds.json: shapeSize 100 is not a power of two from 4 to 512",
        ),
        (
            r#"{"weatherSize":1024}"#,
            "settings/clouds.json: weatherSize 1024 is not a power of two from 4 to 512",
        ),
        (
            r#"{"detailSize":2.5}"#,
            "settings/clouds.json: `detailSize` is 2.5; it must be a whole number in [0, 4294967295]",
        ),
        (
            r#"{"albedo":"white"}"#,
            "settings/clouds.json: `albedo` must be a number, found the string \"white\"",
        ),
        (
            r#"{"shapeScale":[6000]}"#,
            "settings/clouds.json: `shapeScale` must be a number, found an array of 1 items",
        ),
        (
            r#"{"seed":-1}"#,
            "settings/clouds.json: `seed` is -1; it must be a whole number",
        ),
        (
            r#"{"name":false}"#,
            "settings/clouds.json: `name` must be a string, found a boolean",
        ),
    ] {
        let error = clouds(json).unwrap_err().to_string();
        assert!(error.starts_with(expected), "{json}: {error}");
    }
    let (scene, _) = parse_scene(
        br#"{"objects":{},"clouds":".\\settings\\clouds.json"}"#,
        Path::new("s.json"),
    )
    .unwrap();
    assert_eq!(scene.clouds.as_deref(), Some(".\\settings\\clouds.json"));
    let e = parse_scene(br#"{"objects":{},"clouds":true}"#, Path::new("s.json"))
        .unwrap_err()
        .to_string();
    assert_eq!(e, "s.json: `clouds` must be a string, found a boolean");
}

#[test]
fn normalize_paths() {
    for (raw, clean) in [
        (
            ".\\asset\\objects\\settings\\Bed.json",
            "asset/objects/settings/Bed.json",
        ),
        ("./asset/skybox/", "asset/skybox"),
        ("././asset//model\\\\a b.FBX", "asset/model/a b.FBX"),
        ("../outside/./x.png", "../outside/./x.png"),
        ("/abs/x", "/abs/x"),
    ] {
        assert_eq!(normalize_path(raw), clean, "{raw}");
    }
}

#[test]
fn quirks_are_accepted_with_warnings() {
    let json = "\u{feff}{\"name\":\"q\",\"components\":{\"Transform\":{\"position\":[\"1.5\",\"1.5f\",\"1,5\"],\
        \"scale\":[\"-2E-05\",2,3]},\"MeshFilter\":{\"shape\":\"Cube\"},\"Foo\":{}},\"isDeferred\":\"FALSE\",\"extra\":1}";
    let (o, warnings) = inline(json).unwrap();
    assert_eq!(o.transform.position, [1.5; 3]);
    assert_eq!(o.transform.scale, [-2e-5, 2.0, 3.0]);
    assert_eq!(o.transform.rotation_deg, [0.0; 3]);
    assert_eq!(o.mesh, Some(MeshSource::Shape(Shape::Cube)));
    assert!(!o.is_deferred && o.renderer.is_none());
    let messages: Vec<_> = warnings.iter().map(|w| w.message.as_str()).collect();
    assert_eq!(messages.len(), 6, "{messages:?}");
    assert_eq!(
        messages[0],
        "`components.Transform.position[0]` is a number written as a string (\"1.5\")"
    );
    assert_eq!(messages[4], "unknown key \"components.Foo\" ignored");
    assert_eq!(messages[5], "unknown key \"extra\" ignored");

    let (o, warnings) =
        inline(r#"{"name":"d","components":{"MeshFilter":{"shape":"plane","shape":"sphere"}}}"#)
            .unwrap();
    assert!(o.is_deferred && o.transform == Transform::default());
    assert_eq!(o.mesh, Some(MeshSource::Shape(Shape::Sphere)));
    assert_eq!(
        warnings[0].message,
        "duplicate key \"components.MeshFilter.shape\", the last one is used"
    );

    let (o, warnings) = inline(r#"{"name":"m","components":{"MeshFilter":{}}}"#).unwrap();
    assert!(o.mesh.is_none() && warnings.len() == 1);
}

#[test]
fn bad_input_names_file_and_key() {
    let e = err(r#"{"name":"x","components":{"Transform":{"position":"0,0,0"}}}"#);
    assert_eq!(
        e,
        "asset/objects/inline.json: `components.Transform.position` must be an array of 3 numbers, found a string"
    );
    let e = err(r#"{"name":"x","components":{"Transform":{"scale":[1,2]}}}"#);
    assert!(e.ends_with(
        "`components.Transform.scale` must be an array of 3 numbers, found an array of 2 items"
    ));
    let e = err(r#"{"name":"x","components":{"PointLight":{"color":[1,null,1]}}}"#);
    assert!(
        e.ends_with("`components.PointLight.color[1]` must be a number, found null"),
        "{e}"
    );
    // Our castShadows: a boolean (or a boolean written as a string) on each kind; anything else
    // names the key.
    let (o, _) = inline(
        r#"{"name":"l","components":{"PointLight":{"color":[1,1,1],"castShadows":true},"SpotLight":{"color":[1,1,1],"direction":[0,-1,0],"castShadows":"false"},"DirectionLight":{"color":[1,1,1],"direction":[0,-1,0]}}}"#,
    )
    .unwrap();
    assert_eq!(o.point_light.unwrap().cast_shadows, Some(true));
    assert_eq!(o.spot_light.unwrap().cast_shadows, Some(false));
    assert_eq!(o.direction_light.unwrap().cast_shadows, None);
    let e = err(
        r#"{"name":"x","components":{"DirectionLight":{"color":[1,1,1],"direction":[0,-1,0],"castShadows":1}}}"#,
    );
    assert!(
        e.contains("`components.DirectionLight.castShadows` must be a boolean"),
        "{e}"
    );
    let e = err(r#"{"name":"x","components":{"PointLight":{}}}"#);
    assert!(
        e.ends_with("missing required key `components.PointLight.color`"),
        "{e}"
    );
    let e = err(
        r#"{"name":"x","components":{"SpotLight":{"color":[1,1,1],"direction":[0,-1,0],"cutOff":"NaN"}}}"#,
    );
    assert!(
        e.ends_with("`components.SpotLight.cutOff` must be a finite number, found NaN"),
        "{e}"
    );
    let e = err(r#"{"name":"x","components":{"Transform":{"position":[1e39,0,0]}}}"#);
    assert!(
        e.contains("`components.Transform.position[0]` is 1e39, outside the f32 range"),
        "{e}"
    );
    let e = err(r#"{"name":"x","components":{"Transform":{"position":["abc",0,0]}}}"#);
    assert!(
        e.ends_with("must be a number, found the string \"abc\""),
        "{e}"
    );
    let e = err(r#"{"name":"x","components":{"MeshFilter":{"shape":"torus"}}}"#);
    assert!(
        e.contains("`components.MeshFilter.shape` names an unknown shape \"torus\""),
        "{e}"
    );
    let e = err(r#"{"name":"x","components":{},"isDeferred":"maybe"}"#);
    assert!(
        e.ends_with("`isDeferred` must be a boolean, found the string \"maybe\""),
        "{e}"
    );
    let e = err(r#"{"components":{}}"#);
    assert!(e.ends_with("missing required key `name`"), "{e}");
    let e = err(r#"{"name":"x","components":[]}"#);
    assert!(
        e.ends_with("`components` must be an object, found an array of 0 items"),
        "{e}"
    );
    assert!(
        err("[1]").ends_with("expected a JSON object at the top level, found an array of 1 items")
    );
    let e = err("{\n  \"name\": \"x\",\n    oops\n}");
    assert!(
        e.starts_with("asset/objects/inline.json: invalid JSON at line 3 column 5: "),
        "{e}"
    );
    for empty in ["", " \n\t", "\u{feff}"] {
        assert_eq!(
            err(empty),
            "asset/objects/inline.json: empty file, expected a JSON object"
        );
    }
    let e = parse_scene(br#"{"objects":{"a":1}}"#, Path::new("s.json"))
        .unwrap_err()
        .to_string();
    assert_eq!(e, "s.json: `objects.a` must be a string, found a number");
}

#[test]
fn lights_and_transforms_that_cannot_render_are_refused_in_physical_units() {
    let light = |kind: &str, colour: &str| {
        format!(
            r#"{{"name": "l", "components": {{"{kind}": {{"color": {colour}, "direction": [0, -1, 0]}}}}}}"#
        )
    };
    let e = err(&light("PointLight", "[1e38, 1, 1]"));
    assert!(
        e.contains("inline.json") && e.contains("components.PointLight.color") && e.contains("cd"),
        "{e}"
    );
    let e = err(&light("DirectionLight", "[20, 20, 20]"));
    assert!(
        e.contains("components.DirectionLight.color") && e.contains("lx"),
        "{e}"
    );
    let e = err(&light("SpotLight", "[-1, 0, 0]"));
    assert!(e.contains("negative"), "{e}");
    // The original's brightest (colour 1 to a few) pass.
    inline(&light("PointLight", "[3, 2, 1]")).unwrap();
    let e = err(r#"{"name": "o", "components": {"Transform": {"scale": [1, 1e30, 1]}}}"#);
    assert!(e.contains("components.Transform.scale"), "{e}");
    let e = err(r#"{"name": "o", "components": {"Transform": {"position": [0, 0, 5e7]}}}"#);
    assert!(
        e.contains("components.Transform.position") && e.contains(" m "),
        "{e}"
    );
}
