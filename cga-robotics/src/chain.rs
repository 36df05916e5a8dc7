//! The serial-chain data model: joints, bodies and the tool frame of a robot arm.
//!
//! Everything is plain `nalgebra` `f64` in SI units (metres, kilograms, radians) and is
//! expressed **in the world frame at `q = 0`** — the product-of-exponentials form, in which the
//! paper stores each joint axis as a line at `q = 0` and moves it with the motors of the joints
//! before it. Nothing in a [`Chain`] is relative to a parent link; a kinematics routine moves
//! each stored point, line and frame with the rigid motion of its joint and those before it.
//!
//! A chain is usually built from a URDF (see [`crate::urdf`]) or, for the paper's arm, with
//! [`Chain::paper_arm`].
//!
//! All types implement serde's `Serialize`/`Deserialize` (for configuration files): points and
//! vectors as `[x, y, z]`, inertia tensors as a list of three rows, frames as
//! `{"translation": [x, y, z], "rotation_xyzw": [x, y, z, w]}` (a unit quaternion), joint kinds
//! as `"revolute"`/`"prismatic"`. Directions and quaternions are normalised on reading; a zero
//! one is an error.

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

/// The kind of a movable joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    /// Rotation by `q` radians about the joint axis (right-hand rule about `direction`).
    Revolute,
    /// Translation by `q` metres along the joint axis `direction`.
    Prismatic,
}

/// The limits of a joint, as a URDF `<limit>` gives them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointLimits {
    /// Lowest position (rad for revolute, m for prismatic).
    pub lower: f64,
    /// Highest position (rad for revolute, m for prismatic).
    pub upper: f64,
    /// Largest speed magnitude (rad/s or m/s).
    pub velocity: f64,
    /// Largest torque or force magnitude (N·m or N).
    pub effort: f64,
}

impl JointLimits {
    /// Whether `q` lies within `[lower, upper]`.
    pub fn contains(&self, q: f64) -> bool {
        self.lower <= q && q <= self.upper
    }

    /// `q` clamped to `[lower, upper]`.
    pub fn clamp(&self, q: f64) -> f64 {
        q.max(self.lower).min(self.upper)
    }
}

/// A movable joint of the chain, in the world frame at `q = 0`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    /// The joint's name (the URDF joint name).
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// A point on the joint axis at `q = 0` (world). For a prismatic joint: the joint origin.
    #[serde(with = "serde_point3")]
    pub point: Point3<f64>,
    /// The unit axis direction at `q = 0` (world). Positive `q` turns right-handedly about it
    /// (revolute) or moves along it (prismatic).
    #[serde(with = "serde_unit_vector3")]
    pub direction: Unit<Vector3<f64>>,
    /// The joint's limits; `None` for a continuous joint or when the URDF gives none.
    pub limits: Option<JointLimits>,
    /// The frame of the joint's child link at `q = 0` (world).
    #[serde(with = "serde_isometry3")]
    pub frame: Isometry3<f64>,
    /// When the joint follows another joint of the chain (a URDF `<mimic>`): its position is
    /// then `multiplier * q(leader) + offset` and it is not a coordinate of the model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mimic: Option<Mimic>,
}

/// A joint that follows another: `q = multiplier * q(joint) + offset` (a URDF `<mimic>`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mimic {
    /// The joint followed (an independent joint of the same chain).
    pub joint: String,
    /// `m` in `q = m q_joint + c`.
    pub multiplier: f64,
    /// `c` in `q = m q_joint + c` (rad or m).
    pub offset: f64,
}

/// A rigid body of the chain: its mass properties in the world frame at `q = 0`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// The body's name (the URDF link name of the joint's child link).
    pub name: String,
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass at `q = 0` (world, m).
    #[serde(with = "serde_point3")]
    pub com: Point3<f64>,
    /// Inertia tensor about the centre of mass, world axes at `q = 0` (kg·m²).
    #[serde(with = "serde_matrix3")]
    pub inertia: Matrix3<f64>,
}

impl Body {
    /// A body with no mass and no inertia, its (irrelevant) centre of mass at `com`.
    pub fn massless(name: impl Into<String>, com: Point3<f64>) -> Self {
        Body {
            name: name.into(),
            mass: 0.0,
            com,
            inertia: Matrix3::zeros(),
        }
    }

    /// Whether the body has no mass and a zero inertia tensor.
    pub fn is_massless(&self) -> bool {
        self.mass == 0.0 && self.inertia.iter().all(|&x| x == 0.0)
    }

    /// The body made of `self` and `other` rigidly joined: total mass, combined centre of mass,
    /// and inertia about the combined centre of mass by the parallel-axis theorem. Keeps
    /// `self`'s name. When the total mass is zero the centre of mass stays `self.com`.
    pub fn merged(&self, other: &Body) -> Body {
        let mass = self.mass + other.mass;
        let com = if mass > 0.0 {
            Point3::from((self.com.coords * self.mass + other.com.coords * other.mass) / mass)
        } else {
            self.com
        };
        let inertia = self.inertia_about(&com) + other.inertia_about(&com);
        Body {
            name: self.name.clone(),
            mass,
            com,
            inertia,
        }
    }

