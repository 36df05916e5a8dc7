//! The scenario file: [`ScenarioConfig`], its parts and its validation ([`ConfigError`]).

use crate::control::{IkError, PdGains, Reference, RobustGains, SuperTwistingGains};
use crate::model::ModelError;
use crate::simulation::{Disturbance, Integrator, SimulationOptions};
use crate::urdf::UrdfOptions;
use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// Which controller runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, Hash)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// The paper's block-control super-twisting law.
    #[default]
    SuperTwisting,
    /// The computed-torque task-space PD baseline.
    ComputedTorque,
    /// The robust super-twisting variant
    /// ([`RobustSuperTwisting`](crate::control::RobustSuperTwisting)).
    RobustSuperTwisting,
}

impl ControllerKind {
    /// Every controller, in display order.
    pub const ALL: [ControllerKind; 3] = [
        ControllerKind::SuperTwisting,
        ControllerKind::ComputedTorque,
        ControllerKind::RobustSuperTwisting,
    ];

    /// The configuration name (`super-twisting`, `computed-torque`,
    /// `robust-super-twisting`).
    pub fn as_str(self) -> &'static str {
        match self {
            ControllerKind::SuperTwisting => "super-twisting",
            ControllerKind::ComputedTorque => "computed-torque",
            ControllerKind::RobustSuperTwisting => "robust-super-twisting",
        }
    }

    /// The kind of a configuration name ([`ControllerKind::as_str`]).
    pub fn from_name(name: &str) -> Option<ControllerKind> {
        ControllerKind::ALL.into_iter().find(|k| k.as_str() == name)
    }
}

impl fmt::Display for ControllerKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The robot: the built-in paper arm or a URDF chain.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum RobotSpec {
    /// `robot = "paper-arm"`: [`Model::paper_arm`](crate::model::Model::paper_arm), gravity `(0, −9.81, 0)`.
    #[default]
    PaperArm,
    /// `robot = { urdf = "path", tool = "link", gravity = [gx, gy, gz],
    /// lock = { joint = position, … }, lock_others = true }`.
    Urdf {
        /// The URDF file (relative paths are relative to the config file's folder).
        urdf: PathBuf,
        /// The tool link: the chain runs from the root to it.
        tool: String,
        /// Gravity (m/s², world); default `(0, 0, −9.81)`.
        gravity: Option<Vec<f64>>,
        /// Joints held at a position (rad or m): [`UrdfOptions::locked_joints`].
        lock: BTreeMap<String, f64>,
        /// Lock every movable joint off the chain (at its `lock` value or 0):
        /// [`UrdfOptions::lock_others`].
        lock_others: bool,
    },
}

impl RobotSpec {
    /// The import options of a URDF robot (the default options for the paper arm).
    #[must_use]
    pub fn urdf_options(&self) -> UrdfOptions {
        match self {
            RobotSpec::PaperArm => UrdfOptions::default(),
            RobotSpec::Urdf {
                lock, lock_others, ..
            } => UrdfOptions {
                locked_joints: lock.clone(),
                lock_others: *lock_others,
                ..UrdfOptions::default()
            },
        }
    }
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct UrdfSpec {
    urdf: PathBuf,
    tool: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    gravity: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    lock: BTreeMap<String, f64>,
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    lock_others: bool,
}

impl Serialize for RobotSpec {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            RobotSpec::PaperArm => s.serialize_str("paper-arm"),
            RobotSpec::Urdf {
                urdf,
                tool,
                gravity,
                lock,
                lock_others,
            } => UrdfSpec {
                urdf: urdf.clone(),
                tool: tool.clone(),
                gravity: gravity.clone(),
                lock: lock.clone(),
                lock_others: *lock_others,
            }
            .serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for RobotSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RobotSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "\"paper-arm\" or a table { urdf = \"path\", tool = \"link\", gravity = [gx, gy, gz], lock = { joint = position }, lock_others = true }",
                )
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RobotSpec, E> {
                match v {
                    "paper-arm" => Ok(RobotSpec::PaperArm),
                    other => Err(E::custom(format!(
                        "unknown robot `{other}`, expected \"paper-arm\" or a table \
                         {{ urdf = \"path\", tool = \"link\", gravity = [gx, gy, gz] }}"
                    ))),
                }
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<RobotSpec, A::Error> {
                let u = UrdfSpec::deserialize(de::value::MapAccessDeserializer::new(map))?;
                Ok(RobotSpec::Urdf {
                    urdf: u.urdf,
                    tool: u.tool,
                    gravity: u.gravity,
                    lock: u.lock,
                    lock_others: u.lock_others,
                })
            }
        }
        d.deserialize_any(V)
    }
}

