use std::path::{Path, PathBuf};
use std::time::Instant;

use image::{DynamicImage, GrayAlphaImage, Rgb, RgbImage, Rgba, RgbaImage};

use super::*;

const HELMET: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../shared/testdata/gltf/bevy/assets/models/FlightHelmet/FlightHelmet_Materials_"
);
const MATERIALS: [&str; 5] = [
    "GlassPlasticMat",
    "LeatherPartsMat",
    "LensesMat",
    "MetalPartsMat",
    "RubberWoodMat",
];

fn helmet(material: &str, kind: &str) -> Vec<u8> {
    std::fs::read(format!("{HELMET}{material}_{kind}.png")).unwrap()
}

/// PSNR in dB over the listed RGBA8 channels.
fn psnr(a: &[u8], b: &[u8], channels: &[usize]) -> f64 {
    let (mut sum, mut count) = (0.0, 0.0);
    for (pa, pb) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        for &c in channels {
            sum += (f64::from(pa[c]) - f64::from(pb[c])).powi(2);
            count += 1.0;
        }
    }
    10.0 * (255.0f64.powi(2) / (sum / count).max(1e-12)).log10()
}

/// Deterministic pseudo-random bytes (xorshift), for synthetic images.
fn noise(len: usize, mut state: u32) -> Vec<u8> {
    (0..len)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            (state >> 24) as u8
        })
        .collect()
}

/// For each role: (source kind, compared source channels -> decoded channels, Fast and Release
/// thresholds in dB, a little under the lowest measured value over the five materials).
#[test]
fn psnr_per_role_and_quality_on_flight_helmet() {
    type Case = (Role, &'static str, &'static [(usize, usize)], [f64; 2]);
    let cases: [Case; 4] = [
        (
            Role::Albedo,
            "BaseColor",
            &[(0, 0), (1, 1), (2, 2)],
            [47.0, 47.0],
        ),
        (Role::Normal, "Normal", &[(0, 0), (1, 1)], [42.0, 42.0]),
        (
            Role::Orm,
            "OcclusionRoughMetal",
            &[(0, 0), (1, 1), (2, 2)],
            [41.0, 42.5],
        ),
        (
            Role::Mask { channel: 1 },
            "OcclusionRoughMetal",
            &[(1, 0)],
            [46.5, 46.5],
        ),
    ];
    for (role, kind, channels, thresholds) in cases {
        for (quality, threshold) in [Quality::Fast, Quality::Release]
            .into_iter()
            .zip(thresholds)
        {
            let (mut worst, mut seconds) = (f64::INFINITY, 0.0);
            for material in MATERIALS {
                let bytes = helmet(material, kind);
                let source = decode(&bytes, &Limits::default()).unwrap().to_rgba8();
                let start = Instant::now();
                let texture = encode_bytes(&bytes, role, quality, &Limits::default()).unwrap();
                seconds += start.elapsed().as_secs_f64();
                let decoded = decode_mip(texture.format, &texture.mips[0]);
                // Alpha counts where it is stored; move the compared source channels to where
                // the format stores them.
                let mut channels = channels.to_vec();
                if texture.has_alpha {
                    channels.push((3, 3));
                }
                let mut expected = vec![0u8; decoded.len()];
                for (e, s) in expected.chunks_exact_mut(4).zip(source.chunks_exact(4)) {
                    for &(from, to) in &channels {
                        e[to] = s[from];
                    }
                }
                let to: Vec<usize> = channels.iter().map(|&(_, to)| to).collect();
                let db = psnr(&expected, &decoded, &to);
                println!("{role:?} {quality:?} {material}: {db:.2} dB");
                worst = worst.min(db);
            }
            println!("{role:?} {quality:?}: worst {worst:.2} dB, {seconds:.3} s for 5 textures");
            assert!(
                worst >= threshold,
                "{role:?} {quality:?}: {worst:.2} < {threshold} dB"
            );
        }
    }
}

#[test]
fn srgb_round_trips_every_8_bit_value() {
    for v in 0..=255u8 {
        let linear = srgb_to_linear(Vec3::splat(f32::from(v) / 255.0)).x;
        assert_eq!((linear_to_srgb(linear) * 255.0).round() as u8, v);
    }
}

