// Terrain data every terrain pass reads (mirrors runtime/src/frame_data.rs::Terrain) and the quadtree's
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
    /// The sample cell the camera is over: column (x), row (y), as whole samples; the last sample's
    /// column (z) and row (w).
    camera_cell: vec4<i32>,
    /// The camera's offset from its cell's sample, metres (x along columns, y along rows); the camera's
    /// world height, metres (z); unused (w).
    camera_offset: vec4<f32>,
    /// Metres between samples (x), metres per 16-bit unit (y), metres of unit 0 (z); unused (w).
    scale: vec4<f32>,
    /// Pixels per unit of tan(angle) on the screen: viewport height / (2 tan(fov_y / 2)) (x); the pixel
    /// error a node may have before it splits (y); unused (zw).
    lod: vec4<f32>,
    /// Levels (x), quads along a patch's side (y), capacity of each node list (z) and of the final and
    /// patch lists (w).
    counts: vec4<u32>,
    /// The view frustum as planes in camera-relative world space: inside where dot(xyz, p) + w >= 0
    /// (left, right, bottom, top, near; the far plane is at infinity).
    frustum: array<vec4<f32>, 5>,
    /// Material: sand up to this height (x), snow from this height (y), metres; rock where the normal's
    /// y falls below (z); metres a texture tile spans (w).
    material: vec4<f32>,
    /// The camera's world x and z modulo `material.w` (metres), so tiled textures line up far away.
    tile_offset: vec4<f32>,
    levels: array<TerrainLevel, 16>,
}

/// A node of the quadtree: column (x) and row (y) in its level's grid, its level (z, 0 the finest), and
/// in patches the levels of its west, north, east and south neighbours, one byte each (w).
alias TerrainNode = vec4<u32>;

/// Quads a node of `level` spans along a side.
fn node_quads(level: u32) -> u32 {
    return terrain.counts.y << level;
}

/// Camera-relative x and z (metres) of sample column/row `s`.
fn sample_offset(s: vec2<u32>) -> vec2<f32> {
    let cells = vec2<i32>(s) - terrain.camera_cell.xy;
    return vec2<f32>(cells) * terrain.scale.x - terrain.camera_offset.xy;
}

/// World height (metres) of a 16-bit sample value.
fn height_metres(sample: u32) -> f32 {
    return terrain.scale.z + terrain.scale.y * f32(sample);
}

/// A node's bounds, camera-relative: lowest corner (xyz) and highest; x and z clamped to the map.
struct Box {
    lo: vec3<f32>,
    hi: vec3<f32>,
}

fn node_box(node: TerrainNode, heights: vec2<f32>) -> Box {
    let quads = node_quads(node.z);
    let last = vec2<u32>(terrain.camera_cell.zw);
    let first = min(node.xy * quads, last);
    let end = min((node.xy + 1u) * quads, last);
    let a = sample_offset(first);
    let b = sample_offset(end);
    var box: Box;
    box.lo = vec3<f32>(a.x, heights.x - terrain.camera_offset.z, a.y);
    box.hi = vec3<f32>(b.x, heights.y - terrain.camera_offset.z, b.y);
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
