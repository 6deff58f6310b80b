// import clouds/sky_light.wgsl
// import common/constants.wgsl
// import common/sh.wgsl
// The clouds' share of the ambient (compute, one workgroup): the sky's harmonics (`sky_ambient_clear`,
// the clear sky's radiance around the observer) changed by what the layer puts in the way. Over
// AMBIENT_RINGS x AMBIENT_SECTORS directions of the upper hemisphere (equal solid angles), the
// layer is marched as the view marches it (mid-step, the sky-view LUT's air between, no
// aerial-perspective volume: these directions lie off the screen), and each adds the change the
// clouds composite makes to that direction's light: their own light, less the sky's they hide.
// The ground's light below the horizon (a Lambertian of the atmosphere's albedo, as
// sky/ambient.wgsl makes it) loses what the clouds take of the sky's irradiance and of the sun's
// (the layer's transmittance toward the sun from the observer). Written whole into
// `cloud_ambient_out`, which the frame takes as its ambient.

const AMBIENT_RINGS: u32 = 16u;
const AMBIENT_SECTORS: u32 = 16u;
const AMBIENT_THREADS: u32 = 64u;

var<workgroup> partial_sh: array<array<vec3<f32>, 9>, AMBIENT_THREADS>;
var<workgroup> partial_up: array<vec3<f32>, AMBIENT_THREADS>;

fn ambient_direction(k: u32, upper: bool) -> vec3<f32> {
    let ring = k / AMBIENT_SECTORS;
    let sector = k % AMBIENT_SECTORS;
    var c = 1.0 - (f32(ring) + 0.5) / f32(AMBIENT_RINGS);
    if !upper {
        c = -c;
    }
    let s = sqrt(max(1.0 - c * c, 0.0));
    let phi = (f32(sector) + 0.5) * 2.0 * PI / f32(AMBIENT_SECTORS);
    return vec3<f32>(cos(phi) * s, c, sin(phi) * s);
}

@compute @workgroup_size(64, 1, 1)
fn cs_cloud_ambient(@builtin(local_invocation_index) thread: u32) {
    // Each direction's solid angle.
    let d_omega = 2.0 * PI / f32(AMBIENT_RINGS * AMBIENT_SECTORS);
    var sh: array<vec3<f32>, 9>;
    var up = vec3<f32>(0.0);
    for (var k = thread; k < AMBIENT_RINGS * AMBIENT_SECTORS; k += AMBIENT_THREADS) {
        let dir = ambient_direction(k, true);
        let seen = cloud_seen(march_clouds(dir, CLOUD_FAR, 0.5), dir, vec2<f32>(0.0), false);
        let change = seen.rgb - (1.0 - seen.a) * sky_radiance(dir) * sky.sun_illuminance;
        let y = sh_basis(dir);
        for (var j = 0u; j < 9u; j += 1u) {
            sh[j] += change * y[j] * d_omega;
        }
        up += change * dir.y * d_omega;
    }
    partial_sh[thread] = sh;
    partial_up[thread] = up;
    workgroupBarrier();
    if thread != 0u {
        return;
    }
    var total: array<vec3<f32>, 9>;
    var total_up = vec3<f32>(0.0);
    for (var t = 0u; t < AMBIENT_THREADS; t += 1u) {
        for (var j = 0u; j < 9u; j += 1u) {
            total[j] += partial_sh[t][j];
        }
        total_up += partial_up[t];
    }
    // The ground: the sky's irradiance changes by `total_up`, the sun's by the layer's
    // transmittance toward it.
    var sun_lost = vec3<f32>(0.0);
    if sky.sun_direction.y > 0.0 {
        let through = march_clouds(sky.sun_direction, CLOUD_FAR, 0.5).transmittance;
        sun_lost = (1.0 - through) * sky.sun_illuminance * sky.sun_direction.y
            * transmittance_to_space(cloud_observer_km(), sky.sun_direction);
    }
    let ground = sky.ground_albedo / PI * (total_up - sun_lost);
    for (var k = 0u; k < AMBIENT_RINGS * AMBIENT_SECTORS; k += 1u) {
        let y = sh_basis(ambient_direction(k, false));
        for (var j = 0u; j < 9u; j += 1u) {
            total[j] += ground * y[j] * d_omega;
        }
    }
    for (var j = 0u; j < 9u; j += 1u) {
        cloud_ambient_out[j] = vec4<f32>(sky_ambient_clear[j].rgb + total[j], 0.0);
    }
}
