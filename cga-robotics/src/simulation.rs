//! Closed-loop simulation: a [`Controller`] driving the forward dynamics of a plant model.
//!
//! * **Plant**: `q̈ = M⁻¹(τ + τ_d − C q̇ − g) + a_d` of the plant [`Model`] (which may differ
//!   from the controller's nominal model: [`scaled_model`] scales masses and inertias),
//!   integrated with fixed-step RK4 (default) or explicit Euler, `plant_step ≤
//!   control_period` (the period is split into `⌈control_period / plant_step⌉` equal
//!   substeps).
//! * **Control**: at every `t_k = k · control_period` the controller sees the (optionally
//!   noisy) state and returns torques, held constant until `t_{k+1}` (zero-order hold).
//! * **Effort limits**: the controller's own ([`Controller::set_effort_limits`]; e.g. the
//!   URDF's `effort`, [`effort_limits`]) and [`SimulationOptions::torque_limit`]: for the run
//!   the controller is given the tighter of the two (so its anti-windup knows them) and the
//!   applied torque is cut to them. The record keeps them and every stretch of steps a
//!   joint's torque stood at its limit ([`RunRecord::saturation`]).
//! * **Disturbance**: `A sin(ω t + φ)` on every joint, as a joint acceleration `a_d` (rad/s²)
//!   or a joint torque `τ_d` (N·m), evaluated at every RK4 stage.
//! * **Measurement noise**: Gaussian on `q` and `q̇`, from a seeded generator
//!   ([`crate::rng::Rng`]): a run is reproducible from its seed.
//! * **Divergence**: a non-finite state or torque, a joint rate above `max_joint_rate`, or a
//!   singular mass matrix stop the run; the message goes into [`RunRecord::stopped`] and the
//!   samples computed so far are kept.
//!
//! The [`RunRecord`] gets one sample per controller step (including `t = 0` and the end):
//! the true state (not the noisy measurement), the applied torque, the true pose from forward
//! kinematics (cm), the reference, the errors (cm, degrees), `s`, `μ`, and the stick figure
//! (cm): the world origin (the base), each joint's frame origin in the current pose (a point
//! on its axis for a revolute joint), the tool point.

use crate::chain::Chain;
use crate::control::{pose_errors, pose_of, Controller, POSITION_SCALE};
use crate::forward_dynamics::{forward_dynamics, forward_dynamics_from_kinematics, DynamicsError};
use crate::forward_kinematics::forward_kinematics;
use crate::model::{Data, Model, ModelError};
use crate::record::{RunRecord, SampleRef, SaturationSpan};
use crate::rng::Rng;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The plant integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// Classical fourth-order Runge–Kutta.
    #[default]
    Rk4,
    /// Explicit Euler (for comparison only).
    Euler,
}

/// Where the disturbance enters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DisturbanceKind {
    /// No disturbance.
    #[default]
    None,
    /// A joint acceleration added to `q̈` (rad/s²).
    Acceleration,
    /// A joint torque added to `τ` (N·m).
    Torque,
}

/// The external disturbance `A sin(ω t + φ)`, the same on every joint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Disturbance {
    /// Where it enters.
    pub kind: DisturbanceKind,
    /// `A` (rad/s² or N·m).
    pub amplitude: f64,
    /// `ω` (rad/s).
    pub frequency: f64,
    /// `φ` (rad).
    pub phase: f64,
}

impl Default for Disturbance {
    /// None (with the robustness test's `ω = 3` rad/s ready).
    fn default() -> Self {
        Disturbance {
            kind: DisturbanceKind::None,
            amplitude: 0.0,
            frequency: 3.0,
            phase: 0.0,
        }
    }
}

impl Disturbance {
    /// The paper-style robustness test: `5 sin(3t)` rad/s² on every joint.
    pub fn acceleration_5_sin_3t() -> Self {
        Disturbance {
            kind: DisturbanceKind::Acceleration,
            amplitude: 5.0,
            frequency: 3.0,
            phase: 0.0,
        }
    }

