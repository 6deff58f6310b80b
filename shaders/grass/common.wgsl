// Grass shared by its passes (mirrors runtime/src/frame_data.rs::Grass and ::Blade): a grid of candidate
// cells around the camera, each holding at most one blade.

struct Grass {
    /// The grid's first cell, whole cells from the terrain's sample (0, 0) (xy); cells a side (z); the
    /// blade buffer's capacity (w).
    first_cell: vec4<i32>,
    /// Camera-relative x and z (metres) of the first cell's corner (xy); metres a cell spans (z); the
    /// radius (metres) where grass ends (w).
    grid: vec4<f32>,
    /// Blade height and width at full density, metres (xy); radius of full density, metres (z); the
    /// seconds the wind has blown (w).
    blade: vec4<f32>,
    /// Wind: unit direction in x and z (xy), strength (z, 0 none .. 1 blades bent flat), gust speed in
    /// metres a second (w).
    wind: vec4<f32>,
    /// Translucency of a blade (x, 0 .. 1: the share of light from behind it that passes through);
    /// unused (yzw).
    shading: vec4<f32>,
    /// Footprints in `grass_exclusions` (x), where nothing grows; unused (yzw).
    exclusions: vec4<u32>,
}

/// One blade: its root, camera-relative metres (xyz), and the direction it faces, radians (w); height
/// and width, metres (xy); bend (z, 0 upright .. 1); a random number in [0, 1) for its colour (w).
struct Blade {
    root: vec4<f32>,
    shape: vec4<f32>,
}

/// Integer hash to [0, 1) (a few rounds of multiply-xorshift, the same on every GPU).
fn hash(x: i32, y: i32, seed: u32) -> f32 {
    var h = (u32(x) * 0x8da6b343u) ^ (u32(y) * 0xd8163841u) ^ (seed * 0xcb1ab31fu);
    h ^= h >> 13u;
    h *= 0x5bd1e995u;
    h ^= h >> 15u;
    return f32(h & 0x00ffffffu) / 16777216.0;
}
