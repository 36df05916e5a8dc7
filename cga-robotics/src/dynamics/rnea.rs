//! Inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` (the paper's eq. 13) by the recursive
//! Newton–Euler algorithm on screw bivectors, O(n).
//!
//! All quantities are in world axes, so no frame changes are needed between bodies:
//!
//! * forward: the body twists `V_i = V_{λ(i)} + q̇_i S'_i`, the axis rates
//!   `Ṡ'_i = S'_i × V_{λ(i)}` (commutator, as in the line Jacobian of eq. 12) and the spatial
//!   accelerations `A_i = A_{λ(i)} + q̈_i S'_i + q̇_i Ṡ'_i`, starting from `A_0 = −g` (the base
//!   accelerating upwards stands for gravity);
//! * each body's wrench `F_i = 𝕀_i A_i + V_i ×* 𝕀_i V_i` (`𝕀_i` the spatial inertia about the
//!   world origin, `×*` the spatial force cross product);
//! * backward: the composite wrenches `F^c_i = Σ_{k ∈ subtree(i)} F_k` and `τ_i = S'_i · F^c_i`
//!   (λ(i) is the parent body of `i`, [`Model::parents`]; the external wrenches of
//!   [`rnea_with_external`] are subtracted from the bodies' wrenches).
//!
//! This replaces the paper's `M q̈ + Vᵀ m V̇ q̇ + Vᵀ m a` (eqs. 14–18), whose Coriolis term
//! misses the rotational part (see [`crate::coriolis`]).

use crate::cga::Line;
use crate::forward_kinematics::motor_action;
use crate::forward_kinematics::placements;
use crate::model::{check_len, check_wrenches, from_parent, Data, Model, Wrench};
use ga::Commutator;
use nalgebra::{DVector, Vector3, Vector6};

/// `v ×* f` for a twist `v` (screw bivector) and a wrench `f`:
/// `(ω × n + v_O × f, ω × f)`.
#[inline]
pub(crate) fn cross_force(v: &Line, f: &Wrench) -> Wrench {
    let w = v.direction();
    let vo = v.moment();
    Wrench {
        moment: w.cross(&f.moment) + vo.cross(&f.force),
        force: w.cross(&f.force),
    }
}

/// The Newton–Euler passes with optional rates, accelerations, gravity and external
/// wrenches (`data.external`, world axes about the origin, when `external`), into
/// `data.rhs` (a scratch vector). Also leaves the body twists and axis rates in `data` when
/// `qd` is given, and the body accelerations.
pub(crate) fn rnea_pass(
    model: &Model,
    data: &mut Data,
    qd: Option<&[f64]>,
    qdd: Option<&[f64]>,
    with_gravity: bool,
    external: bool,
) {
    if model.is_serial() {
        rnea_pass_in::<true>(model, data, qd, qdd, with_gravity, external);
    } else {
        rnea_pass_in::<false>(model, data, qd, qdd, with_gravity, external);
    }
}

/// [`rnea_pass`] on a chain (`SERIAL`) or a tree.
#[inline(always)]
fn rnea_pass_in<const SERIAL: bool>(
    model: &Model,
    data: &mut Data,
    qd: Option<&[f64]>,
    qdd: Option<&[f64]>,
    with_gravity: bool,
    external: bool,
) {
    data.ensure_inertias(model);
    let n = model.nq();
    let parents = &model.parents()[..n];
    let g: Vector3<f64> = if with_gravity {
        model.gravity()
    } else {
        Vector3::zeros()
    };
    let a0 = Line::new(0.0, 0.0, 0.0, -g.x, -g.y, -g.z);
    let (mut v, mut a) = (Line::zero(), a0);
    for i in 0..n {
        let s = data.axes[i];
        let parent = parents[i];
        a = from_parent::<SERIAL, _>(parent, i, a, &data.accelerations, a0);
        if let Some(qd) = qd {
            let vp = from_parent::<SERIAL, _>(parent, i, v, &data.velocities, Line::zero());
            let sd = if parent.is_none() {
                Line::zero()
            } else {
                s.commutator(vp)
            };
            data.axes_dot[i] = sd;
            v = vp + s * qd[i];
            data.velocities[i] = v;
            a = a + sd * qd[i];
        }
        if let Some(qdd) = qdd {
            a = a + s * qdd[i];
        }
        data.accelerations[i] = a;
        let inertia = &data.inertias[i];
        let mut f = inertia.apply(&a);
        if qd.is_some() {
            f = f.add(cross_force(&v, &inertia.apply(&v)));
        }
        if external {
            f = f.sub(data.external[i]);
        }
        data.wrenches[i] = f;
    }
    // backward: each body's wrench with its subtree's, τ_i = S'_i · F^c_i
    let mut fc = Wrench::default();
    for i in (0..n).rev() {
        // the next body's composite is carried in registers when it hangs from this one
        let carried = i + 1 < n && (SERIAL || parents[i + 1] == Some(i));
        fc = if carried {
            fc.add(data.wrenches[i])
        } else {
            data.wrenches[i]
        };
        data.rhs[i] = fc.pair(&data.axes[i]);
        if !SERIAL {
            if let Some(p) = parents[i] {
                if p + 1 != i {
                    data.wrenches[p] = data.wrenches[p].add(fc);
                }
            }
        }
    }
}

