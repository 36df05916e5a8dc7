//! Mimic joints: a thin layer that maps the model's coordinates (the independent joints) to
//! the positions of every chain joint, and the joint-space results back.
//!
//! A chain joint `j` that mimics joint `i` ([`crate::chain::Mimic`]) sits at
//! `q_j = m_j q_i + c_j`. Over all chain joints, `q_joint = S q + c` with `S` the
//! `n_joints × n_coordinates` matrix with one entry per row (1 for an independent joint in
//! its own column, `m_j` in the leader's column for a follower). As `S` is constant,
//! `q̇_joint = S q̇` and `q̈_joint = S q̈`, and by the chain rule:
//!
//! * Jacobians: `J = J_joint S` (and `J̇ = J̇_joint S`);
//! * the kinetic energy `½ q̇ᵀ (Sᵀ M_joint S) q̇`: `M = Sᵀ M_joint S`, and its Christoffel
//!   matrix `C = Sᵀ C_joint(S q̇) S` (the symbols transform as a tensor under a linear map);
//! * the potential: `g = Sᵀ g_joint`; inverse dynamics `τ = Sᵀ τ_joint(S q + c, S q̇, S q̈)`:
//!   the torque of a follower acts on its leader through `m`;
//! * forward dynamics: the joint-space equations `M_joint q̈_joint + h_joint = τ_joint + λ`
//!   hold with constraint forces `λ` that do no work on motions `S δq` (`Sᵀ λ = 0`); with
//!   `q̈_joint = S q̈` and `τ = Sᵀ τ_joint` they reduce to
//!   `(Sᵀ M_joint S) q̈ = τ − Sᵀ h_joint(S q + c, S q̇)`, solved by Cholesky.
//!
//! Each public algorithm of [`crate::kinematics`] and [`crate::dynamics`] starts with a
//! one-line hook that hands a model with mimic joints to the function of the same name here:
//! it expands the inputs into the joint-space workspace of [`Data`], runs the algorithm on the
//! joint-space model (which has no mimic joints, so the hook is a no-op there), and reduces
//! the results into the caller's [`Data`]. Without mimic joints nothing here runs.

use crate::cga::{Line, Point};
use crate::chain::Chain;
use crate::forward_dynamics::DynamicsError;
use crate::linalg::{cholesky_in_place, cholesky_solve_in_place, NotPositiveDefinite};
use crate::model::{check_len, Data, Model};
use nalgebra::{DMatrix, DVector};

/// The map `q_joint = S q + c` from the model's coordinates to the chain joints' positions.
#[derive(Debug, Clone, PartialEq)]
pub struct MimicMap {
    /// Per chain joint: its coordinate (its own, or its leader's), multiplier and offset.
    entries: Vec<(usize, f64, f64)>,
    /// The chain joint of each coordinate.
    coordinate_joints: Vec<usize>,
}

impl MimicMap {
    /// The map of a chain, `None` when no joint mimics another. The chain must be valid
    /// ([`Chain::validate`] checks that every leader is an independent joint of the chain).
    pub fn from_chain(chain: &Chain) -> Option<MimicMap> {
        if chain.joints.iter().all(|j| j.mimic.is_none()) {
            return None;
        }
        let coordinate_joints: Vec<usize> = (0..chain.joints.len())
            .filter(|&j| chain.joints[j].mimic.is_none())
            .collect();
        let coordinate_of = |name: &str| {
            coordinate_joints
                .iter()
                .position(|&j| chain.joints[j].name == name)
        };
        let mut entries = Vec::with_capacity(chain.joints.len());
        for (j, joint) in chain.joints.iter().enumerate() {
            entries.push(match &joint.mimic {
                None => (coordinate_of(&chain.joints[j].name)?, 1.0, 0.0),
                Some(m) => (coordinate_of(&m.joint)?, m.multiplier, m.offset),
            });
        }
        Some(MimicMap {
            entries,
            coordinate_joints,
        })
    }

    /// The number of coordinates (independent joints).
    #[must_use]
    pub fn n_coordinates(&self) -> usize {
        self.coordinate_joints.len()
    }

