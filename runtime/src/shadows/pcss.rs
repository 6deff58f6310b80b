//! Percentage-closer soft shadows for the sun (Fernando 2005): the filter's taps, and the penumbra's
//! width, both as the shader will use them and as the analytic reference the tests and the report
//! measure against.

use glam::Vec2;

/// `count` points in the unit disk by best-candidate sampling (Mitchell 1991): each new point is the
/// farthest from those already placed among `CANDIDATES` times as many random candidates as points so
/// far. Deterministic for a `seed`, so the shader's taps are fixed at build time.
pub fn poisson_disk(count: usize, seed: u64) -> Vec<Vec2> {
    const CANDIDATES: usize = 8;
    let mut rng = fastrand::Rng::with_seed(seed);
    let mut in_disk = || loop {
        let p = Vec2::new(rng.f32() * 2.0 - 1.0, rng.f32() * 2.0 - 1.0);
        if p.length_squared() <= 1.0 {
            return p;
        }
    };
    let mut points: Vec<Vec2> = Vec::with_capacity(count);
    while points.len() < count {
        let tries = CANDIDATES * points.len().max(1);
        let best = (0..tries)
            .map(|_| in_disk())
            .map(|c| {
                let nearest = points
                    .iter()
                    .map(|p| p.distance_squared(c))
                    .fold(f32::INFINITY, f32::min);
                (c, nearest)
            })
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(c, _)| c)
            .unwrap_or(Vec2::ZERO);
        points.push(best);
    }
    points
}

/// `count` filter taps: [`poisson_disk`]'s points with their radii equalised to the disk's area (the
/// point of rank j by radius moves, along its own direction, to radius sqrt((j + 1/2) / count)), so each
/// tap stands for an equal share of the disk. Best-candidate points crowd the rim (it has no neighbours
/// outside); unequalised, a PCF over them is a wider kernel than the disk it means and the penumbra comes
/// out about 15% too wide.
pub fn equal_area_taps(count: usize, seed: u64) -> Vec<Vec2> {
    let mut taps = poisson_disk(count, seed);
    let mut order: Vec<usize> = (0..count).collect();
    order.sort_by(|&a, &b| {
        taps[a]
            .length_squared()
            .total_cmp(&taps[b].length_squared())
    });
    for (rank, &i) in order.iter().enumerate() {
        let radius = ((rank as f32 + 0.5) / count as f32).sqrt();
        taps[i] = taps[i].normalize_or(Vec2::X) * radius;
    }
    taps
}

/// Width, metres, of the penumbra a blocker's straight edge casts on a receiver `distance` metres
/// behind it along the light, under a disk light of angular radius `angular_radius` radians (the sun:
/// about 0.00465): from where the disk is wholly hidden to where it is wholly seen. PCSS's
/// `(d_receiver - d_blocker) * w_light / d_blocker` for a light at infinity.
pub fn penumbra_width(distance: f32, angular_radius: f32) -> f32 {
    2.0 * distance.max(0.0) * angular_radius.tan()
}

/// The fraction of a disk light of angular radius `angular_radius` seen from a receiver `offset` metres
/// from the geometric shadow edge of a straight-edged blocker `distance` metres above it (positive
/// offsets toward the lit side): the analytic reference for measured penumbrae. The blocker's edge
/// cuts the disk along a chord; the hidden part is the circular segment past it.
pub fn disk_visible_fraction(offset: f32, distance: f32, angular_radius: f32) -> f32 {
    if distance <= 0.0 {
        return if offset >= 0.0 { 1.0 } else { 0.0 };
    }
    let s = ((offset / distance).atan() / angular_radius.max(1e-9)).clamp(-1.0, 1.0);
    let hidden = (s.acos() - s * (1.0 - s * s).max(0.0).sqrt()) / std::f32::consts::PI;
    (1.0 - hidden).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poisson_taps_fill_the_disk_evenly_and_repeatably() {
        for count in [8, 16, 32, 64] {
            let taps = poisson_disk(count, 7);
            assert_eq!(taps.len(), count);
            assert_eq!(taps, poisson_disk(count, 7));
            assert_ne!(taps, poisson_disk(count, 8));
            let mut nearest = f32::INFINITY;
            for (i, a) in taps.iter().enumerate() {
                assert!(a.length() <= 1.0);
                for b in &taps[i + 1..] {
                    nearest = nearest.min(a.distance(*b));
                }
            }
            // Dart throwing packs n discs of radius r with n pi r^2 about 0.55 of the area; best
            // candidate comes near it, plain random points not at all.
            let spacing = (std::f32::consts::PI / count as f32).sqrt();
            assert!(
                nearest > 0.45 * spacing,
                "{count}: nearest {nearest}, spacing {spacing}"
            );
            let centroid = taps.iter().copied().sum::<Vec2>() / count as f32;
            assert!(centroid.length() < 0.2, "{count}: centroid {centroid}");
        }
    }

    #[test]
    fn equal_area_taps_weigh_the_disk_evenly() {
        for count in [8, 16, 32, 64] {
            let taps = equal_area_taps(count, 3);
            // The fraction of taps within radius r is r^2 within one tap, at every r.
            for k in 1..10 {
                let r = k as f32 / 10.0;
                let inside = taps.iter().filter(|t| t.length() <= r).count() as f32;
                assert!(
                    (inside - r * r * count as f32).abs() <= 1.0,
                    "{count} taps, r {r}: {inside}"
                );
            }
            // Still spread: no two closer than a third of the ideal spacing.
            let spacing = (std::f32::consts::PI / count as f32).sqrt();
            for (i, a) in taps.iter().enumerate() {
                for b in &taps[i + 1..] {
                    assert!(a.distance(*b) > 0.3 * spacing, "{count}: {a} {b}");
                }
            }
        }
        // Unequalised best-candidate points lean to the rim: their mean squared radius is above the
        // disk's 1/2.
        let raw = poisson_disk(32, 3);
        let mean_square = raw.iter().map(|t| t.length_squared()).sum::<f32>() / 32.0;
        assert!(mean_square > 0.52, "{mean_square}");
    }

    #[test]
    fn the_penumbra_spans_the_disk_hidden_to_seen() {
        let sun = 0.5_f32.to_radians() / 2.0;
        for distance in [0.5, 2.0, 10.0] {
            let width = penumbra_width(distance, sun);
            let half = width / 2.0;
            assert_eq!(disk_visible_fraction(-half * 1.001, distance, sun), 0.0);
            assert_eq!(disk_visible_fraction(half * 1.001, distance, sun), 1.0);
            assert!((disk_visible_fraction(0.0, distance, sun) - 0.5).abs() < 1e-6);
            // Monotonic across it, and just inside either end partly lit.
            let mut previous = 0.0;
            for k in 0..=100 {
                let v = disk_visible_fraction(-half + width * k as f32 / 100.0, distance, sun);
                assert!(v >= previous - 1e-6);
                previous = v;
            }
            assert!(disk_visible_fraction(-half * 0.95, distance, sun) > 0.0);
            assert!(disk_visible_fraction(half * 0.95, distance, sun) < 1.0);
        }
        assert_eq!(penumbra_width(-1.0, sun), 0.0);
        assert_eq!(disk_visible_fraction(0.1, 0.0, sun), 1.0);
    }
}
