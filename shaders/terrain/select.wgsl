// import terrain/common.wgsl
// LOD selection over the quadtree (after Far Cry 5, GDC 2018), one pass a level from the root down.
// Each pass reads one node list and writes the other (ping-pong): a node whose projected geometric error
// exceeds the pixel threshold puts its children in the next list, any other node becomes final.
// `lod_finish` (terrain/finish.wgsl) turns the written list's count into the next pass's indirect
// dispatch; `lod_map` writes each final node's level into the texels of the finest grid it covers.

/// Pixels the node's geometric error spans on the screen, seen from its nearest point.
fn projected_error(box: Box, error: f32) -> f32 {
    return error * terrain.pixels_per_tan / max(box_distance(box), 1e-3);
}

@compute @workgroup_size(64)
fn lod_select(@builtin(global_invocation_id) id: vec3<u32>) {
    let input = atomicLoad(&lod_counts[3]);
    if id.x >= atomicLoad(&lod_counts[input]) {
        return;
    }
    let capacity = terrain.node_capacity;
    let node = lod_lists[input * capacity + id.x];
    let level = terrain.levels[node.z].nodes;
    let bounds = terrain_nodes[level.z + node.y * level.x + node.x];
    let box = node_box(node, bounds.xy);
    let split = node.z > 0u && !outside_frustum(box) && projected_error(box, bounds.z) > terrain.pixel_error;
    var children_written = false;
    if split {
        let child_level = terrain.levels[node.z - 1u].nodes;
        var children: array<vec2<u32>, 4>;
        var n = 0u;
        for (var k = 0u; k < 4u; k += 1u) {
            let c = node.xy * 2u + vec2<u32>(k & 1u, k >> 1u);
            if c.x < child_level.x && c.y < child_level.y {
                children[n] = c;
                n += 1u;
            }
        }
        let output = 1u - input;
        let slot = atomicAdd(&lod_counts[output], n);
        // A full list keeps the node whole (its children that fit still refine it: overlap, never a hole).
        for (var k = 0u; k < n; k += 1u) {
            if slot + k < capacity {
                lod_lists[output * capacity + slot + k] = TerrainNode(children[k], node.z - 1u, 0u);
            }
        }
        children_written = slot + n <= capacity;
    }
    if !children_written {
        let slot = atomicAdd(&lod_counts[2], 1u);
        if slot < terrain.final_capacity {
            lod_final[slot] = node;
        }
    }
}

/// One workgroup a final node: its level into every finest-grid texel it covers.
@compute @workgroup_size(64)
fn lod_map(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let node = lod_final[group.x];
    let finest = terrain.levels[0].nodes.xy;
    let side = 1u << node.z;
    let first = node.xy * side;
    let size = min(first + side, finest) - first;
    for (var k = local; k < size.x * size.y; k += 64u) {
        let texel = first + vec2<u32>(k % size.x, k / size.x);
        textureStore(lod_map_out, texel, vec4<u32>(node.z, 0u, 0u, 0u));
    }
}
