// import ibl/sky.wgsl
// The ambient's specular light from the sky's radiance cube (ibl/prefilter.wgsl), integrated against
// the GGX BRDF per pixel rather than by the split sum: filtered importance sampling (Krivanek and
// Colbert 2008) of the visible normals (Dupuy and Benyoub 2023's spherical caps), each sample read
// from the cube at the mip whose texels cover the sample's share of the solid angle. So the
// view, the Fresnel of each direction and the shadowing all weigh the sky's light where it comes
// from, which the split sum's normal = view assumption loses at grazing angles and around the
// horizon. The lobe's directional albedo, for the diffuse's share and the energy compensation, stays
// on the table (integrated once when the cube is made: runtime/src/ibl).

/// The Hammersley point `i` of `count` (Van der Corput in base 2 for the second coordinate).
fn ibl_hammersley(i: u32, count: u32) -> vec2<f32> {
    return vec2<f32>(f32(reverseBits(i)) * 2.3283064365386963e-10, (f32(i) + 0.5) / f32(count));
}

/// A GGX microfacet normal of roughness `a` seen from `v` (local frame, +z the normal), drawn from the
/// distribution of visible normals by the point `u` in the unit square.
fn ibl_sample_visible_normal(u: vec2<f32>, v: vec3<f32>, a: f32) -> vec3<f32> {
    let stretched = normalize(vec3<f32>(v.xy * a, v.z));
    let phi = 2.0 * PI * u.x;
    let z = (1.0 - u.y) * (1.0 + stretched.z) - stretched.z;
    let sin_theta = sqrt(clamp(1.0 - z * z, 0.0, 1.0));
    let h = vec3<f32>(sin_theta * cos(phi), sin_theta * sin(phi), z) + stretched;
    return normalize(vec3<f32>(h.xy * a, max(h.z, 0.0)));
}

/// Smith's masking of GGX roughness `a` for a direction at cosine `c` to the normal.
fn ibl_smith_g1(c: f32, a: f32) -> f32 {
    return 2.0 * c / (c + sqrt(a * a + (1.0 - a * a) * c * c));
}

/// The specular lobe's single-scattering reflected radiance for normal `n` seen from `v` at
/// perceptual `roughness` (already clamped) with reflectance `f0`; `single` (the directional albedo)
/// is the split sum's, unused here.
fn ambient_specular_single(n: vec3<f32>, v: vec3<f32>, roughness: f32, f0: vec3<f32>, single: vec3<f32>) -> vec3<f32> {
    let a = roughness * roughness;
    let up = select(vec3<f32>(0.0, 0.0, 1.0), vec3<f32>(1.0, 0.0, 0.0), abs(n.z) > 0.999);
    let tx = normalize(cross(up, n));
    let ty = cross(n, tx);
    let local_v = vec3<f32>(dot(v, tx), dot(v, ty), max(dot(v, n), 1e-4));
    let n_dot_v = local_v.z;
    let g1_v = ibl_smith_g1(n_dot_v, a);
    let top = f32(textureNumLevels(ibl_cube) - 1u);
    let size = f32(textureDimensions(ibl_cube).x);
    let texels_per_steradian = 6.0 * size * size / (4.0 * PI);
    var sum = vec3<f32>(0.0);
    for (var i = 0u; i < ibl_light.samples; i++) {
        let h = ibl_sample_visible_normal(ibl_hammersley(i, ibl_light.samples), local_v, a);
        let v_dot_h = min(dot(local_v, h), 1.0);
        let l = 2.0 * v_dot_h * h - local_v;
        if l.z <= 0.0 || v_dot_h <= 0.0 {
            continue;
        }
        // The sample's density over directions, and the mip whose texels each hold that share of
        // the sphere (mip 0's texel a solid angle of 4 pi / (6 size^2)).
        let density = g1_v * d_ggx(h.z, a) / (4.0 * n_dot_v);
        let share = ibl_light.share / (f32(ibl_light.samples) * max(density, 1e-6));
        let lod = 0.5 * log2(share * texels_per_steradian);
        let world_l = tx * l.x + ty * l.y + n * l.z;
        // Finer than mip 0's texels, which average the sky over 1.4 degrees (at 64 texels a face)
        // and miss its detail at the horizon, the lobe reads the sky itself.
        var radiance = textureSampleLevel(ibl_cube, ibl_sampler, world_l, clamp(lod, 0.0, top)).rgb;
        if lod < 0.0 {
            radiance = mix(ibl_sky(normalize(world_l)), radiance, saturate(lod + 1.0));
        }
        // f cos / density = F G2 / G1(v).
        let g2 = 4.0 * n_dot_v * l.z * v_smith_ggx_correlated(n_dot_v, l.z, a);
        sum += radiance * f_schlick(f0, v_dot_h) * (g2 / g1_v);
    }
    return sum / f32(ibl_light.samples);
}

fn ambient_env_brdf(roughness: f32, n_dot_v: f32) -> vec2<f32> {
    let n = vec2<f32>(textureDimensions(ibl_dfg));
    let uv = (vec2<f32>(clamp(n_dot_v, 0.0, 1.0), clamp(roughness, 0.0, 1.0)) * (n - 1.0) + 0.5) / n;
    return textureSampleLevel(ibl_dfg, ibl_sampler, uv, 0.0).rg;
}
