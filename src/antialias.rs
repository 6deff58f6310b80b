//! Anti-aliasing measured (the report's `antialias` and `taa` sections and the e2e tests): a view of
//! the demo rendered at its size with FXAA, with TAA (after [`TAA_FRAMES`] frames) and without
//! either against the same view rendered at 4x4 its size without them and box-filtered down (16
//! samples a pixel, averaged in linear light), by FLIP (nv-flip, at its default 67 pixels per
//! degree). Bloom is left out of all (its widest level depends on the frame's size); what else
//! depends on the size (the terrain's and grass's level of detail, the clouds' half-resolution march)
//! stays in, so the frame without anti-aliasing gives the floor.
//!
//! TAA is measured three ways: with the time stopped (the camera and everything in the view still:
//! its convergence), the FLIP between two successive frames after that (its flicker, where a frame
//! without TAA changes by nothing), and with the time running at 60 frames a second (the waves and
//! the grass moving: TAA reprojects the blades' own motion, and by default not the ocean's) against
//! the reference at the last frame's time (its ghosting and lag, beside the frame without
//! anti-aliasing at that time).

use anyhow::Result;
use runtime::timing::Pass;
use runtime::{Camera, Gpu, Pack, RenderSettings, Renderer, Shot, headless};

/// Samples along each axis of the supersampled reference.
pub const FACTOR: u32 = 4;
/// The frame's size the anti-aliasing is measured at.
pub const SIZE: (u32, u32) = (256, 144);

/// The demo's cameras the report measures: the main view alone, or (`quick` false) the coast, the
/// sea's glints and the wide view too.
pub fn views(quick: bool) -> &'static [&'static str] {
    match quick {
        true => &["House_At_Noon"],
        false => &[
            "House_At_Noon",
            "Coast_At_Sunset",
            "Sea_Glints",
            "Wide_From_400m",
        ],
    }
}

/// Frames TAA accumulates before it is measured: two rounds of its jitter's 8 positions.
pub const TAA_FRAMES: u32 = 16;
/// The time step of the frames measured with the time running, seconds (60 frames a second).
pub const FRAME_S: f64 = 1.0 / 60.0;

/// One view's figures.
#[derive(Clone, Debug)]
pub struct AaCheck {
    pub name: String,
    /// Mean FLIP of the frame with FXAA, and without any anti-aliasing, against the reference.
    pub flip_fxaa: f64,
    pub flip_none: f64,
    /// FXAA's pass time, ms (a GPU timestamp, or a wall-clock lap on a CPU adapter).
    pub fxaa_ms: Option<f64>,
    /// TAA's figures, when measured.
    pub taa: Option<TaaCheck>,
}

/// TAA's figures for a view.
#[derive(Clone, Debug)]
pub struct TaaCheck {
    /// Mean FLIP against the reference after [`TAA_FRAMES`] frames with the time stopped.
    pub flip: f64,
    /// Mean FLIP between that frame and the next (0 without TAA).
    pub flicker: f64,
    /// Mean FLIP against the reference at the last frame's time, the time running: TAA's, and the
    /// frame's without anti-aliasing.
    pub flip_moving: f64,
    pub flip_none_moving: f64,
    /// The resolve's time, ms (a GPU timestamp, or a wall-clock lap on a CPU adapter).
    pub ms: Option<f64>,
}

fn srgb_to_linear(v: u8) -> f64 {
    let c = f64::from(v) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn linear_to_srgb(v: f64) -> u8 {
    let c = v.clamp(0.0, 1.0);
    let s = if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0).round() as u8
}

/// `rgba8` of `size` times `factor` a side, box-filtered down to `size` in linear light, as RGB8.
pub fn downsample(rgba8: &[u8], size: (u32, u32), factor: u32) -> Vec<u8> {
    let (w, h) = (size.0 as usize, size.1 as usize);
    let f = factor as usize;
    let big_w = w * f;
    let mut out = Vec::with_capacity(w * h * 3);
    for y in 0..h {
        for x in 0..w {
            for c in 0..3 {
                let mut sum = 0.0;
                for dy in 0..f {
                    for dx in 0..f {
                        let k = ((y * f + dy) * big_w + x * f + dx) * 4 + c;
                        sum += srgb_to_linear(rgba8[k]);
                    }
                }
                out.push(linear_to_srgb(sum / (f * f) as f64));
            }
        }
    }
    out
}

fn rgb(rgba8: &[u8]) -> Vec<u8> {
    rgba8.chunks(4).flat_map(|p| [p[0], p[1], p[2]]).collect()
}

