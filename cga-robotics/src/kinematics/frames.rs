//! Frames: the placement, velocity, classical acceleration and Jacobian of any named frame
//! of the model (every URDF link and joint), in Pinocchio's three references.
//!
//! A frame `f` is fixed to a body `b` at its pose `F_f` at `q = 0`, so in the current pose it
//! is the motor `P_b F_f` (`P_b` the body's placement). A body's motion is a screw bivector
//! in world axes about the origin, `V = (ω, v_o)`: its direction the angular velocity, its
//! moment `v_o` the velocity of the body point at the world origin. At the frame's origin
//! `p` the same motion moves with `v_p = v_o + ω × p`. The three references of a 6-vector
//! `[linear; angular]`:
//!
//! * [`ReferenceFrame::World`]: `[v_o; ω]`, the screw's own coordinates;
//! * [`ReferenceFrame::LocalWorldAligned`]: `[v_p; ω]`, at the frame's origin, world axes;
//! * [`ReferenceFrame::Local`]: `[Rᵀ v_p; Rᵀ ω]`, at the frame's origin, in the frame's axes.
//!
//! A Jacobian column is the screw axis `S'_j` of a joint that supports the body; the other
//! columns are zero. The classical acceleration adds `ω × v` (of the same reference) to the
//! linear part of the spatial acceleration, as Pinocchio's `getFrameClassicalAcceleration`.
//!
//! # Example
//!
//! ```
//! use cga_robotics::frames::{frame_jacobian, frame_placement, ReferenceFrame};
//! use cga_robotics::forward_kinematics::placements;
//! use cga_robotics::model::Model;
//! use nalgebra::{DMatrix, Vector3};
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/paper_arm.urdf");
//! let model = Model::from_urdf_tree_file(path, Vector3::new(0.0, -9.81, 0.0)).unwrap();
//! let mut data = model.data();
//! let q = [0.1, 1.2, 0.3, 1.4, 0.5];
//! placements(&model, &mut data, &q);
//! let tool = model.frame_id("tool").unwrap();
//! let pose = frame_placement(&model, &data, tool).to_isometry();
//! let mut j = DMatrix::zeros(6, model.nq());
//! frame_jacobian(&model, &mut data, tool, ReferenceFrame::LocalWorldAligned, &mut j);
//! # let _ = pose;
//! ```

use crate::cga::{Line, Motor};
use crate::forward_kinematics::motor_action;
use crate::model::{Data, Model};
use nalgebra::{DMatrix, Matrix3, Vector3, Vector6};

/// Where a frame quantity is expressed (Pinocchio's `ReferenceFrame`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ReferenceFrame {
    /// World axes, about the world origin (the screw's own coordinates).
    World,
    /// The frame's own axes, at its origin.
    Local,
    /// World axes, at the frame's origin.
    LocalWorldAligned,
}

impl std::str::FromStr for ReferenceFrame {
    type Err = String;

    /// `world`, `local` or `local_world_aligned` (Pinocchio's names, any case).
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "world" => Ok(ReferenceFrame::World),
            "local" => Ok(ReferenceFrame::Local),
            "local_world_aligned" => Ok(ReferenceFrame::LocalWorldAligned),
            _ => Err(format!(
                "unknown reference frame `{s}`: use world, local or local_world_aligned"
            )),
        }
    }
}

/// The frame `frame` in the pose of the last placements pass: `P_b F_f`.
///
/// # Panics
///
/// If `frame` is not a frame index of the model.
pub fn frame_placement(model: &Model, data: &Data, frame: usize) -> Motor {
    let f = &model.frames()[frame];
    match f.body {
        None => f.pose,
        Some(b) => data.placements[b] * f.pose,
    }
}

/// The frame's rotation and origin in the current pose.
fn rotation_origin(model: &Model, data: &Data, frame: usize) -> (Matrix3<f64>, Vector3<f64>) {
    let a = motor_action(&frame_placement(model, data, frame));
    (a.rotation, a.translation)
}

/// Checks and zeroes a frame Jacobian's `out`, brings the axes up to date, and gives the
/// frame's body, rotation and origin (`None` for a frame on the base: `out` stays zero).
fn prepare_jacobian(
    model: &Model,
    data: &mut Data,
    frame: usize,
    out: &mut DMatrix<f64>,
) -> Option<(usize, Matrix3<f64>, Vector3<f64>)> {
    let n = model.njoints();
    assert_eq!(out.shape(), (6, n), "out must be 6×{n}");
    data.ensure_axes(model);
    out.fill(0.0);
    let body = model.frames()[frame].body?;
    let (r, p) = rotation_origin(model, data, frame);
    Some((body, r, p))
}

/// A screw `(ω, v_o)` as `[linear; angular]` in `reference` for a frame with rotation `r` and
/// origin `p`.
#[inline]
fn express(
    s: &Line,
    r: &Matrix3<f64>,
    p: &Vector3<f64>,
    reference: ReferenceFrame,
) -> Vector6<f64> {
    let (w, vo) = (s.direction(), s.moment());
    let (lin, ang) = match reference {
        ReferenceFrame::World => (vo, w),
        ReferenceFrame::LocalWorldAligned => (vo + w.cross(p), w),
        ReferenceFrame::Local => (r.tr_mul(&(vo + w.cross(p))), r.tr_mul(&w)),
    };
    Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
}