    /// The inertia tensor about the point `p` (world axes), by the parallel-axis theorem.
    pub fn inertia_about(&self, p: &Point3<f64>) -> Matrix3<f64> {
        let d = self.com - p;
        self.inertia + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * self.mass
    }
}

/// The tool (end-effector) frame, in the world frame at `q = 0`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ToolFrame {
    /// The frame's name (the URDF tool link name).
    pub name: String,
    /// The tool pose at `q = 0` (world): its translation is the tool point `x_p`, its z axis
    /// the direction of the orientation line `L_p`.
    #[serde(with = "serde_isometry3")]
    pub pose: Isometry3<f64>,
    /// The body the tool is fixed to; `None`: the last body.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body: Option<usize>,
}

/// What a named [`Frame`] marks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FrameKind {
    /// A URDF link's frame (a body's own link or a link fixed to it).
    Link,
    /// A URDF joint's frame (the child link's frame of a fixed or movable joint).
    Joint,
}

/// A named frame fixed to a body (or to the base), in the world frame at `q = 0`: every
/// URDF link and joint is one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// The frame's name (the URDF link or joint name).
    pub name: String,
    /// Link or joint frame.
    pub kind: FrameKind,
    /// The body it moves with; `None`: the fixed base.
    pub body: Option<usize>,
    /// Its pose at `q = 0` (world).
    #[serde(with = "serde_isometry3")]
    pub pose: Isometry3<f64>,
}

impl ToolFrame {
    /// The tool point at `q = 0` (world).
    pub fn point(&self) -> Point3<f64> {
        Point3::from(self.pose.translation.vector)
    }

    /// The tool's z axis at `q = 0` (world): the direction of the orientation line.
    pub fn z_axis(&self) -> Unit<Vector3<f64>> {
        Unit::new_unchecked(self.pose.rotation * Vector3::z())
    }
}

/// A robot: a kinematic tree of joints and bodies (a serial arm is the chain in which each
/// joint hangs from the one before it); all data in the world frame at `q = 0`.
///
/// `joints[i]` moves `bodies[i]` and every body below it in the tree. The tree is given by
/// [`Chain::parents`]: `parents[i]` is the body joint `i` is mounted on (`None`: the fixed
/// base), always an earlier one, so that the bodies are in topological order (depth-first
/// from the root for an imported URDF). An empty `parents` is the serial chain.
///
/// `bodies[i]` is the child link of joint `i` with every link attached to it by fixed joints
/// merged in (total mass, combined centre of mass, combined inertia about it). The base, the
/// root link and what is fixed to it, moves nothing and is kept only for information.
///
/// # Example
///
/// ```
/// use cga_robotics::chain::{Chain, JointKind};
///
/// let arm = Chain::paper_arm();
/// assert_eq!(arm.dof(), 5);
/// assert!(arm.validate().is_ok());
/// // joint 2 turns about +e2 through (-15.3, 25, 0) cm
/// assert_eq!(arm.joints[1].kind, JointKind::Revolute);
/// assert_eq!(arm.joints[1].direction.into_inner(), nalgebra::Vector3::y());
/// assert!((arm.joints[1].point.x + 0.153).abs() < 1e-15);
/// // the tool point, 22.78 cm past joint 5
/// assert!((arm.tool.point() - nalgebra::Point3::new(-0.5328, 0.25, 0.0)).norm() < 1e-15);
///
/// // the same arm read from its URDF
/// # let urdf = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/paper_arm.urdf")).unwrap();
/// let imported = Chain::from_urdf_str(&urdf, "tool").unwrap();
/// assert!(imported.max_difference(&arm).unwrap() < 1e-12);
///
/// // chains serialise (e.g. to JSON) for configuration files
/// let json = serde_json::to_string(&arm).unwrap();
/// let back: Chain = serde_json::from_str(&json).unwrap();
/// assert!(back.max_difference(&arm).unwrap() < 1e-15);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Chain {
    /// The robot's name.
    pub name: String,
    /// The movable joints, each after the one it is mounted on.
    pub joints: Vec<Joint>,
    /// `bodies[i]` is the body moved by `joints[i]` (one body per joint).
    pub bodies: Vec<Body>,
    /// The body each joint is mounted on (`None`: the fixed base), an earlier index; empty
    /// for a serial chain (`parents[i] = i − 1`). See [`Chain::parent`].
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub parents: Vec<Option<usize>>,
    /// Named frames fixed to the bodies or the base (every URDF link and joint); may be empty.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub frames: Vec<Frame>,
    /// The tool frame (the controller's frame), fixed to [`ToolFrame::body`] (the last body by
    /// default).
    pub tool: ToolFrame,
    /// The fixed base (the root link and the links fixed to it), if it has mass; not used in
    /// dynamics.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<Body>,
}

