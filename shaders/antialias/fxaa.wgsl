// Fast approximate anti-aliasing (after Lottes 2009, FXAA 3.11's quality preset): on the tonemapped
// frame, where the local contrast of luma crosses a threshold, find the edge's orientation, walk
// along it both ways to its ends, and read the frame half a pixel across the edge by how far this
// pixel is from the nearer end (and by a low-pass of the 3x3 neighbourhood, for single-pixel
// features). Luma is taken of the display-encoded colour (the square root of the linear value).

struct Fxaa {
    /// 1 / the frame's size, pixels.
    texel: vec2<f32>,
    /// Contrast below which nothing is done: absolute, and relative to the neighbourhood's brightest.
    edge_min: f32,
    edge_threshold: f32,
    /// How much of the sub-pixel low-pass is used (0 to 1).
    subpixel: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
}

fn fxaa_rgb(uv: vec2<f32>) -> vec3<f32> {
    return textureSampleLevel(fxaa_input, fxaa_sampler, uv, 0.0).rgb;
}

fn fxaa_luma(rgb: vec3<f32>) -> f32 {
    return sqrt(dot(max(rgb, vec3<f32>(0.0)), vec3<f32>(0.299, 0.587, 0.114)));
}

fn fxaa_luma_at(uv: vec2<f32>, offset: vec2<f32>) -> f32 {
    return fxaa_luma(fxaa_rgb(uv + offset * fxaa.texel));
}

// Steps along the edge, in pixels (FXAA 3.11's quality 29 preset, shortened).
const FXAA_STEPS: u32 = 10u;

fn fxaa_step(i: u32) -> f32 {
    let steps = array<f32, 10>(1.0, 1.0, 1.0, 1.0, 1.0, 1.5, 2.0, 2.0, 4.0, 8.0);
    return steps[i];
}

@fragment
fn fs_fxaa(@builtin(position) coord: vec4<f32>) -> @location(0) vec4<f32> {
    let uv = coord.xy * fxaa.texel;
    let centre = fxaa_rgb(uv);
    let m = fxaa_luma(centre);
    let n = fxaa_luma_at(uv, vec2<f32>(0.0, -1.0));
    let s = fxaa_luma_at(uv, vec2<f32>(0.0, 1.0));
    let e = fxaa_luma_at(uv, vec2<f32>(1.0, 0.0));
    let w = fxaa_luma_at(uv, vec2<f32>(-1.0, 0.0));
    let lo = min(m, min(min(n, s), min(e, w)));
    let hi = max(m, max(max(n, s), max(e, w)));
    let range = hi - lo;
    if range < max(fxaa.edge_min, hi * fxaa.edge_threshold) {
        return vec4<f32>(centre, 1.0);
    }
    let ne = fxaa_luma_at(uv, vec2<f32>(1.0, -1.0));
    let nw = fxaa_luma_at(uv, vec2<f32>(-1.0, -1.0));
    let se = fxaa_luma_at(uv, vec2<f32>(1.0, 1.0));
    let sw = fxaa_luma_at(uv, vec2<f32>(-1.0, 1.0));
    // Which way the edge runs: the larger of the second differences across rows and columns.
    let horizontal = abs(nw + sw - 2.0 * w) + 2.0 * abs(n + s - 2.0 * m) + abs(ne + se - 2.0 * e);
    let vertical = abs(nw + ne - 2.0 * n) + 2.0 * abs(w + e - 2.0 * m) + abs(sw + se - 2.0 * s);
    let is_horizontal = horizontal >= vertical;
    // The two neighbours across the edge, and the side with the steeper gradient.
    let a = select(w, n, is_horizontal);
    let b = select(e, s, is_horizontal);
    let gradient_a = abs(a - m);
    let gradient_b = abs(b - m);
    var across = select(fxaa.texel.x, fxaa.texel.y, is_horizontal);
    var side_luma = 0.5 * (b + m);
    var gradient = gradient_b;
    if gradient_a >= gradient_b {
        across = -across;
        side_luma = 0.5 * (a + m);
        gradient = gradient_a;
    }
    // Walk along the edge, half a pixel onto the chosen side, both ways until the luma leaves it.
    var edge_uv = uv;
    if is_horizontal {
        edge_uv.y += 0.5 * across;
    } else {
        edge_uv.x += 0.5 * across;
    }
    let along = select(vec2<f32>(0.0, fxaa.texel.y), vec2<f32>(fxaa.texel.x, 0.0), is_horizontal);
    let scaled = 0.25 * gradient;
    var uv1 = edge_uv - along;
    var uv2 = edge_uv + along;
    var end1 = fxaa_luma(fxaa_rgb(uv1)) - side_luma;
    var end2 = fxaa_luma(fxaa_rgb(uv2)) - side_luma;
    var done1 = abs(end1) >= scaled;
    var done2 = abs(end2) >= scaled;
    for (var i = 1u; i < FXAA_STEPS && !(done1 && done2); i++) {
        if !done1 {
            uv1 -= along * fxaa_step(i);
            end1 = fxaa_luma(fxaa_rgb(uv1)) - side_luma;
            done1 = abs(end1) >= scaled;
        }
        if !done2 {
            uv2 += along * fxaa_step(i);
            end2 = fxaa_luma(fxaa_rgb(uv2)) - side_luma;
            done2 = abs(end2) >= scaled;
        }
    }
    let d1 = select(uv.y - uv1.y, uv.x - uv1.x, is_horizontal);
    let d2 = select(uv2.y - uv.y, uv2.x - uv.x, is_horizontal);
    let nearer_is_1 = d1 < d2;
    let nearest = min(d1, d2);
    let span = d1 + d2;
    // Blend only where the end nearer this pixel turns the edge's way (the luma at it crosses
    // toward this pixel's side), else the pixel is on the far side of a step.
    let centre_below = m - side_luma < 0.0;
    let correct = select((end2 < 0.0) != centre_below, (end1 < 0.0) != centre_below, nearer_is_1);
    var offset = select(0.0, 0.5 - nearest / max(span, 1e-6), correct);
    // The sub-pixel low-pass.
    let average = (2.0 * (n + s + e + w) + ne + nw + se + sw) / 12.0;
    let subpixel_a = clamp(abs(average - m) / range, 0.0, 1.0);
    let subpixel_b = (-2.0 * subpixel_a + 3.0) * subpixel_a * subpixel_a;
    offset = max(offset, subpixel_b * subpixel_b * fxaa.subpixel);
    var final_uv = uv;
    if is_horizontal {
        final_uv.y += offset * across;
    } else {
        final_uv.x += offset * across;
    }
    return vec4<f32>(fxaa_rgb(final_uv), 1.0);
}