/// The Jacobian of frame `frame` (6 × nq, `[linear; angular]`) in `reference`, from the
/// placements already in `data` (the axes are brought up to date), into `out`.
///
/// # Panics
///
/// If `frame` is not a frame index or `out` is not 6 × nq. A model with mimic joints has
/// its frames' Jacobians in the joint space only ([`Model::njoints`] columns).
pub fn frame_jacobian(
    model: &Model,
    data: &mut Data,
    frame: usize,
    reference: ReferenceFrame,
    out: &mut DMatrix<f64>,
) {
    let Some((body, r, p)) = prepare_jacobian(model, data, frame, out) else {
        return;
    };
    for j in model.supports(body) {
        out.column_mut(j)
            .copy_from(&express(&data.axes[j], &r, &p, reference));
    }
}

/// The time variation `J̇` of [`frame_jacobian`] for the rates of the last velocity pass
/// ([`forward_velocities`](crate::forward_kinematics::forward_velocities)), into `out`.
///
/// # Panics
///
/// As [`frame_jacobian`].
pub fn frame_jacobian_time_variation(
    model: &Model,
    data: &mut Data,
    frame: usize,
    reference: ReferenceFrame,
    out: &mut DMatrix<f64>,
) {
    let Some((body, r, p)) = prepare_jacobian(model, data, frame, out) else {
        return;
    };
    let v = data.velocities[body];
    let (wb, vb) = (v.direction(), v.moment());
    let pdot = vb + wb.cross(&p);
    for j in model.supports(body) {
        let (s, sd) = (data.axes[j], data.axes_dot[j]);
        let col = match reference {
            ReferenceFrame::World => express(&sd, &r, &p, reference),
            ReferenceFrame::LocalWorldAligned | ReferenceFrame::Local => {
                let (w, wd) = (s.direction(), sd.direction());
                // d/dt [v_o + ω × p; ω] with the frame origin moving at ṗ
                let lin = sd.moment() + wd.cross(&p) + w.cross(&pdot);
                if reference == ReferenceFrame::LocalWorldAligned {
                    Vector6::new(lin.x, lin.y, lin.z, wd.x, wd.y, wd.z)
                } else {
                    // d/dt (Rᵀ x) = Rᵀ (ẋ − ω_b × x)
                    let x = s.moment() + w.cross(&p);
                    let l = r.tr_mul(&(lin - wb.cross(&x)));
                    let a = r.tr_mul(&(wd - wb.cross(&w)));
                    Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
                }
            }
        };
        out.column_mut(j).copy_from(&col);
    }
}

/// The velocity `[linear; angular]` of frame `frame` in `reference`, from the body twists of
/// the last velocity pass
/// ([`forward_velocities`](crate::forward_kinematics::forward_velocities), or
/// [`forward_accelerations`]).
///
/// # Panics
///
/// If `frame` is not a frame index.
pub fn frame_velocity(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: ReferenceFrame,
) -> Vector6<f64> {
    let Some(body) = model.frames()[frame].body else {
        return Vector6::zeros();
    };
    let (r, p) = rotation_origin(model, data, frame);
    express(&data.velocities[body], &r, &p, reference)
}

/// The classical acceleration `[linear; angular]` of frame `frame` in `reference` (the
/// spatial acceleration plus `ω × v` in the linear part), from the last
/// [`forward_accelerations`].
///
/// # Panics
///
/// If `frame` is not a frame index.
pub fn frame_classical_acceleration(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: ReferenceFrame,
) -> Vector6<f64> {
    let Some(body) = model.frames()[frame].body else {
        return Vector6::zeros();
    };
    let (r, p) = rotation_origin(model, data, frame);
    let v = express(&data.velocities[body], &r, &p, reference);
    let mut a = express(&data.accelerations[body], &r, &p, reference);
    let w = Vector3::new(v[3], v[4], v[5]);
    let lin = Vector3::new(v[0], v[1], v[2]);
    let extra = w.cross(&lin);
    a[0] += extra.x;
    a[1] += extra.y;
    a[2] += extra.z;
    a
}

/// The body twists and spatial accelerations (world axes about the origin, no gravity) for
/// rates `qd` and accelerations `qdd`, from the placements already in `data`: what
/// [`frame_velocity`] and [`frame_classical_acceleration`] read.
///
/// # Panics
///
/// If `qd` or `qdd` does not have [`Model::njoints`] entries (a model with mimic joints
/// takes its joint-space rates here).
pub fn forward_accelerations(model: &Model, data: &mut Data, qd: &[f64], qdd: &[f64]) {
    let n = model.njoints();
    crate::model::check_len("qd", qd, n);
    crate::model::check_len("qdd", qdd, n);
    crate::rnea::rnea_pass(model, data, Some(qd), Some(qdd), false, false);
}
