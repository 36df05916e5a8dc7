//! The kinematic and dynamic model of a serial arm in conformal geometric algebra, and the
//! reusable workspace the algorithms write into.
//!
//! A [`Model`] is built once from a [`Chain`] (the world-frame description at `q = 0`):
//!
//! * every joint becomes a **screw axis** `S_j`, a bivector of [`Line`] type: for a revolute
//!   joint the unit line `S_j = n Ie − ei (a × n)` through its axis point `a` with direction
//!   `n` (the paper's eq. 27, `L_j = B_j + ei (x_j ⌋ B_j)`); for a prismatic joint the line at
//!   infinity `S_j = n ∧ ei`. The joint's motor is then `M_j = exp(−q_j S_j / 2)` in both cases
//!   (eq. 10): `cos(q/2) − sin(q/2) S_j` for a revolute joint, the translator
//!   `1 − ½ q n ei` for a prismatic one. (The paper writes the translator `exp(−d n e∞)`,
//!   without the ½; that would translate by `2d`.)
//! * every body keeps its mass, its centre of mass as a conformal point `X_cm = up(c)` and its
//!   inertia tensor about the centre of mass in world axes at `q = 0`;
//! * the tool gives the end-effector point `X_p` and the orientation line `L_p`, the line
//!   through `x_p` along the tool's z axis;
//! * gravity is a Euclidean vector (m/s²).
//!
//! The coefficients of a screw bivector are its Plücker coordinates: for
//! `S = (e12, e13, e23, e1i, e2i, e3i)` the angular part is `ω = (e23, −e13, e12)` (the
//! direction, [`Line::direction`]) and the linear part `v = (e1i, e2i, e3i)` (the moment,
//! [`Line::moment`]) is the velocity of the body point at the origin. The dynamics algorithms
//! use these coordinates as spatial motion vectors in the world frame.
//!
//! A [`Data`] holds every per-call buffer (motors, partial products, transported axes,
//! Jacobians, mass matrix, the Cholesky factor, …), allocated once by [`Data::new`]; none of
//! the algorithms allocates.
//!
//! With mimic joints ([`crate::chain::Mimic`]) the model's coordinates are the independent
//! joints: [`Model::nq`] counts them (the size of `q`, `q̇`, `τ` and of the matrices) and
//! [`Model::njoints`] the chain joints and bodies (the size of the per-joint lists); every
//! algorithm then runs on the joint-space model and reduces its results by the chain rule
//! ([`crate::mimic`]).
//!
//! [`Model::from_chain`] also refuses mass properties whose products overflow (naming the
//! body); a massless chain loads (its kinematics work) and forward dynamics reports the
//! singular mass matrix.
//!
//! # Example
//!
//! ```
//! use cga_robotics::model::{Data, Model};
//! use cga_robotics::{crba, forward_kinematics, jacobian};
//!
//! let model = Model::paper_arm(); // gravity (0, −9.81, 0) m/s²
//! let mut data = Data::new(&model);
//! let q = [0.1, 1.2, 0.3, 1.4, 0.5];
//!
//! forward_kinematics::forward_kinematics(&model, &mut data, &q);
//! let x = data.tool_position(); // metres, world frame
//! let z = data.tool_z_axis(); // unit direction of the orientation line L'_p
//! assert!((z.norm() - 1.0).abs() < 1e-12);
//!
//! // reuse the kinematics just computed: no second forward pass
//! jacobian::jacobians_from_kinematics(&model, &mut data);
//! assert_eq!(data.jacobian().shape(), (6, 5));
//! let m = crba::crba_from_kinematics(&model, &mut data);
//! assert!((m - m.transpose()).amax() < 1e-15);
//! # let _ = x;
//! ```

use crate::cga::{up, Line, Motor, Point};
use crate::chain::{Chain, ChainError, FrameKind, JointKind};
pub(crate) use crate::dynamics::spatial::{SpatialInertia, Sym3, Wrench};
use crate::kinematics::bodies::{AxisLanes, BodyLanes, MotorLanes, IDENTITY_LANES};
use crate::mimic::{MimicData, MimicMap, MimicModel};
use crate::urdf::UrdfError;
use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Matrix6, Point3, Vector3, Vector6};
use std::path::Path;

