//! The `bake` binary's and library's tests, one binary: each module was a test binary of its own,
//! and linking each cost CI minutes.

mod corpus;
mod oracle;

mod cache;
mod cli;
mod fbx;
mod gltf_scenes;
mod malformed;
mod memory;
mod obj;
mod settings;
mod terrain;
mod unity_space;
