//! The lean runtime: maps a pack, uploads straight from the mapping, creates only what the pack needs,
//! and renders frames through one readable frame function ([`renderer::Renderer::render`], or
//! [`renderer::Renderer::record`] into an application's own encoder).
//!
//! Techniques, one module each with a shader folder of the same name and a `shader.rs` holding its
//! bind-group layouts, programs and GPU structs: [`antialias`] (FXAA), [`ao`] (ambient occlusion), [`bloom`], [`clouds`], [`exposure`] (auto exposure), [`gbuffer`], [`grass`], [`ibl`] (the sky's specular light), [`lighting`],
//! [`ocean`], [`rsm`], [`shadows`], [`sky`], [`terrain`], [`tonemap`]; the GPU structs they share in
//! [`frame_data`], how shaders are declared in [`shaders`], every program gathered in [`programs`], the pipelines a device's renderers share in
//! [`shared`]. [`headless`] renders without a
//! window; the `viewer` crate opens one (this crate has no windowing dependency). [`residency`] keeps
//! the pack's textures and meshes on the GPU under a memory budget, when the settings give one.

pub mod antialias;
pub mod ao;
pub mod bloom;
pub mod camera;
pub mod capture;
pub mod clouds;
pub mod exposure;
pub mod frame;
pub mod frame_data;
pub mod gbuffer;
pub mod gpu;
pub mod grass;
pub mod headless;
pub mod ibl;
pub mod lighting;
pub mod ocean;
pub mod programs;
pub mod renderer;
pub mod residency;
pub mod rsm;
pub mod scene;
pub mod settings;
pub mod shaders;
pub mod shadows;
pub mod shared;
pub mod sky;
mod stats;
pub mod taa;
pub mod terrain;
pub mod timing;
pub mod tonemap;

pub use camera::{Camera, Shot};
pub use formats::pack::{Pack, PackError};
pub use gpu::{Gpu, GpuError};
pub use memmap2::Mmap;
pub use renderer::Renderer;
pub use settings::RenderSettings;
pub use stats::SceneStats;

#[cfg(test)]
mod tests {
    use std::collections::{BTreeMap, BTreeSet};
    use std::path::Path;

    /// Items re-exported at the crate root, by the module that defines them.
    const ROOT_ITEMS: [(&str, &str); 6] = [
        ("Camera", "camera"),
        ("Gpu", "gpu"),
        ("GpuError", "gpu"),
        ("Renderer", "renderer"),
        ("RenderSettings", "settings"),
        ("SceneStats", "stats"),
    ];

    /// The names a `crate::` path in `code` starts with: `crate::a::b` gives `a`, `crate::{a, b::c}`
    /// gives every name inside the braces.
    fn crate_paths(code: &str) -> Vec<String> {
        let mut names = Vec::new();
        let mut rest = code;
        while let Some(at) = rest.find("crate::") {
            rest = &rest[at + "crate::".len()..];
            let end = if rest.starts_with('{') {
                let mut depth = 0;
                rest.find(|c| {
                    depth += i32::from(c == '{') - i32::from(c == '}');
                    depth == 0
                })
                .map_or(rest.len(), |i| i + 1)
            } else {
                rest.find(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .unwrap_or(rest.len())
            };
            names.extend(
                rest[..end]
                    .split(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .filter(|w| !w.is_empty())
                    .map(str::to_owned),
            );
            rest = &rest[end..];
        }
        names
    }

    /// Which of this crate's top-level modules each one names (`src/sky/pass.rs` belongs to `sky`),
    /// from the source: `crate::` paths outside comments, and the root's re-exports by their module.
    fn module_graph() -> BTreeMap<String, BTreeSet<String>> {
        fn files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
            for entry in std::fs::read_dir(dir).unwrap() {
                let path = entry.unwrap().path();
                match path.is_dir() {
                    true => files(&path, out),
                    false if path.extension().is_some_and(|e| e == "rs") => out.push(path),
                    false => {}
                }
            }
        }
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut paths = Vec::new();
        files(&src, &mut paths);
        let module_of = |path: &Path| {
            let first = path
                .strip_prefix(&src)
                .unwrap()
                .components()
                .next()
                .unwrap();
            let name = first.as_os_str().to_str().unwrap();
            name.trim_end_matches(".rs").to_owned()
        };
        let modules: BTreeSet<String> = paths.iter().map(|p| module_of(p)).collect();
        let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for path in &paths {
            let from = module_of(path);
            if from == "lib" {
                continue;
            }
            let code: String = std::fs::read_to_string(path)
                .unwrap()
                .lines()
                .map(|line| line.split("//").next().unwrap_or(""))
                .collect::<Vec<_>>()
                .join("\n");
            for name in crate_paths(&code) {
                let to = ROOT_ITEMS
                    .iter()
                    .find(|(item, _)| *item == name)
                    .map_or(name.as_str(), |(_, module)| module);
                if to != from && modules.contains(to) {
                    graph.entry(from.clone()).or_default().insert(to.to_owned());
                }
            }
        }
        graph
    }

    /// A cycle through `graph`, as the modules along it, if there is one.
    fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
        fn visit(
            node: &str,
            graph: &BTreeMap<String, BTreeSet<String>>,
            path: &mut Vec<String>,
            done: &mut BTreeSet<String>,
        ) -> Option<Vec<String>> {
            if let Some(start) = path.iter().position(|n| n == node) {
                let mut cycle = path[start..].to_vec();
                cycle.push(node.to_owned());
                return Some(cycle);
            }
            if done.contains(node) {
                return None;
            }
            path.push(node.to_owned());
            for next in graph.get(node).into_iter().flatten() {
                if let Some(cycle) = visit(next, graph, path, done) {
                    return Some(cycle);
                }
            }
            path.pop();
            done.insert(node.to_owned());
            None
        }
        let mut done = BTreeSet::new();
        graph
            .keys()
            .find_map(|node| visit(node, graph, &mut Vec::new(), &mut done))
    }

    #[test]
    fn crate_paths_are_read_from_uses_and_groups() {
        let names =
            crate_paths("use crate::sky::SkyLuts; use crate::{gpu::{self, buffer}, Camera};");
        assert_eq!(names, ["sky", "gpu", "self", "buffer", "Camera"]);
    }

    #[test]
    fn a_cycle_is_found_where_there_is_one() {
        let graph: BTreeMap<String, BTreeSet<String>> = [("a", "b"), ("b", "c"), ("c", "a")]
            .into_iter()
            .map(|(from, to)| (from.to_owned(), BTreeSet::from([to.to_owned()])))
            .collect();
        assert_eq!(find_cycle(&graph).unwrap(), ["a", "b", "c", "a"]);
    }

    /// The runtime's modules form layers: a technique may use the shared modules (`gpu`, `shaders`,
    /// `frame_data`, `scene`, ...) and the techniques it builds on, and only the renderer and the
    /// settings bring them all together; no module reaches back up (issue 25 found a circle of 14).
    #[test]
    fn modules_import_each_other_without_a_cycle() {
        let graph = module_graph();
        assert!(
            graph
                .get("renderer")
                .is_some_and(|uses| uses.contains("sky")),
            "the reading of the sources found the renderer's modules: {graph:?}"
        );
        if let Some(cycle) = find_cycle(&graph) {
            panic!(
                "the runtime's modules import each other in a circle: {}",
                cycle.join(" -> ")
            );
        }
    }
}
