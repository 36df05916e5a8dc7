//! Direct kinematics with motors (the paper's eq. 10) and the velocity pass, split the way
//! the algorithms use it.
//!
//! For joint values `q` every joint's motor is `M_j = exp(−q_j S_j / 2)` about its screw
//! axis `S_j` at `q = 0` (`cos(q_j/2) − sin(q_j/2) S_j` for a revolute joint about a unit
//! line, the translator `1 − ½ q_j n ei` for a prismatic one; the paper's `exp(−d n e∞)`
//! lacks the ½). A point or line `Q` fixed to body `i` moves to
//! `Q' = M_1 ⋯ M_i Q M̃_i ⋯ M̃_1` (eq. 10). The passes, each O(n):
//!
//! * [`placements`]: the joint motors and the partial products `P_i = M_1 ⋯ M_i` (one motor
//!   product each), nothing else — what the dynamics need first;
//! * [`forward_kinematics`]: the placements and the tool: the tool frame `P_n F_tool`, the
//!   end-effector point `X'_p = P_n >> X_p` and the orientation line `L'_p = P_n >> L_p` (its
//!   unit direction is the tool z axis), all read from the tool motor;
//! * [`update_axes_and_coms`]: the screw axes in the current pose `S'_j = P_j >> S_j`
//!   (`= P_{j−1} >> S_j`, since `M_j` fixes its own axis: eq. 12's `L'_j`) and the centres
//!   of mass `X'_cm,i = P_i >> X_cm,i`;
//! * [`forward_kinematics_full`]: all of the above (what `forward_kinematics` did before the
//!   passes were split).
//!
//! The algorithms that need axes, centres of mass, inertias or the tool bring them up to
//! date themselves (the workspace remembers which pass each was computed for), so
//! `forward_kinematics` followed by any `*_from_kinematics` routine is always consistent;
//! only the accessors [`Data::axes`] and [`Data::coms`] read whatever the last pass that
//! filled them left. The sandwiches `P >> Q` are applied through the motor's action
//! `x ↦ R x + t` (its rotation matrix and translation, read once per placement), the same
//! numbers as the closed-form sandwich for a fraction of the products.
//!
//! Link frames are `P_i F_i` ([`Data::link_frame`]). The paper's `e0 = ½(e4 − e5)` is taken
//! with the standard sign `eo = ½(e5 − e4)` (so points are null); the motors are unaffected.
//!
//! [`forward_velocities`] adds the body twists `V_i = Σ_{j≤i} q̇_j S'_j` and the axis rates
//! `Ṡ'_j = ½(S'_j V_{λ(j)} − V_{λ(j)} S'_j)` (the commutator: `∂S'_j/∂q_k = S'_j × S'_k` for
//! `k < j`, the same identity as the paper's line Jacobian).

use super::bodies;
use super::sincos::{self, LANES};
use crate::cga::{Line, Motor, MotorAction, Point};
use crate::chain::JointKind;
use crate::model::{check_len, from_parent, Data, Model};
use ga::Commutator;
use nalgebra::Vector3;

/// The motor of one joint at position `q`: `exp(−q S / 2)` about its screw axis `S` at
/// `q = 0` (a unit line for a revolute joint, `n ∧ ei` for a prismatic one).
#[inline]
pub fn joint_motor(kind: JointKind, axis: Line, q: f64) -> Motor {
    match kind {
        JointKind::Revolute => axis.motor(q),
        JointKind::Prismatic => {
            let h = -0.5 * q;
            Motor::new(
                1.0,
                0.0,
                0.0,
                0.0,
                h * axis.e1i,
                h * axis.e2i,
                h * axis.e3i,
                0.0,
            )
        }
    }
}

/// The translation `t` of a normalised motor `M = T R` in closed form: with the rotor
/// `R = s + r12 e12 + r13 e13 + r23 e23` and `M`'s `ei` part `a1 e1i + a2 e2i + a3 e3i +
/// b e123i = −½ t ei R`, the map `t ↦ (a, b)` has orthonormal columns, so `t` is its
/// transpose applied to `−2 (a, b)` (12 products instead of the motor product `M R̃`).
#[inline]
pub(crate) fn motor_translation(m: &Motor) -> Vector3<f64> {
    let (s, r12, r13, r23) = (m.scalar, m.e12, m.e13, m.e23);
    let (a1, a2, a3, b) = (m.e1i, m.e2i, m.e3i, m.e123i);
    Vector3::new(
        -2.0 * (s * a1 + r12 * a2 + r13 * a3 + r23 * b),
        -2.0 * (-r12 * a1 + s * a2 + r23 * a3 - r13 * b),
        -2.0 * (-r13 * a1 - r23 * a2 + s * a3 + r12 * b),
    )
}