    /// The number of chain joints.
    #[must_use]
    pub fn n_joints(&self) -> usize {
        self.entries.len()
    }

    /// The chain joint (index) of each coordinate.
    #[must_use]
    pub fn coordinate_joints(&self) -> &[usize] {
        &self.coordinate_joints
    }

    /// Per chain joint: `(coordinate, multiplier, offset)`.
    #[must_use]
    pub fn entries(&self) -> &[(usize, f64, f64)] {
        &self.entries
    }

    /// `out = S q + c` (positions).
    pub fn expand_positions(&self, q: &[f64], out: &mut [f64]) {
        for (o, &(k, m, c)) in out.iter_mut().zip(&self.entries) {
            *o = m * q[k] + c;
        }
    }

    /// `out = S v` (rates, accelerations).
    pub fn expand_rates(&self, v: &[f64], out: &mut [f64]) {
        for (o, &(k, m, _)) in out.iter_mut().zip(&self.entries) {
            *o = m * v[k];
        }
    }

    /// `out = Sᵀ v` (torques, gravity).
    pub fn reduce_vector(&self, v: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|x| *x = 0.0);
        for (&x, &(k, m, _)) in v.iter().zip(&self.entries) {
            out[k] += m * x;
        }
    }

    /// `out = a S` (Jacobians: columns combined).
    pub fn reduce_columns(&self, a: &DMatrix<f64>, out: &mut DMatrix<f64>) {
        out.fill(0.0);
        for (j, &(k, m, _)) in self.entries.iter().enumerate() {
            for r in 0..a.nrows() {
                out[(r, k)] += m * a[(r, j)];
            }
        }
    }

    /// `out = Sᵀ a S` (mass and Coriolis matrices).
    pub fn reduce_square(&self, a: &DMatrix<f64>, out: &mut DMatrix<f64>) {
        out.fill(0.0);
        for (i, &(ki, mi, _)) in self.entries.iter().enumerate() {
            for (j, &(kj, mj, _)) in self.entries.iter().enumerate() {
                out[(ki, kj)] += mi * mj * a[(i, j)];
            }
        }
    }

    fn reduce_points(&self, a: &[Point], out: &mut [Point]) {
        out.iter_mut().for_each(|x| *x = Point::zero());
        for (&p, &(k, m, _)) in a.iter().zip(&self.entries) {
            out[k] = out[k] + p * m;
        }
    }

    fn reduce_lines(&self, a: &[Line], out: &mut [Line]) {
        out.iter_mut().for_each(|x| *x = Line::zero());
        for (&l, &(k, m, _)) in a.iter().zip(&self.entries) {
            out[k] = out[k] + l * m;
        }
    }
}

/// The mimic part of a [`Model`]: the map and the joint-space model (every chain joint a
/// coordinate) the algorithms run on.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MimicModel {
    pub(crate) map: MimicMap,
    pub(crate) joint_model: Model,
}

/// The mimic part of a [`Data`]: the joint-space workspace and input buffers.
#[derive(Debug, Clone)]
pub(crate) struct MimicData {
    data: Data,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    vector: DVector<f64>,
}

/// The workspace of a model with mimic joints: per-body buffers sized for the chain joints,
/// per-coordinate ones for the coordinates, and the joint-space workspace.
pub(crate) fn new_data(mm: &MimicModel) -> Data {
    let nj = mm.map.n_joints();
    let n = mm.map.n_coordinates();
    let mut d = Data::new(&mm.joint_model);
    d.nq = n;
    d.point_jacobian = vec![Point::zero(); n];
    d.line_jacobian = vec![Line::zero(); n];
    d.point_jacobian_dot = vec![Point::zero(); n];
    d.line_jacobian_dot = vec![Line::zero(); n];
    for (m, rows) in [
        (&mut d.jacobian, 6),
        (&mut d.jacobian_z, 3),
        (&mut d.pose_jacobian, 6),
        (&mut d.jacobian_dot, 6),
        (&mut d.jacobian_z_dot, 3),
        (&mut d.pose_jacobian_dot, 6),
        (&mut d.mass_matrix, n),
        (&mut d.coriolis, n),
        (&mut d.cholesky, n),
    ] {
        *m = DMatrix::zeros(rows, n);
    }
    for v in [
        &mut d.tau,
        &mut d.gravity_torques,
        &mut d.coriolis_qd,
        &mut d.qdd,
        &mut d.rhs,
    ] {
        *v = DVector::zeros(n);
    }
    d.mimic = Some(Box::new(MimicData {
        data: Data::new(&mm.joint_model),
        q: vec![0.0; nj],
        qd: vec![0.0; nj],
        qdd: vec![0.0; nj],
        vector: DVector::zeros(nj),
    }));
    d
}