    /// Its value at `t`.
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        match self.kind {
            DisturbanceKind::None => 0.0,
            _ => self.amplitude * (self.frequency * t + self.phase).sin(),
        }
    }
}

/// Gaussian measurement noise on the state the controller sees.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Noise {
    /// Standard deviation on `q` (rad).
    pub q_std: f64,
    /// Standard deviation on `q̇` (rad/s).
    pub qd_std: f64,
    /// The generator's seed.
    pub seed: u64,
}

impl Noise {
    /// Whether any noise is added.
    pub fn is_active(&self) -> bool {
        self.q_std > 0.0 || self.qd_std > 0.0
    }
}

/// How far `duration / control_period` may be from a whole number (in periods): far above
/// the rounding of the division, far below anything a user means.
const PERIOD_TOLERANCE: f64 = 1e-6;

/// Options of [`simulate`].
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationOptions {
    /// Simulated time (s).
    pub duration: f64,
    /// The controller period (s); default 1 ms.
    pub control_period: f64,
    /// The largest plant step (s), `≤ control_period`; default 1 ms.
    pub plant_step: f64,
    /// The plant integrator.
    pub integrator: Integrator,
    /// The external disturbance.
    pub disturbance: Disturbance,
    /// Measurement noise.
    pub noise: Noise,
    /// Torque limits: empty for none, one value for every joint, or one per joint (N·m).
    pub torque_limit: Vec<f64>,
    /// A joint rate above this (rad/s) counts as divergence.
    pub max_joint_rate: f64,
    /// Whether to record the stick figure (for the 3D figures).
    pub record_skeleton: bool,
    /// The bounds on the work of a run, checked before it starts.
    pub limits: WorkLimits,
}

/// Upper bounds on the work of one run, checked by [`SimulationOptions::validate`] before
/// anything runs: a run that would take hours or exhaust memory is refused with its figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkLimits {
    /// Plant integration steps (default 1e8: about ten minutes for the 5-joint arm with RK4).
    pub max_plant_steps: f64,
    /// Recorded samples (one per controller step; default 2e6).
    pub max_samples: f64,
    /// The record's estimated size in memory, bytes (default 1 GiB).
    pub max_record_bytes: f64,
}

impl Default for WorkLimits {
    fn default() -> Self {
        WorkLimits {
            max_plant_steps: 1e8,
            max_samples: 2e6,
            max_record_bytes: (1u64 << 30) as f64,
        }
    }
}

/// The work a run would take, from [`SimulationOptions::work`] (floats: they may be huge).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Work {
    /// Controller steps after `t = 0`.
    pub control_steps: f64,
    /// Plant steps per controller step.
    pub substeps: f64,
    /// Plant steps in all.
    pub plant_steps: f64,
    /// Samples recorded (`control_steps + 1`).
    pub samples: f64,
    /// Estimated size of the record in memory (bytes).
    pub record_bytes: f64,
}

impl Default for SimulationOptions {
    /// 10 s, 1 kHz control, 1 ms RK4 plant step, no disturbance, noise or saturation, joint
    /// rates above 200 rad/s count as divergence, skeleton recorded.
    fn default() -> Self {
        SimulationOptions {
            duration: 10.0,
            control_period: 1e-3,
            plant_step: 1e-3,
            integrator: Integrator::Rk4,
            disturbance: Disturbance::default(),
            noise: Noise::default(),
            torque_limit: Vec::new(),
            max_joint_rate: 200.0,
            record_skeleton: true,
            limits: WorkLimits::default(),
        }
    }
}

/// Invalid arguments of [`simulate`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// A vector has the wrong length.
    #[error("{what} has {got} entries, expected {expected}")]
    Length {
        /// Which vector.
        what: &'static str,
        /// The length required.
        expected: String,
        /// The length given.
        got: usize,
    },
    /// An option is out of range.
    #[error("{field}: {message}")]
    Invalid {
        /// The option.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The run would exceed a [`WorkLimits`] bound.
    #[error("{field}: {}", too_much_work_message(quantity, *value, *limit, hint))]
    TooMuchWork {
        /// The option to change.
        field: &'static str,
        /// What would be too large (`plant steps`, `samples`, `bytes of record`).
        quantity: &'static str,
        /// Its value for these options.
        value: f64,
        /// The limit.
        limit: f64,
        /// What to change.
        hint: String,
    },
}

