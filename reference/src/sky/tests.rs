use super::*;

fn direction(elevation_deg: f64, azimuth_deg: f64) -> DVec3 {
    let (e, a) = (elevation_deg.to_radians(), azimuth_deg.to_radians());
    DVec3::new(-a.sin() * e.cos(), e.sin(), -a.cos() * e.cos())
}

#[test]
fn the_depth_table_matches_direct_quadrature() {
    let sky = Sky::new(&Atmosphere::default());
    let mut worst: f64 = 0.0;
    let mut at = (0.0, 0.0);
    for altitude in [0.0, 0.3, 2.0, 12.0, 45.0, 99.5] {
        let p = sky.observer(altitude);
        // Down to just above the geometric horizon, where paths are longest.
        let horizon = -(1.0 - (sky.medium.ground / p.length()).powi(2)).sqrt();
        for k in 0..=40 {
            let mu = horizon + 1e-3 + (1.0 - horizon - 1e-3) * (k as f64 / 40.0).powi(2);
            let mu = mu.min(1.0);
            let d = DVec3::new((1.0 - mu * mu).sqrt(), mu, 0.0);
            let table = sky.transmittance_to_space(p, d);
            let marched = sky.transmittance_to_space_marched(p, d, 20_000);
            for c in 0..3 {
                let error = (table[c] - marched[c]).abs() / marched[c].max(1e-3);
                if error > worst {
                    (worst, at) = (error, (altitude, mu));
                }
            }
        }
    }
    assert!(
        worst < 1e-3,
        "worst relative transmittance error {worst} at (km, mu) {at:?}"
    );
}

/// A nearly homogeneous Rayleigh-only layer (scale height 1e6 km), seen straight up with the sun
/// overhead: L = sigma P(1) H exp(-sigma H) for a layer of height H.
#[test]
fn single_scattering_of_a_homogeneous_layer_is_analytic() {
    let atmosphere = Atmosphere {
        rayleigh_scale_height_km: 1e7,
        mie_scattering: 0.0,
        mie_absorption: 0.0,
        ozone_absorption: [0.0; 3],
        ..Atmosphere::default()
    };
    let sky = Sky::new(&atmosphere);
    let estimate = sky.radiance(0.0, DVec3::Y, DVec3::Y, 0, 1);
    // The observer stands MIN_ALTITUDE_KM above the ground.
    let height = 100.0 - MIN_ALTITUDE_KM;
    for c in 0..3 {
        let sigma = f64::from(atmosphere.rayleigh_scattering[c]);
        let expected = sigma * rayleigh_phase(1.0) * height * (-sigma * height).exp();
        let error = (estimate.single[c] - expected).abs() / expected;
        assert!(
            error < 2e-4,
            "channel {c}: {} vs {expected}",
            estimate.single[c]
        );
    }
}

#[test]
fn multiple_scattering_converges_and_follows_the_ground() {
    let sky = Sky::new(&Atmosphere::default());
    let (view, sun) = (direction(5.0, 90.0), direction(10.0, 0.0));
    let a = sky.radiance(0.0, view, sun, 400, 1);
    let b = sky.radiance(0.0, view, sun, 400, 2);
    for c in 0..3 {
        let spread = (a.multiple[c] - b.multiple[c]).abs();
        let sigma = (a.multiple_error[c].powi(2) + b.multiple_error[c].powi(2)).sqrt();
        assert!(spread < 4.0 * sigma, "channel {c}: {a:?} vs {b:?}");
        assert!(
            a.multiple_error[c] < 0.1 * a.multiple[c],
            "channel {c}: standard error {} of {}",
            a.multiple_error[c],
            a.multiple[c]
        );
    }
    // Near the horizon at a low sun, multiple scattering is a real part of the blue sky.
    assert!(a.multiple.z > 0.05 * a.total().z, "{a:?}");
    // A white ground sends more light back up than a black one.
    let dark = Sky::new(&Atmosphere {
        ground_albedo: [0.0; 3],
        ..Atmosphere::default()
    });
    let white = Sky::new(&Atmosphere {
        ground_albedo: [1.0; 3],
        ..Atmosphere::default()
    });
    let overhead = direction(90.0, 0.0);
    let dark = dark.radiance(0.0, DVec3::Y, overhead, 400, 3);
    let white = white.radiance(0.0, DVec3::Y, overhead, 400, 3);
    assert!(
        white.multiple.x > dark.multiple.x + 3.0 * (white.multiple_error.x + dark.multiple_error.x),
        "{white:?} vs {dark:?}"
    );
    assert_eq!(
        white.single, dark.single,
        "the ground does not change single scattering"
    );
}

