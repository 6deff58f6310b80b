//! Reference integrators: slow, simple, f64 evaluations of what the renderer's techniques approximate,
//! independent of their shortcuts, so the report and the tests can state each technique's error.
//!
//! - [`sky`]: radiance of the atmosphere (single scattering by quadrature, multiple scattering by path
//!   tracing) for the runtime's Hillaire 2020 sky.
//! - [`clouds`]: transmittance and radiance of the cloud layer along rays, by a fine f64 march over the
//!   same baked noise the GPU samples.
//! - [`cloud_paths`]: the cloud layer's light by volumetric path tracing (every scattering order, the
//!   phase function alone) over the same density field.
//! - [`ibl`]: the ambient's specular reflection, Monte Carlo over the full GGX BRDF (no split sum).
//! - [`ocean`]: the ocean's height, displacement, slope and Jacobian fields by a direct f64 Fourier sum.
//! - [`rsm`]: one bounce of indirect light from a reflective shadow map, gathered from every texel or
//!   from Dachsbacher and Stamminger's sampling pattern, energy-correct.
//! - [`bloom`]: bloom's chain of down- and upsamples in f64 (the same kernel: a check of the GPU's
//!   implementation).
//! - [`ao`]: ambient occlusion (obscurance within a radius) ray-traced over a scene's triangles.
//! - [`bounce`]: one bounce of sunlight path-traced over a scene's triangles, with visibility on both
//!   legs (what the reflective shadow map approximates, without the map).

pub mod ao;
pub mod bloom;
pub mod bounce;
pub mod cloud_paths;
pub mod clouds;
pub mod ibl;
pub mod ocean;
pub mod rsm;
pub mod sky;
