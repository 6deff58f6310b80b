//! Bind group layouts and pipelines shared by every renderer of one device: a second renderer (a
//! test's next view, the viewer remaking a pass when a switch flips) gets the pipelines the first one
//! made instead of compiling them again. On a CPU rasteriser that compile is most of a new
//! renderer's first frame (lavapipe compiles each draw's shader variants once per pipeline object).
//!
//! A pipeline is found again by everything that defines it: its program's source (a hash of the
//! composed text), entry points, vertex buffers, targets, primitive and depth state, and its bind
//! group layouts, which are themselves shared by their entries, so equal layouts are one object. A
//! pipeline whose layouts did not come from here is made afresh each time.
//!
//! The store of a device lives as long as its [`crate::Gpu`]: the `Gpu` registers its device when
//! made and forgets it when dropped. The functions take the `wgpu::Device` alone, as the passes do,
//! and find the store by it; wgpu compares devices by their id within their instance, so two live
//! devices of two instances may compare equal. While that is so, neither shares anything (and what
//! was shared is dropped, so neither can get the other's pipelines afterwards); a device no `Gpu`
//! registered shares nothing either.

use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex, MutexGuard};

#[derive(Default)]
struct Store {
    /// Layouts by their label and entries (`Debug` of the descriptor's parts).
    layouts: Vec<(String, wgpu::BindGroupLayout)>,
    render: HashMap<String, wgpu::RenderPipeline>,
    compute: HashMap<String, wgpu::ComputePipeline>,
}

struct Entry {
    device: wgpu::Device,
    /// Live `Gpu`s whose devices compare equal to `device`: more than one, and nothing is shared.
    holders: usize,
    store: Arc<Mutex<Store>>,
}

/// The registered devices.
static STORES: Mutex<Vec<Entry>> = Mutex::new(Vec::new());

fn lock<T>(mutex: &Mutex<T>) -> MutexGuard<'_, T> {
    mutex
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The store of `device`, when it is registered and no other live device compares equal to it.
fn store(device: &wgpu::Device) -> Option<Arc<Mutex<Store>>> {
    lock(&STORES)
        .iter()
        .find(|e| e.device == *device && e.holders == 1)
        .map(|e| e.store.clone())
}

/// A `Gpu` made with `device`.
pub(crate) fn register(device: &wgpu::Device) {
    let mut stores = lock(&STORES);
    match stores.iter_mut().find(|e| e.device == *device) {
        Some(entry) => {
            // Another instance's device with the same id: the store cannot tell them apart.
            entry.holders += 1;
            *lock(&entry.store) = Store::default();
        }
        None => stores.push(Entry {
            device: device.clone(),
            holders: 1,
            store: Arc::default(),
        }),
    }
}

/// The `Gpu` of `device` is going away: what it shared goes with it.
pub(crate) fn forget(device: &wgpu::Device) {
    let mut stores = lock(&STORES);
    if let Some(entry) = stores.iter_mut().find(|e| e.device == *device) {
        entry.holders -= 1;
        // The device left may be either of the equal ones: it starts afresh.
        *lock(&entry.store) = Store::default();
    }
    stores.retain(|e| e.holders > 0);
}

/// The layout of `descriptor` on `device`: the one made before for equal entries and label, else a
/// new one.
pub fn bind_group_layout(
    device: &wgpu::Device,
    descriptor: &wgpu::BindGroupLayoutDescriptor<'_>,
) -> wgpu::BindGroupLayout {
    let Some(store) = store(device) else {
        return device.create_bind_group_layout(descriptor);
    };
    let key = format!("{:?} {:?}", descriptor.label, descriptor.entries);
    let mut store = lock(&store);
    if let Some((_, layout)) = store.layouts.iter().find(|(k, _)| *k == key) {
        return layout.clone();
    }
    let layout = device.create_bind_group_layout(descriptor);
    store.layouts.push((key, layout.clone()));
    layout
}

/// What names `layouts` in a pipeline's key: their indices in the store, or `None` when one was not
/// made by [`bind_group_layout`].
fn layouts_key(store: &Store, layouts: &[&wgpu::BindGroupLayout]) -> Option<String> {
    let indices: Option<Vec<usize>> = layouts
        .iter()
        .map(|layout| store.layouts.iter().position(|(_, l)| l == *layout))
        .collect();
    indices.map(|i| format!("{i:?}"))
}

/// A hash of a program's composed source.
pub fn source_hash(source: &str) -> u64 {
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    source.hash(&mut hasher);
    hasher.finish()
}

/// The pipeline `key` names over `layouts` (everything else that defines it is in `key`) from the
/// store's `pipelines`, made by `make` when it has none.
fn shared<P: Clone>(
    device: &wgpu::Device,
    key: &str,
    layouts: &[&wgpu::BindGroupLayout],
    pipelines: fn(&mut Store) -> &mut HashMap<String, P>,
    make: impl FnOnce() -> P,
) -> P {
    let Some(store) = store(device) else {
        return make();
    };
    let full = match layouts_key(&lock(&store), layouts) {
        Some(layouts) => format!("{key} layouts {layouts}"),
        None => return make(),
    };
    if let Some(pipeline) = pipelines(&mut lock(&store)).get(&full) {
        return pipeline.clone();
    }
    // Made outside the lock: compiling takes long, and other threads may share other pipelines.
    let pipeline = make();
    pipelines(&mut lock(&store)).insert(full, pipeline.clone());
    pipeline
}

/// The render pipeline `key` names over `layouts`, made by `make` when none is shared yet.
pub fn render_pipeline(
    device: &wgpu::Device,
    key: &str,
    layouts: &[&wgpu::BindGroupLayout],
    make: impl FnOnce() -> wgpu::RenderPipeline,
) -> wgpu::RenderPipeline {
    shared(device, key, layouts, |s| &mut s.render, make)
}

/// The compute pipeline `key` names over `layouts`, made by `make` when none is shared yet.
pub fn compute_pipeline(
    device: &wgpu::Device,
    key: &str,
    layouts: &[&wgpu::BindGroupLayout],
    make: impl FnOnce() -> wgpu::ComputePipeline,
) -> wgpu::ComputePipeline {
    shared(device, key, layouts, |s| &mut s.compute, make)
}

/// How many bind group layouts and pipelines `device` shares.
pub fn counts(device: &wgpu::Device) -> (usize, usize) {
    match store(device) {
        Some(store) => {
            let store = lock(&store);
            (
                store.layouts.len(),
                store.render.len() + store.compute.len(),
            )
        }
        None => (0, 0),
    }
}