/// `[super_twisting]`: the gains of the super-twisting controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SuperTwistingConfig {
    /// `k1`, 6 entries.
    pub k1: Vec<f64>,
    /// `σ`.
    pub sigma: f64,
    /// `ρ`.
    pub rho: f64,
    /// `Σ` (`μ̇ = −Σ sign(s)`).
    pub big_sigma: f64,
    /// `λ`.
    pub lambda: f64,
}

impl Default for SuperTwistingConfig {
    fn default() -> Self {
        let g = SuperTwistingGains::default();
        SuperTwistingConfig {
            k1: g.k1.to_vec(),
            sigma: g.sigma,
            rho: g.rho,
            big_sigma: g.big_sigma,
            lambda: g.lambda,
        }
    }
}

/// `[computed_torque]`: the gains of the computed-torque PD.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ComputedTorqueConfig {
    /// `k_p`, 6 entries.
    pub kp: Vec<f64>,
    /// `k_d`, 6 entries.
    pub kd: Vec<f64>,
    /// `λ`.
    pub lambda: f64,
}

impl Default for ComputedTorqueConfig {
    fn default() -> Self {
        let g = PdGains::default();
        ComputedTorqueConfig {
            kp: g.kp.to_vec(),
            kd: g.kd.to_vec(),
            lambda: g.lambda,
        }
    }
}

/// `[robust_super_twisting]`: the gains of the robust super-twisting variant (see
/// [`RobustGains`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobustConfig {
    /// `k1`, 6 entries.
    pub k1: Vec<f64>,
    /// `σ`.
    pub sigma: f64,
    /// `ρ`.
    pub rho: f64,
    /// `Σ` (`μ̇ = −Σ sat(s/φ)`).
    pub big_sigma: f64,
    /// `λ0`, the damping away from a rank drop.
    pub lambda: f64,
    /// `λ_max`, the damping added at a rank drop.
    pub lambda_max: f64,
    /// `ε`, the singular value below which the damping grows.
    pub sigma_threshold: f64,
    /// The bound on the virtual control's joint rates (rad/s).
    pub max_rate: f64,
    /// `φ`, the boundary layer on `s` (rad/s; 0 for `sign(s)`).
    pub boundary_layer: f64,
}

impl Default for RobustConfig {
    fn default() -> Self {
        let g = RobustGains::default();
        RobustConfig {
            k1: g.k1.to_vec(),
            sigma: g.sigma,
            rho: g.rho,
            big_sigma: g.big_sigma,
            lambda: g.lambda,
            lambda_max: g.lambda_max,
            sigma_threshold: g.sigma_threshold,
            max_rate: g.max_rate,
            boundary_layer: g.boundary_layer,
        }
    }
}

/// `[reference]`: see [`Reference`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReferenceConfig {
    /// Centre (cm), 3 entries.
    pub center: Vec<f64>,
    /// Cosine amplitudes (cm).
    pub cos_amplitude: Vec<f64>,
    /// Sine amplitudes (cm).
    pub sin_amplitude: Vec<f64>,
    /// Angular frequencies (rad/s).
    pub frequency: Vec<f64>,
    /// Orientation reference (normalised before use).
    pub direction: Vec<f64>,
}

impl Default for ReferenceConfig {
    fn default() -> Self {
        let r = Reference::paper();
        ReferenceConfig {
            center: r.center.to_vec(),
            cos_amplitude: r.cos_amplitude.to_vec(),
            sin_amplitude: r.sin_amplitude.to_vec(),
            frequency: r.frequency.to_vec(),
            direction: r.direction.to_vec(),
        }
    }
}