/// The text of [`SimulationError::TooMuchWork`] after the field.
pub fn too_much_work_message(quantity: &str, value: f64, limit: f64, hint: &str) -> String {
    format!("the run would take {value:.3e} {quantity}, more than the limit of {limit:.0e}: {hint}")
}

/// The effort limits of a chain's coordinates (its joints that mimic no other, in order):
/// each joint's `effort` (N·m, N for prismatic joints); infinity for a joint without limits
/// or with an effort of 0 (a URDF's "not given").
pub fn effort_limits(chain: &Chain) -> Vec<f64> {
    chain
        .joints
        .iter()
        .filter(|j| j.mimic.is_none())
        .map(|j| match j.limits {
            Some(l) if l.effort > 0.0 && l.effort.is_finite() => l.effort,
            _ => f64::INFINITY,
        })
        .collect()
}

/// `model`'s chain with body masses scaled by `mass_scale` and inertias (about the centres
/// of mass) by `inertia_scale`: the plant of a model-mismatch test.
pub fn scaled_model(
    chain: &Chain,
    gravity: Vector3<f64>,
    mass_scale: f64,
    inertia_scale: f64,
) -> Result<Model, ModelError> {
    let mut c = chain.clone();
    for b in &mut c.bodies {
        b.mass *= mass_scale;
        b.inertia *= inertia_scale;
    }
    Model::from_chain(&c, gravity)
}

