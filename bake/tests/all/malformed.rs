//! Hostile input corpora (../shared/testdata/malformed): every glTF as a model, every PNG and JPEG as the
//! texture of a one-object scene. Each bake runs as its own process under a memory cap and a time limit,
//! and must end in a clean error (exit 1, a message naming the file) or a pack that verifies. A panic, a
//! crash, a hang or running out of the cap fails the test.

use crate::corpus;

use std::time::Duration;

use corpus::{bake_capped, files, run_all, testdata};

const TIME_LIMIT: Duration = Duration::from_secs(60);

#[test]
fn malformed_gltf_gives_clean_errors_or_sane_packs() {
    let mut inputs = Vec::new();
    for corpus in [
        "malformed/gltf-validator",
        "malformed/gltf-assimp",
        "malformed/gltf-tinygltf",
    ] {
        inputs.extend(files(&testdata(corpus), &["gltf", "glb"]));
    }
    assert!(inputs.len() > 250, "found only {} glTF files", inputs.len());
    let dir = tempfile::tempdir().unwrap();
    let (baked, rejected) = run_all(&inputs, |i, input| {
        let name = input.file_name().unwrap_or_default().to_string_lossy();
        bake_capped(
            input,
            &name,
            &dir.path().join(format!("{i}.pack")),
            TIME_LIMIT,
        )
    });
    println!(
        "{} glTF inputs: {baked} baked, {rejected} rejected cleanly",
        inputs.len()
    );
}

#[test]
fn malformed_images_give_clean_errors_or_sane_packs() {
    let mut inputs = files(&testdata("malformed/png"), &["png"]);
    inputs.extend(files(&testdata("malformed/jpeg"), &["jpg", "jpeg"]));
    assert!(inputs.len() > 150, "found only {} images", inputs.len());
    let dir = tempfile::tempdir().unwrap();
    let (baked, rejected) = run_all(&inputs, |i, image| {
        let root = dir.path().join(format!("scene{i}"));
        std::fs::create_dir_all(&root).unwrap();
        let ext = image.extension().unwrap().to_string_lossy();
        std::fs::copy(image, root.join(format!("texture.{ext}"))).unwrap();
        let object = format!(
            r#"{{"name":"Ball","components":{{"Transform":{{"position":[0,0,0],"rotation":[0,0,0],"scale":[1,1,1]}},"MeshFilter":{{"shape":"sphere"}},"MeshRenderer":{{"material":{{"textures":{{"material.albedo":"./texture.{ext}"}}}}}}}}}}"#
        );
        std::fs::write(root.join("ball.json"), object).unwrap();
        std::fs::write(
            root.join("scene.json"),
            r#"{"objects":{"Ball":"./ball.json"}}"#,
        )
        .unwrap();
        bake_capped(
            &root.join("scene.json"),
            &format!("texture.{ext}"),
            &root.join("out.pack"),
            TIME_LIMIT,
        )
    });
    println!(
        "{} images: {baked} baked, {rejected} rejected cleanly",
        inputs.len()
    );
    assert!(
        rejected >= 14,
        "PngSuite's 14 corrupt x*.png files must be rejected (rejected {rejected})"
    );
}

/// Errors in what the importer reads are refused with a message that says which rule broke (the glTF
/// validator's code for each file is in its .report.json beside it).
#[test]
fn structural_gltf_errors_are_refused() {
    let cases = [
        ("node/node_loop.gltf", "cycle"),
        ("node/node_parent_override.gltf", "more than one parent"),
        ("node/matrix_trs.gltf", "both a matrix and TRS"),
        ("node/rotation_non_unit.gltf", "not a unit quaternion"),
        // Its first error found is the extra parent (it also lists a non-root in its scene).
        ("node/node_loop_scene.gltf", "more than one parent"),
        ("glb/chunk_too_big.glb", "GLB"),
        ("glb/two_empty_bin_chunks.glb", "BIN"),
        ("glb/unaligned_chunk.glb", "not a multiple of 4"),
        ("asset/1_0_version.gltf", "is not 2.x"),
        ("asset/min_version_invalid.gltf", "minVersion"),
        ("buffer_view/invalid_stride_multiple.gltf", "byteStride"),
        ("buffer_view/invalid_stride_too_big.gltf", "byteStride"),
        ("mesh_data/joints_no_weights.gltf", "bufferView"),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (file, expected) in cases {
        let input = testdata("malformed/gltf-validator/test/base/data").join(file);
        let options = bake::BakeOptions {
            threads: Some(1),
            quality: bake::Quality::Fast,
            ..Default::default()
        };
        let error = bake::bake(&input, &dir.path().join("out.pack"), &options)
            .expect_err(file)
            .to_string();
        assert!(
            error.contains(expected),
            "{file}: expected {expected:?} in {error:?}"
        );
    }
}