/// The action `x ↦ R x + t` of a normalised motor (rotation matrix in closed form,
/// translation by [`motor_translation`]).
#[inline]
pub(crate) fn motor_action(m: &Motor) -> MotorAction {
    MotorAction {
        rotation: m.rotation_matrix(),
        translation: motor_translation(m),
    }
}

/// `M >> L` for a line (screw bivector) through the motor's action: direction `R n`,
/// moment `R m + t × R n`.
#[cfg(test)]
pub(crate) fn act_line(a: &MotorAction, l: &Line) -> Line {
    let n = a.rotation * l.direction();
    let m = a.rotation * l.moment() + a.translation.cross(&n);
    Line::new(n.z, -n.y, n.x, m.x, m.y, m.z)
}

/// `M >> X` for a conformal vector `X = x + α ei + w eo` through the motor's action:
/// `R x + w t + (α + t · R x + ½ w |t|²) ei + w eo`.
#[inline]
pub(crate) fn act_point(a: &MotorAction, p: &Point) -> Point {
    let t = a.translation;
    let rx = a.rotation * Vector3::new(p.e1, p.e2, p.e3);
    let x = rx + t * p.eo;
    Point::new(
        p.eo,
        x.x,
        x.y,
        x.z,
        p.ei + t.dot(&rx) + 0.5 * p.eo * t.norm_squared(),
    )
}

/// The joint motors and the partial products `P_i = M_1 ⋯ M_i` only ([`Data::joint_motors`],
/// [`Data::placements`]). Axes, centres of mass, inertias and the tool are then brought up to
/// date by whichever routine needs them.
///
/// # Panics
///
/// If `q.len() != model.nq()`.
pub fn placements(model: &Model, data: &mut Data, q: &[f64]) {
    // mimic joints: run on the joint-space model, reduce the results (crate::mimic)
    if let Some(mm) = model.mimic_model() {
        return crate::mimic::forward_kinematics(mm, data, q);
    }
    check_len("q", q, model.nq());
    placements_pass(model, data, q);
}

/// [`placements`] without the length check. The half-angle sines and cosines are taken
/// [`LANES`](sincos::LANES) joints at a time ([`sincos`]), then the motors composed.
#[inline]
pub(crate) fn placements_pass(model: &Model, data: &mut Data, q: &[f64]) {
    if model.is_serial() {
        placements_pass_in::<true>(model, data, q);
    } else {
        placements_pass_in::<false>(model, data, q);
    }
}

/// [`placements_pass`] on a chain (`SERIAL`: each placement from the one before, in
/// registers) or a tree.
#[inline(always)]
fn placements_pass_in<const SERIAL: bool>(model: &Model, data: &mut Data, q: &[f64]) {
    let axes = model.axes();
    let kinds = model.joint_kinds();
    let n = axes.len();
    let (q, kinds, axes) = (&q[..n], &kinds[..n], &axes[..n]);
    let parents = &model.parents()[..n];
    let (motors, out) = (&mut data.joint_motors[..n], &mut data.placements[..n]);
    let lanes = &mut data.placement_lanes[..];
    let mut p = Motor::one();
    let (mut half, mut s, mut c) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
    for start in (0..n).step_by(LANES) {
        let len = LANES.min(n - start);
        half[..len]
            .iter_mut()
            .zip(&q[start..start + len])
            .for_each(|(h, q)| *h = 0.5 * q);
        sincos::sin_cos_lanes(&half, &mut s, &mut c);
        for k in 0..len {
            let j = start + k;
            let m = match kinds[j] {
                JointKind::Revolute => revolute_motor(&axes[j], s[k], c[k]),
                JointKind::Prismatic => joint_motor(JointKind::Prismatic, axes[j], q[j]),
            };
            motors[j] = m;
            p = if SERIAL {
                if j == 0 {
                    m
                } else {
                    compose_joint(&p, &m)
                }
            } else {
                match parents[j] {
                    None => m,
                    Some(k) if k + 1 == j => compose_joint(&p, &m),
                    Some(k) => compose_joint(&out[k], &m),
                }
            };
            out[j] = p;
            bodies::set_motor(lanes, j, &p);
        }
    }
    data.fk_generation = data.fk_generation.wrapping_add(1);
}

