// The terrain's shadow past the cascades: a map over the whole terrain holding, per texel, the
// height below which a point there is in the shadow of the terrain farther than `near_m` toward the
// sun (the top of that shadow volume), found by marching the height map toward the sun; the
// lighting marches the nearer terrain itself, at the receiver. `sample.wgsl` compares a receiver's height with it.
// Rebuilt only when the sun moves (`runtime/src/shadows/far.rs`).

struct FarShadowBake {
    /// Unit vector toward the sun, horizontal part normalised (x, z).
    to_sun_xz: vec2<f32>,
    /// tan of the sun's elevation.
    tan_elevation: f32,
    /// Metres a map texel spans.
    texel_m: f32,
    /// Texels across and down.
    size: vec2<u32>,
    /// Height samples across and down.
    heights_size: vec2<u32>,
    /// Metres between height samples.
    spacing_m: f32,
    /// Metres of height per sample unit, and the height of sample value 0.
    height_scale_m: f32,
    height_offset_m: f32,
    /// The highest the terrain can reach, metres.
    max_height_m: f32,
    /// Where the march starts, metres toward the sun (nearer terrain the lighting marches itself),
    /// and its step as a fraction of the distance marched, at least one sample.
    near_m: f32,
    step_fraction: f32,
    steps: u32,
    _pad: u32,
}

fn far_height_sample(i: i32, j: i32) -> f32 {
    let s = vec2<i32>(far.heights_size) - 1;
    let raw = textureLoad(terrain_heights, clamp(vec2<i32>(i, j), vec2<i32>(0), s), 0).r;
    return far.height_offset_m + far.height_scale_m * f32(raw);
}

/// The terrain's height at terrain-local `p` (metres from its first sample), bilinear.
fn far_height(p: vec2<f32>) -> f32 {
    let f = p / far.spacing_m;
    let i = vec2<i32>(floor(f));
    let t = f - floor(f);
    let a = far_height_sample(i.x, i.y);
    let b = far_height_sample(i.x + 1, i.y);
    let c = far_height_sample(i.x, i.y + 1);
    let d = far_height_sample(i.x + 1, i.y + 1);
    return mix(mix(a, b, t.x), mix(c, d, t.x), t.y);
}

/// Per texel: x the shadow volume's top, metres; y the distance to what casts it (0 where nothing
/// does); z the terrain's own height there.
@compute @workgroup_size(8, 8)
fn cs_far_shadow(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= far.size.x || id.y >= far.size.y {
        return;
    }
    let p = (vec2<f32>(id.xy) + 0.5) * far.texel_m;
    let extent = vec2<f32>(far.heights_size - 1u) * far.spacing_m;
    let own = far_height(p);
    var top = -1e9;
    var caster = 0.0;
    var t = far.near_m;
    for (var k = 0u; k < far.steps; k++) {
        let q = p + far.to_sun_xz * t;
        let drop = t * far.tan_elevation;
        // Past the map's edge, or so far that nothing can rise above what was found.
        if any(q < vec2<f32>(0.0)) || any(q > extent) || far.max_height_m - drop <= top {
            break;
        }
        let s = far_height(q) - drop;
        if s > top {
            top = s;
            caster = t;
        }
        t += max(far.spacing_m, t * far.step_fraction);
    }
    textureStore(far_shadow_out, id.xy, vec4<f32>(top, caster, own, 0.0));
}
