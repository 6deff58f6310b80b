//! The camera: a position in metres (f64, so kilometres from the origin stay exact) and yaw / pitch in
//! degrees. Yaw turns about +Y, 0 looking toward -Z and 90 toward -X; pitch is positive upward. Rendering
//! is camera-relative: the view matrix has no translation, objects and lights are moved by -position.
//!
//! A named camera may also bring its own time of day ([`Shot`], from the pack camera's `sun` and
//! `time`), which [`crate::Renderer::set_shot`] applies.

use formats::time_of_day::{SkyTime, SunAngles};
use glam::{DVec3, Mat3, Mat4, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Metres, world space.
    pub position: DVec3,
    /// Degrees about +Y; 0 looks toward -Z, 90 toward -X.
    pub yaw: f32,
    /// Degrees, positive upward, clamped to [-90, 90].
    pub pitch: f32,
    /// Vertical field of view, degrees.
    pub fov_y: f32,
    /// Near plane, metres (the far plane is at infinity).
    pub near: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            position: DVec3::new(0.0, 1.7, 5.0),
            yaw: 0.0,
            pitch: 0.0,
            fov_y: 60.0,
            near: 0.05,
        }
    }
}

impl Camera {
    /// Parses `"x,y,z,yaw,pitch"` (metres and degrees).
    pub fn parse(text: &str) -> Result<Self, String> {
        let values: Vec<f64> = text
            .split(',')
            .map(|v| {
                v.trim()
                    .parse::<f64>()
                    .map_err(|e| format!("camera \"{text}\": \"{v}\" is not a number ({e})"))
            })
            .collect::<Result<_, _>>()?;
        let [x, y, z, yaw, pitch] = values[..] else {
            return Err(format!(
                "camera \"{text}\": expected x,y,z,yaw,pitch (5 numbers), found {}",
                values.len()
            ));
        };
        if values.iter().any(|v| !v.is_finite()) {
            return Err(format!("camera \"{text}\": every value must be finite"));
        }
        Ok(Camera {
            position: DVec3::new(x, y, z),
            yaw: yaw as f32,
            pitch: (pitch as f32).clamp(-90.0, 90.0),
            ..Camera::default()
        })
    }

    /// The camera the pack names `name` (see `formats::pack::Camera`), or an error listing the names.
    pub fn named<B: AsRef<[u8]>>(
        pack: &formats::pack::Pack<B>,
        name: &str,
    ) -> Result<Self, String> {
        let cameras = &pack.manifest().cameras;
        let Some(c) = cameras.iter().find(|c| c.name == name) else {
            let names: Vec<String> = cameras.iter().map(|c| format!("\"{}\"", c.name)).collect();
            return Err(match names.is_empty() {
                true => {
                    format!("camera \"{name}\": the pack names no cameras; give x,y,z,yaw,pitch")
                }
                false => format!("camera \"{name}\": the pack names {}", names.join(", ")),
            });
        };
        Ok(Camera {
            position: glam::Vec3::from(c.position).as_dvec3(),
            yaw: c.yaw,
            pitch: c.pitch,
            fov_y: c.fov_y,
            ..Camera::default()
        })
    }

    /// A camera given as `"x,y,z,yaw,pitch"` or as the name of one of the pack's cameras.
    pub fn from_arg<B: AsRef<[u8]>>(
        pack: &formats::pack::Pack<B>,
        text: &str,
    ) -> Result<Self, String> {
        match names_a_camera(text) {
            true => Self::named(pack, text),
            false => Self::parse(text),
        }
    }

    /// World from view rotation: Ry(yaw) * Rx(pitch); the view looks down its -Z. No degenerate up
    /// vector, even looking straight up or down.
    pub fn world_from_view(&self) -> Mat4 {
        Mat4::from_rotation_y(self.yaw.to_radians())
            * Mat4::from_rotation_x(self.pitch.to_radians())
    }

    /// Unit direction the camera looks in, world space.
    pub fn forward(&self) -> Vec3 {
        self.world_from_view().transform_vector3(Vec3::NEG_Z)
    }

    /// Unit direction to the camera's right, world space.
    pub fn right(&self) -> Vec3 {
        self.world_from_view().transform_vector3(Vec3::X)
    }

