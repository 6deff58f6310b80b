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

use glam::Vec3;
use serde::{Deserialize, Serialize};

/// Where the sun is, as a scene file gives it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum SunSetting {
    Angles {
        elevation_deg: f32,
        azimuth_deg: f32,
    },
    Time {
        /// Local solar time, hours in [0, 24].
        hour: f32,
        /// [1, 366].
        day_of_year: f32,
        /// Degrees, north positive, [-90, 90].
        latitude_deg: f32,
    },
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
        let outside = |what: &str, v: f32, lo: f32, hi: f32| {
            (!(lo..=hi).contains(&v)).then(|| format!("{what} {v} is outside [{lo}, {hi}]"))
        };
        match *self {
            SunSetting::Angles {
                elevation_deg,
                azimuth_deg,
            } => outside("elevation", elevation_deg, -90.0, 90.0).or_else(|| {
                (!azimuth_deg.is_finite()).then(|| format!("azimuth {azimuth_deg} is not finite"))
            }),
            SunSetting::Time {
                hour,
                day_of_year,
                latitude_deg,
            } => outside("hour", hour, 0.0, 24.0)
                .or_else(|| outside("dayOfYear", day_of_year, 1.0, 366.0))
                .or_else(|| outside("latitude", latitude_deg, -90.0, 90.0)),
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
            SunSetting::Time {
                hour,
                day_of_year,
                latitude_deg,
            } => solar_angles(hour, day_of_year, latitude_deg),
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
    let declination = (-23.44 * (360.0 / 365.0 * (day + 10.0)).to_radians().cos()).to_radians();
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

/// `degrees` in [0, 360): `rem_euclid` alone gives 360 for tiny negative values.
fn wrap_degrees(degrees: f32) -> f32 {
    let wrapped = degrees.rem_euclid(360.0);
    if wrapped >= 360.0 { 0.0 } else { wrapped }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(hour: f32, day_of_year: f32, latitude_deg: f32) -> SunAngles {
        SunSetting::Time {
            hour,
            day_of_year,
            latitude_deg,
        }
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
        let bad = SunSetting::Time {
            hour: 25.0,
            day_of_year: 1.0,
            latitude_deg: 0.0,
        };
        assert!(bad.problem().unwrap().contains("hour"));
        let bad = SunSetting::Angles {
            elevation_deg: 91.0,
            azimuth_deg: 0.0,
        };
        assert!(bad.problem().unwrap().contains("elevation"));
    }
}
