//! Issue 6's acceptance 1: the analytic penumbra. A square occluder over a plane under a disk light of
//! 2 degrees' angular radius: the rendered 10%-90% penumbra width against the analytic one at three
//! heights, with the shipped shadow settings (the report's `shadows` section measures the same; the
//! issue's goal was 15%, the bounds are 1.5 times what is measured).

use runtime::{Gpu, RenderSettings};
use scenes::penumbra;

#[test]
fn penumbrae_match_the_analytic_width_at_three_heights() {
    let Some(gpu) = Gpu::for_tests() else { return };
    let scratch = tempfile::tempdir().unwrap();
    let settings = penumbra::experiment_settings(RenderSettings::default(), 2.0);
    // At most 1.5 times the report's figures (2.1%, 1.7% and 1.1% in the contact cascade; 4.4%, 2.1%
    // and 1.3% before it; the renders are deterministic).
    for (height, bound) in [(1.0, 0.0315), (2.0, 0.0255), (4.0, 0.0165)] {
        let p = penumbra::measure(gpu, scratch.path(), height, &settings).unwrap();
        eprintln!(
            "height {height} m: measured {:.4} m, analytic {:.4} m, error {:.1}%",
            p.measured,
            p.analytic,
            100.0 * p.relative_error()
        );
        assert!(
            p.relative_error() < bound,
            "height {height} m: penumbra {:.4} m against {:.4} m analytic",
            p.measured,
            p.analytic
        );
    }
}

/// Issue 26: where PCSS is approximate. An oblique sun, two crossing blockers at different heights, a
/// tilted receiver, each against the ray-traced visibility of the 2-degree disk pixel by pixel.
#[test]
fn hard_cases_against_the_ray_traced_disk() {
    let Some(gpu) = Gpu::for_tests() else { return };
    let scratch = tempfile::tempdir().unwrap();
    let settings = penumbra::experiment_settings(RenderSettings::default(), 2.0);
    // 1.5 times what is measured (the report's rows): 2.1, 4.7, 5.6 and 2.1 points of lit fraction
    // since the contact cascade (its sub-millimetre texels spread the filter's taps over a 7 cm
    // penumbra: noisier where it is wide, 1.4 and 1.3 points before in the easy and tilted cases);
    // before the sun's offset went toward it instead of along the normal, 11.6 and 10.2 for the
    // oblique sun and the tilted receiver.
    let bounds = [0.031, 0.07, 0.084, 0.031];
    for (case, bound) in penumbra::hard_cases().iter().zip(bounds) {
        let m = penumbra::measure_hard(gpu, scratch.path(), case, &settings).unwrap();
        eprintln!(
            "{}: mean |lit fraction error| {:.4} (signed {:+.4}) over {} penumbra pixels, {:.4} outside",
            case.name,
            m.penumbra_fraction_err,
            m.penumbra_signed_err,
            m.penumbra_pixels,
            m.outside_fraction_err
        );
        assert!(
            m.penumbra_pixels > 200,
            "{}: too little penumbra",
            case.name
        );
        assert!(
            m.penumbra_fraction_err < bound,
            "{}: mean |lit fraction error| {:.4}",
            case.name,
            m.penumbra_fraction_err
        );
        assert!(
            m.outside_fraction_err < 0.01,
            "{}: acne or leaks",
            case.name
        );
    }
}
