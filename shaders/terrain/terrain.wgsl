// import common/material_types.wgsl
// import common/octahedral.wgsl
// import gbuffer/targets.wgsl
// import terrain/patch.wgsl
// The terrain into the G-buffer: patches from the LOD selection, shaded by a blend of sand, grass, rock
// and snow by height and slope, each with the ground's layer textures when the pack has them (bake's
// `ground` module; rock projected three ways), and all detailed by the terrain material's tiled
// textures when it has any.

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

/// Layer colours (linear base colour) and roughness: the ground without its layer textures.
const SAND = vec4<f32>(0.62, 0.55, 0.40, 0.9);
const GRASS = vec4<f32>(0.16, 0.26, 0.07, 0.85);
const ROCK = vec4<f32>(0.30, 0.28, 0.26, 0.75);
const SNOW = vec4<f32>(0.85, 0.87, 0.90, 0.5);
/// The layers' places in the ground's texture arrays.
const LAYER_SAND = 0;
const LAYER_GRASS = 1;
const LAYER_ROCK = 2;
const LAYER_SNOW = 3;
/// Near tiles in one far tile (runtime/src/terrain/shader.rs `FAR_TILES`), and the distances over
/// which the far scale takes over from the near one, metres.
const FAR_TILES = 8.0;
const FAR_FROM_M = 12.0;
const FAR_TO_M = 120.0;
/// Rock's tile, in near tiles (its features are coarser).
const ROCK_TILES = 2.0;

/// The terrain's surface at a fragment: base colour, unit normal, roughness and occlusion.
struct TerrainSurface {
    base_color: vec3<f32>,
    normal: vec3<f32>,
    roughness: f32,
    occlusion: f32,
}

@fragment
fn fs_terrain(in: TerrainOut) -> GBufferOut {
    let s = terrain_surface(in, true);
    var out: GBufferOut;
    out.base_color = vec4<f32>(s.base_color, 1.0);
    out.normal = vec4<f32>(oct_encode(s.normal), 0.0, 0.0);
    out.material = vec4<f32>(0.0, s.roughness, s.occlusion, 0.0);
    out.emissive = vec4<f32>(0.0, 0.0, 0.0, 1.0);
    return out;
}

/// A layer's texel: albedo with roughness in alpha, and the tangent-space normal's x and y.
struct GroundTexel {
    albedo: vec4<f32>,
    tangent: vec2<f32>,
}

/// Layer `layer` at tile coordinates `uv` (gradients `dx`, `dy`), `far` of the way to the far scale.
fn ground_texel(layer: i32, uv: vec2<f32>, dx: vec2<f32>, dy: vec2<f32>, far: f32) -> GroundTexel {
    var albedo = vec4<f32>(0.0);
    var tangent = vec2<f32>(0.0);
    if far < 1.0 {
        let w = 1.0 - far;
        albedo += w * textureSampleGrad(ground_albedo, terrain_sampler, uv, layer, dx, dy);
        tangent += w * textureSampleGrad(ground_normal, terrain_sampler, uv, layer, dx, dy).xy;
    }
    if far > 0.0 {
        let s = 1.0 / FAR_TILES;
        albedo += far * textureSampleGrad(ground_albedo, terrain_sampler, uv * s, layer, dx * s, dy * s);
        tangent += far * textureSampleGrad(ground_normal, terrain_sampler, uv * s, layer, dx * s, dy * s).xy;
    }
    return GroundTexel(albedo, tangent * 2.0 - 1.0);
}

/// A lattice point's hash in [0, 1).
fn lattice_hash(p: vec2<i32>) -> f32 {
    var h = (u32(p.x) * 0x8da6b343u) ^ (u32(p.y) * 0xd8163841u);
    h ^= h >> 16u;
    h *= 0x7feb352du;
    h ^= h >> 15u;
    h *= 0x846ca68bu;
    h ^= h >> 16u;
    return f32(h >> 8u) / 16777216.0;
}

/// Value noise in [0, 1], one lattice cell per unit, smoothstep-faded.
fn value_noise(p: vec2<f32>) -> f32 {
    let cell = floor(p);
    let f = p - cell;
    let u = f * f * (3.0 - 2.0 * f);
    let c = vec2<i32>(cell);
    let a = lattice_hash(c);
    let b = lattice_hash(c + vec2<i32>(1, 0));
    let d = lattice_hash(c + vec2<i32>(0, 1));
    let e = lattice_hash(c + vec2<i32>(1, 1));
    return mix(mix(a, b, u.x), mix(d, e, u.x), u.y);
}

