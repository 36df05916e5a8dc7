//! The paper's block-control super-twisting pose controller (eqs. 19–26, corrected as the
//! [module documentation](super) says).

use super::limits::Saturation;
use super::{Controller, EffortLimitError, PoseKinematics, Reference, ReferenceSample, StepInfo};
use crate::model::{check_len, Model};
use crate::rnea::rnea_from_kinematics;
use nalgebra::{DVector, Vector6};
use serde::{Deserialize, Serialize};

/// The gains of [`SuperTwistingController`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuperTwistingGains {
    /// `k1`: the first block's gain per pose entry (x, y, z, dx, dy, dz), 1/s.
    pub k1: [f64; 6],
    /// `σ`: the gain of `|s|^ρ sign(s)`.
    pub sigma: f64,
    /// `ρ`: the exponent (0.5 for the standard super-twisting algorithm).
    pub rho: f64,
    /// `Σ`: the gain of the integral term, `μ̇ = −Σ sign(s)`.
    pub big_sigma: f64,
    /// `λ`: the damping of the pseudo-inverse `J⁺ = (JᵀJ + λ²I)⁻¹Jᵀ`.
    pub lambda: f64,
}

impl Default for SuperTwistingGains {
    /// The paper's gains (section 5): `k1 = [7, 7, 5, 21, 22, 24]`, `σ = 80`, `ρ = 0.5`,
    /// `Σ = 6`, and `λ = 1e-3`.
    fn default() -> Self {
        SuperTwistingGains {
            k1: [7.0, 7.0, 5.0, 21.0, 22.0, 24.0],
            sigma: 80.0,
            rho: 0.5,
            big_sigma: 6.0,
            lambda: 1e-3,
        }
    }
}

/// The block-control super-twisting pose controller: `τ = M(δJ + u1) + C q̇ + g`,
/// `u1 = −σ |s|^ρ sign(s) + μ`, `μ̇ = −Σ sign(s)`, `s = q̇ − J⁺(−k1 ε1 + ẋ1,ref)`.
///
/// Owns a copy of the (nominal) model, its workspace and every buffer: [`Controller::step`]
/// does not allocate.
///
/// ```
/// use cga_robotics::control::{Controller, Reference, SuperTwistingController, SuperTwistingGains};
/// use cga_robotics::model::Model;
///
/// let model = Model::paper_arm();
/// let mut ctl = SuperTwistingController::new(&model, SuperTwistingGains::default(), Reference::paper());
/// let q = [0.19, 1.34, 0.25, 1.45, 1.0];
/// let tau = ctl.step(0.0, &q, &[0.0; 5], 1e-3);
/// assert_eq!(tau.len(), 5);
/// assert!(ctl.info().e_pos_cm > 1.0);
/// ```
#[derive(Debug, Clone)]
pub struct SuperTwistingController {
    kin: PoseKinematics,
    gains: SuperTwistingGains,
    reference: Reference,
    info: StepInfo,
    x3_ref: DVector<f64>,
    delta_j: DVector<f64>,
    s: DVector<f64>,
    mu: DVector<f64>,
    u: DVector<f64>,
    tau: DVector<f64>,
    sat: Saturation,
}

impl SuperTwistingController {
    /// A controller for `model` (the nominal model it cancels) with `gains`, tracking
    /// `reference`; `μ = 0`.
    pub fn new(model: &Model, gains: SuperTwistingGains, reference: Reference) -> Self {
        let n = model.nq();
        SuperTwistingController {
            kin: PoseKinematics::new(model, gains.lambda),
            gains,
            reference,
            info: StepInfo::default(),
            x3_ref: DVector::zeros(n),
            delta_j: DVector::zeros(n),
            s: DVector::zeros(n),
            mu: DVector::zeros(n),
            u: DVector::zeros(n),
            tau: DVector::zeros(n),
            sat: Saturation::new(n),
        }
    }

    /// The gains.
    pub fn gains(&self) -> &SuperTwistingGains {
        &self.gains
    }

    /// The reference.
    pub fn reference(&self) -> &Reference {
        &self.reference
    }

    /// The virtual control `x3,ref` of the last step.
    pub fn x3_ref(&self) -> &[f64] {
        self.x3_ref.as_slice()
    }

    /// The known part `δJ` of `ẋ3,ref` of the last step.
    pub fn delta_j(&self) -> &[f64] {
        self.delta_j.as_slice()
    }
}

#[inline]
pub(super) fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl Controller for SuperTwistingController {
    fn name(&self) -> &'static str {
        "super-twisting"
    }

    fn nq(&self) -> usize {
        self.kin.model.nq()
    }

    fn step(&mut self, t: f64, q: &[f64], qd: &[f64], dt: f64) -> &[f64] {
        let n = self.nq();
        check_len("q", q, n);
        check_len("qd", qd, n);
        let g = &self.gains;
        self.kin.update(q);
        let r: ReferenceSample = self.reference.eval(t);
        self.kin.fill_info(&mut self.info, t, &r);
        let k1 = Vector6::from(g.k1);
        // virtual control (eq. 21) and the sliding variable
        let eps = self.kin.pose - r.x;
        let w1 = -k1.component_mul(&eps) + r.xd;
        self.kin.pinv_apply(&w1, &mut self.x3_ref);
        for ((s, &v), &v_ref) in self.s.iter_mut().zip(qd).zip(self.x3_ref.iter()) {
            *s = v - v_ref;
        }
        // known part of the virtual control's rate (eq. 23)
        let eps_dot = self.kin.pose_rate(qd) - r.xd;
        let w2 = -k1.component_mul(&eps_dot) + r.xdd;
        self.kin.pinv_apply(&w2, &mut self.delta_j);
        // super-twisting (eq. 26, with μ̇ = −Σ sign(s))
        for i in 0..n {
            let s = self.s[i];
            let u1 = -g.sigma * s.abs().powf(g.rho) * sign(s) + self.mu[i];
            self.u[i] = self.delta_j[i] + u1;
        }
        // τ = M(u0 + u1) = M(δJ + u1) + C q̇ + g (eq. 25): inverse dynamics at q̈ = δJ + u1
        let tau = rnea_from_kinematics(&self.kin.model, &mut self.kin.data, qd, self.u.as_slice());
        self.tau.copy_from(tau);
        self.sat.apply(self.tau.as_mut_slice());
        for i in 0..n {
            let d = -g.big_sigma * sign(self.s[i]) * dt;
            if self.sat.integrate(i, d) {
                self.mu[i] += d;
            }
        }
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
        self.mu.as_slice()
    }

    fn reset(&mut self) {
        self.mu.fill(0.0);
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
