// import clouds/common.wgsl
// The clouds' shadow map: per texel of a square centred on the camera, lying on the layer's bottom,
// the transmittance of the sun's light through the layer above it (a march of the same density the
// view march samples, equal steps, each at its middle). The lighting reads it where the sun's ray
// from a surface meets the layer's bottom (shaders/shadows/sample.wgsl `cloud_shadow`); it follows
// the wind because the density does, and is made again each frame the sun, the camera or the time
// moves (`runtime/src/clouds/shadow.rs`).

struct CloudShadow {
    /// Unit, toward the sun.
    to_sun: vec3<f32>,
    /// Metres the map spans along x and z.
    extent_m: f32,
    /// Texels across (and down).
    size: u32,
    /// Steps through the layer.
    steps: u32,
    _pad0: u32,
    _pad1: u32,
}

@compute @workgroup_size(8, 8, 1)
fn cs_cloud_shadow(@builtin(global_invocation_id) id: vec3<u32>) {
    let n = cloud_shadow.size;
    if id.x >= n || id.y >= n {
        return;
    }
    let xz = ((vec2<f32>(id.xy) + 0.5) / f32(n) - 0.5) * cloud_shadow.extent_m;
    let start = vec3<f32>(xz.x, clouds.bottom_m - clouds.camera_altitude_m, xz.y);
    let to_sun = cloud_shadow.to_sun;
    let length = (clouds.top_m - clouds.bottom_m) / max(to_sun.y, 0.05);
    let steps = max(cloud_shadow.steps, 1u);
    let ds = length / f32(steps);
    var tau = 0.0;
    for (var k = 0u; k < steps; k++) {
        let p = start + to_sun * ((f32(k) + 0.5) * ds);
        tau += cloud_density(p, cloud_altitude(p));
    }
    let t = exp(-tau * ds * clouds.extinction_per_m);
    textureStore(cloud_shadow_out, id.xy, vec4<f32>(t, 0.0, 0.0, 1.0));
}
