//! End-to-end tests through the libraries (bake -> pack -> render), one binary: each module was a
//! test binary of its own, and linking each against wgpu, egui and the encoders cost CI minutes.

mod antialias;
mod ao;
mod blender_export;
mod bounce;
mod cameras;
mod cloud_shadows;
mod common;
mod containers_and_determinism;
mod cycles;
mod dds;
mod demo;
mod demo_world;
mod far_shadows;
mod flight_helmet;
mod hierarchy_and_skins;
mod ibl;
mod pack_corruption;
mod post;
mod seed_scene;
mod shadows;
mod windows_paths;
