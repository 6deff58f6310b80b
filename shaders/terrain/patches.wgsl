// import terrain/common.wgsl
// Patch generation: every final node becomes a patch with its neighbours' levels (read from the LOD
// map) for the vertex stage's stitching; all patches go to the shadow list, those in the frustum to the
// camera's list, each list counted into its indirect draw.

/// The level of the node covering finest-grid texel `texel`, or `own` where that is off the map.
fn neighbour_level(texel: vec2<i32>, own: u32) -> u32 {
    let finest = vec2<i32>(terrain.levels[0].nodes.xy);
    if any(texel < vec2<i32>(0)) || any(texel >= finest) {
        return own;
    }
    return max(textureLoad(lod_map_in, texel, 0).x, own);
}

@compute @workgroup_size(64)
fn lod_patches(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= min(atomicLoad(&lod_counts[2]), terrain.final_capacity) {
        return;
    }
    let node = lod_final[id.x];
    let side = i32(1u << node.z);
    let first = vec2<i32>(node.xy) * side;
    let west = neighbour_level(first + vec2<i32>(-1, 0), node.z);
    let north = neighbour_level(first + vec2<i32>(0, -1), node.z);
    let east = neighbour_level(first + vec2<i32>(side, 0), node.z);
    let south = neighbour_level(first + vec2<i32>(0, side), node.z);
    let drawn = TerrainNode(node.xyz, west | (north << 8u) | (east << 16u) | (south << 24u));
    let all = atomicAdd(&lod_draws.all.instance_count, 1u);
    patches_all[all] = drawn;
    let level = terrain.levels[node.z].nodes;
    let bounds = terrain_nodes[level.z + node.y * level.x + node.x];
    if !outside_frustum(node_box(node, bounds.xy)) {
        let visible = atomicAdd(&lod_draws.visible.instance_count, 1u);
        patches_visible[visible] = drawn;
    }
}
