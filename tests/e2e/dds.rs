//! DDS textures in a scene: BC1 (what the original's `nvcompress -color -bc1` wrote) passes through with
//! its blocks byte-identical in the pack, and the runtime renders it.

use crate::common;

use ddsfile::{AlphaMode, D3D10ResourceDimension, Dds, DxgiFormat, NewDxgiParams};
use formats::pack::{Pack, TextureFormat};

#[test]
fn bc1_dds_blocks_reach_the_pack_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let mut dds = Dds::new_dxgi(NewDxgiParams {
        height: 64,
        width: 128,
        depth: None,
        format: DxgiFormat::BC1_UNorm,
        mipmap_levels: Some(8),
        array_layers: None,
        caps2: None,
        is_cubemap: false,
        resource_dimension: D3D10ResourceDimension::Texture2D,
        alpha_mode: AlphaMode::Straight,
    })
    .unwrap();
    for (i, b) in dds.data.iter_mut().enumerate() {
        *b = (i * 31 % 253) as u8;
    }
    let mut file = Vec::new();
    dds.write(&mut file).unwrap();
    std::fs::create_dir_all(dir.path().join("textures")).unwrap();
    std::fs::write(dir.path().join("textures/Crate.dds"), &file).unwrap();
    std::fs::write(
        dir.path().join("crate.json"),
        r#"{"name":"Crate","components":{"Transform":{"position":[0,0.5,0],"rotation":[0,0,0],"scale":[1,1,1]},
            "MeshFilter":{"shape":"cube"},
            "MeshRenderer":{"material":{"textures":{"material.albedo":".\\textures\\Crate.dds"}},"shader":"pbr","drawmode":"triangles"}},
            "isDeferred":true}"#,
    )
    .unwrap();
    std::fs::write(
        dir.path().join("scene.json"),
        r#"{"objects":{"Crate":".\\crate.json"}}"#,
    )
    .unwrap();
    let out = dir.path().join("crate.pack");
    common::bake(&dir.path().join("scene.json"), &out, 1, bake::Quality::Fast);

    let pack = Pack::open(&out).unwrap();
    let texture = &pack.manifest().textures[0];
    assert_eq!(
        (
            texture.format,
            texture.width,
            texture.height,
            texture.mips.len()
        ),
        (TextureFormat::Bc1RgbaUnormSrgb, 128, 64, 8)
    );
    let stored: Vec<u8> = (0..texture.mips.len())
        .flat_map(|level| pack.mip(texture, level).unwrap().to_vec())
        .collect();
    assert!(stored == dds.data, "the pack's BC1 blocks are the file's");

    // The runtime uploads and samples the BC1 blocks.
    common::render_finite(&pack, "0,1,3,0,-15", (64, 64));
}
