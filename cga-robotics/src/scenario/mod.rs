//! The configuration of a closed-loop run (TOML, serde) and its runner (feature `scenario`).
//!
//! A [`ScenarioConfig`] holds every parameter of a run; [`ScenarioConfig::default`] is the
//! paper's scenario (section 5 as `docs/model.md` completes it): the built-in 5-DOF arm, the
//! super-twisting controller with `k1 = [7, 7, 5, 21, 22, 24]`, `σ = 80`, `ρ = 0.5`, `Σ = 6`,
//! `λ = 1e-3`, the reference `[7 cos 2t, 24, 14 + 5 sin 2t]` cm with the orientation
//! `(0, 1, −1)/√2`, the start `q(0)` = exact IK at `t = 0` plus `0.2·(1, −1, 1, −1, 1)` rad,
//! 10 s at 1 kHz with a 1 ms RK4 plant step, nominal model, no disturbance or noise, and the
//! arm's effort limits (10 N·m per joint, never reached in this run). In TOML (every field optional; the defaults shown):
//!
//! ```toml
//! controller = "super-twisting"   # or "computed-torque", "robust-super-twisting"
//! duration = 10.0                 # s
//! control_period = 0.001          # s
//! plant_step = 0.001              # s, ≤ control_period
//! integrator = "rk4"              # or "euler"
//! # seed = 1                      # measurement-noise seed (chosen and written back if absent)
//! robot = "paper-arm"             # or { urdf = "arm.urdf", tool = "tool_link", gravity = [0, 0, -9.81] }
//!
//! [super_twisting]
//! k1 = [7.0, 7.0, 5.0, 21.0, 22.0, 24.0]
//! sigma = 80.0
//! rho = 0.5
//! big_sigma = 6.0                 # Σ in μ̇ = −Σ sign(s)
//! lambda = 0.001                  # damping of J⁺
//!
//! [robust_super_twisting]         # the robust variant (control::RobustSuperTwisting)
//! k1 = [7.0, 7.0, 5.0, 21.0, 22.0, 24.0]
//! sigma = 80.0
//! rho = 0.5
//! big_sigma = 30.0
//! lambda = 0.001                  # damping of J⁺ away from a rank drop
//! lambda_max = 0.05               # damping added at a rank drop
//! sigma_threshold = 0.05          # the pose Jacobian's singular value below which it grows
//! max_rate = 10.0                 # rad/s, bound on the virtual control
//! boundary_layer = 0.005          # rad/s, sat(s/φ) for sign(s)
//!
//! [computed_torque]
//! kp = [400.0, 400.0, 400.0, 400.0, 400.0, 400.0]
//! kd = [40.0, 40.0, 40.0, 40.0, 40.0, 40.0]
//! lambda = 0.001
//!
//! [reference]                     # x_i(t) = center_i + cos_amplitude_i cos(ω_i t) + sin_amplitude_i sin(ω_i t), cm
//! center = [0.0, 24.0, 14.0]
//! cos_amplitude = [7.0, 0.0, 0.0]
//! sin_amplitude = [0.0, 0.0, 5.0]
//! frequency = [2.0, 2.0, 2.0]     # rad/s
//! direction = [0.0, 1.0, -1.0]    # normalised before use
//!
//! [initial]                       # rad; q(0) = IK(x_ref(0)) from ik_seed, plus offset
//! ik_seed = [-0.0127, 1.5433, 0.0519, 1.6513, 0.7953]
//! offset = [0.2, -0.2, 0.2, -0.2, 0.2]
//! qd = [0.0, 0.0, 0.0, 0.0, 0.0]
//! # q = [...]                     # an explicit q(0) instead of IK + offset
//!
//! [mismatch]                      # the plant's bodies, scaled (the controller keeps the nominal model)
//! mass_scale = 1.0
//! inertia_scale = 1.0
//!
//! [disturbance]                   # amplitude · sin(frequency · t + phase) on every joint
//! kind = "none"                   # or "acceleration" (rad/s²) or "torque" (N·m)
//! amplitude = 0.0
//! frequency = 3.0
//! phase = 0.0
//!
//! [noise]                         # Gaussian, on the measured state
//! q_std = 0.0
//! qd_std = 0.0
//!
//! [saturation]
//! torque_limit = []               # N·m: none, one for all joints, or one per joint
//! model_effort = true             # the robot's effort limits too (URDF `effort`; 10 N·m on the paper arm)
//!
//! [divergence]
//! max_joint_rate = 200.0          # rad/s
//!
//! [summary]
//! settle_tol_pos_cm = 0.02
//! settle_tol_ang_deg = 0.03
//! ```
//!
//! Unknown fields are rejected (the message names the field and lists the accepted ones);
//! bad values give a [`ConfigError`] naming the field. `duration` is a whole number of
//! control periods (at least one), and a run's work is bounded before it starts: plant steps,
//! samples and the record's size ([`crate::simulation::WorkLimits`]), and the size of
//! `run.csv` ([`MAX_CSV_BYTES`]); the error gives the figure and the limit. A reference out
//! of the arm's reach ([`arm_reach`]) at `t = 0` is refused naming `reference.center`. [`Scenario::new`] resolves every
//! default (IK seed, offset, gravity, the noise seed) into [`Scenario::config`], the
//! **effective** configuration: written as `config.toml` it repeats the run exactly.

mod config;
mod run;

pub use config::*;
pub use run::{arm_reach, Scenario, MAX_CSV_BYTES};
