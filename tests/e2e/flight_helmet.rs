//! FlightHelmet: one sub-mesh per material, one BC texture per source image, and per-role BC quality
//! measured by decoding the pack's blocks (bcdec_rs, independent of our encoder) against the source PNGs.

use crate::common;

use formats::pack::{Pack, TextureFormat};

/// Minimum PSNR (dB) of mip 0 against the source, per format, at `--quality release`. Albedo's 38 dB is
/// the bar; the others sit a little under what was measured when they were set (see the printout).
fn threshold(format: TextureFormat) -> f64 {
    match format {
        TextureFormat::Bc7RgbaUnormSrgb => 38.0,
        TextureFormat::Bc7RgbaUnorm => 38.0,
        TextureFormat::Bc5RgUnorm => 36.0,
        TextureFormat::Bc4RUnorm => 40.0,
        TextureFormat::Bc1RgbaUnormSrgb | TextureFormat::Bc3RgbaUnormSrgb => {
            unreachable!("bake passes BC1 and BC3 through from DDS only")
        }
    }
}

/// Decodes mip 0 of a BC texture to 4 bytes per texel (missing channels 0, alpha 255 for BC4/BC5).
fn decode(format: TextureFormat, width: u32, height: u32, blocks: &[u8]) -> Vec<[u8; 4]> {
    let (bw, bh) = (width.div_ceil(4) as usize, height.div_ceil(4) as usize);
    let mut out = vec![[0u8, 0, 0, 255]; bw * 4 * bh * 4];
    let block_bytes = format.block_bytes() as usize;
    for (b, block) in blocks.chunks_exact(block_bytes).enumerate() {
        let (bx, by) = (b % bw, b / bw);
        let mut texels = [[0u8, 0, 0, 255]; 16];
        match format {
            TextureFormat::Bc7RgbaUnormSrgb
            | TextureFormat::Bc7RgbaUnorm
            | TextureFormat::Bc1RgbaUnormSrgb
            | TextureFormat::Bc3RgbaUnormSrgb => {
                let mut rgba = [0u8; 64];
                match format {
                    TextureFormat::Bc1RgbaUnormSrgb => bcdec_rs::bc1(block, &mut rgba, 16),
                    TextureFormat::Bc3RgbaUnormSrgb => bcdec_rs::bc3(block, &mut rgba, 16),
                    _ => bcdec_rs::bc7(block, &mut rgba, 16),
                }
                for (t, px) in texels.iter_mut().enumerate() {
                    px.copy_from_slice(&rgba[t * 4..t * 4 + 4]);
                }
            }
            TextureFormat::Bc5RgUnorm => {
                let mut rg = [0u8; 32];
                bcdec_rs::bc5(block, &mut rg, 8, false);
                for (t, px) in texels.iter_mut().enumerate() {
                    px[..2].copy_from_slice(&rg[t * 2..t * 2 + 2]);
                }
            }
            TextureFormat::Bc4RUnorm => {
                let mut r = [0u8; 16];
                bcdec_rs::bc4(block, &mut r, 4, false);
                for (t, px) in texels.iter_mut().enumerate() {
                    px[0] = r[t];
                }
            }
        }
        for (t, px) in texels.into_iter().enumerate() {
            out[(by * 4 + t / 4) * bw * 4 + bx * 4 + t % 4] = px;
        }
    }
    let padded_width = bw * 4;
    (0..height as usize)
        .flat_map(|y| (0..width as usize).map(move |x| (y, x)))
        .map(|(y, x)| out[y * padded_width + x])
        .collect()
}

fn psnr(a: &[[u8; 4]], b: &[[u8; 4]], channels: usize) -> f64 {
    let mut sum = 0.0;
    for (x, y) in a.iter().zip(b) {
        for c in 0..channels {
            let d = f64::from(x[c]) - f64::from(y[c]);
            sum += d * d;
        }
    }
    let mse = sum / (a.len() * channels) as f64;
    if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (255.0f64 * 255.0 / mse).log10()
    }
}

#[test]
fn flight_helmet_bakes_per_material_with_bc_quality_per_role() {
    let model = common::testdata("gltf/bevy/assets/models/FlightHelmet/FlightHelmet.gltf");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("helmet.pack");
    let summary = common::bake(&model, &out, 2, bake::Quality::Release);
    println!("{summary}");
    let pack = Pack::open(&out).unwrap();
    pack.verify_contents().unwrap();
    let m = pack.manifest();

    let gltf: serde_json::Value = serde_json::from_slice(&std::fs::read(&model).unwrap()).unwrap();
    let source_images = gltf["images"].as_array().unwrap().len();
    let source_materials = gltf["materials"].as_array().unwrap().len();
    assert_eq!(source_materials, 6);
    assert_eq!(m.materials.len(), source_materials);
    // Six nodes, each with its own glTF mesh of one material: an object, a mesh and a sub-mesh each.
    let source_meshes = gltf["meshes"].as_array().unwrap().len();
    assert_eq!(source_meshes, 6);
    assert_eq!(m.meshes.len(), source_meshes, "one pack mesh per glTF mesh");
    assert_eq!(m.objects.len(), 6, "one object per node");
    let submeshes: usize = m.meshes.iter().map(|mesh| mesh.submeshes.len()).sum();
    assert_eq!(submeshes, 6, "one sub-mesh per material");
    assert_eq!(
        m.textures.len(),
        source_images,
        "one BC texture per source texture"
    );

    for texture in &m.textures {
        let source = image::open(model.with_file_name(&texture.name))
            .unwrap()
            .to_rgba8();
        assert_eq!(
            (source.width(), source.height()),
            (texture.width, texture.height)
        );
        let reference: Vec<[u8; 4]> = source.pixels().map(|p| p.0).collect();
        let decoded = decode(
            texture.format,
            texture.width,
            texture.height,
            pack.mip(texture, 0).unwrap(),
        );
        let channels = match texture.format {
            TextureFormat::Bc4RUnorm => 1,
            TextureFormat::Bc5RgUnorm => 2,
            _ if texture.has_alpha => 4,
            _ => 3,
        };
        let db = psnr(&reference, &decoded, channels);
        println!(
            "{:<60} {:?} {db:.2} dB (threshold {})",
            texture.name,
            texture.format,
            threshold(texture.format)
        );
        assert!(
            db >= threshold(texture.format),
            "{}: {db:.2} dB",
            texture.name
        );
    }
}
