//! The root package: the `demo` binary, the `report` binary and the end-to-end tests (`tests/`), and
//! the experiments the report and the tests share ([`penumbra`], [`bounce`], [`ao`], [`cycles`], [`coverage`]) and the README's [`gallery`].

pub mod antialias;
pub mod ao;
pub mod bounce;
pub mod cloud_ambient;
pub mod cloud_shadow;
pub mod coverage;
pub mod cycles;
pub mod demo;
pub mod far_shadow;
pub mod gallery;
pub mod ibl;
pub mod penumbra;
pub mod post;