/// Standard gravity, m/s².
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Why a [`Model`] could not be built.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The chain is invalid.
    #[error("invalid chain: {0}")]
    Chain(#[from] ChainError),
    /// The URDF could not be imported.
    #[error(transparent)]
    Urdf(#[from] UrdfError),
    /// The gravity vector is not finite.
    #[error("gravity must be finite, got {0:?}")]
    NonFiniteGravity([f64; 3]),
    /// A body's mass properties are finite but too large for the dynamics (their products
    /// overflow).
    #[error(
        "body `{body}`: {what} overflows (mass {mass:e} kg, centre of mass {distance:e} m from \
         the origin): the dynamics would be infinite or NaN"
    )]
    Overflow {
        /// The body (URDF link).
        body: String,
        /// Which product.
        what: &'static str,
        /// Its mass.
        mass: f64,
        /// The distance of its centre of mass from the origin at `q = 0`.
        distance: f64,
    },
}

/// Refuses bodies whose spatial inertia about the origin (or its sums over the chain)
/// overflows, which would make every dynamics result infinite or NaN.
fn check_magnitudes(chain: &Chain) -> Result<(), ModelError> {
    let (mut mass, mut first, mut second) = (0.0_f64, 0.0_f64, 0.0_f64);
    for b in chain.bodies.iter().rev() {
        let d = b.com.coords.norm();
        mass += b.mass;
        first += b.mass * d;
        second += b.mass * d * d + b.inertia.amax() * 3.0;
        let what = if !mass.is_finite() {
            Some("the total mass from this body to the tool")
        } else if !first.is_finite() {
            Some("mass × distance")
        } else if !(second.is_finite() && (second * 16.0).is_finite()) {
            Some("the inertia about the origin (mass × distance²)")
        } else {
            None
        };
        if let Some(what) = what {
            return Err(ModelError::Overflow {
                body: b.name.clone(),
                what,
                mass: b.mass,
                distance: d,
            });
        }
    }
    Ok(())
}

/// The conformal model of a serial arm: joint screw axes, bodies and tool at `q = 0`, and
/// gravity. See the [module documentation](self).
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    name: String,
    joint_names: Vec<String>,
    body_names: Vec<String>,
    kinds: Vec<JointKind>,
    axes: Vec<Line>,
    joint_origins: Vec<Point>,
    joint_frames: Vec<Motor>,
    limits: Vec<(f64, f64)>,
    masses: Vec<f64>,
    coms: Vec<Point>,
    inertias: Vec<Matrix3<f64>>,
    /// The same inertias, symmetric storage (what the dynamics rotate).
    pub(crate) inertias_sym: Vec<Sym3>,
    /// The per-body constants four bodies side by side (the per-body pass).
    pub(crate) body_lanes: Vec<BodyLanes>,
    /// The body each joint is mounted on (`None`: the base), an earlier index.
    parents: Vec<Option<usize>>,
    /// Whether `parents[i] = i − 1` for every joint (the serial fast paths apply).
    serial: bool,
    /// The named frames: each fixed to a body (or the base) at its pose at `q = 0`.
    frames: Vec<ModelFrame>,
    tool_body: usize,
    /// Per joint: whether it moves the tool (is a support of the tool body).
    pub(crate) tool_mask: Vec<bool>,
    tool_name: String,
    tool_frame: Motor,
    tool_point: Point,
    tool_line: Line,
    gravity: Vector3<f64>,
    /// The mimic map and the joint-space model, when some joint mimics another.
    mimic: Option<Box<MimicModel>>,
}

impl Model {
    /// The model of a chain, with gravity `gravity` (m/s², world frame; e.g. `(0, 0, −9.81)`
    /// for a z-up URDF). The chain is validated first.
    pub fn from_chain(chain: &Chain, gravity: Vector3<f64>) -> Result<Model, ModelError> {
        chain.validate()?;
        if !gravity.iter().all(|g| g.is_finite()) {
            return Err(ModelError::NonFiniteGravity([
                gravity.x, gravity.y, gravity.z,
            ]));
        }
        check_magnitudes(chain)?;
        let joint_model = Model::joint_space(chain, gravity);
        let Some(map) = MimicMap::from_chain(chain) else {
            return Ok(joint_model);
        };
        let mut model = joint_model.clone();
        model.limits = map
            .coordinate_joints()
            .iter()
            .map(|&j| joint_model.limits[j])
            .collect();
        model.mimic = Some(Box::new(MimicModel { map, joint_model }));
        Ok(model)
    }

