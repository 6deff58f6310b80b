//! Shadows (issue 6, under way), so far on the CPU alone: the sun's cascade layout ([`cascades`],
//! computed each frame from the camera and the sun) and PCSS's taps and penumbra, with the analytic
//! penumbra measured renders will be checked against ([`pcss`]). The shadow passes, the filtering in
//! the lighting shader, point and spot shadows and their debug views are not built yet; nothing here
//! allocates GPU resources.

pub mod cascades;
pub mod pcss;
