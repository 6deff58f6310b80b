//! Anti-aliasing (`scenes::antialias`): FXAA brings the main view nearer a 16x supersampled render of
//! it than no anti-aliasing does; the bound is 1.5 times the quick report's figure
//! (docs/report/quick, section `antialias`).

use crate::common;

use runtime::RenderSettings;
use scenes::antialias;

/// Mean FLIP of the main view with FXAA against the supersampled one: 0.0540 measured
/// (docs/report/issue29).
const FLIP_FXAA: f64 = 0.079;

#[test]
fn fxaa_brings_the_frame_nearer_its_supersampled_self() {
    let Some(gpu) = common::gpu() else { return };
    let pack = common::demo_pack();
    let checks = antialias::measure(
        &gpu,
        &pack,
        RenderSettings::default(),
        &["House_At_Noon"],
        (256, 144),
    )
    .unwrap();
    let c = &checks[0];
    assert!(c.flip_fxaa <= FLIP_FXAA, "{c:?}");
    assert!(c.flip_fxaa < c.flip_none, "FXAA makes it no nearer: {c:?}");
}
