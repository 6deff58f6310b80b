//! Reference integrators: slow, simple, f64 evaluations of what the renderer's techniques approximate,
//! independent of their shortcuts, so the report and the tests can state each technique's error.
//!
//! - [`sky`]: radiance of the atmosphere (single scattering by quadrature, multiple scattering by path
//!   tracing) for the runtime's Hillaire 2020 sky.
//! - [`ocean`]: the ocean's height, displacement, slope and Jacobian fields by a direct f64 Fourier sum.

pub mod ocean;
pub mod sky;
