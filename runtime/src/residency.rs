//! On-demand uploads under a GPU memory budget (`RenderSettings::gpu_budget`): what of the pack's
//! textures and meshes is on the GPU follows the view, so a pack larger than the GPU's memory renders.
//!
//! The budget covers the pack's content alone: the scene's BC textures (every mip level held) and its
//! vertex and index buffers. Render targets, shadow maps, LUTs and the terrain's, sky's, ocean's and
//! clouds' own data are not counted. Without a budget everything drawn is uploaded at start
//! ([`crate::scene::GpuScene::upload`]) and nothing here runs.
//!
//! Each frame ([`Streaming::prepare`], called by [`crate::Renderer::stream`] before the frame):
//! 1. **Needs.** Every draw's world bounds ([`GpuScene::world_bounds`]) give its distance `d` to the
//!    camera (0 inside, at least the near plane) and its size `s` (the box's longest side); taking the
//!    box as covering its textures once, it spans `s / d * f` pixels, `f = height / (2 tan(fov_y / 2))`.
//!    A draw is wanted when its box is in the view frustum, or when it casts shadows and lies within the
//!    shadow cascades' `max_distance` of the camera (it may shadow what is seen; one sphere for every
//!    light, kept simple). A texture takes the largest size of its users in view (`seen_px`) and of all
//!    its users (`any_px`); the terrain's material textures count as one user the screen's height across.
//! 2. **Selection** ([`select`], pure, unit-tested), greedily in this order while the budget allows:
//!    - every drawn texture's tail: its levels of at most [`TAIL_MAX_SIDE`] texels on a side (with the
//!      seen ones first; when even the tails do not fit, fewer textures get one, and a material then
//!      ignores that texture, as if it had none: its factor alone);
//!    - the wanted meshes, nearest first (meshes take budget before texture detail; a mesh that does not
//!      fit is not drawn by any pass, [`crate::gbuffer::draw_meshes`] skips it);
//!    - texture detail, one level at a time, the most magnified texture first (pixels per texel of its
//!      finest resident level), up to the finest level worth having: the coarsest whose side still
//!      holds `seen_px` texels;
//!    - what budget is left: the meshes not wanted (nearest first), then finer levels by `any_px` down
//!      to level 0, so a budget that holds the pack ends with everything resident (the estimate ignores
//!      UV tiling and grazing angles, which want finer levels than it says).
//! 3. **Changes**, evictions first: a mesh not selected is dropped; a texture whose selected range
//!    differs is created again with the new size and mip count, its levels written straight from the
//!    pack's mapping ([`crate::scene::GpuScene::set_texture_levels`]), and the material bind groups using
//!    it are rebuilt. Resident bytes never pass the budget: a growth happens only when it fits what is
//!    resident now. At most `RenderSettings::upload_bytes_per_frame` are written a frame (by default
//!    [`UPLOAD_BYTES_PER_FRAME`], 16 MiB; the first change of a frame goes through even when larger, so
//!    no item waits for ever); the rest follows in later frames.
//!
//! A range may start only at a level whose size is a multiple of the 4x4 block (wgpu's rule for BC
//! textures), or at level 0.
//!
//! Limits: no hysteresis (an object on the edge of what fits can swap in and out as the camera moves);
//! a texture that grows is written whole again, coarser levels included, instead of copied on the GPU;
//! the shadow maps and the bounce light are drawn again whenever anything changed.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use formats::pack::{self, Pack};
use glam::DVec3;

use crate::camera::Camera;
use crate::scene::{Draw, GpuScene, UploadStats};

/// Texels on the longer side of the finest level of a texture's tail, which stays resident whatever
/// the view (a BC7 tail of 32x32 and its mips is 1392 bytes).
pub const TAIL_MAX_SIDE: u32 = 32;

/// The default of `RenderSettings::upload_bytes_per_frame`, the bytes the streaming writes to the GPU
/// per frame at most (one change may pass it): 16 MiB, a couple of milliseconds of copying into
/// wgpu's staging memory, so a frame does not hitch.
pub const UPLOAD_BYTES_PER_FRAME: u64 = 16 << 20;

