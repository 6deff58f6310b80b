// The aerial-perspective volume's slicing (aerial.wgsl writes it, aerial_lookup.wgsl reads it).

// Where slice `k` (of `slices`) ends, km: aerial_distance_km * ((k + 1) / slices)^2, so the near
// slices are thin.
fn aerial_slice_end(k: f32, slices: f32) -> f32 {
    let s = (k + 1.0) / slices;
    return sky.aerial_distance_km * s * s;
}