impl SimulationOptions {
    /// Checks the ranges (positive finite times, `plant_step ≤ control_period`, …).
    pub fn validate(&self, n: usize) -> Result<(), SimulationError> {
        let positive = |field: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(SimulationError::Invalid {
                    field,
                    message: format!("must be a positive finite number, got {v}"),
                })
            }
        };
        if !(self.duration.is_finite() && self.duration >= 0.0) {
            return Err(SimulationError::Invalid {
                field: "duration",
                message: format!("must be a finite number ≥ 0, got {}", self.duration),
            });
        }
        positive("control_period", self.control_period)?;
        positive("plant_step", self.plant_step)?;
        positive("max_joint_rate", self.max_joint_rate)?;
        if self.plant_step > self.control_period * (1.0 + 1e-12) {
            return Err(SimulationError::Invalid {
                field: "plant_step",
                message: format!(
                    "must not exceed control_period ({} s), got {} s",
                    self.control_period, self.plant_step
                ),
            });
        }
        let periods = self.duration / self.control_period;
        if self.duration > 0.0 && periods < 1.0 - PERIOD_TOLERANCE {
            return Err(SimulationError::Invalid {
                field: "duration",
                message: format!(
                    "{} s is shorter than one control period ({} s): the run would still \
                     last one period",
                    self.duration, self.control_period
                ),
            });
        }
        if periods.is_finite() && (periods - periods.round()).abs() > PERIOD_TOLERANCE {
            let (lo, hi) = (periods.floor(), periods.ceil());
            return Err(SimulationError::Invalid {
                field: "duration",
                message: format!(
                    "{} s is not a whole number of control periods ({} s): {periods} periods; \
                     use {} s or {} s",
                    self.duration,
                    self.control_period,
                    lo * self.control_period,
                    hi * self.control_period
                ),
            });
        }
        self.check_work(n)?;
        let d = &self.disturbance;
        for (field, v) in [
            ("disturbance.amplitude", d.amplitude),
            ("disturbance.frequency", d.frequency),
            ("disturbance.phase", d.phase),
        ] {
            if !v.is_finite() {
                return Err(SimulationError::Invalid {
                    field,
                    message: format!("must be finite, got {v}"),
                });
            }
        }
        for (field, v) in [
            ("noise.q_std", self.noise.q_std),
            ("noise.qd_std", self.noise.qd_std),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SimulationError::Invalid {
                    field,
                    message: format!("must be a finite number ≥ 0, got {v}"),
                });
            }
        }
        if !(self.torque_limit.is_empty() || self.torque_limit.len() == 1)
            && self.torque_limit.len() != n
        {
            return Err(SimulationError::Length {
                what: "torque_limit",
                expected: format!("0, 1 or {n}"),
                got: self.torque_limit.len(),
            });
        }
        if let Some(v) = self
            .torque_limit
            .iter()
            .find(|v| !(v.is_finite() && **v > 0.0))
        {
            return Err(SimulationError::Invalid {
                field: "torque_limit",
                message: format!("every limit must be a positive finite number, got {v}"),
            });
        }
        Ok(())
    }

    /// The number of plant substeps per control period.
    pub fn substeps(&self) -> usize {
        self.substeps_f64() as usize
    }

    fn substeps_f64(&self) -> f64 {
        ((self.control_period / self.plant_step) * (1.0 - 1e-12))
            .ceil()
            .max(1.0)
    }

    /// The number of controller steps after `t = 0` (after [`SimulationOptions::validate`],
    /// `duration / control_period`, a whole number).
    pub fn control_steps(&self) -> usize {
        self.control_steps_f64() as usize
    }

    fn control_steps_f64(&self) -> f64 {
        let x = self.duration / self.control_period;
        if (x - x.round()).abs() <= PERIOD_TOLERANCE {
            x.round().max(0.0)
        } else {
            x.ceil().max(0.0)
        }
    }

    /// The simulated time the run covers: `control_steps · control_period` (s).
    pub fn simulated_duration(&self) -> f64 {
        self.control_steps_f64() * self.control_period
    }

    /// The work these options ask of a run of an `n`-joint arm.
    pub fn work(&self, n: usize) -> Work {
        let control_steps = self.control_steps_f64();
        let substeps = self.substeps_f64();
        let samples = control_steps + 1.0;
        // five joint vectors, the fixed part, and the stick figure (with the Vec headers)
        let vec = 3.0 * 8.0 + 16.0;
        let mut per_sample = 5.0 * (vec + 8.0 * n as f64) + 16.0 * 8.0;
        if self.record_skeleton {
            per_sample += vec + 24.0 * (n as f64 + 2.0);
        }
        Work {
            control_steps,
            substeps,
            plant_steps: control_steps * substeps,
            samples,
            record_bytes: samples * per_sample,
        }
    }

    /// Checks [`SimulationOptions::work`] against [`SimulationOptions::limits`].
    fn check_work(&self, n: usize) -> Result<(), SimulationError> {
        let w = self.work(n);
        let l = &self.limits;
        if w.plant_steps > l.max_plant_steps {
            return Err(SimulationError::TooMuchWork {
                field: "plant_step",
                quantity: "plant steps",
                value: w.plant_steps,
                limit: l.max_plant_steps,
                hint: format!(
                    "{} controller steps of {:.3e} plant steps each; lengthen plant_step (now {} s) \
                     or shorten duration (now {} s)",
                    w.control_steps, w.substeps, self.plant_step, self.duration
                ),
            });
        }
        if w.samples > l.max_samples {
            return Err(SimulationError::TooMuchWork {
                field: "duration",
                quantity: "samples",
                value: w.samples,
                limit: l.max_samples,
                hint: format!(
                    "one per control period; lengthen control_period (now {} s) or shorten \
                     duration (now {} s)",
                    self.control_period, self.duration
                ),
            });
        }
        if w.record_bytes > l.max_record_bytes {
            return Err(SimulationError::TooMuchWork {
                field: "duration",
                quantity: "bytes of record in memory",
                value: w.record_bytes,
                limit: l.max_record_bytes,
                hint: format!(
                    "{} samples of {n} joints; lengthen control_period (now {} s) or shorten \
                     duration (now {} s)",
                    w.samples, self.control_period, self.duration
                ),
            });
        }
        Ok(())
    }
}