/// What the pack holds on the GPU, for tests and the stats overlay ([`crate::Renderer::residency`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Residency {
    /// Bytes allowed (`RenderSettings::gpu_budget`); `None`: everything drawn is uploaded at start.
    pub budget: Option<u64>,
    /// Bytes of the pack's textures (resident levels) and meshes on the GPU now.
    pub resident_bytes: u64,
    /// Bytes of every drawn texture (all levels) and every mesh: what no budget uploads.
    pub total_bytes: u64,
    /// Drawn textures with some levels resident, and with all of them.
    pub resident_textures: usize,
    pub full_textures: usize,
    /// Drawn textures.
    pub textures: usize,
    pub resident_meshes: usize,
    pub meshes: usize,
    /// Bytes the last [`Streaming::prepare`] wrote.
    pub frame_upload_bytes: u64,
}

impl std::fmt::Display for Residency {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mib = |b: u64| b as f64 / (1024.0 * 1024.0);
        write!(
            f,
            "resident {:.2} / {:.2} MiB",
            mib(self.resident_bytes),
            mib(self.total_bytes)
        )?;
        match self.budget {
            Some(budget) => write!(f, " (budget {:.2} MiB)", mib(budget))?,
            None => write!(f, " (no budget)")?,
        }
        write!(
            f,
            "; textures {} / {} ({} full), meshes {} / {}",
            self.resident_textures,
            self.textures,
            self.full_textures,
            self.resident_meshes,
            self.meshes
        )
    }
}

impl Residency {
    /// What `scene` holds as uploaded without a budget (everything, so resident equals total).
    pub fn uploaded(scene: &GpuScene) -> Self {
        let bytes = scene.stats.mesh_bytes + scene.stats.texture_bytes;
        let textures = scene.textures.iter().flatten().count();
        let meshes = scene.meshes.iter().filter(|m| m.buffers.is_some()).count();
        Residency {
            budget: None,
            resident_bytes: bytes,
            total_bytes: bytes,
            resident_textures: textures,
            full_textures: textures,
            textures,
            resident_meshes: meshes,
            meshes,
            frame_upload_bytes: 0,
        }
    }
}

/// One texture's levels and how much the view needs it (an input of [`select`]).
#[derive(Clone, Debug, PartialEq)]
pub struct TextureNeed {
    /// Bytes of each mip level, level 0 first.
    pub level_bytes: Vec<u64>,
    /// The levels a resident range may start at, finest first, ending with `tail`.
    pub starts: Vec<u32>,
    /// Texels on the longer side of level 0.
    pub side: u32,
    /// Pixels across its largest user in view (0 when none is in view).
    pub seen_px: f64,
    /// Pixels across its largest user, in view or not (0 when nothing draws it).
    pub any_px: f64,
}

impl TextureNeed {
    /// The need of `texture`, with the pixel sizes given.
    pub fn of(texture: &pack::Texture, seen_px: f64, any_px: f64) -> Self {
        let levels = texture.mips.len().max(1) as u32;
        let size = |level: u32| {
            (
                (texture.width >> level).max(1),
                (texture.height >> level).max(1),
            )
        };
        // wgpu creates a BC texture only with whole blocks at its level 0.
        let startable = |level: u32| {
            let (w, h) = size(level);
            level == 0 || (w % 4 == 0 && h % 4 == 0)
        };
        let mut starts: Vec<u32> = (0..levels).filter(|&l| startable(l)).collect();
        // The tail: the finest start of at most TAIL_MAX_SIDE texels a side, else the coarsest start.
        let tail = starts
            .iter()
            .copied()
            .find(|&l| size(l).0.max(size(l).1) <= TAIL_MAX_SIDE)
            .unwrap_or(*starts.last().unwrap_or(&0));
        starts.retain(|&l| l <= tail);
        TextureNeed {
            level_bytes: texture.mips.iter().map(|m| m.length).collect(),
            starts,
            side: texture.width.max(texture.height).max(1),
            seen_px: finite_px(seen_px),
            any_px: finite_px(any_px),
        }
    }

