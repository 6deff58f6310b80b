// import grass/common.wgsl
// import terrain/common.wgsl
// Blades near the camera, generated every frame: one thread a cell of a camera-centred grid (cells fixed
// in the world, so a blade stays where it grew as the camera moves). A cell keeps its blade with a
// probability falling with distance past `blade.z` (blades there widen to cover as much ground), not on
// sand, rock, snow or under water, nor under the scene's objects, and only inside the frustum; kept blades are appended to the blade
// buffer and counted into the indirect draw.

struct GrassDraw {
    vertex_count: u32,
    instance_count: atomic<u32>,
    first_vertex: u32,
    first_instance: u32,
}

/// Terrain height (metres, world) at camera-relative x and z, on the full-resolution surface.
fn terrain_height(xz: vec2<f32>) -> f32 {
    let s = vec2<f32>(terrain.camera_cell) + (xz + terrain.camera_offset_m) / terrain.spacing_m;
    let last = vec2<f32>(terrain.last_cell);
    let p = clamp(s, vec2<f32>(0.0), last);
    let base = vec2<u32>(min(floor(p), max(last - 1.0, vec2<f32>(0.0))));
    let f = p - vec2<f32>(base);
    let top = vec2<u32>(last);
    let a = height_metres(textureLoad(terrain_heights, base, 0).x);
    let b = height_metres(textureLoad(terrain_heights, min(base + vec2<u32>(1u, 0u), top), 0).x);
    let c = height_metres(textureLoad(terrain_heights, min(base + vec2<u32>(0u, 1u), top), 0).x);
    let d = height_metres(textureLoad(terrain_heights, min(base + vec2<u32>(1u, 1u), top), 0).x);
    // The quads' split, as the terrain is drawn (see terrain/patch.wgsl).
    if f.x >= f.y {
        return a + f.x * (b - a) + f.y * (d - b);
    }
    return a + f.y * (c - a) + f.x * (d - c);
}

/// Whether a footprint of the scene's objects covers world `world_xz` (metres from the terrain's first
/// sample): no grass grows under buildings and through floors.
fn excluded(world_xz: vec2<f32>) -> bool {
    for (var k = 0u; k < grass.exclusion_count; k += 1u) {
        let r = grass_exclusions[k];
        if all(world_xz >= r.xy) && all(world_xz <= r.zw) {
            return true;
        }
    }
    return false;
}

/// Whether the terrain at camera-relative `xz` (world height `height`) grows grass.
fn grows(xz: vec2<f32>, height: f32) -> bool {
    let s = vec2<f32>(terrain.camera_cell) + (xz + terrain.camera_offset_m) / terrain.spacing_m;
    let texel = vec2<i32>(clamp(round(s), vec2<f32>(0.0), vec2<f32>(terrain.last_cell)));
    let n = textureLoad(terrain_normals, texel, 0).xy;
    let up = sqrt(max(1.0 - dot(n, n), 0.0));
    return height > terrain.sand_top_m && height < terrain.snow_line_m - 40.0 && up > terrain.rock_normal_y + 0.1;
}

@compute @workgroup_size(8, 8)
fn grass_generate(@builtin(global_invocation_id) id: vec3<u32>) {
    let side = u32(grass.cells);
    if id.x >= side || id.y >= side {
        return;
    }
    let cell = grass.first_cell + vec2<i32>(id.xy);
    let jitter = vec2<f32>(hash(cell.x, cell.y, 1u), hash(cell.x, cell.y, 2u));
    let xz = grass.corner_m + (vec2<f32>(id.xy) + jitter) * grass.cell_m;
    let distance = length(xz);
    let radius = grass.radius_m;
    if distance >= radius {
        return;
    }
    // Density: all cells within `blade.z`, then falling as 1 / d^2 (a constant count per screen area).
    let full = grass.full_density_m;
    let keep = min(1.0, (full * full) / max(distance * distance, 1e-6));
    if hash(cell.x, cell.y, 3u) >= keep {
        return;
    }
    let height = terrain_height(xz);
    let world_xz = (vec2<f32>(cell) + jitter) * grass.cell_m;
    if !grows(xz, height) || excluded(world_xz) {
        return;
    }
    // Blades shrink to nothing at the radius, so the edge of the grass never pops.
    let fade = 1.0 - smoothstep(0.7 * radius, radius, distance);
    let blade_height = grass.blade_height_m * (0.6 + 0.8 * hash(cell.x, cell.y, 4u)) * fade;
    let root = vec3<f32>(xz.x, height - terrain.camera_height_m, xz.y);
    let centre = root + vec3<f32>(0.0, 0.5 * blade_height, 0.0);
    var box: Box;
    box.lo = centre - vec3<f32>(blade_height);
    box.hi = centre + vec3<f32>(blade_height);
    if outside_frustum(box) || blade_height <= 0.0 {
        return;
    }
    let slot = atomicAdd(&grass_draw.instance_count, 1u);
    if slot >= u32(grass.max_blades) {
        atomicSub(&grass_draw.instance_count, 1u);
        return;
    }
    var blade: Blade;
    blade.root = vec4<f32>(root, 6.2831853 * hash(cell.x, cell.y, 5u));
    let width = grass.blade_width_m * inverseSqrt(keep);
    blade.shape = vec4<f32>(blade_height, width, 0.15 + 0.35 * hash(cell.x, cell.y, 6u), hash(cell.x, cell.y, 7u));
    blades_out[slot] = blade;
}
