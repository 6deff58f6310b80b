// import sky/atmosphere.wgsl
// import sky/in_scattering.wgsl
// import sky/lut_sample.wgsl
// import sky/multiscattering_lookup.wgsl
// import sky/skyview_map.wgsl
// The observer's field correction, part 1 (part 2: skyview_resolve.wgsl). The multiple-scattering
// field's bands and delta-M spike (multiple_scattering) miss what Mie's lobe sees of a field with
// sharp features: at twilight, low air is lit by a glow a few degrees above the horizon toward the
// set sun, and the lobe of a view near it takes in more of the glow, or of the dark ground, than
// the bands hold. At the observer the whole field is known: it is what the sky-view march just
// found arriving along each view (the air's light, orders 1 and up, and the ground's). This pass
// scatters that by the true Mie phase and keeps the difference from what the bands and spike give,
// per view direction, over the sky-view mapping at a coarser grid: the residual the air near the
// observer's altitude is then corrected by.

// Henyey-Greenstein's phase of asymmetry g, and the cosine it puts at the cumulative fraction `xi`.
fn hg_phase(mu: f32, g: f32) -> f32 {
    let g2 = g * g;
    return (1.0 - g2) / (4.0 * PI * pow(max(1.0 + g2 - 2.0 * g * mu, 1e-6), 1.5));
}

fn hg_cosine(xi: f32, g: f32) -> f32 {
    if abs(g) < 1e-3 {
        return 1.0 - 2.0 * xi;
    }
    let s = (1.0 - g * g) / (1.0 - g + 2.0 * g * xi);
    return clamp((1.0 + g * g - s * s) / (2.0 * g), -1.0, 1.0);
}

// The light (orders 1 and up: the just-marched sky, and the ground seen through the air) arriving
// at the observer from `dir`, LUT frame.
fn arriving_light(dir: vec3<f32>, r: f32) -> vec3<f32> {
    let uv = skyview_uv(dir, skyview_sun(), r);
    return lut_sample(skyview_arriving, uv).rgb;
}

@compute @workgroup_size(8, 8)
fn cs_observer_residual(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(residual_out);
    if any(id.xy >= size) {
        return;
    }
    let origin = observer_position();
    let r = length(origin);
    if r > sky.top_radius || sky.multiscattering_enabled == 0u {
        textureStore(residual_out, id.xy, vec4<f32>(0.0));
        return;
    }
    let uv = (vec2<f32>(id.xy) + 0.5) / vec2<f32>(size);
    let view = skyview_direction(uv, r);
    let sun = skyview_sun();
    let field = field_from(multiscattering_lut, origin, sun);
    let y = field_basis(field_direction(origin, sun, view));
    let modelled = field_mie_scattered(field, y, vec4<f32>(arriving_light(view, r), 1.0));
    // The true phase against the arriving light, by Henyey-Greenstein importance samples about the
    // view (a Fibonacci spiral: stratified in the lobe's cumulative fraction and in turn).
    var t1 = cross(view, vec3<f32>(0.0, 0.0, 1.0));
    if dot(t1, t1) < 1e-6 {
        t1 = cross(view, vec3<f32>(1.0, 0.0, 0.0));
    }
    t1 = normalize(t1);
    let t2 = cross(view, t1);
    var scattered = vec3<f32>(0.0);
    let samples = max(sky.skyview_residual_samples, 1u);
    for (var i = 0u; i < samples; i += 1u) {
        let mu = hg_cosine((f32(i) + 0.5) / f32(samples), sky.mie_g);
        let phi = 2.0 * PI * fract(f32(i) * 0.618034);
        let sin_theta = sqrt(max(1.0 - mu * mu, 0.0));
        let dir = view * mu + (t1 * cos(phi) + t2 * sin(phi)) * sin_theta;
        scattered += arriving_light(dir, r) * (mie_phase(mu, sky.mie_g) / hg_phase(mu, sky.mie_g));
    }
    scattered /= f32(samples);
    textureStore(residual_out, id.xy, vec4<f32>(scattered - modelled, 1.0));
}
