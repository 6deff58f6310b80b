//! Terrain: from 16-bit height samples to what the runtime's GPU quadtree LOD (Far Cry 5, GDC 2018)
//! reads: tiles of samples, a min / max / error pyramid, and normals. `formats::pack::Terrain` documents
//! each layout; this module documents how the values are made.
//!
//! Steps ([`bake`], each in parallel with rayon):
//! 1. **Tiles**: the samples cut into [`TILE_SIZE`]-square tiles, unchanged.
//! 2. **LOD pyramid** over patches of [`PATCH_QUADS`] quads. A node of level `l` covers
//!    `PATCH_QUADS << l` quads a side; its lowest and highest heights are over every sample it covers,
//!    its far edges included (level 0 directly, coarser levels from their children). Its geometric
//!    error is the largest `|h(sample) - patch(sample)|` over the full-resolution samples it covers,
//!    where `patch` is the surface the runtime draws for it: vertices every `1 << l` samples from the
//!    node's corner (clamped to the last column and row), each quad split along the diagonal from
//!    (i, j) to (i + 1, j + 1). In a quad with local `(u, v)` in [0, 1]^2 and corners `a` (0, 0),
//!    `b` (1, 0), `c` (0, 1), `d` (1, 1): `h = a + u (b - a) + v (d - b)` where `u >= v`, else
//!    `h = a + v (c - a) + u (d - c)`. Level 0 draws every sample, so its error is 0; each coarser
//!    node then takes the largest of its own error and its children's, so the error never falls
//!    while a node splits. The patch surface of level `l` is the same grid whichever node draws it,
//!    so a sample on an edge shared by two nodes has one error.
//! 3. **Normals**: per sample, from central differences of the heights in metres (one-sided at the
//!    map's edges), world space (+y up, x along columns, z along rows); then a full mip chain, each
//!    level the renormalised box filter of the previous level's unit normals (kept in f32, each level
//!    quantised to `Rg8Snorm` on its own).
//!
//! Heights are `offset + scale * sample` metres. Errors are computed on the samples in f64 and scaled
//! (the offset cancels), so no height array is kept.
//!
//! **The procedural recipe** ([`procedural`]): an `n x n` map whose heights are a pure function of the
//! seed, the spacing and the position (metres, relative to the map's centre), built from 2D gradient
//! noise with quintic fades over an integer hash, evaluated in f64 with `+ - * /`, `sqrt` and
//! conversions to and from integers only (all exact or exactly rounded by IEEE 754), so every platform and thread count gives the same bytes:
//! - coast: a shoreline across the map [`SHORE_M`] toward -z from the centre, straight before the
//!   house and wandering up to +-80 m (900 m noise) further out, curving away (`5e-5 x^2`) into a bay.
//!   Seaward the bed falls from 1 m under [`PROCEDURAL_SEA_LEVEL_M`] to -60 m over 500 m. Landward a
//!   beach rises 4.5 m over 50 m (the waterline 11 m in), then a bluff, 30 to 80 m wide by 700 m
//!   noise (its steep stretches are rock), climbs to a terrace at -6 m, which rises to 0 m at the pad;
//! - pad: within [`PAD_RADIUS_M`] of the centre the height is exactly 0 m (a house stands there),
//!   blending into the rest over the next 60 m; above the bluff the meadow undulates by up to 0.6 m
//!   (3 octaves of fBm, wavelength 30 m);
//! - hills: 5 octaves of fBm, wavelength 1100 m, 0 to 60 m, rising with the distance from the house
//!   (from the pad to 700 m) and from the coast (over 500 m inland);
//! - a massif: a peaked cone of radius 2.6 km about [`SUMMIT_M`], up to 1050 m times 0.6 to 1
//!   (6 octaves of ridged multifractal noise, wavelength 2200 m), plus up to 120 m of ridges
//!   anywhere inland; the summit stands near 840 m;
//! - a valley: the hills and the massif sink by up to 60% along a line from the coast east of the
//!   house to the massif's flank (a Lorentzian profile 450 m wide);
//! - island: within 800 m of the map's edge the ground sinks to the -60 m sea bed, so the ocean
//!   surrounds the map.
//!
//! Heights are clamped to [-60, 940] m and stored at `formats::scene::PROCEDURAL_HEIGHT_SCALE_M` (1/64
//! m) per unit from `PROCEDURAL_HEIGHT_OFFSET_M` (-64 m), so 0 m is sample 4096 exactly. Features are
//! sized in metres for a map about 10 km across: the demo's 4097 samples 2.5 m apart.
//!
//! Limits: tiles and pyramid hold the whole map in memory (a 8193^2 map takes about 0.5 GB with its
//! normals); the pyramid's error is vertical only (the runtime projects it).

use formats::pack::{HeightMap, LOD_NODE_BYTES};
use formats::scene::{PROCEDURAL_HEIGHT_OFFSET_M, PROCEDURAL_HEIGHT_SCALE_M, ProceduralTerrain};
use rayon::prelude::*;

/// Samples along a tile's side.
pub const TILE_SIZE: u32 = 256;
/// Quads along a LOD patch's side.
pub const PATCH_QUADS: u32 = 16;

/// A height map in memory: `width x height` samples, row-major, row 0 first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Samples {
    pub width: u32,
    pub height: u32,
    pub data: Vec<u16>,
}