/// What is wrong with a [`Chain`], found by [`Chain::validate`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChainError {
    /// The chain has no joints.
    #[error("the chain has no joints")]
    Empty,
    /// The number of bodies is not the number of joints.
    #[error("the chain has {joints} joints but {bodies} bodies: it needs one body per joint")]
    BodyCountMismatch {
        /// Number of joints.
        joints: usize,
        /// Number of bodies.
        bodies: usize,
    },
    /// Two joints, or two bodies (the base included), share a name, or the tool is named like
    /// a body other than the last one.
    #[error("the name `{name}` is used by two {what}")]
    DuplicateName {
        /// The repeated name.
        name: String,
        /// `"joints"` or `"bodies"`.
        what: &'static str,
    },
    /// A number is NaN or infinite.
    #[error("the {field} of {item} is not finite")]
    NonFinite {
        /// The joint, body or tool, e.g. ``joint `joint1` ``.
        item: String,
        /// Which of its fields, e.g. `point`.
        field: &'static str,
    },
    /// A body has a negative mass.
    #[error("body `{body}` has a negative mass ({mass} kg)")]
    NegativeMass {
        /// The body's name.
        body: String,
        /// Its mass.
        mass: f64,
    },
    /// A body's inertia tensor is not symmetric.
    #[error("body `{body}` has an inertia tensor that is not symmetric")]
    InertiaNotSymmetric {
        /// The body's name.
        body: String,
    },
    /// A body's inertia tensor is not physical: a negative principal moment, or principal
    /// moments that violate the triangle inequality (`I1 + I2 ≥ I3`). A positive semi-definite
    /// tensor (a point mass, a thin rod) is physical.
    #[error(
        "body `{body}` (mass {mass} kg) has an inertia tensor that is not physical: principal \
         moments {:e}, {:e}, {:e} kg m^2 ({reason})", moments[0], moments[1], moments[2]
    )]
    InertiaNotPhysical {
        /// The body's name.
        body: String,
        /// Its mass.
        mass: f64,
        /// The principal moments, ascending.
        moments: [f64; 3],
        /// Which condition fails.
        reason: &'static str,
    },
    /// A joint's `mimic` cannot be followed.
    #[error("joint `{joint}` mimics `{leader}`, {problem}")]
    BadMimic {
        /// The following joint.
        joint: String,
        /// The joint it names.
        leader: String,
        /// What is wrong.
        problem: &'static str,
    },
    /// `parents` is neither empty nor one entry per joint.
    #[error("the chain has {joints} joints but {parents} parents: give one per joint, or none for a serial chain")]
    ParentCountMismatch {
        /// Number of joints.
        joints: usize,
        /// Number of parents.
        parents: usize,
    },
    /// A joint is mounted on a body that does not come before it.
    #[error("joint `{joint}` (index {index}) is mounted on body {parent}, which does not come before it: order the bodies so that every parent comes first")]
    ParentNotBefore {
        /// The joint's name.
        joint: String,
        /// The parent body it names.
        parent: usize,
        /// The joint's index.
        index: usize,
    },
    /// A frame or the tool names a body index the chain does not have.
    #[error("{item} is fixed to body {body}, but the chain has {bodies} bodies")]
    UnknownBody {
        /// The frame or the tool.
        item: String,
        /// The body index it names.
        body: usize,
        /// The number of bodies.
        bodies: usize,
    },
    /// A joint's axis direction is zero.
    #[error("joint `{joint}` has a zero axis direction")]
    ZeroAxis {
        /// The joint's name.
        joint: String,
    },
    /// A joint's axis direction is not a unit vector.
    #[error("joint `{joint}` has an axis direction of length {norm}, not 1")]
    NonUnitAxis {
        /// The joint's name.
        joint: String,
        /// The direction's length.
        norm: f64,
    },
    /// A joint's limits make no sense.
    #[error("joint `{joint}` has invalid limits: {reason}")]
    InvalidLimits {
        /// The joint's name.
        joint: String,
        /// What is wrong.
        reason: String,
    },
}

impl Chain {
    /// The number of degrees of freedom: the movable joints that follow no other (a
    /// [`Mimic`] joint is not one).
    pub fn dof(&self) -> usize {
        self.joints.iter().filter(|j| j.mimic.is_none()).count()
    }

