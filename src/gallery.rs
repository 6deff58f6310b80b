//! The README's gallery: every camera of the demo pack at its own time of day, as JPEG at 1280x720,
//! with what each view shows measured by [`crate::coverage`] (`demo --gallery DIR`, which
//! `scripts/gallery.sh` runs to refresh `docs/gallery/`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use runtime::{Camera, Gpu, Pack, RenderSettings, Renderer, Shot, headless};

use crate::coverage::{self, Class, Coverage};

/// The gallery's image size.
pub const IMAGE_SIZE: (u32, u32) = (1280, 720);
/// The size and frame count the coverage is measured at (the demo's tests measure the same).
pub const COVERAGE_SIZE: (u32, u32) = (256, 144);
pub const COVERAGE_FRAMES: u32 = 2;
/// Frames rendered before an image is kept (the clouds' history settles).
const IMAGE_FRAMES: u32 = 4;
/// JPEG quality of the images: six of them stay well under 3 MB.
const JPEG_QUALITY: u8 = 85;
/// The local contrast of the old demo's terrain "wall" from its main camera (`Overview`, before the
/// coast; measured at [`COVERAGE_SIZE`] with the same code): the floor the terrain must beat 3x.
pub const WALL_CONTRAST: f64 = 0.0019;

/// A camera's name as a file name: lower case, runs of anything but letters and digits as one `-`.
pub fn file_stem(name: &str) -> String {
    let mut stem = String::new();
    for c in name.chars() {
        match c.is_ascii_alphanumeric() {
            true => stem.push(c.to_ascii_lowercase()),
            false if !stem.ends_with('-') => stem.push('-'),
            false => {}
        }
    }
    stem.trim_matches('-').to_owned()
}

/// Each pack camera's view with its shot (time of day and exposure).
pub fn views<B: AsRef<[u8]>>(pack: &Pack<B>) -> Result<Vec<(String, Camera, Shot)>> {
    pack.manifest()
        .cameras
        .iter()
        .map(|c| {
            let camera = Camera::named(pack, &c.name).map_err(anyhow::Error::msg)?;
            Ok((c.name.clone(), camera, Shot::of(c)))
        })
        .collect()
}

/// Measures every camera of `pack` at [`COVERAGE_SIZE`].
pub fn coverage<B: AsRef<[u8]>>(gpu: &Gpu, pack: &Pack<B>) -> Result<Vec<(String, Coverage)>> {
    views(pack)?
        .into_iter()
        .map(|(name, camera, shot)| {
            let settings = RenderSettings::default();
            let measured = coverage::measure(
                gpu,
                pack,
                &settings,
                &camera,
                shot,
                COVERAGE_SIZE,
                COVERAGE_FRAMES,
            )
            .with_context(|| format!("measuring camera \"{name}\""))?;
            eprintln!("{name}: {}", measured.summary());
            Ok((name, measured))
        })
        .collect()
}

/// Writes `dir/<camera>.jpg` for every camera and `dir/coverage.md`, the measures; returns the
/// images written.
pub fn write<B: AsRef<[u8]>>(gpu: &Gpu, pack: &Pack<B>, dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut renderer = Renderer::new(
        gpu,
        pack,
        RenderSettings::default(),
        headless::OUTPUT_FORMAT,
        IMAGE_SIZE,
    )?;
    let mut written = Vec::new();
    for (name, camera, shot) in views(pack)? {
        renderer.set_shot(gpu, shot);
        let frame = headless::render_streamed(gpu, &mut renderer, pack, &camera, IMAGE_FRAMES)?;
        if let Some(what) = frame.non_finite() {
            anyhow::bail!("camera \"{name}\": non-finite values in the frame: {what}");
        }
        let path = dir.join(format!("{}.jpg", file_stem(&name)));
        write_jpeg(&path, &frame)?;
        println!("wrote {}", path.display());
        written.push(path);
    }
    let table = coverage_table(&coverage(gpu, pack)?);
    let path = dir.join("coverage.md");
    std::fs::write(&path, table).with_context(|| format!("writing {}", path.display()))?;
    println!("wrote {}", path.display());
    Ok(written)
}

fn write_jpeg(path: &Path, frame: &headless::Frame) -> Result<()> {
    let rgb: Vec<u8> = frame
        .rgba8
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    let file =
        std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?;
    let mut encoder = image::codecs::jpeg::JpegEncoder::new_with_quality(
        std::io::BufWriter::new(file),
        JPEG_QUALITY,
    );
    encoder
        .encode(
            &rgb,
            frame.width,
            frame.height,
            image::ExtendedColorType::Rgb8,
        )
        .with_context(|| format!("writing {}", path.display()))
}

/// The measures as Markdown.
fn coverage_table(views: &[(String, Coverage)]) -> String {
    let (w, h) = COVERAGE_SIZE;
    let mut out = format!(
        "# What each demo camera shows\n\n\
         Written by `demo --gallery` (`scripts/gallery.sh`): each camera at its own time of day and \
         exposure, {w}x{h}, {COVERAGE_FRAMES} frames, lavapipe; classes from the depth of three renders \
         (with, without grass, without terrain) and local contrast as `scenes::coverage` defines them. \
         Flat terrain is local contrast under {} (shares of the whole frame). The old demo's terrain \
         wall measured a contrast of {WALL_CONTRAST} from its main camera.\n\n\
         | camera | sky or cloud | ocean | terrain | terrain contrast | flat terrain | grass | meshes |\n\
         |---|---|---|---|---|---|---|---|\n",
        coverage::FLAT_CONTRAST
    );
    let pct = |v: f64| format!("{:.1}%", 100.0 * v);
    for (name, c) in views {
        let _ = writeln!(
            out,
            "| {name} | {} | {} | {} | {:.4} | {} | {} | {} |",
            pct(c.share(Class::Sky)),
            pct(c.share(Class::Ocean)),
            pct(c.share(Class::Terrain)),
            c.terrain_contrast(),
            pct(c.flat_terrain()),
            pct(c.share(Class::Grass)),
            pct(c.share(Class::Mesh)),
        );
    }
    out
}
