//! Windows-made scenes: a texture referenced as `.\Textures\Crate.PNG` while the disk holds
//! `textures/crate.png` bakes, with a warning naming both spellings.

use crate::common;

#[test]
fn case_only_mismatches_bake_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("textures")).unwrap();
    image::RgbaImage::from_pixel(8, 8, image::Rgba([200, 100, 50, 255]))
        .save(dir.path().join("textures/crate.png"))
        .unwrap();
    std::fs::write(
        dir.path().join("crate.json"),
        r#"{"name":"Crate","components":{"Transform":{"position":[0,0,0],"rotation":[0,0,0],"scale":[1,1,1]},
            "MeshFilter":{"shape":"cube"},
            "MeshRenderer":{"material":{"textures":{"material.albedo":".\\Textures\\Crate.PNG"}},"shader":"pbr","drawmode":"triangles"}}}"#,
    )
    .unwrap();
    std::fs::write(
        dir.path().join("scene.json"),
        r#"{"objects":{"Crate":".\\CRATE.json"}}"#,
    )
    .unwrap();
    let summary = common::bake(
        &dir.path().join("scene.json"),
        &dir.path().join("out.pack"),
        1,
        bake::Quality::Fast,
    );
    assert!(summary.textures == 1, "the texture was found");
    for (written, found) in [
        ("Textures/Crate.PNG", "textures/crate.png"),
        ("CRATE.json", "crate.json"),
    ] {
        assert!(
            summary
                .warnings
                .iter()
                .any(|w| w.contains(written) && w.contains(found) && w.contains("by case only")),
            "{written} -> {found}: {:?}",
            summary.warnings
        );
    }
}
