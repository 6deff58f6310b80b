//! Asset paths: the original project's raw strings resolved against the bake root, refusing anything that
//! leaves it (`..`, absolute paths elsewhere, symlinks out).
//!
//! The original project was authored on Windows, whose file names ignore case, so its scenes may name
//! `Bed.FBX` for the file `bed.fbx`. The `*_any_case` resolvers take the path as written when it exists;
//! otherwise they walk down from the root one component at a time, each level taking the entry as written
//! or else the single entry equal to it ignoring case, and report the match as a warning. Two entries
//! equal ignoring case at one level (`a.png` and `A.png`, possible only off Windows) are an error: the
//! scene cannot say which it meant. The walk reads only folders whose real path is inside the root.

use std::ffi::OsStr;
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
        if !path.starts_with(&self.dir) {
            return Err(self.outside(relative));
        }
        if let Ok(real) = path.canonicalize()
            && !real.starts_with(&self.dir)
        {
            return Err(self.outside(relative));
        }
        Ok(path)
    }

    /// [`Root::resolve_raw`], then a case-insensitive match if the path as written does not exist (see the
    /// module docs). A match by case only adds a warning to `warnings`, once however often it recurs.
    /// With no match the path as written is returned, for the caller to report missing.
    pub fn resolve_raw_any_case(
        &self,
        raw: &str,
        warnings: &mut Vec<String>,
    ) -> Result<PathBuf, String> {
        self.resolve_any_case(&self.dir, &formats::scene::normalize_path(raw), warnings)
    }

    /// [`Root::resolve`], then a case-insensitive match as in [`Root::resolve_raw_any_case`].
    pub fn resolve_any_case(
        &self,
        base: &Path,
        relative: &str,
        warnings: &mut Vec<String>,
    ) -> Result<PathBuf, String> {
        let path = self.resolve(base, relative)?;
        let Some(found) = self.match_case(&path)? else {
            return Ok(path);
        };
        if found != path {
            let warning = format!(
                "\"{}\" matched \"{}\" by case only",
                self.display(&path),
                self.display(&found)
            );
            if !warnings.contains(&warning) {
                warnings.push(warning);
            }
        }
        Ok(found)
    }

    /// The existing entry `path` (inside the root) names, component by component: as written where that
    /// exists, else the one entry equal to it ignoring case. `None` where some level has no such entry.
    fn match_case(&self, path: &Path) -> Result<Option<PathBuf>, String> {
        if path.symlink_metadata().is_ok() {
            return Ok(Some(path.to_path_buf()));
        }
        let written = self.display(path);
        let rest = path
            .strip_prefix(&self.dir)
            .expect("resolve keeps paths inside the root");
        let mut found = self.dir.clone();
        for name in rest {
            let exact = found.join(name);
            if exact.symlink_metadata().is_ok() {
                found = exact;
                continue;
            }
            if self.leaves_root(&found) {
                return Err(self.outside(&written));
            }
            let mut candidates = entries_equal_ignoring_case(&found, name);
            match candidates.len() {
                0 => return Ok(None),
                1 => found = candidates.remove(0),
                _ => {
                    let names: Vec<String> = candidates
                        .iter()
                        .map(|c| format!("\"{}\"", self.display(c)))
                        .collect();
                    return Err(format!(
                        "path \"{written}\" matches several files by case only: {}",
                        names.join(", ")
                    ));
                }
            }
        }
        if self.leaves_root(&found) {
            return Err(self.outside(&written));
        }
        Ok(Some(found))
    }

    /// Whether the path's real location (symlinks followed) is known to be outside the root.
    fn leaves_root(&self, path: &Path) -> bool {
        path.canonicalize()
            .is_ok_and(|real| !real.starts_with(&self.dir))
    }

    fn outside(&self, written: &str) -> String {
        format!(
            "path \"{written}\" resolves outside the bake root {}",
            self.dir.display()
        )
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

/// The entries of `dir` whose names equal `name` ignoring case, sorted; none if `dir` cannot be read.
fn entries_equal_ignoring_case(dir: &Path, name: &OsStr) -> Vec<PathBuf> {
    let Some(name) = name.to_str() else {
        return Vec::new();
    };
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let folded = |s: &str| s.chars().flat_map(char::to_lowercase).collect::<String>();
    let wanted = folded(name);
    let mut matches: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_str().is_some_and(|n| folded(n) == wanted))
        .map(|e| e.path())
        .collect();
    matches.sort();
    matches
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

    /// A root holding `files` (relative paths, folders made as needed), each containing its own name.
    fn root_with(files: &[&str]) -> (tempfile::TempDir, Root) {
        let dir = tempfile::tempdir().unwrap();
        for file in files {
            let path = dir.path().join(file);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, file).unwrap();
        }
        let root = Root::new(dir.path()).unwrap();
        (dir, root)
    }

    #[test]
    fn the_path_as_written_wins_over_case_variants() {
        let (_dir, root) = root_with(&["asset/a.png", "asset/A.png"]);
        let mut warnings = Vec::new();
        let path = root
            .resolve_raw_any_case(".\\asset\\A.png", &mut warnings)
            .unwrap();
        assert_eq!(path, root.dir().join("asset/A.png"));
        assert!(warnings.is_empty(), "{warnings:?}");
    }

    #[test]
    fn a_file_name_matches_by_case_with_a_warning() {
        let (_dir, root) = root_with(&["asset/model/bed.fbx"]);
        let mut warnings = Vec::new();
        let path = root
            .resolve_raw_any_case("asset\\model\\Bed.FBX", &mut warnings)
            .unwrap();
        assert_eq!(path, root.dir().join("asset/model/bed.fbx"));
        assert_eq!(
            warnings,
            [r#""asset/model/Bed.FBX" matched "asset/model/bed.fbx" by case only"#]
        );
        root.resolve_raw_any_case("./asset/model/Bed.FBX", &mut warnings)
            .unwrap();
        assert_eq!(warnings.len(), 1, "a repeated match warns once");
    }

    #[test]
    fn folders_match_by_case_level_by_level() {
        let (_dir, root) = root_with(&["Asset/Textures/Bed_Albedo.png"]);
        let mut warnings = Vec::new();
        let path = root
            .resolve_raw_any_case("asset/textures/bed_albedo.PNG", &mut warnings)
            .unwrap();
        assert_eq!(path, root.dir().join("Asset/Textures/Bed_Albedo.png"));
        assert_eq!(warnings.len(), 1);
        // Relative to a folder inside the root (glTF URIs), with `..`.
        let base = root.dir().join("Asset/Textures");
        let path = root
            .resolve_any_case(&base, "../TEXTURES/bed_albedo.png", &mut warnings)
            .unwrap();
        assert_eq!(path, root.dir().join("Asset/Textures/Bed_Albedo.png"));
        assert_eq!(
            warnings[1],
            r#""Asset/TEXTURES/bed_albedo.png" matched "Asset/Textures/Bed_Albedo.png" by case only"#
        );
    }

    #[test]
    fn several_case_variants_are_an_error() {
        let (_dir, root) = root_with(&["asset/a.png", "asset/A.png"]);
        let error = root
            .resolve_raw_any_case("asset/a.PNG", &mut Vec::new())
            .unwrap_err();
        assert_eq!(
            error,
            r#"path "asset/a.PNG" matches several files by case only: "asset/A.png", "asset/a.png""#
        );
        let (_dir, root) = root_with(&["model/x.png", "Model/y.png"]);
        let error = root
            .resolve_raw_any_case("MODEL/x.png", &mut Vec::new())
            .unwrap_err();
        assert!(
            error.contains(r#""Model", "model""#),
            "ambiguous folders are an error too: {error}"
        );
    }

    #[test]
    fn no_match_gives_the_path_as_written() {
        let (_dir, root) = root_with(&["asset/a.png"]);
        let mut warnings = Vec::new();
        for raw in ["asset/b.png", "Asset/missing/a.png", "asset/a.png/x"] {
            assert_eq!(
                root.resolve_raw_any_case(raw, &mut warnings).unwrap(),
                root.dir().join(raw)
            );
        }
        assert!(warnings.is_empty(), "{warnings:?}");
    }

    #[test]
    fn case_matching_never_leaves_the_root() {
        let outer = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(outer.path().join("root/asset")).unwrap();
        std::fs::create_dir_all(outer.path().join("Outside")).unwrap();
        std::fs::write(outer.path().join("X"), "x").unwrap();
        std::fs::write(outer.path().join("Outside/File.png"), "x").unwrap();
        let root = Root::new(&outer.path().join("root")).unwrap();
        let mut warnings = Vec::new();
        for raw in ["../x", "../X", "asset/../../x", "/X"] {
            let error = root.resolve_raw_any_case(raw, &mut warnings).unwrap_err();
            assert!(error.contains("outside the bake root"), "{raw}: {error}");
        }
        std::os::unix::fs::symlink(outer.path().join("Outside"), root.dir().join("asset/link"))
            .unwrap();
        for raw in [
            "asset/link/file.png",
            "asset/LINK/file.png",
            "asset/link/File.png",
            "asset/link/missing.png",
        ] {
            let error = root.resolve_raw_any_case(raw, &mut warnings).unwrap_err();
            assert!(error.contains("outside the bake root"), "{raw}: {error}");
        }
        assert!(warnings.is_empty(), "{warnings:?}");
    }

    #[test]
    fn percent_escapes_decode() {
        assert_eq!(percent_decode("My%20File.bin"), "My File.bin");
        assert_eq!(percent_decode("100%"), "100%");
        assert_eq!(percent_decode("%zz%4"), "%zz%4");
    }
}
