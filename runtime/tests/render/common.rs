//! Shared helpers of the GPU tests: a device (failing, not skipping, under CI), packs built in code, and
//! the demo pack baked from assets_src.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use formats::pack::{Light, LightKind, Material, Pack};
use glam::Vec3;
use runtime::{Camera, Gpu, RenderSettings, Renderer, headless};

/// The GPU shared by the tests of this process (see [`Gpu::for_tests`]: under CI a missing adapter
/// fails the test).
pub fn gpu() -> Option<&'static Gpu> {
    Gpu::for_tests()
}

pub use bake::shapes::Item;

/// Writes a pack of `items` and `lights` (each light at a world position) into `dir`.
pub fn build_pack(dir: &Path, items: &[Item], lights: &[(Vec3, Light)]) -> Pack<memmap2::Mmap> {
    build_pack_with_sky(dir, items, lights, None)
}

/// [`build_pack`] with the scene's sky settings.
pub fn build_pack_with_sky(
    dir: &Path,
    items: &[Item],
    lights: &[(Vec3, Light)],
    sky: Option<formats::pack::Sky>,
) -> Pack<memmap2::Mmap> {
    let path = dir.join(format!("test-{}.pack", next_pack_number()));
    bake::shapes::write(&path, items, lights, sky).unwrap();
    Pack::open(&path).unwrap()
}

/// [`build_pack_with_sky`] with the scene's ocean.
pub fn build_pack_with_ocean(
    dir: &Path,
    items: &[Item],
    lights: &[(Vec3, Light)],
    sky: Option<formats::pack::Sky>,
    ocean: formats::ocean::Ocean,
) -> Pack<memmap2::Mmap> {
    let path = dir.join(format!("ocean-{}.pack", next_pack_number()));
    bake::shapes::write_with_ocean(&path, items, lights, sky, Some(ocean)).unwrap();
    Pack::open(&path).unwrap()
}

/// A 2 m box standing on a floor 8 m across (around the box's foot the floor is occluded), both
/// grey and rough.
pub fn box_on_floor() -> [Item; 2] {
    [
        Item::new(
            formats::scene::Shape::Plane,
            glam::Mat4::from_scale(Vec3::new(4.0, 1.0, 4.0)),
            material(0.8, 0.0, 1.0),
        ),
        Item::new(
            formats::scene::Shape::Cube,
            glam::Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0)),
            material(0.8, 0.0, 1.0),
        ),
    ]
}

fn next_pack_number() -> usize {
    static COUNT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    COUNT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// A shore for the ocean: a sea floor 400 m across, 6.5 m down at (0, 0, 10) and rising 4 degrees
/// toward -z out of the water 85 m on, a column standing in the water 20 m toward -z, with `sky` and
/// `ocean`.
pub fn ocean_pack(
    dir: &Path,
    sky: Option<formats::pack::Sky>,
    ocean: formats::ocean::Ocean,
) -> Pack<memmap2::Mmap> {
    use formats::scene::Shape;
    use glam::Mat4;
    let floor = Item::new(
        Shape::Plane,
        Mat4::from_translation(Vec3::new(0.0, -3.0, -40.0))
            * Mat4::from_rotation_x(4f32.to_radians())
            * Mat4::from_scale(Vec3::splat(400.0)),
        material(0.6, 0.0, 0.9),
    );
    let column = Item::new(
        Shape::Cube,
        Mat4::from_translation(Vec3::new(0.0, 0.0, -20.0))
            * Mat4::from_scale(Vec3::new(2.0, 12.0, 2.0)),
        material(0.8, 0.0, 0.5),
    );
    build_pack_with_ocean(dir, &[floor, column], &[], sky, ocean)
}

/// A sky file's pack entry with no star map and the sun left to the scene (or the settings).
pub fn plain_sky() -> formats::pack::Sky {
    formats::pack::Sky {
        name: "sky".into(),
        skybox: None,
        sun: None,
        time: None,
    }
}

/// A plain material: base colour, metallic and roughness factors, no textures.
pub fn material(base: f32, metallic: f32, roughness: f32) -> Material {
    Material {
        base_color_factor: [base, base, base, 1.0],
        metallic_factor: metallic,
        roughness_factor: roughness,
        ..Material::default()
    }
}

/// Settings where the HDR target holds radiance in nits unscaled (exposure 1) and nothing is lit
/// unless the test says so.
pub fn unit_exposure(ambient: f32) -> RenderSettings {
    RenderSettings {
        exposure_ev100: RenderSettings::ev100_for_exposure(1.0),
        ambient: runtime::settings::Ambient::Uniform([ambient; 3]),
        ..RenderSettings::default()
    }
}

pub fn render(
    gpu: &Gpu,
    pack: &Pack<memmap2::Mmap>,
    settings: RenderSettings,
    camera: &Camera,
    size: (u32, u32),
) -> headless::Frame {
    let mut renderer = Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, size).unwrap();
    headless::render(gpu, &mut renderer, camera, 1)
}