#[test]
fn extremes_are_finite() {
    let stiff = Sky::new(&Atmosphere {
        mie_g: 0.999,
        ..Atmosphere::default()
    });
    let earth = Sky::new(&Atmosphere::default());
    for sky in [&stiff, &earth] {
        for altitude in [-1.0, 0.0, 1.0, 99.999, 100.0, 250.0] {
            for sun_elevation in [90.0, 0.0, -18.0] {
                for view in [
                    DVec3::Y,
                    -DVec3::Y,
                    direction(0.0, 0.0),
                    direction(0.0, 180.0),
                ] {
                    let sun = direction(sun_elevation, 0.0);
                    let e = sky.radiance(altitude, view, sun, 4, 7);
                    let values = [e.single, e.multiple, e.multiple_error];
                    assert!(
                        values
                            .iter()
                            .all(|v| v.is_finite() && v.min_element() >= 0.0),
                        "altitude {altitude}, sun {sun_elevation}, view {view}: {e:?}"
                    );
                }
            }
        }
    }
    // Looking straight into the sun with g = 0.999 is bright but finite.
    let e = stiff.radiance(0.0, direction(30.0, 0.0), direction(30.0, 0.0), 0, 1);
    assert!(e.single.is_finite() && e.single.x > 1.0, "{e:?}");
}

/// The walks' second order against deterministic quadrature of the same integral: the path tracer's
/// vertex choice, phase sampling and ground bounce are right, by day and at twilight (the sun 4 degrees
/// below the horizon, seen from 1 km looking down toward it).
#[test]
fn second_order_walks_match_quadrature() {
    let sky = Sky::new(&Atmosphere::default());
    for (altitude, view, sun) in [
        (0.0, direction(20.0, 120.0), direction(30.0, 0.0)),
        (0.0, direction(3.0, 20.0), direction(8.0, 0.0)),
        (1.0, direction(-23.1, 43.0), direction(-4.0, 0.0)),
    ] {
        let walked = sky.radiance_to_order(altitude, view, sun, 4000, 5, 2);
        let quadrature = sky.second_order_quadrature(altitude, view, sun, 32, 96, 32);
        println!(
            "walks {:?} +- {:?}, quadrature {quadrature:?}",
            walked.multiple, walked.multiple_error
        );
        for c in 0..3 {
            let error = (walked.multiple[c] - quadrature[c]).abs();
            assert!(
                error < 4.0 * walked.multiple_error[c] + 0.01 * quadrature[c],
                "channel {c}: walks {} +- {}, quadrature {}",
                walked.multiple[c],
                walked.multiple_error[c],
                quadrature[c]
            );
        }
    }
}

/// Looking steeply down from 1 km with the sun on the horizon, a few walks used to carry most of the
/// estimate (a standard error of 19% over 1024 walks): Russian roulette against the walk's own start
/// and phase samples drawn about the sun keep it to a few percent.
#[test]
fn walks_looking_down_have_no_spikes() {
    let sky = Sky::new(&Atmosphere::default());
    let e = sky.radiance(1.0, direction(-70.2, 7.0), direction(0.0, 0.0), 1024, 3);
    for c in 0..3 {
        let relative = e.multiple_error[c] / e.multiple[c];
        assert!(
            relative < 0.08,
            "channel {c}: standard error {relative} of {e:?}"
        );
    }
}
