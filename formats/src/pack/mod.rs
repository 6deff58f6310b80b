//! The pack: one file per scene, written by `bake`, memory-mapped by the runtime.
//!
//! Layout (little-endian):
//! ```text
//! [0, 64)            Header (magic, version, manifest offset/length, total length, manifest hash)
//! [4096, ...)        blobs, each starting on a BLOB_ALIGN boundary: vertex data, index data, BC mip chains,
//!                    height tiles, noise volumes
//! [manifest_offset)  MessagePack manifest (named fields) describing everything and the blob table
//! ```
//! The manifest comes last so a writer can stream blobs and finish with the description. Blobs are
//! page-aligned so the runtime can hand slices of the mapping straight to the GPU upload calls and the OS
//! pages in only what is drawn.
//!
//! [`Pack::from_bytes`] checks the header, the manifest hash and every index, offset, length, count
//! and enum before returning; after that, every accessor is infallible or returns a typed error. Blob
//! contents (hashes, index values) are checked on request by [`Pack::verify_contents`], since
//! that reads the whole file.

mod manifest;
mod reader;
mod writer;

pub use manifest::*;
pub use reader::{CloudNoise, Pack, PackError};
pub use writer::{PackWriter, WriteError};

/// File magic: identifies a pack regardless of its extension.
pub const MAGIC: [u8; 8] = *b"SCNPACK\0";
/// Bumped on any change to the header, the manifest schema or a blob layout.
pub const FORMAT_VERSION: u32 = 5;
/// Alignment of every blob's start, in bytes (a page, so blobs map and page in independently).
pub const BLOB_ALIGN: u64 = 4096;
/// Size of the fixed header, in bytes.
pub const HEADER_SIZE: usize = 64;
/// Manifests larger than this are refused before they are decoded (a corrupt length must not allocate).
pub const MAX_MANIFEST_BYTES: u64 = 256 << 20;

/// The fixed header at offset 0.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Header {
    pub magic: [u8; 8],
    pub version: u32,
    /// Size of this header in bytes (lets a reader skip fields a later version appends).
    pub header_size: u32,
    /// Byte offset of the MessagePack manifest from the start of the file.
    pub manifest_offset: u64,
    /// Length of the manifest in bytes.
    pub manifest_len: u64,
    /// Length of the whole file in bytes; a truncated file fails here first.
    pub total_len: u64,
    /// First 16 bytes of the blake3 hash of the manifest bytes.
    pub manifest_hash: [u8; 16],
    pub reserved: [u8; 8],
}
const _: () = assert!(std::mem::size_of::<Header>() == HEADER_SIZE);

/// First 16 bytes of blake3, the hash used for the manifest check.
pub(crate) fn short_hash(bytes: &[u8]) -> [u8; 16] {
    let mut out = [0u8; 16];
    out.copy_from_slice(&blake3::hash(bytes).as_bytes()[..16]);
    out
}

/// One interleaved vertex, as stored in a mesh's vertex blob and read by the G-buffer vertex shader.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    /// Metres, object space.
    pub position: [f32; 3],
    /// Unit length, object space.
    pub normal: [f32; 3],
    /// xyz: unit tangent, object space; w: bitangent sign (+1 or -1), bitangent = w * cross(normal, tangent).
    pub tangent: [f32; 4],
    /// Texture coordinates, (0, 0) at the top-left of the image (glTF convention).
    pub uv: [f32; 2],
}
const _: () = assert!(std::mem::size_of::<Vertex>() == 48);

#[cfg(test)]
mod tests;