/// `[initial]`: the start state (rad, rad/s).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialConfig {
    /// An explicit `q(0)`; when given, `ik_seed` and `offset` are not used.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub q: Option<Vec<f64>>,
    /// The seed of the IK of `x_ref(0)` (default: `docs/model.md`'s for the paper arm, zeros
    /// otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ik_seed: Option<Vec<f64>>,
    /// Added to the IK solution (default `0.2·(1, −1, 1, …)`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub offset: Option<Vec<f64>>,
    /// `q̇(0)` (default zeros).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub qd: Option<Vec<f64>>,
}

/// `[mismatch]`: the plant's bodies relative to the controller's nominal model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MismatchConfig {
    /// Factor on every body mass.
    pub mass_scale: f64,
    /// Factor on every inertia tensor (about the centre of mass).
    pub inertia_scale: f64,
}

impl Default for MismatchConfig {
    fn default() -> Self {
        MismatchConfig {
            mass_scale: 1.0,
            inertia_scale: 1.0,
        }
    }
}

/// `[noise]`: measurement noise standard deviations.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NoiseConfig {
    /// On `q` (rad).
    pub q_std: f64,
    /// On `q̇` (rad/s).
    pub qd_std: f64,
}

/// `[saturation]`: the actuator effort limits every controller honours.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SaturationConfig {
    /// Torque limits (N·m): empty, one for all joints, or one per joint.
    pub torque_limit: Vec<f64>,
    /// Whether the robot's own effort limits (the URDF's `effort`; 10 N·m per joint for the
    /// paper arm) apply too (the tighter of the two wins).
    pub model_effort: bool,
}

impl Default for SaturationConfig {
    fn default() -> Self {
        SaturationConfig {
            torque_limit: Vec::new(),
            model_effort: true,
        }
    }
}

/// `[divergence]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DivergenceConfig {
    /// A joint rate above this (rad/s) stops the run.
    pub max_joint_rate: f64,
}

impl Default for DivergenceConfig {
    fn default() -> Self {
        DivergenceConfig {
            max_joint_rate: SimulationOptions::default().max_joint_rate,
        }
    }
}

/// `[summary]`: the settling tolerances of the summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SummaryConfig {
    /// Position tolerance (cm).
    pub settle_tol_pos_cm: f64,
    /// Orientation tolerance (degrees).
    pub settle_tol_ang_deg: f64,
}

impl Default for SummaryConfig {
    fn default() -> Self {
        SummaryConfig {
            settle_tol_pos_cm: 0.02,
            settle_tol_ang_deg: 0.03,
        }
    }
}

/// Every parameter of a run; see the [module documentation](crate::scenario) for the TOML form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScenarioConfig {
    /// Which controller runs.
    pub controller: ControllerKind,
    /// Simulated time (s).
    pub duration: f64,
    /// Controller period (s).
    pub control_period: f64,
    /// Largest plant step (s), `≤ control_period`.
    pub plant_step: f64,
    /// Plant integrator.
    pub integrator: Integrator,
    /// Seed of the measurement noise (written back when one was drawn).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// The robot.
    pub robot: RobotSpec,
    /// Super-twisting gains.
    pub super_twisting: SuperTwistingConfig,
    /// Computed-torque gains.
    pub computed_torque: ComputedTorqueConfig,
    /// Robust super-twisting gains.
    pub robust_super_twisting: RobustConfig,
    /// The pose reference.
    pub reference: ReferenceConfig,
    /// The start state.
    pub initial: InitialConfig,
    /// Plant/model mismatch.
    pub mismatch: MismatchConfig,
    /// External disturbance.
    pub disturbance: Disturbance,
    /// Measurement noise.
    pub noise: NoiseConfig,
    /// Torque saturation.
    pub saturation: SaturationConfig,
    /// Divergence detection.
    pub divergence: DivergenceConfig,
    /// Summary tolerances.
    pub summary: SummaryConfig,
}

impl Default for ScenarioConfig {
    fn default() -> Self {
        let o = SimulationOptions::default();
        ScenarioConfig {
            controller: ControllerKind::default(),
            duration: o.duration,
            control_period: o.control_period,
            plant_step: o.plant_step,
            integrator: o.integrator,
            seed: None,
            robot: RobotSpec::default(),
            super_twisting: SuperTwistingConfig::default(),
            computed_torque: ComputedTorqueConfig::default(),
            robust_super_twisting: RobustConfig::default(),
            reference: ReferenceConfig::default(),
            initial: InitialConfig::default(),
            mismatch: MismatchConfig::default(),
            disturbance: Disturbance::default(),
            noise: NoiseConfig::default(),
            saturation: SaturationConfig::default(),
            divergence: DivergenceConfig::default(),
            summary: SummaryConfig::default(),
        }
    }
}

