//! The bundled demo scene: its committed textures are what the generator makes, and its pack holds what
//! the scene describes (objects, terrain, sky and ocean), stored once, with the original project's
//! conventions mapped as documented.

use crate::common;

use formats::pack::{LightKind, TextureFormat};

#[test]
fn committed_demo_textures_match_the_generator() {
    let dir = scenes::demo::demo_dir();
    for (relative, bytes) in scenes::demo::textures() {
        let committed =
            std::fs::read(dir.join(relative)).unwrap_or_else(|e| panic!("{relative}: {e}"));
        assert!(
            committed == bytes,
            "{relative} differs from the generator: run `cargo run -- --generate-assets`"
        );
    }
}

#[test]
fn demo_pack_holds_the_scene() {
    let pack = common::demo_pack();
    pack.verify_contents().unwrap();
    let m = pack.manifest();
    let names: Vec<&str> = m.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(
        names[..6],
        [
            "Ground",
            "BrickCube",
            "GoldSphere",
            "PlasticSphere",
            "Sun",
            "Lamp"
        ],
        "scene order is kept"
    );
    assert!(names.contains(&"House_Wall_Back") && names.contains(&"Spot_Porch"));
    assert_eq!(
        m.meshes.len(),
        3,
        "plane, cube and sphere, each stored once however many objects use it"
    );
    // Every object with a mesh has a material of its own (named after it), and so has the terrain;
    // textures are shared.
    let drawn = m.objects.iter().filter(|o| o.mesh.is_some()).count();
    let terrain = m.terrain.as_ref().expect("the demo has a terrain");
    assert!(terrain.grass, "grass grows on it");
    assert_eq!(m.materials.len(), drawn + 1);
    assert_eq!(
        m.textures.len(),
        scenes::demo::textures().len() + 2 * formats::pack::GROUND_LAYER_COUNT,
        "every texture once, and the ground's layers (albedo and normal each)"
    );
    let layers = terrain
        .layers
        .as_ref()
        .expect("bake made the ground's layers");
    for &index in layers.albedo.iter().chain(&layers.normal) {
        assert!(
            m.textures[index as usize].name.starts_with("ground "),
            "{}",
            m.textures[index as usize].name
        );
    }
    assert_eq!(
        (terrain.sand_top_m, terrain.snow_line_m),
        (Some(-16.0), Some(620.0)),
        "the terrain file's sandTop and snowLine"
    );

    let object = |name: &str| m.objects.iter().find(|o| o.name == name).unwrap();
    let material =
        |name: &str| &m.materials[object(name).mesh.as_ref().unwrap().materials[0] as usize];
    // Unity MetallicSmoothness: one BC7 linear texture, roughness in G, metallic in B.
    let ground = material("Ground");
    let (rough, metal) = (ground.roughness.unwrap(), ground.metallic.unwrap());
    assert_eq!(
        (rough.texture, rough.channel, metal.texture, metal.channel),
        (rough.texture, 1, rough.texture, 2)
    );
    assert_eq!(
        m.textures[rough.texture as usize].format,
        TextureFormat::Bc7RgbaUnorm
    );
    assert_eq!(
        m.textures[ground.normal.unwrap() as usize].format,
        TextureFormat::Bc5RgUnorm
    );
    // Plain greyscale maps are BC4 masks.
    let gold = material("GoldSphere");
    assert_eq!(
        m.textures[gold.metallic.unwrap().texture as usize].format,
        TextureFormat::Bc4RUnorm
    );
    assert_eq!(
        m.textures[gold.roughness.unwrap().texture as usize].format,
        TextureFormat::Bc4RUnorm
    );
    let plastic = material("PlasticSphere");
    assert!(
        plastic.base_color.is_none()
            && plastic.metallic_factor == 0.0
            && plastic.roughness_factor == 0.5
    );

    // Unity's +Z is our -Z: the cube at Unity z = 2 sits at z = -2.
    assert_eq!(object("BrickCube").world_from_object[14], -2.0);
    let LightKind::Directional { direction } = object("Sun").lights[0].kind else {
        panic!("the sun is directional")
    };
    assert!(
        direction[1] < 0.0 && direction[2] < 0.0,
        "{direction:?}: Unity z 0.45 becomes -0.45"
    );
    assert_eq!(object("Lamp").lights[0].kind, LightKind::Point);
    // castShadows as the scene says, else the kind's default (the sun casts, lamps do not).
    let casts = |name| object(name).lights[0].cast_shadows;
    assert!(casts("Sun") && casts("Lamp") && casts("Lamp_Living") && casts("Spot_Table"));
    assert!(!casts("Lamp_Bedroom") && !casts("Spot_Porch"));
    assert!(
        !object("PlasticSphere").deferred && object("GoldSphere").deferred,
        "the plastic sphere exercises the forward pass"
    );

    let spot = object("Spot_Table");
    let LightKind::Spot {
        direction,
        cos_inner,
        cos_outer,
    } = spot.lights[0].kind
    else {
        panic!("a spot light")
    };
    // cutOff 30 / outerCutOff 60 are full cone angles: half-angles 15 and 30 degrees, pointing down.
    assert!(
        (cos_inner - 15f32.to_radians().cos()).abs() < 1e-6
            && (cos_outer - 30f32.to_radians().cos()).abs() < 1e-6
    );
    assert_eq!(direction, [0.0, -1.0, 0.0]);

    // The scene's cameras: its main camera first, then the camera objects in scene order, each
    // but the main one and the living room at its own time of day.
    let names: Vec<&str> = m.cameras.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "House_At_Noon",
            "Living_Room_View",
            "Coast_At_Sunset",
            "Above_The_Clouds",
            "Night_Stars",
            "Sea_Glints",
            "Wide_From_400m"
        ]
    );
    for camera in &m.cameras[2..] {
        let time = camera
            .time
            .unwrap_or_else(|| panic!("{} has a time", camera.name));
        assert_eq!((time.day_of_year, time.latitude_deg), (172.0, 47.0));
        assert_eq!(
            camera.sun,
            Some(formats::time_of_day::SunSetting::Time(time).angles())
        );
    }
    let night = m.cameras.iter().find(|c| c.name == "Night_Stars").unwrap();
    assert!(night.sun.unwrap().elevation_deg < -10.0 && night.exposure_ev100 == Some(-4.0));
    let main = &m.cameras[0];
    assert_eq!(
        (main.sun, main.time, main.exposure_ev100),
        (None, None, None)
    );
    assert!(
        (glam::Vec3::from(main.position) - glam::Vec3::new(3.0, 9.0, 24.0)).length() < 1e-5
            && (main.yaw - 10.0).abs() < 1e-4
            && (main.pitch + 7.0).abs() < 1e-4,
        "Unity's position and rotation flipped: {main:?}"
    );
    // The sky's sun stands where the directional light comes from, until the sky drives the light.
    let sun = m
        .sky
        .as_ref()
        .and_then(|s| s.sun)
        .expect("the sky places the sun");
    let LightKind::Directional { direction } = object("Sun").lights[0].kind else {
        unreachable!()
    };
    let angle = sun
        .toward_sun()
        .angle_between(-glam::Vec3::from(direction))
        .to_degrees();
    assert!(angle < 0.5, "sun {sun:?} is {angle} degrees off the light");

    // The ocean's settings come through as its file writes them (`settings/ocean.json`).
    let ocean = m.ocean.as_ref().expect("the demo has an ocean");
    assert_eq!(
        ocean.spectrum,
        formats::ocean::Spectrum::Jonswap {
            fetch_m: 100_000.0,
            gamma: 3.3
        }
    );
    assert_eq!(
        (ocean.wind_speed_ms, ocean.wind_direction_deg, ocean.depth_m),
        (7.0, 30.0, 60.0)
    );
    assert_eq!((ocean.sea_level_m, ocean.seed), (-20.0, 7));
    assert_eq!(
        ocean.sea_level_m,
        bake::terrain::PROCEDURAL_SEA_LEVEL_M,
        "the sea meets the recipe's beach"
    );
    assert_eq!(ocean.patch_sizes_m, [256.0, 41.0, 7.3]);

    let stats = runtime::SceneStats::of(&pack);
    assert_eq!(
        (stats.objects, stats.draws, stats.lights, stats.textures),
        (34, 22, 6, 9)
    );
    let sphere_triangles = 64 * 32 * 2 - 2 * 64;
    // The ground plane, 18 cubes (the brick cube and the house's walls, floor, roof, door and furniture)
    // and three spheres (gold, plastic, the pillow).
    assert_eq!(stats.triangles, 2 + 18 * 12 + 3 * sphere_triangles as u64);
}