    /// The model with every chain joint a coordinate (mimic relations ignored).
    fn joint_space(chain: &Chain, gravity: Vector3<f64>) -> Model {
        let axes = chain
            .joints
            .iter()
            .map(|j| match j.kind {
                JointKind::Revolute => Line::from_point_direction(&j.point, &j.direction),
                JointKind::Prismatic => {
                    Line::new(0.0, 0.0, 0.0, j.direction.x, j.direction.y, j.direction.z)
                }
            })
            .collect();
        let tool_point = chain.tool.point();
        let parents = chain.parent_list();
        let serial = parents
            .iter()
            .enumerate()
            .all(|(i, p)| *p == i.checked_sub(1));
        let mut model = Model {
            serial,
            parents,
            frames: chain
                .frames
                .iter()
                .map(|f| ModelFrame {
                    name: f.name.clone(),
                    kind: f.kind,
                    body: f.body,
                    pose: Motor::from_isometry(&f.pose),
                })
                .collect(),
            tool_body: chain.tool_body(),
            tool_mask: Vec::new(),
            name: chain.name.clone(),
            joint_names: chain.joints.iter().map(|j| j.name.clone()).collect(),
            body_names: chain.bodies.iter().map(|b| b.name.clone()).collect(),
            kinds: chain.joints.iter().map(|j| j.kind).collect(),
            axes,
            joint_origins: chain
                .joints
                .iter()
                .map(|j| up(&Point3::from(j.frame.translation.vector)))
                .collect(),
            joint_frames: chain
                .joints
                .iter()
                .map(|j| Motor::from_isometry(&j.frame))
                .collect(),
            limits: chain.position_limits(),
            masses: chain.bodies.iter().map(|b| b.mass).collect(),
            coms: chain.bodies.iter().map(|b| up(&b.com)).collect(),
            inertias: chain.bodies.iter().map(|b| b.inertia).collect(),
            inertias_sym: chain
                .bodies
                .iter()
                .map(|b| Sym3::from_matrix(&b.inertia))
                .collect(),
            tool_name: chain.tool.name.clone(),
            tool_frame: Motor::from_isometry(&chain.tool.pose),
            tool_point: up(&tool_point),
            tool_line: Line::from_point_direction(&tool_point, &chain.tool.z_axis()),
            gravity,
            mimic: None,
            body_lanes: Vec::new(),
        };
        model.tool_mask = vec![false; model.axes.len()];
        let supports: Vec<usize> = model.supports(model.tool_body).collect();
        for j in supports {
            model.tool_mask[j] = true;
        }
        model.body_lanes =
            BodyLanes::groups(&model.axes, &model.coms, &model.masses, &model.inertias_sym);
        model
    }

    /// The paper's 5-DOF arm ([`Chain::paper_arm`]) with gravity `(0, −9.81, 0)` m/s²
    /// (e2 points up).
    pub fn paper_arm() -> Model {
        Model::from_chain(
            &Chain::paper_arm(),
            Vector3::new(0.0, -STANDARD_GRAVITY, 0.0),
        )
        .expect("the built-in paper arm is a valid chain")
    }

    /// The model of the chain from the root of a URDF file to `tool_link`, with gravity
    /// `gravity` (m/s², world frame).
    pub fn from_urdf_file(
        path: impl AsRef<Path>,
        tool_link: &str,
        gravity: Vector3<f64>,
    ) -> Result<Model, ModelError> {
        Model::from_chain(&Chain::from_urdf_file(path, tool_link)?, gravity)
    }

    /// The model of a URDF file's whole tree ([`Chain::from_urdf_tree_file`], no locked
    /// joint; the tool frame on the last body), with gravity `gravity` (m/s², world frame).
    pub fn from_urdf_tree_file(
        path: impl AsRef<Path>,
        gravity: Vector3<f64>,
    ) -> Result<Model, ModelError> {
        let chain = Chain::from_urdf_tree_file(path, None, &crate::urdf::UrdfOptions::default())?;
        Model::from_chain(&chain, gravity)
    }

    /// The number of coordinates (degrees of freedom): the independent joints, every chain
    /// joint but the mimic ones. `q`, `q̇`, `q̈`, `τ` and the matrices have this size.
    #[inline]
    pub fn nq(&self) -> usize {
        match &self.mimic {
            None => self.axes.len(),
            Some(m) => m.map.n_coordinates(),
        }
    }

    /// The number of chain joints (= bodies), mimic joints included; [`Model::nq`] without
    /// mimic joints. The per-joint lists ([`Model::joint_names`], [`Model::axes`],
    /// [`Data::coms`], …) have this size.
    #[inline]
    pub fn njoints(&self) -> usize {
        self.axes.len()
    }

