// import common/frame.wgsl
// import ao/uniform.wgsl
// import taa/uniform.wgsl
// The occlusion's temporal filter (compute, one thread per pixel; only where TAA runs, whose
// matrices it reprojects with): the slices turn a little every frame (`gtao.rotation`), and each
// pixel's filtered visibility is averaged with what the same surface held in the frames before, up
// to AO_HISTORY_FRAMES of them. The history holds the visibility, the surface's distance along that
// frame's view and the frames averaged; a pixel's history is kept only where the surface it
// reprojects to lay at the same distance (within 2%), so nothing is carried across a disocclusion,
// and none after a cut (TAA's reset).

const AO_HISTORY_FRAMES: f32 = 8.0;

@compute @workgroup_size(8, 8, 1)
fn cs_ao_temporal(@builtin(global_invocation_id) id: vec3<u32>) {
    if any(id.xy >= gtao.size) {
        return;
    }
    let pixel = vec2<i32>(id.xy);
    let current = textureLoad(ao_current, pixel, 0).r;
    let depth = textureLoad(gbuffer_depth, pixel, 0);
    if depth <= 0.0 {
        textureStore(ao_history_out, pixel, vec4<f32>(1.0, 0.0, 0.0, 1.0));
        return;
    }
    let size = vec2<f32>(gtao.size);
    let uv = (vec2<f32>(pixel) + 0.5) / size;
    let ndc = vec2<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0);
    let world = taa.world_from_clip * vec4<f32>(ndc, depth, 1.0);
    let now = taa.clip_from_world * world;
    let before = taa.previous_clip_from_world * world;
    var out = vec3<f32>(current, now.w / world.w, 1.0);
    if taa.reset == 0u && before.w * world.w > 0.0 {
        let history_uv = (before.xy / before.w) * vec2<f32>(0.5, -0.5) + 0.5;
        if all(history_uv >= vec2<f32>(0.0)) && all(history_uv < vec2<f32>(1.0)) {
            let q = min(vec2<i32>(history_uv * size), vec2<i32>(gtao.size) - 1);
            let h = textureLoad(ao_history, q, 0);
            let distance = before.w / world.w;
            if abs(h.y - distance) <= 0.02 * distance {
                let count = min(h.z + 1.0, AO_HISTORY_FRAMES);
                out = vec3<f32>(mix(h.x, current, 1.0 / count), out.y, count);
            }
        }
    }
    textureStore(ao_history_out, pixel, vec4<f32>(out, 1.0));
}