/// A configuration that cannot be used. Every variant names the file or the field.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read or written.
    #[error("config file `{}`: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The TOML is malformed, has an unknown field or a value of the wrong type.
    #[error("config{}: {message}", path.as_ref().map(|p| format!(" file `{}`", p.display())).unwrap_or_default())]
    Parse {
        /// The file, if read from one.
        path: Option<PathBuf>,
        /// The parser's message (with the line, the field and the accepted values).
        message: String,
    },
    /// The configuration cannot be written as TOML.
    #[error("config: cannot be written as TOML: {0}")]
    Serialize(#[source] toml::ser::Error),
    /// A vector has the wrong length.
    #[error("config field `{field}`: expected {expected} entries, got {got}")]
    Length {
        /// The field (`section.name`).
        field: String,
        /// What is accepted.
        expected: String,
        /// The length given.
        got: usize,
    },
    /// A value is out of range or not finite.
    #[error("config field `{field}`: {message}")]
    Invalid {
        /// The field (`section.name`).
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The robot could not be loaded.
    #[error("config field `robot`: {0}")]
    Robot(#[from] ModelError),
    /// The reference at `t = 0` lies beyond the arm's reach (see
    /// [`arm_reach`](super::run::arm_reach)).
    #[error(
        "config field `reference.center`: the reference at t = 0, ({:.4}, {:.4}, {:.4}) cm, is \
         {distance_cm:.4} cm from the arm's first joint, beyond the arm's reach of \
         {reach_cm:.4} cm: bring `reference.center` (and the amplitudes) within reach",
        target_cm[0], target_cm[1], target_cm[2]
    )]
    Unreachable {
        /// The reference point at `t = 0` (cm).
        target_cm: [f64; 3],
        /// Its distance from the first joint's origin (cm).
        distance_cm: f64,
        /// The arm's reach (cm).
        reach_cm: f64,
    },
    /// The inverse kinematics of the start failed although the reference is within reach
    /// (a bad seed, the joint limits, or the orientation).
    #[error(
        "config field `initial.ik_seed`: the inverse kinematics of the reference at t = 0, \
         ({:.4}, {:.4}, {:.4}) cm ({distance_cm:.4} cm from the arm's first joint, within its \
         reach of {reach_cm:.4} cm), failed: {source}; try another `initial.ik_seed`, or give \
         `initial.q`",
        target_cm[0], target_cm[1], target_cm[2]
    )]
    Ik {
        /// The reference point at `t = 0` (cm).
        target_cm: [f64; 3],
        /// Its distance from the first joint's origin (cm).
        distance_cm: f64,
        /// The arm's reach (cm).
        reach_cm: f64,
        /// The solver's failure.
        #[source]
        source: IkError,
    },
}

pub(super) fn invalid(field: &str, message: impl Into<String>) -> ConfigError {
    ConfigError::Invalid {
        field: field.to_owned(),
        message: message.into(),
    }
}

pub(super) fn check_vec(field: &str, v: &[f64], len: usize) -> Result<(), ConfigError> {
    if v.len() != len {
        return Err(ConfigError::Length {
            field: field.to_owned(),
            expected: len.to_string(),
            got: v.len(),
        });
    }
    if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(invalid(
            field,
            format!("entry {} is not a finite number ({x})", i + 1),
        ));
    }
    Ok(())
}

fn check_nonneg_vec(field: &str, v: &[f64], len: usize) -> Result<(), ConfigError> {
    check_vec(field, v, len)?;
    if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| **x < 0.0) {
        return Err(invalid(
            field,
            format!("entry {} must be ≥ 0, got {x}", i + 1),
        ));
    }
    Ok(())
}

fn check_positive(field: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("must be a positive finite number, got {v}"),
        ))
    }
}

fn check_nonneg(field: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("must be a finite number ≥ 0, got {v}"),
        ))
    }
}

fn arr<const N: usize>(v: &[f64]) -> [f64; N] {
    let mut a = [0.0; N];
    a.copy_from_slice(v);
    a
}

