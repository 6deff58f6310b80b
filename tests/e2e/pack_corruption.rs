//! A real baked pack, truncated at many lengths and with random bytes flipped: the reader returns an
//! error or valid data every time, never panics.

use crate::common;

use formats::pack::Pack;

/// Reproducible xorshift.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

/// Uses everything a loader would touch.
fn exercise(pack: &Pack<&[u8]>) {
    let _ = pack.verify_contents();
    let m = pack.manifest();
    for mesh in &m.meshes {
        let _ = pack.vertices(mesh);
        pack.indices_u32(mesh).unwrap();
    }
    for texture in &m.textures {
        for level in 0..texture.mips.len() {
            pack.mip(texture, level).unwrap();
        }
    }
    let _ = bake::dump::to_text(pack, true);
}

#[test]
fn truncated_and_corrupted_packs_never_panic() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("box.pack");
    let model =
        common::testdata("gltf/assimp/test/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb");
    common::bake(&model, &out, 2, bake::Quality::Fast);
    let bytes = std::fs::read(&out).unwrap();
    exercise(&Pack::from_bytes(bytes.as_slice()).unwrap());

    let mut truncations = 0;
    for len in (0..bytes.len())
        .step_by(97)
        .chain(bytes.len() - 64..bytes.len())
    {
        assert!(
            Pack::from_bytes(&bytes[..len]).is_err(),
            "truncated to {len} bytes was accepted"
        );
        truncations += 1;
    }
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let (mut rejected, mut accepted) = (0, 0);
    let manifest_start = bytes.len() - 2048.min(bytes.len() / 4);
    for round in 0..4000 {
        let mut corrupt = bytes.clone();
        for _ in 0..1 + rng.next() % 3 {
            let at = match round % 2 {
                0 => manifest_start + (rng.next() as usize) % (bytes.len() - manifest_start),
                _ => (rng.next() as usize) % bytes.len(),
            };
            corrupt[at] = rng.next() as u8;
        }
        match Pack::from_bytes(corrupt.as_slice()) {
            Ok(pack) => {
                accepted += 1;
                exercise(&pack);
            }
            Err(_) => rejected += 1,
        }
    }
    println!(
        "{truncations} truncations rejected; {rejected} corruptions rejected, {accepted} accepted as valid"
    );
    assert!(
        rejected > 1000,
        "the manifest hash should catch manifest corruption"
    );
}