    fn tail(&self) -> u32 {
        self.starts.last().copied().unwrap_or(0)
    }

    /// Bytes of levels `first..` (the range resident when it starts at `first`).
    pub fn bytes_from(&self, first: u32) -> u64 {
        self.level_bytes.iter().skip(first as usize).sum()
    }

    /// The next finer start than `first`, if any.
    fn finer(&self, first: u32) -> Option<u32> {
        self.starts.iter().rev().copied().find(|&l| l < first)
    }

    /// The coarsest start whose side still holds `px` texels (the finest level worth having for a
    /// user `px` pixels across); the tail when `px` is 0.
    pub fn wanted(&self, px: f64) -> u32 {
        if px <= 0.0 {
            return self.tail();
        }
        self.starts
            .iter()
            .rev()
            .copied()
            .find(|&l| f64::from((self.side >> l).max(1)) >= px)
            .unwrap_or(0)
    }

    /// Screen pixels per texel of level `first` for a user `px` across: how badly a finer level is
    /// missed.
    fn magnification(&self, px: f64, first: u32) -> f64 {
        px / f64::from((self.side >> first).max(1))
    }
}

/// Pixel sizes are clamped to a finite, non-negative range (NaN counts as unseen).
fn finite_px(px: f64) -> f64 {
    if px.is_nan() { 0.0 } else { px.clamp(0.0, 1e9) }
}

/// One mesh's size and how much the view needs it (an input of [`select`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshNeed {
    /// Vertex and index bytes.
    pub bytes: u64,
    /// Metres to its nearest wanted draw (in view or casting into it); `None`: not wanted.
    pub wanted: Option<f64>,
    /// Metres to its nearest draw; infinite when nothing draws it.
    pub distance: f64,
}

/// What [`select`] keeps resident.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Selection {
    /// Per texture need: the first resident level, `None` for none.
    pub textures: Vec<Option<u32>>,
    pub meshes: Vec<bool>,
    /// Bytes of all of it (at most the budget).
    pub bytes: u64,
}

/// A candidate step of the greedy detail loop: a texture and how much it wants its next level.
struct Step {
    key: f64,
    texture: usize,
}

