//! Pose controllers for the arm: the paper's block-control super-twisting law (section 4,
//! eqs. 19–26) and a computed-torque PD baseline, behind one [`Controller`] trait.
//!
//! # The pose
//!
//! The state `x1` of the paper is the **pose vector** (6 entries): the tool point `x'_p` in
//! **centimetres** and the unit direction of the orientation line `L'_p` (the tool z axis),
//! both from [`forward_kinematics`](crate::forward_kinematics::forward_kinematics()). Its
//! Jacobian is the 6×n [pose Jacobian](crate::jacobian::pose_jacobian) with the position rows
//! scaled by [`POSITION_SCALE`] (metres → cm). For the paper's 5-DOF arm it has rank 5: the
//! direction is a unit vector, so only two of its three rates are independent.
//!
//! # What the paper gets wrong, and what is done here instead
//!
//! * **`J⁻¹` does not exist** (eqs. 21, 23): `J` is 6×5. Both controllers use the damped
//!   pseudo-inverse `J⁺ = (JᵀJ + λ² I)⁻¹ Jᵀ` (λ = 1e-3 by default, in the pose's units), the
//!   Moore–Penrose inverse when `J` has full column rank and `λ → 0`, well-behaved near
//!   singularities. It is applied to vectors through a Cholesky factor of `JᵀJ + λ²I`
//!   ([`DampedPseudoInverse`]), never formed.
//! * **The sign of `μ̇`** (eq. 26): the paper prints `μ̇ = Σ sign(s)`, which pushes `s` away
//!   from zero. The super-twisting algorithm is `u1 = −σ |s|^ρ sign(s) + μ`,
//!   **`μ̇ = −Σ sign(s)`**.
//! * **The orientation reference** `L_ref = [0, 1, −1]` is not a unit vector, while the
//!   direction of `L'_p` always is: the reference is unreachable and the loop diverges. The
//!   reference direction is normalised ([`Reference::direction_unit`]): `(0, 1, −1)/√2`.
//! * **The initial state** is not given, and `q = 0` is singular (axes 1, 3, 5 coincide), so
//!   the paper cannot have started there with `J⁻¹`. The scenario starts at the exact inverse
//!   kinematics solution of the reference at `t = 0` ([`pose_ik`], from `docs/model.md`'s seed
//!   [`PAPER_IK_SEED_DEG`]) plus `0.2·(1, −1, 1, −1, 1)` rad, i.e.
//!   (10.731, 76.967, 14.432, 83.152, 57.027)°: about 12.2 cm and 33.6° off.
//! * `f = −M⁻¹(C x3 + g)` uses the full Coriolis matrix (the paper's `C = Vᵀ m V̇` misses the
//!   rotational part) and the full mass matrix; `τ = M(u0 + u1)` with `u0 = −f + δJ` is
//!   `τ = M(δJ + u1) + C q̇ + g`, computed in one Newton–Euler pass
//!   ([`rnea`](crate::rnea::rnea_from_kinematics) at `q̈ = δJ + u1`): neither `M` nor `M⁻¹`
//!   is formed.
//!
//! # The super-twisting law ([`SuperTwistingController`])
//!
//! With `ε1 = x1 − x1,ref` and the gains `k1` (one per pose entry):
//!
//! * virtual control (eq. 21): `x3,ref = J⁺(−k1 ε1 + ẋ1,ref)`;
//! * sliding variable (second block): `s = ε2 = x3 − x3,ref`;
//! * known part of `ẋ3,ref` (eq. 23): `δJ = J⁺(−k1 (J x3 − ẋ1,ref) + ẍ1,ref)` (the rest, the
//!   terms in `J̇⁺`, is the unknown `ΔJ` that the super-twisting term rejects);
//! * torque (eqs. 25–26): `τ = M(u0 + u1)`, `M u0 = C q̇ + g + M δJ`,
//!   `u1 = −σ |s|^ρ sign(s) + μ`, `μ̇ = −Σ sign(s)` (per joint, `μ` integrated with the step's
//!   `dt` after use: explicit Euler).
//!
//! # The computed-torque baseline ([`ComputedTorquePd`])
//!
//! `q̈_ref = J⁺(ẍ_ref − k_d (J q̇ − ẋ_ref) − k_p ε1 − J̇ q̇)`, `τ = M q̈_ref + C q̇ + g`.
//!
//! Both controllers own their [`Data`] workspace and every buffer they need:
//! [`Controller::step`] does not allocate, so they can run in a real-time robot loop.