/// Inverse dynamics from the kinematics already in `data` (after
/// [`placements`]): the torques
/// (forces for prismatic joints) `τ = M q̈ + C q̇ + g` that produce `qdd` at rates `qd`.
///
/// # Panics
///
/// If `qd` or `qdd` does not have `model.nq()` entries.
pub fn rnea_from_kinematics<'d>(
    model: &Model,
    data: &'d mut Data,
    qd: &[f64],
    qdd: &[f64],
) -> &'d DVector<f64> {
    // mimic joints: run on the joint-space model, reduce the results (crate::mimic)
    if let Some(mm) = model.mimic_model() {
        return crate::mimic::rnea_from_kinematics(mm, data, qd, qdd, None);
    }
    let n = model.nq();
    check_len("qd", qd, n);
    check_len("qdd", qdd, n);
    rnea_pass(model, data, Some(qd), Some(qdd), true, false);
    data.tau.copy_from(&data.rhs);
    &data.tau
}

/// Inverse dynamics `τ(q, q̇, q̈) = M q̈ + C q̇ + g` (placements included).
///
/// # Panics
///
/// If `q`, `qd` or `qdd` does not have `model.nq()` entries.
pub fn rnea<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> &'d DVector<f64> {
    placements(model, data, q);
    rnea_from_kinematics(model, data, qd, qdd)
}

/// The nonlinear effects `C(q, q̇) q̇ + g(q)` (`rnea` with `q̈ = 0`) from the kinematics
/// already in `data`, into `out`.
///
/// # Panics
///
/// If `qd` or `out` does not have `model.nq()` entries.
pub fn nonlinear_effects_from_kinematics(
    model: &Model,
    data: &mut Data,
    qd: &[f64],
    out: &mut DVector<f64>,
) {
    // mimic joints: run on the joint-space model, reduce the results (crate::mimic)
    if let Some(mm) = model.mimic_model() {
        return crate::mimic::nonlinear_effects_from_kinematics(mm, data, qd, out);
    }
    let n = model.nq();
    check_len("qd", qd, n);
    assert_eq!(out.len(), n, "out must have {n} entries");
    rnea_pass(model, data, Some(qd), None, true, false);
    out.copy_from(&data.rhs);
}

/// The external wrenches `f_ext` (one per body: the wrench the environment applies to the
/// body, `[force; torque]` in the frame of its joint, the torque about that frame's origin:
/// Pinocchio's convention) in world axes about the origin, into `data.external`.
pub(crate) fn set_external_wrenches(model: &Model, data: &mut Data, f_ext: &[Vector6<f64>]) {
    for (i, f) in f_ext.iter().enumerate() {
        let a = motor_action(&(data.placements[i] * model.joint_frames()[i]));
        let force = a.rotation * Vector3::new(f[0], f[1], f[2]);
        let moment = a.rotation * Vector3::new(f[3], f[4], f[5]) + a.translation.cross(&force);
        data.external[i] = Wrench { moment, force };
    }
}

/// [`rnea_from_kinematics`] with external wrenches: `τ = M q̈ + C q̇ + g − Σ_i J_iᵀ f_ext,i`,
/// `f_ext[i]` the wrench the environment applies to body `i` (`[force; torque]` in the frame
/// of its joint, [`Data::link_frame`]; Pinocchio's `fext`).
///
/// # Panics
///
/// If `qd` or `qdd` does not have [`Model::nq`] entries or `f_ext` not
/// [`Model::njoints`].
pub fn rnea_with_external_from_kinematics<'d>(
    model: &Model,
    data: &'d mut Data,
    qd: &[f64],
    qdd: &[f64],
    f_ext: &[Vector6<f64>],
) -> &'d DVector<f64> {
    if let Some(mm) = model.mimic_model() {
        return crate::mimic::rnea_from_kinematics(mm, data, qd, qdd, Some(f_ext));
    }
    let n = model.nq();
    check_len("qd", qd, n);
    check_len("qdd", qdd, n);
    check_wrenches(model, f_ext);
    set_external_wrenches(model, data, f_ext);
    rnea_pass(model, data, Some(qd), Some(qdd), true, true);
    data.tau.copy_from(&data.rhs);
    &data.tau
}

/// The placements then [`rnea_with_external_from_kinematics`].
///
/// # Panics
///
/// As [`rnea_with_external_from_kinematics`], and if `q.len() != model.nq()`.
pub fn rnea_with_external<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    f_ext: &[Vector6<f64>],
) -> &'d DVector<f64> {
    placements(model, data, q);
    rnea_with_external_from_kinematics(model, data, qd, qdd, f_ext)
}
