//! Where the sun stands: a scene's time of day as angles in our world.
//!
//! **Angles.** Elevation is degrees above the horizon, [-90, 90]. Azimuth is degrees about +Y,
//! counter-clockwise seen from above, like the viewer camera's yaw: 0 toward our -Z, 90 toward our -X
//! (the headless `--sun "elevation,azimuth"` reads the same). North is Unity's +Z, our -Z, so 90 is
//! west, 180 south and 270 east; a compass bearing `b` is azimuth `360 - b`.
//!
//! **Time.** From local solar time, day of year and latitude, with the usual low-precision model (good
//! to about a degree, plenty for lighting): declination `d = -23.44 cos(360/365 (day + 10))` degrees,
//! hour angle `h = 15 (hour - 12)` degrees, `sin(elevation) = sin(lat) sin(d) + cos(lat) cos(d)
//! cos(h)`, and the bearing from south, westward, `atan2(sin h, cos h sin(lat) - tan(d) cos(lat))`.
//! No equation of time, refraction or longitude: `hour` is the sun's own clock (noon when it is
//! highest).
//!
//! **Stars.** The star map turns with the same clock: once a sidereal day ([`SIDEREAL_DAY_S`]) about
//! the celestial pole, which stands at elevation = latitude above the north horizon, westward like
//! the sun. The local sidereal angle (the right ascension on the meridian) is `theta = 2 pi frac(x)`,
//! `x = (3600 (hour - 12) + 86400 (day - 81.25)) / 86164.0905 - (day - 81.25)`, in f64: a clock
//! running 24 h a day turns it once per sidereal day, a whole day more moves it 0.9856 degrees (the
//! sun's place among the stars), and the fraction of a day in `dayOfYear` only moves the sun, as it
//! does in the sun's model above. At noon of day 81.25 (the model's March equinox, declination 0) the
//! sun stands at right ascension 0 on the meridian, so the sun and the stars keep their places.
//! The star map's own frame, in our axes (the sky indexes its cube with z negated, Unity's axes):
//! +Y toward the north celestial pole, +Z toward right ascension 0 and +X toward 6 h.
//! [`SkyTime::world_from_stars`] takes it to the world; at latitude 90 and sidereal angle 0 that is
//! the identity (the map as drawn before the stars turned), and a sky given as angles only keeps it
//! so.

use glam::{DMat3, DVec3, Mat3, Vec3};
use serde::{Deserialize, Serialize};

/// Where the sun is, as a scene file gives it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum SunSetting {
    Angles {
        elevation_deg: f32,
        azimuth_deg: f32,
    },
    Time(SkyTime),
}

/// A moment and a place: the sky file's (or a Camera component's) `time`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SkyTime {
    /// Local solar time, hours in [0, 24].
    pub hour: f32,
    /// [1, 366].
    pub day_of_year: f32,
    /// Degrees, north positive, [-90, 90].
    pub latitude_deg: f32,
}

/// A sidereal day, seconds: the stars' turn.
pub const SIDEREAL_DAY_S: f64 = 86164.0905;
/// The day of year at whose noon the mean sun stands at right ascension 0 on the meridian: the
/// sun's model's March equinox (declination 0, rising).
const EQUINOX_DAY: f64 = 81.25;

impl SkyTime {
    /// What is out of range, if anything.
    pub fn problem(&self) -> Option<String> {
        outside("hour", self.hour, 0.0, 24.0)
            .or_else(|| outside("dayOfYear", self.day_of_year, 1.0, 366.0))
            .or_else(|| outside("latitude", self.latitude_deg, -90.0, 90.0))
    }

    /// The local sidereal angle, radians in [0, 2 pi): see the module docs. Wrapped to one turn in
    /// f64, so no day count loses precision.
    pub fn sidereal_angle(&self) -> f64 {
        let days = f64::from(self.day_of_year) - EQUINOX_DAY;
        let seconds = 3600.0 * (f64::from(self.hour) - 12.0) + 86400.0 * days;
        let turns = (seconds / SIDEREAL_DAY_S - days).rem_euclid(1.0);
        std::f64::consts::TAU * turns
    }

