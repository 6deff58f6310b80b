//! The root package: the `demo` binary and the end-to-end tests (`tests/`).

pub mod demo;