    /// The paper's 5-DOF humanoid arm (eq. 27), in metres, with the choices of
    /// `docs/model.md`: the tool point `(-0.5328, 0.25, 0)` m on the last axis, the tool z axis
    /// `+e3` at `q = 0`, link frames world-aligned on each axis point `x_i`, and the inertias
    /// of `paper_arm.urdf` (solid cylinders of radius 2 cm along e1 for links 1, 3, 5, solid
    /// spheres of radius 2 cm for links 2, 4; about each centre of mass, world-aligned).
    ///
    /// At `q = 0` the arm lies along −e1 and e2 points up (gravity is −9.81 m/s² along e2).
    /// `q = 0` is singular: axes 1, 3, 5 coincide and 2 ∥ 4.
    pub fn paper_arm() -> Chain {
        // (axis direction, point x_i [cm], centre of mass [cm], mass [kg], inertia diagonal)
        #[allow(clippy::type_complexity)]
        let table: [([f64; 3], [f64; 3], [f64; 3], f64, [f64; 3]); 5] = [
            (
                [1.0, 0.0, 0.0],
                [0.0, 25.0, 0.0],
                [-8.91, 24.92, 0.0],
                0.45,
                [9.0e-5, 9.228e-4, 9.228e-4],
            ),
            (
                [0.0, 1.0, 0.0],
                [-15.3, 25.0, 0.0],
                [-15.23, 25.0, 0.1],
                0.05,
                [8.0e-6, 8.0e-6, 8.0e-6],
            ),
            (
                [1.0, 0.0, 0.0],
                [-15.3, 25.0, 0.0],
                [-21.8, 25.1, 0.0],
                0.34,
                [6.8e-5, 6.886e-4, 6.886e-4],
            ),
            (
                [0.0, 1.0, 0.0],
                [-30.5, 25.0, 0.0],
                [-31.08, 25.23, 0.79],
                0.10,
                [1.6e-5, 1.6e-5, 1.6e-5],
            ),
            (
                [-1.0, 0.0, 0.0],
                [-30.5, 25.0, 0.0],
                [-41.89, 25.22, 0.0],
                0.11,
                [2.2e-5, 4.867e-4, 4.867e-4],
            ),
        ];
        let cm = |v: [f64; 3]| Point3::new(v[0] / 100.0, v[1] / 100.0, v[2] / 100.0);
        // the limits paper_arm.urdf gives (±3.1416 rad, rounded, not π)
        #[allow(clippy::approx_constant)]
        let limits = JointLimits {
            lower: -3.1416,
            upper: 3.1416,
            velocity: 10.0,
            effort: 10.0,
        };
        let mut joints = Vec::new();
        let mut bodies = Vec::new();
        for (i, (dir, x, com, mass, diag)) in table.iter().enumerate() {
            let point = cm(*x);
            joints.push(Joint {
                name: format!("joint{}", i + 1),
                kind: JointKind::Revolute,
                point,
                direction: Unit::new_unchecked(Vector3::from(*dir)),
                limits: Some(limits),
                frame: Isometry3::from_parts(
                    Translation3::from(point.coords),
                    UnitQuaternion::identity(),
                ),
                mimic: None,
            });
            bodies.push(Body {
                name: format!("link{}", i + 1),
                mass: *mass,
                com: cm(*com),
                inertia: Matrix3::from_diagonal(&Vector3::from(*diag)),
            });
        }
        Chain {
            name: "paper_arm".to_owned(),
            joints,
            bodies,
            tool: ToolFrame {
                name: "tool".to_owned(),
                pose: Isometry3::from_parts(
                    Translation3::new(-0.5328, 0.25, 0.0),
                    UnitQuaternion::identity(),
                ),
                body: None,
            },
            parents: Vec::new(),
            frames: Vec::new(),
            base: None,
        }
    }

    /// The body joint `i` is mounted on (`None`: the fixed base): `parents[i]`, or `i − 1` for
    /// a serial chain (empty `parents`).
    ///
    /// # Panics
    ///
    /// If `i` is not a joint index (or `parents` has the wrong length; see
    /// [`Chain::validate`]).
    pub fn parent(&self, i: usize) -> Option<usize> {
        assert!(i < self.joints.len(), "joint {i} of {}", self.joints.len());
        if self.parents.is_empty() {
            i.checked_sub(1)
        } else {
            self.parents[i]
        }
    }

    /// The parent of every joint (see [`Chain::parent`]).
    pub fn parent_list(&self) -> Vec<Option<usize>> {
        (0..self.joints.len()).map(|i| self.parent(i)).collect()
    }

    /// The parents, `None` when `parents` has the wrong length.
    fn parent_list_checked(&self) -> Option<Vec<Option<usize>>> {
        (self.parents.is_empty() || self.parents.len() == self.joints.len())
            .then(|| self.parent_list())
    }

    /// The body the tool is fixed to: [`ToolFrame::body`], or the last body.
    pub fn tool_body(&self) -> usize {
        self.tool
            .body
            .unwrap_or(self.joints.len().saturating_sub(1))
    }

    /// The limits of each joint, in order (`None` for a continuous joint).
    pub fn joint_limits(&self) -> Vec<Option<JointLimits>> {
        self.joints.iter().map(|j| j.limits).collect()
    }

