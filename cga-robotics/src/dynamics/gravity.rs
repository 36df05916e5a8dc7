//! Generalised gravity `g(q)` (the paper's `Vᵀ m a`, eq. 17), O(n).
//!
//! `g_j = Σ_{i≥j} m_i (x'_cm,i · S'_j) · a` with `a = −g` (the acceleration that cancels
//! gravity): the torque needed to hold the arm still, Pinocchio's sign. The paper's `V` has
//! conformal-vector entries, so the product is read with the Euclidean inner product of
//! their Euclidean parts (the com velocities per unit rate). By linearity of the inner
//! product the sum over bodies is one product with the **mass point**
//! `W_j = Σ_{i≥j} m_i X'_cm,i` (a weighted sum of conformal points, accumulated from the tool
//! backwards): `g_j = E(W_j · S'_j) · a`, `E` the Euclidean part, which is
//! `m^c_j v_j + ω_j × h^c_j` for the axis' Plücker coordinates `(ω_j, v_j)`, the composite
//! mass `m^c_j` and first moment `h^c_j`.

use crate::cga::Point;
use crate::forward_kinematics::placements;
use crate::model::{Data, Model};
use nalgebra::DVector;

/// Generalised gravity from the kinematics already in `data` (after
/// [`placements`]).
pub fn gravity_from_kinematics<'d>(model: &Model, data: &'d mut Data) -> &'d DVector<f64> {
    // mimic joints: run on the joint-space model, reduce the results (crate::mimic)
    if let Some(mm) = model.mimic_model() {
        return crate::mimic::gravity_from_kinematics(mm, data);
    }
    data.ensure_axes_and_coms(model);
    let n = model.nq();
    let a = -model.gravity();
    let masses = model.masses();
    let parents = &model.parents()[..n];
    let mut w = Point::zero();
    for j in (0..n).rev() {
        // Σ m X_cm over the subtree at j: the next body's sum when it hangs from j
        let own = data.coms[j] * masses[j];
        w = match parents.get(j + 1) {
            Some(&Some(k)) if k == j => w + own + data.com_moments[j],
            _ => own + data.com_moments[j],
        };
        data.com_moments[j] = Point::zero();
        if let Some(p) = parents[j] {
            if p + 1 != j {
                data.com_moments[p] = data.com_moments[p] + w;
            }
        }
        let v = Point::from(w | data.axes[j]);
        data.gravity_torques[j] = v.e1 * a.x + v.e2 * a.y + v.e3 * a.z;
    }
    &data.gravity_torques
}

/// Generalised gravity `g(q)`: the joint torques (forces) that hold the arm at `q`
/// (placements included).
///
/// # Panics
///
/// If `q.len() != model.nq()`.
pub fn generalized_gravity<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d DVector<f64> {
    placements(model, data, q);
    gravity_from_kinematics(model, data)
}
