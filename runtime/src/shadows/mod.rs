//! Shadows: the sun's cascaded shadow maps filtered by PCSS, and point and spot lights' maps filtered by
//! PCF, all made only for lights that cast (`castShadows`) and only while they do.
//!
//! - [`cascades`]: where the cascades split the view and each one's light-space projection (CPU).
//! - [`pcss`]: the filters' Poisson-disk taps and the analytic penumbra the tests measure against.
//! - [`local`]: which point and spot lights get maps this frame (a budget, by importance near the
//!   camera) and their views: six 90-degree faces (widened by the filter's reach) per point light, one
//!   perspective view per spot light; a spot wider than [`local::MAX_SPOT_HALF_ANGLE_DEG`] is shadowed
//!   like a point light.
//! - [`pass`]: the GPU side: the depth maps (one array for the sun's cascades, one for every point and
//!   spot layer, cube faces included), the caster passes and the group the lighting reads
//!   (`shaders/shadows/sample.wgsl`).
//!
//! Every map stores reversed depth (nearer the light is greater), like the view's depth buffer.

pub mod cascades;
pub mod far;
pub mod local;
pub mod pass;
pub mod pcss;
pub mod shader;

pub use cascades::CascadeSettings;
pub use pass::{ShadowMaps, Shadows};

/// What the shadow debug views show (the viewer's F6 cycles them).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ShadowDebug {
    #[default]
    Off,
    /// Each cascade's pixels tinted its own colour.
    Cascades,
    /// The sun's cascade maps inset along the bottom of the view.
    SunMaps,
    /// The point and spot maps inset along the bottom of the view.
    LocalMaps,
    /// The sun's visibility through the scene (1 lit, 0 shadowed; the clouds left out) in place of
    /// the lit surface, unexposed: what the report's far-shadow check reads.
    SunVisibility,
    /// The clouds' transmittance of the sun's light, unexposed: what the cloud-shadow check reads.
    CloudTransmittance,
}

impl ShadowDebug {
    pub fn next(self) -> Self {
        match self {
            ShadowDebug::Off => ShadowDebug::Cascades,
            ShadowDebug::Cascades => ShadowDebug::SunMaps,
            ShadowDebug::SunMaps => ShadowDebug::LocalMaps,
            ShadowDebug::LocalMaps => ShadowDebug::SunVisibility,
            ShadowDebug::SunVisibility => ShadowDebug::CloudTransmittance,
            ShadowDebug::CloudTransmittance => ShadowDebug::Off,
        }
    }

    fn code(self) -> u32 {
        match self {
            ShadowDebug::Off => 0,
            ShadowDebug::Cascades => 1,
            ShadowDebug::SunMaps => 2,
            ShadowDebug::LocalMaps => 3,
            ShadowDebug::SunVisibility => 4,
            ShadowDebug::CloudTransmittance => 5,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowSettings {
    pub cascades: CascadeSettings,
    /// PCSS blocker-search taps (at most [`shader::MAX_SHADOW_TAPS`]).
    pub blocker_taps: u32,
    /// PCSS filter taps (at most [`shader::MAX_SHADOW_TAPS`]).
    pub filter_taps: u32,
    /// How far toward the sun the blocker search reaches, metres: it sets the search's radius, the
    /// widest penumbra (blockers farther away cast penumbrae as wide as one this far).
    pub blocker_range: f32,
    /// The sun's filter radius is never below this, texels (antialiased edges under hard contact).
    pub min_filter_texels: f32,
    /// Receivers move by this many texels at grazing incidence (times the sine of the angle of
    /// incidence) before their lookup: toward the sun in its cascades (a move along the normal would
    /// shift the shadow's edge sideways), along the normal in local lights' maps.
    pub normal_offset_texels: f32,
    /// Slope-scaled depth bias of the caster passes, in units of the depth slope.
    pub slope_bias: f32,
    /// The sun's angular radius, degrees; `None` takes the sky's sun disk.
    pub sun_angular_radius_deg: Option<f32>,
    /// Texels across each point-light face and spot map.
    pub local_resolution: u32,
    /// Point lights (six layers each) and spot lights (one) shadowed at once, the most important
    /// ones near the camera; together at most [`shader::MAX_LOCAL_SHADOW_LAYERS`] layers.
    pub max_point_lights: u32,
    pub max_spot_lights: u32,
    /// PCF taps and radius (texels) of point and spot maps.
    pub local_taps: u32,
    pub local_filter_texels: f32,
    /// Near plane of point and spot views, metres.
    pub local_near: f32,
    /// The terrain's shadow past the cascades (used when the pack has a terrain and its sun casts).
    pub far: far::FarShadowSettings,
    pub debug: ShadowDebug,
}

impl Default for ShadowSettings {
    /// The original's fixed settings (24 blocker and 32 filter taps), 4 cascades of 2048 over 300 m,
    /// 512-texel local maps.
    fn default() -> Self {
        ShadowSettings {
            cascades: CascadeSettings::default(),
            blocker_taps: 24,
            filter_taps: 32,
            blocker_range: 20.0,
            min_filter_texels: 1.0,
            normal_offset_texels: 1.5,
            slope_bias: 1.5,
            sun_angular_radius_deg: None,
            local_resolution: 512,
            max_point_lights: 4,
            max_spot_lights: 4,
            local_taps: 16,
            local_filter_texels: 1.5,
            local_near: 0.05,
            far: far::FarShadowSettings::default(),
            debug: ShadowDebug::Off,
        }
    }
}