#[test]
fn sixteen_bit_albedo_keeps_its_precision() {
    // Two values that round to the same 8-bit code must stay distinct in linear light.
    let image = image::ImageBuffer::from_fn(2, 1, |x, _| Rgb([1000 + x as u16; 3]));
    let level = filter_space(&DynamicImage::ImageRgb16(image), Role::Albedo);
    assert!(level.texels[1].x > level.texels[0].x);
}

#[test]
fn checker_is_filtered_in_linear_light() {
    let checker = RgbImage::from_fn(
        2,
        2,
        |x, y| Rgb([if (x + y) % 2 == 0 { 0 } else { 255 }; 3]),
    );
    let texture = process(
        &DynamicImage::ImageRgb8(checker),
        Role::Albedo,
        Quality::Release,
    )
    .unwrap();
    // The 2x2 source is first resampled to a 4x4 base (block-aligned); its 1x1 mip is the mean.
    let texel = decode_mip(texture.format, texture.mips.last().unwrap());
    println!("1x1 mip of a black/white checker: {texel:?}");
    // Linear 0.5 is sRGB 187.5; averaging the sRGB codes would give 128.
    for &c in &texel[..3] {
        assert!((186..=190).contains(&c), "{texel:?}");
    }
}

#[test]
fn mip_chains_go_down_to_1x1() {
    // Each chain starts with the source size rounded up to whole 4x4 blocks.
    type Chain = (u32, u32, &'static [(u32, u32)]);
    let chains: [Chain; 3] = [
        (1, 1, &[(4, 4), (2, 2), (1, 1)]),
        (3, 5, &[(4, 8), (2, 4), (1, 2), (1, 1)]),
        (
            512,
            256,
            &[
                (512, 256),
                (256, 128),
                (128, 64),
                (64, 32),
                (32, 16),
                (16, 8),
                (8, 4),
                (4, 2),
                (2, 1),
                (1, 1),
            ],
        ),
    ];
    for (width, height, sizes) in chains {
        let image =
            RgbaImage::from_raw(width, height, noise((width * height * 4) as usize, 7)).unwrap();
        for role in [
            Role::Albedo,
            Role::Normal,
            Role::Mask { channel: 3 },
            Role::Orm,
        ] {
            let texture = process(
                &DynamicImage::ImageRgba8(image.clone()),
                role,
                Quality::Fast,
            )
            .unwrap();
            let got: Vec<_> = texture.mips.iter().map(|m| (m.width, m.height)).collect();
            assert_eq!(got, sizes, "{role:?} {width}x{height}");
            for mip in &texture.mips {
                let blocks = mip.width.div_ceil(4) * mip.height.div_ceil(4);
                assert_eq!(
                    mip.data.len(),
                    blocks as usize * texture.format.block_bytes()
                );
            }
        }
    }
}

#[test]
fn a_4096_square_texture_encodes() {
    let image = image::GrayImage::from_fn(4096, 4096, |x, y| image::Luma([(x ^ y) as u8]));
    let start = Instant::now();
    let texture = process(
        &DynamicImage::ImageLuma8(image),
        Role::Mask { channel: 0 },
        Quality::Fast,
    )
    .unwrap();
    println!("4096x4096 mask: {:.2} s", start.elapsed().as_secs_f64());
    assert_eq!(texture.mips.len(), 13);
    assert_eq!(texture.mips[0].data.len(), 1024 * 1024 * 8);
}

#[test]
fn odd_and_even_filters_preserve_the_mean() {
    for (width, height) in [(7, 5), (6, 4), (1, 9), (5, 1)] {
        let texels = noise((width * height) as usize, width * 31 + height)
            .into_iter()
            .map(|v| Vec4::splat(f32::from(v) / 255.0))
            .collect();
        let level = Level {
            width,
            height,
            texels,
        };
        let next = mips::downsample(&level, false);
        let mean = |l: &Level| {
            l.texels.iter().map(|t| f64::from(t.x)).sum::<f64>() / l.texels.len() as f64
        };
        assert!(
            (mean(&level) - mean(&next)).abs() < 1e-5,
            "{width}x{height}"
        );
    }
}

#[test]
fn normal_mips_stay_unit_length() {
    let image = decode(&helmet("LeatherPartsMat", "Normal"), &Limits::default()).unwrap();
    for level in mips::chain(filter_space(&image, Role::Normal), true) {
        for t in &level.texels {
            assert!(
                (t.truncate().length() - 1.0).abs() < 1e-5,
                "{t} in {}x{}",
                level.width,
                level.height
            );
        }
    }
    // The stored X, Y must leave room for the shader's Z = sqrt(1 - x^2 - y^2).
    let texture = process(&image, Role::Normal, Quality::Fast).unwrap();
    for mip in &texture.mips {
        for t in decode_mip(texture.format, mip).chunks_exact(4) {
            let [x, y] = [t[0], t[1]].map(|c| f32::from(c) / 255.0 * 2.0 - 1.0);
            assert!(x * x + y * y < 1.05, "{t:?}");
        }
    }
}

#[test]
fn metallic_smoothness_becomes_orm() {
    // (metallic, smoothness) per texel, one 4x4 block of four constant 2x2 quadrants.
    let values = [(0u8, 255u8), (255, 0), (200, 64), (32, 160)];
    let image = RgbaImage::from_fn(4, 4, |x, y| {
        let (m, s) = values[(y / 2 * 2 + x / 2) as usize];
        Rgba([m, 99, 17, s])
    });
    let texture = process(
        &DynamicImage::ImageRgba8(image),
        Role::MetallicSmoothness,
        Quality::Release,
    )
    .unwrap();
    assert_eq!(
        (texture.format, texture.has_alpha),
        (BcFormat::Bc7Linear, false)
    );
    let decoded = decode_mip(texture.format, &texture.mips[0]);
    for (i, t) in decoded.chunks_exact(4).enumerate() {
        let (m, s) = values[i / 8 * 2 + i % 4 / 2];
        let expected = [255, 255 - s, m, 255];
        let close = t.iter().zip(expected).all(|(&a, b)| a.abs_diff(b) <= 3);
        assert!(close, "texel {i}: {t:?}, expected {expected:?}");
    }
}

#[test]
fn output_does_not_depend_on_thread_count() {
    let bytes = helmet("LensesMat", "BaseColor");
    let image = decode(&bytes, &Limits::default()).unwrap();
    let odd =
        DynamicImage::ImageRgba8(RgbaImage::from_raw(333, 201, noise(333 * 201 * 4, 3)).unwrap());
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            [
                process(&image, Role::Albedo, Quality::Fast).unwrap(),
                process(&odd, Role::Normal, Quality::Fast).unwrap(),
                process(&odd, Role::Emissive, Quality::Fast).unwrap(),
            ]
        })
    };
    let one = run(1);
    assert!(one[0].has_alpha, "the lenses have alpha");
    assert_eq!(one, run(2));
}