mod block_super_twisting;
mod computed_torque;
mod limits;
mod robust;

pub use block_super_twisting::{SuperTwistingController, SuperTwistingGains};
pub use computed_torque::{ComputedTorquePd, PdGains};
pub use limits::EffortLimitError;
pub use robust::{pose_singular_value, RobustGains, RobustSuperTwisting};

use crate::forward_kinematics::forward_kinematics;
pub use crate::ik::IkError;
use crate::ik::{IkConfig, IkSolver, IkTarget};
use crate::jacobian::{jacobians_from_kinematics, pose_jacobian};
use crate::linalg::{cholesky_in_place, cholesky_solve_in_place};
use crate::model::{Data, Model};
use nalgebra::{DMatrix, DVector, Unit, Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// Metres → the pose's position unit (centimetres, as in the paper).
pub const POSITION_SCALE: f64 = 100.0;

/// A closed-loop joint-torque controller: one call per control period.
///
/// The internals of the last step (pose, reference, errors, the sliding variable and the
/// integral state) stay readable until the next call, for recording.
pub trait Controller: Send {
    /// A short name (`"super-twisting"`, `"computed-torque"`).
    fn name(&self) -> &'static str;

    /// The number of joints.
    fn nq(&self) -> usize;

    /// The joint torques (N·m, N for prismatic joints) for the measured state `q`, `qd` at
    /// time `t` (s); `dt` is the time until the next call (integrates internal states).
    ///
    /// # Panics
    ///
    /// If `q` or `qd` does not have [`Controller::nq`] entries.
    fn step(&mut self, t: f64, q: &[f64], qd: &[f64], dt: f64) -> &[f64];

    /// The torques of the last [`Controller::step`].
    fn torques(&self) -> &[f64];

    /// The pose, reference and errors of the last step.
    fn info(&self) -> &StepInfo;

    /// The sliding variable `s = q̇ − x3,ref` of the last step (for the computed-torque
    /// controller, the joint-velocity error `q̇ − J⁺ ẋ_ref`).
    fn sliding_variable(&self) -> &[f64];

    /// The super-twisting integral state `μ` after the last step (zeros for a controller
    /// without one).
    fn integral_state(&self) -> &[f64];

    /// Clears the internal states (`μ`) for a new run.
    fn reset(&mut self);

    /// Sets the actuator effort limits, one per joint (N·m, N for prismatic joints;
    /// `f64::INFINITY` for a joint without one). The torques of every later step are
    /// saturated to them, and an integral state (`μ`) is not integrated further in the
    /// direction of a joint's cut torque (anti-windup). Without a call, no limit.
    fn set_effort_limits(&mut self, limits: &[f64]) -> Result<(), EffortLimitError>;

    /// The effort limits (`f64::INFINITY` where none).
    fn effort_limits(&self) -> &[f64];
}

/// The pose, reference and errors of one controller step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepInfo {
    /// Time of the step (s).
    pub t: f64,
    /// The pose `x1`: tool point (cm) and unit direction of the tool line.
    pub pose: [f64; 6],
    /// The reference `x1,ref(t)`.
    pub pose_ref: [f64; 6],
    /// Its rate `ẋ1,ref(t)`.
    pub pose_ref_rate: [f64; 6],
    /// `ε1 = x1 − x1,ref`.
    pub error: [f64; 6],
    /// `|x_p − x_ref|` (cm).
    pub e_pos_cm: f64,
    /// The angle between the tool direction and the reference direction (degrees).
    pub e_ang_deg: f64,
}

