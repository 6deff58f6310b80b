//! The lean runtime: maps a pack, uploads straight from the mapping, creates only what the pack needs,
//! and renders frames through one readable frame function ([`renderer::Renderer::render`], or
//! [`renderer::Renderer::record`] into an application's own encoder).
//!
//! Features, one module each with a shader folder of the same name: [`gbuffer`], [`grass`],
//! [`lighting`], [`ocean`], [`shadows`], [`sky`], [`terrain`], [`tonemap`]; shared GPU structs in
//! [`frame_data`], shader sources and bind-group layouts in [`shaders`]. [`headless`] renders without a
//! window; the `viewer` crate opens one (this crate has no windowing dependency). [`residency`] keeps
//! the pack's textures and meshes on the GPU under a memory budget, when the settings give one.

pub mod camera;
pub mod capture;
pub mod clouds;
pub mod frame_data;
pub mod gbuffer;
pub mod gpu;
pub mod grass;
pub mod headless;
pub mod lighting;
pub mod ocean;
pub mod renderer;
pub mod residency;
pub mod rsm;
pub mod scene;
pub mod settings;
pub mod shaders;
pub mod shadows;
pub mod sky;
mod stats;
pub mod terrain;
pub mod timing;
pub mod tonemap;

pub use camera::Camera;
pub use formats::pack::{Pack, PackError};
pub use gpu::{Gpu, GpuError};
pub use memmap2::Mmap;
pub use renderer::Renderer;
pub use settings::RenderSettings;
pub use stats::SceneStats;
