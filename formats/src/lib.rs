//! The contract between `bake` and `runtime`.
//!
//! - [`scene`]: the scene description of the original project (Unity-exported JSON), read with its quirks.
//! - [`unity`]: what the scene's Unity values mean here (axes, Euler order, transforms, light angles).
//! - [`atmosphere`]: the sky's atmosphere (Earth by default), in kilometres.
//! - [`clouds`]: the cloud layer's settings and the density field its noise makes.
//! - [`ocean`]: the ocean's settings and the physics of its waves (dispersion, spectra, initial amplitudes).
//! - [`ambient`]: the ambient light a scene asks for (none, uniform, the sky), as the tools parse it.
//! - [`time_of_day`]: the sun's elevation and azimuth, given or from solar time, day and latitude.
//! - [`pack`]: the baked pack: a fixed header, aligned blobs and a MessagePack manifest, with a reader that
//!   validates every offset, length, count and enum before anything is handed out.
//!
//! This crate has no GPU code and no importers. It is the only place that turns raw bytes into typed data
//! (see `pack::reader`), so the `unsafe` of memory mapping lives here too.

pub mod ambient;
pub mod atmosphere;
pub mod clouds;
pub mod limits;
pub mod ocean;
pub mod pack;
pub mod scene;
pub mod time_of_day;
pub mod unity;