impl PartialEq for Step {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Step {}
impl PartialOrd for Step {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Step {
    /// Larger key first; on a tie the lower index, so the selection is deterministic.
    fn cmp(&self, other: &Self) -> Ordering {
        self.key
            .total_cmp(&other.key)
            .then(other.texture.cmp(&self.texture))
    }
}

/// Adds `cost` to `bytes` when the sum stays within `budget`; whether it did.
fn take(bytes: &mut u64, cost: u64, budget: u64) -> bool {
    let fits = bytes.saturating_add(cost) <= budget;
    if fits {
        *bytes += cost;
    }
    fits
}

/// Textures `a` and `b` of `needs`, the larger in view first, then the larger anywhere, then by index.
fn larger_on_screen_first(needs: &[TextureNeed], a: usize, b: usize) -> Ordering {
    let (ta, tb) = (&needs[a], &needs[b]);
    tb.seen_px
        .total_cmp(&ta.seen_px)
        .then(tb.any_px.total_cmp(&ta.any_px))
        .then(a.cmp(&b))
}

/// What is resident under `budget` bytes for these needs (see the module's steps).
pub fn select(budget: u64, textures: &[TextureNeed], meshes: &[MeshNeed]) -> Selection {
    let mut out = Selection {
        textures: vec![None; textures.len()],
        meshes: vec![false; meshes.len()],
        bytes: 0,
    };

    // Tails, the textures seen first (largest in view), then the others by their largest user.
    let mut order: Vec<usize> = (0..textures.len()).collect();
    order.sort_by(|&a, &b| larger_on_screen_first(textures, a, b));
    for &t in &order {
        let tail = textures[t].tail();
        if take(&mut out.bytes, textures[t].bytes_from(tail), budget) {
            out.textures[t] = Some(tail);
        }
    }

    // Wanted meshes nearest first; detail up to what the view wants; then, with what is left, the
    // other meshes and the levels down to 0.
    let nearest = |key: fn(&MeshNeed) -> Option<f64>| {
        let mut order: Vec<(f64, usize)> = meshes
            .iter()
            .enumerate()
            .filter_map(|(i, m)| key(m).map(|d| (d, i)))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        order
    };
    for (_, m) in nearest(|m| m.wanted) {
        out.meshes[m] = take(&mut out.bytes, meshes[m].bytes, budget);
    }
    grow(&mut out, textures, budget, |t| t.seen_px, true);
    for (_, m) in nearest(|m| Some(m.distance)) {
        if !out.meshes[m] {
            out.meshes[m] = take(&mut out.bytes, meshes[m].bytes, budget);
        }
    }
    grow(&mut out, textures, budget, |t| t.any_px, false);
    out
}

/// Texture detail for [`select`], one level at a time to the most magnified texture (for users of
/// `px(texture)` pixels) while the budget allows: up to the wanted level, or to level 0.
fn grow(
    out: &mut Selection,
    textures: &[TextureNeed],
    budget: u64,
    px: fn(&TextureNeed) -> f64,
    up_to_wanted: bool,
) {
    let goal = |t: &TextureNeed| if up_to_wanted { t.wanted(px(t)) } else { 0 };
    let mut heap: BinaryHeap<Step> = (0..textures.len())
        .filter_map(|t| {
            let first = out.textures[t]?;
            (first > goal(&textures[t])).then(|| Step {
                key: textures[t].magnification(px(&textures[t]), first),
                texture: t,
            })
        })
        .collect();
    while let Some(Step { texture: t, .. }) = heap.pop() {
        let need = &textures[t];
        let (Some(first), Some(finer)) =
            (out.textures[t], out.textures[t].and_then(|f| need.finer(f)))
        else {
            continue;
        };
        let cost = need.bytes_from(finer) - need.bytes_from(first);
        // A step that does not fit ends this texture's growth; smaller ones may still fit.
        if !take(&mut out.bytes, cost, budget) {
            continue;
        }
        out.textures[t] = Some(finer);
        if finer > goal(need) {
            heap.push(Step {
                key: need.magnification(px(need), finer),
                texture: t,
            });
        }
    }
}

/// The streaming state of a renderer with a budget: the draws using each texture, and what it last
/// selected.
pub struct Streaming {
    budget: u64,
    /// Bytes written per frame, at most (one change may pass it).
    upload_cap: u64,
    /// The pack's drawn textures, ascending (the needs' order).
    drawn: Vec<u32>,
    /// Per drawn texture: the draws (indices into `draws`) whose materials sample it, and whether the
    /// terrain's material does.
    users: Vec<(Vec<usize>, bool)>,
    /// Every deferred and forward draw, with whether it casts shadows (not blended).
    draws: Vec<(Draw, bool)>,
    /// Per drawn texture: every level's bytes and where ranges may start (the pixel sizes change per
    /// frame).
    needs: Vec<TextureNeed>,
    mesh_bytes: Vec<u64>,
    last: Residency,
}

/// How the camera sees this frame, for the needs.
pub struct View<'a> {
    pub camera: &'a Camera,
    /// Pixels, the render target's.
    pub size: (u32, u32),
    /// Metres from the camera within which a casting draw is wanted when out of view; `None` when no
    /// light casts.
    pub shadow_reach: Option<f64>,
}

impl Streaming {
    /// Streaming of `scene` (uploaded with a budget: nothing resident yet) under `budget` bytes,
    /// writing at most `upload_cap` bytes a frame.
    pub fn new<B: AsRef<[u8]>>(
        pack: &Pack<B>,
        scene: &GpuScene,
        budget: u64,
        upload_cap: u64,
    ) -> Self {
        let m = pack.manifest();
        let drawn: Vec<u32> = crate::stats::drawn_textures(m).into_iter().collect();
        let draws: Vec<(Draw, bool)> = scene
            .deferred_draws
            .iter()
            .chain(&scene.forward_draws)
            .map(|d| {
                let casts = scene.alpha_modes[d.material as usize] != pack::AlphaMode::Blend;
                (*d, casts)
            })
            .collect();
        let terrain_material = m.terrain.as_ref().map(|t| t.material);
        let users = drawn
            .iter()
            .map(|&t| {
                let uses = |material: u32| {
                    crate::scene::material_textures(&m.materials[material as usize])
                        .contains(&Some(t))
                };
                let by_draws = (0..draws.len())
                    .filter(|&k| uses(draws[k].0.material))
                    .collect();
                (by_draws, terrain_material.is_some_and(uses))
            })
            .collect();
        let needs = drawn
            .iter()
            .map(|&t| TextureNeed::of(&m.textures[t as usize], 0.0, 0.0))
            .collect();
        let blob_len = |b: u32| m.blobs[b as usize].length;
        let mesh_bytes: Vec<u64> = m
            .meshes
            .iter()
            .map(|mesh| blob_len(mesh.vertex_blob) + blob_len(mesh.index_blob))
            .collect();
        let mut streaming = Streaming {
            budget,
            upload_cap,
            drawn,
            users,
            draws,
            needs,
            mesh_bytes,
            last: Residency::default(),
        };
        streaming.last = streaming.measure(scene, 0);
        streaming
    }