/// The plant's state derivative with the torque held and the disturbance at `t`.
struct Plant<'m> {
    model: &'m Model,
    data: Data,
    tau_total: Vec<f64>,
    disturbance: Disturbance,
    integrator: Integrator,
    /// `data` holds the forward kinematics of the next `accel` call's `q` (set after
    /// recording, consumed by the first RK4 stage).
    kinematics_ready: bool,
}

impl Plant<'_> {
    /// `q̈` at `(t, q, qd)` for the held torque `tau`, into `out`.
    fn accel(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        out: &mut [f64],
    ) -> Result<(), DynamicsError> {
        let d = self.disturbance.value(t);
        let (dtau, dacc) = match self.disturbance.kind {
            DisturbanceKind::Torque => (d, 0.0),
            DisturbanceKind::Acceleration => (0.0, d),
            DisturbanceKind::None => (0.0, 0.0),
        };
        for (tt, &t0) in self.tau_total.iter_mut().zip(tau) {
            *tt = t0 + dtau;
        }
        let qdd = if std::mem::take(&mut self.kinematics_ready) {
            forward_dynamics_from_kinematics(self.model, &mut self.data, qd, &self.tau_total)
        } else {
            forward_dynamics(self.model, &mut self.data, q, qd, &self.tau_total)
        }?;
        for (o, &a) in out.iter_mut().zip(qdd.iter()) {
            *o = a + dacc;
        }
        Ok(())
    }
}

/// Preallocated RK4 stage buffers.
struct Stages {
    kq: [Vec<f64>; 4],
    kv: [Vec<f64>; 4],
    q: Vec<f64>,
    v: Vec<f64>,
}

impl Stages {
    fn new(n: usize) -> Self {
        let z = || vec![0.0; n];
        Stages {
            kq: [z(), z(), z(), z()],
            kv: [z(), z(), z(), z()],
            q: z(),
            v: z(),
        }
    }
}

fn step_plant(
    plant: &mut Plant<'_>,
    st: &mut Stages,
    t: f64,
    h: f64,
    q: &mut [f64],
    qd: &mut [f64],
    tau: &[f64],
) -> Result<(), DynamicsError> {
    let n = q.len();
    match plant.integrator {
        Integrator::Euler => {
            plant.accel(t, q, qd, tau, &mut st.kv[0])?;
            for i in 0..n {
                q[i] += h * qd[i];
                qd[i] += h * st.kv[0][i];
            }
        }
        Integrator::Rk4 => {
            let offsets = [0.0, 0.5 * h, 0.5 * h, h];
            for (s, &c) in offsets.iter().enumerate() {
                if s == 0 {
                    st.q.copy_from_slice(q);
                    st.v.copy_from_slice(qd);
                } else {
                    for i in 0..n {
                        st.q[i] = q[i] + c * st.kq[s - 1][i];
                        st.v[i] = qd[i] + c * st.kv[s - 1][i];
                    }
                }
                st.kq[s].copy_from_slice(&st.v);
                let (q_s, v_s) = (&st.q, &st.v);
                plant.accel(t + c, q_s, v_s, tau, &mut st.kv[s])?;
            }
            for i in 0..n {
                q[i] +=
                    h / 6.0 * (st.kq[0][i] + 2.0 * st.kq[1][i] + 2.0 * st.kq[2][i] + st.kq[3][i]);
                qd[i] +=
                    h / 6.0 * (st.kv[0][i] + 2.0 * st.kv[1][i] + 2.0 * st.kv[2][i] + st.kv[3][i]);
            }
        }
    }
    Ok(())
}

/// The stick figure in cm: the world origin, each joint frame origin, the tool point (from
/// the kinematics in `data`).
pub fn skeleton_cm(model: &Model, data: &Data) -> Vec<[f64; 3]> {
    let mut pts = Vec::with_capacity(model.nq() + 2);
    skeleton_cm_into(model, data, &mut pts);
    pts
}

