//! The ambient light a scene asks for, as `bake --ambient` and `viewer --ambient` write it: glTF has no
//! word for it, and the original's scenes were lit by their sky.

/// Where the light that reaches every surface from everywhere comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AmbientChoice {
    /// No ambient light: only the lights (and the bounce light) reach a surface.
    None,
    /// A uniform radiance, nits, from every direction.
    Uniform([f32; 3]),
    /// The sky's light (the atmosphere's, image-based).
    Sky,
}

/// The brightest uniform ambient, nits: a sky's brightest is near 1e4 (the sun's disk itself about
/// 1.6e9), so a hundred thousand covers an overcast noon's tenfold.
pub const MAX_AMBIENT_NITS: f32 = 1e5;

impl std::str::FromStr for AmbientChoice {
    type Err = String;

    /// `none`, `sky`, one radiance in nits (`L`, grey) or three (`R,G,B`).
    fn from_str(text: &str) -> Result<Self, String> {
        match text.trim() {
            "none" => return Ok(AmbientChoice::None),
            "sky" => return Ok(AmbientChoice::Sky),
            _ => {}
        }
        let numbers: Vec<f32> = text
            .split(',')
            .map(|v| v.trim().parse::<f32>())
            .collect::<Result<_, _>>()
            .map_err(|_| format!("ambient {text:?}: expected none, sky, NITS or R,G,B"))?;
        let nits = match numbers[..] {
            [l] => [l; 3],
            [r, g, b] => [r, g, b],
            _ => {
                return Err(format!(
                    "ambient {text:?}: give one radiance or three (R,G,B)"
                ));
            }
        };
        if nits
            .iter()
            .any(|v| !v.is_finite() || !(0.0..=MAX_AMBIENT_NITS).contains(v))
        {
            return Err(format!(
                "ambient {text:?}: each radiance must be from 0 to {MAX_AMBIENT_NITS} nits"
            ));
        }
        Ok(AmbientChoice::Uniform(nits))
    }
}

#[cfg(test)]
mod tests {
    use super::AmbientChoice;

    #[test]
    fn parses_the_three_kinds_and_refuses_the_rest() {
        let parse = |t: &str| t.parse::<AmbientChoice>();
        assert_eq!(parse("none"), Ok(AmbientChoice::None));
        assert_eq!(parse("sky"), Ok(AmbientChoice::Sky));
        assert_eq!(parse("1000"), Ok(AmbientChoice::Uniform([1000.0; 3])));
        assert_eq!(parse("1, 2,3"), Ok(AmbientChoice::Uniform([1.0, 2.0, 3.0])));
        for bad in ["", "bright", "1,2", "-1", "nan", "1e6", "inf"] {
            let error = parse(bad).unwrap_err();
            assert!(error.contains("ambient"), "{bad}: {error}");
        }
    }
}
