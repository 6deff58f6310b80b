// import sky/atmosphere.wgsl
// Hillaire's sky-view LUT mapping: (azimuth from the sun, view zenith) with the zenith angle mapped
// non-linearly so the horizon gets most texels, both ways.

// The observer's position, km, planet centre at the origin.
fn observer_position() -> vec3<f32> {
    return vec3<f32>(0.0, sky.bottom_radius + max(sky.observer_altitude, GROUND_OFFSET_KM), 0.0);
}

// (view zenith angle where the ground begins, angular height of the ground below the horizon).
fn horizon_angles(r: f32) -> vec2<f32> {
    let v_horizon = sqrt(max(r * r - sky.bottom_radius * sky.bottom_radius, 0.0));
    let beta = acos(clamp(v_horizon / r, -1.0, 1.0));
    return vec2<f32>(PI - beta, beta);
}

fn skyview_params(uv: vec2<f32>, r: f32) -> vec2<f32> {
    let angles = horizon_angles(r);
    var zenith: f32;
    if uv.y < 0.5 {
        var c = 1.0 - 2.0 * uv.y;
        c = 1.0 - c * c;
        zenith = angles.x * c;
    } else {
        var c = uv.y * 2.0 - 1.0;
        c = c * c;
        zenith = angles.x + angles.y * c;
    }
    let light_view_cos = 1.0 - 2.0 * uv.x * uv.x;
    return vec2<f32>(cos(zenith), light_view_cos);
}

// Cosine between the horizontal parts of the view and the sun (1 where either is vertical).
fn light_view_cos(view: vec3<f32>, sun: vec3<f32>) -> f32 {
    let v = view.xz;
    let s = sun.xz;
    let lengths = length(v) * length(s);
    return select(1.0, clamp(dot(v, s) / lengths, -1.0, 1.0), lengths > 1e-6);
}

fn skyview_uv(view: vec3<f32>, sun: vec3<f32>, r: f32) -> vec2<f32> {
    let angles = horizon_angles(r);
    let zenith = acos(clamp(view.y, -1.0, 1.0));
    var v: f32;
    if zenith < angles.x {
        v = 0.5 * (1.0 - sqrt(max(1.0 - zenith / angles.x, 0.0)));
    } else {
        v = 0.5 + 0.5 * sqrt(max((zenith - angles.x) / max(angles.y, 1e-6), 0.0));
    }
    let u = sqrt(clamp(0.5 - 0.5 * light_view_cos(view, sun), 0.0, 1.0));
    return vec2<f32>(u, clamp(v, 0.0, 1.0));
}

// The view direction of sky-view LUT coordinates `uv` from radius `r`, in the LUT's frame: the sun in
// the XY plane toward +X (skyview_sun), views on the +Z side (the sky is symmetric about the sun's
// vertical plane).
fn skyview_direction(uv: vec2<f32>, r: f32) -> vec3<f32> {
    let params = skyview_params(uv, r);
    let cos_zenith = params.x;
    let sin_zenith = sqrt(max(1.0 - cos_zenith * cos_zenith, 0.0));
    let cos_azimuth = params.y;
    let sin_azimuth = sqrt(max(1.0 - cos_azimuth * cos_azimuth, 0.0));
    return vec3<f32>(cos_azimuth * sin_zenith, cos_zenith, sin_azimuth * sin_zenith);
}

// The sun in the sky-view LUT's frame.
fn skyview_sun() -> vec3<f32> {
    let mu_s = sky.sun_direction.y;
    return vec3<f32>(sqrt(max(1.0 - mu_s * mu_s, 0.0)), mu_s, 0.0);
}
