//! On-demand uploads under a GPU budget (`runtime::residency`), on the demo pack: resident bytes stay
//! within the budget, detail follows the view, extreme budgets render, and a budget that holds the
//! pack converges to the frame without one.

use runtime::residency::{Residency, TextureNeed};
use runtime::{Camera, RenderSettings, Renderer, headless};

use crate::common;

const SIZE: (u32, u32) = (256, 144);

/// The demo's textures: the ground's (base colour, normal, metallic-roughness), the brick cube's
/// base colour and the gold sphere's.
const GROUND: [u32; 3] = [0, 1, 2];
const BRICK_BASE: u32 = 3;
const GOLD_BASE: u32 = 6;

/// The default settings under `budget`, without the ocean, clouds and grass (they do not stream, and
/// lavapipe is slow).
fn settings(budget: Option<u64>) -> RenderSettings {
    let mut settings = RenderSettings {
        gpu_budget: budget,
        ..RenderSettings::default()
    };
    settings.ocean.enabled = false;
    settings.clouds.enabled = false;
    settings.grass.enabled = false;
    settings
}

fn renderer(pack: &runtime::Pack<memmap2::Mmap>, budget: Option<u64>) -> Renderer {
    let gpu = common::gpu().expect("checked by the caller");
    Renderer::new(gpu, pack, settings(budget), headless::OUTPUT_FORMAT, SIZE).unwrap()
}

/// Streams and renders `frames` frames of `view`, failing on a non-finite HDR value or resident bytes
/// over the budget after any of them; the last frame and the residency after each.
fn frames(
    renderer: &mut Renderer,
    pack: &runtime::Pack<memmap2::Mmap>,
    (name, view): (&str, &str),
    count: u32,
) -> (headless::Frame, Vec<Residency>) {
    let gpu = common::gpu().expect("checked by the caller");
    let camera = Camera::parse(view).unwrap();
    let mut residency = Vec::new();
    let mut last = None;
    for _ in 0..count {
        let frame = headless::render_streamed(gpu, renderer, pack, &camera, 1).unwrap();
        let r = renderer.residency();
        if let Some(budget) = r.budget {
            assert!(
                r.resident_bytes <= budget,
                "view {name}: {} bytes resident over a budget of {budget}",
                r.resident_bytes
            );
        }
        assert_eq!(
            frame.first_non_finite(),
            None,
            "view {name}: non-finite HDR value (x, y, channel)"
        );
        residency.push(r);
        last = Some(frame);
    }
    (last.unwrap(), residency)
}

/// Needs of pack texture `index` (its levels' bytes and tail), no view.
fn need(pack: &runtime::Pack<memmap2::Mmap>, index: u32) -> TextureNeed {
    TextureNeed::of(&pack.manifest().textures[index as usize], 0.0, 0.0)
}

/// Bytes of every drawn texture's tail and of every mesh (`r` without a budget: its drawn textures
/// are uploaded).
fn tails_and_meshes(pack: &runtime::Pack<memmap2::Mmap>, r: &Renderer) -> u64 {
    let m = pack.manifest();
    let drawn: Vec<u32> = (0..m.textures.len() as u32)
        .filter(|&t| r.scene.textures[t as usize].is_some())
        .collect();
    let tails: u64 = drawn
        .iter()
        .map(|&t| {
            let n = need(pack, t);
            n.bytes_from(*n.starts.last().unwrap())
        })
        .sum();
    let blob = |b: u32| m.blobs[b as usize].length;
    tails
        + m.meshes
            .iter()
            .map(|mesh| blob(mesh.vertex_blob) + blob(mesh.index_blob))
            .sum::<u64>()
}

#[test]
fn a_budget_below_the_pack_holds_every_frame_and_no_budget_holds_everything() {
    if common::gpu().is_none() {
        return;
    }
    let pack = common::demo_pack();
    let mut full = renderer(&pack, None);
    let (_, everything) = frames(&mut full, &pack, crate::golden::VIEWS[0], 1);
    let total = everything[0].total_bytes;
    assert_eq!(everything[0].resident_bytes, total);
    assert_eq!(everything[0].full_textures, everything[0].textures);

    let budget = total / 3;
    let mut budgeted = renderer(&pack, Some(budget));
    let mut lines = Vec::new();
    for view in crate::golden::VIEWS {
        let (frame, residency) = frames(&mut budgeted, &pack, view, 1);
        let r = residency.last().unwrap();
        assert_eq!(r.total_bytes, total, "the same pack content");
        assert!(r.total_bytes > budget);
        assert!(
            r.resident_bytes * 10 >= budget * 8,
            "view {}: only {} of {budget} bytes used",
            view.0,
            r.resident_bytes
        );
        assert!(
            frame.stats.draws > 0,
            "view {}: nothing drawn under the budget",
            view.0
        );
        lines.push(format!("{}: {} bytes, {r}", view.0, r.resident_bytes));
    }
    eprintln!(
        "total {total} bytes, budget {budget}:\n{}",
        lines.join("\n")
    );
}

