// The inverse 2D FFT of every cascade's two planes, in place: radix-2 decimation in time, one row (or
// column) a workgroup, held in workgroup memory, its input in bit-reversed order, log2 N butterfly
// stages with twiddles exp(2 pi i j / N) computed in f64 on the CPU. Rows first (`ocean_fft_rows`), then
// columns (`ocean_fft_columns`), which also store the result in the textures the surface samples.

const FFT_THREADS: u32 = 256u;
const FFT_MAX: u32 = 512u;

var<workgroup> line: array<vec4<f32>, FFT_MAX>;

fn cmul4(a: vec4<f32>, w: vec2<f32>) -> vec4<f32> {
    return vec4<f32>(
        a.x * w.x - a.y * w.y, a.x * w.y + a.y * w.x,
        a.z * w.x - a.w * w.y, a.z * w.y + a.w * w.x,
    );
}

/// Index in `fft` of element `i` of line `index` of plane `plane` (rows run along x).
fn element(plane: u32, index: u32, i: u32, columns: bool) -> u32 {
    let n = ocean.fft_size;
    let base = plane * n * n;
    return select(base + index * n + i, base + i * n + index, columns);
}

fn transform_line(plane: u32, index: u32, thread: u32, columns: bool) {
    let n = ocean.fft_size;
    let bits = ocean.log2_fft_size;
    for (var i = thread; i < n; i += FFT_THREADS) {
        let source = reverseBits(i) >> (32u - bits);
        line[i] = fft[element(plane, index, source, columns)];
    }
    workgroupBarrier();
    for (var stage = 0u; stage < bits; stage += 1u) {
        let half = 1u << stage;
        let stride = n >> (stage + 1u);
        for (var t = thread; t < n / 2u; t += FFT_THREADS) {
            let position = t & (half - 1u);
            let i = ((t >> stage) << (stage + 1u)) + position;
            let a = line[i];
            let b = cmul4(line[i + half], twiddles[position * stride]);
            line[i] = a + b;
            line[i + half] = a - b;
        }
        workgroupBarrier();
    }
}

@compute @workgroup_size(256, 1, 1)
fn ocean_fft_rows(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) thread: u32) {
    let plane = group.z * 2u + group.y;
    transform_line(plane, group.x, thread, false);
    for (var i = thread; i < ocean.fft_size; i += FFT_THREADS) {
        fft[element(plane, group.x, i, false)] = line[i];
    }
}

@compute @workgroup_size(256, 1, 1)
fn ocean_fft_columns(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) thread: u32) {
    let plane = group.z * 2u + group.y;
    transform_line(plane, group.x, thread, true);
    for (var i = thread; i < ocean.fft_size; i += FFT_THREADS) {
        let value = line[i];
        fft[element(plane, group.x, i, true)] = value;
        let texel = vec2<i32>(i32(group.x), i32(i));
        if group.y == 0u {
            textureStore(displacement_out, texel, group.z, value);
        } else {
            textureStore(derivatives_out, texel, group.z, value);
        }
    }
}
