//! The same content through different containers bakes identically, and a bake's bytes do not depend on
//! the thread count.

use crate::common;

use formats::pack::Pack;

fn dump(pack: &std::path::Path) -> String {
    bake::dump::to_text(&Pack::open(pack).unwrap(), false)
}

#[test]
fn box_textured_containers_dump_identically() {
    let dir = tempfile::tempdir().unwrap();
    let base = "gltf/assimp/test/models/glTF2";
    let dumps: Vec<String> = [
        "BoxTextured-glTF/BoxTextured.gltf",
        "BoxTextured-glTF-Binary/BoxTextured.glb",
        "BoxTextured-glTF-Embedded/BoxTextured.gltf",
    ]
    .iter()
    .enumerate()
    .map(|(i, model)| {
        let out = dir.path().join(format!("box{i}.pack"));
        common::bake(
            &common::testdata(&format!("{base}/{model}")),
            &out,
            2,
            bake::Quality::Fast,
        );
        dump(&out)
    })
    .collect();
    assert!(
        dumps[0].contains("textures 1") && dumps[0].contains("materials 1"),
        "{}",
        dumps[0]
    );
    assert_eq!(dumps[0], dumps[1], ".gltf and .glb differ");
    assert_eq!(dumps[0], dumps[2], ".gltf and embedded differ");
}

#[test]
fn bytes_are_identical_across_thread_counts() {
    let dir = tempfile::tempdir().unwrap();
    let scene = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets_src/demo/scene.json");
    let model = common::testdata("gltf/bevy/assets/models/FlightHelmet/FlightHelmet.gltf");
    for (name, input) in [("demo", scene), ("helmet", model)] {
        let one = dir.path().join(format!("{name}-1.pack"));
        let two = dir.path().join(format!("{name}-2.pack"));
        common::bake(&input, &one, 1, bake::Quality::Fast);
        common::bake(&input, &two, 2, bake::Quality::Fast);
        let (a, b) = (std::fs::read(&one).unwrap(), std::fs::read(&two).unwrap());
        assert!(a.len() > 4096, "{name}: pack is suspiciously small");
        assert!(a == b, "{name}: --threads 1 and --threads 2 differ");
    }
}
