//! Conformal geometric algebra G(4,1,0) for serial robot arms.
#![forbid(unsafe_code)]

pub mod cga;
pub mod chain;
pub mod plot;
pub mod record;
pub mod urdf;
