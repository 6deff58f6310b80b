//! The root package: the `demo` binary, the `report` binary and the end-to-end tests (`tests/`), and
//! the experiments the report and the tests share ([`penumbra`]).

pub mod demo;
pub mod penumbra;