/// Runs `f` with the caller's workspace and its joint-space part.
fn split<R>(data: &mut Data, f: impl FnOnce(&mut Data, &mut MimicData) -> R) -> R {
    let mut md = data
        .mimic
        .take()
        .expect("this Data was not made for this Model (Data::new(&model)): it has no mimic part");
    let r = f(data, &mut md);
    data.mimic = Some(md);
    r
}

fn copy_kinematics(outer: &mut Data, inner: &Data) {
    outer.joint_motors.copy_from_slice(&inner.joint_motors);
    outer.placements.copy_from_slice(&inner.placements);
    outer
        .placement_lanes
        .copy_from_slice(&inner.placement_lanes);
    outer.axes.copy_from_slice(&inner.axes);
    outer.axis_rows.copy_from_slice(&inner.axis_rows);
    outer.coms.copy_from_slice(&inner.coms);
    outer.tool_motor = inner.tool_motor;
    outer.tool_point = inner.tool_point;
    outer.tool_line = inner.tool_line;
    // Everything above is current: the lazy passes of the outer workspace have nothing to do.
    outer.fk_generation = inner.fk_generation;
    outer.tool_generation = inner.fk_generation;
    outer.axes_generation = inner.fk_generation;
    outer.coms_generation = inner.fk_generation;
}

fn copy_velocities(outer: &mut Data, inner: &Data) {
    outer.velocities.copy_from_slice(&inner.velocities);
    outer.axes_dot.copy_from_slice(&inner.axes_dot);
}

/// [`crate::forward_kinematics::forward_kinematics`] with mimic joints.
pub(crate) fn forward_kinematics(mm: &MimicModel, data: &mut Data, q: &[f64]) {
    check_len("q", q, mm.map.n_coordinates());
    split(data, |outer, md| {
        mm.map.expand_positions(q, &mut md.q);
        crate::forward_kinematics::forward_kinematics_full(&mm.joint_model, &mut md.data, &md.q);
        copy_kinematics(outer, &md.data);
    });
}

/// [`crate::forward_kinematics::forward_velocities`] with mimic joints.
pub(crate) fn forward_velocities(mm: &MimicModel, data: &mut Data, qd: &[f64]) {
    check_len("qd", qd, mm.map.n_coordinates());
    split(data, |outer, md| {
        mm.map.expand_rates(qd, &mut md.qd);
        crate::forward_kinematics::forward_velocities(&mm.joint_model, &mut md.data, &md.qd);
        copy_velocities(outer, &md.data);
    });
}

/// [`crate::jacobian::jacobians_from_kinematics`] with mimic joints.
pub(crate) fn jacobians_from_kinematics<'d>(
    mm: &MimicModel,
    data: &'d mut Data,
) -> &'d DMatrix<f64> {
    split(data, |outer, md| {
        crate::jacobian::jacobians_from_kinematics(&mm.joint_model, &mut md.data);
        let inner = &md.data;
        mm.map
            .reduce_points(&inner.point_jacobian, &mut outer.point_jacobian);
        mm.map
            .reduce_lines(&inner.line_jacobian, &mut outer.line_jacobian);
        mm.map.reduce_columns(&inner.jacobian, &mut outer.jacobian);
        mm.map
            .reduce_columns(&inner.jacobian_z, &mut outer.jacobian_z);
    });
    &data.jacobian
}

