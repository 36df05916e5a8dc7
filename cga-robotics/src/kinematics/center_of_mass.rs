//! The robot's centre of mass, its Jacobian, and the kinetic and potential energy.
//!
//! With the bodies' centres of mass `c_i` in the current pose (conformal points moved by the
//! placements), the centre of mass is `c = Σ m_i c_i / m`. Turning joint `j` with unit rate
//! moves every body of its subtree with the screw `S'_j = (ω_j, v_j)`, so column `j` of the
//! centre-of-mass Jacobian is `(m^s_j v_j + ω_j × (Σ_{i ∈ subtree(j)} m_i c_i)) / m`, with
//! `m^s_j` the subtree's mass: one pass from the leaves back.

use crate::cga::Point;
use crate::model::{check_len, Data, Model};
use nalgebra::{DMatrix, Vector3};

/// The total mass of the moving bodies (kg).
pub fn total_mass(model: &Model) -> f64 {
    model.masses().iter().sum()
}

/// The centre of mass of the moving bodies (m, world) in the pose of the last placements
/// pass; the origin for a massless robot.
pub fn center_of_mass(model: &Model, data: &mut Data) -> Vector3<f64> {
    data.ensure_axes_and_coms(model);
    let m = total_mass(model);
    if m == 0.0 {
        return Vector3::zeros();
    }
    let mut s = Vector3::zeros();
    for (c, &mi) in data.coms.iter().zip(model.masses()) {
        s += Vector3::new(c.e1, c.e2, c.e3) * mi;
    }
    s / m
}

/// The Jacobian of the centre of mass (3 × [`Model::njoints`], world axes) in the pose of
/// the last placements pass, into `out`; zero for a massless robot.
///
/// # Panics
///
/// If `out` is not 3 × njoints.
pub fn com_jacobian(model: &Model, data: &mut Data, out: &mut DMatrix<f64>) {
    let n = model.njoints();
    assert_eq!(out.shape(), (3, n), "out must be 3×{n}");
    data.ensure_axes_and_coms(model);
    out.fill(0.0);
    let total = total_mass(model);
    if total == 0.0 {
        return;
    }
    // subtree sums of m and m c, children (larger indices) first
    let mut mass = model.masses().to_vec();
    let mut moment: Vec<Vector3<f64>> = data
        .coms
        .iter()
        .zip(model.masses())
        .map(|(c, &m)| Vector3::new(c.e1, c.e2, c.e3) * m)
        .collect();
    for j in (0..n).rev() {
        let s = data.axes[j];
        let col = (s.moment() * mass[j] + s.direction().cross(&moment[j])) / total;
        out.column_mut(j).copy_from(&col);
        if let Some(p) = model.parent(j) {
            mass[p] += mass[j];
            let mj = moment[j];
            moment[p] += mj;
        }
    }
}

/// The kinetic energy `½ q̇ᵀ M(q) q̇` (J) at `q`, `qd` (coordinates, [`Model::nq`]).
///
/// # Panics
///
/// If `q` or `qd` does not have [`Model::nq`] entries.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> f64 {
    check_len("qd", qd, model.nq());
    let m = crate::crba::crba(model, data, q);
    let v = nalgebra::DVector::from_column_slice(qd);
    0.5 * v.dot(&(m * &v))
}

/// The potential energy `−Σ m_i g · c_i` (J) at `q`, zero at the world origin.
///
/// # Panics
///
/// If `q` does not have [`Model::nq`] entries.
pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> f64 {
    crate::forward_kinematics::placements(model, data, q);
    data.ensure_axes_and_coms(model);
    let g = model.gravity();
    data.coms
        .iter()
        .zip(model.masses())
        .map(|(c, &m): (&Point, &f64)| -m * g.dot(&Vector3::new(c.e1, c.e2, c.e3)))
        .sum()
}
