//! Forward dynamics in O(n) by the articulated-body algorithm, on screw bivectors in world
//! axes.
//!
//! Every quantity is expressed about the world origin, as in [`crate::rnea`], so no frame
//! changes appear between bodies. The articulated inertia `𝕀^A_i` of the subtree at body `i`
//! is a symmetric map from screw bivectors (twists, `(ω, v)`) to wrenches (`(n, f)`), held as
//! its 6×6 matrix; a body's own spatial inertia `𝕀_i` is the first term.
//!
//! * forward: the body twists `V_i = V_{λ(i)} + q̇_i S'_i`, the velocity-product
//!   accelerations `c_i = q̇_i Ṡ'_i` (`Ṡ'_i = S'_i × V_{λ(i)}`, the commutator) and the bias
//!   wrenches `p_i = V_i ×* 𝕀_i V_i`;
//! * backward (tip to base): `U_i = 𝕀^A_i S'_i`, `D_i = S'_i · U_i` (the power pairing),
//!   `u_i = τ_i − S'_i · p^A_i`; the parent receives `𝕀^A_i − U_i U_iᵀ / D_i` and
//!   `p^A_i + (𝕀^A_i − U_i U_iᵀ / D_i) c_i + U_i u_i / D_i`;
//! * forward again from the base acceleration `A_0 = −g` (gravity as an upward acceleration
//!   of the base): `A'_i = A_{λ(i)} + c_i`, `q̈_i = (u_i − U_i · A'_i) / D_i`,
//!   `A_i = A'_i + q̈_i S'_i`.
//!
//! Each `D_i` is positive for a chain whose every joint moves some mass or inertia; a
//! `D_i` that is not is reported as [`DynamicsError::SingularMassMatrix`] at that joint.
//! The result equals `M⁻¹ (τ − C q̇ − g)` of [`crate::forward_dynamics::forward_dynamics_crba`]
//! (CRBA and Cholesky, O(n³)) to rounding.

use crate::cga::Line;
use crate::forward_dynamics::DynamicsError;
use crate::forward_kinematics::placements;
use crate::model::{check_len, check_wrenches, from_parent, Data, Model};
use crate::rnea::cross_force;
use crate::rnea::set_external_wrenches;
use ga::Commutator;
use nalgebra::{DVector, Vector6};

/// A screw bivector's Plücker coordinates `(ω, v)`.
#[inline]
pub(crate) fn twist6(s: &Line) -> Vector6<f64> {
    let w = s.direction();
    Vector6::new(w.x, w.y, w.z, s.e1i, s.e2i, s.e3i)
}

/// The articulated-body passes into `data.qdd`.
pub(crate) fn aba_pass(
    model: &Model,
    data: &mut Data,
    qd: &[f64],
    tau: &[f64],
    external: bool,
) -> Result<(), DynamicsError> {
    if model.is_serial() {
        aba_pass_in::<true>(model, data, qd, tau, external)
    } else {
        aba_pass_in::<false>(model, data, qd, tau, external)
    }
}