/// The position error (cm) and the angle between two directions (degrees) of two poses.
pub fn pose_errors(pose: &[f64; 6], pose_ref: &[f64; 6]) -> (f64, f64) {
    let p = Vector3::new(pose[0], pose[1], pose[2]);
    let pr = Vector3::new(pose_ref[0], pose_ref[1], pose_ref[2]);
    let d = Vector3::new(pose[3], pose[4], pose[5]);
    let dr = Vector3::new(pose_ref[3], pose_ref[4], pose_ref[5]);
    ((p - pr).norm(), angle_deg(&d, &dr))
}

/// The angle between two directions in degrees (`atan2(|a × b|, a · b)`: accurate for small
/// angles).
pub fn angle_deg(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b)).to_degrees()
}

/// The pose of the arm as it stands in `data` after forward kinematics: tool point in cm and
/// the unit direction of the tool line.
pub fn pose_of(data: &Data) -> [f64; 6] {
    let x = data.tool_position() * POSITION_SCALE;
    let z = data.tool_z_axis();
    [x.x, x.y, x.z, z.x, z.y, z.z]
}

/// The pose reference: per axis `x_i(t) = c_i + a_i cos(ω_i t) + b_i sin(ω_i t)` (cm) and a
/// constant orientation (normalised before use).
///
/// The paper's (section 5): `x_ref = [7 cos 2t, 24, 14 + 5 sin 2t]` cm,
/// `L_ref = [0, 1, −1]` (normalised here to `(0, 1, −1)/√2`; see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reference {
    /// `c`: the centre of the path (cm).
    pub center: [f64; 3],
    /// `a`: the cosine amplitudes (cm).
    pub cos_amplitude: [f64; 3],
    /// `b`: the sine amplitudes (cm).
    pub sin_amplitude: [f64; 3],
    /// `ω`: the angular frequencies (rad/s).
    pub frequency: [f64; 3],
    /// The orientation reference: the direction of the tool line (any non-zero length).
    pub direction: [f64; 3],
}

impl Default for Reference {
    fn default() -> Self {
        Reference::paper()
    }
}

/// The reference and its first two derivatives at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSample {
    /// `x1,ref(t)`.
    pub x: Vector6<f64>,
    /// `ẋ1,ref(t)`.
    pub xd: Vector6<f64>,
    /// `ẍ1,ref(t)`.
    pub xdd: Vector6<f64>,
}

impl Reference {
    /// The paper's reference (section 5).
    pub fn paper() -> Reference {
        Reference {
            center: [0.0, 24.0, 14.0],
            cos_amplitude: [7.0, 0.0, 0.0],
            sin_amplitude: [0.0, 0.0, 5.0],
            frequency: [2.0, 2.0, 2.0],
            direction: [0.0, 1.0, -1.0],
        }
    }

    /// The unit orientation reference.
    pub fn direction_unit(&self) -> Vector3<f64> {
        Vector3::from(self.direction).normalize()
    }

    /// The reference and its derivatives at time `t`.
    pub fn eval(&self, t: f64) -> ReferenceSample {
        let mut x = Vector6::zeros();
        let mut xd = Vector6::zeros();
        let mut xdd = Vector6::zeros();
        for i in 0..3 {
            let w = self.frequency[i];
            let (s, c) = (w * t).sin_cos();
            let (a, b) = (self.cos_amplitude[i], self.sin_amplitude[i]);
            x[i] = self.center[i] + a * c + b * s;
            xd[i] = w * (-a * s + b * c);
            xdd[i] = -w * w * (a * c + b * s);
        }
        let d = self.direction_unit();
        x[3] = d.x;
        x[4] = d.y;
        x[5] = d.z;
        ReferenceSample { x, xd, xdd }
    }
}