fn files_under(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files_under(&path, out);
        } else {
            out.push(path);
        }
    }
}

#[test]
fn malformed_corpus_never_panics() {
    let root = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/testdata/malformed"
    ));
    let mut files = Vec::new();
    files_under(&root.join("png"), &mut files);
    files_under(&root.join("jpeg"), &mut files);
    files.sort();
    let (mut ok, mut err, mut panicked) = (0, 0, Vec::new());
    for path in &files {
        let bytes = std::fs::read(path).unwrap();
        let result = std::panic::catch_unwind(|| {
            encode_bytes(&bytes, Role::Albedo, Quality::Fast, &Limits::default())
        });
        match result {
            Ok(Ok(_)) => ok += 1,
            Ok(Err(e)) => {
                println!("{}: {e}", path.display());
                err += 1;
            }
            Err(_) => panicked.push(path.clone()),
        }
    }
    println!(
        "malformed corpus: {} files, {ok} Ok, {err} Err",
        files.len()
    );
    assert!(panicked.is_empty(), "panicked on {panicked:?}");
    assert!(ok > 100 && err > 10, "{ok} Ok, {err} Err");
}

/// A PNG whose valid header claims `width` x `height` RGBA8 pixels, followed by a token IDAT.
fn png_header(width: u32, height: u32) -> Vec<u8> {
    fn crc32(bytes: &[u8]) -> u32 {
        let mut crc = !0u32;
        for &b in bytes {
            crc ^= u32::from(b);
            for _ in 0..8 {
                crc = (crc >> 1) ^ (0xEDB8_8320 & (crc & 1).wrapping_neg());
            }
        }
        !crc
    }
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend(width.to_be_bytes());
    ihdr.extend(height.to_be_bytes());
    ihdr.extend([8, 6, 0, 0, 0]);
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    png.extend(13u32.to_be_bytes());
    png.extend(&ihdr);
    png.extend(crc32(&ihdr).to_be_bytes());
    let idat = b"IDAT\x78\x9c\x03\x00\x00\x00\x00\x01";
    png.extend(10u32.to_be_bytes());
    png.extend(idat);
    png.extend(crc32(idat).to_be_bytes());
    png.extend(0u32.to_be_bytes());
    png.extend(b"IEND");
    png.extend(crc32(b"IEND").to_be_bytes());
    png
}