/// [`skeleton_cm`] into `pts` (cleared first), reusing its allocation.
pub fn skeleton_cm_into(model: &Model, data: &Data, pts: &mut Vec<[f64; 3]>) {
    pts.clear();
    pts.push([0.0, 0.0, 0.0]);
    for j in 0..model.nq() {
        let a = crate::forward_kinematics::motor_action(&data.placements()[j]);
        let p = crate::forward_kinematics::act_point(&a, &model.joint_origins()[j]);
        pts.push([
            p.e1 * POSITION_SCALE,
            p.e2 * POSITION_SCALE,
            p.e3 * POSITION_SCALE,
        ]);
    }
    let x = data.tool_position() * POSITION_SCALE;
    pts.push([x.x, x.y, x.z]);
}

fn first_non_finite(v: &[f64]) -> Option<usize> {
    v.iter().position(|x| !x.is_finite())
}

/// Runs the closed loop from `(q0, qd0)` for `opts.duration` and records it.
///
/// The controller is [`reset`](Controller::reset) first; for the run its effort limits are
/// the tighter of its own and `opts.torque_limit` (its own are restored after). Divergence
/// does not return an error: the record stops there with [`RunRecord::stopped`] set.
pub fn simulate(
    plant_model: &Model,
    controller: &mut dyn Controller,
    q0: &[f64],
    qd0: &[f64],
    opts: &SimulationOptions,
) -> Result<RunRecord, SimulationError> {
    let own = controller.effort_limits().to_vec();
    let record = simulate_limited(plant_model, controller, q0, qd0, opts);
    if controller.effort_limits() != own.as_slice() {
        // `own` was accepted before, so it is accepted again.
        let _ = controller.set_effort_limits(&own);
    }
    record
}

