//! The terrain's shadow past the cascades (`scenes::far_shadow`) against an f64 march of the
//! full-resolution height field, with the bound at 1.5 times the quick report's figure
//! (docs/report/quick, section `far_shadows`).

use crate::common;

use runtime::RenderSettings;
use scenes::far_shadow;

/// Wrong lit / shadowed pixels past 300 m over the three low-sun views: 1.10% measured.
const WRONG: f64 = 0.0165;

#[test]
fn hills_shadow_the_terrain_past_the_cascades() {
    let Some(gpu) = common::gpu() else { return };
    let pack = common::demo_pack();
    let total = |views: &[far_shadow::ViewCheck]| {
        let sampled: usize = views.iter().map(|v| v.sampled).sum();
        let wrong: usize = views.iter().map(|v| v.wrong).sum();
        (wrong as f64 / sampled as f64, sampled)
    };
    let views = far_shadow::measure(&gpu, &pack, RenderSettings::default(), (256, 144), 2).unwrap();
    let (wrong, sampled) = total(&views);
    assert!(sampled > 20_000, "{sampled} pixels past 300 m");
    assert!(
        views[0].features.contains(&"shadows.far"),
        "{:?}",
        views[0].features
    );
    assert!(
        views.iter().all(|v| v.shadowed > 200),
        "every view has terrain shadows past the cascades: {views:?}"
    );
    assert!(wrong <= WRONG, "{:.2}% wrong: {views:?}", 100.0 * wrong);
    // The measure sees what the cascades alone miss there.
    let mut cascades_only = RenderSettings::default();
    cascades_only.shadows.far.enabled = false;
    let views = far_shadow::measure(&gpu, &pack, cascades_only, (256, 144), 2).unwrap();
    let (wrong, _) = total(&views);
    assert!(wrong > 0.2, "cascades alone: {:.2}% wrong", 100.0 * wrong);
    assert!(
        !views[0].features.contains(&"shadows.far"),
        "off, no far map is made"
    );
}
