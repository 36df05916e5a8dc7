//! The application layer: scenario files (TOML, feature `scenario`), and behind the `cli`
//! feature the Monte-Carlo sweep and the figures. The library outside `app` needs none of it.

#[cfg(feature = "cli")]
pub mod plot;
pub mod scenario;
#[cfg(feature = "cli")]
pub mod sweep;

#[cfg(feature = "cli")]
mod atomic;
#[cfg(feature = "cli")]
pub(crate) use atomic::write_atomically;