/// [`aba_pass`] on a chain (`SERIAL`) or a tree.
#[inline(always)]
fn aba_pass_in<const SERIAL: bool>(
    model: &Model,
    data: &mut Data,
    qd: &[f64],
    tau: &[f64],
    external: bool,
) -> Result<(), DynamicsError> {
    data.ensure_inertias(model);
    let n = model.nq();
    let (qd, tau) = (&qd[..n], &tau[..n]);
    let axes = &data.axes[..n];
    let inertias = &data.inertias[..n];
    let art = &mut data.articulated[..n];
    let bias = &mut data.aba_bias[..n];
    let cs = &mut data.aba_c[..n];
    let us = &mut data.aba_u[..n];
    let dinvs = &mut data.aba_dinv[..n];
    let bias_tau = &mut data.aba_bias_tau[..n];
    let qdd = &mut data.qdd.as_mut_slice()[..n];
    // forward: twists, bias accelerations and wrenches, the bodies' own inertias
    let parents = &model.parents()[..n];
    let velocities = &mut data.velocities[..n];
    let external = external.then_some(&data.external[..n]);
    let mut v = Line::zero();
    for i in 0..n {
        let s = axes[i];
        let parent = if SERIAL { i.checked_sub(1) } else { parents[i] };
        let vp = from_parent::<SERIAL, _>(parent, i, v, velocities, Line::zero());
        if parent.is_some() {
            cs[i] = twist6(&s.commutator(vp)) * qd[i];
        } else {
            cs[i] = Vector6::zeros();
        }
        v = vp + s * qd[i];
        if !SERIAL {
            velocities[i] = v; // a chain reads its parent's from registers
        }
        let inertia = &inertias[i];
        let mut p = cross_force(&v, &inertia.apply(&v));
        if let Some(f) = external {
            p = p.sub(f[i]);
        }
        bias[i] = Vector6::new(
            p.moment.x, p.moment.y, p.moment.z, p.force.x, p.force.y, p.force.z,
        );
        art[i] = inertia.matrix();
    }
    // backward: articulated inertias and bias wrenches
    for i in (0..n).rev() {
        let s = twist6(&axes[i]);
        let ia = art[i];
        let u = ia * s;
        let d = s.dot(&u);
        // |entries| of a positive semi-definite matrix are bounded by its trace
        let scale = ia.trace();
        if d.is_nan() || d <= f64::EPSILON * scale || !d.is_finite() {
            return Err(DynamicsError::SingularMassMatrix { joint: i, pivot: d });
        }
        let dinv = 1.0 / d;
        let ui = tau[i] - s.dot(&bias[i]);
        us[i] = u;
        dinvs[i] = dinv;
        bias_tau[i] = ui;
        let parent = if SERIAL { i.checked_sub(1) } else { parents[i] };
        if let Some(p) = parent {
            let ia_a = ia - (u * dinv) * u.transpose();
            let pa = bias[i] + ia_a * cs[i] + u * (ui * dinv);
            art[p] += ia_a;
            bias[p] += pa;
        }
    }
    // forward: accelerations
    let g = model.gravity();
    let a0 = Vector6::new(0.0, 0.0, 0.0, -g.x, -g.y, -g.z);
    let accelerations = &mut data.aba_a[..n];
    let mut a = a0;
    for i in 0..n {
        let a1 = from_parent::<SERIAL, _>(parents[i], i, a, accelerations, a0) + cs[i];
        let x = (bias_tau[i] - us[i].dot(&a1)) * dinvs[i];
        qdd[i] = x;
        a = a1 + twist6(&axes[i]) * x;
        if !SERIAL {
            accelerations[i] = a;
        }
    }
    Ok(())
}

/// Forward dynamics by the articulated-body algorithm from the placements already in `data`
/// (after [`placements`] or [`forward_kinematics`](crate::forward_kinematics::forward_kinematics)):
/// `q̈ = M⁻¹ (τ − C q̇ − g)` for rates `qd` and torques `tau`, O(n), without forming `M`.
///
/// # Panics
///
/// If `qd` or `tau` does not have `model.nq()` entries.
pub fn aba_from_kinematics<'d>(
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
    aba_pass(model, data, qd, tau, false)?;
    Ok(&data.qdd)
}

/// Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)` by the articulated-body algorithm, O(n)
/// (placements included).
///
/// # Panics
///
/// If `q`, `qd` or `tau` does not have `model.nq()` entries.
pub fn aba<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'d DVector<f64>, DynamicsError> {
    placements(model, data, q);
    aba_from_kinematics(model, data, qd, tau)
}

/// [`aba_from_kinematics`] with external wrenches `f_ext` (one per body, as
/// [`rnea_with_external`](crate::rnea::rnea_with_external) takes them): `q̈` of
/// `M q̈ + C q̇ + g = τ + Σ_i J_iᵀ f_ext,i`.
///
/// # Errors
///
/// As [`aba_from_kinematics`].
///
/// # Panics
///
/// If `qd` or `tau` does not have [`Model::nq`] entries or `f_ext` not [`Model::njoints`].
pub fn aba_with_external_from_kinematics<'d>(
    model: &Model,
    data: &'d mut Data,
    qd: &[f64],
    tau: &[f64],
    f_ext: &[Vector6<f64>],
) -> Result<&'d DVector<f64>, DynamicsError> {
    if let Some(mm) = model.mimic_model() {
        return crate::mimic::forward_dynamics_from_kinematics(mm, data, qd, tau, Some(f_ext));
    }
    let n = model.nq();
    check_len("qd", qd, n);
    check_len("tau", tau, n);
    check_wrenches(model, f_ext);
    set_external_wrenches(model, data, f_ext);
    aba_pass(model, data, qd, tau, true)?;
    Ok(&data.qdd)
}

/// The placements then [`aba_with_external_from_kinematics`].
///
/// # Errors
///
/// As [`aba_from_kinematics`].
///
/// # Panics
///
/// As [`aba_with_external_from_kinematics`], and if `q.len() != model.nq()`.
pub fn aba_with_external<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    f_ext: &[Vector6<f64>],
) -> Result<&'d DVector<f64>, DynamicsError> {
    placements(model, data, q);
    aba_with_external_from_kinematics(model, data, qd, tau, f_ext)
}