impl Samples {
    fn at(&self, i: u32, j: u32) -> u16 {
        self.data[j as usize * self.width as usize + i as usize]
    }

    /// The layout of these samples in the pack, with no blobs yet.
    pub fn layout(&self) -> HeightMap {
        HeightMap {
            width: self.width,
            height: self.height,
            tile_size: TILE_SIZE,
            tiles: Vec::new(),
        }
    }
}

/// How samples become metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    /// Metres between adjacent samples, > 0.
    pub spacing_m: f32,
    /// Metres per unit of a sample, > 0.
    pub height_scale_m: f32,
    /// Metres of sample value 0.
    pub height_offset_m: f32,
}

impl Scale {
    fn metres(&self, sample: f64) -> f64 {
        f64::from(self.height_offset_m) + f64::from(self.height_scale_m) * sample
    }
}

/// One level of the LOD pyramid.
#[derive(Clone, Debug, PartialEq)]
pub struct LodNodes {
    pub nodes_x: u32,
    pub nodes_z: u32,
    /// Row-major: `[lowest, highest, geometric error, 0]`, metres.
    pub nodes: Vec<[f32; 4]>,
}

impl LodNodes {
    /// The inverse of [`LodNodes::to_bytes`]; `None` unless `bytes` holds `nodes_x * nodes_z` nodes.
    pub fn from_bytes(nodes_x: u32, nodes_z: u32, bytes: &[u8]) -> Option<Self> {
        let count = u64::from(nodes_x) * u64::from(nodes_z);
        if bytes.len() as u64 != count * LOD_NODE_BYTES {
            return None;
        }
        let values: Vec<f32> = bytes
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        let nodes = values
            .chunks_exact(4)
            .map(|n| [n[0], n[1], n[2], n[3]])
            .collect();
        Some(LodNodes {
            nodes_x,
            nodes_z,
            nodes,
        })
    }

    /// The blob: four little-endian f32 a node.
    pub fn to_bytes(&self) -> Vec<u8> {
        let bytes: Vec<u8> = self
            .nodes
            .iter()
            .flatten()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        debug_assert_eq!(bytes.len() as u64, self.nodes.len() as u64 * LOD_NODE_BYTES);
        bytes
    }
}

/// Everything bake writes for a terrain besides its manifest fields.
#[derive(Clone, Debug, PartialEq)]
pub struct Baked {
    /// Row-major over the tile grid, each tile's samples little-endian.
    pub tiles: Vec<Vec<u8>>,
    pub lod: Vec<LodNodes>,
    /// `Rg8Snorm` texels, every mip level, level 0 first.
    pub normals: Vec<u8>,
}

/// Bakes tiles, the LOD pyramid and the normals of `samples` (at least 2x2).
pub fn bake(samples: &Samples, scale: Scale) -> Baked {
    let ((tiles, lod), normals) = rayon::join(
        || rayon::join(|| tiles(samples), || lod(samples, scale)),
        || normals(samples, scale),
    );
    Baked {
        tiles,
        lod,
        normals,
    }
}

/// The tiles of `samples`, as `formats::pack::HeightMap` lays them out.
pub fn tiles(samples: &Samples) -> Vec<Vec<u8>> {
    let layout = samples.layout();
    let (across, down) = layout.tile_grid();
    (0..across * down)
        .into_par_iter()
        .map(|index| {
            let (origin, size) = layout.tile_rect(index);
            let mut bytes = Vec::with_capacity(size[0] as usize * size[1] as usize * 2);
            for j in origin[1]..origin[1] + size[1] {
                let row = j as usize * samples.width as usize;
                let start = row + origin[0] as usize;
                for &s in &samples.data[start..start + size[0] as usize] {
                    bytes.extend_from_slice(&s.to_le_bytes());
                }
            }
            bytes
        })
        .collect()
}

/// The first and last sample (inclusive) that node `n` of a level with `side` quads a node covers.
fn node_span(n: u32, side: u64, samples: u32) -> (u32, u32) {
    let first = u64::from(n) * side;
    (
        first as u32,
        (first + side).min(u64::from(samples) - 1) as u32,
    )
}

/// The LOD pyramid of `samples`, finest level first.
pub fn lod(samples: &Samples, scale: Scale) -> Vec<LodNodes> {
    let grid = samples.layout().lod_grid(PATCH_QUADS);
    let mut levels: Vec<LodNodes> = Vec::with_capacity(grid.len());
    for (l, &(nodes_x, nodes_z)) in grid.iter().enumerate() {
        let side = u64::from(PATCH_QUADS) << l;
        let finer = levels.last();
        let nodes = (0..nodes_x * nodes_z)
            .into_par_iter()
            .map(|index| {
                let (nx, nz) = (index % nodes_x, index / nodes_x);
                let xs = node_span(nx, side, samples.width);
                let zs = node_span(nz, side, samples.height);
                match finer {
                    None => {
                        let (lo, hi) = sample_range(samples, xs, zs);
                        let [lo, hi] = [lo, hi].map(|s| scale.metres(f64::from(s)) as f32);
                        [lo, hi, 0.0, 0.0]
                    }
                    Some(finer) => {
                        let own = f64::from(scale.height_scale_m)
                            * patch_error(samples, l as u32, xs, zs);
                        let mut node = [f32::INFINITY, f32::NEG_INFINITY, own as f32, 0.0];
                        for child in children(finer, nx, nz) {
                            node[0] = node[0].min(child[0]);
                            node[1] = node[1].max(child[1]);
                            node[2] = node[2].max(child[2]);
                        }
                        node
                    }
                }
            })
            .collect();
        levels.push(LodNodes {
            nodes_x,
            nodes_z,
            nodes,
        });
    }
    levels
}