    /// What is resident now.
    pub fn residency(&self) -> Residency {
        self.last
    }

    fn measure(&self, scene: &GpuScene, frame_upload_bytes: u64) -> Residency {
        let mut out = Residency {
            budget: Some(self.budget),
            textures: self.drawn.len(),
            meshes: self.mesh_bytes.len(),
            frame_upload_bytes,
            total_bytes: self.mesh_bytes.iter().sum::<u64>()
                + self.needs.iter().map(|n| n.bytes_from(0)).sum::<u64>(),
            ..Residency::default()
        };
        for (need, &t) in self.needs.iter().zip(&self.drawn) {
            if let Some(first) = scene.texture_levels[t as usize] {
                out.resident_bytes += need.bytes_from(first);
                out.resident_textures += 1;
                out.full_textures += usize::from(first == 0);
            }
        }
        for (mesh, &bytes) in scene.meshes.iter().zip(&self.mesh_bytes) {
            if mesh.buffers.is_some() {
                out.resident_bytes += bytes;
                out.resident_meshes += 1;
            }
        }
        out
    }

    /// The needs of this frame's `view`.
    fn needs(&self, scene: &GpuScene, view: &View<'_>) -> (Vec<TextureNeed>, Vec<MeshNeed>) {
        let camera = view.camera;
        let (width, height) = (view.size.0.max(1), view.size.1.max(1));
        let clip_from_world = camera
            .clip_from_world(width as f32 / height as f32)
            .as_dmat4();
        let half_fov = (f64::from(camera.fov_y).to_radians() * 0.5).clamp(1e-4, 1.5);
        let focal_px = f64::from(height) / (2.0 * half_fov.tan());
        let near = f64::from(camera.near).max(1e-3);
        // Per draw: in view, wanted, metres away, pixels across.
        let seen: Vec<(bool, bool, f64, f64)> = self
            .draws
            .iter()
            .map(|&(draw, casts)| {
                let caster = crate::shadows::pass::Caster::new(draw, scene);
                let visible = caster.visible(&clip_from_world, camera.position);
                let (lo, hi) = scene.world_bounds(&draw);
                let distance = box_distance(camera.position, lo, hi);
                let near_enough = casts && view.shadow_reach.is_some_and(|r| distance <= r);
                let size = (hi - lo).max_element();
                let px = finite_px(size / distance.max(near) * focal_px);
                (visible, visible || near_enough, distance, px)
            })
            .collect();
        let textures = self
            .needs
            .iter()
            .zip(&self.users)
            .map(|(need, (draws, terrain))| {
                let terrain_px = if *terrain { f64::from(height) } else { 0.0 };
                let (mut seen_px, mut any_px) = (terrain_px, terrain_px);
                for &k in draws {
                    let (visible, _, _, px) = seen[k];
                    any_px = any_px.max(px);
                    if visible {
                        seen_px = seen_px.max(px);
                    }
                }
                TextureNeed {
                    seen_px,
                    any_px,
                    ..need.clone()
                }
            })
            .collect();
        let mut meshes: Vec<MeshNeed> = self
            .mesh_bytes
            .iter()
            .map(|&bytes| MeshNeed {
                bytes,
                wanted: None,
                distance: f64::INFINITY,
            })
            .collect();
        for (&(draw, _), &(_, wanted, distance, _)) in self.draws.iter().zip(&seen) {
            let mesh = &mut meshes[draw.mesh as usize];
            mesh.distance = mesh.distance.min(distance);
            if wanted {
                mesh.wanted = Some(mesh.wanted.map_or(distance, |d: f64| d.min(distance)));
            }
        }
        (textures, meshes)
    }

