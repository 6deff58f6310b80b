//! Every program the runtime builds, gathered from the techniques (each lists its own in its
//! `shader.rs`): the naga validation and the Rust/WGSL layout tests run over all of them, and their
//! sources name the folder of Mesa's shader cache. This module sits above every technique; none
//! imports it.

use crate::shaders::Program;

/// Every program variant the runtime can build.
pub fn all() -> Vec<Program> {
    [
        crate::gbuffer::shader::programs(),
        crate::shadows::shader::programs(),
        crate::terrain::shader::programs(),
        crate::grass::shader::programs(),
        crate::ocean::shader::programs(),
        crate::clouds::shader::programs(),
        crate::lighting::shader::programs(),
        crate::rsm::shader::programs(),
        crate::ibl::shader::programs(),
        crate::bloom::shader::programs(),
        crate::exposure::shader::programs(),
        crate::tonemap::shader::programs(),
        crate::antialias::shader::programs(),
        crate::taa::shader::programs(),
        crate::ao::shader::programs(),
        crate::sky::shader::programs(),
    ]
    .concat()
}

/// Points Mesa's on-disk shader cache at a folder of this build's shaders, unless
/// `MESA_SHADER_CACHE_DIR` is set already. Mesa 22.3's lavapipe (Debian 12's) handed back, from its
/// shared cache (`~/.cache/mesa_shader_cache`), shaders an earlier build of this project had compiled,
/// and drew materials wrong: the demo frame differed by up to 154/255 over most of its pixels with that
/// cache and was identical to the right one with an empty cache. The folder is named by a hash of every
/// program's source, bindings included, so a build whose shaders or layouts changed starts empty.
///
/// # Safety
/// It sets an environment variable: call it at the start of `main`, before any other thread exists
/// and before the first GPU instance is made.
pub unsafe fn isolate_mesa_shader_cache() {
    use std::hash::{Hash, Hasher};
    if std::env::var_os("MESA_SHADER_CACHE_DIR").is_some() {
        return;
    }
    let base = std::env::var_os("XDG_CACHE_HOME")
        .map(std::path::PathBuf::from)
        .or_else(|| {
            std::env::var_os("HOME").map(|home| std::path::Path::new(&home).join(".cache"))
        });
    let Some(base) = base else {
        return;
    };
    let mut hasher = std::hash::DefaultHasher::new();
    for program in all() {
        program.source().hash(&mut hasher);
    }
    let dir = base
        .join("scenes")
        .join("mesa-shader-cache")
        .join(format!("{:016x}", hasher.finish()));
    // Mesa makes only the last folder of the path; without the folder it caches nothing (and stays
    // right, only slower).
    let _ = std::fs::create_dir_all(&dir);
    // SAFETY: the caller guarantees no other thread runs yet (see above).
    unsafe { std::env::set_var("MESA_SHADER_CACHE_DIR", dir) };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shaders::{CONSTANTS, Resource};

    fn parse(program: &Program) -> (naga::Module, naga::valid::ModuleInfo) {
        let source = program.source();
        let module = naga::front::wgsl::parse_str(&source)
            .unwrap_or_else(|e| panic!("{}: {}", program.label, e.emit_to_string(&source)));
        let info = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}: {}", program.label, e.emit_to_string(&source)));
        (module, info)
    }

    #[test]
    fn every_program_validates_with_naga() {
        for program in all() {
            parse(&program);
        }
    }

    #[test]
    fn programs_name_only_files_no_other_of_their_files_imports() {
        for program in all() {
            for &(path, _) in &program.files {
                let others = Program {
                    files: program
                        .files
                        .iter()
                        .copied()
                        .filter(|f| f.0 != path)
                        .collect(),
                    ..program.clone()
                };
                assert!(
                    others.resolved_files().iter().all(|f| f.0 != path),
                    "{} names shaders/{path}, which its other files import already",
                    program.label
                );
            }
        }
    }

    #[test]
    fn every_wgsl_file_is_part_of_a_program() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shaders");
        let used: std::collections::HashSet<&str> = all()
            .iter()
            .flat_map(|p| p.resolved_files().iter().map(|f| f.0).collect::<Vec<_>>())
            .chain([CONSTANTS.0])
            .collect();
        for folder in std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .filter(|e| e.path().is_dir())
        {
            for file in std::fs::read_dir(folder.path()).unwrap().flatten() {
                let relative = format!(
                    "{}/{}",
                    folder.file_name().to_string_lossy(),
                    file.file_name().to_string_lossy()
                );
                assert!(
                    used.contains(relative.as_str()),
                    "shaders/{relative} is in no program, so naga never checks it"
                );
            }
        }
    }

    #[test]
    fn every_program_fits_the_default_storage_buffer_limit() {
        // Parameters are storage buffers too (see the module doc): the device asks for wgpu's default
        // limits, so no stage may bind more than those allow.
        let limit = wgpu::Limits::default().max_storage_buffers_per_shader_stage as usize;
        for program in all() {
            let buffers = program
                .groups
                .iter()
                .flat_map(|g| g.bindings)
                .filter(|b| {
                    matches!(
                        b.resource,
                        Resource::Uniform(_) | Resource::Storage(_) | Resource::StorageReadWrite(_)
                    )
                })
                .count();
            assert!(
                buffers <= limit,
                "{} binds {buffers} buffers",
                program.label
            );
        }
    }

    #[test]
    fn declared_bindings_are_the_layouts() {
        for program in all() {
            let (module, _) = parse(&program);
            for (group, layout) in program.groups.iter().enumerate() {
                for (index, b) in layout.bindings.iter().enumerate() {
                    let found = module
                        .global_variables
                        .iter()
                        .find(|(_, v)| v.name.as_deref() == Some(b.name))
                        .map(|(_, v)| v.binding);
                    let expected = naga::ResourceBinding {
                        group: group as u32,
                        binding: index as u32,
                    };
                    assert_eq!(found, Some(Some(expected)), "{}: {}", program.label, b.name);
                }
            }
        }
    }

    /// Every struct the GPU reads, from its Rust declaration (the technique's `shader.rs`, or
    /// `frame_data` for the shared ones).
    fn rust_layouts() -> Vec<crate::frame_data::StructLayout> {
        [
            crate::frame_data::structs(),
            crate::clouds::shader::structs(),
            crate::grass::shader::structs(),
            crate::ocean::shader::structs(),
            crate::rsm::shader::structs(),
            crate::shadows::shader::structs(),
            crate::sky::shader::structs(),
            crate::terrain::shader::structs(),
            crate::ibl::shader::structs(),
            crate::bloom::shader::structs(),
            crate::exposure::shader::structs(),
            crate::tonemap::shader::structs(),
            crate::antialias::shader::structs(),
            crate::taa::shader::structs(),
            crate::ao::shader::structs(),
        ]
        .concat()
    }

    #[test]
    fn rust_structs_match_the_wgsl_layouts() {
        let mut checked = std::collections::BTreeSet::new();
        for program in all() {
            let source = program.source();
            let module = naga::front::wgsl::parse_str(&source).unwrap();
            for (name, size, fields) in rust_layouts() {
                let Some((_, ty)) = module
                    .types
                    .iter()
                    .find(|(_, t)| t.name.as_deref() == Some(name))
                else {
                    continue;
                };
                let naga::TypeInner::Struct { members, span } = &ty.inner else {
                    panic!("{name} is not a struct")
                };
                assert_eq!(
                    *span as usize, size,
                    "{name}: WGSL size {span}, Rust {size} ({})",
                    program.label
                );
                // Padding is named and split as each language likes (`_pad: [u32; 3]` against
                // three scalars); every other field has the same name and offset on both sides.
                let named = |fields: Vec<(&str, usize)>| -> Vec<(String, usize)> {
                    fields
                        .into_iter()
                        .filter(|(n, _)| !n.starts_with('_'))
                        .map(|(n, o)| (n.to_owned(), o))
                        .collect()
                };
                let wgsl = named(
                    members
                        .iter()
                        .map(|m| (m.name.as_deref().unwrap_or("_"), m.offset as usize))
                        .collect(),
                );
                assert_eq!(wgsl, named(fields), "{name}: fields differ (name, offset)");
                checked.insert(name);
            }
        }
        assert_eq!(
            checked.len(),
            rust_layouts().len(),
            "every struct was found in a program"
        );
    }
}
