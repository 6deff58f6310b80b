//! `bake check`: parse a scene and everything it lists, and report every referenced file that is
//! missing, unreadable, invalid or outside the root, all at once, each with the objects that use it.

use std::collections::BTreeMap;
use std::path::Path;

use formats::scene::{self, MeshSource};

use crate::BakeError;
use crate::paths::Root;

#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Kind {
    ObjectFile,
    Mesh,
    Texture,
    Settings,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Status {
    Ok,
    Missing,
    /// Present but it cannot be read or parsed; the message says why.
    Invalid(String),
    OutsideRoot,
}

#[derive(Clone, Debug)]
pub struct Reference {
    pub kind: Kind,
    pub status: Status,
    /// Object names (or "scene") that reference the file, in first-reference order.
    pub users: Vec<String>,
}

#[derive(Clone, Debug, Default)]
pub struct CheckReport {
    /// Keyed by the path relative to the root as written after normalisation.
    pub files: BTreeMap<String, Reference>,
    pub objects: usize,
    pub warnings: Vec<String>,
}

impl CheckReport {
    pub fn problems(&self) -> impl Iterator<Item = (&String, &Reference)> {
        self.files.iter().filter(|(_, r)| r.status != Status::Ok)
    }

    pub fn is_ok(&self) -> bool {
        self.problems().next().is_none()
    }

    fn add(&mut self, path: String, kind: Kind, status: impl FnOnce() -> Status, user: &str) {
        let entry = self.files.entry(path).or_insert_with(|| Reference {
            kind,
            status: status(),
            users: Vec::new(),
        });
        if !entry.users.iter().any(|u| u == user) {
            entry.users.push(user.to_owned());
        }
    }
}

impl std::fmt::Display for CheckReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (path, r) in &self.files {
            let status = match &r.status {
                Status::Ok => "ok".to_string(),
                Status::Missing => "MISSING".to_string(),
                Status::OutsideRoot => "OUTSIDE ROOT".to_string(),
                Status::Invalid(why) => format!("INVALID ({why})"),
            };
            let kind = format!("{:?}", r.kind).to_lowercase();
            writeln!(
                f,
                "{status:<8} {path} [{kind}; referenced by {}]",
                r.users.join(", ")
            )?;
        }
        let problems = self.problems().count();
        let by_kind = |k: Kind| self.problems().filter(|(_, r)| r.kind == k).count();
        write!(
            f,
            "{} objects, {} referenced files, {problems} problems ({} object files, {} meshes, {} textures, {} settings)",
            self.objects,
            self.files.len(),
            by_kind(Kind::ObjectFile),
            by_kind(Kind::Mesh),
            by_kind(Kind::Texture),
            by_kind(Kind::Settings)
        )
    }
}

/// A glTF model's own buffers and images; a model that does not parse is marked invalid.
fn model_references(report: &mut CheckReport, key: &str, model: &Path, root: &Root, user: &str) {
    match crate::mesh::gltf::external_files(model, root, &mut report.warnings) {
        Ok(files) => {
            for (kind, path) in files {
                let kind = match kind {
                    crate::mesh::gltf::ExternalKind::Buffer => Kind::Mesh,
                    crate::mesh::gltf::ExternalKind::Image => Kind::Texture,
                };
                match path {
                    Ok(path) => report.add(root.display(&path), kind, || file_status(&path), user),
                    Err(e) => {
                        report.add(format!("{key} -> {e}"), kind, || Status::OutsideRoot, user)
                    }
                }
            }
        }
        Err(e) => {
            report
                .files
                .get_mut(key)
                .expect("added by the caller")
                .status = Status::Invalid(e)
        }
    }
}

fn file_status(path: &Path) -> Status {
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => match std::fs::File::open(path) {
            Ok(_) => Status::Ok,
            Err(e) => Status::Invalid(e.to_string()),
        },
        Ok(_) => Status::Invalid("not a file".into()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Status::Missing,
        Err(e) => Status::Invalid(e.to_string()),
    }
}

