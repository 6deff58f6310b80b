// The sky's light on an upward-facing surface, as a uniform ambient radiance (E_up / pi, nits): the
// sky-view LUT over the upper hemisphere, 16 x 32 cells, cosine-weighted.

@compute @workgroup_size(1)
fn cs_ambient() {
    var irradiance = vec3<f32>(0.0);
    let rings = 16u;
    let sectors = 32u;
    for (var i = 0u; i < rings; i += 1u) {
        let theta = (f32(i) + 0.5) / f32(rings) * 0.5 * PI;
        let d_theta = 0.5 * PI / f32(rings);
        for (var j = 0u; j < sectors; j += 1u) {
            let phi = (f32(j) + 0.5) / f32(sectors) * 2.0 * PI;
            let view = vec3<f32>(cos(phi) * sin(theta), cos(theta), sin(phi) * sin(theta));
            let solid = sin(theta) * d_theta * 2.0 * PI / f32(sectors);
            irradiance += sky_radiance(view) * cos(theta) * solid;
        }
    }
    sky_ambient = vec4<f32>(irradiance * sky.sun_illuminance / PI, 0.0);
}