    /// The rotation from the star map's frame (see the module docs) to the world (+Y up, north our
    /// -Z, west -X), computed in f64: the pole to elevation = latitude over the north horizon, right
    /// ascension 0 to the hour angle of the sidereal angle.
    pub fn world_from_stars(&self) -> Mat3 {
        let latitude = f64::from(self.latitude_deg).to_radians();
        let (sin_lat, cos_lat) = latitude.sin_cos();
        let (sin_t, cos_t) = self.sidereal_angle().sin_cos();
        let pole = DVec3::new(0.0, sin_lat, -cos_lat);
        // The celestial equator on the meridian (above the horizon), and its west point.
        let meridian = DVec3::new(0.0, cos_lat, sin_lat);
        let west = meridian.cross(pole);
        DMat3::from_cols(
            sin_t * meridian - cos_t * west,
            pole,
            cos_t * meridian + sin_t * west,
        )
        .as_mat3()
    }
}

fn outside(what: &str, v: f32, lo: f32, hi: f32) -> Option<String> {
    (!(lo..=hi).contains(&v)).then(|| format!("{what} {v} is outside [{lo}, {hi}]"))
}

/// The sun's direction as angles (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SunAngles {
    pub elevation_deg: f32,
    pub azimuth_deg: f32,
}

impl SunSetting {
    /// What is out of range, if anything.
    pub fn problem(&self) -> Option<String> {
        match *self {
            SunSetting::Angles {
                elevation_deg,
                azimuth_deg,
            } => outside("elevation", elevation_deg, -90.0, 90.0).or_else(|| {
                (!azimuth_deg.is_finite()).then(|| format!("azimuth {azimuth_deg} is not finite"))
            }),
            SunSetting::Time(time) => time.problem(),
        }
    }

    /// The time of day, when the setting is one (angles say none).
    pub fn time(&self) -> Option<SkyTime> {
        match *self {
            SunSetting::Angles { .. } => None,
            SunSetting::Time(time) => Some(time),
        }
    }

    /// The sun's angles; azimuth in [0, 360).
    pub fn angles(&self) -> SunAngles {
        match *self {
            SunSetting::Angles {
                elevation_deg,
                azimuth_deg,
            } => SunAngles {
                elevation_deg,
                azimuth_deg: wrap_degrees(azimuth_deg),
            },
            SunSetting::Time(SkyTime {
                hour,
                day_of_year,
                latitude_deg,
            }) => solar_angles(hour, day_of_year, latitude_deg),
        }
    }
}

impl SunAngles {
    /// The angles of a direction toward the sun (the inverse of [`SunAngles::toward_sun`]); straight up
    /// or down has azimuth 0.
    pub fn from_toward_sun(v: Vec3) -> Self {
        let v = v.try_normalize().unwrap_or(Vec3::Y);
        let azimuth = match v.x.abs().max(v.z.abs()) > 1e-7 {
            true => (-v.x).atan2(-v.z).to_degrees(),
            false => 0.0,
        };
        SunAngles {
            elevation_deg: v.y.clamp(-1.0, 1.0).asin().to_degrees(),
            azimuth_deg: wrap_degrees(azimuth),
        }
    }

    /// Unit vector toward the sun, world space.
    pub fn toward_sun(&self) -> Vec3 {
        let (el, az) = (
            self.elevation_deg.to_radians(),
            self.azimuth_deg.to_radians(),
        );
        Vec3::new(-az.sin() * el.cos(), el.sin(), -az.cos() * el.cos())
    }
}

