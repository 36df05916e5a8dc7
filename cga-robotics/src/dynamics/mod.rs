//! Rigid-body dynamics of a serial chain on screw bivectors, one algorithm per file:
//! the joint-space inertia matrix ([`crba`]), inverse dynamics ([`rnea`]), the Coriolis
//! matrix ([`coriolis`]), the generalized gravity ([`gravity`]) and forward dynamics
//! ([`forward_dynamics`]: the articulated-body algorithm [`aba`], or CRBA and Cholesky).

pub mod aba;
pub mod coriolis;
pub mod crba;
pub mod forward_dynamics;
pub mod gravity;
pub mod rnea;
pub(crate) mod spatial;
