//! Shadows (issue 6, under way): so far the sun's cascade layout, [`cascades`], computed on the CPU
//! each frame from the camera and the sun. The shadow passes, PCSS filtering, point and spot shadows
//! and their debug views are not built yet; nothing here allocates GPU resources.

pub mod cascades;