    /// The position range `(lower, upper)` of each joint, `(-∞, ∞)` where there are no limits.
    pub fn position_limits(&self) -> Vec<(f64, f64)> {
        self.joints
            .iter()
            .map(|j| {
                j.limits
                    .map_or((f64::NEG_INFINITY, f64::INFINITY), |l| (l.lower, l.upper))
            })
            .collect()
    }

    /// The names of the joints, in order.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// The total mass of the moving bodies (the base excluded).
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }

    /// Checks that the chain is usable: at least one joint, one body per joint, unique names,
    /// finite numbers, unit axis directions, non-negative masses, physical inertia tensors for
    /// the moving bodies (symmetric, positive semi-definite, principal moments satisfying the
    /// triangle inequality: a point mass's zero tensor is fine; the base, which moves nothing,
    /// only needs finite numbers and a non-negative mass), mimic joints that follow an
    /// independent joint of the chain, and `lower ≤ upper`,
    /// `velocity ≥ 0`, `effort ≥ 0` in the limits. The first problem found is returned.
    pub fn validate(&self) -> Result<(), ChainError> {
        if self.joints.is_empty() {
            return Err(ChainError::Empty);
        }
        if self.bodies.len() != self.joints.len() {
            return Err(ChainError::BodyCountMismatch {
                joints: self.joints.len(),
                bodies: self.bodies.len(),
            });
        }
        let n = self.joints.len();
        if !self.parents.is_empty() && self.parents.len() != n {
            return Err(ChainError::ParentCountMismatch {
                joints: n,
                parents: self.parents.len(),
            });
        }
        for (i, p) in self.parents.iter().enumerate() {
            if matches!(p, Some(p) if *p >= i) {
                return Err(ChainError::ParentNotBefore {
                    joint: self.joints[i].name.clone(),
                    parent: p.unwrap_or(0),
                    index: i,
                });
            }
        }
        if self.tool.body.is_some_and(|b| b >= n) {
            return Err(ChainError::UnknownBody {
                item: format!("tool `{}`", self.tool.name),
                body: self.tool.body.unwrap_or(0),
                bodies: n,
            });
        }
        let mut frame_names = BTreeSet::new();
        for f in &self.frames {
            if f.body.is_some_and(|b| b >= n) {
                return Err(ChainError::UnknownBody {
                    item: format!("frame `{}`", f.name),
                    body: f.body.unwrap_or(0),
                    bodies: n,
                });
            }
            if !isometry_finite(&f.pose) {
                return Err(ChainError::NonFinite {
                    item: format!("frame `{}`", f.name),
                    field: "pose",
                });
            }
            if !frame_names.insert((f.name.as_str(), f.kind)) {
                return Err(ChainError::DuplicateName {
                    name: f.name.clone(),
                    what: "frames",
                });
            }
        }
        let mut names = BTreeSet::new();
        for j in &self.joints {
            if !names.insert(j.name.as_str()) {
                return Err(ChainError::DuplicateName {
                    name: j.name.clone(),
                    what: "joints",
                });
            }
        }
        let mut names = BTreeSet::new();
        for b in self.bodies.iter().chain(self.base.iter()) {
            if !names.insert(b.name.as_str()) {
                return Err(ChainError::DuplicateName {
                    name: b.name.clone(),
                    what: "bodies",
                });
            }
        }
        // the tool may be named like its body (it is then that link's frame), not another
        let last = self.bodies.get(self.tool_body()).map(|b| b.name.as_str());
        if names.contains(self.tool.name.as_str()) && last != Some(self.tool.name.as_str()) {
            return Err(ChainError::DuplicateName {
                name: self.tool.name.clone(),
                what: "bodies (one of them the tool)",
            });
        }
        for j in &self.joints {
            let item = || format!("joint `{}`", j.name);
            let non_finite = |field| ChainError::NonFinite {
                item: item(),
                field,
            };
            if !all_finite(j.point.coords.iter()) {
                return Err(non_finite("point"));
            }
            if !all_finite(j.direction.iter()) {
                return Err(non_finite("direction"));
            }
            if !isometry_finite(&j.frame) {
                return Err(non_finite("frame"));
            }
            let norm = j.direction.norm();
            if norm < 1e-9 {
                return Err(ChainError::ZeroAxis {
                    joint: j.name.clone(),
                });
            }
            if (norm - 1.0).abs() > 1e-9 {
                return Err(ChainError::NonUnitAxis {
                    joint: j.name.clone(),
                    norm,
                });
            }
            if let Some(m) = &j.mimic {
                let bad = |problem| ChainError::BadMimic {
                    joint: j.name.clone(),
                    leader: m.joint.clone(),
                    problem,
                };
                if !(m.multiplier.is_finite() && m.offset.is_finite()) {
                    return Err(bad("with a multiplier or offset that is not finite"));
                }
                match self.joints.iter().find(|k| k.name == m.joint) {
                    None => return Err(bad("which is not a joint of the chain")),
                    Some(k) if k.name == j.name => return Err(bad("itself")),
                    Some(k) if k.mimic.is_some() => {
                        return Err(bad("which is itself a mimic joint"))
                    }
                    Some(_) => {}
                }
            }
            if let Some(l) = &j.limits {
                let invalid = |reason: String| ChainError::InvalidLimits {
                    joint: j.name.clone(),
                    reason,
                };
                if l.lower.is_nan() || l.upper.is_nan() {
                    return Err(invalid("a position limit is NaN".to_owned()));
                }
                if l.lower > l.upper {
                    return Err(invalid(format!("lower {} > upper {}", l.lower, l.upper)));
                }
                if [l.velocity, l.effort]
                    .iter()
                    .any(|x| x.is_nan() || *x < 0.0)
                {
                    return Err(invalid(format!(
                        "velocity {} and effort {} must be non-negative",
                        l.velocity, l.effort
                    )));
                }
            }
        }
        for b in &self.bodies {
            validate_body(b, true)?;
        }
        // the base moves nothing: only its numbers are checked, not that its inertia is physical
        if let Some(b) = &self.base {
            validate_body(b, false)?;
        }
        if !isometry_finite(&self.tool.pose) {
            return Err(ChainError::NonFinite {
                item: format!("tool `{}`", self.tool.name),
                field: "pose",
            });
        }
        Ok(())
    }

    /// The largest absolute difference between the numbers of two chains of the same
    /// structure (joint points, directions, frames as rotation matrices and translations,
    /// limits, masses, centres of mass, inertias, tool pose, base), or `None` when the
    /// structure differs (names, joint kinds, counts, presence of limits or base).
    ///
    /// Note that two joint points anywhere on the same axis line describe the same revolute
    /// joint; this compares the stored points.
    pub fn max_difference(&self, other: &Chain) -> Option<f64> {
        if self.name != other.name
            || self.parent_list_checked() != other.parent_list_checked()
            || self.joints.len() != other.joints.len()
            || self.bodies.len() != other.bodies.len()
            || self.tool.name != other.tool.name
            || self.base.is_some() != other.base.is_some()
        {
            return None;
        }
        let mut worst = 0.0_f64;
        let mut upd = |a: f64, b: f64| {
            let d = if a == b { 0.0 } else { (a - b).abs() };
            // NaN differences count as infinitely large
            worst = if d.is_nan() {
                f64::INFINITY
            } else {
                worst.max(d)
            };
        };
        for (a, b) in self.joints.iter().zip(&other.joints) {
            if a.name != b.name || a.kind != b.kind || a.limits.is_some() != b.limits.is_some() {
                return None;
            }
            a.point
                .iter()
                .zip(b.point.iter())
                .for_each(|(x, y)| upd(*x, *y));
            a.direction
                .iter()
                .zip(b.direction.iter())
                .for_each(|(x, y)| upd(*x, *y));
            isometry_numbers(&a.frame)
                .iter()
                .zip(isometry_numbers(&b.frame).iter())
                .for_each(|(x, y)| upd(*x, *y));
            if let (Some(la), Some(lb)) = (&a.limits, &b.limits) {
                upd(la.lower, lb.lower);
                upd(la.upper, lb.upper);
                upd(la.velocity, lb.velocity);
                upd(la.effort, lb.effort);
            }
        }
        let bodies_a = self.bodies.iter().chain(self.base.iter());
        let bodies_b = other.bodies.iter().chain(other.base.iter());
        for (a, b) in bodies_a.zip(bodies_b) {
            if a.name != b.name {
                return None;
            }
            upd(a.mass, b.mass);
            a.com
                .iter()
                .zip(b.com.iter())
                .for_each(|(x, y)| upd(*x, *y));
            a.inertia
                .iter()
                .zip(b.inertia.iter())
                .for_each(|(x, y)| upd(*x, *y));
        }
        isometry_numbers(&self.tool.pose)
            .iter()
            .zip(isometry_numbers(&other.tool.pose).iter())
            .for_each(|(x, y)| upd(*x, *y));
        Some(worst)
    }
}

