// import terrain/common.wgsl
// A patch's vertices: a grid of (patch_quads + 1)^2 vertices, `vertex_index` row-major, every
// `1 << level` samples from the node's corner. Vertices on an edge shared with a coarser neighbour move
// onto that neighbour's nearest vertex (rounding half up, clamped to the map like its own), so both sides
// of the edge have the same vertices and no crack or T-junction can open, whatever the level difference.
// A corner on two such edges follows the coarser neighbour.

struct PatchVertex {
    /// Sample column and row.
    sample: vec2<u32>,
    /// Camera-relative world position, metres.
    position: vec3<f32>,
}

fn snap(s: u32, level: u32, last: u32) -> u32 {
    let step = 1u << level;
    return min((s + step / 2u) / step * step, last);
}

fn neighbour(node: TerrainNode, side: u32) -> u32 {
    return (node.w >> (8u * side)) & 0xffu;
}

fn patch_vertex(node: TerrainNode, vertex: u32) -> PatchVertex {
    let quads = terrain.patch_quads;
    let grid = vec2<u32>(vertex % (quads + 1u), vertex / (quads + 1u));
    let level = node.z;
    let last = vec2<u32>(terrain.last_cell);
    var s = node.xy * node_quads(level) + grid * (1u << level);
    // The coarser neighbour along a vertical (west / east) and a horizontal (north / south) edge.
    var along_rows = level;
    if grid.x == 0u {
        along_rows = neighbour(node, 0u);
    } else if grid.x == quads {
        along_rows = neighbour(node, 2u);
    }
    var along_columns = level;
    if grid.y == 0u {
        along_columns = neighbour(node, 1u);
    } else if grid.y == quads {
        along_columns = neighbour(node, 3u);
    }
    if along_rows > level && along_rows >= along_columns {
        s.y = snap(s.y, along_rows, last.y);
    } else if along_columns > level {
        s.x = snap(s.x, along_columns, last.x);
    }
    s = min(s, last);
    let h = textureLoad(terrain_heights, s, 0).x;
    var out: PatchVertex;
    out.sample = s;
    let xz = sample_offset(s);
    out.position = vec3<f32>(xz.x, height_metres(h) - terrain.camera_height_m, xz.y);
    return out;
}