/// The (up to four) children of node (`nx`, `nz`) in the next finer level. Their spans, far edges
/// included, join into the parent's.
fn children(finer: &LodNodes, nx: u32, nz: u32) -> impl Iterator<Item = [f32; 4]> + '_ {
    (0..4).filter_map(move |k| {
        let (cx, cz) = (2 * nx + (k & 1), 2 * nz + (k >> 1));
        (cx < finer.nodes_x && cz < finer.nodes_z)
            .then(|| finer.nodes[(cz * finer.nodes_x + cx) as usize])
    })
}

/// The lowest and highest sample over columns `xs` and rows `zs` (inclusive spans).
fn sample_range(samples: &Samples, xs: (u32, u32), zs: (u32, u32)) -> (u16, u16) {
    let mut range = (u16::MAX, u16::MIN);
    for j in zs.0..=zs.1 {
        let row = j as usize * samples.width as usize;
        for &s in &samples.data[row + xs.0 as usize..=row + xs.1 as usize] {
            range = (range.0.min(s), range.1.max(s));
        }
    }
    range
}

/// The vertex interval of a level-`l` patch that holds sample `i` along one axis: the quad's first and
/// last sample (the last clamped to `last`) and `i`'s position in it, [0, 1]. A quad clamped to no
/// width (its first vertex on the last sample) gives 0.
fn interval(i: u32, first: u32, l: u32, last: u32) -> (u32, u32, f64) {
    let k = ((i - first) >> l).min(PATCH_QUADS - 1);
    let a = first + (k << l);
    let b = (a + (1 << l)).min(last);
    let t = match b > a {
        true => f64::from(i - a) / f64::from(b - a),
        false => 0.0,
    };
    (a, b, t)
}

/// The largest `|sample - patch|` over the samples `xs` x `zs` of a level-`l` node, in sample units.
fn patch_error(samples: &Samples, l: u32, xs: (u32, u32), zs: (u32, u32)) -> f64 {
    let h = |i: u32, j: u32| f64::from(samples.at(i, j));
    let mut error = 0.0f64;
    for j in zs.0..=zs.1 {
        let (za, zb, v) = interval(j, zs.0, l, samples.height - 1);
        for i in xs.0..=xs.1 {
            let (xa, xb, u) = interval(i, xs.0, l, samples.width - 1);
            let (a, b, c, d) = (h(xa, za), h(xb, za), h(xa, zb), h(xb, zb));
            let patch = match u >= v {
                true => a + u * (b - a) + v * (d - b),
                false => a + v * (c - a) + u * (d - c),
            };
            error = error.max((h(i, j) - patch).abs());
        }
    }
    error
}

/// Unit normals (world space) from central differences of the heights in metres, one-sided at the edges.
fn sample_normals(samples: &Samples, scale: Scale) -> Vec<[f32; 3]> {
    let (w, h) = (samples.width, samples.height);
    let per_metre = f64::from(scale.height_scale_m) / f64::from(scale.spacing_m);
    // The slope along one axis at `k` of `n` samples, from `at(index)`.
    let slope = |k: u32, n: u32, at: &dyn Fn(u32) -> f64| {
        let (lo, hi) = (k.saturating_sub(1), (k + 1).min(n - 1));
        per_metre * (at(hi) - at(lo)) / f64::from(hi - lo)
    };
    (0..w * h)
        .into_par_iter()
        .map(|index| {
            let (i, j) = (index % w, index / w);
            let dx = slope(i, w, &|x| f64::from(samples.at(x, j)));
            let dz = slope(j, h, &|z| f64::from(samples.at(i, z)));
            let length = (dx * dx + 1.0 + dz * dz).sqrt();
            [
                (-dx / length) as f32,
                (1.0 / length) as f32,
                (-dz / length) as f32,
            ]
        })
        .collect()
}

/// The next mip level: each texel the renormalised mean of its 2x2 texels (clamped at a side of 1).
fn next_mip(normals: &[[f32; 3]], (w, h): (u32, u32)) -> (Vec<[f32; 3]>, (u32, u32)) {
    let size = ((w >> 1).max(1), (h >> 1).max(1));
    let texels = (0..size.0 * size.1)
        .into_par_iter()
        .map(|index| {
            let (x, y) = (index % size.0, index / size.0);
            let mut sum = [0.0f32; 3];
            for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let (sx, sy) = ((2 * x + dx).min(w - 1), (2 * y + dy).min(h - 1));
                let n = normals[(sy * w + sx) as usize];
                for k in 0..3 {
                    sum[k] += n[k];
                }
            }
            let length = (sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]).sqrt();
            sum.map(|v| v / length)
        })
        .collect();
    (texels, size)
}

