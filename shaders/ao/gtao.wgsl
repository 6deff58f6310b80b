// import common/frame.wgsl
// import common/octahedral.wgsl
// import ao/uniform.wgsl
// Ground-truth ambient occlusion (Jimenez, Wu, Pesce and Jarabo 2016), one thread per pixel: in each
// of `slices` planes through the view ray (turned per pixel by the 4x4 pattern), the highest horizon
// on either side within the radius is found from the depth buffer, and the cosine-weighted visible
// arc between the two horizons (clamped to the surface's hemisphere) is integrated in closed form,
// weighted by the length of the normal projected into the slice. Over all slice directions that
// sum is the cosine-weighted share of the hemisphere left open; over a few it is taken relative to
// what the same slices give with nothing in the way (written beside it, so the filter averages both
// and a surface in the open reads exactly 1). Everything under a horizon counts as hidden (the
// depth buffer is a height field). An occluder's weight fades to zero at the radius (`ao_falloff`),
// as the reference's obscurance does (reference::ao).

const AO_PI: f32 = 3.14159265358979;

/// Window coordinates of camera-relative `p` (in front of the camera).
fn ao_project(p: vec3<f32>) -> vec2<f32> {
    let c = frame.clip_from_world * vec4<f32>(p, 1.0);
    let ndc = c.xy / max(c.w, 1e-6);
    return vec2<f32>((ndc.x * 0.5 + 0.5) * frame.viewport.x, (0.5 - ndc.y * 0.5) * frame.viewport.y);
}

/// The cosine-weighted visible arc from the view direction to the horizon at angle `h` (signed, in
/// the slice) over a surface whose projected normal is at angle `gamma` from the view direction.
fn ao_arc(h: f32, gamma: f32) -> f32 {
    return 0.25 * (cos(gamma) + 2.0 * h * sin(gamma) - cos(2.0 * h - gamma));
}

@compute @workgroup_size(8, 8, 1)
fn cs_gtao(@builtin(global_invocation_id) id: vec3<u32>) {
    if any(id.xy >= gtao.size) {
        return;
    }
    let pixel = vec2<i32>(id.xy);
    let centre = ao_surface(pixel);
    if centre.w == 0.0 {
        textureStore(ao_raw_out, pixel, vec4<f32>(1.0));
        return;
    }
    let p = centre.xyz;
    let depth = textureLoad(gbuffer_depth, pixel, 0);
    let n = oct_decode(textureLoad(gbuffer_normal, pixel, 0).xy);
    let v = normalize(-p);
    let here = vec2<f32>(pixel) + 0.5;
    // The radius in pixels here: a point the radius off the view ray, across it, projected.
    let helper = select(vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(1.0, 0.0, 0.0), abs(v.y) > 0.9);
    let across = normalize(cross(v, helper));
    let radius_px = min(length(ao_project(p + across * gtao.radius_m) - here), gtao.max_pixels);
    let noise = fract(ao_pattern(pixel) + gtao.rotation / 16.0);
    // The samples' offset along the slice, from the same pattern permuted (5 is prime to 16).
    let jitter = fract(noise * 5.0);
    let slices = max(gtao.slices, 1u);
    let steps = max(gtao.steps, 1u);
    var visibility = 0.0;
    var open = 0.0;
    for (var k = 0u; k < slices; k += 1u) {
        let phi = (f32(k) + noise) * AO_PI / f32(slices);
        let omega = vec2<f32>(cos(phi), sin(phi));
        // The slice's direction in the world: where the screen direction leads at this depth, made
        // perpendicular to the view ray.
        let ahead = frame_position(here + omega, depth) - p;
        let direction = normalize(ahead - v * dot(ahead, v));
        let axis = normalize(cross(direction, v));
        let projected = n - axis * dot(n, axis);
        let projected_length = length(projected);
        if projected_length < 1e-5 {
            continue;
        }
        let cos_gamma = clamp(dot(projected, v) / projected_length, -1.0, 1.0);
        let gamma = select(-1.0, 1.0, dot(projected, direction) >= 0.0) * acos(cos_gamma);
        // The lowest horizons: the surface's tangent on either side.
        var low = vec2<f32>(cos(gamma + 0.5 * AO_PI), cos(gamma - 0.5 * AO_PI));
        var horizon = low;
        for (var j = 0u; j < steps; j += 1u) {
            // Evenly spaced out to the radius (the highest horizon is often found near it), at
            // least a pixel on.
            let offset = max((f32(j) + jitter) / f32(steps) * radius_px, f32(j) + 1.0);
            for (var side = 0; side < 2; side += 1) {
                let toward = select(-1.0, 1.0, side == 0);
                let q = ao_surface(vec2<i32>(floor(here + omega * (toward * offset))));
                if q.w == 0.0 {
                    continue;
                }
                let d = q.xyz - p;
                let distance = length(d);
                // Nothing within a few degrees of the tangent plane occludes: a tessellated curved
                // surface's neighbouring facets lie there against its interpolated normal (1% of the
                // cosine-weighted hemisphere lies under 5.7 degrees).
                if distance < 1e-6 || dot(d, n) < 0.1 * distance {
                    continue;
                }
                let c = mix(low[side], dot(d, v) / distance, ao_falloff(distance));
                horizon[side] = max(horizon[side], c);
            }
        }
        let h_plus = gamma + min(acos(clamp(horizon.x, -1.0, 1.0)) - gamma, 0.5 * AO_PI);
        let h_minus = gamma + max(-acos(clamp(horizon.y, -1.0, 1.0)) - gamma, -0.5 * AO_PI);
        visibility += projected_length * (ao_arc(h_plus, gamma) + ao_arc(h_minus, gamma));
        // With nothing in the way the horizons are the tangent's: the arc is cos + gamma sin.
        open += projected_length * (cos_gamma + gamma * sin(gamma));
    }
    textureStore(ao_raw_out, pixel, vec4<f32>(visibility, open, 0.0, 1.0));
}
