// Grass shared by its passes (mirrors runtime/src/grass/shader.rs::Grass and ::BLADE_BYTES): a grid of candidate
// cells around the camera, each holding at most one blade.

struct Grass {
    /// The grid's first cell, whole cells from the terrain's sample (0, 0).
    first_cell: vec2<i32>,
    /// Cells a side of the grid.
    cells: i32,
    /// The blade buffer's capacity.
    max_blades: i32,
    /// Camera-relative x and z (metres) of the first cell's corner.
    corner_m: vec2<f32>,
    /// Metres a cell spans.
    cell_m: f32,
    /// The radius (metres) where grass ends.
    radius_m: f32,
    /// Blade height and width at full density, metres.
    blade_height_m: f32,
    blade_width_m: f32,
    /// Radius of full density, metres.
    full_density_m: f32,
    /// The seconds the wind has blown.
    time_s: f32,
    /// The wind's unit direction in x and z.
    wind_direction: vec2<f32>,
    /// The wind's strength: 0 none .. 1 blades bent flat.
    wind_strength: f32,
    /// Gust speed, metres a second.
    gust_speed: f32,
    /// Translucency of a blade (0 .. 1: the share of light from behind it that passes through).
    translucency: f32,
    /// Footprints in `grass_exclusions`, where nothing grows.
    exclusion_count: u32,
    /// The wind's time at the previous frame (the blades' motion for temporal anti-aliasing).
    previous_time_s: f32,
    _pad: u32,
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