/// A value in [-1, 1] as an 8-bit snorm.
fn snorm8(v: f32) -> u8 {
    (v.clamp(-1.0, 1.0) * 127.0).round() as i8 as u8
}

/// The normals' blob: every mip level's (x, z) as `Rg8Snorm`, level 0 first.
pub fn normals(samples: &Samples, scale: Scale) -> Vec<u8> {
    let mut level = sample_normals(samples, scale);
    let mut size = (samples.width, samples.height);
    let mut out = Vec::with_capacity(samples.layout().normals_byte_len() as usize);
    loop {
        out.extend(level.iter().flat_map(|n| [snorm8(n[0]), snorm8(n[2])]));
        if size == (1, 1) {
            return out;
        }
        (level, size) = next_mip(&level, size);
    }
}

/// An integer hash of a lattice point (a murmur-style finaliser): the noise's only randomness (the
/// ground's textures use it too).
pub(crate) fn hash(x: i64, z: i64, seed: u32) -> u32 {
    let mut h = seed
        ^ (x as u32).wrapping_mul(0x8da6_b343)
        ^ (z as u32).wrapping_mul(0xd816_3841)
        ^ ((x >> 32) as u32 ^ (z >> 32) as u32).wrapping_mul(0xcb1a_b31f);
    h ^= h >> 16;
    h = h.wrapping_mul(0x7feb_352d);
    h ^= h >> 15;
    h = h.wrapping_mul(0x846c_a68b);
    h ^ (h >> 16)
}

/// Eight unit gradient directions, by the hash's top bits.
const GRADIENTS: [(f64, f64); 8] = {
    let d = std::f64::consts::FRAC_1_SQRT_2;
    [
        (1.0, 0.0),
        (-1.0, 0.0),
        (0.0, 1.0),
        (0.0, -1.0),
        (d, d),
        (-d, d),
        (d, -d),
        (-d, -d),
    ]
};

/// 2D gradient noise in [-1, 1] (Perlin's, with quintic fades), one lattice cell per unit.
fn noise(x: f64, z: f64, seed: u32) -> f64 {
    // floor by truncation (exact, and a single instruction where `f64::floor` is a libm call).
    let floor = |v: f64| {
        let t = v as i64;
        t - i64::from((t as f64) > v)
    };
    let (ix, iz) = (floor(x), floor(z));
    let (fx, fz) = (x - ix as f64, z - iz as f64);
    let corner = |dx: i64, dz: i64| {
        let (gx, gz) = GRADIENTS[(hash(ix + dx, iz + dz, seed) >> 29) as usize];
        gx * (fx - dx as f64) + gz * (fz - dz as f64)
    };
    let fade = |t: f64| t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
    let (u, v) = (fade(fx), fade(fz));
    let [n00, n10, n01, n11] = [(0, 0), (1, 0), (0, 1), (1, 1)].map(|(dx, dz)| corner(dx, dz));
    let top = n00 + u * (n10 - n00);
    let bottom = n01 + u * (n11 - n01);
    // Unit gradients reach at most sqrt(1/2) in 2D.
    ((top + v * (bottom - top)) * std::f64::consts::SQRT_2).clamp(-1.0, 1.0)
}

/// Each octave's lattice is turned by (0.8, 0.6) and shifted, so octaves do not line up.
fn next_octave((x, z): (f64, f64)) -> (f64, f64) {
    (
        2.0 * (0.8 * x - 0.6 * z) + 17.3,
        2.0 * (0.6 * x + 0.8 * z) - 41.9,
    )
}

/// Fractal Brownian motion in [-1, 1]: `octaves` of noise, each twice the frequency and half the amplitude.
fn fbm(p: (f64, f64), octaves: u32, seed: u32) -> f64 {
    let (mut p, mut amplitude, mut sum, mut total) = (p, 1.0, 0.0, 0.0);
    for octave in 0..octaves {
        sum += amplitude * noise(p.0, p.1, seed.wrapping_add(octave));
        total += amplitude;
        amplitude *= 0.5;
        p = next_octave(p);
    }
    sum / total
}

/// Ridged multifractal noise in [0, 1] (Musgrave): sharp crests where the noise crosses 0, each
/// octave weighted by the one before so detail gathers on the ridges.
fn ridged(p: (f64, f64), octaves: u32, seed: u32) -> f64 {
    let (mut p, mut amplitude, mut weight, mut sum, mut total) = (p, 1.0, 1.0, 0.0, 0.0);
    for octave in 0..octaves {
        let ridge = 1.0 - noise(p.0, p.1, seed.wrapping_add(octave)).abs();
        let signal = ridge * ridge * weight;
        weight = (2.0 * signal).clamp(0.0, 1.0);
        sum += amplitude * signal;
        total += amplitude;
        amplitude *= 0.5;
        p = next_octave(p);
    }
    sum / total
}

