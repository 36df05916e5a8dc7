//! A computed-torque task-space PD controller: the baseline the super-twisting law is
//! compared with.

use super::limits::Saturation;
use super::{Controller, EffortLimitError, PoseKinematics, Reference, StepInfo, POSITION_SCALE};
use crate::jacobian::{jacobian_time_derivatives, pose_jacobian_dot};
use crate::model::{check_len, Model};
use crate::rnea::rnea_from_kinematics;
use nalgebra::{DVector, Vector6};
use serde::{Deserialize, Serialize};

/// The gains of [`ComputedTorquePd`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PdGains {
    /// `k_p` per pose entry (1/s²).
    pub kp: [f64; 6],
    /// `k_d` per pose entry (1/s).
    pub kd: [f64; 6],
    /// `λ`: the damping of the pseudo-inverse.
    pub lambda: f64,
}

impl Default for PdGains {
    /// Critically damped at 20 rad/s on every pose entry: `k_p = 400`, `k_d = 40`;
    /// `λ = 1e-3`.
    fn default() -> Self {
        PdGains {
            kp: [400.0; 6],
            kd: [40.0; 6],
            lambda: 1e-3,
        }
    }
}

/// Computed torque with a task-space PD:
/// `q̈_ref = J⁺(ẍ_ref − k_d (J q̇ − ẋ_ref) − k_p ε1 − J̇ q̇)`, `τ = M q̈_ref + C q̇ + g`.
///
/// [`Controller::sliding_variable`] reports the joint-velocity error `q̇ − J⁺ ẋ_ref`;
/// [`Controller::integral_state`] is zero. No allocation per step.
#[derive(Debug, Clone)]
pub struct ComputedTorquePd {
    kin: PoseKinematics,
    gains: PdGains,
    reference: Reference,
    info: StepInfo,
    qdd_ref: DVector<f64>,
    qd_ref: DVector<f64>,
    s: DVector<f64>,
    zeros: DVector<f64>,
    tau: DVector<f64>,
    sat: Saturation,
}

impl ComputedTorquePd {
    /// A controller for `model` with `gains`, tracking `reference`.
    pub fn new(model: &Model, gains: PdGains, reference: Reference) -> Self {
        let n = model.nq();
        ComputedTorquePd {
            kin: PoseKinematics::new(model, gains.lambda),
            gains,
            reference,
            info: StepInfo::default(),
            qdd_ref: DVector::zeros(n),
            qd_ref: DVector::zeros(n),
            s: DVector::zeros(n),
            zeros: DVector::zeros(n),
            tau: DVector::zeros(n),
            sat: Saturation::new(n),
        }
    }

    /// The gains.
    pub fn gains(&self) -> &PdGains {
        &self.gains
    }

    /// The reference.
    pub fn reference(&self) -> &Reference {
        &self.reference
    }
}

impl Controller for ComputedTorquePd {
    fn name(&self) -> &'static str {
        "computed-torque"
    }

    fn nq(&self) -> usize {
        self.kin.model.nq()
    }

    fn step(&mut self, t: f64, q: &[f64], qd: &[f64], _dt: f64) -> &[f64] {
        let n = self.nq();
        check_len("q", q, n);
        check_len("qd", qd, n);
        self.kin.update(q);
        let r = self.reference.eval(t);
        self.kin.fill_info(&mut self.info, t, &r);
        let kp = Vector6::from(self.gains.kp);
        let kd = Vector6::from(self.gains.kd);
        let eps = self.kin.pose - r.x;
        let eps_dot = self.kin.pose_rate(qd) - r.xd;
        // J̇ q̇
        let model = &self.kin.model;
        jacobian_time_derivatives(model, &mut self.kin.data, qd);
        let jd = pose_jacobian_dot(&mut self.kin.data, POSITION_SCALE);
        let mut jd_qd = Vector6::zeros();
        for (c, &qdc) in qd.iter().enumerate() {
            for row in 0..6 {
                jd_qd[row] += jd[(row, c)] * qdc;
            }
        }
        let w = r.xdd - kd.component_mul(&eps_dot) - kp.component_mul(&eps) - jd_qd;
        self.kin.pinv_apply(&w, &mut self.qdd_ref);
        self.kin.pinv_apply(&r.xd, &mut self.qd_ref);
        for ((s, &v), &v_ref) in self.s.iter_mut().zip(qd).zip(self.qd_ref.iter()) {
            *s = v - v_ref;
        }
        // τ = M q̈_ref + C q̇ + g: inverse dynamics
        let tau = rnea_from_kinematics(
            &self.kin.model,
            &mut self.kin.data,
            qd,
            self.qdd_ref.as_slice(),
        );
        self.tau.copy_from(tau);
        self.sat.apply(self.tau.as_mut_slice());
        self.tau.as_slice()
    }

    fn torques(&self) -> &[f64] {
        self.tau.as_slice()
    }

    fn info(&self) -> &StepInfo {
        &self.info
    }

    fn sliding_variable(&self) -> &[f64] {
        self.s.as_slice()
    }

    fn integral_state(&self) -> &[f64] {
        self.zeros.as_slice()
    }

    fn reset(&mut self) {
        self.s.fill(0.0);
        self.tau.fill(0.0);
        self.sat.reset();
        self.info = StepInfo::default();
    }

    fn set_effort_limits(&mut self, limits: &[f64]) -> Result<(), EffortLimitError> {
        self.sat.set(limits)
    }

    fn effort_limits(&self) -> &[f64] {
        self.sat.limits()
    }
}