/// `cos(θ/2) − sin(θ/2) S` from the half angle's sine and cosine (as [`Line::motor`]).
#[inline(always)]
fn revolute_motor(axis: &Line, s: f64, c: f64) -> Motor {
    Motor::new(
        c,
        -s * axis.e12,
        -s * axis.e13,
        -s * axis.e23,
        -s * axis.e1i,
        -s * axis.e2i,
        -s * axis.e3i,
        0.0,
    )
}

/// The motor product `P M` for a joint motor `M` (no `e123i` part: the generated product's
/// four terms with it are left out).
#[inline(always)]
fn compose_joint(p: &Motor, m: &Motor) -> Motor {
    Motor::new(
        p.scalar * m.scalar - p.e12 * m.e12 - p.e13 * m.e13 - p.e23 * m.e23,
        p.scalar * m.e12 + p.e12 * m.scalar - p.e13 * m.e23 + p.e23 * m.e13,
        p.scalar * m.e13 + p.e12 * m.e23 + p.e13 * m.scalar - p.e23 * m.e12,
        p.scalar * m.e23 - p.e12 * m.e13 + p.e13 * m.e12 + p.e23 * m.scalar,
        p.scalar * m.e1i + p.e12 * m.e2i + p.e13 * m.e3i + p.e1i * m.scalar
            - p.e2i * m.e12
            - p.e3i * m.e13
            - p.e123i * m.e23,
        p.scalar * m.e2i - p.e12 * m.e1i + p.e23 * m.e3i + p.e1i * m.e12 + p.e2i * m.scalar
            - p.e3i * m.e23
            + p.e123i * m.e13,
        p.scalar * m.e3i - p.e13 * m.e1i - p.e23 * m.e2i
            + p.e1i * m.e13
            + p.e2i * m.e23
            + p.e3i * m.scalar
            - p.e123i * m.e12,
        p.e12 * m.e3i - p.e13 * m.e2i + p.e23 * m.e1i + p.e1i * m.e23 - p.e2i * m.e13
            + p.e3i * m.e12
            + p.e123i * m.scalar,
    )
}

/// Direct kinematics (eq. 10): the joint motors, the placements and the tool frame, point
/// and orientation line ([`Data::tool_frame`], [`Data::tool_position`],
/// [`Data::tool_line`]). The axes and centres of mass of the current pose follow on demand
/// ([`update_axes_and_coms`], or any algorithm that needs them).
///
/// # Panics
///
/// If `q.len() != model.nq()`.
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    // mimic joints: run on the joint-space model, reduce the results (crate::mimic)
    if let Some(mm) = model.mimic_model() {
        return crate::mimic::forward_kinematics(mm, data, q);
    }
    placements(model, data, q);
    data.ensure_tool(model);
}

/// [`forward_kinematics`] then [`update_axes_and_coms`]: every kinematic field of `data`.
///
/// # Panics
///
/// If `q.len() != model.nq()`.
pub fn forward_kinematics_full(model: &Model, data: &mut Data, q: &[f64]) {
    forward_kinematics(model, data, q);
    data.ensure_axes_and_coms(model);
}

/// The screw axes `S'_j` and the centres of mass `X'_cm,i` in the pose of the last
/// [`placements`] ([`Data::axes`], [`Data::coms`]); nothing is done if they are current.
pub fn update_axes_and_coms(model: &Model, data: &mut Data) {
    data.ensure_axes_and_coms(model);
}

impl Data {
    /// The tool frame, point and line for the current placements, if not current.
    pub(crate) fn ensure_tool(&mut self, model: &Model) {
        if self.tool_generation == self.fk_generation {
            return;
        }
        let tool = match self.placements.get(model.tool_body()) {
            None => model.tool_frame(),
            Some(p) => *p * model.tool_frame(),
        };
        let a = motor_action(&tool);
        self.tool_motor = tool;
        self.tool_point = Point::new(
            1.0,
            a.translation.x,
            a.translation.y,
            a.translation.z,
            0.5 * a.translation.norm_squared(),
        );
        let z = a.rotation.column(2).into_owned();
        let m = a.translation.cross(&z);
        self.tool_line = Line::new(z.z, -z.y, z.x, m.x, m.y, m.z);
        self.tool_generation = self.fk_generation;
    }

