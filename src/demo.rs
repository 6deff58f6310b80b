//! The bundled demo scene (`assets_src/demo/`): its JSON files are written by hand in the original
//! project's format; its textures are generated here, deterministically, and committed beside them
//! (`demo --generate-assets` rewrites them; a test checks the committed files match this code).
//!
//! The textures exercise every texture path of bake: sRGB albedo (PNG and JPEG), tangent-space normals
//! derived from a height field, Unity's `MetallicSmoothness` (RGBA), and plain greyscale masks; six star
//! faces make the sky's night.

use std::path::{Path, PathBuf};

use image::{GrayImage, ImageFormat, Rgb, RgbImage, Rgba, RgbaImage};

/// The demo scene folder.
pub fn demo_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets_src/demo")
}

/// The demo's opening view: looking down -Z from 7 m out, every object in sight (the
/// golden images' `overview`).
pub fn camera() -> runtime::Camera {
    runtime::Camera::parse("-1,2.2,7,10,-12").expect("a valid camera")
}

/// The demo's scene file.
pub fn demo_scene() -> PathBuf {
    demo_dir().join("scene.json")
}

const SIZE: u32 = 256;

/// Integer hash -> [0, 1): reproducible on every platform (no float transcendental functions).
fn hash(x: i32, y: i32, seed: u32) -> f32 {
    let mut h = (x as u32).wrapping_mul(0x8da6_b343)
        ^ (y as u32).wrapping_mul(0xd816_3841)
        ^ seed.wrapping_mul(0xcb1a_b31f);
    h ^= h >> 13;
    h = h.wrapping_mul(0x5bd1_e995);
    h ^= h >> 15;
    (h & 0x00ff_ffff) as f32 / 16_777_216.0
}

/// Tileable value noise with `octaves` octaves, period `SIZE`, in [0, 1].
fn noise(x: u32, y: u32, cells: u32, octaves: u32, seed: u32) -> f32 {
    let (mut sum, mut amplitude, mut total, mut cells) = (0.0, 1.0, 0.0, cells);
    for octave in 0..octaves {
        let scale = SIZE as f32 / cells as f32;
        let (fx, fy) = (x as f32 / scale, y as f32 / scale);
        let (ix, iy) = (fx.floor() as i32, fy.floor() as i32);
        let (tx, ty) = (fx - ix as f32, fy - iy as f32);
        let smooth = |t: f32| t * t * (3.0 - 2.0 * t);
        let wrap = |i: i32| i.rem_euclid(cells as i32);
        let corner = |dx: i32, dy: i32| hash(wrap(ix + dx), wrap(iy + dy), seed + octave);
        let top = corner(0, 0) + (corner(1, 0) - corner(0, 0)) * smooth(tx);
        let bottom = corner(0, 1) + (corner(1, 1) - corner(0, 1)) * smooth(tx);
        sum += amplitude * (top + (bottom - top) * smooth(ty));
        total += amplitude;
        amplitude *= 0.5;
        cells *= 2;
    }
    sum / total
}

/// Height field of a running-bond brick wall: 1 on bricks, 0 in the mortar, with a bevel.
fn brick_height(x: u32, y: u32) -> f32 {
    let (brick_w, brick_h, mortar) = (64.0, 32.0, 3.0);
    let row = (y as f32 / brick_h).floor();
    let offset = if row as i32 % 2 == 1 {
        brick_w * 0.5
    } else {
        0.0
    };
    let u = (x as f32 + offset).rem_euclid(brick_w);
    let v = (y as f32).rem_euclid(brick_h);
    let edge = u.min(brick_w - u).min(v).min(brick_h - v);
    ((edge - mortar) / 2.0).clamp(0.0, 1.0)
}

/// A tangent-space normal map (+Y up, glTF/Unity convention) from a tileable height field.
fn normal_map(height: impl Fn(u32, u32) -> f32, strength: f32) -> RgbImage {
    RgbImage::from_fn(SIZE, SIZE, |x, y| {
        let h = |dx: i32, dy: i32| {
            height(
                (x as i32 + dx).rem_euclid(SIZE as i32) as u32,
                (y as i32 + dy).rem_euclid(SIZE as i32) as u32,
            )
        };
        let dx = (h(1, 0) - h(-1, 0)) * strength;
        // Image rows grow downward while tangent-space +Y points up the texture.
        let dy = (h(0, -1) - h(0, 1)) * strength;
        let len = (dx * dx + dy * dy + 1.0).sqrt();
        let n = [-dx / len, -dy / len, 1.0 / len];
        Rgb(n.map(|c| ((c * 0.5 + 0.5) * 255.0).round() as u8))
    })
}

fn to_u8(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

fn encode(image: impl Into<image::DynamicImage>, format: ImageFormat) -> Vec<u8> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .into()
        .write_to(&mut bytes, format)
        .expect("encoding to memory cannot fail");
    bytes.into_inner()
}