/// 0 at or below `lo`, 1 at or above `hi`, a cubic smoothstep between.
fn smoothstep(lo: f64, hi: f64, x: f64) -> f64 {
    let t = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Heights the recipe stays within, metres.
pub const PROCEDURAL_RANGE_M: (f64, f64) = (-60.0, 940.0);
/// The recipe's version, in the bake cache's key of a procedural terrain (which else holds only the
/// seed and the size): raise it whenever [`procedural_height`] changes, or a bake reuses the old heights.
pub const PROCEDURAL_VERSION: u32 = 3;
/// Where the recipe's beach meets the water, metres: a scene's ocean should lie at this `seaLevel`.
pub const PROCEDURAL_SEA_LEVEL_M: f64 = -20.0;
/// Radius of the flat pad at the map's centre, metres: the height is exactly 0 within it.
pub const PAD_RADIUS_M: f64 = 40.0;
/// The shore's distance toward -z from the map's centre, metres, where it passes closest.
pub const SHORE_M: f64 = 200.0;
/// The summit's place (x, z) from the map's centre and the massif's radius, metres.
pub const SUMMIT_M: (f64, f64, f64) = (1800.0, 2700.0, 2600.0);

/// The recipe's height at `(x, z)` metres from the centre of a map reaching `half_m` metres from its
/// centre along x and z, metres (see the module docs).
pub fn procedural_height(x: f64, z: f64, half_m: f64, seed: u32) -> f64 {
    let land = inland_height(x, z, seed);
    // An island: within 800 m of the map's edge the ground sinks to the sea bed.
    let bed = PROCEDURAL_RANGE_M.0;
    bed + smoothstep(0.0, 800.0, half_m - x.abs().max(z.abs())) * (land - bed)
}

/// The recipe's height away from the map's edges.
fn inland_height(x: f64, z: f64, seed: u32) -> f64 {
    let distance = (x * x + z * z).sqrt();
    if distance <= PAD_RADIUS_M {
        return 0.0;
    }
    // Every noise has its own seeds: hills, ridges, the shore's line, the bluff, the meadow.
    let seeds = [0u32, 100, 200, 300, 400].map(|k| hash(i64::from(k), 0, seed));
    // The coast: a shoreline across the map, straight before the house and wandering further out,
    // curving away into a bay.
    let wander = 80.0 * fbm((x / 900.0, 0.37), 3, seeds[2]) * smoothstep(150.0, 900.0, x.abs());
    let shore = -SHORE_M - 5.0e-5 * x * x + wander;
    let inland = z - shore;
    let sea = PROCEDURAL_SEA_LEVEL_M;
    if inland < 0.0 {
        // Shallow water over sand, then the sea bed falling to -60 m over 500 m.
        return (sea - 1.0 - 39.0 * smoothstep(0.0, 500.0, -inland)).max(PROCEDURAL_RANGE_M.0);
    }
    // The beach rises 4.5 m over 50 m (the waterline 11 m inland); a bluff, 30 to 80 m wide (its
    // steep stretches bare rock), climbs to a terrace at -6 m, which rises to the pad's 0 m.
    let beach_top = sea + 3.5;
    let terrace = -6.0;
    let bluff_top = 80.0 + 50.0 * smoothstep(-0.4, 0.4, fbm((x / 700.0, 5.1), 2, seeds[3]));
    let meadow = SHORE_M - PAD_RADIUS_M;
    let coast = match inland {
        i if i < 50.0 => sea - 1.0 + 4.5 * i / 50.0,
        i if i < bluff_top => beach_top + (terrace - beach_top) * smoothstep(50.0, bluff_top, i),
        // The meadow undulates by up to 0.6 m (30 m noise), so its grass catches the light.
        i => {
            let bumps = 0.6
                * fbm((x / 30.0, z / 30.0), 3, seeds[4])
                * smoothstep(bluff_top, bluff_top + 30.0, i);
            terrace * (1.0 - smoothstep(bluff_top, meadow, i)) + bumps
        }
    };
    // Behind the house and beside it the hills and the massif rise.
    let away = smoothstep(PAD_RADIUS_M, 700.0, distance) * smoothstep(meadow, 500.0, inland);
    let pad = smoothstep(PAD_RADIUS_M, PAD_RADIUS_M + 60.0, distance);
    if away == 0.0 {
        return pad * coast;
    }
    let hills = 30.0 * (1.0 + fbm((x / 1100.0, z / 1100.0), 5, seeds[0]));
    let (dx, dz) = (x - SUMMIT_M.0, z - SUMMIT_M.1);
    let t = ((dx * dx + dz * dz).sqrt() / SUMMIT_M.2).min(1.0);
    // A peak, not a dome: the cone falls steepest at its top and flattens to its foot.
    let cone = (1.0 - t) * (1.0 - t);
    let ridges = ridged((x / 2200.0, z / 2200.0), 6, seeds[1]);
    let massif = 1050.0 * cone * (0.6 + 0.4 * ridges) + 120.0 * smoothstep(0.2, 0.8, ridges);
    // A valley from the massif's flank down to the coast east of the house.
    let across = (x - 300.0 - 0.15 * z) / 450.0;
    let valley = 1.0 - 0.6 / (1.0 + across * across) * smoothstep(-200.0, 600.0, z);
    let land = coast + away * valley * (hills + massif);
    (pad * land).clamp(PROCEDURAL_RANGE_M.0, PROCEDURAL_RANGE_M.1)
}

/// The recipe's `samples x samples` height map, `spacing_m` metres apart, in its 16-bit form
/// (`PROCEDURAL_HEIGHT_SCALE_M` per unit from `PROCEDURAL_HEIGHT_OFFSET_M`).
pub fn procedural(recipe: ProceduralTerrain, spacing_m: f32) -> Samples {
    let n = recipe.samples;
    let half = f64::from(n - 1) / 2.0;
    let spacing = f64::from(spacing_m);
    let (offset, scale) = (
        f64::from(PROCEDURAL_HEIGHT_OFFSET_M),
        f64::from(PROCEDURAL_HEIGHT_SCALE_M),
    );
    let mut data = vec![0u16; n as usize * n as usize];
    data.par_chunks_mut(n as usize)
        .enumerate()
        .for_each(|(j, row)| {
            let z = (j as f64 - half) * spacing;
            for (i, sample) in row.iter_mut().enumerate() {
                let x = (i as f64 - half) * spacing;
                let metres = procedural_height(x, z, half * spacing, recipe.seed);
                *sample = ((metres - offset) / scale).round().clamp(0.0, 65535.0) as u16;
            }
        });
    Samples {
        width: n,
        height: n,
        data,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCALE: Scale = Scale {
        spacing_m: 1.0,
        height_scale_m: 0.01,
        height_offset_m: 0.0,
    };

    fn map(width: u32, height: u32, mut sample: impl FnMut(u32, u32) -> u16) -> Samples {
        let data = (0..height)
            .flat_map(|j| (0..width).map(move |i| (i, j)))
            .map(|(i, j)| sample(i, j))
            .collect();
        Samples {
            width,
            height,
            data,
        }
    }

    /// Errors of every node of one level, row-major.
    fn errors(level: &LodNodes) -> Vec<f32> {
        level.nodes.iter().map(|n| n[2]).collect()
    }

    #[test]
    fn a_spike_sets_min_max_and_error_by_hand() {
        // 65x65 samples, 64 quads: levels of 4x4, 2x2 and 1x1 nodes (16, 32 and 64 quads a side). A
        // 10 m spike at (6, 8) is a vertex of level 1 (every 2 samples) but not of level 2 (every 4).
        let spike = map(65, 65, |i, j| if (i, j) == (6, 8) { 1000 } else { 0 });
        let lod = lod(&spike, SCALE);
        let grid: Vec<(u32, u32)> = lod.iter().map(|l| (l.nodes_x, l.nodes_z)).collect();
        assert_eq!(grid, [(4, 4), (2, 2), (1, 1)]);
        // Level 0 draws every sample; only node (0, 0) holds the spike.
        assert!(errors(&lod[0]).iter().all(|&e| e == 0.0));
        assert_eq!(lod[0].nodes[0], [0.0, 10.0, 0.0, 0.0]);
        assert!(lod[0].nodes[1..].iter().all(|n| n[..2] == [0.0, 0.0]));
        // Level 1: the spike is a vertex, its neighbours half way up it: 5 m.
        assert_eq!(errors(&lod[1]), [5.0, 0.0, 0.0, 0.0]);
        // Level 2: the patch misses the spike entirely: 10 m.
        assert_eq!(lod[2].nodes, [[0.0, 10.0, 10.0, 0.0]]);

        // At a vertex of level 2 too, (8, 8): the level-2 patch rises over 4 samples, so (7, 8) is 7.5 m
        // under it; level 1 keeps its 5 m.
        let vertex = map(65, 65, |i, j| if (i, j) == (8, 8) { 1000 } else { 0 });
        let lod = super::lod(&vertex, SCALE);
        assert_eq!(errors(&lod[1]), [5.0, 0.0, 0.0, 0.0]);
        assert_eq!(errors(&lod[2]), [7.5]);
    }

    #[test]
    fn a_coarse_node_keeps_its_childrens_error() {
        // A node of the top row takes the children that exist: here two of four.
        let finer = LodNodes {
            nodes_x: 2,
            nodes_z: 1,
            nodes: vec![[0.0, 1.0, 0.5, 0.0], [0.0, 2.0, 3.0, 0.0]],
        };
        let merged: Vec<[f32; 4]> = children(&finer, 0, 0).collect();
        assert_eq!(merged, finer.nodes);
        // The pyramid itself: every node's error is at least each child's, on a random map.
        let mut rng = Rng(7);
        let random = map(97, 45, |_, _| (rng.next() % 4000) as u16);
        let lod = lod(&random, SCALE);
        for l in 1..lod.len() {
            let (fine, coarse) = (&lod[l - 1], &lod[l]);
            for nz in 0..coarse.nodes_z {
                for nx in 0..coarse.nodes_x {
                    let node = coarse.nodes[(nz * coarse.nodes_x + nx) as usize];
                    for child in children(fine, nx, nz) {
                        assert!(node[2] >= child[2], "level {l} node ({nx}, {nz})");
                        assert!(node[0] <= child[0] && node[1] >= child[1]);
                    }
                }
            }
        }
    }

    /// A small xorshift generator: the random maps must be reproducible.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }
    }

    /// The documented patch surface of node (`nx`, `nz`) of level `l` at sample (i, j), evaluated
    /// independently of `patch_error`: find a quad of clamped vertices holding the sample, then the
    /// triangle (a, b, d) or (a, d, c) holding it by barycentric coordinates, then its plane.
    fn brute_patch(s: &Samples, l: u32, nx: u32, nz: u32, i: u32, j: u32) -> f64 {
        let side = PATCH_QUADS << l;
        let vertices = |first: u32, last: u32| -> Vec<f64> {
            (0..=PATCH_QUADS)
                .map(|k| f64::from((first + (k << l)).min(last)))
                .collect()
        };
        let vx = vertices(nx * side, s.width - 1);
        let vz = vertices(nz * side, s.height - 1);
        let (x, z) = (f64::from(i), f64::from(j));
        let quad = |v: &[f64], p: f64| {
            (0..PATCH_QUADS as usize)
                .find(|&k| v[k] <= p && p <= v[k + 1] && v[k] < v[k + 1])
                .unwrap_or(PATCH_QUADS as usize - 1)
        };
        let (kx, kz) = (quad(&vx, x), quad(&vz, z));
        let corner = |dx: usize, dz: usize| {
            let (cx, cz) = (vx[kx + dx], vz[kz + dz]);
            [cx, cz, f64::from(s.at(cx as u32, cz as u32))]
        };
        let (a, b, c, d) = (corner(0, 0), corner(1, 0), corner(0, 1), corner(1, 1));
        for [p, q, r] in [[a, b, d], [a, d, c]] {
            let det = (q[0] - p[0]) * (r[1] - p[1]) - (r[0] - p[0]) * (q[1] - p[1]);
            if det == 0.0 {
                // A quad clamped to no width: the sample lies on its one edge.
                let (e0, e1) = if a[0] == b[0] { (a, c) } else { (a, b) };
                let span = (e1[0] - e0[0]) + (e1[1] - e0[1]);
                let t = match span {
                    0.0 => 0.0,
                    _ => ((x - e0[0]) + (z - e0[1])) / span,
                };
                return e0[2] + t * (e1[2] - e0[2]);
            }
            let w1 = ((x - p[0]) * (r[1] - p[1]) - (r[0] - p[0]) * (z - p[1])) / det;
            let w2 = ((q[0] - p[0]) * (z - p[1]) - (x - p[0]) * (q[1] - p[1])) / det;
            let w0 = 1.0 - w1 - w2;
            if [w0, w1, w2].iter().all(|w| *w >= -1e-12) {
                return w0 * p[2] + w1 * q[2] + w2 * r[2];
            }
        }
        panic!("sample ({i}, {j}) is in no triangle of level {l} node ({nx}, {nz})");
    }

    #[test]
    fn the_error_matches_a_brute_force_patch_at_random_maps() {
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        for (width, height) in [(2, 2), (17, 17), (33, 65), (40, 23), (3, 50), (100, 37)] {
            let samples = map(width, height, |_, _| (rng.next() % 65536) as u16);
            let scale = Scale {
                spacing_m: 3.0,
                height_scale_m: 0.25,
                height_offset_m: -100.0,
            };
            let lod = lod(&samples, scale);
            let mut previous: Option<Vec<[f64; 3]>> = None;
            for (l, level) in lod.iter().enumerate() {
                let side = PATCH_QUADS << l;
                let mut expected = Vec::new();
                for nz in 0..level.nodes_z {
                    for nx in 0..level.nodes_x {
                        let xs = (nx * side, (nx * side + side).min(width - 1));
                        let zs = (nz * side, (nz * side + side).min(height - 1));
                        let (mut lo, mut hi, mut error) =
                            (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
                        for j in zs.0..=zs.1 {
                            for i in xs.0..=xs.1 {
                                let h = f64::from(samples.at(i, j));
                                let patch = brute_patch(&samples, l as u32, nx, nz, i, j);
                                error = error.max(0.25 * (h - patch).abs());
                                lo = lo.min(-100.0 + 0.25 * h);
                                hi = hi.max(-100.0 + 0.25 * h);
                            }
                        }
                        if let Some(finer) = &previous {
                            let fine_x = lod[l - 1].nodes_x;
                            for (cx, cz) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                                let (cx, cz) = (2 * nx + cx, 2 * nz + cz);
                                if cx < fine_x && cz < lod[l - 1].nodes_z {
                                    error = error.max(finer[(cz * fine_x + cx) as usize][2]);
                                }
                            }
                        }
                        expected.push([lo, hi, error]);
                    }
                }
                for (k, (node, want)) in level.nodes.iter().zip(&expected).enumerate() {
                    let got = [node[0], node[1], node[2]].map(f64::from);
                    for (g, w) in got.iter().zip(want) {
                        assert!(
                            (g - w).abs() <= 1e-6 * w.abs().max(1.0),
                            "{width}x{height} level {l} node {k}: {got:?} against {want:?}"
                        );
                    }
                }
                previous = Some(expected);
            }
            assert_eq!(lod.last().map(|l| (l.nodes_x, l.nodes_z)), Some((1, 1)));
        }
    }

    /// Every mip level of `blob` for a `width x height` map, decoded to (x, z) snorm bytes.
    fn mip_levels(blob: &[u8], width: u32, height: u32) -> Vec<Vec<[i8; 2]>> {
        let layout = map(width, height, |_, _| 0).layout();
        let mut rest = blob;
        let levels = layout
            .mip_sizes()
            .iter()
            .map(|&(w, h)| {
                let (level, tail) = rest.split_at((w * h * 2) as usize);
                rest = tail;
                level
                    .chunks_exact(2)
                    .map(|t| [t[0] as i8, t[1] as i8])
                    .collect()
            })
            .collect();
        assert!(rest.is_empty(), "the blob is exactly the mip chain");
        levels
    }

    #[test]
    fn a_tilted_plane_has_its_analytic_normal_at_every_mip() {
        // 100 units a column and 50 a row at 0.01 m a unit, 2 m apart: slopes 0.5 along x and 0.25
        // along z, so n = (-0.5, 1, -0.25) / sqrt(1.3125) everywhere, edges included.
        let plane = map(37, 20, |i, j| (100 * i + 50 * j) as u16);
        let scale = Scale {
            spacing_m: 2.0,
            ..SCALE
        };
        let blob = normals(&plane, scale);
        let length = 1.3125f64.sqrt();
        let expected = [
            snorm8((-0.5 / length) as f32) as i8,
            snorm8((-0.25 / length) as f32) as i8,
        ];
        let levels = mip_levels(&blob, 37, 20);
        let sizes: Vec<usize> = levels.iter().map(Vec::len).collect();
        assert_eq!(sizes, [37 * 20, 18 * 10, 9 * 5, 4 * 2, 2, 1]);
        for (l, level) in levels.iter().enumerate() {
            assert!(level.iter().all(|t| *t == expected), "level {l}: {level:?}");
        }
        assert_eq!(expected, [-55, -28]);

        let flat = map(9, 9, |_, _| 1234);
        let levels = mip_levels(&normals(&flat, SCALE), 9, 9);
        assert!(levels.iter().flatten().all(|t| *t == [0, 0]), "(0, 1, 0)");
    }

    #[test]
    fn tiles_cut_the_map_without_overlap() {
        let samples = map(300, 257, |i, j| (i * 3 + j * 1000) as u16);
        let tiles = tiles(&samples);
        let sizes: Vec<usize> = tiles.iter().map(Vec::len).collect();
        assert_eq!(sizes, [256 * 256 * 2, 44 * 256 * 2, 256 * 2, 44 * 2]);
        // The last tile's first sample is (256, 256).
        assert_eq!(
            u16::from_le_bytes([tiles[3][0], tiles[3][1]]),
            samples.at(256, 256)
        );
    }

    #[test]
    fn the_recipe_is_deterministic_with_a_flat_pad_a_coast_and_a_summit() {
        // 10.24 km at 40 m a sample; twice, once on one thread.
        let recipe = ProceduralTerrain {
            seed: 1,
            samples: 257,
        };
        let one_thread = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let a = one_thread.install(|| procedural(recipe, 40.0));
        let b = procedural(recipe, 40.0);
        assert_eq!(a, b);
        let other = procedural(ProceduralTerrain { seed: 2, ..recipe }, 40.0);
        assert_ne!(a.data, other.data, "another seed, another landscape");

        let metres = |s: u16| {
            f64::from(PROCEDURAL_HEIGHT_OFFSET_M)
                + f64::from(PROCEDURAL_HEIGHT_SCALE_M) * f64::from(s)
        };
        let (lo, hi) = (
            metres(*a.data.iter().min().unwrap()),
            metres(*a.data.iter().max().unwrap()),
        );
        let below = a
            .data
            .iter()
            .filter(|&&s| metres(s) < PROCEDURAL_SEA_LEVEL_M)
            .count();
        println!("heights {lo} to {hi} m, {below} samples under the sea");
        assert!(lo >= PROCEDURAL_RANGE_M.0 && hi <= PROCEDURAL_RANGE_M.1);
        assert!(
            hi >= 750.0,
            "a summit above the demo's snow line and clouds: {hi}"
        );
        assert!(below > 257 * 257 / 5, "{below} samples under the sea");
        // An island: the map's edges are sea bed.
        for k in 0..257 {
            for (i, j) in [(k, 0), (k, 256), (0, k), (256, k)] {
                assert_eq!(metres(a.at(i, j)), PROCEDURAL_RANGE_M.0, "edge ({i}, {j})");
            }
        }
        // The pad is flat; toward -z the ground falls to a beach and into the sea.
        let half = 5120.0;
        let h = |x: f64, z: f64| procedural_height(x, z, half, 1);
        for (x, z) in [(0.0, 0.0), (39.0, 0.0), (0.0, -39.0), (-27.0, 27.0)] {
            assert_eq!(h(x, z), 0.0, "({x}, {z}) on the pad");
        }
        let profile: Vec<f64> = (0..=300).map(|k| h(0.0, -f64::from(k))).collect();
        // Downhill toward the sea, but for the meadow's bumps (up to 0.6 m up or down).
        let mut lowest = f64::INFINITY;
        for (k, &y) in profile.iter().enumerate() {
            assert!(y <= lowest + 1.2, "{k} m out: {y} m, after {lowest} m");
            lowest = lowest.min(y);
        }
        let waterline = profile
            .iter()
            .position(|&y| y < PROCEDURAL_SEA_LEVEL_M)
            .unwrap();
        let beach = SHORE_M as usize - 50..SHORE_M as usize;
        assert!(
            beach.contains(&waterline),
            "the waterline {waterline} m out, on the beach"
        );
        assert!(
            h(0.0, -SHORE_M - 600.0) < PROCEDURAL_SEA_LEVEL_M - 30.0,
            "open sea"
        );
    }
}
