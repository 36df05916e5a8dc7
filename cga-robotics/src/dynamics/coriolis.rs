//! The Coriolis and centrifugal matrix `C(q, q̇)` and the product `C q̇` (the paper's
//! eqs. 14–16).
//!
//! The paper's `C = Vᵀ m V̇` keeps only the translational part of the kinetic energy (and,
//! like `Vᵀ m V`, must be read with inner products); it misses the rotational part and does not
//! make `Ṁ − 2C` skew-symmetric, which passivity-based reasoning (and the paper's own
//! stability argument) needs. Here, with the body Jacobians `J_i` (columns `S'_j`, `j ≤ i`),
//! their rates `J̇_i` (columns `Ṡ'_j`) and the spatial inertias `𝕀_i` about the world origin,
//!
//! `C = Σ_i J_iᵀ (𝕀_i J̇_i + B(𝕀_i, V_i) J_i)`,
//! `B(𝕀, V) = ½ (V×* 𝕀 − 𝕀 V× + (𝕀V)×̄*)`,
//!
//! where `V×` / `V×*` are the spatial motion / force cross products and `(f)×̄*` is the map
//! `u ↦ u ×* f` (Echeandia & Wensing, 2021). It gives `C q̇` of Newton–Euler, `Ṁ = C + Cᵀ`
//! (so `Ṁ − 2C` is skew), and equals the Christoffel-symbol matrix that Pinocchio returns.
//! Sums over bodies become suffix sums (`𝕀^c`, `B^c`), so `C_jk = S'_j · (𝕀^c_m Ṡ'_k +
//! B^c_m S'_k)` with `m = max(j, k)`: O(n²).
//!
//! [`coriolis_times_qd`] computes `C q̇` directly by Newton–Euler with `q̈ = 0` and no gravity.

use crate::cga::Line;
use crate::forward_kinematics::{forward_velocities, placements};
use crate::linalg::transpose_upper_into_lower;
use crate::model::{check_len, Data, Model, SpatialInertia};
use crate::rnea::rnea_pass;
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Vector6};

#[inline]
fn twist6(s: &Line) -> Vector6<f64> {
    let w = s.direction();
    Vector6::new(w.x, w.y, w.z, s.e1i, s.e2i, s.e3i)
}

fn blocks(a: &Matrix3<f64>, b: &Matrix3<f64>, c: &Matrix3<f64>, d: &Matrix3<f64>) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(a);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(b);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(c);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(d);
    m
}

/// `B(𝕀, V) = ½ (V×* 𝕀 − 𝕀 V× + (𝕀V)×̄*)`.
fn coriolis_block(inertia: &SpatialInertia, v: &Line) -> Matrix6<f64> {
    let i6 = inertia.matrix();
    let wx = v.direction().cross_matrix();
    let vx = v.moment().cross_matrix();
    let z = Matrix3::zeros();
    let crm = blocks(&wx, &z, &vx, &wx);
    let crf = blocks(&wx, &vx, &z, &wx);
    let f = inertia.apply(v);
    let nx = f.moment.cross_matrix();
    let fx = f.force.cross_matrix();
    let crf_bar = blocks(&(-nx), &(-fx), &(-fx), &z);
    (crf * i6 - i6 * crm + crf_bar) * 0.5
}

/// The Coriolis matrix from the kinematics already in `data` (after
/// [`placements`]), for rates `qd`.
///
/// # Panics
///
/// If `qd.len() != model.nq()`.
pub fn coriolis_matrix_from_kinematics<'d>(
    model: &Model,
    data: &'d mut Data,
    qd: &[f64],
) -> &'d DMatrix<f64> {
    // mimic joints: run on the joint-space model, reduce the results (crate::mimic)
    if let Some(mm) = model.mimic_model() {
        return crate::mimic::coriolis_matrix_from_kinematics(mm, data, qd);
    }
    forward_velocities(model, data, qd);
    data.ensure_inertias(model);
    let n = model.nq();
    for m in 0..n {
        data.composites[m] = data.inertias[m];
        data.coriolis_blocks[m] = coriolis_block(&data.inertias[m], &data.velocities[m]);
    }
    for m in (0..n).rev() {
        // the subtree sums at m (its children, with larger indices, were added already)
        let (comp, bc) = (data.composites[m], data.coriolis_blocks[m]);
        if let Some(p) = model.parent(m) {
            data.composites[p] = data.composites[p].add(&comp);
            data.coriolis_blocks[p] += bc;
        }
        let s_m = twist6(&data.axes[m]);
        // column m: C_jm for the supports j of m, and row m: C_mk for its supports k < m
        for k in model.supports(m) {
            let f = comp.apply(&data.axes_dot[k]);
            let w = Vector6::new(
                f.moment.x, f.moment.y, f.moment.z, f.force.x, f.force.y, f.force.z,
            ) + bc * twist6(&data.axes[k]);
            // row m is gathered as column m of the scratch matrix (contiguous writes)
            data.scratch[(k, m)] = s_m.dot(&w);
            if k == m {
                data.coriolis[(m, m)] = data.scratch[(m, m)];
                for j in model.supports(m).skip(1) {
                    data.coriolis[(j, m)] = twist6(&data.axes[j]).dot(&w);
                }
            }
        }
    }
    transpose_upper_into_lower(&data.scratch, &mut data.coriolis);
    &data.coriolis
}

/// The Coriolis matrix `C(q, q̇)` (placements included).
///
/// # Panics
///
/// If `q` or `qd` does not have `model.nq()` entries.
pub fn coriolis_matrix<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
) -> &'d DMatrix<f64> {
    placements(model, data, q);
    coriolis_matrix_from_kinematics(model, data, qd)
}

/// `C(q, q̇) q̇` by Newton–Euler (no gravity, `q̈ = 0`) from the kinematics already in
/// `data`.
///
/// # Panics
///
/// If `qd.len() != model.nq()`.
pub fn coriolis_times_qd_from_kinematics<'d>(
    model: &Model,
    data: &'d mut Data,
    qd: &[f64],
) -> &'d DVector<f64> {
    // mimic joints: run on the joint-space model, reduce the results (crate::mimic)
    if let Some(mm) = model.mimic_model() {
        return crate::mimic::coriolis_times_qd_from_kinematics(mm, data, qd);
    }
    check_len("qd", qd, model.nq());
    rnea_pass(model, data, Some(qd), None, false, false);
    data.coriolis_qd.copy_from(&data.rhs);
    &data.coriolis_qd
}

/// `C(q, q̇) q̇` (placements included).
///
/// # Panics
///
/// If `q` or `qd` does not have `model.nq()` entries.
pub fn coriolis_times_qd<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
) -> &'d DVector<f64> {
    placements(model, data, q);
    coriolis_times_qd_from_kinematics(model, data, qd)
}