    /// The mimic map `q_joint = S q + c` when some joint mimics another.
    pub fn mimic(&self) -> Option<&MimicMap> {
        self.mimic.as_deref().map(|m| &m.map)
    }

    /// The mimic part (the hook of every algorithm), `None` without mimic joints.
    #[inline]
    pub(crate) fn mimic_model(&self) -> Option<&MimicModel> {
        self.mimic.as_deref()
    }

    /// The names of the coordinates: the independent joints, in chain order.
    pub fn coordinate_names(&self) -> Vec<&str> {
        match &self.mimic {
            None => self.joint_names.iter().map(String::as_str).collect(),
            Some(m) => m
                .map
                .coordinate_joints()
                .iter()
                .map(|&j| self.joint_names[j].as_str())
                .collect(),
        }
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The chain joint names, base to tool (mimic joints included).
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// Revolute or prismatic, per chain joint.
    pub fn joint_kinds(&self) -> &[JointKind] {
        &self.kinds
    }

    /// The screw axes `S_j` at `q = 0`: unit lines for revolute joints (eq. 27), `n ∧ ei`
    /// for prismatic ones.
    pub fn axes(&self) -> &[Line] {
        &self.axes
    }

    /// The joint frame origins at `q = 0` (conformal points): the child link frames' origins.
    pub fn joint_origins(&self) -> &[Point] {
        &self.joint_origins
    }

    /// The child link frames at `q = 0` as motors.
    pub fn joint_frames(&self) -> &[Motor] {
        &self.joint_frames
    }

    /// The position limits `(lower, upper)` per coordinate, `(−∞, ∞)` when unlimited.
    pub fn position_limits(&self) -> &[(f64, f64)] {
        &self.limits
    }

    /// The body masses (kg).
    pub fn masses(&self) -> &[f64] {
        &self.masses
    }

    /// The centres of mass at `q = 0` as conformal points.
    pub fn coms(&self) -> &[Point] {
        &self.coms
    }

    /// The inertia tensors about the centres of mass, world axes at `q = 0` (kg·m²).
    pub fn inertias(&self) -> &[Matrix3<f64>] {
        &self.inertias
    }

    /// The body each joint is mounted on (`None`: the fixed base); always an earlier index
    /// (Featherstone's λ(i), Pinocchio's `parents`).
    pub fn parents(&self) -> &[Option<usize>] {
        &self.parents
    }

    /// The parent of body `i` (`None`: the base).
    #[inline]
    pub fn parent(&self, i: usize) -> Option<usize> {
        self.parents[i]
    }

    /// Whether the model is a serial chain (each joint mounted on the one before it).
    #[inline]
    pub fn is_serial(&self) -> bool {
        self.serial
    }

    /// The joints that move body `i`, from `i` up to the root (`i` first): its supports.
    pub fn supports(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        std::iter::successors(Some(i), move |&j| self.parents[j])
    }

    /// The named frames (every URDF link and joint of an imported model).
    pub fn frames(&self) -> &[ModelFrame] {
        &self.frames
    }

    /// The index of the frame called `name` (a link frame before a joint frame of that name).
    pub fn frame_id(&self, name: &str) -> Option<usize> {
        let mut found = None;
        for (i, f) in self.frames.iter().enumerate() {
            if f.name == name {
                if f.kind == FrameKind::Link {
                    return Some(i);
                }
                found.get_or_insert(i);
            }
        }
        found
    }

    /// The index of the body called `name` (its URDF link), if any.
    pub fn body_id(&self, name: &str) -> Option<usize> {
        self.body_names.iter().position(|b| b == name)
    }

    /// The body names (the URDF links that joints move, fixed links merged in).
    pub fn body_names(&self) -> &[String] {
        &self.body_names
    }

    /// The body the tool frame is fixed to.
    pub fn tool_body(&self) -> usize {
        self.tool_body
    }

    /// The tool frame's name.
    pub fn tool_name(&self) -> &str {
        &self.tool_name
    }

    /// The tool frame at `q = 0` as a motor.
    pub fn tool_frame(&self) -> Motor {
        self.tool_frame
    }

    /// The end-effector point `X_p` at `q = 0`.
    pub fn tool_point(&self) -> Point {
        self.tool_point
    }

    /// The orientation line `L_p` at `q = 0`: through `x_p` along the tool z axis.
    pub fn tool_line(&self) -> Line {
        self.tool_line
    }

    /// Gravity (m/s², world frame).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// Replaces gravity (m/s², world frame).
    pub fn set_gravity(&mut self, gravity: Vector3<f64>) {
        self.gravity = gravity;
        if let Some(m) = &mut self.mimic {
            m.joint_model.gravity = gravity;
        }
    }

    /// A fresh workspace for this model (same as [`Data::new`]).
    pub fn data(&self) -> Data {
        Data::new(self)
    }
}

/// A named frame of a [`Model`]: fixed to a body (or the base) at `pose` (world, `q = 0`).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelFrame {
    /// The frame's name (a URDF link or joint).
    pub name: String,
    /// Link or joint frame.
    pub kind: FrameKind,
    /// The body it moves with; `None`: the fixed base.
    pub body: Option<usize>,
    /// Its pose at `q = 0` (world) as a motor.
    pub pose: Motor,
}

