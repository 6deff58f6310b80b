// import sky/atmosphere.wgsl
// import sky/lookup.wgsl
// import sky/multiscattering_lookup.wgsl
// The multiple-scattering LUT (multiscattering_lookup.wgsl): the field of light scattered once or
// more that arrives at a point, over (sun zenith cosine, altitude).
//
// Hillaire 2020 keeps only the field's mean and sums the orders as a geometric series of the point's
// own transfer, Psi = L_2 / (1 - f_ms). Against the f64 reference that is 10-20% high by day (the
// ground's share) and twofold at twilight, where the light reaching the dark low air comes from the
// sunlit air above. Here the orders are propagated instead, one dispatch each: order 1 marches the
// sun's single scattering (true phase for Rayleigh, Mie's lobe cut to the field's bands, the sunlit
// ground) along 128 directions; order n + 1 marches the same directions through order n's field,
// read back at each sample's own altitude and sun angle and scattered by its phase functions, and the
// ground reflects the irradiance order n puts on it. `sum_out` holds the orders so far.

// Light of order `order` arriving at `origin` from along `dir` (it travels toward -dir).
fn arriving(origin: vec3<f32>, dir: vec3<f32>, sun: vec3<f32>, order: u32, steps: u32) -> vec3<f32> {
    let t_ground = ground_hit(origin, dir);
    let t_top = max(sphere_exit(origin, dir, sky.top_radius), 0.0);
    let t_end = select(t_top, t_ground, t_ground > 0.0);
    let dt = t_end / f32(steps);
    let mu = dot(sun, dir);
    let phase_r = rayleigh_phase(mu);
    // Mie's lobe cut to the bands the field keeps (it dips below 0 sideways; only its projection
    // is used).
    let phase_m = (1.0 + 3.0 * sky.mie_k1 * mu + 2.5 * sky.mie_k2 * (3.0 * mu * mu - 1.0)) / (4.0 * PI);
    var transmittance = vec3<f32>(1.0);
    var radiance = vec3<f32>(0.0);
    for (var i = 0u; i < steps; i += 1u) {
        let q = origin + dir * ((f32(i) + 0.5) * dt);
        let m = medium_at(length(q));
        var source: vec3<f32>;
        if order == 1u {
            source = (m.rayleigh * phase_r + vec3<f32>(m.mie * phase_m))
                * transmittance_to_space(q, sun);
        } else {
            let field = field_from(previous_order, q, sun);
            let y = field_basis(field_direction(q, sun, dir));
            source = m.rayleigh * field_scattered(field, y, 0.0, RAYLEIGH_K2)
                + m.mie * field_scattered(field, y, sky.mie_k1, sky.mie_k2);
        }
        radiance += transmittance * source * step_length(m.extinction, dt);
        transmittance *= exp(-m.extinction * dt);
    }
    if t_ground > 0.0 {
        let g = origin + dir * t_ground;
        let n = normalize(g);
        let lifted = g + n * GROUND_OFFSET_KM;
        var irradiance: vec3<f32>;
        if order == 1u {
            irradiance = max(dot(n, sun), 0.0) * transmittance_to_space(lifted, sun);
        } else {
            irradiance = field_irradiance(field_from(previous_order, lifted, sun));
        }
        radiance += transmittance * sky.ground_albedo * irradiance / PI;
    }
    return radiance;
}

// The field of order `order` at texel `id` of the (sun zenith cosine, altitude) grid, projected on the
// basis. Directions: 8-point Gauss-Legendre in cos(theta) on each hemisphere apart (crowding them
// toward the horizon, where the field peaks, and the poles) times 8 turns over half a circle (the
// field is symmetric about the sun's vertical plane, so the other half mirrors it).
fn field_of_order(id: vec2<u32>, size: vec2<u32>, order: u32) -> Field {
    let params = field_params(unit_from_texel(id, size));
    let mu_s = params.x;
    let r = params.y;
    let origin = vec3<f32>(0.0, r, 0.0);
    let sun = vec3<f32>(sqrt(max(1.0 - mu_s * mu_s, 0.0)), mu_s, 0.0);
    let steps = max(sky.multiscattering_steps, 1u);
    // Nodes and weights of Gauss-Legendre on [0, 1].
    var nodes = array<f32, 8>(0.0198550718, 0.1016667613, 0.2372337950, 0.4082826788,
        0.5917173212, 0.7627662050, 0.8983332387, 0.9801449282);
    var weights = array<f32, 8>(0.0506142681, 0.1111905172, 0.1568533229, 0.1813418917,
        0.1813418917, 0.1568533229, 0.1111905172, 0.0506142681);
    var field: Field;
    for (var k = 0u; k < FIELD_TERMS; k += 1u) {
        field.c[k] = vec3<f32>(0.0);
    }
    for (var i = 0u; i < 16u; i += 1u) {
        let cos_theta = select(-nodes[i - 8u], nodes[i % 8u], i < 8u);
        let sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
        // Solid angle: weight in cos(theta) times pi / 8 of turn, twice (the mirrored half).
        let solid_angle = weights[i % 8u] * (PI / 8.0) * 2.0;
        for (var j = 0u; j < 8u; j += 1u) {
            let phi = PI * (f32(j) + 0.5) / 8.0;
            let dir = vec3<f32>(cos(phi) * sin_theta, cos_theta, sin(phi) * sin_theta);
            let radiance = arriving(origin, dir, sun, order, steps) * solid_angle;
            let y = field_basis(dir);
            for (var k = 0u; k < FIELD_TERMS; k += 1u) {
                field.c[k] += radiance * y[k];
            }
        }
    }
    return field;
}

fn grid_size() -> vec2<u32> {
    let size = textureDimensions(order_out);
    return vec2<u32>(size.x / FIELD_TERMS, size.y);
}

// Writes the field of order `order` at texel `id` into `order_out`, and the sum of orders 1 to `order`
// (the previous sum plus it) into `sum_out`.
fn write_order(id: vec2<u32>, size: vec2<u32>, order: u32) {
    let field = field_of_order(id, size, order);
    var sum = field;
    if order > 1u {
        var previous: Field;
        for (var k = 0u; k < FIELD_TERMS; k += 1u) {
            previous.c[k] = textureLoad(previous_sum, id + vec2<u32>(k * size.x, 0u), 0).rgb;
        }
        previous = field_decode(previous);
        for (var k = 0u; k < FIELD_TERMS; k += 1u) {
            sum.c[k] += previous.c[k];
        }
    }
    let encoded_order = field_encode(field);
    let encoded_sum = field_encode(sum);
    for (var k = 0u; k < FIELD_TERMS; k += 1u) {
        let texel = id + vec2<u32>(k * size.x, 0u);
        textureStore(order_out, texel, vec4<f32>(encoded_order.c[k], 1.0));
        textureStore(sum_out, texel, vec4<f32>(encoded_sum.c[k], 1.0));
    }
}

@compute @workgroup_size(8, 8)
fn cs_first_order(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = grid_size();
    if all(id.xy < size) {
        write_order(id.xy, size, 1u);
    }
}

// Any order after the first (the field marched is `previous_order`'s).
@compute @workgroup_size(8, 8)
fn cs_next_order(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = grid_size();
    if all(id.xy < size) {
        write_order(id.xy, size, 2u);
    }
}
