//! Render settings, and how the original project's unitless lights become physical ones.
//!
//! The original gave lights a colour and nothing else (attenuation constant 1, linear 0, quadratic 0 for
//! point lights, i.e. no falloff at all). Here a light's colour is kept as given and multiplied by a
//! physical quantity: directional lights by an illuminance in lux, point and spot lights by a luminous
//! flux in lumens turned into an intensity I = flux / (4 pi) candela (a spot is a masked point light, so
//! narrowing its cone does not brighten it), with inverse-square falloff windowed to zero where the
//! illuminance falls below [`crate::scene::LOCAL_LIGHT_CUTOFF_LUX`].

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tonemapper {
    /// AgX (Sobotka), see shaders/tonemap/tonemap.wgsl.
    AgX,
    /// Clamp to [0, 1], for tests.
    Clamp,
}

/// Which reflection lobes the lighting shades: both, or one alone (a debug view; tests compare the
/// diffuse lobe with Lambert's law).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Lobes {
    #[default]
    Both,
    DiffuseOnly,
    SpecularOnly,
}

impl Lobes {
    /// The `Frame::lobes` bit mask.
    pub fn mask(self) -> u32 {
        use crate::frame_data::{LOBE_DIFFUSE, LOBE_SPECULAR};
        match self {
            Lobes::Both => LOBE_DIFFUSE | LOBE_SPECULAR,
            Lobes::DiffuseOnly => LOBE_DIFFUSE,
            Lobes::SpecularOnly => LOBE_SPECULAR,
        }
    }
}

/// A uniform ambient of about 5 knits, bluish: an overcast-bright day's sky light, for packs that set
/// no ambient and have no sky.
pub const DEFAULT_AMBIENT_NITS: [f32; 3] = [4000.0, 4500.0, 5500.0];

/// Where the light that reaches every surface from everywhere (the ambient) comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Ambient {
    /// The pack's choice: its sky's light when it has a sky, else the uniform radiance it carries
    /// (`bake --ambient`), else [`DEFAULT_AMBIENT_NITS`].
    Scene,
    /// The sky's light (image-based, from the atmosphere); black in a pack without a sky.
    Sky,
    /// A uniform radiance in nits, under a sky too; `[0; 3]` for none.
    Uniform([f32; 3]),
}