/// The reusable workspace of the algorithms: every buffer sized once for one [`Model`].
///
/// Each algorithm fills some of these and returns a reference to its main output; the
/// accessors read the latest values. Which call fills what:
///
/// * [`placements`](crate::forward_kinematics::placements): the joint motors and the
///   placements `P_i` only;
/// * [`forward_kinematics`](crate::forward_kinematics::forward_kinematics): those and the
///   tool frame, point and line;
/// * [`update_axes_and_coms`](crate::forward_kinematics::update_axes_and_coms): the world
///   axes `S'_j` and the centres of mass (the routines below bring the axes up to date on
///   demand, the gravity the centres of mass too);
///   [`forward_kinematics_full`](crate::forward_kinematics::forward_kinematics_full): all
///   the kinematic fields at once;
/// * [`jacobians_from_kinematics`](crate::jacobian::jacobians_from_kinematics): the paper's
///   point and line Jacobians, the geometric, z-axis and position Jacobians (and the tool
///   and the axes if they were not current);
/// * [`jacobian_time_derivatives`](crate::jacobian::jacobian_time_derivatives): body
///   velocities, axis rates and the J̇ matrices;
/// * [`crba`](crate::crba::crba): the mass matrix; [`rnea`](crate::rnea::rnea): `τ`;
///   [`generalized_gravity`](crate::gravity::generalized_gravity): `g`;
///   [`coriolis_matrix`](crate::coriolis::coriolis_matrix) and
///   [`coriolis_times_qd`](crate::coriolis::coriolis_times_qd): `C`, `C q̇`;
///   [`forward_dynamics`](crate::forward_dynamics::forward_dynamics) and
///   [`aba`](crate::aba::aba): `q̈` (by the articulated-body algorithm);
///   [`forward_dynamics_crba`](crate::forward_dynamics::forward_dynamics_crba): `q̈`, `M`
///   and the Cholesky factor of `M`.
///
/// The entry points that take `q` run only [`placements`](crate::forward_kinematics::placements)
/// plus what they need, so after `crba` or `rnea` the tool fields are those of an earlier
/// `forward_kinematics`: call it (or [`forward_kinematics_full`](crate::forward_kinematics::forward_kinematics_full))
/// before reading them.
#[derive(Debug, Clone)]
pub struct Data {
    pub(crate) nq: usize,
    // forward kinematics
    pub(crate) joint_motors: Vec<Motor>,
    pub(crate) placements: Vec<Motor>,
    /// The placements four bodies side by side (the per-body pass).
    pub(crate) placement_lanes: Vec<MotorLanes>,
    /// The axes four bodies side by side (with the axes; read by the CRBA).
    pub(crate) axis_rows: Vec<AxisLanes>,
    pub(crate) axes: Vec<Line>,
    pub(crate) coms: Vec<Point>,
    pub(crate) tool_motor: Motor,
    pub(crate) tool_point: Point,
    pub(crate) tool_line: Line,
    /// Incremented by every placements pass; the derived fields compare against it.
    pub(crate) fk_generation: u64,
    pub(crate) tool_generation: u64,
    pub(crate) axes_generation: u64,
    pub(crate) coms_generation: u64,
    // jacobians
    pub(crate) point_jacobian: Vec<Point>,
    pub(crate) line_jacobian: Vec<Line>,
    pub(crate) jacobian: DMatrix<f64>,
    pub(crate) jacobian_z: DMatrix<f64>,
    pub(crate) pose_jacobian: DMatrix<f64>,
    // velocity level
    pub(crate) velocities: Vec<Line>,
    pub(crate) axes_dot: Vec<Line>,
    pub(crate) point_jacobian_dot: Vec<Point>,
    pub(crate) line_jacobian_dot: Vec<Line>,
    pub(crate) jacobian_dot: DMatrix<f64>,
    pub(crate) jacobian_z_dot: DMatrix<f64>,
    pub(crate) pose_jacobian_dot: DMatrix<f64>,
    // dynamics
    pub(crate) inertias: Vec<SpatialInertia>,
    pub(crate) inertia_generation: u64,
    pub(crate) wrenches: Vec<Wrench>,
    /// The body accelerations (screw bivectors, world) of the last RNEA pass.
    pub(crate) accelerations: Vec<Line>,
    /// The composite inertias of the subtrees (CRBA, Coriolis).
    pub(crate) composites: Vec<SpatialInertia>,
    /// The subtree sums of the Coriolis blocks.
    pub(crate) coriolis_blocks: Vec<Matrix6<f64>>,
    /// The subtree sums of `m X_cm` (the generalised gravity).
    pub(crate) com_moments: Vec<Point>,
    /// The external wrenches per body in world axes about the origin (RNEA, ABA).
    pub(crate) external: Vec<Wrench>,
    pub(crate) mass_matrix: DMatrix<f64>,
    pub(crate) tau: DVector<f64>,
    pub(crate) gravity_torques: DVector<f64>,
    pub(crate) coriolis_qd: DVector<f64>,
    pub(crate) coriolis: DMatrix<f64>,
    /// An n×n scratch matrix (the rows of `C` gathered as columns).
    pub(crate) scratch: DMatrix<f64>,
    pub(crate) qdd: DVector<f64>,
    pub(crate) cholesky: DMatrix<f64>,
    pub(crate) rhs: DVector<f64>,
    /// The joint-space workspace of a model with mimic joints.
    pub(crate) mimic: Option<Box<MimicData>>,
    // articulated-body algorithm
    pub(crate) articulated: Vec<Matrix6<f64>>,
    pub(crate) aba_u: Vec<Vector6<f64>>,
    pub(crate) aba_dinv: Vec<f64>,
    pub(crate) aba_bias_tau: Vec<f64>,
    pub(crate) aba_bias: Vec<Vector6<f64>>,
    pub(crate) aba_c: Vec<Vector6<f64>>,
    pub(crate) aba_a: Vec<Vector6<f64>>,
}