    /// The screw axes for the current placements, if not current.
    pub(crate) fn ensure_axes(&mut self, model: &Model) {
        if self.axes_generation != self.fk_generation {
            self.body_pass::<true, false, false>(model);
        }
    }

    /// The axes and the centres of mass for the current placements, if not current.
    pub(crate) fn ensure_axes_and_coms(&mut self, model: &Model) {
        let axes = self.axes_generation != self.fk_generation;
        let coms = self.coms_generation != self.fk_generation;
        match (axes, coms) {
            (true, true) => self.body_pass::<true, true, false>(model),
            (true, false) => self.body_pass::<true, false, false>(model),
            (false, true) => self.body_pass::<false, true, false>(model),
            (false, false) => {}
        }
    }

    /// The axes and the bodies' spatial inertias about the origin for the current
    /// placements, whichever are not current, in one pass over the bodies.
    pub(crate) fn ensure_inertias(&mut self, model: &Model) {
        let axes = self.axes_generation != self.fk_generation;
        let inertias = self.inertia_generation != self.fk_generation;
        match (axes, inertias) {
            (true, true) => self.body_pass::<true, false, true>(model),
            (true, false) => self.body_pass::<true, false, false>(model),
            (false, true) => self.body_pass::<false, false, true>(model),
            (false, false) => {}
        }
    }

    /// One pass over the bodies for the current placements `P_i`: the axes
    /// `S'_i = P_i >> S_i` (`AXES`), the centres of mass `P_i >> X_cm,i` (`COMS`), the
    /// spatial inertias (`INERTIAS`, about the centre of mass `R c + t`), each through the
    /// placement's action `x ↦ R x + t`.
    #[inline]
    fn body_pass<const AXES: bool, const COMS: bool, const INERTIAS: bool>(
        &mut self,
        model: &Model,
    ) {
        let n = self.nq;
        let groups = self.placement_lanes.iter().zip(&model.body_lanes);
        let (axes, coms, inertias) = (
            &mut self.axes[..n],
            &mut self.coms[..n],
            &mut self.inertias[..n],
        );
        let rows = &mut self.axis_rows[..];
        for (g, (p, b)) in groups.enumerate() {
            let (from, count) = (4 * g, 4.min(n - 4 * g));
            bodies::group::<AXES, COMS, INERTIAS>(
                p,
                b,
                count,
                &mut rows[g],
                &mut axes[from..from + count],
                &mut coms[from..from + count],
                &mut inertias[from..from + count],
            );
        }
        let g = self.fk_generation;
        if AXES {
            self.axes_generation = g;
        }
        if COMS {
            self.coms_generation = g;
        }
        if INERTIAS {
            self.inertia_generation = g;
        }
    }
}

/// The velocity pass after the placements: body twists `V_i = Σ_{j≤i} q̇_j S'_j`
/// (screw bivectors: direction = angular velocity, moment = velocity of the body point at the
/// origin) and axis rates `Ṡ'_j = S'_j × V_{λ(j)}` (commutator), into `data`.
///
/// # Panics
///
/// If `qd.len() != model.nq()`.
pub fn forward_velocities(model: &Model, data: &mut Data, qd: &[f64]) {
    // mimic joints: run on the joint-space model, reduce the results (crate::mimic)
    if let Some(mm) = model.mimic_model() {
        return crate::mimic::forward_velocities(mm, data, qd);
    }
    let n = model.nq();
    check_len("qd", qd, n);
    data.ensure_axes(model);
    let axes = &data.axes[..n];
    let parents = &model.parents()[..n];
    let (axes_dot, velocities) = (&mut data.axes_dot[..n], &mut data.velocities[..n]);
    let mut v = Line::zero();
    for j in 0..n {
        let s = axes[j];
        let parent = parents[j];
        let vp = if model.is_serial() {
            from_parent::<true, _>(parent, j, v, velocities, Line::zero())
        } else {
            from_parent::<false, _>(parent, j, v, velocities, Line::zero())
        };
        axes_dot[j] = if parent.is_none() {
            Line::zero()
        } else {
            s.commutator(vp)
        };
        v = vp + s * qd[j];
        velocities[j] = v;
    }
}