    /// Selects what `view` needs under the budget and moves toward it: evictions, then uploads from
    /// `pack`'s mapping (at most the upload cap), then the bind groups of the materials
    /// whose textures changed. Returns whether anything changed.
    pub fn prepare<B: AsRef<[u8]>>(
        &mut self,
        gpu: &crate::Gpu,
        pack: &Pack<B>,
        scene: &mut GpuScene,
        view: &View<'_>,
    ) -> Result<bool, pack::PackError> {
        let m = pack.manifest();
        let (texture_needs, mesh_needs) = self.needs(scene, view);
        let selection = select(self.budget, &texture_needs, &mesh_needs);
        let mut resident = self.measure(scene, 0).resident_bytes;
        let mut written = UploadStats::default();
        let mut changed_textures = Vec::new();
        let mut changed = false;

        // Evictions: meshes and texture ranges beyond the selection (shrinking writes the smaller
        // range; dropping writes nothing).
        for (i, &keep) in selection.meshes.iter().enumerate() {
            if !keep && scene.meshes[i].buffers.is_some() {
                scene.meshes[i].buffers = None;
                resident -= self.mesh_bytes[i];
                changed = true;
            }
        }
        // Checked before each write, so the first of a frame goes through however large it is.
        let cap = self.upload_cap;
        let within_cap = |written: &UploadStats| written.mesh_bytes + written.texture_bytes < cap;
        for (k, (&t, &target)) in self.drawn.iter().zip(&selection.textures).enumerate() {
            let current = scene.texture_levels[t as usize];
            let shrinks = match (current, target) {
                (Some(_), None) => true,
                (Some(c), Some(s)) => s > c,
                (None, _) => false,
            };
            if !shrinks || (target.is_some() && !within_cap(&written)) {
                continue;
            }
            let need = &self.needs[k];
            let bytes = |first: Option<u32>| first.map_or(0, |f| need.bytes_from(f));
            scene.set_texture_levels(gpu, pack, t, target, &mut written)?;
            resident = resident - bytes(current) + bytes(target);
            changed_textures.push(t);
            changed = true;
        }

        // Uploads, in the selection's order of importance: meshes nearest first, then textures by
        // their largest user in view, then by their largest user.
        let mut meshes: Vec<usize> = (0..mesh_needs.len())
            .filter(|&i| selection.meshes[i] && scene.meshes[i].buffers.is_none())
            .collect();
        meshes.sort_by(|&a, &b| {
            let key = |i: usize| mesh_needs[i].wanted.unwrap_or(f64::INFINITY);
            key(a)
                .total_cmp(&key(b))
                .then(mesh_needs[a].distance.total_cmp(&mesh_needs[b].distance))
                .then(a.cmp(&b))
        });
        for i in meshes {
            let bytes = self.mesh_bytes[i];
            if resident + bytes > self.budget || !within_cap(&written) {
                continue;
            }
            scene.upload_mesh(gpu, pack, i, &mut written)?;
            resident += bytes;
            changed = true;
        }
        let mut grows: Vec<usize> = (0..self.drawn.len())
            .filter(|&k| {
                let current = scene.texture_levels[self.drawn[k] as usize];
                match (current, selection.textures[k]) {
                    (None, Some(_)) => true,
                    (Some(c), Some(s)) => s < c,
                    _ => false,
                }
            })
            .collect();
        grows.sort_by(|&a, &b| larger_on_screen_first(&texture_needs, a, b));
        for k in grows {
            let t = self.drawn[k];
            let need = &self.needs[k];
            let current = scene.texture_levels[t as usize].map_or(0, |f| need.bytes_from(f));
            let target = selection.textures[k].map_or(0, |f| need.bytes_from(f));
            if resident - current + target > self.budget || !within_cap(&written) {
                continue;
            }
            scene.set_texture_levels(gpu, pack, t, selection.textures[k], &mut written)?;
            resident = resident - current + target;
            changed_textures.push(t);
            changed = true;
        }

        scene.rebuild_materials(gpu, m, &changed_textures);
        scene.stats.mesh_bytes += written.mesh_bytes;
        scene.stats.texture_bytes += written.texture_bytes;
        self.last = self.measure(scene, written.mesh_bytes + written.texture_bytes);
        debug_assert_eq!(self.last.resident_bytes, resident);
        Ok(changed)
    }
}

/// Metres from `p` to box `[lo, hi]` (0 inside; NaN bounds count as infinitely far).
fn box_distance(p: DVec3, lo: DVec3, hi: DVec3) -> f64 {
    if lo.is_nan() || hi.is_nan() {
        return f64::INFINITY;
    }
    let d = (lo - p).max(p - hi).max(DVec3::ZERO).length();
    if d.is_nan() { f64::INFINITY } else { d }
}

#[cfg(test)]
mod tests {
    use super::*;
    use formats::pack::{MipLevel, Texture, TextureFormat};

