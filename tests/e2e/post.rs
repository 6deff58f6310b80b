//! Bloom and auto exposure (`scenes::post`), with bounds at 1.5 times the quick report's figures
//! (docs/report/quick, sections `bloom` and `exposure`).

use crate::common;

use runtime::bloom::BloomSettings;
use runtime::{Camera, RenderSettings, Shot};
use scenes::post;

/// The GPU's chain against its f64 copy at 256x144, default settings: 4.1e-4 measured (f16 levels).
const KERNEL_REL_L1: f64 = 6.2e-4;
/// The test image's energy through the chain: 6.8e-4 measured.
const KERNEL_ENERGY: f64 = 1.0e-3;
/// A rendered view's energy through bloom: 1.27e-3 measured at the glints.
const VIEW_ENERGY: f64 = 1.9e-3;
/// Auto exposure's binned mean against the exact mean, EV: 0.041 measured at night, 0.023 at sunset.
const MEAN_EV: f64 = 0.062;

#[test]
fn bloom_follows_its_kernel_and_keeps_the_frames_energy() {
    let Some(gpu) = common::gpu() else { return };
    let k = post::bloom_kernel(&gpu, (256, 144), BloomSettings::default());
    assert!(k.rel_l1 <= KERNEL_REL_L1, "kernel rel L1 {:.2e}", k.rel_l1);
    assert!(
        k.energy_rel <= KERNEL_ENERGY,
        "test image energy {:.2e}",
        k.energy_rel
    );
    let pack = common::demo_pack();
    let name = "Sea_Glints";
    let camera = Camera::named(&pack, name).unwrap();
    let e = post::bloom_energy(
        &gpu,
        &pack,
        RenderSettings::default(),
        (&camera, Shot::from_arg(&pack, name)),
        (256, 144),
        2,
    )
    .unwrap();
    assert!(
        e.energy_rel <= VIEW_ENERGY,
        "{name}: energy rel {:.2e}",
        e.energy_rel
    );
}

#[test]
fn auto_exposure_measures_the_frame_and_brightens_the_dusk() {
    let Some(gpu) = common::gpu() else { return };
    let pack = common::demo_pack();
    let mut evs = Vec::new();
    for name in ["House_At_Noon", "Coast_At_Sunset"] {
        let camera = Camera::named(&pack, name).unwrap();
        let e = post::exposure_measure(
            &gpu,
            &pack,
            RenderSettings::default(),
            (&camera, Shot::from_arg(&pack, name)),
            (256, 144),
            4,
        )
        .unwrap();
        let error = (e.measured_log2 - e.exact_log2).abs();
        assert!(error <= MEAN_EV, "{name}: {error:.3} EV off ({e:?})");
        let target =
            runtime::exposure::AutoExposureSettings::default().target_ev100(e.measured_log2 as f32);
        assert!(
            (e.ev100 - f64::from(target)).abs() < 1e-3,
            "{name}: settled at {e:?}"
        );
        evs.push(e.ev100);
    }
    assert!(
        evs[0] > evs[1] + 1.0,
        "noon EV100 {} against sunset {}",
        evs[0],
        evs[1]
    );
}