fn flip(reference: &[u8], test: &[u8], size: (u32, u32)) -> f64 {
    let reference = nv_flip::FlipImageRgb8::with_data(size.0, size.1, reference);
    let test = nv_flip::FlipImageRgb8::with_data(size.0, size.1, test);
    let error = nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec();
    error.iter().map(|&v| f64::from(v)).sum::<f64>() / error.len() as f64
}

fn pass_ms(frame: &headless::Frame, pass: Pass) -> Option<f64> {
    frame
        .stats
        .gpu_passes
        .iter()
        .find(|(p, _)| *p == pass)
        .map(|(_, ms)| f64::from(*ms))
}

/// Renders each named camera of `pack` at `size` with `base`'s FXAA, without it, and at [`FACTOR`]
/// times the size without it (2 frames each, the camera's own time of day and EV), and compares;
/// with `taa`, measures that TAA too (see the module's documentation).
pub fn measure<B: AsRef<[u8]>>(
    gpu: &Gpu,
    pack: &Pack<B>,
    base: RenderSettings,
    cameras: &[&str],
    size: (u32, u32),
    taa: Option<runtime::taa::TaaSettings>,
) -> Result<Vec<AaCheck>> {
    let mut base = base;
    base.bloom.enabled = false;
    base.taa.enabled = false;
    let renderer = |settings: RenderSettings, shot: Shot, size: (u32, u32)| {
        let mut renderer = Renderer::new(gpu, pack, settings, headless::OUTPUT_FORMAT, size)?;
        renderer.set_shot(gpu, shot);
        anyhow::Ok(renderer)
    };
    let render = |settings: RenderSettings, camera: &Camera, shot: Shot, size: (u32, u32)| {
        let mut renderer = renderer(settings, shot, size)?;
        anyhow::Ok(headless::render(gpu, &mut renderer, camera, 2))
    };
    let mut out = Vec::new();
    for &name in cameras {
        let camera = Camera::named(pack, name).map_err(anyhow::Error::msg)?;
        let shot = Shot::from_arg(pack, name);
        let mut off = base.clone();
        off.antialias.enabled = false;
        let big = (size.0 * FACTOR, size.1 * FACTOR);
        let reference = downsample(
            &render(off.clone(), &camera, shot, big)?.rgba8,
            size,
            FACTOR,
        );
        let fxaa = render(base.clone(), &camera, shot, size)?;
        let none = render(off.clone(), &camera, shot, size)?;
        let taa = match taa {
            Some(settings) => {
                let mut on = off.clone();
                on.taa = runtime::taa::TaaSettings {
                    enabled: true,
                    ..settings
                };
                let mut still = renderer(on.clone(), shot, size)?;
                let converged = headless::render(gpu, &mut still, &camera, TAA_FRAMES);
                let next = headless::render(gpu, &mut still, &camera, 1);
                // The time running: the last frame's time is the reference's.
                let mut moving = renderer(on, shot, size)?;
                let mut last = None;
                for i in 0..TAA_FRAMES {
                    moving.set_time(f64::from(i) * FRAME_S);
                    last = Some(headless::render(gpu, &mut moving, &camera, 1));
                }
                let last = last.expect("at least one frame");
                let end_s = f64::from(TAA_FRAMES - 1) * FRAME_S;
                let at_end = |settings: RenderSettings, size: (u32, u32)| {
                    let mut r = renderer(settings, shot, size)?;
                    r.set_time(end_s);
                    anyhow::Ok(headless::render(gpu, &mut r, &camera, 2))
                };
                let moved_reference = downsample(&at_end(off.clone(), big)?.rgba8, size, FACTOR);
                let none_moving = at_end(off.clone(), size)?;
                Some(TaaCheck {
                    flip: flip(&reference, &rgb(&converged.rgba8), size),
                    flicker: flip(&rgb(&converged.rgba8), &rgb(&next.rgba8), size),
                    flip_moving: flip(&moved_reference, &rgb(&last.rgba8), size),
                    flip_none_moving: flip(&moved_reference, &rgb(&none_moving.rgba8), size),
                    ms: pass_ms(&converged, Pass::Taa),
                })
            }
            None => None,
        };
        out.push(AaCheck {
            name: name.to_string(),
            flip_fxaa: flip(&reference, &rgb(&fxaa.rgba8), size),
            flip_none: flip(&reference, &rgb(&none.rgba8), size),
            fxaa_ms: pass_ms(&fxaa, Pass::Antialias),
            taa,
        });
    }
    Ok(out)
}