/// `demo` with no display renders the demo view to the PNG it names (the README's first command on a
/// machine without a display; CI runs it again as `cargo run --release`).
#[test]
fn demo_without_a_display_writes_the_png() {
    let dir = tempfile::tempdir().unwrap();
    let (pack, png) = (dir.path().join("demo.pack"), dir.path().join("demo.png"));
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_demo"))
        .arg("--pack")
        .arg(&pack)
        .arg("--out")
        .arg(&png)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        // wgpu writes nothing at info on this path (its API log is trace); its hal's debug lines show
        // that wgpu's `log` records reach the subscriber, and bake's stages are at info.
        .env("RUST_LOG", "warn,wgpu_hal=debug,bake=info")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    if !output.status.success()
        && stderr.contains("no GPU adapter")
        && std::env::var_os("CI").is_none()
    {
        eprintln!("no GPU, test not run: {stderr}");
        return;
    }
    assert!(output.status.success(), "demo failed: {stderr}");
    assert!(
        stderr.contains("no display"),
        "says why it renders headless: {stderr}"
    );
    for logged in ["wgpu_hal::", "bake stage done"] {
        assert!(
            stderr.contains(logged),
            "RUST_LOG shows {logged:?}: {stderr}"
        );
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        stdout.contains(&format!(
            "the demo frame is {}",
            png.canonicalize().unwrap().display()
        )),
        "says where the PNG is: {stdout}"
    );
    let image = image::open(&png).unwrap().to_rgb8();
    assert_eq!(image.dimensions(), (1280, 720));
    let first = image.get_pixel(0, 0);
    assert!(
        image.pixels().any(|p| p != first),
        "the frame is not one flat colour"
    );
    assert!(pack.exists(), "the pack was baked where --pack says");
    // The gallery: a frame per named camera beside it, each said.
    let cameras = runtime::Pack::open(&pack)
        .unwrap()
        .manifest()
        .cameras
        .clone();
    assert!(cameras.len() >= 2, "{} named cameras", cameras.len());
    for camera in &cameras {
        let stem: String = camera
            .name
            .to_ascii_lowercase()
            .split(|c: char| !c.is_ascii_alphanumeric())
            .filter(|w| !w.is_empty())
            .collect::<Vec<_>>()
            .join("-");
        let view = dir.path().join(format!("gallery-{stem}.png"));
        assert!(
            stdout.contains(&format!("wrote {}", view.display())),
            "says it wrote {}: {stdout}",
            view.display()
        );
        let image = image::open(&view).unwrap().to_rgb8();
        assert_eq!(image.dimensions(), (1280, 720), "{}", view.display());
    }
}