    /// A square BC7 texture of `side` texels with its full mip chain.
    fn texture(side: u32) -> Texture {
        let mut mips = Vec::new();
        let mut offset = 0;
        for level in 0..=side.ilog2() {
            let s = (side >> level).max(1);
            let length = TextureFormat::Bc7RgbaUnorm.level_bytes(s, s);
            mips.push(MipLevel { offset, length });
            offset += length;
        }
        Texture {
            name: format!("t{side}"),
            format: TextureFormat::Bc7RgbaUnorm,
            width: side,
            height: side,
            has_alpha: false,
            blob: 0,
            mips,
        }
    }

    fn mesh(bytes: u64, wanted: Option<f64>, distance: f64) -> MeshNeed {
        MeshNeed {
            bytes,
            wanted,
            distance,
        }
    }

    #[test]
    fn tails_hold_levels_of_at_most_32_texels_and_start_on_whole_blocks() {
        let need = TextureNeed::of(&texture(256), 0.0, 0.0);
        assert_eq!(need.starts, [0, 1, 2, 3]);
        // 32x32, 16x16, 8x8, 4x4, 2x2, 1x1 of 16-byte blocks.
        assert_eq!(need.bytes_from(3), (64 + 16 + 4 + 1 + 1 + 1) * 16);
        // 1024x16: no level of 32 texels a side starts on whole blocks below 256x4.
        let mut thin = texture(1024);
        thin.height = 16;
        let thin = TextureNeed::of(&thin, 0.0, 0.0);
        assert_eq!(thin.starts, [0, 1, 2]);
        // A texture smaller than a tail is its own tail.
        assert_eq!(TextureNeed::of(&texture(16), 0.0, 0.0).starts, [0]);
    }

    #[test]
    fn the_wanted_level_holds_the_pixels_seen() {
        let need = TextureNeed::of(&texture(256), 0.0, 0.0);
        assert_eq!(need.wanted(0.0), 3);
        assert_eq!(need.wanted(20.0), 3);
        assert_eq!(need.wanted(100.0), 1);
        assert_eq!(need.wanted(128.0), 1);
        assert_eq!(need.wanted(129.0), 0);
        assert_eq!(need.wanted(1e9), 0);
    }