fn validate_body(b: &Body, physical: bool) -> Result<(), ChainError> {
    let non_finite = |field| ChainError::NonFinite {
        item: format!("body `{}`", b.name),
        field,
    };
    if !b.mass.is_finite() {
        return Err(non_finite("mass"));
    }
    if !all_finite(b.com.coords.iter()) {
        return Err(non_finite("centre of mass"));
    }
    if !all_finite(b.inertia.iter()) {
        return Err(non_finite("inertia"));
    }
    if b.mass < 0.0 {
        return Err(ChainError::NegativeMass {
            body: b.name.clone(),
            mass: b.mass,
        });
    }
    let scale = b.inertia.amax();
    if (b.inertia - b.inertia.transpose()).amax() > 1e-12 * scale.max(f64::MIN_POSITIVE) {
        return Err(ChainError::InertiaNotSymmetric {
            body: b.name.clone(),
        });
    }
    if b.is_massless() || !physical {
        return Ok(());
    }
    let sym = (b.inertia + b.inertia.transpose()) * 0.5;
    let mut m = nalgebra::SymmetricEigen::try_new(sym, 1e-15, 1000).map_or([f64::NAN; 3], |e| {
        [e.eigenvalues[0], e.eigenvalues[1], e.eigenvalues[2]]
    });
    m.sort_by(f64::total_cmp);
    // rounding of the eigen-decomposition relative to the largest moment, and an absolute
    // 1e-18 kg m² for tensors that are zero but for rounding
    let tol = 1e-9 * m[2].abs() + 1e-18;
    let reason = if m.iter().any(|x| x.is_nan()) {
        Some("no eigen-decomposition")
    } else if m[0] < -tol {
        Some("a negative moment")
    } else if m[0] + m[1] < m[2] - tol {
        Some("the two smaller sum to less than the largest: the triangle inequality fails")
    } else {
        None
    };
    match reason {
        None => Ok(()),
        Some(reason) => Err(ChainError::InertiaNotPhysical {
            body: b.name.clone(),
            mass: b.mass,
            moments: m,
            reason,
        }),
    }
}

