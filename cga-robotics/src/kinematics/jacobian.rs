//! Differential kinematics (the paper's eqs. 11–12) and the time derivatives of the Jacobians.
//!
//! With the axes in the current pose `S'_j` from
//! [`update_axes_and_coms`](crate::forward_kinematics::update_axes_and_coms):
//!
//! * **point Jacobian** (eq. 11): column `j` is `X'_p · S'_j` (the symmetric inner product of
//!   the conformal end-effector point and the axis, here a left contraction). Turning joint
//!   `j` moves the point as `d/dq_j (M X M̃) = X ⌋ S'_j`, so the column is the conformal
//!   velocity `ẋ + (x · ẋ) ei` per unit joint rate: its Euclidean part `(e1, e2, e3)` is the
//!   linear velocity column of the geometric Jacobian, `n'_j × (x'_p − a'_j)` for a revolute
//!   joint through `a'_j` with direction `n'_j`, and `n'_j` for a prismatic one. (For a unit
//!   line, `X · L = (n × (x − a)) + (x · ẋ) ei`: no `eo` part, sign as the right-hand rule
//!   about the directed line, checked against finite differences in the tests.)
//! * **line Jacobian** (eq. 12): column `j` is the commutator
//!   `α_j = ½(L'_p S'_j − S'_j L'_p) = ∂L'_p/∂q_j`. Its direction part is
//!   `∂z/∂q_j = n'_j × z` (the tool z axis is the direction of `L'_p`) and its moment part
//!   is the derivative of the line's moment.
//! * **geometric Jacobian** (6×n, Pinocchio `LOCAL_WORLD_ALIGNED`): rows 0–2 the Euclidean
//!   part of the point Jacobian, rows 3–5 the direction of `S'_j` (the angular velocity per
//!   unit rate; zero for a prismatic joint, whose axis `n ∧ ei` has no direction part).
//! * **z-axis Jacobian** (3×n): the direction part of the line Jacobian.
//! * **pose Jacobian** (6×n) for the controller: `[s · J_position; J_z]`, `s` converting
//!   metres to the caller's position unit (100 for the paper's centimetres). The paper calls
//!   its inverse `J⁻¹`; it is 6×5 of rank 5, so only a pseudo-inverse exists.
//!
//! Time derivatives (given `q̇`): with the body twists `V_i` and axis rates
//! `Ṡ'_j = S'_j × V_{λ(j)}` of
//! [`forward_velocities`],
//! `d/dt (X'_p · S'_j) = Ẋ'_p · S'_j + X'_p · Ṡ'_j` with `Ẋ'_p = X'_p · V_n`, and
//! `d/dt α_j = L̇'_p × S'_j + L'_p × Ṡ'_j` with `L̇'_p = L'_p × V_n` (`×` the commutator).

use crate::cga::{Line, Point};
use crate::forward_kinematics::{forward_velocities, placements};
use crate::model::{Data, Model};
use ga::Commutator;
use nalgebra::DMatrix;

/// The point and line Jacobians (CGA columns), the geometric Jacobian, the z-axis Jacobian,
/// from the placements already in `data` (call
/// [`forward_kinematics`](crate::forward_kinematics::forward_kinematics) or
/// [`placements`] first; the tool and the axes are brought up to date if needed). Returns
/// the geometric Jacobian.
pub fn jacobians_from_kinematics<'d>(model: &Model, data: &'d mut Data) -> &'d DMatrix<f64> {
    // mimic joints: run on the joint-space model, reduce the results (crate::mimic)
    if let Some(mm) = model.mimic_model() {
        return crate::mimic::jacobians_from_kinematics(mm, data);
    }
    data.ensure_tool(model);
    data.ensure_axes(model);
    let n = model.nq();
    let x = data.tool_point;
    let lp = data.tool_line;
    for j in 0..n {
        if !model.tool_mask[j] {
            data.point_jacobian[j] = Point::zero();
            data.line_jacobian[j] = Line::zero();
            data.jacobian.column_mut(j).fill(0.0);
            data.jacobian_z.column_mut(j).fill(0.0);
            continue;
        }
        let s = data.axes[j];
        let pj = Point::from(x | s);
        let lj: Line = lp.commutator(s);
        data.point_jacobian[j] = pj;
        data.line_jacobian[j] = lj;
        let w = s.direction();
        let dz = lj.direction();
        let mut c = data.jacobian.column_mut(j);
        c[0] = pj.e1;
        c[1] = pj.e2;
        c[2] = pj.e3;
        c[3] = w.x;
        c[4] = w.y;
        c[5] = w.z;
        let mut c = data.jacobian_z.column_mut(j);
        c[0] = dz.x;
        c[1] = dz.y;
        c[2] = dz.z;
    }
    &data.jacobian
}