/// Checks `scene_path` and everything it references. Only an unreadable or invalid scene file itself
/// is an `Err`; every other problem is in the report.
pub fn check(scene_path: &Path, root: &Root) -> Result<CheckReport, BakeError> {
    let bytes = std::fs::read(scene_path).map_err(|e| BakeError::new(scene_path, e))?;
    let (scene_file, warnings) =
        scene::parse_scene(&bytes, scene_path).map_err(|e| BakeError::message(e.to_string()))?;
    let mut report = CheckReport {
        warnings: warnings.iter().map(ToString::to_string).collect(),
        ..CheckReport::default()
    };
    let reference = |report: &mut CheckReport,
                     raw: &str,
                     kind: Kind,
                     user: &str|
     -> Option<std::path::PathBuf> {
        let key = scene::normalize_path(raw);
        match root.resolve_raw_any_case(raw, &mut report.warnings) {
            Ok(path) => {
                report.add(key, kind, || file_status(&path), user);
                Some(path)
            }
            // Inside the root but ambiguous by case (or behind a symlink out of it): say why.
            Err(e) if root.resolve_raw(raw).is_ok() => {
                report.add(key, kind, || Status::Invalid(e), user);
                None
            }
            Err(_) => {
                report.add(key, kind, || Status::OutsideRoot, user);
                None
            }
        }
    };
    for (name, raw) in &scene_file.objects {
        report.objects += 1;
        let Some(path) = reference(&mut report, raw, Kind::ObjectFile, "scene") else {
            continue;
        };
        let Ok(bytes) = std::fs::read(&path) else {
            continue;
        };
        let object = match scene::parse_object(&bytes, &path) {
            Ok((object, warnings)) => {
                report
                    .warnings
                    .extend(warnings.iter().map(ToString::to_string));
                object
            }
            Err(e) => {
                let message = e.to_string();
                let entry = report
                    .files
                    .get_mut(&scene::normalize_path(raw))
                    .expect("added above");
                entry.status = Status::Invalid(
                    message
                        .rsplit_once(": ")
                        .map_or(message.clone(), |(_, m)| m.to_owned()),
                );
                continue;
            }
        };
        if let Some(MeshSource::Model(mesh)) = &object.mesh
            && let Some(model) = reference(&mut report, mesh, Kind::Mesh, name)
            && is_gltf(&model)
            && report.files[&scene::normalize_path(mesh)].status == Status::Ok
        {
            model_references(
                &mut report,
                &scene::normalize_path(mesh),
                &model,
                root,
                name,
            );
        }
        for texture in object.renderer.iter().flat_map(|r| r.textures.values()) {
            reference(&mut report, texture, Kind::Texture, name);
        }
    }
    if let Some(raw) = &scene_file.terrain
        && let Some(path) = reference(&mut report, raw, Kind::Settings, "scene")
        && let Some(terrain) = parse_settings(&mut report, raw, &path, scene::parse_terrain)
    {
        let user = format!("terrain \"{}\"", terrain.name);
        if let Some(folder) = &terrain.height_map {
            // heightMap.txt when there is one (bake reads it first), else heightMap.png.
            let folder = scene::normalize_path(folder);
            let raw = format!("{folder}/heightMap.txt");
            let has_raw = root
                .resolve_raw_any_case(&raw, &mut Vec::new())
                .is_ok_and(|p| p.is_file());
            let height_map = match has_raw {
                true => raw,
                false => format!("{folder}/heightMap.png"),
            };
            reference(&mut report, &height_map, Kind::Texture, &user);
        }
        for texture in terrain.material.values() {
            reference(&mut report, texture, Kind::Texture, &user);
        }
    }
    if let Some(raw) = &scene_file.sky
        && let Some(path) = reference(&mut report, raw, Kind::Settings, "scene")
        && let Some(sky) = parse_settings(&mut report, raw, &path, scene::parse_sky)
        && let Some(folder) = &sky.skybox
    {
        let key = scene::normalize_path(folder);
        let faces = root
            .resolve_raw_any_case(folder, &mut report.warnings)
            .and_then(|dir| crate::settings::skybox_faces(&dir, root));
        match faces {
            Ok(faces) => {
                for face in faces {
                    report.add(root.display(&face), Kind::Texture, || Status::Ok, "skybox");
                }
            }
            Err(e) => report.add(key, Kind::Texture, || Status::Invalid(e), "skybox"),
        }
    }
    if let Some(raw) = &scene_file.ocean
        && let Some(path) = reference(&mut report, raw, Kind::Settings, "scene")
    {
        parse_settings(&mut report, raw, &path, scene::parse_ocean);
    }
    if let Some(raw) = &scene_file.clouds
        && let Some(path) = reference(&mut report, raw, Kind::Settings, "scene")
    {
        parse_settings(&mut report, raw, &path, scene::parse_clouds);
    }
    Ok(report)
}

/// A terrain, sky, ocean or clouds file's contents; one that does not parse is marked invalid.
fn parse_settings<T, W>(
    report: &mut CheckReport,
    raw: &str,
    path: &Path,
    parse: impl Fn(&[u8], &Path) -> Result<(T, Vec<W>), scene::SceneError>,
) -> Option<T>
where
    W: ToString,
{
    let key = scene::normalize_path(raw);
    if report.files[&key].status != Status::Ok {
        return None;
    }
    let parsed = std::fs::read(path)
        .map_err(|e| e.to_string())
        .and_then(|bytes| parse(&bytes, path).map_err(|e| e.to_string()));
    match parsed {
        Ok((value, warnings)) => {
            report
                .warnings
                .extend(warnings.iter().map(ToString::to_string));
            Some(value)
        }
        Err(e) => {
            let entry = report.files.get_mut(&key).expect("added by the caller");
            entry.status = Status::Invalid(e);
            None
        }
    }
}

/// glTF models list their own buffers and images; FBX and OBJ references are not followed yet.
fn is_gltf(path: &Path) -> bool {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    matches!(ext.as_deref(), Some("gltf" | "glb"))
}
