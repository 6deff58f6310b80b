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
    // At most 1.5 times the report's figures (4.4%, 2.1% and 1.3%; the renders are deterministic).
    for (height, bound) in [(1.0, 0.066), (2.0, 0.032), (4.0, 0.02)] {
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
