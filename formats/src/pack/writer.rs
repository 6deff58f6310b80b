//! The pack writer: streams blobs into a temporary file beside the target, then writes the manifest and
//! the header and renames the file into place. A failed or killed bake leaves the previous pack as it was.

use std::io::{Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use super::{BLOB_ALIGN, Blob, FORMAT_VERSION, HEADER_SIZE, Header, MAGIC, Manifest, short_hash};

#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    #[error("{}: {error}", path.display())]
    Io {
        path: PathBuf,
        error: std::io::Error,
    },
    #[error("{}: manifest does not encode: {message}", path.display())]
    Encode { path: PathBuf, message: String },
}

pub struct PackWriter {
    path: PathBuf,
    file: std::io::BufWriter<tempfile::NamedTempFile>,
    position: u64,
    blobs: Vec<Blob>,
}

impl PackWriter {
    /// Starts a pack that will replace `path` when [`PackWriter::finish`] succeeds.
    pub fn create(path: &Path) -> Result<Self, WriteError> {
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let temp = tempfile::Builder::new()
            .prefix(&format!(".{name}."))
            .suffix(".partial")
            .tempfile_in(dir)
            .map_err(|error| WriteError::Io {
                path: dir.to_owned(),
                error,
            })?;
        let mut writer = PackWriter {
            path: path.to_owned(),
            file: std::io::BufWriter::new(temp),
            position: 0,
            blobs: Vec::new(),
        };
        writer.write(&[0u8; HEADER_SIZE])?;
        Ok(writer)
    }

    fn io(&self, error: std::io::Error) -> WriteError {
        WriteError::Io {
            path: self.path.clone(),
            error,
        }
    }

    fn write(&mut self, bytes: &[u8]) -> Result<(), WriteError> {
        self.file.write_all(bytes).map_err(|e| self.io(e))?;
        self.position += bytes.len() as u64;
        Ok(())
    }

    /// Appends a blob at the next `BLOB_ALIGN` boundary and returns its index.
    pub fn add_blob(&mut self, bytes: &[u8]) -> Result<u32, WriteError> {
        let offset = self.position.next_multiple_of(BLOB_ALIGN);
        let padding = vec![0u8; (offset - self.position) as usize];
        self.write(&padding)?;
        self.write(bytes)?;
        self.blobs.push(Blob {
            offset,
            length: bytes.len() as u64,
            hash: *blake3::hash(bytes).as_bytes(),
        });
        Ok(self.blobs.len() as u32 - 1)
    }

    /// Writes the manifest (with the blob table filled in) and the header, flushes to disk and renames
    /// the file over the target. Returns the pack's size in bytes.
    pub fn finish(mut self, mut manifest: Manifest) -> Result<u64, WriteError> {
        manifest.blobs = std::mem::take(&mut self.blobs);
        let encoded = rmp_serde::to_vec_named(&manifest).map_err(|e| WriteError::Encode {
            path: self.path.clone(),
            message: e.to_string(),
        })?;
        let manifest_offset = self.position;
        self.write(&encoded)?;
        let header = Header {
            magic: MAGIC,
            version: FORMAT_VERSION,
            header_size: HEADER_SIZE as u32,
            manifest_offset,
            manifest_len: encoded.len() as u64,
            total_len: self.position,
            manifest_hash: short_hash(&encoded),
            reserved: [0; 8],
        };
        let total = self.position;
        let path = self.path.clone();
        let io = |error| WriteError::Io {
            path: path.clone(),
            error,
        };
        let mut temp = self.file.into_inner().map_err(|e| io(e.into_error()))?;
        temp.seek(SeekFrom::Start(0)).map_err(io)?;
        temp.write_all(bytemuck::bytes_of(&header)).map_err(io)?;
        temp.as_file().sync_all().map_err(io)?;
        temp.persist(&path).map_err(|e| io(e.error))?;
        Ok(total)
    }
}
