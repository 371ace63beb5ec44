//! The `extern "C"` entry points, by area. cbindgen lists them in the header in the order it
//! reads these modules (declaration order, then each file top to bottom): keep it.

mod config;
mod controller;
mod profile;
mod status;

pub use config::*;
pub use controller::*;
pub use profile::*;
pub use status::*;