fn simulate_limited(
    plant_model: &Model,
    controller: &mut dyn Controller,
    q0: &[f64],
    qd0: &[f64],
    opts: &SimulationOptions,
) -> Result<RunRecord, SimulationError> {
    let n = plant_model.nq();
    if controller.nq() != n {
        return Err(SimulationError::Length {
            what: "the controller's joints",
            expected: n.to_string(),
            got: controller.nq(),
        });
    }
    for (what, v) in [("q0", q0), ("qd0", qd0)] {
        if v.len() != n {
            return Err(SimulationError::Length {
                what,
                expected: n.to_string(),
                got: v.len(),
            });
        }
        if let Some(i) = first_non_finite(v) {
            return Err(SimulationError::Invalid {
                field: what,
                message: format!("entry {} is not finite ({})", i + 1, v[i]),
            });
        }
    }
    opts.validate(n)?;
    controller.reset();

    let steps = opts.control_steps();
    let substeps = opts.substeps();
    let tc = opts.control_period;
    let h = tc / substeps as f64;
    let option_limit = |j: usize| match opts.torque_limit.len() {
        0 => f64::INFINITY,
        1 => opts.torque_limit[0],
        _ => opts.torque_limit[j],
    };
    let limits: Vec<f64> = (0..n)
        .map(|j| option_limit(j).min(controller.effort_limits()[j]))
        .collect();
    if limits != controller.effort_limits() {
        controller
            .set_effort_limits(&limits)
            .map_err(|e| SimulationError::Invalid {
                field: "torque_limit",
                message: e.to_string(),
            })?;
    }
    let limit = |j: usize| limits[j];
    let limited = limits.iter().any(|l| l.is_finite());
    // per joint: the open span at the limit (its index in `record.saturation`)
    let mut open_span: Vec<Option<usize>> = vec![None; n];

    let mut record = RunRecord::with_capacity(n, steps + 1);
    record.limits = Some(plant_model.position_limits().to_vec());
    record.effort_limits = limited.then(|| limits.clone());
    let mut skeleton: Vec<[f64; 3]> = Vec::with_capacity(plant_model.njoints() + 2);
    let mut plant = Plant {
        model: plant_model,
        data: Data::new(plant_model),
        tau_total: vec![0.0; n],
        disturbance: opts.disturbance,
        integrator: opts.integrator,
        kinematics_ready: false,
    };
    let mut stages = Stages::new(n);
    let mut rng = Rng::new(opts.noise.seed);
    let noisy = opts.noise.is_active();
    let mut q = q0.to_vec();
    let mut qd = qd0.to_vec();
    let mut q_meas = q.clone();
    let mut qd_meas = qd.clone();
    let mut tau = vec![0.0; n];

    for k in 0..=steps {
        let t = k as f64 * tc;
        // measurement
        if noisy {
            for i in 0..n {
                q_meas[i] = q[i] + opts.noise.q_std * rng.normal();
                qd_meas[i] = qd[i] + opts.noise.qd_std * rng.normal();
            }
        } else {
            q_meas.copy_from_slice(&q);
            qd_meas.copy_from_slice(&qd);
        }
        let dt = if k < steps { tc } else { 0.0 };
        let raw = controller.step(t, &q_meas, &qd_meas, dt);
        if let Some(j) = first_non_finite(raw) {
            record.stopped = Some(format!(
                "the controller returned a non-finite torque at t = {t} s (joint {}: {})",
                j + 1,
                raw[j]
            ));
            break;
        }
        for j in 0..n {
            let l = limit(j);
            tau[j] = raw[j].clamp(-l, l);
            if !limited {
                continue;
            }
            // a span at the limit: the torque held there over this period
            let side = if tau[j] >= l {
                1
            } else if tau[j] <= -l {
                -1
            } else {
                0
            };
            let held = if k < steps { tc } else { 0.0 };
            match (side, open_span[j]) {
                (0, _) => open_span[j] = None,
                (_, Some(i)) if record.saturation[i].side == side => {
                    record.saturation[i].duration += held;
                }
                _ if held == 0.0 => open_span[j] = None,
                _ => {
                    open_span[j] = Some(record.saturation.len());
                    record.saturation.push(SaturationSpan {
                        joint: j + 1,
                        start: t,
                        duration: held,
                        side,
                    });
                }
            }
        }
        // record the true state (the plant's kinematics at q serve the first RK4 stage too)
        forward_kinematics(plant_model, &mut plant.data, &q);
        plant.kinematics_ready = true;
        let fk = &plant.data;
        let pose = pose_of(fk);
        let info = controller.info();
        let (e_pos, e_ang) = pose_errors(&pose, &info.pose_ref);
        let pr = info.pose_ref;
        skeleton.clear();
        if opts.record_skeleton {
            skeleton_cm_into(plant_model, fk, &mut skeleton);
        }
        record.push_ref(SampleRef {
            t,
            q: &q,
            qd: &qd,
            tau: &tau,
            pos: [pose[0], pose[1], pose[2]],
            dir: [pose[3], pose[4], pose[5]],
            pos_ref: [pr[0], pr[1], pr[2]],
            dir_ref: [pr[3], pr[4], pr[5]],
            e_pos,
            e_ang,
            s: controller.sliding_variable(),
            mu: controller.integral_state(),
            skeleton: &skeleton,
        });
        if k == steps {
            break;
        }
        // plant
        let mut failure = None;
        for sub in 0..substeps {
            let ts = t + sub as f64 * h;
            if let Err(e) = step_plant(&mut plant, &mut stages, ts, h, &mut q, &mut qd, &tau) {
                failure = Some(format!("the plant's dynamics failed at t = {ts} s: {e}"));
                break;
            }
        }
        let t_next = (k + 1) as f64 * tc;
        if failure.is_none() {
            if let Some(i) = first_non_finite(&q).or_else(|| first_non_finite(&qd)) {
                failure = Some(format!(
                    "non-finite state at t = {t_next} s (joint {}): the simulation diverged",
                    i + 1
                ));
            } else if let Some(i) = qd.iter().position(|v| v.abs() > opts.max_joint_rate) {
                failure = Some(format!(
                    "diverged at t = {t_next} s: joint {} rate {:.4e} rad/s exceeds \
                     max_joint_rate = {} rad/s",
                    i + 1,
                    qd[i],
                    opts.max_joint_rate
                ));
            }
        }
        if let Some(msg) = failure {
            record.stopped = Some(msg);
            break;
        }
    }
    Ok(record)
}
