// The ocean's uniform and what its passes share. Layout mirrors runtime/src/ocean/shader.rs (`Ocean`).
// Field conventions (the FFT's packing, `formats::ocean` for the physics): each cascade's simulation
// holds two planes of vec4 per texel, each vec4 two complex numbers; after the inverse FFT plane 0
// is (D_x, h, D_z, dD_x/dz) and plane 1 (dh/dx, dh/dz, dD_x/dx, dD_z/dz), metres and metres per metre.

struct Ocean {
    /// FFT size N, cascades, log2 N, grid quads a side.
    fft_size: u32,
    cascade_count: u32,
    log2_fft_size: u32,
    grid_quads: u32,
    /// Each cascade's patch side, metres.
    patch_m: vec4<f32>,
    /// Each cascade's mean square slope (dh/dx^2 + dh/dz^2): roughness where its waves are too fine to draw.
    slope_variance: vec4<f32>,
    /// Where the camera stands in each cascade's patch, in patches: cascades 0, 1 (xy, zw) and 2, 3.
    camera_uv: array<vec4<f32>, 2>,
    /// Time modulo the repeat period: whole seconds (below), the fraction of a second (last field).
    time_whole_s: u32,
    choppiness: f32,
    /// The mean surface's height over the camera (m).
    surface_height_m: f32,
    /// The planet's radius (m, for the surface's curvature).
    planet_radius_m: f32,
    /// The grid: its centre from the camera (x, z, metres), half its side (m), its warp (see
    /// `grid_offset`).
    grid_centre_m: vec2<f32>,
    grid_extent_m: f32,
    grid_warp: f32,
    /// Absorption, 1/m; the debug view (0 off, 1 foam / Jacobian / normal).
    absorption_per_m: vec3<f32>,
    debug_view: f32,
    /// Scattering, 1/m; the smallest roughness (GGX alpha) of the water.
    scattering_per_m: vec3<f32>,
    min_roughness: f32,
    time_fraction_s: f32,
}

/// One mode of a cascade: h0(k) (xy) and conj(h0(-k)) (zw), metres; k (xy, rad/m), w (z, rad/s) and w
/// in whole cycles per repeat period (w, an integer: w is rounded to a multiple of 2 pi / REPEAT_S).
struct OceanMode {
    h0: vec4<f32>,
    k_omega: vec4<f32>,
}

fn cascade_uv(c: u32, plane: vec2<f32>) -> vec2<f32> {
    let camera = ocean.camera_uv[c / 2u];
    let base = select(camera.xy, camera.zw, (c % 2u) == 1u);
    // Sample i of the FFT stands at i L / N, the centre of texel i at (i + 0.5) L / N.
    return base + plane / ocean.patch_m[c] + 0.5 / f32(ocean.fft_size);
}

/// Offset from the grid's centre of grid coordinate `s` in [-1, 1]: `half sinh(b s) / sinh(b)`, dense at
/// the centre and spreading out toward the horizon (b = 0 would be an even grid).
fn grid_offset(s: f32) -> f32 {
    let b = ocean.grid_warp;
    return ocean.grid_extent_m * sinh(b * s) / sinh(b);
}

/// Foam from the Jacobian `j` of the horizontal displacement: none where the surface is stretched or
/// flat (j >= 1), a trace where it compresses toward the crests, rising steeply (cubically) to full
/// where it nearly folds (j <= 0.1): whitecaps where waves break, not on every crest.
fn foam_from_jacobian(j: f32) -> f32 {
    let t = clamp((1.0 - j) / 0.9, 0.0, 1.0);
    return t * t * t;
}
