//! Whole frames against Cycles ([`scenes::cycles`]): each committed reference scene's glTF baked and
//! rendered, its HDR frame against Cycles' EXR, at bounds of 1.5x the report's figures
//! (docs/report, section `frame`); and Cycles itself run again on the smallest scene at fewer samples,
//! against the committed EXR, so the references stay what the scripts make.

use scenes::cycles::{self, Scene};

/// Our frame of `name` against its reference: the mean relative luminance error at most `bound`.
fn frame_within(name: &str, bound: f64) {
    let Some(gpu) = crate::common::gpu() else {
        return;
    };
    let scratch = tempfile::tempdir().unwrap();
    let scene = Scene::named(name);
    let reference = cycles::read_reference(&scene.dir.join("reference.exr")).unwrap();
    let ours = cycles::render_ours(&gpu, &scene, scratch.path()).unwrap();
    let c = cycles::compare(&ours.image, &reference).unwrap();
    assert!(
        c.measured > 1000,
        "{name}: only {} pixels measured",
        c.measured
    );
    assert!(
        c.luminance_rel_mean <= bound,
        "{name}: mean relative luminance error {:.4} (bias {:+.4}) over the bound {bound}",
        c.luminance_rel_mean,
        c.luminance_rel_bias
    );
}

// The report's figures (docs/report/report.json, technique `frame`), each bound 1.5x its figure.

#[test]
fn sun_direct_matches_cycles() {
    frame_within("sun_direct", 1.5 * 0.0168);
}

#[test]
fn sun_bounce_matches_cycles_as_reported() {
    frame_within("sun_bounce", 1.5 * 0.0739);
}

#[test]
fn room_matches_cycles() {
    frame_within("room", 1.5 * 0.0266);
}

#[test]
fn helmet_matches_cycles() {
    frame_within("helmet", 1.5 * 0.0163);
}

#[test]
fn ambient_matches_cycles_as_reported() {
    frame_within("ambient", 1.5 * 0.166);
}

/// Cycles, run again on the smallest scene with few samples, gives the committed EXR back to within
/// its noise: the committed references are what the scripts make. Needs Blender (`.ci/run` installs
/// it).
#[test]
fn cycles_rerenders_the_smallest_reference() {
    let out = tempfile::tempdir().unwrap();
    let args = [
        "sun_direct".as_ref(),
        out.path().as_os_str(),
        "--samples".as_ref(),
        "16".as_ref(),
    ];
    if crate::common::blender("reference_scenes.py", &args).is_none() {
        return;
    }
    let again = cycles::read_reference(&out.path().join("reference.exr")).unwrap();
    let committed =
        cycles::read_reference(&Scene::named("sun_direct").dir.join("reference.exr")).unwrap();
    let c = cycles::compare(&again, &committed).unwrap();
    assert!(
        c.luminance_rel_mean <= RERENDER_BOUND,
        "Cycles at 16 samples is {:.4} from the committed reference (bound {RERENDER_BOUND})",
        c.luminance_rel_mean
    );
}

/// 1.5x the 16-sample re-render's difference from the committed reference as measured (1.1e-4: with
/// direct light only, a near-point pixel filter and a fixed seed, Cycles' noise here is tiny).
const RERENDER_BOUND: f64 = 1.5 * 1.1e-4;
