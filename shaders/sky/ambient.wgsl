// import common/sh.wgsl
// import sky/lookup.wgsl
// import sky/skyview_lookup.wgsl
// import sky/skyview_map.wgsl
// The sky's light as the lighting's ambient: order-2 spherical harmonics of the radiance around the
// observer (9 RGB coefficients, nits), which the lighting turns into irradiance for any normal
// (frame.wgsl's ambient_irradiance). The sky-view LUT over 32 x 32 cells of each hemisphere; below the
// horizon the air's light plus the ground's, a Lambertian of the atmosphere's albedo lit by the sun
// through the air and by the sky hemisphere just measured.

fn add_sh(coefficients: ptr<function, array<vec3<f32>, 9>>, dir: vec3<f32>, radiance: vec3<f32>) {
    let y = sh_basis(dir);
    for (var k = 0u; k < 9u; k += 1u) {
        (*coefficients)[k] += radiance * y[k];
    }
}

@compute @workgroup_size(1)
fn cs_ambient() {
    var coefficients: array<vec3<f32>, 9>;
    for (var k = 0u; k < 9u; k += 1u) {
        coefficients[k] = vec3<f32>(0.0);
    }
    let rings = 32u;
    let sectors = 32u;
    let d_cos = 1.0 / f32(rings);
    let d_phi = 2.0 * PI / f32(sectors);
    var irradiance_up = vec3<f32>(0.0);
    // Upper hemisphere, equal solid angles (uniform in cos(theta)).
    for (var i = 0u; i < rings; i += 1u) {
        let c = 1.0 - (f32(i) + 0.5) * d_cos;
        let s = sqrt(max(1.0 - c * c, 0.0));
        for (var j = 0u; j < sectors; j += 1u) {
            let phi = (f32(j) + 0.5) * d_phi;
            let view = vec3<f32>(cos(phi) * s, c, sin(phi) * s);
            let radiance = sky_radiance(view) * sky.sun_illuminance;
            irradiance_up += radiance * c * d_cos * d_phi;
            add_sh(&coefficients, view, radiance * d_cos * d_phi);
        }
    }
    let origin = observer_position();
    let sun_on_ground = sky.sun_illuminance * max(sky.sun_direction.y, 0.0)
        * transmittance_to_space(origin, sky.sun_direction);
    let ground = sky.ground_albedo / PI * (sun_on_ground + irradiance_up);
    for (var i = 0u; i < rings; i += 1u) {
        let c = -(f32(i) + 0.5) * d_cos;
        let s = sqrt(max(1.0 - c * c, 0.0));
        for (var j = 0u; j < sectors; j += 1u) {
            let phi = (f32(j) + 0.5) * d_phi;
            let view = vec3<f32>(cos(phi) * s, c, sin(phi) * s);
            // The air's light toward the ground, and the ground's seen through it (the LUT's
            // transmittance is not stored: the ground near enough to light the scene is close).
            let radiance = sky_radiance(view) * sky.sun_illuminance + ground;
            add_sh(&coefficients, view, radiance * d_cos * d_phi);
        }
    }
    for (var k = 0u; k < 9u; k += 1u) {
        sky_ambient[k] = vec4<f32>(coefficients[k], 0.0);
    }
}