/// Every generated texture: (path relative to the demo folder, file bytes).
pub fn textures() -> Vec<(&'static str, Vec<u8>)> {
    let ground_height = |x, y| noise(x, y, 8, 5, 1);
    let ground = RgbImage::from_fn(SIZE, SIZE, |x, y| {
        let n = ground_height(x, y);
        let patch = noise(x, y, 4, 2, 7);
        Rgb([
            to_u8(0.18 + 0.25 * n),
            to_u8(0.30 + 0.25 * n * patch + 0.1),
            to_u8(0.10 + 0.1 * n),
        ])
    });
    // Unity MetallicSmoothness: R = metallic (0, dielectric), A = smoothness (wet patches shinier).
    let ground_ms = RgbaImage::from_fn(SIZE, SIZE, |x, y| {
        Rgba([0, 0, 0, to_u8(0.15 + 0.5 * noise(x, y, 4, 3, 3))])
    });
    let bricks = RgbImage::from_fn(SIZE, SIZE, |x, y| {
        let h = brick_height(x, y);
        let n = noise(x, y, 16, 3, 11);
        let brick = [0.55 + 0.2 * n, 0.22 + 0.1 * n, 0.15];
        let mortar = [0.6, 0.58, 0.55];
        Rgb(std::array::from_fn(|c| {
            to_u8(mortar[c] + (brick[c] - mortar[c]) * h)
        }))
    });
    let brick_ao = GrayImage::from_fn(SIZE, SIZE, |x, y| {
        image::Luma([to_u8(0.55 + 0.45 * brick_height(x, y))])
    });
    let metal = RgbImage::from_fn(SIZE, SIZE, |x, y| {
        // Brushed along X: noise stretched 16:1.
        let streak = noise(x / 16, y, 64, 2, 5);
        Rgb([
            to_u8(0.95 - 0.05 * streak),
            to_u8(0.78 - 0.05 * streak),
            to_u8(0.35),
        ])
    });
    let metal_metallic = GrayImage::from_fn(SIZE, SIZE, |_, _| image::Luma([255]));
    let metal_roughness = GrayImage::from_fn(SIZE, SIZE, |x, y| {
        image::Luma([to_u8(0.2 + 0.25 * noise(x / 16, y, 64, 2, 9))])
    });
    vec![
        (
            "textures/ground_albedo.png",
            encode(ground, ImageFormat::Png),
        ),
        (
            "textures/ground_normal.png",
            encode(normal_map(ground_height, 24.0), ImageFormat::Png),
        ),
        (
            "textures/ground_MetallicSmoothness.png",
            encode(ground_ms, ImageFormat::Png),
        ),
        (
            "textures/brick_albedo.jpg",
            encode(bricks, ImageFormat::Jpeg),
        ),
        (
            "textures/brick_normal.png",
            encode(normal_map(brick_height, 2.0), ImageFormat::Png),
        ),
        ("textures/brick_ao.png", encode(brick_ao, ImageFormat::Png)),
        ("textures/metal_albedo.png", encode(metal, ImageFormat::Png)),
        (
            "textures/metal_metallic.png",
            encode(metal_metallic, ImageFormat::Png),
        ),
        (
            "textures/metal_roughness.png",
            encode(metal_roughness, ImageFormat::Png),
        ),
    ]
    .into_iter()
    .chain(
        STAR_FACES
            .iter()
            .enumerate()
            .map(|(face, &name)| (name, encode(star_face(face as u32), ImageFormat::Png))),
    )
    .collect()
}

/// The night sky's cube faces under the original's names (the sky file's `skybox` folder).
const STAR_FACES: [&str; 6] = [
    "stars/right.png",
    "stars/left.png",
    "stars/top.png",
    "stars/bottom.png",
    "stars/front.png",
    "stars/back.png",
];

/// One face of a star field: about 1.2% of texels hold a star, brightness falling as a power law (many
/// faint, few bright), colour from warm to cool.
fn star_face(face: u32) -> RgbImage {
    const STARS: u32 = 128;
    RgbImage::from_fn(STARS, STARS, |x, y| {
        let (x, y) = (x as i32, y as i32);
        if hash(x, y, 100 + face) > 0.012 {
            return Rgb([0, 0, 0]);
        }
        let brightness = 0.08 + 0.92 * hash(x, y, 200 + face).powi(8);
        let warmth = hash(x, y, 300 + face);
        Rgb([
            to_u8(brightness * (0.8 + 0.3 * warmth)),
            to_u8(brightness * (0.85 + 0.1 * warmth)),
            to_u8(brightness * (1.1 - 0.3 * warmth)),
        ])
    })
}

/// Writes the generated textures into `dir`.
pub fn write_textures(dir: &Path) -> std::io::Result<()> {
    for (relative, bytes) in textures() {
        let path = dir.join(relative);
        std::fs::create_dir_all(path.parent().expect("relative paths have a folder"))?;
        std::fs::write(path, bytes)?;
    }
    Ok(())
}

/// Newest modification time of any file under `dir`.
fn newest(dir: &Path) -> std::io::Result<std::time::SystemTime> {
    let mut newest = std::time::SystemTime::UNIX_EPOCH;
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let time = match entry.file_type()?.is_dir() {
            true => newest_or_epoch(&entry.path()),
            false => entry.metadata()?.modified()?,
        };
        newest = newest.max(time);
    }
    Ok(newest)
}

fn newest_or_epoch(dir: &Path) -> std::time::SystemTime {
    newest(dir).unwrap_or(std::time::SystemTime::UNIX_EPOCH)
}

/// Whether `pack` is missing, older than any demo source file or older than the running program (a
/// new build may bake differently, e.g. a changed terrain recipe; the bake cache makes the rebake of
/// what did not change cheap). A cheap pre-check: bake is deterministic, so a spurious rebake only
/// costs time.
pub fn needs_bake(pack: &Path) -> bool {
    let program = std::env::current_exe()
        .and_then(std::fs::metadata)
        .and_then(|m| m.modified())
        .unwrap_or(std::time::SystemTime::UNIX_EPOCH);
    match std::fs::metadata(pack).and_then(|m| m.modified()) {
        Ok(built) => newest_or_epoch(&demo_dir()).max(program) > built,
        Err(_) => true,
    }
}