/// The placements then [`jacobians_from_kinematics`] (which moves the tool and the axes).
/// Returns the geometric Jacobian.
///
/// # Panics
///
/// If `q.len() != model.nq()`.
pub fn compute_jacobians<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d DMatrix<f64> {
    placements(model, data, q);
    jacobians_from_kinematics(model, data)
}

/// The pose Jacobian `[s · J_position; J_z]` (6×n) from the Jacobians already in `data`
/// (after [`jacobians_from_kinematics`]); `position_scale` converts metres to the caller's
/// position unit.
pub fn pose_jacobian(data: &mut Data, position_scale: f64) -> &DMatrix<f64> {
    stack_pose(
        &data.jacobian,
        &data.jacobian_z,
        position_scale,
        &mut data.pose_jacobian,
    );
    &data.pose_jacobian
}

fn stack_pose(j: &DMatrix<f64>, jz: &DMatrix<f64>, s: f64, out: &mut DMatrix<f64>) {
    for c in 0..j.ncols() {
        for r in 0..3 {
            out[(r, c)] = s * j[(r, c)];
            out[(r + 3, c)] = jz[(r, c)];
        }
    }
}

/// The time derivatives of the Jacobians for joint rates `qd`, from the kinematics and
/// Jacobians already in `data` (after [`jacobians_from_kinematics`]): the velocity pass, the
/// derivatives of the paper's point and line Jacobian columns, `J̇` of the geometric and
/// z-axis Jacobians. Returns `J̇` of the geometric Jacobian.
///
/// # Panics
///
/// If `qd.len() != model.nq()`.
pub fn jacobian_time_derivatives<'d>(
    model: &Model,
    data: &'d mut Data,
    qd: &[f64],
) -> &'d DMatrix<f64> {
    // mimic joints: run on the joint-space model, reduce the results (crate::mimic)
    if let Some(mm) = model.mimic_model() {
        return crate::mimic::jacobian_time_derivatives(mm, data, qd);
    }
    forward_velocities(model, data, qd);
    data.ensure_tool(model);
    let n = model.nq();
    let x = data.tool_point;
    let lp = data.tool_line;
    let vn = data.velocities[model.tool_body()];
    let xdot = Point::from(x | vn);
    let lpdot: Line = lp.commutator(vn);
    for j in 0..n {
        if !model.tool_mask[j] {
            data.point_jacobian_dot[j] = Point::zero();
            data.line_jacobian_dot[j] = Line::zero();
            data.jacobian_dot.column_mut(j).fill(0.0);
            data.jacobian_z_dot.column_mut(j).fill(0.0);
            continue;
        }
        let s = data.axes[j];
        let sd = data.axes_dot[j];
        let pjd = Point::from((xdot | s) + (x | sd));
        let ljd: Line = lpdot.commutator(s) + lp.commutator(sd);
        data.point_jacobian_dot[j] = pjd;
        data.line_jacobian_dot[j] = ljd;
        let w = sd.direction();
        let dz = ljd.direction();
        let mut c = data.jacobian_dot.column_mut(j);
        c[0] = pjd.e1;
        c[1] = pjd.e2;
        c[2] = pjd.e3;
        c[3] = w.x;
        c[4] = w.y;
        c[5] = w.z;
        let mut c = data.jacobian_z_dot.column_mut(j);
        c[0] = dz.x;
        c[1] = dz.y;
        c[2] = dz.z;
    }
    &data.jacobian_dot
}

/// `J̇` of the pose Jacobian, `[s · J̇_position; J̇_z]`, from the derivatives already in
/// `data` (after [`jacobian_time_derivatives`]).
pub fn pose_jacobian_dot(data: &mut Data, position_scale: f64) -> &DMatrix<f64> {
    stack_pose(
        &data.jacobian_dot,
        &data.jacobian_z_dot,
        position_scale,
        &mut data.pose_jacobian_dot,
    );
    &data.pose_jacobian_dot
}