impl From<formats::ambient::AmbientChoice> for Ambient {
    /// A tool's `--ambient`: its choice over the scene's.
    fn from(choice: formats::ambient::AmbientChoice) -> Self {
        use formats::ambient::AmbientChoice;
        match choice {
            AmbientChoice::None => Ambient::Uniform([0.0; 3]),
            AmbientChoice::Uniform(nits) => Ambient::Uniform(nits),
            AmbientChoice::Sky => Ambient::Sky,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    /// Camera exposure, EV at ISO 100; the HDR target holds radiance * 1 / (1.2 * 2^EV100).
    pub exposure_ev100: f32,
    /// Where the ambient light comes from (see [`Ambient`]; command-line `--ambient`).
    pub ambient: Ambient,
    /// Illuminance of a directional light of colour (1, 1, 1), lux (direct sunlight is about 100 000).
    /// With a sky, its first directional light is the sun instead, lit through the atmosphere.
    pub sun_illuminance: f32,
    /// Luminous flux of a point or spot light of colour (1, 1, 1), lumens (a 60 W bulb is about 800).
    pub local_light_flux: f32,
    pub tonemapper: Tonemapper,
    pub lobes: Lobes,
    /// Where the sun stands, over the scene's own time of day (the headless `--sun`).
    pub sun: Option<formats::time_of_day::SunAngles>,
    /// The sky's LUT sizes, sample counts and switches (used when the pack has a sky).
    pub sky: crate::sky::SkySettings,
    /// Cascades, filters, budgets and biases of the shadows (used when some light casts).
    pub shadows: crate::shadows::ShadowSettings,
    /// LOD threshold, list sizes and material heights of the terrain (used when the pack has one).
    pub terrain: crate::terrain::TerrainSettings,
    /// Blades, density and wind of the grass (used when the pack's terrain grows grass).
    pub grass: crate::grass::GrassSettings,
    /// FFT size, cascades and surface grid of the ocean (used when the pack has one).
    pub ocean: crate::ocean::OceanSettings,
    /// Steps, resolution and history of the clouds (used when the pack has a cloud layer).
    pub clouds: crate::clouds::CloudSettings,
    /// Map, samples and resolution of the sun's bounce light (used when the sun casts onto meshes).
    pub rsm: crate::rsm::RsmSettings,
    /// The sky's prefiltered radiance cube for the ambient's specular light (used when the pack has a
    /// sky whose light is the ambient).
    pub ibl: crate::ibl::IblSettings,
    /// GTAO over the G-buffer on the ambient light (used when the scene draws meshes).
    pub ao: crate::ao::AoSettings,
    /// FXAA over the tonemapped frame (on by default).
    pub antialias: crate::antialias::AntialiasSettings,
    /// Temporal anti-aliasing of the HDR frame (off by default: a single headless frame would only
    /// show its jitter; the viewer's window turns it on).
    pub taa: crate::taa::TaaSettings,
    /// The light scattered around what is bright (on by default).
    pub bloom: crate::bloom::BloomSettings,
    /// The exposure measured from the frame (off by default: a fixed `exposure_ev100`, so frames
    /// reproduce; the viewer's window turns it on unless `--ev100` fixes the exposure).
    pub auto_exposure: crate::exposure::AutoExposureSettings,
    /// Bytes of GPU memory for the pack's content: the scene's textures (resident mip levels) and
    /// meshes (vertex and index buffers). Render targets, shadow maps, LUTs and the terrain's, sky's,
    /// ocean's and clouds' own data are not counted. `None`: everything drawn is uploaded at start;
    /// with a budget, [`crate::residency`] uploads by visibility and distance each frame
    /// ([`crate::Renderer::stream`]).
    pub gpu_budget: Option<u64>,
    /// Bytes the streaming writes to the GPU per frame at most, under a budget (one upload may pass
    /// it, so none waits for ever); the rest follows in later frames.
    pub upload_bytes_per_frame: u64,
    /// The checking mode: every place that clamps a value to the HDR ceiling counts the non-finite
    /// values it meets (by their bits, before the clamp hides them), and each frame's
    /// [`crate::renderer::FrameStats::non_finite`] reads the counts (waiting for the GPU). For tests,
    /// the report and debugging; off, the check costs one uniform branch per clamp.
    pub check_finite: bool,
    /// A test's switch: a NaN made at this place every frame, so a test can show the check sees one.
    pub inject_nan: Option<crate::frame_data::FiniteSite>,
}

impl Default for RenderSettings {
    /// A sunny day: sun 100 klx, the scene's ambient (without a sky or one of its own, an
    /// overcast-bright 5 knits), exposure EV100 14.5.
    fn default() -> Self {
        RenderSettings {
            exposure_ev100: 14.5,
            ambient: Ambient::Scene,
            sun_illuminance: formats::limits::DIRECTIONAL_LUX_PER_UNIT,
            local_light_flux: formats::limits::LOCAL_LUMENS_PER_UNIT,
            tonemapper: Tonemapper::AgX,
            lobes: Lobes::Both,
            sun: None,
            sky: crate::sky::SkySettings::default(),
            shadows: crate::shadows::ShadowSettings::default(),
            terrain: crate::terrain::TerrainSettings::default(),
            grass: crate::grass::GrassSettings::default(),
            ocean: crate::ocean::OceanSettings::default(),
            clouds: crate::clouds::CloudSettings::default(),
            rsm: crate::rsm::RsmSettings::default(),
            ibl: crate::ibl::IblSettings::default(),
            ao: crate::ao::AoSettings::default(),
            antialias: crate::antialias::AntialiasSettings::default(),
            taa: crate::taa::TaaSettings::default(),
            bloom: crate::bloom::BloomSettings::default(),
            auto_exposure: crate::exposure::AutoExposureSettings::default(),
            gpu_budget: None,
            upload_bytes_per_frame: crate::residency::UPLOAD_BYTES_PER_FRAME,
            check_finite: false,
            inject_nan: None,
        }
    }
}

impl RenderSettings {
    /// Scale from nits to HDR-target values (Lagarde and de Rousiers 2014, with the 1.2 of a
    /// K = 12.5 meter at ISO 100).
    pub fn exposure(&self) -> f32 {
        1.0 / (1.2 * 2f32.powf(self.exposure_ev100))
    }

    /// EV100 giving `exposure` (the inverse of [`RenderSettings::exposure`]).
    pub fn ev100_for_exposure(exposure: f32) -> f32 {
        (1.0 / (1.2 * exposure)).log2()
    }

    /// Intensity of a local light of colour (1, 1, 1), candela.
    pub fn local_light_intensity(&self) -> f32 {
        self.local_light_flux / (4.0 * std::f32::consts::PI)
    }

    /// What the scene's upload takes from these settings.
    pub fn scene_upload(&self) -> crate::scene::Upload {
        crate::scene::Upload {
            streamed: self.gpu_budget.is_some(),
            sun_illuminance: self.sun_illuminance,
            local_light_intensity: self.local_light_intensity(),
        }
    }
}
