//! The cloud layer's noise, baked once so the runtime only samples textures: a shape volume, a detail
//! volume and a weather map, each tiling seamlessly (`formats::clouds` describes the density field
//! that samples them, `formats::pack::CloudLayer` their byte layouts).
//!
//! The recipe is Schneider's ("The Real-time Volumetric Cloudscapes of Horizon: Zero Dawn", SIGGRAPH
//! 2015 Advances in Real-Time Rendering):
//! - **shape** (`shape_size^3`, one channel): Perlin-Worley noise. Perlin fbm (periods 4, 8, 16) mapped
//!   to [0, 1] is remapped by Worley fbm over 4 cells, `pw = remap(p, w1 - 1, 1)`, which gives the
//!   Perlin billows the cells' rounded, connected lobes, then once more by Worley fbm over 8 cells,
//!   `s = remap(pw, w2 - 1, 1)`, with `remap(x, a, b) = (x - a) / (b - a)`.
//! - **detail** (`detail_size^3`, one channel): Worley fbm over 4 cells, the small billows that erode
//!   the shape's edges.
//! - **weather** (`weather_size^2`, two channels): coverage, 2D Perlin fbm over periods 4 to 32 (4
//!   octaves), and type, 2D Perlin fbm over periods 2 and 4.
//!
//! Each volume, and each channel of the weather map, is then stretched so that its 1st percentile maps
//! to 0 and its 99th to 1 (clamped) and rounded to bytes: whatever the seed, the texels use the whole
//! range, so `coverage` and `cloudType` mean the same for every seed.
//!
//! **Tiling.** Every noise is evaluated in tile coordinates `u` in [0, 1)^D at texel centres
//! `(i + 0.5) / n`, on a lattice with a whole number of cells across the tile (its period) whose points
//! are wrapped modulo the period before they are hashed. So `f(u + 1) = f(u)` along every axis, and
//! texel `n - 1` meets texel 0 as any two neighbours do: the runtime samples with repeat addressing.
//! Periods are counted in cells over the tile, independent of `n`: a small volume aliases the finer
//! octaves but still tiles.
//!
//! **Determinism.** A texel is a pure function of the seed and its index: gradients and feature points
//! come from a SplitMix64 hash of (seed, noise, octave, wrapped lattice point), not from a generator's
//! state, and the arithmetic is f32 `+ - * / sqrt floor` only (correctly rounded everywhere, unlike
//! `sin` or `exp`). The bytes are the same for any thread count, build profile or machine.
//!
//! **Cost.** The shape volume dominates: `shape_size^3` texels of 3 Perlin octaves (8 lattice points
//! each) and 6 Worley octaves (up to 27 cells each, fewer once the nearest point found rules the rest
//! out). Gradients and feature points are tabled per octave before the texel loop, which runs in
//! parallel over z slices (weather rows). The defaults (128^3, 32^3, 256^2) take about 2 s on two 2 GHz
//! cores, in the dev profile as in release; the time grows with `shape_size^3`.

use formats::clouds::Clouds;
use rayon::prelude::*;

/// The baked noise of one cloud layer, laid out as `formats::pack::CloudLayer` says.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Noise {
    /// `shape_size^3` texels, x fastest, then y (up), then z.
    pub shape: Vec<u8>,
    /// `detail_size^3` texels, same order.
    pub detail: Vec<u8>,
    /// `weather_size^2` texel pairs (coverage, type), x fastest, then z.
    pub weather: Vec<u8>,
}

/// Bakes the shape volume, the detail volume and the weather map of `settings` (their sizes and seed;
/// settings without `problems()`).
pub fn bake_noise(settings: &Clouds) -> Noise {
    let seed = settings.seed;
    let shape = ShapeNoise::new(seed);
    let detail = Fbm::worley(seed, Stream::Detail, 4);
    let coverage = Fbm::perlin2(seed, Stream::Coverage, 4, 4);
    let cloud_type = Fbm::perlin2(seed, Stream::CloudType, 2, 2);
    let coverage = stretch(&map(settings.weather_size, &coverage));
    let cloud_type = stretch(&map(settings.weather_size, &cloud_type));
    Noise {
        shape: stretch(&volume(settings.shape_size, &shape)),
        detail: stretch(&volume(settings.detail_size, &detail)),
        weather: coverage
            .iter()
            .zip(&cloud_type)
            .flat_map(|(&c, &t)| [c, t])
            .collect(),
    }
}

