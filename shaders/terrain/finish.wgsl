// import terrain/state.wgsl
// Between the LOD selection's passes (one thread): sizes the next pass's dispatch from the list just
// written, and the LOD map's and patch generation's from the final nodes.

/// After a pass: the list it wrote becomes the next input, with its dispatch; the list it read is emptied.
@compute @workgroup_size(1)
fn lod_finish() {
    let input = atomicLoad(&lod_counts[3]);
    let output = 1u - input;
    let written = min(atomicLoad(&lod_counts[output]), terrain.node_capacity);
    atomicStore(&lod_counts[output], written);
    lod_dispatch[output] = vec4<u32>((written + LOD_GROUP - 1u) / LOD_GROUP, 1u, 1u, 0u);
    atomicStore(&lod_counts[input], 0u);
    atomicStore(&lod_counts[3], output);
    let finals = min(atomicLoad(&lod_counts[2]), terrain.final_capacity);
    lod_dispatch[2] = vec4<u32>((finals + LOD_GROUP - 1u) / LOD_GROUP, 1u, 1u, 0u);
    lod_dispatch[3] = vec4<u32>(finals, 1u, 1u, 0u);
}