impl Data {
    /// A workspace for `model`, every buffer allocated here once.
    pub fn new(model: &Model) -> Data {
        if let Some(mm) = model.mimic_model() {
            return crate::mimic::new_data(mm);
        }
        let n = model.nq();
        let zero_line = Line::zero();
        Data {
            nq: n,
            joint_motors: vec![Motor::one(); n],
            placements: vec![Motor::one(); n],
            placement_lanes: vec![IDENTITY_LANES; n.div_ceil(4)],
            axis_rows: model.body_lanes.iter().map(BodyLanes::axis_rows).collect(),
            axes: model.axes.clone(),
            coms: model.coms.clone(),
            tool_motor: model.tool_frame,
            tool_point: model.tool_point,
            tool_line: model.tool_line,
            fk_generation: 0,
            tool_generation: 0,
            axes_generation: 0,
            coms_generation: 0,
            point_jacobian: vec![Point::zero(); n],
            line_jacobian: vec![zero_line; n],
            jacobian: DMatrix::zeros(6, n),
            jacobian_z: DMatrix::zeros(3, n),
            pose_jacobian: DMatrix::zeros(6, n),
            velocities: vec![zero_line; n],
            axes_dot: vec![zero_line; n],
            point_jacobian_dot: vec![Point::zero(); n],
            line_jacobian_dot: vec![zero_line; n],
            jacobian_dot: DMatrix::zeros(6, n),
            jacobian_z_dot: DMatrix::zeros(3, n),
            pose_jacobian_dot: DMatrix::zeros(6, n),
            inertias: vec![SpatialInertia::default(); n],
            inertia_generation: u64::MAX,
            wrenches: vec![Wrench::default(); n],
            accelerations: vec![zero_line; n],
            composites: vec![SpatialInertia::default(); n],
            coriolis_blocks: vec![Matrix6::zeros(); n],
            com_moments: vec![Point::zero(); n],
            external: vec![Wrench::default(); n],
            mass_matrix: DMatrix::zeros(n, n),
            tau: DVector::zeros(n),
            gravity_torques: DVector::zeros(n),
            coriolis_qd: DVector::zeros(n),
            coriolis: DMatrix::zeros(n, n),
            scratch: DMatrix::zeros(n, n),
            qdd: DVector::zeros(n),
            cholesky: DMatrix::zeros(n, n),
            rhs: DVector::zeros(n),
            mimic: None,
            articulated: vec![Matrix6::zeros(); n],
            aba_u: vec![Vector6::zeros(); n],
            aba_dinv: vec![0.0; n],
            aba_bias_tau: vec![0.0; n],
            aba_bias: vec![Vector6::zeros(); n],
            aba_c: vec![Vector6::zeros(); n],
            aba_a: vec![Vector6::zeros(); n],
        }
    }