/// `J⁺ v = (JᵀJ + λ²I)⁻¹ Jᵀ v` for a 6×n `J`, through a Cholesky factor kept in preallocated
/// buffers (no allocation after [`DampedPseudoInverse::new`]).
#[derive(Debug, Clone)]
pub struct DampedPseudoInverse {
    lambda: f64,
    jtj: DMatrix<f64>,
    chol: DMatrix<f64>,
}

impl DampedPseudoInverse {
    /// Buffers for `n` joints, damping `lambda`.
    pub fn new(n: usize, lambda: f64) -> Self {
        DampedPseudoInverse {
            lambda,
            jtj: DMatrix::zeros(n, n),
            chol: DMatrix::zeros(n, n),
        }
    }

    /// The damping λ.
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// Factors `JᵀJ + λ²I`. If it is singular (only possible with `λ = 0` at a singularity),
    /// a damping of `1e-12 · trace` is added instead of failing.
    pub fn factor(&mut self, j: &DMatrix<f64>) {
        self.factor_with(j, self.lambda);
    }

    /// Factors `JᵀJ + λ²I` with the damping `lambda` for this `J` only (a damping scheduled
    /// on the Jacobian's conditioning); [`DampedPseudoInverse::lambda`] is unchanged.
    pub fn factor_with(&mut self, j: &DMatrix<f64>, lambda: f64) {
        let n = self.jtj.nrows();
        let l2 = lambda * lambda;
        for a in 0..n {
            for b in 0..=a {
                let mut s = 0.0;
                for r in 0..j.nrows() {
                    s += j[(r, a)] * j[(r, b)];
                }
                self.jtj[(a, b)] = s;
                self.jtj[(b, a)] = s;
            }
            self.jtj[(a, a)] += l2;
        }
        if cholesky_in_place(&self.jtj, &mut self.chol).is_err() {
            let tr: f64 = (0..n).map(|a| self.jtj[(a, a)]).sum();
            let eps = 1e-12 * tr.max(f64::MIN_POSITIVE);
            for a in 0..n {
                self.jtj[(a, a)] += eps;
            }
            if cholesky_in_place(&self.jtj, &mut self.chol).is_err() {
                // Non-finite Jacobian: propagate NaN so the caller sees it.
                self.chol.fill(f64::NAN);
            }
        }
    }

    /// `out = J⁺ v` with the factor of the last [`DampedPseudoInverse::factor`] (same `J`).
    pub fn apply(&self, j: &DMatrix<f64>, v: &Vector6<f64>, out: &mut DVector<f64>) {
        for c in 0..out.len() {
            let mut s = 0.0;
            for r in 0..6 {
                s += j[(r, c)] * v[r];
            }
            out[c] = s;
        }
        cholesky_solve_in_place(&self.chol, out);
    }
}

/// The shared kinematic front end of both controllers: forward kinematics, the pose, the pose
/// Jacobian and its damped pseudo-inverse at the measured `q`.
#[derive(Debug, Clone)]
pub(crate) struct PoseKinematics {
    pub(crate) model: Model,
    pub(crate) data: Data,
    pub(crate) pinv: DampedPseudoInverse,
    pub(crate) pose: Vector6<f64>,
}

impl PoseKinematics {
    pub(crate) fn new(model: &Model, lambda: f64) -> Self {
        PoseKinematics {
            model: model.clone(),
            data: Data::new(model),
            pinv: DampedPseudoInverse::new(model.nq(), lambda),
            pose: Vector6::zeros(),
        }
    }

    /// FK, Jacobians, pose Jacobian (cm rows), pose, pseudo-inverse factor.
    pub(crate) fn update(&mut self, q: &[f64]) {
        forward_kinematics(&self.model, &mut self.data, q);
        jacobians_from_kinematics(&self.model, &mut self.data);
        pose_jacobian(&mut self.data, POSITION_SCALE);
        self.pose = Vector6::from(pose_of(&self.data));
        self.pinv.factor(self.data.pose_jacobian());
    }

