//! GPU tests of the renderer, on whatever adapter there is (Mesa's lavapipe in CI, where a missing
//! adapter fails them). Every test renders small frames (256x144 or less) headless.

mod bounce;
mod clouds;
mod common;
mod embed;
mod energy;
mod features;
mod golden;
mod ocean;
mod residency;
mod shadows;
mod shared;
mod sky;
mod stress;
mod taa;
mod terrain;
mod timing;
