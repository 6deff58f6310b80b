// import common/frame.wgsl
// Metallic-roughness PBR (glTF 2.0's model): Lambert diffuse, Cook-Torrance specular with the GGX
// distribution, the height-correlated Smith visibility and Schlick's Fresnel (Karis 2013, Heitz 2014,
// Filament's notation). The ambient term is the split-sum environment BRDF (Karis' analytic fit for
// mobile) with multiple-scattering energy compensation (Fdez-Aguera 2019), so a white surface under a
// white uniform environment reflects exactly what it receives.

/// Perceptual roughness below this makes GGX a numerical spike (Filament's clamp).
const MIN_ROUGHNESS: f32 = 0.045;
/// Reflectance at normal incidence of dielectrics (4%, IOR 1.5).
const DIELECTRIC_F0: f32 = 0.04;

struct Surface {
    /// Linear RGB, [0, 1].
    base_color: vec3<f32>,
    /// [0, 1].
    metallic: f32,
    /// Perceptual roughness, [0, 1].
    roughness: f32,
    /// Ambient occlusion, [0, 1].
    occlusion: f32,
    /// Unit, the same space as the light and view vectors.
    normal: vec3<f32>,
    /// Share of the light arriving on the back that passes through to the front, diffusely, [0, 1]
    /// (thin leaves and blades; 0 for everything else).
    translucency: f32,
}

fn d_ggx(n_dot_h: f32, a: f32) -> f32 {
    let a2 = a * a;
    let d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

fn v_smith_ggx_correlated(n_dot_v: f32, n_dot_l: f32, a: f32) -> f32 {
    let a2 = a * a;
    let gv = n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2);
    let gl = n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2);
    return 0.5 / max(gv + gl, 1e-7);
}

fn f_schlick(f0: vec3<f32>, v_dot_h: f32) -> vec3<f32> {
    return f0 + (vec3<f32>(1.0) - f0) * pow(1.0 - v_dot_h, 5.0);
}

fn surface_f0(s: Surface) -> vec3<f32> {
    return mix(vec3<f32>(DIELECTRIC_F0), s.base_color, s.metallic);
}

/// Reflected light split by lobe, so a debug view (and a test) can look at one alone.
struct Lobes {
    diffuse: vec3<f32>,
    specular: vec3<f32>,
}

/// BRDF times the cosine of the light: multiply by the light's illuminance (lux) for radiance (nits).
/// `v` and `l` point away from the surface.
fn brdf_cos(s: Surface, v: vec3<f32>, l: vec3<f32>) -> Lobes {
    let n_dot_l = clamp(dot(s.normal, l), 0.0, 1.0);
    if n_dot_l <= 0.0 {
        return Lobes(vec3<f32>(0.0), vec3<f32>(0.0));
    }
    let h = normalize(v + l);
    let n_dot_v = max(dot(s.normal, v), 1e-4);
    let n_dot_h = clamp(dot(s.normal, h), 0.0, 1.0);
    let v_dot_h = clamp(dot(v, h), 0.0, 1.0);
    let roughness = max(s.roughness, MIN_ROUGHNESS);
    let a = roughness * roughness;
    let specular = d_ggx(n_dot_h, a) * v_smith_ggx_correlated(n_dot_v, n_dot_l, a) * f_schlick(surface_f0(s), v_dot_h);
    let diffuse = s.base_color * (1.0 - s.metallic) / PI;
    return Lobes(diffuse * n_dot_l, specular * n_dot_l);
}

/// Karis' analytic fit of the split-sum environment BRDF: (scale, bias) of F0.
fn env_brdf_approx(roughness: f32, n_dot_v: f32) -> vec2<f32> {
    let c0 = vec4<f32>(-1.0, -0.0275, -0.572, 0.022);
    let c1 = vec4<f32>(1.0, 0.0425, 1.04, -0.04);
    let r = roughness * c0 + c1;
    let a004 = min(r.x * r.x, exp2(-9.28 * n_dot_v)) * r.x + r.y;
    return vec2<f32>(-1.04, 1.04) * a004 + r.zw;
}
