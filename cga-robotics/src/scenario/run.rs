//! [`Scenario`]: a validated configuration with its models and start state, ready to run.

use super::config::{
    check_vec, config_reference, invalid, ConfigError, ControllerKind, RobotSpec, ScenarioConfig,
};
use crate::chain::{Chain, JointKind};
use crate::control::{
    paper_offset, pose_ik, ComputedTorquePd, Controller, RobustSuperTwisting,
    SuperTwistingController, PAPER_IK_SEED_DEG, POSITION_SCALE,
};
use crate::ik::IkError;
use crate::model::{Model, ModelError, STANDARD_GRAVITY};
use crate::record::{RunRecord, Summary};
use crate::simulation::{
    effort_limits, scaled_model, simulate, too_much_work_message, Integrator, Noise,
    SimulationError, SimulationOptions, WorkLimits,
};
use nalgebra::Vector3;

/// A validated scenario, ready to run: the models, the start state and the options.
///
/// Only [`Scenario::new`] makes one, and it checks everything a run needs (the fields are
/// private and read through accessors), so [`Scenario::run`] cannot fail on its inputs.
#[derive(Debug, Clone)]
pub struct Scenario {
    config: ScenarioConfig,
    model: Model,
    plant: Model,
    q0: Vec<f64>,
    qd0: Vec<f64>,
    options: SimulationOptions,
    effort: Vec<f64>,
}

/// The largest `run.csv` a scenario may write (estimated, bytes): 1 GiB.
pub const MAX_CSV_BYTES: f64 = (1u64 << 30) as f64;

/// A seed for the noise when the configuration gives none: from the clock, below 2^63.
fn fresh_seed() -> u64 {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos() as u64)
        .unwrap_or(0);
    crate::rng::mix64(nanos ^ u64::from(std::process::id())) >> 1
}

/// The reach of `model`'s arm from its first joint's origin (m): the lengths between
/// consecutive joint origins and the tool point at `q = 0`, plus each prismatic joint's
/// largest travel (infinite when unlimited). No tool point lies farther from the first joint.
pub fn arm_reach(model: &Model) -> f64 {
    let origins = model.joint_origins();
    let tool = model.tool_point();
    let mut pts: Vec<Vector3<f64>> = origins
        .iter()
        .map(|o| Vector3::new(o.e1, o.e2, o.e3))
        .collect();
    pts.push(Vector3::new(tool.e1, tool.e2, tool.e3));
    let mut reach: f64 = pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    for (kind, &(lo, hi)) in model.joint_kinds().iter().zip(model.position_limits()) {
        if *kind == JointKind::Prismatic {
            reach += lo.abs().max(hi.abs());
        }
    }
    reach
}

/// The first joint's origin (m).
fn first_joint(model: &Model) -> Vector3<f64> {
    model
        .joint_origins()
        .first()
        .map_or(Vector3::zeros(), |o| Vector3::new(o.e1, o.e2, o.e3))
}

