// The LOD selection's counters and the indirect draws it fills (mirrors runtime/src/terrain/shader.rs):
// each frame starts with the root alone in list 0. The counters (`lod_counts`) hold the nodes in list 0
// and list 1, the final nodes, and which list the next pass reads (0 or 1); the dispatches of each pass
// are in a buffer of their own (`lod_dispatch`, written by `lod_finish`), because a buffer a dispatch
// reads its size from cannot be bound in it.

struct DrawArgs {
    index_count: u32,
    instance_count: atomic<u32>,
    first_index: u32,
    base_vertex: i32,
    first_instance: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

/// Patches the camera sees (the G-buffer's draw) and every patch (the sun's shadow maps' draw).
struct LodDraws {
    visible: DrawArgs,
    all: DrawArgs,
}

const LOD_GROUP: u32 = 64u;