/// `(x - a) / (b - a)`: maps `a` to 0 and `b` to 1.
fn remap(x: f32, a: f32, b: f32) -> f32 {
    (x - a) / (b - a)
}

/// A scalar function over the tile, `u` in [0, 1)^D, periodic with period 1 along every axis.
trait Field<const D: usize> {
    fn at(&self, u: [f32; D]) -> f32;
}

/// Which noise a hash serves, so that the volumes and their octaves draw independent values from one
/// seed.
#[derive(Clone, Copy)]
enum Stream {
    ShapePerlin = 1,
    ShapeWorleyLow,
    ShapeWorleyHigh,
    Detail,
    Coverage,
    CloudType,
}

/// SplitMix64's output function (Steele, Lea and Flood 2014): a bijection of u64 in which every output
/// bit depends on every input bit.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The hash of one lattice point (already wrapped by its period) of one octave of one noise.
fn hash(seed: u64, stream: Stream, octave: u32, point: [u32; 3]) -> u64 {
    let key = mix(seed) ^ (((stream as u64) << 32) | u64::from(octave));
    point.iter().fold(mix(key), |h, &c| mix(h ^ u64::from(c)))
}

/// A number in [0, 1) from the top 24 bits of `bits` (exact in f32).
fn unit(bits: u64) -> f32 {
    (bits >> 40) as f32 / (1u32 << 24) as f32
}

/// Perlin's quintic fade `6t^5 - 15t^4 + 10t^3`: zero first and second derivatives at 0 and 1, so the
/// noise has no creases along cell faces.
fn fade(t: f32) -> f32 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + (b - a) * t
}

/// Where `x` (lattice units) falls: its cell wrapped into `[0, period)` and its place inside, in [0, 1).
fn locate(x: f32, period: u32) -> (u32, f32) {
    let cell = x.floor();
    let i = cell as i64;
    // Texel centres land inside the tile; only the periodicity tests step outside it (and the
    // division is most of a texel's cost when it runs every time).
    let wrapped = match (0..i64::from(period)).contains(&i) {
        true => i,
        false => i.rem_euclid(i64::from(period)),
    };
    (wrapped as u32, x - cell)
}

/// The lattice point after `i` along an axis of `period` points.
fn next(i: u32, period: u32) -> u32 {
    if i + 1 == period { 0 } else { i + 1 }
}

/// The lattice point before `i` along an axis of `period` points.
fn previous(i: u32, period: u32) -> u32 {
    if i == 0 { period - 1 } else { i - 1 }
}

/// The 12 directions to the edges' midpoints of a cube (Perlin 2002, "Improving Noise"): a gradient set
/// without a preferred axis.
const EDGES: [[f32; 3]; 12] = [
    [1.0, 1.0, 0.0],
    [-1.0, 1.0, 0.0],
    [1.0, -1.0, 0.0],
    [-1.0, -1.0, 0.0],
    [1.0, 0.0, 1.0],
    [-1.0, 0.0, 1.0],
    [1.0, 0.0, -1.0],
    [-1.0, 0.0, -1.0],
    [0.0, 1.0, 1.0],
    [0.0, -1.0, 1.0],
    [0.0, 1.0, -1.0],
    [0.0, -1.0, -1.0],
];

/// Eight directions 45 degrees apart, of length sqrt(2) (the 2D noise then spans about [-1, 1]).
const DIRECTIONS: [[f32; 2]; 8] = [
    [std::f32::consts::SQRT_2, 0.0],
    [1.0, 1.0],
    [0.0, std::f32::consts::SQRT_2],
    [-1.0, 1.0],
    [-std::f32::consts::SQRT_2, 0.0],
    [-1.0, -1.0],
    [0.0, -std::f32::consts::SQRT_2],
    [1.0, -1.0],
];

