//! Anti-aliasing (`scenes::antialias`): FXAA and TAA each bring the main view nearer a 16x
//! supersampled render of it than no anti-aliasing does; the bounds are 1.5 times the quick report's
//! figures (docs/report/quick, sections `antialias` and `taa`).

use crate::common;

use runtime::RenderSettings;
use runtime::taa::TaaSettings;
use scenes::antialias;

/// Mean FLIP of the main view with FXAA against the supersampled one: 0.0517 measured.
const FLIP_FXAA: f64 = 0.0775;
/// TAA's, converged with the time stopped and with the time running: 0.0489 and 0.0490 measured.
const FLIP_TAA: f64 = 0.073;
const FLIP_TAA_MOVING: f64 = 0.073;
/// The FLIP between two successive TAA frames of a still view: 0.0112 measured.
const FLICKER_TAA: f64 = 0.0168;

#[test]
fn fxaa_and_taa_bring_the_frame_nearer_its_supersampled_self() {
    let Some(gpu) = common::gpu() else { return };
    let pack = common::demo_pack();
    let checks = antialias::measure(
        &gpu,
        &pack,
        RenderSettings::default(),
        &["House_At_Noon"],
        (256, 144),
        Some(TaaSettings::default()),
    )
    .unwrap();
    let c = &checks[0];
    assert!(c.flip_fxaa <= FLIP_FXAA, "{c:?}");
    assert!(c.flip_fxaa < c.flip_none, "FXAA makes it no nearer: {c:?}");
    let taa = c.taa.as_ref().unwrap();
    assert!(taa.flip <= FLIP_TAA, "{c:?}");
    assert!(taa.flip < c.flip_none, "TAA makes it no nearer: {c:?}");
    assert!(taa.flip_moving <= FLIP_TAA_MOVING, "{c:?}");
    assert!(taa.flicker <= FLICKER_TAA, "{c:?}");
}