    /// The number of joints this workspace is sized for.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// The joint motors `M_j = exp(−q_j S_j / 2)` of the last forward kinematics.
    pub fn joint_motors(&self) -> &[Motor] {
        &self.joint_motors
    }

    /// The partial products `M_1 ⋯ M_i`: the rigid motion of body `i` from `q = 0`.
    pub fn placements(&self) -> &[Motor] {
        &self.placements
    }

    /// The screw axes in the current pose, `S'_j = (M_1⋯M_{j−1}) S_j (M_1⋯M_{j−1})~` (eq. 12).
    pub fn axes(&self) -> &[Line] {
        &self.axes
    }

    /// The centres of mass in the current pose (conformal points).
    pub fn coms(&self) -> &[Point] {
        &self.coms
    }

    /// The centre of mass of body `i` in the current pose (m).
    pub fn com(&self, i: usize) -> Point3<f64> {
        let c = self.coms[i];
        Point3::new(c.e1, c.e2, c.e3)
    }

    /// The frame of body `i`'s link in the current pose: `(M_1⋯M_i) F_i`, `F_i` the link frame
    /// at `q = 0`.
    pub fn link_frame(&self, model: &Model, i: usize) -> Motor {
        self.placements[i] * model.joint_frames[i]
    }

    /// The tool frame in the current pose, `(M_1⋯M_n) F_tool`.
    pub fn tool_frame(&self) -> Motor {
        self.tool_motor
    }

    /// The tool frame in the current pose as an isometry (its translation is the tool point,
    /// its z axis the orientation line's direction).
    pub fn tool_isometry(&self) -> Isometry3<f64> {
        self.tool_motor.to_isometry()
    }

    /// The frame of body `i`'s link in the current pose as an isometry.
    pub fn link_isometry(&self, model: &Model, i: usize) -> Isometry3<f64> {
        self.link_frame(model, i).to_isometry()
    }

    /// The end-effector point `X'_p` (conformal).
    pub fn tool_point(&self) -> Point {
        self.tool_point
    }

    /// The end-effector position (m, world).
    pub fn tool_position(&self) -> Vector3<f64> {
        Vector3::new(self.tool_point.e1, self.tool_point.e2, self.tool_point.e3)
    }

    /// The orientation line `L'_p` in the current pose.
    pub fn tool_line(&self) -> Line {
        self.tool_line
    }

    /// The unit direction of the orientation line: the tool z axis (world).
    pub fn tool_z_axis(&self) -> Vector3<f64> {
        self.tool_line.direction()
    }

    /// The paper's point Jacobian columns `X'_p · S'_j` (eq. 11), conformal vectors
    /// `ẋ + (x · ẋ) ei` per unit joint rate.
    pub fn point_jacobian(&self) -> &[Point] {
        &self.point_jacobian
    }

    /// The paper's line Jacobian columns `½(L'_p S'_j − S'_j L'_p)` (eq. 12): `∂L'_p/∂q_j`.
    pub fn line_jacobian(&self) -> &[Line] {
        &self.line_jacobian
    }

    /// The geometric Jacobian (6×n): rows 0–2 the tool point's linear velocity, rows 3–5 the
    /// angular velocity, world axes (Pinocchio's `LOCAL_WORLD_ALIGNED`).
    pub fn jacobian(&self) -> &DMatrix<f64> {
        &self.jacobian
    }

    /// The Jacobian of the tool z axis, `∂z/∂q` (3×n).
    pub fn jacobian_z_axis(&self) -> &DMatrix<f64> {
        &self.jacobian_z
    }