    /// `out = J⁺ v`.
    pub(crate) fn pinv_apply(&self, v: &Vector6<f64>, out: &mut DVector<f64>) {
        self.pinv.apply(self.data.pose_jacobian(), v, out);
    }

    /// `J q̇`.
    pub(crate) fn pose_rate(&self, qd: &[f64]) -> Vector6<f64> {
        let j = self.data.pose_jacobian();
        let mut v = Vector6::zeros();
        for (c, &qdc) in qd.iter().enumerate() {
            for r in 0..6 {
                v[r] += j[(r, c)] * qdc;
            }
        }
        v
    }

    /// Fills `info` for time `t` and the reference sample.
    pub(crate) fn fill_info(&self, info: &mut StepInfo, t: f64, r: &ReferenceSample) {
        info.t = t;
        for i in 0..6 {
            info.pose[i] = self.pose[i];
            info.pose_ref[i] = r.x[i];
            info.pose_ref_rate[i] = r.xd[i];
            info.error[i] = self.pose[i] - r.x[i];
        }
        let (e_pos, e_ang) = pose_errors(&info.pose, &info.pose_ref);
        info.e_pos_cm = e_pos;
        info.e_ang_deg = e_ang;
    }
}

/// Inverse kinematics of a pose given as the controller sees it (tool point in cm, unit tool
/// direction) from `seed`: [`crate::ik`]'s damped least squares (within the joint limits) to
/// `1e-10` m and rad.
pub fn pose_ik(model: &Model, target: &[f64; 6], seed: &[f64]) -> Result<Vec<f64>, IkError> {
    let position = Vector3::new(target[0], target[1], target[2]) / POSITION_SCALE;
    let direction = Vector3::new(target[3], target[4], target[5]);
    let direction = Unit::try_new(direction, 1e-12).ok_or(IkError::NonFinite("target"))?;
    let mut solver = IkSolver::new(model, IkConfig::default());
    Ok(solver.solve(&IkTarget::pose(position, direction), seed)?.q)
}

/// The IK seed of `docs/model.md` for the paper's arm: (−0.728, 88.426, 2.973, 94.612, 45.567)°
/// (rounded; [`pose_ik`] refines it to the exact solution at `t = 0`).
pub const PAPER_IK_SEED_DEG: [f64; 5] = [-0.728, 88.426, 2.973, 94.612, 45.567];

/// The paper scenario's offset from the exact IK solution, `0.2·(1, −1, 1, −1, 1)` rad, for
/// `n` joints (alternating signs).
pub fn paper_offset(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| if i % 2 == 0 { 0.2 } else { -0.2 })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_derivatives_match_finite_differences() {
        let r = Reference::paper();
        let t = 0.37;
        let h = 1e-5;
        let (a, b, c) = (r.eval(t - h), r.eval(t), r.eval(t + h));
        for i in 0..6 {
            assert!(((c.x[i] - a.x[i]) / (2.0 * h) - b.xd[i]).abs() < 1e-6);
            assert!(((c.xd[i] - a.xd[i]) / (2.0 * h) - b.xdd[i]).abs() < 1e-6);
        }
        assert!((b.x.fixed_rows::<3>(3).norm() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn paper_ik_reproduces_model_md() {
        let model = Model::paper_arm();
        let r = Reference::paper().eval(0.0);
        let seed: Vec<f64> = PAPER_IK_SEED_DEG.iter().map(|d| d.to_radians()).collect();
        let q = pose_ik(&model, &r.x.into(), &seed).unwrap();
        let expected = [-0.728, 88.426, 2.973, 94.612, 45.567];
        for i in 0..5 {
            assert!((q[i].to_degrees() - expected[i]).abs() < 1e-3, "{q:?}");
        }
    }
}