/// Renders `view` ("x,y,z,yaw,pitch") of `pack` with `settings` in the checking mode and fails the
/// test, naming the view, if any place that clamps to the HDR ceiling met a NaN or an infinity, or the
/// HDR frame holds one.
pub fn render_finite(
    gpu: &Gpu,
    pack: &Pack<memmap2::Mmap>,
    settings: RenderSettings,
    (name, view): (&str, &str),
    size: (u32, u32),
) -> headless::Frame {
    let settings = RenderSettings {
        check_finite: true,
        ..settings
    };
    let frame = render(gpu, pack, settings, &Camera::parse(view).unwrap(), size);
    if let Some(what) = frame.non_finite() {
        panic!("view {name}: non-finite values: {what}");
    }
    frame
}

/// The demo pack, baked once per test binary into Cargo's scratch folder for tests.
pub fn demo_pack() -> Pack<memmap2::Mmap> {
    static BAKED: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    let path = BAKED.get_or_init(|| {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let out = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("{}-demo.pack", env!("CARGO_CRATE_NAME")));
        let options = bake::BakeOptions {
            quality: bake::Quality::Fast,
            ..Default::default()
        };
        bake::bake(&root.join("assets_src/demo/scene.json"), &out, &options).unwrap();
        out
    });
    Pack::open(path).unwrap()
}

/// A directional light of colour (1, 1, 1) travelling along `direction`, casting no shadows.
pub fn sun(direction: Vec3) -> (Vec3, Light) {
    (
        Vec3::ZERO,
        Light {
            color: [1.0; 3],
            kind: LightKind::Directional {
                direction: direction.normalize().to_array(),
            },
            cast_shadows: false,
        },
    )
}

/// [`sun`], casting shadows.
pub fn shadowing_sun(direction: Vec3) -> (Vec3, Light) {
    let (at, light) = sun(direction);
    (
        at,
        Light {
            cast_shadows: true,
            ..light
        },
    )
}

/// A point light of colour (1, 1, 1) at `position`, casting no shadows.
pub fn point_light(position: Vec3) -> (Vec3, Light) {
    (
        position,
        Light {
            color: [1.0; 3],
            kind: LightKind::Point,
            cast_shadows: false,
        },
    )
}

/// [`point_light`], casting shadows.
pub fn shadowing_point_light(position: Vec3) -> (Vec3, Light) {
    let (at, light) = point_light(position);
    (
        at,
        Light {
            cast_shadows: true,
            ..light
        },
    )
}

/// The camera-relative ray through the centre of pixel (x, y), as a unit world direction.
pub fn pixel_ray(camera: &Camera, size: (u32, u32), x: u32, y: u32) -> glam::DVec3 {
    let clip_from_world = camera
        .clip_from_world(size.0 as f32 / size.1 as f32)
        .as_dmat4();
    let ndc = glam::DVec2::new(
        (f64::from(x) + 0.5) / f64::from(size.0) * 2.0 - 1.0,
        1.0 - (f64::from(y) + 0.5) / f64::from(size.1) * 2.0,
    );
    let far = clip_from_world.inverse().project_point3(ndc.extend(0.5));
    far.normalize()
}

/// A terrain scene for tests: a height map (16-bit grey), its placement, and whether grass grows.
pub struct TerrainScene<'a> {
    pub heights: &'a image::ImageBuffer<image::Luma<u16>, Vec<u16>>,
    /// Metres between samples.
    pub spacing: f32,
    /// Metres per 16-bit unit.
    pub height_scale: f32,
    pub grass: bool,
    /// Whether the scene has a shadow-casting sun (travelling along (-0.4, -0.6, 0.5)) and a sky.
    pub sun_and_sky: bool,
}

