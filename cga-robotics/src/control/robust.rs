//! The robust variant of the paper's super-twisting controller: the same block-control law,
//! with the pseudo-inverse's damping scheduled on the pose Jacobian's conditioning, a bounded
//! virtual control and a boundary layer on the discontinuous terms.
//!
//! `docs/model.md` (section "Why super-twisting runs diverge") gives the cause it answers:
//! the runs that diverge drive the wrist through `q5 = 0`, where the pose Jacobian loses
//! rank; with the paper controller's fixed `λ = 10⁻³` the damped pseudo-inverse amplifies by
//! up to `1/(2λ) = 500`, the virtual control `x3,ref` and its unknown rate `ΔJ` jump by
//! hundreds of rad/s, and the super-twisting term answers with hundreds of N·m. Here:
//!
//! * **conditioning**: `σ_r`, the `r`-th singular value of the pose Jacobian
//!   (`r = min(n, 5)`, the pose's rank), each step; below `ε` the damping grows to
//!   `λ² = λ0² + λ_max² (1 − (σ_r/ε)²)` (the numerically filtered damped least squares of
//!   Maciejewski and Klein), so `J⁺` stays below `1/(2 λ_max)`;
//! * **bounded virtual control**: `x3,ref` (and with it `δJ`) is scaled down to
//!   `‖x3,ref‖∞ ≤ max_rate`;
//! * **boundary layer**: `sign(s)` becomes `sat(s/φ)` in both super-twisting terms, which
//!   removes the 1 kHz switching of the discrete sign (the chattering) inside `|s| < φ`.
//!
//! With effort limits ([`Controller::set_effort_limits`]) it saturates like the other
//! controllers and stops integrating `μ` into a saturated joint's limit.

use super::block_super_twisting::sign;
use super::limits::Saturation;
use super::{Controller, EffortLimitError, PoseKinematics, Reference, StepInfo};
use crate::model::{check_len, Model};
use crate::rnea::rnea_from_kinematics;
use nalgebra::{DMatrix, DVector, Matrix6, Vector6};
use serde::{Deserialize, Serialize};

/// The gains of [`RobustSuperTwisting`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobustGains {
    /// `k1`: the first block's gain per pose entry (1/s), as in the paper.
    pub k1: [f64; 6],
    /// `σ`: the gain of `|s|^ρ sat(s/φ)`.
    pub sigma: f64,
    /// `ρ`: the exponent.
    pub rho: f64,
    /// `Σ`: the gain of the integral term, `μ̇ = −Σ sat(s/φ)`.
    pub big_sigma: f64,
    /// `λ0`: the damping of the pseudo-inverse away from a rank drop.
    pub lambda: f64,
    /// `λ_max`: the damping added at a rank drop (`σ_r = 0`).
    pub lambda_max: f64,
    /// `ε`: the singular value below which the damping grows (pose units per joint unit).
    pub sigma_threshold: f64,
    /// The bound on `‖x3,ref‖∞` (rad/s).
    pub max_rate: f64,
    /// `φ`: the boundary layer's width on `s` (rad/s); 0 keeps `sign(s)`.
    pub boundary_layer: f64,
}

impl Default for RobustGains {
    /// The paper's `k1`, `σ`, `ρ` and `λ0`; `Σ = 30` (above twice the 15 rad/s³ rate of the
    /// sweep's largest disturbance, which the paper's `Σ = 6` is not); `λ_max = 0.05`,
    /// `ε = 0.05`, `max_rate = 10` rad/s (the paper arm's velocity limit), `φ = 0.005` rad/s.
    fn default() -> Self {
        RobustGains {
            k1: [7.0, 7.0, 5.0, 21.0, 22.0, 24.0],
            sigma: 80.0,
            rho: 0.5,
            big_sigma: 30.0,
            lambda: 1e-3,
            lambda_max: 0.05,
            sigma_threshold: 0.05,
            max_rate: 10.0,
            boundary_layer: 0.005,
        }
    }
}

/// The `r`-th singular value (`r = min(n, 5)`) of a 6×n pose Jacobian whose last three rows
/// are the rates of the unit direction `d`: the square root of an eigenvalue of
/// `J Jᵀ + c d̂ d̂ᵀ` with `d̂ = (0, 0, 0, d)`, which fills the direction `J` never has
/// (`dᵀ ḋ = 0`) with `c` above every other eigenvalue. Fixed-size, no allocation.
pub fn pose_singular_value(j: &DMatrix<f64>, direction: &[f64; 3]) -> f64 {
    let n = j.ncols();
    let mut m = Matrix6::<f64>::zeros();
    for a in 0..6 {
        for b in 0..=a {
            let mut s = 0.0;
            for c in 0..n {
                s += j[(a, c)] * j[(b, c)];
            }
            m[(a, b)] = s;
            m[(b, a)] = s;
        }
    }
    let c = 1.0 + m.trace();
    for a in 0..3 {
        for b in 0..3 {
            m[(3 + a, 3 + b)] += c * direction[a] * direction[b];
        }
    }
    if !m.iter().all(|x| x.is_finite()) {
        return f64::NAN;
    }
    let mut ev: [f64; 6] = m.symmetric_eigenvalues().into();
    ev.sort_by(|a, b| b.total_cmp(a));
    ev[n.min(5)].max(0.0).sqrt()
}