/// [`crate::jacobian::jacobian_time_derivatives`] with mimic joints.
pub(crate) fn jacobian_time_derivatives<'d>(
    mm: &MimicModel,
    data: &'d mut Data,
    qd: &[f64],
) -> &'d DMatrix<f64> {
    check_len("qd", qd, mm.map.n_coordinates());
    split(data, |outer, md| {
        mm.map.expand_rates(qd, &mut md.qd);
        crate::jacobian::jacobian_time_derivatives(&mm.joint_model, &mut md.data, &md.qd);
        let inner = &md.data;
        copy_velocities(outer, inner);
        mm.map
            .reduce_points(&inner.point_jacobian_dot, &mut outer.point_jacobian_dot);
        mm.map
            .reduce_lines(&inner.line_jacobian_dot, &mut outer.line_jacobian_dot);
        mm.map
            .reduce_columns(&inner.jacobian_dot, &mut outer.jacobian_dot);
        mm.map
            .reduce_columns(&inner.jacobian_z_dot, &mut outer.jacobian_z_dot);
    });
    &data.jacobian_dot
}

/// [`crate::crba::crba_from_kinematics`] with mimic joints.
pub(crate) fn crba_from_kinematics<'d>(mm: &MimicModel, data: &'d mut Data) -> &'d DMatrix<f64> {
    split(data, |outer, md| {
        let m = crate::crba::crba_from_kinematics(&mm.joint_model, &mut md.data);
        mm.map.reduce_square(m, &mut outer.mass_matrix);
    });
    &data.mass_matrix
}

/// [`crate::crba::mass_matrix_paper_form`] with mimic joints.
pub(crate) fn mass_matrix_paper_form(mm: &MimicModel, data: &Data, out: &mut DMatrix<f64>) {
    let n = mm.map.n_coordinates();
    assert_eq!(out.shape(), (n, n), "out must be {n}×{n}");
    let Some(md) = data.mimic.as_ref() else {
        panic!("this Data was not made for this Model (Data::new(&model)): it has no mimic part");
    };
    let nj = mm.map.n_joints();
    let mut full = DMatrix::zeros(nj, nj);
    crate::crba::mass_matrix_paper_form(&mm.joint_model, &md.data, &mut full);
    mm.map.reduce_square(&full, out);
}

/// [`crate::rnea::rnea_from_kinematics`] with mimic joints.
pub(crate) fn rnea_from_kinematics<'d>(
    mm: &MimicModel,
    data: &'d mut Data,
    qd: &[f64],
    qdd: &[f64],
    f_ext: Option<&[nalgebra::Vector6<f64>]>,
) -> &'d DVector<f64> {
    let n = mm.map.n_coordinates();
    check_len("qd", qd, n);
    check_len("qdd", qdd, n);
    split(data, |outer, md| {
        mm.map.expand_rates(qd, &mut md.qd);
        mm.map.expand_rates(qdd, &mut md.qdd);
        let (jm, jd) = (&mm.joint_model, &mut md.data);
        let tau = match f_ext {
            None => crate::rnea::rnea_from_kinematics(jm, jd, &md.qd, &md.qdd),
            Some(f) => crate::rnea::rnea_with_external_from_kinematics(jm, jd, &md.qd, &md.qdd, f),
        };
        mm.map
            .reduce_vector(tau.as_slice(), outer.tau.as_mut_slice());
        copy_velocities(outer, &md.data);
    });
    &data.tau
}

/// [`crate::rnea::nonlinear_effects_from_kinematics`] with mimic joints.
pub(crate) fn nonlinear_effects_from_kinematics(
    mm: &MimicModel,
    data: &mut Data,
    qd: &[f64],
    out: &mut DVector<f64>,
) {
    let n = mm.map.n_coordinates();
    check_len("qd", qd, n);
    assert_eq!(out.len(), n, "out must have {n} entries");
    split(data, |outer, md| {
        mm.map.expand_rates(qd, &mut md.qd);
        crate::rnea::nonlinear_effects_from_kinematics(
            &mm.joint_model,
            &mut md.data,
            &md.qd,
            &mut md.vector,
        );
        mm.map
            .reduce_vector(md.vector.as_slice(), out.as_mut_slice());
        copy_velocities(outer, &md.data);
    });
}