    /// The pose Jacobian `[s J_position; J_z]` (6×n) of the last
    /// [`pose_jacobian`](crate::jacobian::pose_jacobian) call (`s` its position scale).
    pub fn pose_jacobian(&self) -> &DMatrix<f64> {
        &self.pose_jacobian
    }

    /// The body twists `V_i = Σ_{j≤i} q̇_j S'_j` (screw bivectors) of the last velocity pass.
    pub fn velocities(&self) -> &[Line] {
        &self.velocities
    }

    /// The axis rates `Ṡ'_j` of the last velocity pass.
    pub fn axes_dot(&self) -> &[Line] {
        &self.axes_dot
    }

    /// The time derivatives of the paper's point Jacobian columns.
    pub fn point_jacobian_dot(&self) -> &[Point] {
        &self.point_jacobian_dot
    }

    /// The time derivatives of the paper's line Jacobian columns.
    pub fn line_jacobian_dot(&self) -> &[Line] {
        &self.line_jacobian_dot
    }

    /// `J̇` of the geometric Jacobian (6×n).
    pub fn jacobian_dot(&self) -> &DMatrix<f64> {
        &self.jacobian_dot
    }

    /// `J̇` of the z-axis Jacobian (3×n).
    pub fn jacobian_z_axis_dot(&self) -> &DMatrix<f64> {
        &self.jacobian_z_dot
    }

    /// `J̇` of the pose Jacobian (6×n) of the last
    /// [`pose_jacobian_dot`](crate::jacobian::pose_jacobian_dot) call.
    pub fn pose_jacobian_dot(&self) -> &DMatrix<f64> {
        &self.pose_jacobian_dot
    }

    /// The joint-space mass matrix of the last [`crba`](crate::crba::crba).
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.mass_matrix
    }

    /// The torques of the last [`rnea`](crate::rnea::rnea).
    pub fn tau(&self) -> &DVector<f64> {
        &self.tau
    }

    /// The generalised gravity `g(q)` of the last
    /// [`generalized_gravity`](crate::gravity::generalized_gravity).
    pub fn gravity_torques(&self) -> &DVector<f64> {
        &self.gravity_torques
    }

    /// `C(q, q̇) q̇` of the last [`coriolis_times_qd`](crate::coriolis::coriolis_times_qd).
    pub fn coriolis_times_qd(&self) -> &DVector<f64> {
        &self.coriolis_qd
    }

    /// `C(q, q̇)` of the last [`coriolis_matrix`](crate::coriolis::coriolis_matrix).
    pub fn coriolis_matrix(&self) -> &DMatrix<f64> {
        &self.coriolis
    }

    /// `q̈` of the last [`forward_dynamics`](crate::forward_dynamics::forward_dynamics).
    pub fn qdd(&self) -> &DVector<f64> {
        &self.qdd
    }

    /// The lower Cholesky factor `L` (`M = L Lᵀ`) of the last forward dynamics (upper
    /// triangle unspecified).
    pub fn mass_matrix_cholesky(&self) -> &DMatrix<f64> {
        &self.cholesky
    }
}

/// The value of body `j`'s parent in a pass from the root: `root` for a body on the base,
/// `last` (the value just computed, kept in registers) when the parent is the body before,
/// `all[parent]` otherwise. `SERIAL`: the model is a chain (`parent = j − 1`), known at
/// compile time, so that the serial passes read no parent.
#[inline(always)]
pub(crate) fn from_parent<const SERIAL: bool, T: Copy>(
    parent: Option<usize>,
    j: usize,
    last: T,
    all: &[T],
    root: T,
) -> T {
    if SERIAL {
        return if j == 0 { root } else { last };
    }
    match parent {
        None => root,
        Some(k) if k + 1 == j => last,
        Some(k) => all[k],
    }
}

/// Panics with a clear message when `f_ext` does not hold one wrench per body.
#[inline]
#[track_caller]
pub(crate) fn check_wrenches(model: &Model, f_ext: &[nalgebra::Vector6<f64>]) {
    assert!(
        f_ext.len() == model.njoints(),
        "f_ext has {} wrenches but the model has {} bodies",
        f_ext.len(),
        model.njoints()
    );
}

/// Panics with a clear message when a joint vector has the wrong length.
#[inline]
#[track_caller]
pub(crate) fn check_len(what: &str, v: &[f64], n: usize) {
    assert!(
        v.len() == n,
        "{what} has {} entries but the model has {n} joints",
        v.len()
    );
}
