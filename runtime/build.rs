//! Embeds every WGSL file under `shaders/` as `SHADER_FILES` (path relative to `shaders/`, text), so
//! a program names its files and their `// import` lines pull in the rest (`src/shaders.rs`).

use std::path::{Path, PathBuf};

fn wgsl_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
        .map(|entry| entry.expect("a directory entry").path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            wgsl_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "wgsl") {
            out.push(path);
        }
    }
}

fn main() {
    let shaders = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shaders");
    println!("cargo:rerun-if-changed={}", shaders.display());
    let mut files = Vec::new();
    wgsl_files(&shaders, &mut files);
    let mut table = String::from("/// Every file under `shaders/`: its path there and its text.\n");
    table.push_str("pub(crate) const SHADER_FILES: &[(&str, &str)] = &[\n");
    for path in &files {
        let relative = path.strip_prefix(&shaders).expect("under shaders/");
        let name = relative.to_str().expect("a UTF-8 path").replace('\\', "/");
        table.push_str(&format!(
            "    ({name:?}, include_str!({:?})),\n",
            path.display().to_string()
        ));
        println!("cargo:rerun-if-changed={}", path.display());
    }
    table.push_str("];\n");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    std::fs::write(out.join("shader_files.rs"), table).expect("writing shader_files.rs");
}
