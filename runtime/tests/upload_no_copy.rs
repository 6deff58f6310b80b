//! Upload copies nothing on the CPU: every vertex, index and BC byte goes from the pack's mapping
//! straight to the GPU queue, so the bytes uploaded equal the blob bytes and no heap allocation as large
//! as a blob is made while the renderer loads. A counting global allocator (this test binary's own)
//! records the largest allocation; the GPU driver's staging memory is not heap memory of this process's
//! Rust allocator and is the upload itself.

#[path = "render/common.rs"]
mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

struct Counting;

static TRACKING: AtomicBool = AtomicBool::new(false);
static LARGEST: AtomicUsize = AtomicUsize::new(0);

fn record(size: usize) {
    if TRACKING.load(Ordering::Relaxed) {
        LARGEST.fetch_max(size, Ordering::Relaxed);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        record(layout.size());
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        record(layout.size());
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        record(new_size);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Loads `pack` into a renderer with the allocator watching; the largest heap allocation made.
fn load_watched(
    gpu: &runtime::Gpu,
    pack: &runtime::Pack<memmap2::Mmap>,
) -> (runtime::scene::UploadStats, u64) {
    LARGEST.store(0, Ordering::SeqCst);
    TRACKING.store(true, Ordering::SeqCst);
    let renderer = runtime::Renderer::new(
        gpu,
        pack,
        runtime::RenderSettings::default(),
        runtime::headless::OUTPUT_FORMAT,
        (64, 64),
    )
    .unwrap();
    TRACKING.store(false, Ordering::SeqCst);
    (
        renderer.upload_stats(),
        LARGEST.load(Ordering::SeqCst) as u64,
    )
}

/// A pack with large blobs: a mesh of 2^17 vertices (6 MiB) and as many triangles (1.5 MiB of indices),
/// and a 2048x2048 BC4 texture (2 MiB at level 0). Their contents are placeholders: only their sizes
/// matter here. The smallest blob stays well above the bookkeeping loading makes: naga's arena for the
/// deferred lighting shader alone reached 160 KiB once it held the IBL and occlusion terms.
fn large_pack(dir: &std::path::Path) -> runtime::Pack<memmap2::Mmap> {
    use formats::pack::{self, IndexFormat, Manifest, MipLevel, PackWriter, TextureFormat, Vertex};
    let path = dir.join("large.pack");
    let mut writer = PackWriter::create(&path).unwrap();
    let vertices = vec![Vertex::default(); 1 << 17];
    let indices: Vec<u32> = (0..3 << 17).map(|i| i % (1 << 17)).collect();
    let vertex_blob = writer.add_blob(bytemuck::cast_slice(&vertices)).unwrap();
    let index_blob = writer.add_blob(bytemuck::cast_slice(&indices)).unwrap();
    let mut mips = Vec::new();
    let (mut size, mut offset) = (2048u32, 0u64);
    loop {
        let length = u64::from(size.div_ceil(4)).pow(2) * 8;
        mips.push(MipLevel { offset, length });
        offset += length;
        if size == 1 {
            break;
        }
        size /= 2;
    }
    let texture_blob = writer.add_blob(&vec![0u8; offset as usize]).unwrap();
    let mut manifest = Manifest {
        generator: "upload test".into(),
        ..Manifest::default()
    };
    manifest.meshes.push(pack::Mesh {
        name: "large".into(),
        vertex_blob,
        index_blob,
        index_format: IndexFormat::U32,
        submeshes: vec![pack::SubMesh {
            base_vertex: 0,
            vertex_count: vertices.len() as u32,
            first_index: 0,
            index_count: indices.len() as u32,
            aabb_min: [0.0; 3],
            aabb_max: [0.0; 3],
        }],
        aabb_min: [0.0; 3],
        aabb_max: [0.0; 3],
    });
    manifest.textures.push(pack::Texture {
        name: "large".into(),
        format: TextureFormat::Bc4RUnorm,
        width: 2048,
        height: 2048,
        has_alpha: false,
        blob: texture_blob,
        mips,
    });
    manifest.materials.push(pack::Material {
        name: "large".into(),
        occlusion: Some(pack::TextureChannel {
            texture: 0,
            channel: 0,
        }),
        ..pack::Material::default()
    });
    manifest.objects.push(pack::Object {
        name: "large".into(),
        world_from_object: glam::Mat4::IDENTITY.to_cols_array(),
        mesh: Some(pack::MeshInstance {
            mesh: 0,
            materials: vec![0],
        }),
        lights: Vec::new(),
        deferred: true,
    });
    writer.finish(manifest).unwrap();
    runtime::Pack::open(&path).unwrap()
}

fn blob_bytes(pack: &runtime::Pack<memmap2::Mmap>) -> (Vec<u64>, Vec<u64>) {
    let m = pack.manifest();
    let blob_len = |b: u32| m.blobs[b as usize].length;
    let meshes = m
        .meshes
        .iter()
        .flat_map(|mesh| [blob_len(mesh.vertex_blob), blob_len(mesh.index_blob)])
        .collect();
    let textures = m.textures.iter().map(|t| blob_len(t.blob)).collect();
    (meshes, textures)
}

/// Every byte of every blob is uploaded once (the demo pack and a pack of large blobs), and loading
/// allocates only bookkeeping (naga's arenas, the GPU allocator's block lists): the largest heap
/// allocation stays far below the large pack's blobs, so no blob is copied through the heap. One test,
/// so nothing else runs while the allocator watches.
#[test]
fn upload_sends_the_blob_bytes_without_a_heap_copy() {
    let Some(gpu) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let mut largest_allocations = Vec::new();
    let mut smallest_large_blob = 0;
    for (name, pack) in [
        ("demo", common::demo_pack()),
        ("large", large_pack(dir.path())),
    ] {
        let (meshes, textures) = blob_bytes(&pack);
        let (uploaded, largest) = load_watched(gpu, &pack);
        assert_eq!(
            uploaded.mesh_bytes,
            meshes.iter().sum::<u64>(),
            "{name}: mesh bytes uploaded differ from the mesh blobs"
        );
        assert_eq!(
            uploaded.texture_bytes,
            textures.iter().sum::<u64>(),
            "{name}: texture bytes uploaded differ from the texture blobs"
        );
        largest_allocations.push(format!(
            "{name} pack {largest} bytes (blobs {} bytes)",
            uploaded.mesh_bytes + uploaded.texture_bytes
        ));
        smallest_large_blob = meshes.iter().chain(&textures).copied().min().unwrap();
        if name == "large" {
            assert!(
                largest * 4 < smallest_large_blob,
                "loading the large pack allocated {largest} bytes at once: a blob ({smallest_large_blob} bytes or more) may be copied"
            );
        }
    }
    eprintln!(
        "largest heap allocation while loading: {}; the large pack's smallest blob {smallest_large_blob} bytes",
        largest_allocations.join(", ")
    );
}
