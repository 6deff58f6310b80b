// import sky/lookup.wgsl
// import sky/skyview_lookup.wgsl
// The sky's specular light: a radiance cube of the atmosphere around the observer, mip 0 the sky's
// radiance itself, each further mip the GGX prefilter (Karis 2013's split sum: the normal, the view
// and the mirror direction taken as one) at roughness mip / (mips - 1). Below the horizon the air's
// light plus the ground's, a Lambertian of the atmosphere's albedo lit by the sun through the air and
// by the sky above (as sky/ambient.wgsl). The sun's disk is not in it: the sun is a light of its own.

struct IblBake {
    /// Texels across this mip's faces.
    size: u32,
    /// This mip, and how many there are.
    mip: u32,
    mips: u32,
    /// GGX samples per texel.
    samples: u32,
}

/// The ground's radiance (rgb) seen from above, made by `cs_ground`.
fn ibl_ground_radiance() -> vec3<f32> {
    return ibl_ground[0].rgb;
}

/// The sky's radiance (nits) toward unit `dir`.
fn ibl_sky(dir: vec3<f32>) -> vec3<f32> {
    let air = sky_radiance(dir) * sky.sun_illuminance;
    if dir.y >= 0.0 {
        return air;
    }
    return air + ibl_ground_radiance();
}

/// The ground's radiance, once per bake: the sun through the air and the sky's irradiance above,
/// over a Lambertian of the atmosphere's ground albedo.
@compute @workgroup_size(1)
fn cs_ground() {
    let rings = 32u;
    let sectors = 32u;
    let d_cos = 1.0 / f32(rings);
    let d_phi = 2.0 * PI / f32(sectors);
    var irradiance_up = vec3<f32>(0.0);
    for (var i = 0u; i < rings; i += 1u) {
        let c = 1.0 - (f32(i) + 0.5) * d_cos;
        let s = sqrt(max(1.0 - c * c, 0.0));
        for (var j = 0u; j < sectors; j += 1u) {
            let phi = (f32(j) + 0.5) * d_phi;
            let view = vec3<f32>(cos(phi) * s, c, sin(phi) * s);
            irradiance_up += sky_radiance(view) * sky.sun_illuminance * c * d_cos * d_phi;
        }
    }
    let sun_on_ground = sky.sun_illuminance * max(sky.sun_direction.y, 0.0)
        * transmittance_to_space(observer_position(), sky.sun_direction);
    ibl_ground[0] = vec4<f32>(sky.ground_albedo / PI * (sun_on_ground + irradiance_up), 1.0);
}

/// The unit direction through texel centre `uv` (0 to 1 across, v down) of cube face `face` (+x, -x,
/// +y, -y, +z, -z, as a cube texture is sampled).
fn ibl_face_direction(face: u32, uv: vec2<f32>) -> vec3<f32> {
    let a = uv * 2.0 - 1.0;
    var d: vec3<f32>;
    switch face {
        case 0u: { d = vec3<f32>(1.0, -a.y, -a.x); }
        case 1u: { d = vec3<f32>(-1.0, -a.y, a.x); }
        case 2u: { d = vec3<f32>(a.x, 1.0, a.y); }
        case 3u: { d = vec3<f32>(a.x, -1.0, -a.y); }
        case 4u: { d = vec3<f32>(a.x, -a.y, 1.0); }
        default: { d = vec3<f32>(-a.x, -a.y, -1.0); }
    }
    return normalize(d);
}

fn radical_inverse(bits_in: u32) -> f32 {
    var bits = bits_in;
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    return f32(bits) * 2.3283064365386963e-10;
}

@compute @workgroup_size(8, 8, 1)
fn cs_prefilter(@builtin(global_invocation_id) id: vec3<u32>) {
    let n = ibl_bake.size;
    if id.x >= n || id.y >= n {
        return;
    }
    let dir = ibl_face_direction(id.z, (vec2<f32>(id.xy) + 0.5) / f32(n));
    if ibl_bake.mip == 0u {
        textureStore(ibl_out, id.xy, id.z, vec4<f32>(ibl_sky(dir), 1.0));
        return;
    }
    let roughness = f32(ibl_bake.mip) / f32(max(ibl_bake.mips - 1u, 1u));
    let a = roughness * roughness;
    let up = select(vec3<f32>(0.0, 0.0, 1.0), vec3<f32>(1.0, 0.0, 0.0), abs(dir.z) > 0.999);
    let tx = normalize(cross(up, dir));
    let ty = cross(dir, tx);
    var sum = vec3<f32>(0.0);
    var weight = 0.0;
    for (var i = 0u; i < ibl_bake.samples; i++) {
        let u = vec2<f32>((f32(i) + 0.5) / f32(ibl_bake.samples), radical_inverse(i));
        // GGX's distribution of half vectors around the normal (the mirror direction here).
        let phi = 2.0 * PI * u.y;
        let cos_theta = sqrt((1.0 - u.x) / (1.0 + (a * a - 1.0) * u.x));
        let sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
        let h = tx * (cos(phi) * sin_theta) + ty * (sin(phi) * sin_theta) + dir * cos_theta;
        let l = 2.0 * dot(dir, h) * h - dir;
        let n_dot_l = dot(dir, l);
        if n_dot_l > 0.0 {
            sum += ibl_sky(l) * n_dot_l;
            weight += n_dot_l;
        }
    }
    textureStore(ibl_out, id.xy, id.z, vec4<f32>(sum / max(weight, 1e-6), 1.0));
}