#[inline]
fn sat(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}

/// The robust super-twisting pose controller (the cause it answers: `docs/model.md`, "Why
/// super-twisting runs diverge"):
/// `τ = M(δJ + u1) + C q̇ + g`, `u1 = −σ |s|^ρ sat(s/φ) + μ`, `μ̇ = −Σ sat(s/φ)`,
/// `s = q̇ − x3,ref`, with `J⁺` damped on the conditioning and `x3,ref` bounded.
/// [`Controller::step`] does not allocate.
///
/// ```
/// use cga_robotics::control::{Controller, Reference, RobustGains, RobustSuperTwisting};
/// use cga_robotics::model::Model;
///
/// let model = Model::paper_arm();
/// let mut ctl = RobustSuperTwisting::new(&model, RobustGains::default(), Reference::paper());
/// ctl.set_effort_limits(&[10.0; 5]).unwrap();
/// let tau = ctl.step(0.0, &[0.19, 1.34, 0.25, 1.45, 1.0], &[0.0; 5], 1e-3);
/// assert!(tau.iter().all(|t| t.abs() <= 10.0));
/// assert!(ctl.x3_ref().iter().all(|v| v.abs() <= 10.0 + 1e-12));
/// ```
#[derive(Debug, Clone)]
pub struct RobustSuperTwisting {
    kin: PoseKinematics,
    gains: RobustGains,
    reference: Reference,
    info: StepInfo,
    sigma_r: f64,
    damping: f64,
    x3_ref: DVector<f64>,
    delta_j: DVector<f64>,
    s: DVector<f64>,
    mu: DVector<f64>,
    u: DVector<f64>,
    tau: DVector<f64>,
    sat: Saturation,
}

impl RobustSuperTwisting {
    /// A controller for `model` (the nominal model) with `gains`, tracking `reference`.
    pub fn new(model: &Model, gains: RobustGains, reference: Reference) -> Self {
        let n = model.nq();
        RobustSuperTwisting {
            kin: PoseKinematics::new(model, gains.lambda),
            gains,
            reference,
            info: StepInfo::default(),
            sigma_r: f64::NAN,
            damping: f64::NAN,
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
    pub fn gains(&self) -> &RobustGains {
        &self.gains
    }

    /// The reference.
    pub fn reference(&self) -> &Reference {
        &self.reference
    }

    /// The bounded virtual control `x3,ref` of the last step.
    pub fn x3_ref(&self) -> &[f64] {
        self.x3_ref.as_slice()
    }

    /// The pose Jacobian's `r`-th singular value at the last step ([`pose_singular_value`]).
    pub fn conditioning(&self) -> f64 {
        self.sigma_r
    }

    /// The damping `λ` of the last step's pseudo-inverse.
    pub fn damping(&self) -> f64 {
        self.damping
    }
}

impl Controller for RobustSuperTwisting {
    fn name(&self) -> &'static str {
        "robust-super-twisting"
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
        let r = self.reference.eval(t);
        self.kin.fill_info(&mut self.info, t, &r);
        // the damping scheduled on the conditioning
        let p = &self.kin.pose;
        self.sigma_r = pose_singular_value(self.kin.data.pose_jacobian(), &[p[3], p[4], p[5]]);
        self.damping = g.lambda;
        if self.sigma_r < g.sigma_threshold {
            let x = self.sigma_r / g.sigma_threshold;
            self.damping =
                (g.lambda * g.lambda + g.lambda_max * g.lambda_max * (1.0 - x * x)).sqrt();
            self.kin
                .pinv
                .factor_with(self.kin.data.pose_jacobian(), self.damping);
        }
        let k1 = Vector6::from(g.k1);
        // the virtual control, bounded
        let eps = self.kin.pose - r.x;
        let w1 = -k1.component_mul(&eps) + r.xd;
        self.kin.pinv_apply(&w1, &mut self.x3_ref);
        let peak = self.x3_ref.amax();
        let scale = if peak > g.max_rate {
            g.max_rate / peak
        } else {
            1.0
        };
        self.x3_ref *= scale;
        for ((s, &v), &v_ref) in self.s.iter_mut().zip(qd).zip(self.x3_ref.iter()) {
            *s = v - v_ref;
        }
        // the known part of its rate, scaled alike
        let eps_dot = self.kin.pose_rate(qd) - r.xd;
        let w2 = -k1.component_mul(&eps_dot) + r.xdd;
        self.kin.pinv_apply(&w2, &mut self.delta_j);
        self.delta_j *= scale;
        let switch = |s: f64| {
            if g.boundary_layer > 0.0 {
                sat(s / g.boundary_layer)
            } else {
                sign(s)
            }
        };
        for i in 0..n {
            let s = self.s[i];
            let u1 = -g.sigma * s.abs().powf(g.rho) * switch(s) + self.mu[i];
            self.u[i] = self.delta_j[i] + u1;
        }
        let tau = rnea_from_kinematics(&self.kin.model, &mut self.kin.data, qd, self.u.as_slice());
        self.tau.copy_from(tau);
        self.sat.apply(self.tau.as_mut_slice());
        for i in 0..n {
            let d = -g.big_sigma * switch(self.s[i]) * dt;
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
