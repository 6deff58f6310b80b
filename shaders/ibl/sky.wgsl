// import sky/skyview_lookup.wgsl
// The radiance the sky's specular light is made of (the cube's prefilter) and read from directly
// (the lighting, for lobes narrower than the cube's texels): the air's light, and below the horizon
// the ground's too.

struct IblLight {
    /// The ground's radiance below the horizon (rgb, nits), made by the prefilter's `cs_ground`.
    ground: vec4<f32>,
    /// Samples of the lobe per pixel.
    samples: u32,
    /// The part of a sample's share of the sphere its read averages over (less than all of it: the
    /// coarser mips' average leaks light across the horizon).
    share: f32,
    _pad0: u32,
    _pad1: u32,
}

/// The ground's radiance (rgb) seen from above, made by `cs_ground` (ibl/prefilter.wgsl).
fn ibl_ground_radiance() -> vec3<f32> {
    return ibl_light.ground.rgb;
}

/// The sky's radiance (nits) toward unit `dir`.
fn ibl_sky(dir: vec3<f32>) -> vec3<f32> {
    let air = sky_radiance(dir) * sky.sun_illuminance;
    if dir.y >= 0.0 {
        return air;
    }
    return air + ibl_ground_radiance();
}