    /// Reversed-Z perspective with an infinite far plane: depth 1 at `near`, 0 at infinity.
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_infinite_reverse_rh(self.fov_y.to_radians(), aspect, self.near)
    }

    /// Clip space from camera-relative world space.
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_view(aspect) * self.world_from_view().transpose()
    }
}

/// Whether a camera argument is a name rather than `"x,y,z,yaw,pitch"`.
fn names_a_camera(text: &str) -> bool {
    !text.contains(',')
}

/// What a named camera brings besides its place: its time of day (the pack camera's `sun` and
/// `time`; with no `sun`, the scene's: its sky's sun and stars) and its exposure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shot {
    /// Where the sun stands; `None`: the scene's time of day, `time` included.
    pub sun: Option<SunAngles>,
    /// The moment and place the star map turns to (`SkyTime::world_from_stars`); `None` with a
    /// `sun` draws the map unturned, as a sky given as angles does.
    pub time: Option<SkyTime>,
    /// EV100 to expose at; `None`: the renderer's settings.
    pub exposure_ev100: Option<f32>,
}

impl Shot {
    /// The scene's own time of day, at the settings' exposure.
    pub const SCENE: Shot = Shot {
        sun: None,
        time: None,
        exposure_ev100: None,
    };

    /// The pack camera's own time of day and exposure (the scene's and the settings' when its file
    /// gave none).
    pub fn of(camera: &formats::pack::Camera) -> Self {
        Shot {
            sun: camera.sun,
            time: camera.time,
            exposure_ev100: camera.exposure_ev100,
        }
    }

    /// The time of day of the camera `text` gives, read as [`Camera::from_arg`] reads it: a named
    /// camera's own; the scene's for `"x,y,z,yaw,pitch"` (and for a name the pack lacks, which
    /// `from_arg` refuses).
    pub fn from_arg<B: AsRef<[u8]>>(pack: &formats::pack::Pack<B>, text: &str) -> Self {
        let cameras = &pack.manifest().cameras;
        match names_a_camera(text) {
            true => cameras
                .iter()
                .find(|c| c.name == text)
                .map_or(Self::SCENE, Self::of),
            false => Self::SCENE,
        }
    }

    /// The star map's rotation to the world when this time of day is the camera's own (`time`'s,
    /// else unturned); `None` for the scene's.
    pub fn world_from_stars(&self) -> Option<Mat3> {
        self.sun
            .map(|_| self.time.map_or(Mat3::IDENTITY, |t| t.world_from_stars()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yaw_and_pitch_follow_the_convention() {
        let at = |yaw, pitch| {
            Camera {
                yaw,
                pitch,
                ..Camera::default()
            }
            .forward()
        };
        assert!((at(0.0, 0.0) - Vec3::NEG_Z).length() < 1e-6);
        assert!((at(90.0, 0.0) - Vec3::NEG_X).length() < 1e-6);
        assert!((at(0.0, 90.0) - Vec3::Y).length() < 1e-6);
        assert!((at(0.0, -90.0) - Vec3::NEG_Y).length() < 1e-6);
        let straight_up = Camera {
            pitch: 90.0,
            ..Camera::default()
        }
        .clip_from_world(16.0 / 9.0);
        assert!(straight_up.is_finite() && straight_up.determinant().abs() > 0.0);
    }

    #[test]
    fn depth_is_reversed_with_an_infinite_far_plane() {
        let camera = Camera::default();
        let clip = camera.clip_from_view(1.0);
        let depth = |z: f32| {
            let p = clip * glam::Vec4::new(0.0, 0.0, -z, 1.0);
            p.z / p.w
        };
        assert!((depth(camera.near) - 1.0).abs() < 1e-6);
        assert!(depth(1e9) > 0.0 && depth(1e9) < 1e-9);
        assert!(depth(10.0) < depth(1.0));
    }

    #[test]
    fn parse_reads_five_numbers_and_rejects_others() {
        let c = Camera::parse("1, 2.5,-3,90,-10").unwrap();
        assert_eq!(
            (c.position, c.yaw, c.pitch),
            (DVec3::new(1.0, 2.5, -3.0), 90.0, -10.0)
        );
        assert!(Camera::parse("1,2,3").unwrap_err().contains("5 numbers"));
        assert!(
            Camera::parse("1,2,x,0,0")
                .unwrap_err()
                .contains("not a number")
        );
        assert!(Camera::parse("1,2,NaN,0,0").is_err());
    }
}
