// import sky/skyview_lookup.wgsl
// The light the sea reflects under a sky: the sky-view LUT's radiance from direction `d` (the air's
// in-scattered light; the sun's disk is the glint's), nits.

fn sky_light(d: vec3<f32>) -> vec3<f32> {
    return sky_radiance(d) * sky.sun_illuminance;
}
