//! The sky's specular light (`scenes::ibl`) against a Monte Carlo integral of the full GGX BRDF over
//! the sky's radiance, with the bound at 1.5 times the quick report's figure (docs/report/quick,
//! section `ibl`).

use crate::common;

use runtime::{Camera, RenderSettings};
use scenes::ibl;

/// Mean relative error of the ambient specular radiance over the cases: 2.5% measured (the issue
/// asks 3%).
const MEAN_REL: f64 = 0.037;

#[test]
fn the_sky_cube_reflects_what_the_sky_holds() {
    let Some(gpu) = common::gpu() else { return };
    let pack = common::demo_pack();
    let camera = Camera::parse("0,2,10,0,0").unwrap();
    let checks = ibl::measure(&gpu, &pack, RenderSettings::default(), &camera).unwrap();
    assert_eq!(checks.len(), 2 * ibl::cases(0.0).len());
    let mean = checks
        .iter()
        .map(ibl::CaseCheck::relative_error)
        .sum::<f64>()
        / checks.len() as f64;
    assert!(mean <= MEAN_REL, "mean relative error {:.3}", mean);
    // Smooth metals seen head on reflect the sky itself: the cube's orientation and units.
    for c in checks
        .iter()
        .filter(|c| c.case.roughness == 0.1 && c.case.f0 == 1.0)
    {
        if c.case.normal.dot(c.case.view) > 0.99 && c.case.normal.y.abs() > 0.5 {
            assert!(c.relative_error() < 0.05, "{c:?}");
        }
    }
}