fn solar_angles(hour: f32, day_of_year: f32, latitude_deg: f32) -> SunAngles {
    let (hour, day, lat) = (
        f64::from(hour),
        f64::from(day_of_year),
        f64::from(latitude_deg),
    );
    let declination = declination_deg(day).to_radians();
    let hour_angle = (15.0 * (hour - 12.0)).to_radians();
    let lat = lat.to_radians();
    let sin_elevation =
        lat.sin() * declination.sin() + lat.cos() * declination.cos() * hour_angle.cos();
    let elevation = sin_elevation.clamp(-1.0, 1.0).asin().to_degrees();
    // From south, westward; at the poles (cos(lat) = 0) this is still defined by atan2.
    let from_south = hour_angle
        .sin()
        .atan2(hour_angle.cos() * lat.sin() - declination.tan() * lat.cos())
        .to_degrees();
    let bearing = from_south + 180.0;
    SunAngles {
        elevation_deg: elevation as f32,
        azimuth_deg: wrap_degrees((360.0 - bearing) as f32),
    }
}

/// The sun's declination on `day` of the year, degrees (zero, rising, at day 81.25).
fn declination_deg(day: f64) -> f64 {
    -23.44 * (360.0 / 365.0 * (day + 10.0)).to_radians().cos()
}

