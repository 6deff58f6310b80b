//! What a scene may ask for and still render sanely, in physical units, whatever format it comes in
//! (the original's JSON now, glTF's lights next): beyond these a frame's values overflow its half-float
//! targets or a matrix its floats, so a bake refuses them with the file and the key.
//!
//! The original's lights carry a colour alone; the runtime scales it by a physical quantity
//! ([`DIRECTIONAL_LUX_PER_UNIT`], [`LOCAL_LUMENS_PER_UNIT`], the defaults of its render settings), so
//! a colour's limit is the physical limit over that scale.

/// Illuminance of a directional light of colour (1, 1, 1), lux (direct sunlight is about 100 000).
pub const DIRECTIONAL_LUX_PER_UNIT: f32 = 100_000.0;
/// Luminous flux of a point or spot light of colour (1, 1, 1), lumens (a 60 W bulb is about 800).
pub const LOCAL_LUMENS_PER_UNIT: f32 = 800.0;

/// The brightest directional light, lux: ten suns above the atmosphere (the sun's 128 klx there).
pub const MAX_ILLUMINANCE_LUX: f64 = 1.28e6;
/// The most intense point or spot light, candela: a lighthouse's beam (1e7 cd) ten times over.
pub const MAX_INTENSITY_CD: f64 = 1e8;
/// The farthest an object or light may stand from the origin, metres: a thousand kilometres (the
/// camera-relative f32 positions keep millimetres within 100 km and metres beyond).
pub const MAX_DISTANCE_M: f64 = 1e6;
/// The largest scale of an object along an axis: a unit cube (2 m) becomes 2000 km.
pub const MAX_SCALE: f64 = 1e6;

/// The candela of a point or spot light of colour (1, 1, 1) (its flux spread over the sphere).
pub fn intensity_per_unit_cd() -> f64 {
    f64::from(LOCAL_LUMENS_PER_UNIT) / (4.0 * std::f64::consts::PI)
}

/// Why `colour` (a light's, as the scene gives it) cannot be rendered, if it cannot: a channel below
/// zero, or above the limit for its kind (`directional`: [`MAX_ILLUMINANCE_LUX`], else
/// [`MAX_INTENSITY_CD`]).
pub fn light_colour_problem(colour: [f32; 3], directional: bool) -> Option<String> {
    let (per_unit, limit, unit) = match directional {
        true => (
            f64::from(DIRECTIONAL_LUX_PER_UNIT),
            MAX_ILLUMINANCE_LUX,
            "lx",
        ),
        false => (intensity_per_unit_cd(), MAX_INTENSITY_CD, "cd"),
    };
    let largest = limit / per_unit;
    colour.iter().find_map(|&given| {
        let c = f64::from(given);
        if c < 0.0 {
            return Some(format!("has a negative channel ({given}); light cannot be negative"));
        }
        (c > largest).then(|| {
            format!(
                "has a channel of {given:e}: {:.3e} {unit}, above the {limit:e} {unit} a light may have \
                 (colour 1 is {per_unit:.4} {unit}; at most {largest:.4e})",
                c * per_unit
            )
        })
    })
}

/// Why a position (metres) cannot be rendered, if it cannot: farther than [`MAX_DISTANCE_M`].
pub fn position_problem(position: [f64; 3]) -> Option<String> {
    let far = position.iter().map(|c| c.abs()).fold(0.0, f64::max);
    (far > MAX_DISTANCE_M).then(|| {
        format!("is {far:e} m from the origin along an axis, beyond the {MAX_DISTANCE_M:e} m a scene may span")
    })
}

/// Why a scale cannot be rendered, if it cannot: larger than [`MAX_SCALE`] along an axis.
pub fn scale_problem(scale: [f32; 3]) -> Option<String> {
    let large = scale.iter().map(|c| f64::from(c.abs())).fold(0.0, f64::max);
    (large > MAX_SCALE)
        .then(|| format!("is {large:e} along an axis, above the largest, {MAX_SCALE:e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_limits_are_stated_in_physical_units() {
        assert_eq!(light_colour_problem([1.0, 1.0, 1.0], true), None);
        assert_eq!(light_colour_problem([12.7, 0.0, 0.0], true), None);
        assert!(
            light_colour_problem([12.9, 0.0, 0.0], true)
                .unwrap()
                .contains("lx")
        );
        let absurd = light_colour_problem([1e38, 1.0, 1.0], false).unwrap();
        assert!(absurd.contains("cd") && absurd.contains("1e8"), "{absurd}");
        assert!(light_colour_problem([-1.0, 1.0, 1.0], false).is_some());
        // 1e8 cd is 1.57e6 in colour for an 800 lm unit.
        assert_eq!(light_colour_problem([1.5e6, 0.0, 0.0], false), None);
        assert!(position_problem([0.0, 2e6, 0.0]).is_some());
        assert_eq!(position_problem([100_000.0, 500.0, 100_000.0]), None);
        assert!(scale_problem([1.0, 1e7, 1.0]).is_some());
        assert_eq!(scale_problem([0.0, -1.0, 40_000.0]), None);
    }
}