impl Scenario {
    /// Validates `config`, loads the robot, builds the plant, solves the start's IK and
    /// resolves every default into [`Scenario::config`].
    pub fn new(mut config: ScenarioConfig) -> Result<Scenario, ConfigError> {
        config.validate()?;
        let (chain, gravity) = match &mut config.robot {
            RobotSpec::PaperArm => (
                Chain::paper_arm(),
                Vector3::new(0.0, -STANDARD_GRAVITY, 0.0),
            ),
            RobotSpec::Urdf {
                urdf,
                tool,
                gravity,
                lock,
                lock_others,
            } => {
                let g = gravity.get_or_insert_with(|| vec![0.0, 0.0, -STANDARD_GRAVITY]);
                let options = crate::urdf::UrdfOptions {
                    locked_joints: lock.clone(),
                    lock_others: *lock_others,
                    ..Default::default()
                };
                let chain =
                    Chain::from_urdf_file_with(&*urdf, tool, &options).map_err(ModelError::from)?;
                if let Ok(abs) = std::fs::canonicalize(&*urdf) {
                    *urdf = abs;
                }
                (chain, Vector3::new(g[0], g[1], g[2]))
            }
        };
        let model = Model::from_chain(&chain, gravity)?;
        let effort = if config.saturation.model_effort {
            effort_limits(&chain)
        } else {
            vec![f64::INFINITY; model.nq()]
        };
        let plant = scaled_model(
            &chain,
            gravity,
            config.mismatch.mass_scale,
            config.mismatch.inertia_scale,
        )?;
        let n = model.nq();
        let init = &mut config.initial;
        let q0 = if let Some(q) = &init.q {
            check_vec("initial.q", q, n)?;
            q.clone()
        } else {
            let offset = init.offset.get_or_insert_with(|| paper_offset(n));
            check_vec("initial.offset", offset, n)?;
            let target: [f64; 6] = config_reference(&config.reference).eval(0.0).x.into();
            let target_cm = [target[0], target[1], target[2]];
            let reach_cm = arm_reach(&model) * POSITION_SCALE;
            let distance_cm =
                (Vector3::from(target_cm) - first_joint(&model) * POSITION_SCALE).norm();
            if distance_cm > reach_cm {
                return Err(ConfigError::Unreachable {
                    target_cm,
                    distance_cm,
                    reach_cm,
                });
            }
            let ik_error = |source| ConfigError::Ik {
                target_cm,
                distance_cm,
                reach_cm,
                source,
            };
            let mut q = match &init.ik_seed {
                Some(seed) => {
                    check_vec("initial.ik_seed", seed, n)?;
                    pose_ik(&model, &target, seed).map_err(ik_error)?
                }
                None => {
                    let (seed, q) =
                        default_start_ik(&model, &target, &config.robot).map_err(ik_error)?;
                    init.ik_seed = Some(seed);
                    q
                }
            };
            for (qi, oi) in q.iter_mut().zip(offset.iter()) {
                *qi += oi;
            }
            q
        };
        let qd0 = init.qd.get_or_insert_with(|| vec![0.0; n]).clone();
        check_vec("initial.qd", &qd0, n)?;
        let tl = &config.saturation.torque_limit;
        if !(tl.is_empty() || tl.len() == 1 || tl.len() == n) {
            return Err(ConfigError::Length {
                field: "saturation.torque_limit".into(),
                expected: format!("0, 1 or {n}"),
                got: tl.len(),
            });
        }
        let noise_active = config.noise.q_std > 0.0 || config.noise.qd_std > 0.0;
        if noise_active && config.seed.is_none() {
            config.seed = Some(fresh_seed());
        }
        let options = SimulationOptions {
            duration: config.duration,
            control_period: config.control_period,
            plant_step: config.plant_step,
            integrator: config.integrator,
            disturbance: config.disturbance,
            noise: Noise {
                q_std: config.noise.q_std,
                qd_std: config.noise.qd_std,
                seed: config.seed.unwrap_or(0),
            },
            torque_limit: config.saturation.torque_limit.clone(),
            max_joint_rate: config.divergence.max_joint_rate,
            record_skeleton: true,
            limits: WorkLimits::default(),
        };
        options.validate(n).map_err(|e| match e {
            SimulationError::Invalid { field, message } => invalid(field, message),
            SimulationError::Length {
                what,
                expected,
                got,
            } => ConfigError::Length {
                field: what.to_owned(),
                expected,
                got,
            },
            SimulationError::TooMuchWork {
                field,
                quantity,
                value,
                limit,
                hint,
            } => invalid(field, too_much_work_message(quantity, value, limit, &hint)),
        })?;
        let samples = options.work(n).samples;
        let csv_bytes = samples * (15 + 5 * n) as f64 * CSV_BYTES_PER_NUMBER;
        if csv_bytes > MAX_CSV_BYTES {
            return Err(invalid(
                "duration",
                too_much_work_message(
                    "bytes of run.csv",
                    csv_bytes,
                    MAX_CSV_BYTES,
                    &format!(
                        "{samples} rows of {} numbers; lengthen control_period (now {} s) or \
                         shorten duration (now {} s)",
                        15 + 5 * n,
                        config.control_period,
                        config.duration
                    ),
                ),
            ));
        }
        Ok(Scenario {
            config,
            model,
            plant,
            q0,
            qd0,
            options,
            effort,
        })
    }

    /// The robot's effort limits every controller of this scenario gets (N·m or N per joint,
    /// infinity where none; all infinite with `saturation.model_effort = false`); the run
    /// also applies `saturation.torque_limit`.
    pub fn effort_limits(&self) -> &[f64] {
        &self.effort
    }

    /// The effective configuration: every default resolved (writing it out repeats the run).
    pub fn config(&self) -> &ScenarioConfig {
        &self.config
    }

    /// The controller's nominal model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The plant (the nominal model with the mismatch applied).
    pub fn plant(&self) -> &Model {
        &self.plant
    }

    /// `q(0)` (rad).
    pub fn q0(&self) -> &[f64] {
        &self.q0
    }

    /// `q̇(0)` (rad/s).
    pub fn qd0(&self) -> &[f64] {
        &self.qd0
    }

    /// The simulation options.
    pub fn options(&self) -> &SimulationOptions {
        &self.options
    }

    /// Whether the runs record the stick figure (on by default; off for sweeps, which draw no
    /// arm). [`Scenario::new`] bounded the work with it on, so either way stays in bounds.
    pub fn set_record_skeleton(&mut self, on: bool) {
        self.options.record_skeleton = on;
    }

    /// The configured controller, fresh.
    pub fn controller(&self) -> Box<dyn Controller> {
        self.controller_of(self.config.controller)
    }