/// Tileable 3D gradient noise (Perlin 2002): `period` lattice cells across the tile, a gradient from
/// [`EDGES`] at each lattice point (mod `period`), blended with [`fade`]. Zero at lattice points,
/// about [-1, 1] elsewhere.
struct Perlin3 {
    period: u32,
    /// Indexed `(z * period + y) * period + x`.
    gradients: Vec<[f32; 3]>,
}

impl Perlin3 {
    fn new(seed: u64, stream: Stream, octave: u32, period: u32) -> Self {
        let p = period;
        let gradients = (0..p * p * p)
            .map(|i| {
                let h = hash(seed, stream, octave, [i % p, i / p % p, i / (p * p)]);
                EDGES[((h >> 32) % 12) as usize]
            })
            .collect();
        Perlin3 { period, gradients }
    }
}

impl Field<3> for Perlin3 {
    fn at(&self, u: [f32; 3]) -> f32 {
        let p = self.period;
        let [(x0, fx), (y0, fy), (z0, fz)] = u.map(|c| locate(c * p as f32, p));
        let (x1, y1, z1) = (next(x0, p), next(y0, p), next(z0, p));
        // The gradient at lattice point (x, y, z) dotted with the offset from it.
        let corner = |x: u32, y: u32, z: u32, dx: f32, dy: f32, dz: f32| {
            let g = self.gradients[((z * p + y) * p + x) as usize];
            g[0] * dx + g[1] * dy + g[2] * dz
        };
        let (wx, wy, wz) = (fade(fx), fade(fy), fade(fz));
        let (gx, gy, gz) = (fx - 1.0, fy - 1.0, fz - 1.0);
        let near = lerp(
            lerp(
                corner(x0, y0, z0, fx, fy, fz),
                corner(x1, y0, z0, gx, fy, fz),
                wx,
            ),
            lerp(
                corner(x0, y1, z0, fx, gy, fz),
                corner(x1, y1, z0, gx, gy, fz),
                wx,
            ),
            wy,
        );
        let far = lerp(
            lerp(
                corner(x0, y0, z1, fx, fy, gz),
                corner(x1, y0, z1, gx, fy, gz),
                wx,
            ),
            lerp(
                corner(x0, y1, z1, fx, gy, gz),
                corner(x1, y1, z1, gx, gy, gz),
                wx,
            ),
            wy,
        );
        lerp(near, far, wz)
    }
}

/// Tileable 2D gradient noise: [`Perlin3`]'s construction in the plane, gradients from
/// [`DIRECTIONS`].
struct Perlin2 {
    period: u32,
    /// Indexed `y * period + x`.
    gradients: Vec<[f32; 2]>,
}

impl Perlin2 {
    fn new(seed: u64, stream: Stream, octave: u32, period: u32) -> Self {
        let p = period;
        let gradients = (0..p * p)
            .map(|i| {
                let h = hash(seed, stream, octave, [i % p, i / p, 0]);
                DIRECTIONS[(h >> 61) as usize]
            })
            .collect();
        Perlin2 { period, gradients }
    }
}

impl Field<2> for Perlin2 {
    fn at(&self, u: [f32; 2]) -> f32 {
        let p = self.period;
        let [(x0, fx), (y0, fy)] = u.map(|c| locate(c * p as f32, p));
        let (x1, y1) = (next(x0, p), next(y0, p));
        let corner = |x: u32, y: u32, dx: f32, dy: f32| {
            let g = self.gradients[(y * p + x) as usize];
            g[0] * dx + g[1] * dy
        };
        let (wx, wy) = (fade(fx), fade(fy));
        lerp(
            lerp(corner(x0, y0, fx, fy), corner(x1, y0, fx - 1.0, fy), wx),
            lerp(
                corner(x0, y1, fx, fy - 1.0),
                corner(x1, y1, fx - 1.0, fy - 1.0),
                wx,
            ),
            wy,
        )
    }
}

