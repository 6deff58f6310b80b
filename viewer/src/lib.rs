//! The viewer over the runtime: [`window`] opens a free-fly window (winit, with an egui overlay); the
//! `viewer` binary parses the command line and opens one, or renders headless through
//! [`runtime::headless`]. The runtime itself has no windowing dependency.

pub mod window;

pub use window::FONT_PATHS;

/// Logs to stderr through `tracing`, filtered by `RUST_LOG` (default: warnings and errors), with the
/// `log` records of wgpu and naga forwarded: what every binary of the project calls first.
pub fn init_logging() {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn"));
    // A second call (tests, an embedding app with its own subscriber) keeps the first.
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .try_init();
}
