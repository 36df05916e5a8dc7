//! Forward dynamics `q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q))` (the paper's eq. 13 solved for
//! `q̈`, the plant the controller drives).
//!
//! Two routes, equal to rounding (checked in the tests, and both against Pinocchio's `aba`):
//!
//! * [`forward_dynamics`]: the articulated-body algorithm ([`crate::aba`]), O(n), which
//!   never forms `M`;
//! * [`forward_dynamics_crba`]: one placements pass shared by the mass matrix
//!   ([`crate::crba`], O(n²)) and the nonlinear effects `C q̇ + g` ([`crate::rnea`] with
//!   `q̈ = 0`, O(n)); `M` is factored `M = L Lᵀ` in place in the workspace (no allocation,
//!   O(n³)) and the system solved by substitution; `M` and `L` stay in the workspace.
//!
//! The paper's `f = −M⁻¹(C x3 + g)` is the same with `τ = 0`.

use crate::aba::{aba, aba_from_kinematics};
use crate::crba::crba_from_kinematics;
use crate::forward_kinematics::placements;
use crate::linalg::{cholesky_in_place, cholesky_solve_in_place, NotPositiveDefinite};
use crate::model::{check_len, Data, Model};
use crate::rnea::rnea_pass;
use nalgebra::DVector;

/// Why forward dynamics failed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// The mass matrix is not (numerically) positive definite, e.g. a joint moves no mass.
    #[error(
        "the mass matrix is singular or not positive definite: Cholesky pivot {pivot:e} at \
         joint {joint} (a joint that moves no mass or inertia?)"
    )]
    SingularMassMatrix {
        /// The joint (0-based) where the factorisation broke down.
        joint: usize,
        /// The pivot found there.
        pivot: f64,
    },
}

/// Forward dynamics from the placements already in `data` (after [`placements`]): the joint
/// accelerations `q̈` for rates `qd` and torques `tau`, by the articulated-body algorithm
/// (O(n)).
///
/// # Panics
///
/// If `qd` or `tau` does not have `model.nq()` entries.
pub fn forward_dynamics_from_kinematics<'d>(
    model: &Model,
    data: &'d mut Data,
    qd: &[f64],
    tau: &[f64],
) -> Result<&'d DVector<f64>, DynamicsError> {
    // the articulated-body algorithm (which also takes the mimic route)
    aba_from_kinematics(model, data, qd, tau)
}

/// Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)` (placements included), by the articulated-body
/// algorithm.
///
/// # Panics
///
/// If `q`, `qd` or `tau` does not have `model.nq()` entries.
pub fn forward_dynamics<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'d DVector<f64>, DynamicsError> {
    aba(model, data, q, qd, tau)
}

/// Forward dynamics from the placements already in `data` by CRBA, Newton–Euler and
/// Cholesky: the joint accelerations `q̈` for rates `qd` and torques `tau`. Also leaves `M`
/// in [`Data::mass_matrix`] and its Cholesky factor in [`Data::mass_matrix_cholesky`].
///
/// # Panics
///
/// If `qd` or `tau` does not have `model.nq()` entries.
pub fn forward_dynamics_crba_from_kinematics<'d>(
    model: &Model,
    data: &'d mut Data,
    qd: &[f64],
    tau: &[f64],
) -> Result<&'d DVector<f64>, DynamicsError> {
    // mimic joints: run on the joint-space model, reduce the results (crate::mimic)
    if let Some(mm) = model.mimic_model() {
        return crate::mimic::forward_dynamics_from_kinematics(mm, data, qd, tau, None);
    }
    let n = model.nq();
    check_len("qd", qd, n);
    check_len("tau", tau, n);
    crba_from_kinematics(model, data);
    rnea_pass(model, data, Some(qd), None, true, false);
    for (i, t) in tau.iter().enumerate() {
        data.qdd[i] = t - data.rhs[i];
    }
    cholesky_in_place(&data.mass_matrix, &mut data.cholesky).map_err(
        |NotPositiveDefinite { index, pivot }| DynamicsError::SingularMassMatrix {
            joint: index,
            pivot,
        },
    )?;
    cholesky_solve_in_place(&data.cholesky, &mut data.qdd);
    Ok(&data.qdd)
}

/// Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)` by CRBA and Cholesky (placements included);
/// `M` and its factor stay in the workspace.
///
/// # Panics
///
/// If `q`, `qd` or `tau` does not have `model.nq()` entries.
pub fn forward_dynamics_crba<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'d DVector<f64>, DynamicsError> {
    placements(model, data, q);
    forward_dynamics_crba_from_kinematics(model, data, qd, tau)
}