/// `degrees` in [0, 360): `rem_euclid` alone gives 360 for tiny negative values.
fn wrap_degrees(degrees: f32) -> f32 {
    let wrapped = degrees.rem_euclid(360.0);
    if wrapped >= 360.0 { 0.0 } else { wrapped }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(hour: f32, day_of_year: f32, latitude_deg: f32) -> SunAngles {
        SunSetting::Time(SkyTime {
            hour,
            day_of_year,
            latitude_deg,
        })
        .angles()
    }

    fn near(a: f32, b: f32, tolerance: f32) -> bool {
        let d = (a - b).rem_euclid(360.0);
        d.min(360.0 - d) <= tolerance
    }

    #[test]
    fn known_sun_positions() {
        // Summer solstice noon at 47.6 N: 90 - 47.6 + 23.44 high, due south (azimuth 180).
        let s = at(12.0, 172.0, 47.6);
        assert!(
            (s.elevation_deg - 65.84).abs() < 0.1 && near(s.azimuth_deg, 180.0, 0.1),
            "{s:?}"
        );
        // Equinox at the equator: rises in the east at 6, sets in the west at 18.
        let rise = at(6.0, 80.0, 0.0);
        assert!(
            rise.elevation_deg.abs() < 1.0 && near(rise.azimuth_deg, 270.0, 1.0),
            "{rise:?}"
        );
        let set = at(18.0, 80.0, 0.0);
        assert!(
            set.elevation_deg.abs() < 1.0 && near(set.azimuth_deg, 90.0, 1.0),
            "{set:?}"
        );
        // Southern hemisphere noon: due north; midnight: below the horizon.
        let south = at(12.0, 172.0, -33.9);
        assert!(
            near(south.azimuth_deg, 0.0, 0.1) && south.elevation_deg > 30.0,
            "{south:?}"
        );
        assert!(at(0.0, 172.0, 47.6).elevation_deg < -15.0);
        // West is our -X.
        let west = SunAngles {
            elevation_deg: 0.0,
            azimuth_deg: 90.0,
        };
        assert!((west.toward_sun() - Vec3::NEG_X).length() < 1e-6);
        for (elevation_deg, azimuth_deg) in
            [(10.0, 0.0), (-20.0, 90.0), (45.0, 217.9), (89.0, 359.0)]
        {
            let back = SunAngles::from_toward_sun(
                SunAngles {
                    elevation_deg,
                    azimuth_deg,
                }
                .toward_sun(),
            );
            assert!(
                (back.elevation_deg - elevation_deg).abs() < 1e-3
                    && near(back.azimuth_deg, azimuth_deg, 1e-3),
                "{back:?}"
            );
        }
    }

    #[test]
    fn extremes_are_finite() {
        for latitude in [-90.0, -89.999, -66.5, 0.0, 23.44, 66.5, 89.999, 90.0] {
            for day in [1.0, 80.0, 172.0, 266.0, 355.0, 366.0] {
                for hour in [0.0, 0.001, 6.0, 12.0, 18.0, 23.999, 24.0] {
                    let s = at(hour, day, latitude);
                    let v = s.toward_sun();
                    assert!(
                        v.is_finite() && (v.length() - 1.0).abs() < 1e-5,
                        "{hour} h, day {day}, {latitude}: {s:?}"
                    );
                    assert!((0.0..360.0).contains(&s.azimuth_deg), "{s:?}");
                }
            }
        }
        let bad = SunSetting::Time(SkyTime {
            hour: 25.0,
            day_of_year: 1.0,
            latitude_deg: 0.0,
        });
        assert!(bad.problem().unwrap().contains("hour"));
        let bad = SunSetting::Angles {
            elevation_deg: 91.0,
            azimuth_deg: 0.0,
        };
        assert!(bad.problem().unwrap().contains("elevation"));
    }

    /// A star map direction at right ascension `ra_h` hours and declination `dec_deg`, in the star
    /// map's frame (module docs).
    fn star(ra_h: f64, dec_deg: f64) -> Vec3 {
        let (ra, dec) = ((15.0 * ra_h).to_radians(), dec_deg.to_radians());
        DVec3::new(dec.cos() * ra.sin(), dec.sin(), dec.cos() * ra.cos()).as_vec3()
    }

    fn time(hour: f32, day_of_year: f32, latitude_deg: f32) -> SkyTime {
        SkyTime {
            hour,
            day_of_year,
            latitude_deg,
        }
    }

    /// The largest entry of `m` by magnitude.
    fn largest(m: Mat3) -> f32 {
        m.to_cols_array().iter().fold(0.0, |a, v| a.max(v.abs()))
    }

    /// The angle between `a` and `b`, degrees (by atan2: acos loses small angles in f32).
    fn degrees_between(a: Vec3, b: Vec3) -> f32 {
        a.cross(b).length().atan2(a.dot(b)).to_degrees()
    }

    /// The stars' turn: the pole stays put, one sidereal day brings the sky back, six sidereal hours
    /// carry a star of the celestial equator 90 degrees west (the sun's sense), and the pole stands at
    /// the zenith at latitude 90, on the north horizon at 0, latitude degrees up the north sky between
    /// (below the north horizon in the southern hemisphere).
    #[test]
    fn the_stars_turn_about_the_pole_once_a_sidereal_day() {
        let north = Vec3::NEG_Z;
        for latitude in [-90.0, -33.9, 0.0, 47.6, 90.0] {
            let pole = |t: SkyTime| t.world_from_stars() * Vec3::Y;
            let start = time(21.5, 300.0, latitude);
            for later in [time(3.0, 300.0, latitude), time(12.0, 1.0, latitude)] {
                assert!((pole(later) - pole(start)).length() < 1e-6, "{later:?}");
            }
            let elevation = pole(start).y.asin().to_degrees();
            assert!(
                (elevation - latitude).abs() < 1e-4,
                "{latitude}: {elevation}"
            );
            if latitude.abs() < 90.0 {
                let horizontal = Vec3::new(pole(start).x, 0.0, pole(start).z);
                assert!(degrees_between(horizontal, north) < 1e-3, "{latitude}");
            }
            let m = start.world_from_stars();
            assert!((m.determinant() - 1.0).abs() < 1e-5);
            assert!(largest(m.transpose() * m - Mat3::IDENTITY) < 1e-6);
        }
        assert!((time(0.0, 10.0, 90.0).world_from_stars() * Vec3::Y - Vec3::Y).length() < 1e-6);
        let on_horizon = time(0.0, 10.0, 0.0).world_from_stars() * Vec3::Y;
        assert!((on_horizon - north).length() < 1e-6, "{on_horizon}");

        // One sidereal day later (3 min 56 s short of a solar day) every star is back.
        let sidereal_hour = SIDEREAL_DAY_S / 86400.0;
        let before = time(20.0, 100.0, 40.0);
        let after = time((20.0 + 24.0 * sidereal_hour - 24.0) as f32, 101.0, 40.0);
        let back = largest(before.world_from_stars() - after.world_from_stars());
        assert!(back < 1e-4, "{back}");
        // Six sidereal hours: a star on the celestial equator 90 degrees on, westward.
        let six = time((20.0 + 6.0 * sidereal_hour - 24.0) as f32, 101.0, 40.0);
        let west = Vec3::NEG_X;
        for ra_h in [0.0, 5.0, 13.5] {
            let (a, b) = (
                before.world_from_stars() * star(ra_h, 0.0),
                six.world_from_stars() * star(ra_h, 0.0),
            );
            assert!((degrees_between(a, b) - 90.0).abs() < 1e-3, "{ra_h} h");
            let pole = before.world_from_stars() * Vec3::Y;
            // Clockwise about the pole seen from above it, as the sky turns over a northern observer.
            assert!(a.cross(b).dot(pole) < -0.99, "{ra_h} h");
        }
        // The star on the meridian at the equator at sidereal angle 0 sets in the west 6 h later.
        let zenith = time(12.0, 81.25, 0.0);
        assert!(zenith.sidereal_angle().abs() < 1e-9);
        assert!((zenith.world_from_stars() * star(0.0, 0.0) - Vec3::Y).length() < 1e-6);
        let set = time((12.0 + 6.0 * sidereal_hour) as f32, 81.25, 0.0);
        assert!((set.world_from_stars() * star(0.0, 0.0) - west).length() < 1e-4);
    }

    /// The angle is wrapped in f64 before anything is f32: late in the year, a minute of the clock
    /// still turns the sky its quarter degree, and latitude 90 at sidereal angle 0 leaves the map
    /// as it was drawn.
    #[test]
    fn the_sidereal_angle_keeps_its_precision() {
        let minute = (time(23.0 + 1.0 / 60.0, 366.0, 10.0).sidereal_angle()
            - time(23.0, 366.0, 10.0).sidereal_angle())
        .to_degrees();
        let expected = 60.0 / SIDEREAL_DAY_S * 360.0;
        assert!(
            (minute - expected).abs() < 1e-4,
            "{minute} degrees a minute"
        );
        for t in [time(0.0, 1.0, 0.0), time(24.0, 366.0, -90.0)] {
            assert!((0.0..std::f64::consts::TAU).contains(&t.sidereal_angle()));
        }
        let drawn = time(12.0, 81.25, 90.0).world_from_stars();
        assert!(largest(drawn - Mat3::IDENTITY) < 1e-6, "{drawn}");
    }

    /// The sun's model and the stars agree: the sun, placed on the star map at its right ascension
    /// (the sidereal angle less its hour angle) and declination, lands where `SunSetting::Time` puts it.
    #[test]
    fn the_sun_keeps_its_place_among_the_stars() {
        for (hour, day, latitude) in [
            (12.0, 172.0, 47.6),
            (7.5, 80.0, 0.0),
            (16.25, 355.0, -33.9),
            (3.0, 30.0, 70.0),
        ] {
            let t = time(hour, day, latitude);
            let hour_angle = 15.0 * (f64::from(hour) - 12.0);
            let ra_h = (t.sidereal_angle().to_degrees() - hour_angle) / 15.0;
            let placed = t.world_from_stars() * star(ra_h, declination_deg(f64::from(day)));
            let sun = SunSetting::Time(t).angles().toward_sun();
            assert!(
                degrees_between(placed, sun) < 0.01,
                "{t:?}: {placed} vs {sun}"
            );
        }
    }
}
