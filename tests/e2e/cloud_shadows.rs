//! The clouds' shadow on the ground (`scenes::cloud_shadow`) against an f64 march of the same
//! density, with the bound at 1.5 times the quick report's figure (docs/report/quick, section
//! `cloud_shadows`).

use crate::common;

use runtime::RenderSettings;
use scenes::cloud_shadow;

/// Mean |renderer - reference| transmittance over both views: 0.0117 measured.
const MEAN_ABS: f64 = 0.0175;

#[test]
fn clouds_shade_the_ground_as_their_density_says() {
    let Some(gpu) = common::gpu() else { return };
    let pack = common::demo_pack();
    let mean = |views: &[cloud_shadow::ViewCheck]| {
        let n: usize = views.iter().map(|v| v.sampled).sum();
        views
            .iter()
            .map(|v| v.mean_abs * v.sampled as f64)
            .sum::<f64>()
            / n as f64
    };
    let views =
        cloud_shadow::measure(&gpu, &pack, RenderSettings::default(), (256, 144), 3).unwrap();
    assert!(
        views.iter().all(|v| v.sampled > 5000 && v.shaded > 0.2),
        "both views look at ground under broken cloud: {views:?}"
    );
    assert!(
        views[0].features.contains(&"clouds.shadow"),
        "{:?}",
        views[0].features
    );
    let error = mean(&views);
    assert!(error <= MEAN_ABS, "mean |dT| {error:.4}: {views:?}");
    // The measure sees a missing shadow.
    let mut off = RenderSettings::default();
    off.clouds.shadow.enabled = false;
    let views = cloud_shadow::measure(&gpu, &pack, off, (256, 144), 3).unwrap();
    assert!(mean(&views) > 0.1, "without the shadow: {views:?}");
    assert!(
        !views[0].features.contains(&"clouds.shadow"),
        "off, no map is made"
    );
}

/// The clouds' share of the ambient (`scenes::cloud_ambient`): the change in the upward irradiance
/// under absorbing cloud against the f64 march's account of the sky it hides, 1.5 times the quick
/// report's figures (broken 1.17%, overcast 0.36% of the change), and the layer hides what it
/// should of the sky.
#[test]
fn the_layer_takes_from_the_ambient_the_sky_it_hides() {
    let Some(gpu) = common::gpu() else { return };
    let scratch = tempfile::tempdir().unwrap();
    for (coverage, bound, least_hidden) in [(0.45, 0.0175, 0.2), (0.7, 0.0054, 0.9)] {
        let c = scenes::cloud_ambient::measure(
            &gpu,
            scratch.path(),
            &scenes::cloud_ambient::layer(coverage),
        )
        .unwrap();
        eprintln!("{c:?}");
        assert!(c.hidden > least_hidden, "{c:?}");
        assert!(c.error <= bound, "{c:?}");
        // Dimmed, not brightened: the absorbers take light only.
        assert!((c.dimmed - c.clear).max_element() < 0.0, "{c:?}");
    }
}