/// Bakes `scene` (see [`terrain_pack_file`]) and opens the pack.
pub fn terrain_pack(dir: &Path, scene: &TerrainScene<'_>) -> Pack<memmap2::Mmap> {
    Pack::open(&terrain_pack_file(dir, scene)).unwrap()
}

/// Bakes `scene` (the original's scene format: `scene.json`, `terrain.json`, `heightMap/heightMap.png`)
/// in a fresh folder under `dir`; returns the pack's path.
pub fn terrain_pack_file(dir: &Path, scene: &TerrainScene<'_>) -> PathBuf {
    static COUNT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = COUNT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let root = dir.join(format!("terrain-{n}"));
    std::fs::create_dir_all(root.join("heightMap")).unwrap();
    scene
        .heights
        .save(root.join("heightMap/heightMap.png"))
        .unwrap();
    let terrain = serde_json::json!({
        "name": "terrain",
        "heightMap": "./heightMap/",
        "material": {},
        "shader": "pbr",
        "grass": if scene.grass { "true" } else { "false" },
        "sampleSpacing": scene.spacing,
        "heightScale": scene.height_scale,
    });
    std::fs::write(root.join("terrain.json"), terrain.to_string()).unwrap();
    let mut top = serde_json::json!({"objects": {}, "terrain": "./terrain.json"});
    if scene.sun_and_sky {
        let sun = serde_json::json!({"name": "Sun", "components": {
            "Transform": {"position": [0, 10, 0], "rotation": [0, 0, 0], "scale": [1, 1, 1]},
            "DirectionLight": {"color": [1, 1, 1], "direction": [-0.4, -0.6, 0.5], "castShadows": true}
        }, "isDeferred": false});
        std::fs::write(root.join("sun.json"), sun.to_string()).unwrap();
        std::fs::write(root.join("sky.json"), r#"{"name":"sky"}"#).unwrap();
        top["objects"]["Sun"] = "./sun.json".into();
        top["sky"] = "./sky.json".into();
    }
    std::fs::write(root.join("scene.json"), top.to_string()).unwrap();
    let out = root.join("terrain.pack");
    let options = bake::BakeOptions {
        quality: bake::Quality::Fast,
        ..Default::default()
    };
    bake::bake(&root.join("scene.json"), &out, &options).unwrap();
    out
}

/// The Puget Sound height map of the shared test data (1025 x 1025; 0.1 m a unit, 160 m apart).
pub fn puget_sound() -> image::ImageBuffer<image::Luma<u16>, Vec<u16>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(
        "../../shared/testdata/terrain/Tutorials/Tutorial08_Tessellation/assets/ps_height_1k.png",
    );
    image::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .into_luma16()
}

/// A pack of `items` under `sky` and the cloud layer `clouds` (its noise baked here).
pub fn clouds_pack_with(
    dir: &Path,
    items: &[Item],
    sky: Option<formats::pack::Sky>,
    clouds: formats::clouds::Clouds,
) -> Pack<memmap2::Mmap> {
    let path = dir.join(format!("clouds-{}.pack", next_pack_number()));
    let environment = bake::shapes::Environment {
        sky,
        clouds: Some(clouds),
        ..Default::default()
    };
    bake::shapes::write_with(&path, items, &[], &environment).unwrap();
    Pack::open(&path).unwrap()
}

/// [`clouds_pack_with`] with nothing but the sky and the clouds.
pub fn clouds_pack(
    dir: &Path,
    sky: Option<formats::pack::Sky>,
    clouds: formats::clouds::Clouds,
) -> Pack<memmap2::Mmap> {
    clouds_pack_with(dir, &[], sky, clouds)
}

/// The f64 reference's view of a pack's cloud layer from a camera at world `camera` after `time_s`
/// seconds of wind (the same origins the runtime's uniform gets).
pub fn reference_field<'a>(
    file: &'a formats::clouds::Clouds,
    noise: &formats::pack::CloudNoise<'a>,
    camera: glam::DVec3,
    time_s: f64,
) -> reference::clouds::Field<'a> {
    reference::clouds::Field::seen_from(file, noise, 6_360_000.0, camera, time_s)
}
