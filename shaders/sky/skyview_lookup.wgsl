// import sky/lut_sample.wgsl
// import sky/skyview_map.wgsl
// Reading the sky-view LUT (programs that bind `skyview_lut`).

// In-scattered radiance seen from the observer along `view` (observer frame, +Y up), per unit solar
// irradiance at the top of the atmosphere.
fn sky_radiance(view: vec3<f32>) -> vec3<f32> {
    let r = length(observer_position());
    let uv = skyview_uv(view, sky.sun_direction, r);
    return lut_sample(skyview_lut, uv).rgb;
}
