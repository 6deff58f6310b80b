// import sky/atmosphere.wgsl
// import sky/lookup.wgsl
// import sky/multiscattering_lookup.wgsl
// The light the air at a point scatters toward a viewer (programs that bind `transmittance_lut` and
// `multiscattering_lut`): the sun's, once, and the multiple-scattering field's.

// Light scattered twice or more at `position` toward the viewer who looks along `dir`, from the air
// there (Rayleigh, Mie coefficients). Where the caller knows the radiance arriving at `position` from
// along `dir` (the rest of the view ray and what lies behind it: `beyond.rgb`, with `beyond.a` = 1),
// Mie's lobe past the field's bands is taken as a forward spike of weight `mie_forward` that passes
// that radiance on (delta-M): the bands cannot hold the step from a bright sky to a dim ground, and the
// narrow lobe looking across it would otherwise see the sky's light smeared below the horizon.
fn multiple_scattering(position: vec3<f32>, sun: vec3<f32>, dir: vec3<f32>, rayleigh: vec3<f32>,
    mie: f32, beyond: vec4<f32>) -> vec3<f32> {
    if sky.multiscattering_enabled == 0u {
        return vec3<f32>(0.0);
    }
    let field = field_from(multiscattering_lut, position, sun);
    let y = field_basis(field_direction(position, sun, dir));
    return rayleigh * field_scattered(field, y, 0.0, RAYLEIGH_K2)
        + mie * field_mie_scattered(field, y, beyond);
}

// The field's light Mie-scattered toward the viewer, per unit Mie scattering coefficient, as
// multiple_scattering has it (`y` = field_basis of the view direction in the point's frame).
fn field_mie_scattered(field: Field, y: array<f32, 6>, beyond: vec4<f32>) -> vec3<f32> {
    var scattered = field_convolved(field, y, sky.mie_k1, sky.mie_k2);
    if beyond.a > 0.0 {
        scattered += sky.mie_forward * (beyond.rgb - field_value(field, y));
    }
    return max(scattered, vec3<f32>(0.0));
}

// The part of the ray `origin + t dir` in the planet's shadow (the cylinder of the planet's radius
// behind it, away from the sun), as (t_near, t_far); empty (x >= y) where the ray misses it.
fn planet_shadow(origin: vec3<f32>, dir: vec3<f32>, sun: vec3<f32>) -> vec2<f32> {
    let o = origin - dot(origin, sun) * sun;
    let d = dir - dot(dir, sun) * sun;
    let a = dot(d, d);
    let b = dot(o, d);
    let c = (length(o) - sky.bottom_radius) * (length(o) + sky.bottom_radius);
    var near = -1e30;
    var far = 1e30;
    if a > 1e-12 {
        let disc = b * b - a * c;
        if disc <= 0.0 {
            return vec2<f32>(1.0, 0.0);
        }
        let root = sqrt(disc);
        near = (-b - root) / a;
        far = (-b + root) / a;
    } else if c > 0.0 {
        return vec2<f32>(1.0, 0.0);
    }
    // Behind the planet: dot(origin + t dir, sun) < 0.
    let os = dot(origin, sun);
    let ds = dot(dir, sun);
    if abs(ds) < 1e-12 {
        if os >= 0.0 {
            return vec2<f32>(1.0, 0.0);
        }
    } else if ds > 0.0 {
        far = min(far, -os / ds);
    } else {
        near = max(near, -os / ds);
    }
    return vec2<f32>(near, far);
}

// The light the air scatters toward a viewer looking along `dir`, per unit solar irradiance and unit
// length, over the step [t0, t1] of the ray from `start`, whose middle holds the medium `m`: the
// sun's light scattered once, over the part of the step out of the planet's `shadow` (so the
// shadow's edge, which twilight rays cross, falls where it is and not on a sample), and the
// multiple-scattering field's (`beyond` as in multiple_scattering). The phase functions are of the
// angle between `dir` and the sun.
fn in_scattering(start: vec3<f32>, dir: vec3<f32>, t0: f32, t1: f32, sun: vec3<f32>, m: Medium,
    shadow: vec2<f32>, phase_r: f32, phase_m: f32, beyond: vec4<f32>) -> vec3<f32> {
    let dt = max(t1 - t0, 1e-9);
    let q = start + dir * (0.5 * (t0 + t1));
    let s0 = max(shadow.x, t0);
    let s1 = min(shadow.y, t1);
    var lit = dt;
    var lit_middle = 0.5 * (t0 + t1);
    if s1 > s0 {
        let before = s0 - t0;
        let after = t1 - s1;
        lit = before + after;
        lit_middle = select(0.5 * (s1 + t1), 0.5 * (t0 + s0), before > after);
    }
    var single = vec3<f32>(0.0);
    if lit > 0.0 {
        let p = start + dir * lit_middle;
        let ml = medium_at(length(p));
        single = (ml.rayleigh * phase_r + vec3<f32>(ml.mie * phase_m))
            * transmittance_to_space(p, sun) * (lit / dt);
    }
    return single + multiple_scattering(q, sun, dir, m.rayleigh, m.mie, beyond);
}
