//! Bloom's chain (`runtime::bloom`) in f64 on the CPU: the same 13-tap downsamples, 3x3 tent
//! upsamples and composite, with bilinear reads clamped to the edge as the GPU's sampler does. It
//! shares the technique's whole model (its kernel is the chain itself), so it checks the GPU's
//! implementation (precision, sampling, the levels' sizes), not the choice of kernel; the energy a
//! frame keeps is measured on its own (`report` section `bloom`).

/// A linear RGB image, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<[f64; 3]>,
}

impl Image {
    pub fn black(width: usize, height: usize) -> Self {
        Image {
            width,
            height,
            pixels: vec![[0.0; 3]; width * height],
        }
    }

    fn at(&self, x: isize, y: isize) -> [f64; 3] {
        let x = x.clamp(0, self.width as isize - 1) as usize;
        let y = y.clamp(0, self.height as isize - 1) as usize;
        self.pixels[y * self.width + x]
    }

    /// A bilinear read at texture coordinates `(u, v)` (0 to 1 across), clamped to the edge.
    pub fn sample(&self, u: f64, v: f64) -> [f64; 3] {
        let x = u * self.width as f64 - 0.5;
        let y = v * self.height as f64 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as isize, y0 as isize);
        let mut out = [0.0; 3];
        for (dx, dy, w) in [
            (0, 0, (1.0 - fx) * (1.0 - fy)),
            (1, 0, fx * (1.0 - fy)),
            (0, 1, (1.0 - fx) * fy),
            (1, 1, fx * fy),
        ] {
            let p = self.at(x0 + dx, y0 + dy);
            for c in 0..3 {
                out[c] += w * p[c];
            }
        }
        out
    }

    /// The sum of every pixel's channels.
    pub fn total(&self) -> f64 {
        self.pixels.iter().map(|p| p[0] + p[1] + p[2]).sum()
    }
}

fn map(width: usize, height: usize, f: impl Fn(f64, f64) -> [f64; 3]) -> Image {
    let mut out = Image::black(width, height);
    for y in 0..height {
        for x in 0..width {
            let u = (x as f64 + 0.5) / width as f64;
            let v = (y as f64 + 0.5) / height as f64;
            out.pixels[y * width + x] = f(u, v);
        }
    }
    out
}

fn weighted(reads: &[([f64; 3], f64)]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (p, w) in reads {
        for c in 0..3 {
            out[c] += p[c] * w;
        }
    }
    out
}

/// The 13-tap downsample of `source` into a `width` x `height` level.
pub fn downsample(source: &Image, width: usize, height: usize) -> Image {
    let (tx, ty) = (1.0 / source.width as f64, 1.0 / source.height as f64);
    map(width, height, |u, v| {
        let r = |dx: f64, dy: f64| source.sample(u + dx * tx, v + dy * ty);
        weighted(&[
            (r(0.0, 0.0), 0.125),
            (r(-2.0, -2.0), 0.03125),
            (r(2.0, -2.0), 0.03125),
            (r(-2.0, 2.0), 0.03125),
            (r(2.0, 2.0), 0.03125),
            (r(0.0, -2.0), 0.0625),
            (r(-2.0, 0.0), 0.0625),
            (r(2.0, 0.0), 0.0625),
            (r(0.0, 2.0), 0.0625),
            (r(-1.0, -1.0), 0.125),
            (r(1.0, -1.0), 0.125),
            (r(-1.0, 1.0), 0.125),
            (r(1.0, 1.0), 0.125),
        ])
    })
}

/// The 3x3 tent upsample of `source` at `width` x `height`, scaled by `scale`.
pub fn upsample(source: &Image, width: usize, height: usize, radius: f64, scale: f64) -> Image {
    let (tx, ty) = (radius / source.width as f64, radius / source.height as f64);
    map(width, height, |u, v| {
        let r = |dx: f64, dy: f64| source.sample(u + dx * tx, v + dy * ty);
        let mut reads = Vec::with_capacity(9);
        for dy in -1..=1 {
            for dx in -1..=1 {
                let w = [1.0, 2.0, 1.0][(dx + 1) as usize] * [1.0, 2.0, 1.0][(dy + 1) as usize];
                reads.push((r(dx as f64, dy as f64), w * scale / 16.0));
            }
        }
        weighted(&reads)
    })
}

/// The whole chain over levels of `sizes` (each half of the one above, as
/// `runtime::bloom::level_sizes` gives them): the display's image.
pub fn bloom(hdr: &Image, sizes: &[(usize, usize)], strength: f64, radius: f64) -> Image {
    if sizes.is_empty() {
        return hdr.clone();
    }
    let mut levels: Vec<Image> = Vec::new();
    for &(w, h) in sizes {
        let next = downsample(levels.last().unwrap_or(hdr), w, h);
        levels.push(next);
    }
    for i in (1..levels.len()).rev() {
        let (w, h) = sizes[i - 1];
        let up = upsample(&levels[i], w, h, radius, 1.0);
        for (p, q) in levels[i - 1].pixels.iter_mut().zip(&up.pixels) {
            for c in 0..3 {
                p[c] += q[c];
            }
        }
    }
    let scale = strength / sizes.len() as f64;
    let mut out = upsample(&levels[0], hdr.width, hdr.height, radius, scale);
    for (p, q) in out.pixels.iter_mut().zip(&hdr.pixels) {
        for c in 0..3 {
            p[c] += q[c] * (1.0 - strength);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_uniform_image_stays_uniform_and_a_point_keeps_most_of_its_energy() {
        let mut flat = Image::black(64, 36);
        flat.pixels.iter_mut().for_each(|p| *p = [2.0, 1.0, 0.5]);
        let sizes = [(32, 18), (16, 9), (8, 5), (4, 3)];
        let out = bloom(&flat, &sizes, 0.5, 1.0);
        for p in &out.pixels {
            assert!(
                (p[0] - 2.0).abs() < 1e-12 && (p[2] - 0.5).abs() < 1e-12,
                "{p:?}"
            );
        }
        let mut point = Image::black(64, 36);
        point.pixels[18 * 64 + 32] = [1000.0; 3];
        let out = bloom(&point, &sizes, 0.5, 1.0);
        let kept = out.total() / point.total();
        assert!((kept - 1.0).abs() < 0.02, "{kept}");
        // Spread: the point's own pixel keeps its half and a little of the blur.
        let centre = out.pixels[18 * 64 + 32][0];
        assert!(centre > 500.0 && centre < 560.0, "{centre}");
    }
}