#[test]
fn limits_and_bad_inputs_are_clear_errors() {
    let huge = decode(&png_header(100_000, 100_000), &Limits::default()).unwrap_err();
    assert!(matches!(huge, TextureError::TooLarge { .. }), "{huge:?}");
    assert_eq!(
        huge.to_string(),
        "image is 100000x100000 pixels, larger than the 16384x16384 limit"
    );

    // Within the dimension limits but over the memory budget (a decompression bomb's shape).
    let small_budget = Limits {
        max_alloc: 512 << 10,
        ..Limits::default()
    };
    let mut bomb = Vec::new();
    DynamicImage::ImageRgb8(RgbImage::new(1024, 1024))
        .write_to(
            &mut std::io::Cursor::new(&mut bomb),
            image::ImageFormat::Png,
        )
        .unwrap();
    println!("bomb: {} bytes of PNG for 3 MiB of pixels", bomb.len());
    let bomb = decode(&bomb, &small_budget).unwrap_err();
    assert!(matches!(bomb, TextureError::MemoryLimit { .. }), "{bomb:?}");
    let real = decode(&helmet("RubberWoodMat", "BaseColor"), &small_budget).err();
    assert!(
        matches!(real, Some(TextureError::MemoryLimit { .. })),
        "{real:?}"
    );

    let truncated = helmet("RubberWoodMat", "BaseColor")[..5000].to_vec();
    let message = decode(&truncated, &Limits::default())
        .unwrap_err()
        .to_string();
    println!("truncated PNG: {message}");
    assert!(message.starts_with("PNG decode failed: ") && !message.contains("Format error"));

    let unsupported = decode(b"GIF89a....", &Limits::default()).unwrap_err();
    assert_eq!(
        unsupported.to_string(),
        "unsupported image format (expected PNG, JPEG or DDS)"
    );

    let image = DynamicImage::ImageRgb8(RgbImage::new(4, 4));
    let channel = process(&image, Role::Mask { channel: 4 }, Quality::Fast).unwrap_err();
    assert!(matches!(channel, TextureError::MaskChannel(4)));
    let empty = process(
        &DynamicImage::ImageRgb8(RgbImage::new(0, 3)),
        Role::Albedo,
        Quality::Fast,
    );
    assert!(matches!(empty, Err(TextureError::Empty { .. })));
}

#[test]
fn grey_alpha_and_float_sources_are_accepted() {
    let grey_alpha = GrayAlphaImage::from_raw(3, 3, noise(18, 5)).unwrap();
    let texture = process(
        &DynamicImage::ImageLumaA8(grey_alpha),
        Role::Albedo,
        Quality::Fast,
    )
    .unwrap();
    assert!(texture.has_alpha);
    let texture = process(
        &DynamicImage::ImageLumaA8(GrayAlphaImage::new(3, 3)),
        Role::Emissive,
        Quality::Fast,
    )
    .unwrap();
    assert!(!texture.has_alpha, "emissive is opaque");

    // NaN and infinities from float sources are clamped, not propagated.
    let float =
        image::Rgba32FImage::from_fn(5, 3, |x, _| Rgba([f32::NAN, f32::INFINITY, -1.0, x as f32]));
    for role in [Role::Albedo, Role::Normal, Role::Orm] {
        process(
            &DynamicImage::ImageRgba32F(float.clone()),
            role,
            Quality::Fast,
        )
        .unwrap();
    }
}
