// import common/material_types.wgsl
// import common/octahedral.wgsl
// import gbuffer/targets.wgsl
// import terrain/patch.wgsl
// The terrain into the G-buffer: patches from the LOD selection, shaded by a blend of sand, grass, rock
// and snow by height and slope, each optionally detailed by the terrain material's tiled textures.

struct TerrainOut {
    @builtin(position) clip: vec4<f32>,
    /// Camera-relative world position, metres.
    @location(0) position: vec3<f32>,
    /// The normal map's coordinates (the sample's centre over the map's size).
    @location(1) map_uv: vec2<f32>,
    /// Tiled texture coordinates (world x and z over the tile size, offset to line up far away).
    @location(2) tile_uv: vec2<f32>,
}

@vertex
fn vs_terrain(@builtin(vertex_index) vertex: u32, @builtin(instance_index) instance: u32) -> TerrainOut {
    return terrain_vertex(vertex, instance, frame.clip_from_world);
}

/// Vertex `vertex` of patch `instance` seen through `clip_from_world` (the camera's, or a light's).
fn terrain_vertex(vertex: u32, instance: u32, clip_from_world: mat4x4<f32>) -> TerrainOut {
    let v = patch_vertex(patches[instance], vertex);
    var out: TerrainOut;
    out.clip = clip_from_world * vec4<f32>(v.position, 1.0);
    out.position = v.position;
    let size = vec2<f32>(terrain.last_cell + 1);
    out.map_uv = (vec2<f32>(v.sample) + 0.5) / size;
    out.tile_uv = (v.position.xz + terrain.tile_offset_m) / terrain.tile_m;
    return out;
}

/// Layer colours (linear base colour) and roughness.
const SAND = vec4<f32>(0.62, 0.55, 0.40, 0.9);
const GRASS = vec4<f32>(0.16, 0.26, 0.07, 0.85);
const ROCK = vec4<f32>(0.30, 0.28, 0.26, 0.75);
const SNOW = vec4<f32>(0.85, 0.87, 0.90, 0.5);

/// The terrain's surface at a fragment: base colour, unit normal, roughness and occlusion.
struct TerrainSurface {
    base_color: vec3<f32>,
    normal: vec3<f32>,
    roughness: f32,
    occlusion: f32,
}

@fragment
fn fs_terrain(in: TerrainOut) -> GBufferOut {
    let s = terrain_surface(in);
    var out: GBufferOut;
    out.base_color = vec4<f32>(s.base_color, 1.0);
    out.normal = vec4<f32>(oct_encode(s.normal), 0.0, 0.0);
    out.material = vec4<f32>(0.0, s.roughness, s.occlusion, 0.0);
    out.emissive = vec4<f32>(0.0, 0.0, 0.0, 1.0);
    return out;
}

fn terrain_surface(in: TerrainOut) -> TerrainSurface {
    let xz = textureSample(terrain_normals, terrain_sampler, in.map_uv).xy;
    let n = normalize(vec3<f32>(xz.x, sqrt(max(1.0 - dot(xz, xz), 0.0)), xz.y));
    let height = in.position.y + terrain.camera_height_m;
    // Blend weights: smooth steps a few metres wide so layer edges do not alias.
    let sand = 1.0 - smoothstep(terrain.sand_top_m - 1.0, terrain.sand_top_m + 1.0, height);
    let snow = smoothstep(terrain.snow_line_m - 40.0, terrain.snow_line_m + 40.0, height) * smoothstep(terrain.rock_normal_y - 0.1, terrain.rock_normal_y + 0.1, n.y);
    let rock = 1.0 - smoothstep(terrain.rock_normal_y - 0.05, terrain.rock_normal_y + 0.05, n.y);
    var layer = mix(GRASS, SAND, sand);
    layer = mix(layer, SNOW, snow);
    layer = mix(layer, ROCK, rock * (1.0 - snow));
    var base = layer.rgb * material.base_color_factor.rgb;
    if has(MATERIAL_HAS_BASE_COLOR) {
        // Detail: the texture's variation around its mean, so the layer colours stay in charge.
        base *= 2.0 * textureSample(base_color_texture, terrain_sampler, in.tile_uv).rgb;
    }
    var roughness = layer.a;
    if has(MATERIAL_HAS_ROUGHNESS) {
        roughness *= 2.0 * channel(textureSample(roughness_texture, terrain_sampler, in.tile_uv), material.roughness_channel);
    }
    var occlusion = 1.0;
    if has(MATERIAL_HAS_OCCLUSION) {
        occlusion = channel(textureSample(occlusion_texture, terrain_sampler, in.tile_uv), material.occlusion_channel);
    }
    return TerrainSurface(clamp(base, vec3<f32>(0.0), vec3<f32>(1.0)), n, clamp(roughness, 0.04, 1.0), occlusion);
}
