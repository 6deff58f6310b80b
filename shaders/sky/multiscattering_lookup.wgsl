// import sky/atmosphere.wgsl
// import sky/lut_sample.wgsl
// The multiple-scattering LUT: per (sun zenith cosine, altitude),
// the radiance field of light scattered at least once that arrives at a point, as real spherical
// harmonics of bands 0-2 in the point's own frame (+Y up, the sun in the XY plane toward +X). Of the
// nine terms the six even across the sun's vertical plane are kept (the field is symmetric about it);
// they lie side by side, coefficient k in the k-th sixth of the texture's width.
//
// Band 2 is where the Rayleigh phase ends, so Rayleigh scattering of the field is exact; Mie's lobe is
// cut to its first three Legendre moments. Hillaire 2020 keeps band 0 alone (an isotropic field).

/// Terms a texel holds (`FIELD_TERMS` in runtime/src/sky/shader.rs, checked by a test).
const FIELD_TERMS: u32 = 6u;

struct Field {
    c: array<vec3<f32>, 6>,
}

fn field_basis(d: vec3<f32>) -> array<f32, 6> {
    return array<f32, 6>(
        0.282095,
        0.488603 * d.x,
        0.488603 * d.y,
        1.092548 * d.x * d.y,
        0.315392 * (3.0 * d.y * d.y - 1.0),
        0.546274 * (d.x * d.x - d.z * d.z),
    );
}

// LUT coordinates of (sun zenith cosine, radius): square roots, which crowd the texels toward the
// horizon and the ground, where the field changes fastest (at twilight, by orders of magnitude across
// a few degrees of sun angle).
fn field_unit(mu_s: f32, r: f32) -> vec2<f32> {
    let h = clamp((r - sky.bottom_radius) / (sky.top_radius - sky.bottom_radius), 0.0, 1.0);
    let m = clamp(mu_s, -1.0, 1.0);
    return vec2<f32>(0.5 + 0.5 * sign(m) * sqrt(abs(m)), sqrt(h));
}

// The inverse of field_unit: (sun zenith cosine, radius).
fn field_params(unit: vec2<f32>) -> vec2<f32> {
    let s = 2.0 * unit.x - 1.0;
    let h = unit.y * unit.y * (sky.top_radius - sky.bottom_radius);
    return vec2<f32>(sign(s) * s * s, sky.bottom_radius + max(h, GROUND_OFFSET_KM));
}

// How the texels hold a field: band 0 as its logarithm, the other terms as fractions of band 0. At
// twilight the field falls by orders of magnitude over a few degrees of sun angle; interpolated
// linearly between texels it came out several percent too bright, interpolated in its logarithm
// (and the field's shape apart) it follows the fall.
const FIELD_FLOOR: f32 = 1e-30;

fn field_encode(field: Field) -> Field {
    var encoded: Field;
    let c0 = max(field.c[0], vec3<f32>(FIELD_FLOOR));
    encoded.c[0] = log(c0);
    for (var k = 1u; k < FIELD_TERMS; k += 1u) {
        encoded.c[k] = field.c[k] / c0;
    }
    return encoded;
}

fn field_decode(encoded: Field) -> Field {
    var field: Field;
    field.c[0] = exp(encoded.c[0]);
    for (var k = 1u; k < FIELD_TERMS; k += 1u) {
        field.c[k] = encoded.c[k] * field.c[0];
    }
    return field;
}

// The field stored in `lut` at `position` (km, planet-centred) for the sun toward `sun`.
fn field_from(lut: texture_2d<f32>, position: vec3<f32>, sun: vec3<f32>) -> Field {
    let r = length(position);
    let unit = field_unit(dot(position, sun) / r, r);
    let size = vec2<f32>(textureDimensions(lut));
    let tile = vec2<f32>(size.x / f32(FIELD_TERMS), size.y);
    // Texel centres of one tile only, so filtering never reaches a neighbouring coefficient.
    let texel = unit * (tile - 1.0) + 0.5;
    var encoded: Field;
    for (var k = 0u; k < FIELD_TERMS; k += 1u) {
        let uv = (texel + vec2<f32>(f32(k) * tile.x, 0.0)) / size;
        encoded.c[k] = lut_sample(lut, uv).rgb;
    }
    return field_decode(encoded);
}

// `dir` in the frame of the point at `position` with the sun toward `sun`.
fn field_direction(position: vec3<f32>, sun: vec3<f32>, dir: vec3<f32>) -> vec3<f32> {
    let up = normalize(position);
    var x = sun - dot(sun, up) * up;
    if dot(x, x) < 1e-10 {
        // The sun at the point's zenith or nadir: the field is symmetric about the vertical.
        x = select(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 0.0, 1.0), abs(up.x) > 0.9);
        x = x - dot(x, up) * up;
    }
    x = normalize(x);
    let z = cross(x, up);
    return vec3<f32>(dot(dir, x), dot(dir, up), dot(dir, z));
}

// Light of the field scattered toward -d (so arriving from d downstream), per unit scattering
// coefficient, by a phase with Legendre moments (1, k1, k2) (Funk-Hecke), from `y` =
// field_basis(d) of a direction d in the point's frame (field_direction); may ring below 0 where the
// field has sharp edges.
fn field_convolved(field: Field, y: array<f32, 6>, k1: f32, k2: f32) -> vec3<f32> {
    return field.c[0] * y[0] + k1 * (field.c[1] * y[1] + field.c[2] * y[2])
        + k2 * (field.c[3] * y[3] + field.c[4] * y[4] + field.c[5] * y[5]);
}

// field_convolved, never negative.
fn field_scattered(field: Field, y: array<f32, 6>, k1: f32, k2: f32) -> vec3<f32> {
    return max(field_convolved(field, y, k1, k2), vec3<f32>(0.0));
}

// The field's own radiance arriving from d (`y` = field_basis(d)), as its bands hold it.
fn field_value(field: Field, y: array<f32, 6>) -> vec3<f32> {
    return field_convolved(field, y, 1.0, 1.0);
}

// Irradiance the field puts on a horizontal surface at its point (clamped-cosine convolution).
fn field_irradiance(field: Field) -> vec3<f32> {
    let up = field_basis(vec3<f32>(0.0, 1.0, 0.0));
    let e = PI * field.c[0] * up[0] + (2.0 * PI / 3.0) * field.c[2] * up[2]
        + (PI / 4.0) * field.c[4] * up[4];
    return max(e, vec3<f32>(0.0));
}

// Legendre moment 2 of the Rayleigh phase (its moment 1 is 0).
const RAYLEIGH_K2: f32 = 0.1;
