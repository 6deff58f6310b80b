//! Asset paths: the original project's raw strings resolved against the bake root, refusing anything that
//! leaves it (`..`, absolute paths elsewhere, symlinks out).

use std::path::{Component, Path, PathBuf};

/// The folder every input path must stay inside, canonicalised once.
#[derive(Clone, Debug)]
pub struct Root {
    dir: PathBuf,
}

impl Root {
    pub fn new(dir: &Path) -> Result<Self, String> {
        let dir = dir
            .canonicalize()
            .map_err(|e| format!("bake root {}: {e}", dir.display()))?;
        Ok(Root { dir })
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Resolves a path as written in a scene file (backslashes, `./`), relative to the root.
    pub fn resolve_raw(&self, raw: &str) -> Result<PathBuf, String> {
        self.resolve(&self.dir, &formats::scene::normalize_path(raw))
    }

    /// Resolves `relative` (with `/` separators, `..` allowed) against `base`, which lies inside the root.
    /// The result is lexically inside the root; if it exists, its real path (symlinks followed) is too.
    pub fn resolve(&self, base: &Path, relative: &str) -> Result<PathBuf, String> {
        let mut path = if Path::new(relative).is_absolute() {
            PathBuf::new()
        } else {
            base.to_path_buf()
        };
        for component in Path::new(relative).components() {
            match component {
                Component::ParentDir => {
                    path.pop();
                }
                Component::CurDir => {}
                other => path.push(other),
            }
        }
        let outside = || {
            format!(
                "path \"{relative}\" resolves outside the bake root {}",
                self.dir.display()
            )
        };
        if !path.starts_with(&self.dir) {
            return Err(outside());
        }
        if let Ok(real) = path.canonicalize()
            && !real.starts_with(&self.dir)
        {
            return Err(outside());
        }
        Ok(path)
    }

    /// The path relative to the root with `/` separators, for names in the pack and in messages.
    pub fn display(&self, path: &Path) -> String {
        let relative = path.strip_prefix(&self.dir).unwrap_or(path);
        relative
            .components()
            .map(|c| c.as_os_str().to_string_lossy())
            .collect::<Vec<_>>()
            .join("/")
    }
}

/// Decodes `%XX` escapes of a URI path (glTF URIs are RFC 3986 references).
pub fn percent_decode(uri: &str) -> String {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |b: u8| (b as char).to_digit(16);
        if bytes[i] == b'%'
            && i + 2 < bytes.len()
            && let (Some(h), Some(l)) = (hex(bytes[i + 1]), hex(bytes[i + 2]))
        {
            out.push((h * 16 + l) as u8);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_stay_inside_the_root() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("a/b")).unwrap();
        let root = Root::new(dir.path()).unwrap();
        let base = root.dir().join("a/b");
        assert_eq!(
            root.resolve(&base, "../c.png").unwrap(),
            root.dir().join("a/c.png")
        );
        assert_eq!(
            root.resolve_raw(".\\a\\b\\x.json").unwrap(),
            root.dir().join("a/b/x.json")
        );
        assert!(
            root.resolve(&base, "../../../etc/passwd")
                .unwrap_err()
                .contains("outside the bake root")
        );
        assert!(root.resolve(&base, "/etc/passwd").is_err());
        std::os::unix::fs::symlink("/etc", root.dir().join("a/link")).unwrap();
        assert!(
            root.resolve(&base, "../link/passwd").is_err(),
            "a symlink out of the root is refused"
        );
        assert_eq!(root.display(&root.dir().join("a/b/x.png")), "a/b/x.png");
    }

    #[test]
    fn percent_escapes_decode() {
        assert_eq!(percent_decode("My%20File.bin"), "My File.bin");
        assert_eq!(percent_decode("100%"), "100%");
        assert_eq!(percent_decode("%zz%4"), "%zz%4");
    }
}
