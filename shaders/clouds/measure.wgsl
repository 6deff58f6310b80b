// import clouds/common.wgsl
// Measurement: the march along given rays from the camera (direction xyz, surface distance w in
// metres), unjittered (each sample mid-step), writing the radiance (rgb, nits) and transmittance (a).

@compute @workgroup_size(64, 1, 1)
fn cs_measure(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= arrayLength(&cloud_rays) {
        return;
    }
    let ray = cloud_rays[id.x];
    let m = march_clouds(normalize(ray.xyz), ray.w, 0.5);
    cloud_results[id.x] = vec4<f32>(m.radiance, m.transmittance);
}