    #[test]
    fn a_budget_for_everything_selects_everything_and_none_selects_nothing() {
        let textures = [
            TextureNeed::of(&texture(256), 300.0, 300.0),
            TextureNeed::of(&texture(128), 0.0, 5.0),
        ];
        let meshes = [mesh(1000, Some(2.0), 2.0), mesh(500, None, 50.0)];
        let total = textures.iter().map(|t| t.bytes_from(0)).sum::<u64>() + 1500;
        for budget in [total, u64::MAX] {
            let all = select(budget, &textures, &meshes);
            assert_eq!(all.textures, [Some(0), Some(0)]);
            assert_eq!(all.meshes, [true, true]);
            assert_eq!(all.bytes, total);
        }
        let none = select(0, &textures, &meshes);
        assert_eq!(none.textures, [None, None]);
        assert_eq!(none.meshes, [false, false]);
        assert_eq!(none.bytes, 0);
    }

    #[test]
    fn tails_come_first_then_wanted_meshes_then_the_nearest_texture_detail() {
        let near = TextureNeed::of(&texture(256), 200.0, 200.0);
        let far = TextureNeed::of(&texture(256), 20.0, 20.0);
        let tails = near.bytes_from(3) + far.bytes_from(3);
        let meshes = [mesh(4000, Some(1.0), 1.0), mesh(4000, None, 30.0)];
        let textures = [near.clone(), far.clone()];

        // Tails and the wanted mesh, nothing more.
        let s = select(tails + 4000, &textures, &meshes);
        assert_eq!(s.textures, [Some(3), Some(3)]);
        assert_eq!(s.meshes, [true, false]);

        // Room for two more levels: both go to the near texture (the far one wants only its tail).
        let two = near.bytes_from(1) - near.bytes_from(3);
        let s = select(tails + 4000 + two, &textures, &meshes);
        assert_eq!(s.textures, [Some(1), Some(3)]);
        assert!(s.bytes <= tails + 4000 + two);

        // Half the tails: the seen-larger texture keeps its tail, the other has none.
        let s = select(near.bytes_from(3), &textures, &meshes);
        assert_eq!(s.textures, [Some(3), None]);
        assert_eq!(s.meshes, [false, false]);
    }

    #[test]
    fn detail_goes_one_level_at_a_time_to_the_most_magnified_texture() {
        // Two textures seen the same size, 512 and 256 texels a side, both with 32x32 tails: equally
        // magnified, so the first level goes to the lower index; then the other is the more magnified.
        let big = TextureNeed::of(&texture(512), 1000.0, 1000.0);
        let small = TextureNeed::of(&texture(256), 1000.0, 1000.0);
        let textures = [big.clone(), small.clone()];
        let tails = big.bytes_from(4) + small.bytes_from(3);
        let level_64 = TextureFormat::Bc7RgbaUnorm.level_bytes(64, 64);
        let s = select(tails + level_64, &textures, &[]);
        assert_eq!(s.textures, [Some(3), Some(3)]);
        let s = select(tails + 2 * level_64, &textures, &[]);
        assert_eq!(s.textures, [Some(3), Some(2)]);
    }

    #[test]
    fn a_mesh_that_does_not_fit_leaves_room_for_smaller_ones() {
        let meshes = [
            mesh(10_000, Some(1.0), 1.0),
            mesh(100, Some(5.0), 5.0),
            mesh(100, None, 3.0),
        ];
        let s = select(150, &[], &meshes);
        assert_eq!(s.meshes, [false, true, false]);
        let s = select(200, &[], &meshes);
        assert_eq!(s.meshes, [false, true, true]);
        assert_eq!(s.bytes, 200);
    }

    #[test]
    fn box_distance_is_zero_inside_and_never_nan() {
        let (lo, hi) = (DVec3::splat(-1.0), DVec3::splat(1.0));
        assert_eq!(box_distance(DVec3::ZERO, lo, hi), 0.0);
        assert_eq!(box_distance(DVec3::new(4.0, 0.0, 0.0), lo, hi), 3.0);
        let nan = DVec3::splat(f64::NAN);
        assert_eq!(box_distance(DVec3::ZERO, nan, nan), f64::INFINITY);
    }
}