/// [`crate::gravity::gravity_from_kinematics`] with mimic joints.
pub(crate) fn gravity_from_kinematics<'d>(mm: &MimicModel, data: &'d mut Data) -> &'d DVector<f64> {
    split(data, |outer, md| {
        let g = crate::gravity::gravity_from_kinematics(&mm.joint_model, &mut md.data);
        mm.map
            .reduce_vector(g.as_slice(), outer.gravity_torques.as_mut_slice());
    });
    &data.gravity_torques
}

/// [`crate::coriolis::coriolis_matrix_from_kinematics`] with mimic joints.
pub(crate) fn coriolis_matrix_from_kinematics<'d>(
    mm: &MimicModel,
    data: &'d mut Data,
    qd: &[f64],
) -> &'d DMatrix<f64> {
    check_len("qd", qd, mm.map.n_coordinates());
    split(data, |outer, md| {
        mm.map.expand_rates(qd, &mut md.qd);
        let c =
            crate::coriolis::coriolis_matrix_from_kinematics(&mm.joint_model, &mut md.data, &md.qd);
        mm.map.reduce_square(c, &mut outer.coriolis);
        copy_velocities(outer, &md.data);
    });
    &data.coriolis
}

/// [`crate::coriolis::coriolis_times_qd_from_kinematics`] with mimic joints.
pub(crate) fn coriolis_times_qd_from_kinematics<'d>(
    mm: &MimicModel,
    data: &'d mut Data,
    qd: &[f64],
) -> &'d DVector<f64> {
    check_len("qd", qd, mm.map.n_coordinates());
    split(data, |outer, md| {
        mm.map.expand_rates(qd, &mut md.qd);
        let c = crate::coriolis::coriolis_times_qd_from_kinematics(
            &mm.joint_model,
            &mut md.data,
            &md.qd,
        );
        mm.map
            .reduce_vector(c.as_slice(), outer.coriolis_qd.as_mut_slice());
        copy_velocities(outer, &md.data);
    });
    &data.coriolis_qd
}

/// [`crate::forward_dynamics::forward_dynamics_from_kinematics`] with mimic joints: solves
/// `(Sᵀ M_joint S) q̈ = τ − Sᵀ h_joint` (see the [module documentation](self)).
pub(crate) fn forward_dynamics_from_kinematics<'d>(
    mm: &MimicModel,
    data: &'d mut Data,
    qd: &[f64],
    tau: &[f64],
    f_ext: Option<&[nalgebra::Vector6<f64>]>,
) -> Result<&'d DVector<f64>, DynamicsError> {
    let n = mm.map.n_coordinates();
    check_len("qd", qd, n);
    check_len("tau", tau, n);
    split(data, |outer, md| {
        let m = crate::crba::crba_from_kinematics(&mm.joint_model, &mut md.data);
        mm.map.reduce_square(m, &mut outer.mass_matrix);
        mm.map.expand_rates(qd, &mut md.qd);
        match f_ext {
            None => crate::rnea::nonlinear_effects_from_kinematics(
                &mm.joint_model,
                &mut md.data,
                &md.qd,
                &mut md.vector,
            ),
            Some(f) => {
                // h − Jᵀ f_ext: the inverse dynamics at zero acceleration
                md.qdd.fill(0.0);
                let h = crate::rnea::rnea_with_external_from_kinematics(
                    &mm.joint_model,
                    &mut md.data,
                    &md.qd,
                    &md.qdd,
                    f,
                );
                md.vector.copy_from(h);
            }
        }
        mm.map
            .reduce_vector(md.vector.as_slice(), outer.rhs.as_mut_slice());
        copy_velocities(outer, &md.data);
    });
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
