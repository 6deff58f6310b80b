// Terrain data every terrain pass reads (mirrors runtime/src/terrain/shader.rs::Terrain) and the quadtree's
// geometry: where a node's samples stand and how far the camera is from them.
//
// Positions are camera-relative like everything else: a sample's offset from the camera is taken in
// whole samples (integers, exact) before it is scaled to metres, so f32 holds millimetres anywhere on a
// map hundreds of kilometres wide.

struct TerrainLevel {
    /// Nodes across (x) and down (y) this level; the index of its first node in `terrain_nodes` (z);
    /// unused (w).
    nodes: vec4<u32>,
}

struct Terrain {
    /// The sample cell the camera is over: column and row, as whole samples.
    camera_cell: vec2<i32>,
    /// The last sample's column and row.
    last_cell: vec2<i32>,
    /// The camera's offset from its cell's sample, metres (along columns, along rows).
    camera_offset_m: vec2<f32>,
    /// The camera's world height, metres.
    camera_height_m: f32,
    /// 1 when the ground's layer textures are bound, else 0 (the layers' plain colours).
    ground_layers: u32,
    /// Metres between samples, metres per 16-bit unit, metres of unit 0.
    spacing_m: f32,
    height_scale_m: f32,
    height_offset_m: f32,
    _pad1: f32,
    /// Pixels per unit of tan(angle) on the screen: viewport height / (2 tan(fov_y / 2)); the pixel
    /// error a node may have before it splits.
    pixels_per_tan: f32,
    pixel_error: f32,
    _pad2: vec2<f32>,
    /// Levels, quads along a patch's side, capacity of each node list and of the final and patch lists.
    level_count: u32,
    patch_quads: u32,
    node_capacity: u32,
    final_capacity: u32,
    /// The view frustum as planes in camera-relative world space: inside where dot(xyz, p) + w >= 0
    /// (left, right, bottom, top, near; the far plane is at infinity).
    frustum: array<vec4<f32>, 5>,
    /// Material: sand up to this height, snow from this height, metres; rock where the normal's y falls
    /// below `rock_normal_y`; metres a texture tile spans.
    sand_top_m: f32,
    snow_line_m: f32,
    rock_normal_y: f32,
    tile_m: f32,
    /// The camera's world x and z, and its height, modulo the far scale's tile (`tile_m * FAR_TILES`,
    /// metres), so tiled textures line up far away.
    tile_offset_m: vec2<f32>,
    tile_offset_y_m: f32,
    _pad3: f32,
    levels: array<TerrainLevel, 16>,
}

/// A node of the quadtree: column (x) and row (y) in its level's grid, its level (z, 0 the finest), and
/// in patches the levels of its west, north, east and south neighbours, one byte each (w).
alias TerrainNode = vec4<u32>;

/// Quads a node of `level` spans along a side.
fn node_quads(level: u32) -> u32 {
    return terrain.patch_quads << level;
}

/// Camera-relative x and z (metres) of sample column/row `s`.
fn sample_offset(s: vec2<u32>) -> vec2<f32> {
    let cells = vec2<i32>(s) - terrain.camera_cell;
    return vec2<f32>(cells) * terrain.spacing_m - terrain.camera_offset_m;
}

/// World height (metres) of a 16-bit sample value.
fn height_metres(sample: u32) -> f32 {
    return terrain.height_offset_m + terrain.height_scale_m * f32(sample);
}

/// A node's bounds, camera-relative: lowest corner (xyz) and highest; x and z clamped to the map.
struct Box {
    lo: vec3<f32>,
    hi: vec3<f32>,
}

fn node_box(node: TerrainNode, heights: vec2<f32>) -> Box {
    let quads = node_quads(node.z);
    let last = vec2<u32>(terrain.last_cell);
    let first = min(node.xy * quads, last);
    let end = min((node.xy + 1u) * quads, last);
    let a = sample_offset(first);
    let b = sample_offset(end);
    var box: Box;
    box.lo = vec3<f32>(a.x, heights.x - terrain.camera_height_m, a.y);
    box.hi = vec3<f32>(b.x, heights.y - terrain.camera_height_m, b.y);
    return box;
}

/// Whether `box` is outside one of the frustum's planes.
fn outside_frustum(box: Box) -> bool {
    for (var k = 0u; k < 5u; k += 1u) {
        let plane = terrain.frustum[k];
        let far_corner = select(box.lo, box.hi, plane.xyz >= vec3<f32>(0.0));
        if dot(plane.xyz, far_corner) + plane.w < 0.0 {
            return true;
        }
    }
    return false;
}

/// Distance from the camera (the origin) to `box`, metres.
fn box_distance(box: Box) -> f32 {
    return length(clamp(vec3<f32>(0.0), box.lo, box.hi));
}