    /// A fresh controller of the given kind with this scenario's gains, reference and effort
    /// limits ([`Scenario::effort_limits`]).
    pub fn controller_of(&self, kind: ControllerKind) -> Box<dyn Controller> {
        let r = self.config.reference();
        let mut c: Box<dyn Controller> = match kind {
            ControllerKind::SuperTwisting => Box::new(SuperTwistingController::new(
                &self.model,
                self.config.super_twisting_gains(),
                r,
            )),
            ControllerKind::ComputedTorque => Box::new(ComputedTorquePd::new(
                &self.model,
                self.config.pd_gains(),
                r,
            )),
            ControllerKind::RobustSuperTwisting => Box::new(RobustSuperTwisting::new(
                &self.model,
                self.config.robust_gains(),
                r,
            )),
        };
        // One positive or infinite limit per coordinate (`effort_limits` of the chain).
        if c.set_effort_limits(&self.effort).is_err() {
            unreachable!("the chain's effort limits are positive or infinite");
        }
        c
    }

    /// Runs the configured controller.
    pub fn run(&self) -> RunRecord {
        self.run_with(self.config.controller)
    }

    /// Runs the given controller. Never panics: [`Scenario::new`] checked the options and the
    /// start (should `simulate` refuse them all the same, the record is empty and says why in
    /// [`RunRecord::stopped`]).
    pub fn run_with(&self, kind: ControllerKind) -> RunRecord {
        let mut c = self.controller_of(kind);
        simulate(&self.plant, c.as_mut(), &self.q0, &self.qd0, &self.options).unwrap_or_else(|e| {
            RunRecord {
                stopped: Some(format!("the simulation refused the scenario: {e}")),
                ..RunRecord::new(self.model.nq())
            }
        })
    }

    /// The summary of a record with this scenario's tolerances.
    pub fn summarize(&self, record: &RunRecord) -> Summary {
        record.summarize(
            self.config.summary.settle_tol_pos_cm,
            self.config.summary.settle_tol_ang_deg,
        )
    }

    /// A short description: controller, robot, start.
    pub fn describe(&self) -> String {
        let robot = match &self.config.robot {
            RobotSpec::PaperArm => "paper-arm".to_owned(),
            RobotSpec::Urdf { urdf, tool, .. } => format!("{} (tool {tool})", urdf.display()),
        };
        let q0: Vec<String> = self
            .q0
            .iter()
            .map(|q| format!("{:.3}", q.to_degrees()))
            .collect();
        let mut s = format!(
            "controller: {}; robot: {robot}; {} s at {} Hz, plant step {} s ({})\n\
             q(0) = ({})°",
            self.config.controller,
            self.options.simulated_duration(),
            1.0 / self.config.control_period,
            self.options.control_period / self.options.substeps() as f64,
            match self.config.integrator {
                Integrator::Rk4 => "RK4",
                Integrator::Euler => "explicit Euler",
            },
            q0.join(", ")
        );
        let m = &self.config.mismatch;
        if m.mass_scale != 1.0 || m.inertia_scale != 1.0 {
            s += &format!(
                "\nplant mismatch: masses ×{}, inertias ×{}",
                m.mass_scale, m.inertia_scale
            );
        }
        let d = &self.config.disturbance;
        if d.kind != crate::simulation::DisturbanceKind::None && d.amplitude != 0.0 {
            s += &format!(
                "\ndisturbance ({}): {} sin({} t + {}) on every joint",
                match d.kind {
                    crate::simulation::DisturbanceKind::Torque => "joint torque, N·m",
                    _ => "joint acceleration, rad/s²",
                },
                d.amplitude,
                d.frequency,
                d.phase
            );
        }
        s
    }
}

/// Characters per number of `run.csv`, for the size estimate (a full-precision `f64` and its
/// comma).
const CSV_BYTES_PER_NUMBER: f64 = 24.0;

/// The IK of the reference at `t = 0` without a given seed: `docs/model.md`'s seed for the paper
/// arm; otherwise zeros nudged off the `q = 0` singularity, then up to 32 deterministic
/// pseudo-random seeds within the joint limits (±π where unlimited). Returns the seed that
/// worked (written back into the effective configuration) and the solution.
fn default_start_ik(
    model: &Model,
    target: &[f64; 6],
    robot: &RobotSpec,
) -> Result<(Vec<f64>, Vec<f64>), IkError> {
    if *robot == RobotSpec::PaperArm {
        let seed: Vec<f64> = PAPER_IK_SEED_DEG.iter().map(|d| d.to_radians()).collect();
        let q = pose_ik(model, target, &seed)?;
        return Ok((seed, q));
    }
    let mut rng = crate::rng::Rng::new(0x5EED);
    let mut first_err = None;
    for attempt in 0..33 {
        let seed: Vec<f64> = model
            .position_limits()
            .iter()
            .map(|&(lo, hi)| {
                let (lo, hi) = (lo.max(-std::f64::consts::PI), hi.min(std::f64::consts::PI));
                if attempt == 0 {
                    0.1_f64.clamp(lo, hi)
                } else {
                    rng.uniform_in(lo, hi)
                }
            })
            .collect();
        match pose_ik(model, target, &seed) {
            Ok(q) => return Ok((seed, q)),
            Err(e) => {
                first_err.get_or_insert(e);
            }
        }
    }
    Err(first_err.unwrap_or(IkError::NonFinite("start")))
}