fn all_finite<'a>(mut it: impl Iterator<Item = &'a f64>) -> bool {
    it.all(|x| x.is_finite())
}

fn isometry_finite(iso: &Isometry3<f64>) -> bool {
    all_finite(iso.translation.vector.iter()) && all_finite(iso.rotation.coords.iter())
}

/// Translation followed by the rotation matrix (column-major) of an isometry.
fn isometry_numbers(iso: &Isometry3<f64>) -> [f64; 12] {
    let r = iso.rotation.to_rotation_matrix();
    let t = iso.translation.vector;
    let mut out = [0.0; 12];
    out[..3].copy_from_slice(t.as_slice());
    out[3..].copy_from_slice(r.matrix().as_slice());
    out
}

/// Serde as `[x, y, z]`.
mod serde_point3 {
    use nalgebra::Point3;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(p: &Point3<f64>, s: S) -> Result<S::Ok, S::Error> {
        [p.x, p.y, p.z].serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Point3<f64>, D::Error> {
        let [x, y, z] = <[f64; 3]>::deserialize(d)?;
        Ok(Point3::new(x, y, z))
    }
}

/// Serde as `[x, y, z]`, normalised on reading (a zero vector is an error).
mod serde_unit_vector3 {
    use nalgebra::{Unit, Vector3};
    use serde::{de::Error, Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &Unit<Vector3<f64>>, s: S) -> Result<S::Ok, S::Error> {
        [v.x, v.y, v.z].serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Unit<Vector3<f64>>, D::Error> {
        let v = Vector3::from(<[f64; 3]>::deserialize(d)?);
        if !v.iter().all(|x| x.is_finite()) {
            return Err(D::Error::custom("direction is not finite"));
        }
        Unit::try_new(v, 1e-12).ok_or_else(|| D::Error::custom("direction is zero"))
    }
}

/// Serde as three rows `[[a, b, c], [d, e, f], [g, h, i]]`.
mod serde_matrix3 {
    use nalgebra::Matrix3;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(m: &Matrix3<f64>, s: S) -> Result<S::Ok, S::Error> {
        let rows: [[f64; 3]; 3] = std::array::from_fn(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]]);
        rows.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Matrix3<f64>, D::Error> {
        let rows = <[[f64; 3]; 3]>::deserialize(d)?;
        Ok(Matrix3::from_fn(|i, j| rows[i][j]))
    }
}

/// Serde as `{"translation": [x, y, z], "rotation_xyzw": [x, y, z, w]}` (a unit quaternion,
/// normalised on reading; a zero quaternion is an error).
mod serde_isometry3 {
    use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
    use serde::{de::Error, Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize)]
    struct Repr {
        translation: [f64; 3],
        rotation_xyzw: [f64; 4],
    }

