// Auto exposure's measure: a histogram of the frame's log2 luminance (nits: the pre-exposed HDR
// target divided by the exposure it was drawn with), then its mean over a percentile window.
// `runtime/src/exposure/mod.rs` adapts the exposure toward it on the CPU.

struct Exposure {
    /// The exposure the measured frame was drawn with (nits to HDR-target values).
    exposure: f32,
    /// log2 of the luminance at the histogram's first bin's lower edge, nits.
    min_log2: f32,
    /// log2 units each bin spans.
    bin_log2: f32,
    /// Fraction of the pixels, darkest first, left out below the window.
    low: f32,
    /// Fraction of the pixels, darkest first, up to the window's top.
    high: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
}

struct ExposureResult {
    /// The window's mean log2 luminance, nits (0 with no pixel counted).
    mean_log2: f32,
    /// Pixels in the window.
    counted: f32,
    /// Pixels measured.
    pixels: f32,
    _pad: f32,
}

const BINS: u32 = 128u;

var<workgroup> local_bins: array<atomic<u32>, BINS>;

@compute @workgroup_size(16, 16)
fn cs_histogram(
    @builtin(global_invocation_id) id: vec3<u32>,
    @builtin(local_invocation_index) index: u32,
) {
    if index < BINS {
        atomicStore(&local_bins[index], 0u);
    }
    workgroupBarrier();
    let size = textureDimensions(exposure_hdr);
    if id.x < size.x && id.y < size.y {
        let rgb = textureLoad(exposure_hdr, vec2<i32>(id.xy), 0).rgb;
        let y = dot(max(rgb, vec3<f32>(0.0)), vec3<f32>(0.2126, 0.7152, 0.0722));
        let nits = y / max(exposure.exposure, 1e-30);
        // Black (and non-finite) pixels land in the first bin.
        var bin = 0u;
        if nits > 0.0 && nits < 3.0e38 {
            let at = (log2(nits) - exposure.min_log2) / exposure.bin_log2;
            bin = u32(clamp(at, 0.0, f32(BINS - 1u)));
        }
        atomicAdd(&local_bins[bin], 1u);
    }
    workgroupBarrier();
    if index < BINS {
        let count = atomicLoad(&local_bins[index]);
        if count > 0u {
            atomicAdd(&exposure_bins[index], count);
        }
    }
}

var<workgroup> totals: array<u32, BINS>;

/// One workgroup: the mean log2 luminance of the pixels between the `low` and `high` fractions,
/// each bin at its centre; clears the histogram for the next frame.
@compute @workgroup_size(128)
fn cs_mean(@builtin(local_invocation_index) index: u32) {
    totals[index] = atomicLoad(&exposure_bins[index]);
    atomicStore(&exposure_bins[index], 0u);
    workgroupBarrier();
    if index != 0u {
        return;
    }
    var pixels = 0.0;
    for (var i = 0u; i < BINS; i++) {
        pixels += f32(totals[i]);
    }
    let low = pixels * exposure.low;
    let high = pixels * exposure.high;
    var below = 0.0;
    var counted = 0.0;
    var sum = 0.0;
    for (var i = 0u; i < BINS; i++) {
        let count = f32(totals[i]);
        // The part of this bin's pixels inside [low, high].
        let inside = max(min(below + count, high) - max(below, low), 0.0);
        sum += inside * (exposure.min_log2 + (f32(i) + 0.5) * exposure.bin_log2);
        counted += inside;
        below += count;
    }
    var result: ExposureResult;
    result.mean_log2 = select(0.0, sum / counted, counted > 0.0);
    result.counted = counted;
    result.pixels = pixels;
    exposure_result = result;
}
