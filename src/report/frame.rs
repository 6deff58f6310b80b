//! The `frame` section: whole frames of glTF scenes against Cycles ([`scenes::cycles`]): each
//! committed reference scene baked and rendered from its camera, its HDR frame against Cycles' EXR.

use std::path::Path;

use anyhow::Result;
use scenes::cycles::{self, Scene};

use crate::Row;
use crate::output::Section;

/// What each scene shows and where our frame parts from the path tracer (the report's paragraphs).
const NOTES: [(&str, &str); 5] = [
    (
        "sun_direct",
        "The sun (5 W/m2, 3415 lx, a disk of 0.53 degrees) on a white floor, a red cube and a gold \
         sphere, direct light only (Cycles' max bounces 0, a black world). What differs: our GGX uses \
         Schlick's Fresnel and the height-correlated Smith term, Cycles' Principled BSDF its own; the \
         sun's disk softens shadows by PCSS here and by sampling there. The dielectrics have roughness \
         0.25, where Principled's Burley diffuse meets Lambert (glTF's) for light from the viewer's \
         side; at 0.5 its grazing retro-reflection made the far floor up to 7% brighter (this scene \
         3.9%, the helmet's 8.7%): a difference of BRDF definitions, not of rendering.",
    ),
    (
        "sun_bounce",
        "The same scene with one bounce (Cycles' max bounces 1) against our reflective shadow map. \
         What our frame does not model: specular bounces (the gold sphere mirrors the sunlit floor and \
         the cube in Cycles, and focuses the sun into a caustic on the floor), and the bounce's occlusion (the map gathers without \
         visibility); the cube's faces get less of the floor's bounce from ours. Cycles' own noise is \
         highest here (fireflies from the caustic).",
    ),
    (
        "room",
        "A closed room lit by a point light and a spot light (radius 0, so punctual), direct only. \
         What differs: the spot's edge (glTF's falloff, a smoothstep of the cosine between the cones, \
         against Blender's spot blend, which the exporter turns into an inner cone), the ring of error \
         around its pool of light.",
    ),
    (
        "helmet",
        "FlightHelmet (shared test data; its meshes decimated to 0.6 and its textures at 256 px so the \
         glTF stays under 2 MB, the same for both) on a floor under the sun, direct only. What differs: \
         texture filtering (our BC-compressed mip chains against Cycles' full-resolution lookups at each \
         pixel's centre) along the helmet's fine detail, and the lenses' alpha (Cycles blends them; \
         ours draws blended materials opaque).",
    ),
    (
        "ambient",
        "Spheres of albedo 0.5 and 1 on a floor in a uniform world of 1 W/(m2 sr) (683 nits), no \
         lights, no bounces: the ambient alone. What our frame does not model: occlusion of the \
         ambient. Our uniform ambient reaches every point from its whole hemisphere, so the floor \
         under and around the spheres and the spheres' lower halves, which Cycles lights by the part \
         of the world they see, come out too bright (the bias is +8%); away from the spheres the floor \
         agrees.",
    ),
];

pub fn measure(gpu: &runtime::Gpu, scratch: &Path, out: &Path) -> Result<Section> {
    let mut rows = Vec::new();
    let mut table = String::from(
        "| scene | luminance error | bias | FLIP | pixels (edges left out) | our frame | Cycles |\n|---|---|---|---|---|---|---|\n",
    );
    let mut notes = String::new();
    for name in cycles::SCENES
        .into_iter()
        .filter(|n| std::env::var("FRAME_ONLY").map_or(true, |o| o == *n))
    {
        let scene = Scene::named(name);
        if !scene.dir.join("reference.exr").exists() {
            anyhow::bail!(
                "{}: no reference (scripts/cycles-references.sh {name} makes it)",
                scene.dir.display()
            );
        }
        let meta = scene.meta()?;
        let reference = cycles::read_reference(&scene.dir.join("reference.exr"))?;
        let ours = cycles::render_ours(gpu, &scene, scratch)?;
        let c = cycles::compare(&ours.image, &reference)?;
        cycles::write_side_by_side(
            &out.join(format!("frame_{name}.png")),
            &ours.image,
            &reference,
        )?;
        let samples = meta["samples"].as_u64().unwrap_or(0);
        let bounces = meta["max_bounces"].as_u64().unwrap_or(0);
        let seconds = meta["seconds"].as_f64().unwrap_or(f64::NAN);
        let noise = meta["noise_rel_mean"].as_f64().unwrap_or(f64::NAN);
        let blender = meta["blender_version"].as_str().unwrap_or("?");
        eprintln!(
            "frame {name}: luminance {:.4} (bias {:+.4}), FLIP {:.4} over {} pixels",
            c.luminance_rel_mean, c.luminance_rel_bias, c.flip_mean, c.measured
        );
        table.push_str(&format!(
            "| {name} | {:.1}% | {:+.1}% | {:.3} | {} ({}) | {:.0} ms | {samples} samples, max bounces {bounces}, {seconds:.0} s, noise {:.2}% |\n",
            100.0 * c.luminance_rel_mean,
            100.0 * c.luminance_rel_bias,
            c.flip_mean,
            c.measured,
            c.edges,
            ours.frame_ms,
            100.0 * noise,
        ));
        if let Some((_, note)) = NOTES.iter().find(|(n, _)| *n == name) {
            notes.push_str(&format!("- **{name}**: {note}\n"));
        }
        rows.push(Row {
            technique: "frame",
            setting: match name {
                "sun_direct" => "default".into(),
                other => other.into(),
            },
            gpu_ms: ours.gpu_ms.is_finite().then_some(ours.gpu_ms),
            cpu_ms: ours.frame_ms,
            error: c.luminance_rel_mean,
            metric: "luminance_rel_mean",
            reference: format!(
                "Cycles (Blender {blender}), {samples} samples a pixel, max bounces {bounces}"
            ),
            details: serde_json::json!({
                "scene": name,
                "luminance_rel_bias": c.luminance_rel_bias,
                "flip_mean": c.flip_mean,
                "measured_pixels": c.measured,
                "edge_pixels": c.edges,
                "reference_noise_rel_mean": noise,
                "reference_seconds": seconds,
                "bake_s": ours.bake_s,
            }),
        });
    }
    Ok(Section {
        technique: "frame",
        title: "Whole frames against Cycles",
        intro: format!(
            "Each scene is built by script in Blender 3.4 (`tools/blender/reference_scenes.py`), exported \
             as glTF with its lights and camera, and rendered by Cycles on the CPU into a linear EXR \
             (`scripts/cycles-references.sh`; no denoiser, a 0.01-pixel box filter, punctual lights of \
             radius 0). We bake the same glTF and render it at {}x{} from its camera at exposure 1; \
             Cycles' radiance is compared at 683 lm/W. The error is the mean relative luminance error \
             over the pixels the reference lights (at least {:.0}% of its 99th-percentile luminance) away from edges \
             (a 3x3 neighbourhood spanning more than {}x in luminance: neither frame is anti-aliased).\n\n{notes}",
            cycles::SIZE.0,
            cycles::SIZE.1,
            100.0 * cycles::LIT_FRACTION,
            cycles::EDGE_RATIO,
        ),
        shares: "the scene (geometry, materials as the glTF exporter writes them, lights, camera); \
                 nothing of the renderer: Cycles path-traces Blender's own BSDFs and lights",
        rows,
        tables: vec![table],
    })
}
