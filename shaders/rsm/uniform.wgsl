// import common/frame.wgsl
// import common/octahedral.wgsl
// The reflective shadow map's frame uniform (mirrors runtime/src/rsm/shader.rs::Rsm) and what its passes
// share. The map is the sun's orthographic view around the camera: per texel the radiosity of the
// surface it saw (the sun's illuminance across its beam times the diffuse albedo), its normal and its
// depth. A texel's flux is that radiosity times the texel's area across the beam (`illuminance_area.w`),
// which is the same for every texel of an orthographic view.

/// Most samples of the gather pattern (`MAX_RSM_SAMPLES` in runtime/src/rsm/shader.rs, checked by a test).
const RSM_MAX_SAMPLES: u32 = 256u;

struct Rsm {
    /// The map's clip space from camera-relative world space (reversed depth: 1 nearest the sun).
    clip_from_world: mat4x4<f32>,
    /// The inverse of `clip_from_world`.
    world_from_clip: mat4x4<f32>,
    /// The sun's illuminance on a surface facing it, pre-exposed.
    illuminance: vec3<f32>,
    /// One texel's area across the sun's beam, m^2.
    texel_area_m2: f32,
    /// The gather's radius around a receiver's projection, texels.
    radius_texels: f32,
    /// The nearest a texel is taken to be from a receiver, m (at least a millimetre: a texel is not a
    /// point).
    min_distance_m: f32,
    _pad0: vec2<f32>,
    /// Texels across the map, gather samples, full-resolution pixels per gathered pixel along each axis.
    resolution: u32,
    sample_count: u32,
    resolution_divisor: u32,
    _pad1: u32,
    /// The gathered target's size and the frame's, pixels.
    low_size: vec2<u32>,
    full_size: vec2<u32>,
    /// The gather pattern (Dachsbacher and Stamminger 2005): offsets in the unit disc (xy), crowding its
    /// centre, each with the share of the disc's area it stands for (z; together pi).
    samples: array<vec4<f32>, 256>,
}

/// The full-resolution pixel gathered pixel `low` stands for: its block's centre, inside the frame.
fn rsm_source_pixel(low: vec2<i32>) -> vec2<i32> {
    let divisor = i32(rsm.resolution_divisor);
    return min(low * divisor + divisor / 2, vec2<i32>(rsm.full_size) - 1);
}