impl ScenarioConfig {
    /// Parses TOML. Relative URDF paths stay relative (to the working directory); see
    /// [`ScenarioConfig::from_file`].
    pub fn from_toml_str(text: &str) -> Result<ScenarioConfig, ConfigError> {
        toml::from_str(text).map_err(|e| ConfigError::Parse {
            path: None,
            message: e.to_string().trim_end().to_owned(),
        })
    }

    /// Reads a TOML file; a relative URDF path is taken relative to the file's folder.
    pub fn from_file(path: impl AsRef<Path>) -> Result<ScenarioConfig, ConfigError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let mut cfg: ScenarioConfig = toml::from_str(&text).map_err(|e| ConfigError::Parse {
            path: Some(path.to_path_buf()),
            message: e.to_string().trim_end().to_owned(),
        })?;
        if let RobotSpec::Urdf { urdf, .. } = &mut cfg.robot {
            if urdf.is_relative() {
                let base = path.parent().unwrap_or(Path::new(""));
                *urdf = base.join(&*urdf);
            }
        }
        Ok(cfg)
    }

    /// The TOML text ([`ConfigError::Serialize`] for a value TOML cannot hold, e.g. a seed of
    /// 2^63 or more).
    pub fn to_toml_string(&self) -> Result<String, ConfigError> {
        toml::to_string(self).map_err(ConfigError::Serialize)
    }

    /// Writes the TOML text, after a comment line `header` (may be empty).
    pub fn write(&self, path: impl AsRef<Path>, header: &str) -> Result<(), ConfigError> {
        let path = path.as_ref();
        let mut text = String::new();
        for l in header.lines() {
            text.push_str("# ");
            text.push_str(l);
            text.push('\n');
        }
        text.push_str(&self.to_toml_string()?);
        std::fs::write(path, text).map_err(|source| ConfigError::Io {
            path: path.to_path_buf(),
            source,
        })
    }

    /// Checks every joint-count-independent field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(invalid(
                "duration",
                format!(
                    "must be a positive finite number of seconds, got {}",
                    self.duration
                ),
            ));
        }
        check_positive("control_period", self.control_period)?;
        check_positive("plant_step", self.plant_step)?;
        if self.plant_step > self.control_period * (1.0 + 1e-12) {
            return Err(invalid(
                "plant_step",
                format!(
                    "must not exceed control_period ({} s), got {} s",
                    self.control_period, self.plant_step
                ),
            ));
        }
        let st = &self.super_twisting;
        check_nonneg_vec("super_twisting.k1", &st.k1, 6)?;
        check_nonneg("super_twisting.sigma", st.sigma)?;
        if !(st.rho.is_finite() && st.rho > 0.0 && st.rho <= 1.0) {
            return Err(invalid(
                "super_twisting.rho",
                format!("must be in (0, 1] (0.5 for super-twisting), got {}", st.rho),
            ));
        }
        check_nonneg("super_twisting.big_sigma", st.big_sigma)?;
        check_nonneg("super_twisting.lambda", st.lambda)?;
        let pd = &self.computed_torque;
        check_nonneg_vec("computed_torque.kp", &pd.kp, 6)?;
        check_nonneg_vec("computed_torque.kd", &pd.kd, 6)?;
        check_nonneg("computed_torque.lambda", pd.lambda)?;
        let rb = &self.robust_super_twisting;
        check_nonneg_vec("robust_super_twisting.k1", &rb.k1, 6)?;
        check_nonneg("robust_super_twisting.sigma", rb.sigma)?;
        if !(rb.rho.is_finite() && rb.rho > 0.0 && rb.rho <= 1.0) {
            return Err(invalid(
                "robust_super_twisting.rho",
                format!("must be in (0, 1] (0.5 for super-twisting), got {}", rb.rho),
            ));
        }
        check_nonneg("robust_super_twisting.big_sigma", rb.big_sigma)?;
        check_nonneg("robust_super_twisting.lambda", rb.lambda)?;
        check_nonneg("robust_super_twisting.lambda_max", rb.lambda_max)?;
        check_nonneg("robust_super_twisting.sigma_threshold", rb.sigma_threshold)?;
        check_positive("robust_super_twisting.max_rate", rb.max_rate)?;
        check_nonneg("robust_super_twisting.boundary_layer", rb.boundary_layer)?;
        let r = &self.reference;
        check_vec("reference.center", &r.center, 3)?;
        check_vec("reference.cos_amplitude", &r.cos_amplitude, 3)?;
        check_vec("reference.sin_amplitude", &r.sin_amplitude, 3)?;
        check_vec("reference.frequency", &r.frequency, 3)?;
        check_vec("reference.direction", &r.direction, 3)?;
        if r.direction.iter().all(|&x| x == 0.0) {
            return Err(invalid(
                "reference.direction",
                "must not be the zero vector",
            ));
        }
        check_positive("mismatch.mass_scale", self.mismatch.mass_scale)?;
        check_positive("mismatch.inertia_scale", self.mismatch.inertia_scale)?;
        let d = &self.disturbance;
        for (f, v) in [
            ("disturbance.amplitude", d.amplitude),
            ("disturbance.frequency", d.frequency),
            ("disturbance.phase", d.phase),
        ] {
            if !v.is_finite() {
                return Err(invalid(f, format!("must be finite, got {v}")));
            }
        }
        check_nonneg("noise.q_std", self.noise.q_std)?;
        check_nonneg("noise.qd_std", self.noise.qd_std)?;
        if let Some((i, x)) = self
            .saturation
            .torque_limit
            .iter()
            .enumerate()
            .find(|(_, x)| !(x.is_finite() && **x > 0.0))
        {
            return Err(invalid(
                "saturation.torque_limit",
                format!("entry {} must be a positive finite number, got {x}", i + 1),
            ));
        }
        check_positive("divergence.max_joint_rate", self.divergence.max_joint_rate)?;
        check_positive("summary.settle_tol_pos_cm", self.summary.settle_tol_pos_cm)?;
        check_positive(
            "summary.settle_tol_ang_deg",
            self.summary.settle_tol_ang_deg,
        )?;
        if let Some(s) = self.seed {
            if s > i64::MAX as u64 {
                return Err(invalid("seed", "must be below 2^63 (a TOML integer)"));
            }
        }
        if let RobotSpec::Urdf { gravity, tool, .. } = &self.robot {
            if let Some(g) = gravity {
                check_vec("robot.gravity", g, 3)?;
            }
            if tool.is_empty() {
                return Err(invalid("robot.tool", "must name the tool link"));
            }
        }
        Ok(())
    }

    /// The super-twisting gains (after [`ScenarioConfig::validate`]).
    pub fn super_twisting_gains(&self) -> SuperTwistingGains {
        let s = &self.super_twisting;
        SuperTwistingGains {
            k1: arr(&s.k1),
            sigma: s.sigma,
            rho: s.rho,
            big_sigma: s.big_sigma,
            lambda: s.lambda,
        }
    }

    /// The robust super-twisting gains (after [`ScenarioConfig::validate`]).
    pub fn robust_gains(&self) -> RobustGains {
        let r = &self.robust_super_twisting;
        RobustGains {
            k1: arr(&r.k1),
            sigma: r.sigma,
            rho: r.rho,
            big_sigma: r.big_sigma,
            lambda: r.lambda,
            lambda_max: r.lambda_max,
            sigma_threshold: r.sigma_threshold,
            max_rate: r.max_rate,
            boundary_layer: r.boundary_layer,
        }
    }

    /// The PD gains (after [`ScenarioConfig::validate`]).
    pub fn pd_gains(&self) -> PdGains {
        let p = &self.computed_torque;
        PdGains {
            kp: arr(&p.kp),
            kd: arr(&p.kd),
            lambda: p.lambda,
        }
    }

    /// The reference (after [`ScenarioConfig::validate`]).
    pub fn reference(&self) -> Reference {
        config_reference(&self.reference)
    }
}

/// The controller reference a [`ReferenceConfig`] describes (lengths checked by validation).
pub(super) fn config_reference(r: &ReferenceConfig) -> Reference {
    Reference {
        center: arr(&r.center),
        cos_amplitude: arr(&r.cos_amplitude),
        sin_amplitude: arr(&r.sin_amplitude),
        frequency: arr(&r.frequency),
        direction: arr(&r.direction),
    }
}