    pub fn serialize<S: Serializer>(iso: &Isometry3<f64>, s: S) -> Result<S::Ok, S::Error> {
        let t = iso.translation.vector;
        let q = iso.rotation.coords; // [i, j, k, w]
        Repr {
            translation: [t.x, t.y, t.z],
            rotation_xyzw: [q.x, q.y, q.z, q.w],
        }
        .serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Isometry3<f64>, D::Error> {
        let r = Repr::deserialize(d)?;
        let [x, y, z, w] = r.rotation_xyzw;
        let q = Quaternion::new(w, x, y, z);
        if !q.coords.iter().all(|v| v.is_finite()) {
            return Err(D::Error::custom("rotation is not finite"));
        }
        let q = UnitQuaternion::try_new(q, 1e-12)
            .ok_or_else(|| D::Error::custom("rotation quaternion is zero"))?;
        let [tx, ty, tz] = r.translation;
        Ok(Isometry3::from_parts(Translation3::new(tx, ty, tz), q))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_arm_is_valid() {
        let arm = Chain::paper_arm();
        assert_eq!(arm.dof(), 5);
        arm.validate().unwrap();
        assert!((arm.total_mass() - 1.05).abs() < 1e-12);
    }

    #[test]
    fn validate_finds_problems() {
        let arm = Chain::paper_arm();

        let mut c = arm.clone();
        c.joints.clear();
        c.bodies.clear();
        assert_eq!(c.validate(), Err(ChainError::Empty));

        let mut c = arm.clone();
        c.bodies.pop();
        assert!(matches!(
            c.validate(),
            Err(ChainError::BodyCountMismatch { .. })
        ));

        let mut c = arm.clone();
        c.joints[2].point.x = f64::NAN;
        let e = c.validate().unwrap_err();
        assert!(e.to_string().contains("joint3"), "{e}");

        let mut c = arm.clone();
        c.bodies[1].mass = -1.0;
        assert!(
            matches!(c.validate(), Err(ChainError::NegativeMass { ref body, .. }) if body == "link2")
        );

        let mut c = arm.clone();
        c.bodies[3].inertia[(2, 2)] = -1e-6;
        let e = c.validate().unwrap_err();
        assert!(
            matches!(e, ChainError::InertiaNotPhysical { ref body, reason, .. } if body == "link4" && reason.contains("negative")),
            "{e}"
        );

        let mut c = arm.clone();
        c.bodies[3].inertia[(0, 1)] = 1e-6;
        assert!(matches!(
            c.validate(),
            Err(ChainError::InertiaNotSymmetric { .. })
        ));

        // a massless body with zero inertia is fine, and so is a point mass (zero inertia) or
        // a thin rod (one zero moment); moments that violate the triangle inequality are not
        let mut c = arm.clone();
        c.bodies[4] = Body::massless("link5", c.bodies[4].com);
        c.validate().unwrap();
        c.bodies[4].mass = 0.1;
        c.validate().unwrap();
        c.bodies[4].inertia = Matrix3::from_diagonal(&Vector3::new(0.0, 1e-3, 1e-3));
        c.validate().unwrap();
        c.bodies[4].inertia = Matrix3::from_diagonal(&Vector3::new(1e-3, 1e-3, 2.1e-3));
        assert!(matches!(
            c.validate(),
            Err(ChainError::InertiaNotPhysical { reason, .. }) if reason.contains("triangle")
        ));

        let mut c = arm.clone();
        c.joints[0].direction = Unit::new_unchecked(Vector3::zeros());
        assert!(
            matches!(c.validate(), Err(ChainError::ZeroAxis { ref joint }) if joint == "joint1")
        );

        let mut c = arm.clone();
        c.joints[0].direction = Unit::new_unchecked(Vector3::new(2.0, 0.0, 0.0));
        assert!(matches!(c.validate(), Err(ChainError::NonUnitAxis { .. })));

        let mut c = arm.clone();
        c.joints[1].limits = Some(JointLimits {
            lower: 1.0,
            upper: -1.0,
            velocity: 1.0,
            effort: 1.0,
        });
        assert!(
            matches!(c.validate(), Err(ChainError::InvalidLimits { ref joint, .. }) if joint == "joint2")
        );

        let mut c = arm.clone();
        c.joints[1].name = "joint1".into();
        assert!(matches!(
            c.validate(),
            Err(ChainError::DuplicateName { .. })
        ));
    }

    #[test]
    fn merge_uses_parallel_axis_theorem() {
        // two unit point masses 2 m apart: I about the middle = 2 * 1 * 1^2 across the line
        let a = Body {
            name: "a".into(),
            mass: 1.0,
            com: Point3::new(-1.0, 0.0, 0.0),
            inertia: Matrix3::zeros(),
        };
        let b = Body {
            name: "b".into(),
            mass: 1.0,
            com: Point3::new(1.0, 0.0, 0.0),
            inertia: Matrix3::zeros(),
        };
        let m = a.merged(&b);
        assert_eq!(m.mass, 2.0);
        assert_eq!(m.com, Point3::origin());
        assert_eq!(
            m.inertia,
            Matrix3::from_diagonal(&Vector3::new(0.0, 2.0, 2.0))
        );
    }

    #[test]
    fn serde_round_trip() {
        let arm = Chain::paper_arm();
        let json = serde_json::to_string_pretty(&arm).unwrap();
        let back: Chain = serde_json::from_str(&json).unwrap();
        assert!(back.max_difference(&arm).unwrap() < 1e-15);
        let mut value: serde_json::Value = serde_json::from_str(&json).unwrap();
        value["joints"][0]["direction"] = serde_json::json!([0.0, 0.0, 0.0]);
        assert!(serde_json::from_value::<Chain>(value.clone()).is_err());
        value["joints"][0]["direction"] = serde_json::json!([2.0, 0.0, 0.0]);
        let c = serde_json::from_value::<Chain>(value).unwrap();
        assert_eq!(c.joints[0].direction.into_inner(), Vector3::x());
    }
}