#[test]
fn detail_goes_to_the_near_object_and_follows_the_view() {
    if common::gpu().is_none() {
        return;
    }
    let pack = common::demo_pack();
    let probe = renderer(&pack, None);
    // Tails and meshes, the ground in full (it lies under every view) and the gold sphere's textures
    // down to level 1: room for one object's detail, not two.
    let detail = |t: u32, to: u32| {
        let n = need(&pack, t);
        n.bytes_from(to) - n.bytes_from(*n.starts.last().unwrap())
    };
    let budget = tails_and_meshes(&pack, &probe)
        + GROUND.iter().map(|&t| detail(t, 0)).sum::<u64>()
        + [GOLD_BASE, 7, 8].iter().map(|&t| detail(t, 1)).sum::<u64>();
    drop(probe);
    let mut r = renderer(&pack, Some(budget));
    // Close to the gold sphere, the brick cube 3.4 m further; then beside the brick cube, the
    // sphere 3.9 m away.
    let near_gold = ("near_gold", "4.2,1.2,1.2,54.8,-5");
    let near_brick = ("near_brick", "-2.4,1.2,-2,-90,0");
    let level = |r: &Renderer, t: u32| r.scene.texture_levels[t as usize];

    frames(&mut r, &pack, near_gold, 2);
    let at_gold = (level(&r, GOLD_BASE), level(&r, BRICK_BASE));
    let resident_at_gold = r.scene.texture_levels.clone();
    frames(&mut r, &pack, near_brick, 2);
    let at_brick = (level(&r, GOLD_BASE), level(&r, BRICK_BASE));
    eprintln!(
        "budget {budget} bytes; (gold, brick) base colour levels near the gold sphere {at_gold:?}, near the brick cube {at_brick:?}; {}",
        r.residency()
    );
    let finer = |a: Option<u32>, b: Option<u32>| a.unwrap_or(u32::MAX) < b.unwrap_or(u32::MAX);
    assert!(
        finer(at_gold.0, at_gold.1),
        "near the gold sphere its texture is not finer than the brick's: {at_gold:?}"
    );
    assert!(
        finer(at_brick.1, at_brick.0),
        "near the brick cube its texture is not finer than the gold's: {at_brick:?}"
    );
    assert_ne!(resident_at_gold, r.scene.texture_levels);
    for t in GROUND {
        assert_eq!(level(&r, t), Some(0), "the ground's texture {t} in full");
    }
}

#[test]
fn extreme_budgets_render_finite_frames() {
    if common::gpu().is_none() {
        return;
    }
    let pack = common::demo_pack();
    let view = crate::golden::VIEWS[0];

    // Nothing fits: no mesh is drawn, no texture resident, the frame (terrain and sky) still renders.
    let mut none = renderer(&pack, Some(0));
    let (frame, residency) = frames(&mut none, &pack, view, 2);
    let r = residency.last().unwrap();
    assert_eq!(
        (r.resident_bytes, r.resident_meshes, r.resident_textures),
        (0, 0, 0)
    );
    assert_eq!(frame.stats.draws, 0);

    // Smaller than the tails: a few textures get one, nothing more.
    let tail = need(&pack, GROUND[0]);
    let small = 2 * tail.bytes_from(*tail.starts.last().unwrap());
    let mut few = renderer(&pack, Some(small));
    let (_, residency) = frames(&mut few, &pack, view, 2);
    let r = residency.last().unwrap();
    assert!(
        r.resident_textures > 0 && r.resident_textures < r.textures,
        "{r}"
    );
    assert_eq!(r.full_textures, 0);

    // Everything fits and more.
    let mut huge = renderer(&pack, Some(u64::MAX));
    let (_, residency) = frames(&mut huge, &pack, view, 1);
    let r = residency.last().unwrap();
    assert_eq!(r.resident_bytes, r.total_bytes, "{r}");
}

#[test]
fn a_budget_that_holds_the_pack_converges_to_the_frame_without_one() {
    if common::gpu().is_none() {
        return;
    }
    let pack = common::demo_pack();
    let view = crate::golden::VIEWS[1];
    let mut full = renderer(&pack, None);
    let (reference, _) = frames(&mut full, &pack, view, 1);
    let total = full.residency().total_bytes;
    drop(full);
    // A quarter of the pack a frame: the first frames draw part of it (and the shadow maps and the
    // bounce light are drawn from that part), the later ones the rest.
    let gpu = common::gpu().unwrap();
    let settings = RenderSettings {
        upload_bytes_per_frame: total / 4,
        ..settings(Some(total))
    };
    let mut budgeted = Renderer::new(gpu, &pack, settings, headless::OUTPUT_FORMAT, SIZE).unwrap();
    let (mut frame, mut residency) = frames(&mut budgeted, &pack, view, 1);
    let mut count = 1;
    while residency[0].resident_bytes < total && count < 12 {
        (frame, residency) = frames(&mut budgeted, &pack, view, 1);
        count += 1;
    }
    assert_eq!(
        residency[0].resident_bytes, total,
        "not all resident after {count} frames"
    );
    assert!(
        count > 2,
        "the pack arrived in {count} frames, not spread over several"
    );
    let differences: Vec<u8> = reference
        .rgba8
        .iter()
        .zip(&frame.rgba8)
        .map(|(a, b)| a.abs_diff(*b))
        .collect();
    let max = differences.iter().copied().max().unwrap();
    let mean = differences.iter().map(|&d| f64::from(d)).sum::<f64>() / differences.len() as f64;
    eprintln!(
        "budget {total} bytes, {} a frame: all resident after {count} frames; largest difference {max}, mean {mean:.4} (8-bit sRGB)",
        total / 4
    );
    assert!(
        max <= 2 && mean < 0.05,
        "the streamed frame differs from the frame without a budget: largest {max}, mean {mean}"
    );
}
