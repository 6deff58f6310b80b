// import common/octahedral.wgsl
// import gbuffer/targets.wgsl
// Blades into the G-buffer: each instance a curved blade of three segments (a strip of seven vertices
// along a quadratic Bezier curve from the root, tapering to a point), bent by its own bend and the wind,
// double sided; translucent, so the sun behind a blade lights it through (see lighting/shade.wgsl).

const BLADE_SEGMENTS: u32 = 3u;

struct BladeOut {
    // Invariant: the surface-motion pass (grass/motion.wgsl) draws the same blades over this depth.
    @builtin(position) @invariant clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    /// 0 at the root, 1 at the tip.
    @location(1) along: f32,
    @location(2) @interpolate(flat) tint: f32,
}

/// A blade's vertex at the wind's `time_s`: camera-relative world position, and the curve's unit
/// tangent and the blade's side there (for its normal).
struct BladePoint {
    position: vec3<f32>,
    tangent: vec3<f32>,
    side: vec3<f32>,
    /// 0 at the root, 1 at the tip.
    along: f32,
}

fn blade_point(blade: Blade, vertex: u32, time_s: f32) -> BladePoint {
    let root = blade.root.xyz;
    let h = blade.shape.x;
    let facing = vec3<f32>(cos(blade.root.w), 0.0, sin(blade.root.w));
    let side = vec3<f32>(-facing.z, 0.0, facing.x);
    // Wind: a travelling gust along the wind direction, bending the tip down the wind.
    let world_xz = root.xz + terrain.camera_offset_m;
    let phase = dot(world_xz, grass.wind_direction) * 0.35 - time_s * grass.gust_speed * 0.35;
    let gust = grass.wind_strength * (0.6 + 0.4 * sin(phase + 6.2831853 * blade.shape.w));
    let wind = vec3<f32>(grass.wind_direction.x, 0.0, grass.wind_direction.y) * gust;
    let bend = facing * blade.shape.z + wind;
    // Control points: root, straight above it, and the tip leaned by the bend (kept at the blade's length).
    let lean = bend * h;
    let tip = root + normalize(vec3<f32>(0.0, h, 0.0) + lean) * h;
    let control = root + vec3<f32>(0.0, h, 0.0);
    let k = vertex / 2u;
    let t = f32(k) / f32(BLADE_SEGMENTS);
    let along_curve = mix(mix(root, control, t), mix(control, tip, t), t);
    let half_width = 0.5 * blade.shape.y * (1.0 - t);
    let offset = select(-1.0, 1.0, (vertex & 1u) == 1u) * half_width;
    var out: BladePoint;
    out.position = along_curve + side * offset;
    out.tangent = normalize(mix(control - root, tip - control, t));
    out.side = side;
    out.along = t;
    return out;
}

@vertex
fn vs_blade(@builtin(vertex_index) vertex: u32, @builtin(instance_index) instance: u32) -> BladeOut {
    let blade = blades[instance];
    let point = blade_point(blade, vertex, grass.time_s);
    var out: BladeOut;
    out.clip = frame.clip_from_world * vec4<f32>(point.position, 1.0);
    // The blade's face normal, leaned toward up so a field shades softly rather than blade by blade.
    let face = normalize(cross(point.side, point.tangent));
    out.normal = normalize(face + vec3<f32>(0.0, 1.5, 0.0));
    out.along = point.along;
    out.tint = blade.shape.w;
    return out;
}

@fragment
fn fs_blade(in: BladeOut, @builtin(front_facing) front: bool) -> GBufferOut {
    var n = normalize(in.normal);
    if !front {
        // The other face: its horizontal part turns around, the lean toward up stays.
        n = vec3<f32>(-n.x, n.y, -n.z);
    }
    let root_colour = vec3<f32>(0.04, 0.09, 0.02);
    let tip_colour = mix(vec3<f32>(0.18, 0.30, 0.05), vec3<f32>(0.30, 0.32, 0.08), in.tint);
    let base = mix(root_colour, tip_colour, in.along);
    var out: GBufferOut;
    out.base_color = vec4<f32>(base, 1.0);
    out.normal = vec4<f32>(oct_encode(n), 0.0, 0.0);
    // Occlusion grows toward the root, where blades shade each other.
    out.material = vec4<f32>(0.0, 0.65, mix(0.35, 1.0, in.along), grass.translucency);
    out.emissive = vec4<f32>(0.0, 0.0, 0.0, 1.0);
    return out;
}