/// Tileable 3D Worley (cellular) noise, F1 (Worley 1996): `cells` cells across the tile, one feature
/// point in each at a hashed place inside it, the cells wrapping modulo `cells`. [`Field::at`] gives
/// `1 - min(F1, 1)`, F1 the distance to the nearest feature point in cell units: 1 on a feature point,
/// 0 a cell or more from every one.
struct Worley3 {
    cells: u32,
    /// Each cell's feature point relative to the cell's corner, in [0, 1)^3; indexed like
    /// [`Perlin3::gradients`].
    points: Vec<[f32; 3]>,
}

impl Worley3 {
    fn new(seed: u64, stream: Stream, octave: u32, cells: u32) -> Self {
        let c = cells;
        let points = (0..c * c * c)
            .map(|i| {
                let h = hash(seed, stream, octave, [i % c, i / c % c, i / (c * c)]);
                [unit(h), unit(h << 24), unit(mix(h))]
            })
            .collect();
        Worley3 { cells, points }
    }
}

impl Field<3> for Worley3 {
    fn at(&self, u: [f32; 3]) -> f32 {
        let c = self.cells;
        let [(x, fx), (y, fy), (z, fz)] = u.map(|v| locate(v * c as f32, c));
        // The point's own cell first, then the one before and the one after along each axis, with the
        // offset of each from the own cell and the least squared distance from the point into it.
        let around = |i: u32, f: f32| {
            [
                (i, 0.0, 0.0),
                (previous(i, c), -1.0, f * f),
                (next(i, c), 1.0, (1.0 - f) * (1.0 - f)),
            ]
        };
        let (xs, ys, zs) = (around(x, fx), around(y, fy), around(z, fz));
        // Only F1 < 1 matters (the value clamps there), so the search starts at 1 and skips every cell
        // that cannot hold a nearer point. A feature point outside these 27 cells is at least one cell
        // away along some axis, so the search is exact.
        let mut nearest = 1.0f32;
        for &(iz, oz, bound_z) in &zs {
            if bound_z >= nearest {
                continue;
            }
            for &(iy, oy, bound_y) in &ys {
                if bound_z + bound_y >= nearest {
                    continue;
                }
                let row = ((iz * c + iy) * c) as usize;
                for &(ix, ox, bound_x) in &xs {
                    if bound_z + bound_y + bound_x >= nearest {
                        continue;
                    }
                    let p = self.points[row + ix as usize];
                    let d = [ox + p[0] - fx, oy + p[1] - fy, oz + p[2] - fz];
                    nearest = nearest.min(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                }
            }
        }
        1.0 - nearest.sqrt()
    }
}

/// Fractal sums: octaves of one noise with their weights.
struct Fbm<N> {
    octaves: Vec<(f32, N)>,
}

impl<const D: usize, N: Field<D>> Field<D> for Fbm<N> {
    fn at(&self, u: [f32; D]) -> f32 {
        self.octaves.iter().map(|(w, n)| w * n.at(u)).sum()
    }
}

/// Weights 1, 1/2, 1/4, ... divided by their sum, for `octaves` Perlin octaves: the sum stays in about
/// [-1, 1].
fn perlin_weights(octaves: u32) -> impl Iterator<Item = (u32, f32)> {
    let weight = |o: u32| 1.0 / (1u32 << o) as f32;
    let total: f32 = (0..octaves).map(weight).sum();
    (0..octaves).map(move |o| (o, weight(o) / total))
}

impl Fbm<Perlin3> {
    /// Perlin fbm: `octaves` octaves of periods `base`, `2 base`, `4 base`, ..., weighted 1, 1/2,
    /// 1/4, ... and normalised by the weights' sum.
    fn perlin3(seed: u64, stream: Stream, base: u32, octaves: u32) -> Self {
        let octaves = perlin_weights(octaves)
            .map(|(o, w)| (w, Perlin3::new(seed, stream, o, base << o)))
            .collect();
        Fbm { octaves }
    }
}

impl Fbm<Perlin2> {
    /// [`Fbm::perlin3`] in the plane.
    fn perlin2(seed: u64, stream: Stream, base: u32, octaves: u32) -> Self {
        let octaves = perlin_weights(octaves)
            .map(|(o, w)| (w, Perlin2::new(seed, stream, o, base << o)))
            .collect();
        Fbm { octaves }
    }
}

impl Fbm<Worley3> {
    /// Worley fbm over `cells`: `0.625 w(C) + 0.25 w(2C) + 0.125 w(4C)` (weights that sum to 1, so it
    /// stays in [0, 1]).
    fn worley(seed: u64, stream: Stream, cells: u32) -> Self {
        let octaves = [0.625, 0.25, 0.125]
            .into_iter()
            .enumerate()
            .map(|(o, w)| (w, Worley3::new(seed, stream, o as u32, cells << o)))
            .collect();
        Fbm { octaves }
    }
}

/// The shape volume's Perlin-Worley noise (see the module docs), in [0, 1].
struct ShapeNoise {
    perlin: Fbm<Perlin3>,
    low: Fbm<Worley3>,
    high: Fbm<Worley3>,
}

impl ShapeNoise {
    fn new(seed: u64) -> Self {
        ShapeNoise {
            perlin: Fbm::perlin3(seed, Stream::ShapePerlin, 4, 3),
            low: Fbm::worley(seed, Stream::ShapeWorleyLow, 4),
            high: Fbm::worley(seed, Stream::ShapeWorleyHigh, 8),
        }
    }
}

impl Field<3> for ShapeNoise {
    fn at(&self, u: [f32; 3]) -> f32 {
        let p = (0.5 + 0.5 * self.perlin.at(u)).clamp(0.0, 1.0);
        // With p and the Worley sums in [0, 1], each remap stays in [0, 1]; the clamp holds rounding.
        let pw = remap(p, self.low.at(u) - 1.0, 1.0);
        remap(pw, self.high.at(u) - 1.0, 1.0).clamp(0.0, 1.0)
    }
}

/// Texel `i`'s centre of `n` in tile coordinates.
fn centre(i: usize, n: usize) -> f32 {
    (i as f32 + 0.5) / n as f32
}

/// `field` at the texel centres of an `n^3` volume, x fastest, then y, then z; one z slice a task.
fn volume(n: u32, field: &(impl Field<3> + Sync)) -> Vec<f32> {
    let n = n as usize;
    let mut out = vec![0.0; n * n * n];
    out.par_chunks_mut(n * n)
        .enumerate()
        .for_each(|(z, slice)| {
            for (y, row) in slice.chunks_mut(n).enumerate() {
                for (x, texel) in row.iter_mut().enumerate() {
                    *texel = field.at([centre(x, n), centre(y, n), centre(z, n)]);
                }
            }
        });
    out
}

/// `field` at the texel centres of an `n^2` map, x fastest, then z; one row a task.
fn map(n: u32, field: &(impl Field<2> + Sync)) -> Vec<f32> {
    let n = n as usize;
    let mut out = vec![0.0; n * n];
    out.par_chunks_mut(n).enumerate().for_each(|(z, row)| {
        for (x, texel) in row.iter_mut().enumerate() {
            *texel = field.at([centre(x, n), centre(z, n)]);
        }
    });
    out
}

/// The 1st and 99th percentiles of `values` (not empty): the values of ranks `round(0.01 (len - 1))`
/// and `round(0.99 (len - 1))` in ascending order.
fn percentiles(values: &[f32]) -> (f32, f32) {
    let rank = |q: f64| ((values.len() - 1) as f64 * q).round() as usize;
    let (low, high) = (rank(0.01), rank(0.99));
    let mut sorted = values.to_vec();
    let (below, &mut p99, _) = sorted.select_nth_unstable_by(high, f32::total_cmp);
    let p1 = match low < high {
        true => *below.select_nth_unstable_by(low, f32::total_cmp).1,
        false => p99,
    };
    (p1, p99)
}

/// `values` as bytes, stretched so that their 1st percentile maps to 0 and their 99th to 255
/// (clamped), rounded to the nearest. A constant field maps to 0.
fn stretch(values: &[f32]) -> Vec<u8> {
    if values.is_empty() {
        return Vec::new();
    }
    let (low, high) = percentiles(values);
    let scale = if high > low { 1.0 / (high - low) } else { 0.0 };
    values
        .par_iter()
        .map(|&v| (((v - low) * scale).clamp(0.0, 1.0) * 255.0).round() as u8)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small(seed: u64) -> Clouds {
        Clouds {
            shape_size: 32,
            detail_size: 32,
            weather_size: 64,
            seed,
            ..Clouds::default()
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_bytes_on_any_thread_count() {
        let settings = small(5);
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| bake_noise(&settings))
        };
        let one = on(1);
        assert!(one == on(3), "1 and 3 threads give the same bytes");
        assert!(
            one == bake_noise(&settings),
            "every run gives the same bytes"
        );
        let other = bake_noise(&small(6));
        for (a, b, what) in [
            (&one.shape, &other.shape, "shape"),
            (&one.detail, &other.detail, "detail"),
            (&one.weather, &other.weather, "weather"),
        ] {
            let same = a.iter().zip(b).filter(|(x, y)| x == y).count();
            assert!(
                same < a.len() / 4,
                "{what}: seeds 5 and 6 share {same} of {} bytes",
                a.len()
            );
        }
    }

    #[test]
    fn the_default_volumes_fill_the_byte_range() {
        let settings = Clouds::default();
        let noise = bake_noise(&settings);
        let weather = |channel: usize| -> Vec<u8> {
            noise
                .weather
                .iter()
                .skip(channel)
                .step_by(2)
                .copied()
                .collect()
        };
        let [shape, detail, weather_bytes] = settings.noise_bytes();
        assert_eq!(
            [noise.shape.len(), noise.detail.len(), noise.weather.len()].map(|l| l as u64),
            [shape, detail, weather_bytes]
        );
        for (what, texels) in [
            ("shape", noise.shape.clone()),
            ("detail", noise.detail.clone()),
            ("coverage", weather(0)),
            ("type", weather(1)),
        ] {
            let mut histogram = [0usize; 256];
            for &t in &texels {
                histogram[t as usize] += 1;
            }
            let share = |count: usize| count as f64 / texels.len() as f64;
            // The stretch puts about 1% at each end.
            assert!(
                (0.005..0.03).contains(&share(histogram[0]))
                    && (0.005..0.03).contains(&share(histogram[255])),
                "{what}: {} at 0, {} at 255 of {}",
                histogram[0],
                histogram[255],
                texels.len()
            );
            let mean = texels.iter().map(|&t| f64::from(t)).sum::<f64>() / texels.len() as f64;
            assert!((80.0..180.0).contains(&mean), "{what}: mean {mean}");
            let used = histogram.iter().filter(|&&c| c > 0).count();
            assert!(used > 200, "{what}: only {used} byte values used");
        }
    }

    /// Along `axis` of a grid of `n` texels a side (x fastest), the mean absolute difference across the
    /// wrap (texel n - 1 to texel 0) and, for every interior neighbour pair (k, k + 1), the same mean
    /// (over the same lines of texels), and the mean difference between texels half a tile apart.
    struct Differences {
        wrap: f64,
        interior: Vec<f64>,
        far: f64,
    }

    fn differences(values: &[u8], n: usize, axis: usize) -> Differences {
        let stride = n.pow(axis as u32);
        let starts: Vec<usize> = (0..values.len())
            .filter(|start| (start / stride).is_multiple_of(n))
            .collect();
        let mean = |a: usize, b: usize| {
            let v = |start: usize, k: usize| f64::from(values[start + k * stride]);
            starts
                .iter()
                .map(|&s| (v(s, a) - v(s, b)).abs())
                .sum::<f64>()
                / starts.len() as f64
        };
        Differences {
            wrap: mean(n - 1, 0),
            interior: (0..n - 1).map(|k| mean(k, k + 1)).collect(),
            far: mean(0, n / 2),
        }
    }

    #[test]
    fn every_volume_tiles() {
        let settings = Clouds {
            shape_size: 64,
            detail_size: 32,
            weather_size: 128,
            ..Clouds::default()
        };
        let noise = bake_noise(&settings);
        let weather: Vec<Vec<u8>> = (0..2)
            .map(|c| noise.weather.iter().skip(c).step_by(2).copied().collect())
            .collect();
        let grids: [(&str, &[u8], usize, usize); 4] = [
            ("shape", &noise.shape, 64, 3),
            ("detail", &noise.detail, 32, 3),
            ("coverage", &weather[0], 128, 2),
            ("type", &weather[1], 128, 2),
        ];
        for (what, values, n, dimensions) in grids {
            for axis in 0..dimensions {
                // Tiling, the wrap is one more neighbour pair: within the interior pairs' spread, and
                // far smoother than texels half a tile apart (which a seam would look like).
                let d = differences(values, n, axis);
                let smoothest = d.interior.iter().copied().fold(f64::INFINITY, f64::min);
                let roughest = d.interior.iter().copied().fold(0.0, f64::max);
                assert!(
                    (smoothest * 0.9..roughest * 1.1).contains(&d.wrap) && d.wrap < 0.4 * d.far,
                    "{what} axis {axis}: |v(n-1) - v(0)| {:.2}, neighbours {smoothest:.2} to \
                     {roughest:.2}, half a tile apart {:.2}",
                    d.wrap,
                    d.far
                );
            }
        }
    }

    #[test]
    fn the_noises_are_periodic() {
        let shape = ShapeNoise::new(2);
        let detail = Fbm::worley(2, Stream::Detail, 4);
        let coverage = Fbm::perlin2(2, Stream::Coverage, 4, 4);
        for u in [[0.1, 0.7, 0.35], [0.999, 0.0, 0.5], [0.25, 0.5, 0.75]] {
            for axis in 0..3 {
                let mut shifted = u;
                shifted[axis] += 1.0;
                for (what, a, b) in [
                    ("shape", shape.at(u), shape.at(shifted)),
                    ("detail", detail.at(u), detail.at(shifted)),
                    (
                        "coverage",
                        coverage.at([u[0], u[1]]),
                        coverage.at([shifted[0], shifted[1]]),
                    ),
                ] {
                    assert!(
                        (a - b).abs() < 1e-4,
                        "{what} at {u:?} + axis {axis}: {a} vs {b}"
                    );
                }
            }
        }
    }

    #[test]
    fn perlin_vanishes_on_the_lattice_and_worley_peaks_on_its_points() {
        let perlin = Perlin3::new(1, Stream::ShapePerlin, 0, 4);
        for point in [[0.0, 0.0, 0.0], [0.25, 0.5, 0.75], [0.75, 0.25, 0.0]] {
            assert_eq!(perlin.at(point), 0.0);
        }
        let mid = perlin.at([0.3, 0.6, 0.1]);
        assert!(mid != 0.0 && mid.abs() <= 1.0, "{mid}");
        let worley = Worley3::new(1, Stream::Detail, 0, 4);
        let p = worley.points[(2 * 4 + 1) * 4 + 3];
        let on_point = [3.0 + p[0], 1.0 + p[1], 2.0 + p[2]].map(|c| c / 4.0);
        assert!((worley.at(on_point) - 1.0).abs() < 1e-6);
        assert!(worley.at([0.6, 0.6, 0.6]) < 1.0);
    }

    #[test]
    fn tiny_volumes_are_whole_and_tile() {
        for n in [4, 8] {
            let settings = Clouds {
                shape_size: n,
                detail_size: n,
                weather_size: n,
                ..Clouds::default()
            };
            let noise = bake_noise(&settings);
            let [shape, detail, weather] = settings.noise_bytes();
            assert_eq!(noise.shape.len() as u64, shape);
            assert_eq!(noise.detail.len() as u64, detail);
            assert_eq!(noise.weather.len() as u64, weather);
            // The stretch still spans the whole range.
            for bytes in [&noise.shape, &noise.detail] {
                assert_eq!(
                    (bytes.iter().min(), bytes.iter().max()),
                    (Some(&0), Some(&255))
                );
            }
        }
    }
}
