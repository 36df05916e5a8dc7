//! `cga-arm`: the application on top of `cga-robotics`. It writes a run's outputs
//! ([`outputs`]: the CSV, the effective configuration, the summary and the figures), draws
//! the figures and the GIF ([`plot`]), and runs the Monte-Carlo sweep ([`sweep`]); the
//! `cga-arm` binary is its command line. The scenario files themselves (TOML, the
//! [`Scenario`](cga_robotics::scenario::Scenario) runner) are the library's
//! `cga_robotics::scenario`, behind its `scenario` feature, so that other front ends (the
//! Python bindings) share them without this crate's dependencies.

pub mod outputs;
pub mod plot;
pub mod sweep;

mod atomic;
pub(crate) use atomic::write_atomically;
