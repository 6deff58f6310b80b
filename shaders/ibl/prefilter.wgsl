// import sky/lookup.wgsl
// import ibl/sky.wgsl
// The sky's specular light: a radiance cube of the atmosphere around the observer whose mips are the
// sky's radiance averaged over their texels (mip 0 from `samples` x `samples` points of the sky a
// texel, each further mip from four texels of the one before), so a texel of mip m holds the light of
// its own solid angle: what the lighting's filtered importance sampling (ibl/ibl.wgsl) reads for a
// sample of that share of the sphere. Below the horizon the air's light plus the ground's, a
// Lambertian of the atmosphere's albedo lit by the sun through the air and by the sky above (as
// sky/ambient.wgsl). The sun's disk is not in it: the sun is a light of its own.

struct IblBake {
    /// Texels across this mip's faces.
    size: u32,
    /// This mip, and how many there are.
    mip: u32,
    mips: u32,
    /// Points of the sky across a texel of mip 0 (so samples^2 a texel).
    samples: u32,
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
    ibl_light.ground = vec4<f32>(sky.ground_albedo / PI * (sun_on_ground + irradiance_up), 1.0);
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

@compute @workgroup_size(8, 8, 1)
fn cs_prefilter(@builtin(global_invocation_id) id: vec3<u32>) {
    let n = ibl_bake.size;
    if id.x >= n || id.y >= n {
        return;
    }
    if ibl_bake.mip > 0u {
        let p = vec2<i32>(id.xy) * 2;
        let face = i32(id.z);
        let sum = textureLoad(ibl_previous, p, face, 0) + textureLoad(ibl_previous, p + vec2<i32>(1, 0), face, 0)
            + textureLoad(ibl_previous, p + vec2<i32>(0, 1), face, 0) + textureLoad(ibl_previous, p + vec2<i32>(1, 1), face, 0);
        textureStore(ibl_out, id.xy, id.z, vec4<f32>(sum.rgb * 0.25, 1.0));
        return;
    }
    let k = max(ibl_bake.samples, 1u);
    var sum = vec3<f32>(0.0);
    for (var i = 0u; i < k; i++) {
        for (var j = 0u; j < k; j++) {
            let offset = (vec2<f32>(f32(i), f32(j)) + 0.5) / f32(k);
            sum += ibl_sky(ibl_face_direction(id.z, (vec2<f32>(id.xy) + offset) / f32(n)));
        }
    }
    textureStore(ibl_out, id.xy, id.z, vec4<f32>(sum / f32(k * k), 1.0));
}