/// `detailed`: with the ground's layer textures, when bound; else the layers' plain colours (what
/// the reflective shadow map, which only needs the diffuse colour at its coarse texels, draws).
fn terrain_surface(in: TerrainOut, detailed: bool) -> TerrainSurface {
    let xz = textureSample(terrain_normals, terrain_sampler, in.map_uv).xy;
    let n = normalize(vec3<f32>(xz.x, sqrt(max(1.0 - dot(xz, xz), 0.0)), xz.y));
    let height = in.position.y + terrain.camera_height_m;
    // Large-scale variation, from world metres (the map's sample coordinates): hides the tiling.
    let world = in.map_uv * vec2<f32>(terrain.last_cell + 1) * terrain.spacing_m;
    let broad = 0.4 * value_noise(world / 13.0 + 3.0) + 0.35 * value_noise(world / 47.0) + 0.25 * value_noise(world / 211.0 + 17.0);
    let patches = value_noise(world / 90.0 + 5.0);
    // Blend weights: smooth steps a few metres wide so layer edges do not alias, moved by the
    // variation so the lines wander.
    let sand_top = terrain.sand_top_m + 3.0 * (patches - 0.5);
    let snow_line = terrain.snow_line_m + 120.0 * (broad - 0.5);
    let rock_y = terrain.rock_normal_y + 0.08 * (patches - 0.5);
    let sand = 1.0 - smoothstep(sand_top - 1.0, sand_top + 1.0, height);
    let snow = smoothstep(snow_line - 40.0, snow_line + 40.0, height) * smoothstep(rock_y - 0.1, rock_y + 0.1, n.y);
    let rock = (1.0 - smoothstep(rock_y - 0.05, rock_y + 0.05, n.y)) * (1.0 - snow);
    // The layers' shares: grass under sand, under snow, under rock.
    let w = vec4<f32>(
        sand * (1.0 - snow) * (1.0 - rock),
        (1.0 - sand) * (1.0 - snow) * (1.0 - rock),
        rock,
        snow * (1.0 - rock),
    );
    var layer = w.x * SAND + w.y * GRASS + w.z * ROCK + w.w * SNOW;
    var normal = n;
    if detailed && terrain.ground_layers != 0u {
        // Tile coordinates in one frame for every projection (the camera's offset modulo the far tile
        // keeps them small); their gradients are taken here, in uniform control flow.
        let q = (in.position + vec3<f32>(terrain.tile_offset_m.x, terrain.tile_offset_y_m, terrain.tile_offset_m.y)) / terrain.tile_m;
        let qx = dpdx(q);
        let qy = dpdy(q);
        let far = smoothstep(FAR_FROM_M, FAR_TO_M, length(in.position));
        layer = vec4<f32>(0.0);
        var sum = vec3<f32>(0.0);
        for (var k = 0; k < 4; k++) {
            if w[k] <= 1e-3 || k == LAYER_ROCK {
                continue;
            }
            let t = ground_texel(k, q.xz, qx.xz, qy.xz, far);
            layer += w[k] * t.albedo;
            sum += w[k] * vec3<f32>(n.x + t.tangent.x, n.y, n.z + t.tangent.y);
        }
        if w[LAYER_ROCK] > 1e-3 {
            // Rock projected three ways, weighted by the normal's axes (triplanar).
            var axes = pow(abs(n), vec3<f32>(4.0));
            axes /= axes.x + axes.y + axes.z;
            let r = 1.0 / ROCK_TILES;
            var rock_albedo = vec4<f32>(0.0);
            var rock_normal = vec3<f32>(0.0);
            if axes.x > 1e-3 {
                let t = ground_texel(LAYER_ROCK, q.zy * r, qx.zy * r, qy.zy * r, far);
                rock_albedo += axes.x * t.albedo;
                rock_normal += axes.x * vec3<f32>(n.x, n.y + t.tangent.y, n.z + t.tangent.x);
            }
            if axes.y > 1e-3 {
                let t = ground_texel(LAYER_ROCK, q.xz * r, qx.xz * r, qy.xz * r, far);
                rock_albedo += axes.y * t.albedo;
                rock_normal += axes.y * vec3<f32>(n.x + t.tangent.x, n.y, n.z + t.tangent.y);
            }
            if axes.z > 1e-3 {
                let t = ground_texel(LAYER_ROCK, q.xy * r, qx.xy * r, qy.xy * r, far);
                rock_albedo += axes.z * t.albedo;
                rock_normal += axes.z * vec3<f32>(n.x + t.tangent.x, n.y + t.tangent.y, n.z);
            }
            layer += w[LAYER_ROCK] * rock_albedo;
            sum += w[LAYER_ROCK] * rock_normal;
        }
        // The shares sum to 1 and each perturbed normal has y >= n.y > 0 on the top projection, so
        // the sum is long; a degenerate one keeps the map's normal.
        if dot(sum, sum) > 1e-6 {
            normal = normalize(sum);
        }
    }
    // Dry patches in the grass, and the broad variation's light and shade.
    let dry = 0.5 * smoothstep(0.55, 0.85, patches) * w[LAYER_GRASS];
    var base = mix(layer.rgb, vec3<f32>(0.24, 0.22, 0.09), dry) * mix(0.7, 1.3, broad) * material.base_color_factor.rgb;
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
    return TerrainSurface(clamp(base, vec3<f32>(0.0), vec3<f32>(1.0)), normal, clamp(roughness, 0.04, 1.0), occlusion);
}
