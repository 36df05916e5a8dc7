"""Type stubs of cga_robotics: conformal-geometric-algebra kinematics and dynamics of serial
robot arms (the Rust crate cga-robotics), one state or a stack of states per call.

Every ``Model`` method takes one state (``q`` of shape ``(nq,)``) or a stack of ``N`` states
(``q`` of shape ``(N, nq)``, and ``qd``, ``qdd``, ``tau`` of the same shape as ``q``) and
returns one result or the stack of results (a leading ``N``), computed in parallel with the
GIL released. Inputs may be float64 arrays in C or Fortran order, other numeric arrays, or
lists; wrong shapes and non-finite values raise ``ValueError`` naming the argument and the
shape expected. Outputs are new C-ordered float64 arrays. Units: SI (m, rad, kg, s, N, N·m).
"""

from os import PathLike
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]
StrPath = Union[str, PathLike[str]]

class Error(Exception):
    """Base class of the errors raised by cga_robotics (other than ValueError and TypeError
    for bad arguments)."""

class UrdfError(Error):
    """A URDF file could not be read or imported (the message names the file, element or
    joint)."""

class ModelError(Error):
    """A model could not be built (invalid chain or gravity)."""

class DynamicsError(ModelError):
    """Forward dynamics failed: the mass matrix is singular (a joint that moves no mass?)."""

class IkError(Error):
    """Inverse kinematics did not converge."""

    reason: str
    """``"unreachable"`` (stalled away from the target) or ``"not_converged"`` (out of
    iterations while still improving)."""
    best_q: Array
    """The best joint vector found, shape ``(nq,)``."""
    position_error: float
    """Distance of the tool point from the target at ``best_q`` (m)."""
    direction_error: float
    """Angle between the tool z axis and the target's at ``best_q`` (rad)."""
    iterations: Optional[int]
    """Iterations used (``None`` when unreachable)."""
    index: Optional[int]
    """The failing state of a stack (the first one), ``None`` for a single pose."""

class ScenarioError(Error):
    """A simulation scenario is invalid (the message names the file and the field)."""

class Model:
    """The kinematic and dynamic model of a robot (a kinematic tree, or the serial chain to a
    tool), from a URDF or the paper's 5-DOF arm. A model pickles.

    Single-state calls reuse one workspace; stacked calls run on rayon's threads (set
    ``RAYON_NUM_THREADS`` to limit them), one workspace per thread, without the GIL.
    """

    @staticmethod
    def from_urdf(
        path: StrPath,
        tool: Optional[str] = None,
        gravity: Optional[ArrayLike] = None,
        lock: Optional[Mapping[str, float]] = None,
        lock_others: bool = False,
        root: Optional[str] = None,
    ) -> "Model":
        """Without ``tool``: the whole tree of a URDF file (every movable joint a coordinate,
        depth-first from the root; fixed links merged into their body; every link and joint a
        named frame). With ``tool``: the chain from its root link (or ``root``) to the link
        ``tool``, for the serial methods (``tool_pose``, ``jacobian``,
        ``inverse_kinematics``).

        ``gravity``: m/s², world frame, default ``(0, 0, -9.81)``. ``lock``: joint name →
        position (rad or m) at which the joint is held fixed (a gripper finger, or a joint
        of the chain to remove). With ``lock_others``, every other movable joint off the
        root→tool chain is held at 0. Fixed joints are merged; links fixed to a moving body
        add to its mass. Raises ``UrdfError`` (unreadable or invalid file, unknown link or
        joint, a movable branch that is not locked) or ``ModelError``.
        """
    @staticmethod
    def _from_json(json: str, gravity: ArrayLike) -> "Model":
        """The model of a description written by ``__reduce__`` (pickling): the chain as
        JSON and gravity."""
    @staticmethod
    def paper_arm(gravity: Optional[ArrayLike] = None) -> "Model":
        """The paper's 5-DOF arm (e2 up; gravity ``(0, -9.81, 0)`` m/s² unless given)."""
    @property
    def nq(self) -> int:
        """The number of joints (degrees of freedom)."""
    @property
    def name(self) -> str:
        """The robot's name."""
    @property
    def joint_names(self) -> list[str]:
        """The names of the coordinates, the order of ``q`` (mimic joints follow theirs)."""
    @property
    def tool_name(self) -> str:
        """The tool link's name."""
    @property
    def gravity_vector(self) -> Array:
        """Gravity (m/s², world frame), shape ``(3,)``."""
    @property
    def position_limits(self) -> Array:
        """The position limits, shape ``(nq, 2)``: rows ``(lower, upper)``, ±inf where
        unlimited (continuous joints)."""
    def tool_pose(self, q: ArrayLike) -> Array:
        """The tool frame in the world: a ``(4, 4)`` homogeneous transform, or
        ``(N, 4, 4)``."""
    def jacobian(self, q: ArrayLike) -> Array:
        """The geometric Jacobian of the tool frame, ``(6, nq)`` or ``(N, 6, nq)``: rows 0-2
        the tool point's linear velocity, rows 3-5 the angular velocity, world axes
        (Pinocchio's ``LOCAL_WORLD_ALIGNED``)."""
    def mass_matrix(self, q: ArrayLike) -> Array:
        """The joint-space mass matrix ``M(q)``, ``(nq, nq)`` or ``(N, nq, nq)``,
        symmetric."""
    def coriolis_matrix(self, q: ArrayLike, qd: ArrayLike) -> Array:
        """The Coriolis matrix ``C(q, qd)``, ``(nq, nq)`` or ``(N, nq, nq)``: the
        Christoffel-symbol form, for which ``dM/dt - 2C`` is skew-symmetric."""
    def gravity(self, q: ArrayLike) -> Array:
        """The generalised gravity ``g(q)``: the joint torques (forces) that hold the arm at
        ``q``, ``(nq,)`` or ``(N, nq)``."""
    def rnea(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        qdd: ArrayLike,
        f_ext: Optional[Mapping[str, ArrayLike]] = None,
    ) -> Array:
        """Inverse dynamics ``tau = M(q) qdd + C(q, qd) qd + g(q) - sum J_i^T f_i`` (recursive
        Newton-Euler), ``(nq,)`` or ``(N, nq)``. ``f_ext``: ``{"link": [fx, fy, fz, tx, ty,
        tz]}``, the wrench the environment applies to the link, in the link's frame (the
        torque about its origin; Pinocchio's sign)."""
    def aba(
        self,
        q: ArrayLike,
        v: ArrayLike,
        tau: ArrayLike,
        f_ext: Optional[Mapping[str, ArrayLike]] = None,
    ) -> Array:
        """Forward dynamics by the articulated-body algorithm, ``(nv,)`` or ``(N, nv)``;
        ``f_ext`` as for ``rnea``. Raises ``DynamicsError`` if the mass matrix is singular."""
    def nonlinear_effects(self, q: ArrayLike, v: ArrayLike) -> Array:
        """``h(q, v) = C(q, v) v + g(q)``, ``(nv,)`` or ``(N, nv)``."""
    def frame_pose(self, q: ArrayLike, name: str) -> Array:
        """The pose of the frame ``name`` (a URDF link or joint) in the world, ``(4, 4)`` or
        ``(N, 4, 4)``. Raises ``ValueError`` for an unknown frame."""
    def frame_jacobian(
        self, q: ArrayLike, name: str, reference: str = "local_world_aligned"
    ) -> Array:
        """The Jacobian of the frame ``name``, ``(6, nv)`` or ``(N, 6, nv)``, rows [linear;
        angular], in ``"world"``, ``"local"`` or ``"local_world_aligned"`` (Pinocchio's)."""
    def center_of_mass(self, q: ArrayLike) -> Array:
        """The centre of mass of the moving bodies (m, world), ``(3,)`` or ``(N, 3)``."""
    def com_jacobian(self, q: ArrayLike) -> Array:
        """The Jacobian of the centre of mass, world axes, ``(3, nv)`` or ``(N, 3, nv)``."""
    @property
    def nv(self) -> int:
        """The size of the velocity vector (``nq`` on a fixed base)."""
    @property
    def frame_names(self) -> list[str]:
        """The names of the frames: every URDF link and joint."""
    def forward_dynamics(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> Array:
        """Forward dynamics ``qdd = M(q)^-1 (tau - C(q, qd) qd - g(q))``, ``(nq,)`` or
        ``(N, nq)``. Raises ``DynamicsError`` if the mass matrix is singular."""
    def inverse_kinematics(
        self,
        pose: ArrayLike,
        q0: ArrayLike,
        *,
        max_iterations: int = 200,
        position_tolerance: float = 1e-10,
        direction_tolerance: float = 1e-10,
        respect_limits: bool = True,
    ) -> Array:
        """Joint positions that put the tool at ``pose`` (``(4, 4)``, or ``(N, 4, 4)``), from
        the start ``q0`` (``(nq,)``, or ``(N, nq)``; one ``(nq,)`` start serves a whole
        stack); returns ``(nq,)`` or ``(N, nq)``.

        The target is the paper's pose: the tool point (the translation, m) and the tool z
        axis (the third column, normalised); the rotation about the z axis is free.
        Damped least squares (Levenberg-Marquardt) within the joint limits unless
        ``respect_limits=False``. Raises ``IkError`` when it does not converge (for a stack:
        the first state that does not).
        """
    def _time_core(
        self,
        method: str,
        q: ArrayLike,
        qd: Optional[ArrayLike] = None,
        x: Optional[ArrayLike] = None,
        repeat: int = 10000,
    ) -> float:
        """Benchmark helper, not API: seconds per call of the Rust computation behind
        ``method`` on one state, without Python."""

def simulate(scenario: Union[StrPath, Mapping[str, Any]]) -> dict[str, Any]:
    """Runs a closed-loop simulation of a scenario.

    ``scenario``: the path of a TOML scenario file (as for ``cga-arm simulate --config``; a
    relative URDF path in it is relative to the file), or a dict with the same keys (a
    relative URDF path is relative to the working directory; arrays, tuples and
    ``os.PathLike`` values are accepted). ``controller`` picks ``"super-twisting"`` (the
    paper's, the default), ``"computed-torque"`` or ``"robust-super-twisting"``; every one
    honours the robot's effort limits and ``saturation.torque_limit``.

    Returns a dict: one float64 array per column of ``run.csv`` (``t`` (s), ``q1``…, ``qd1``…,
    ``tau1``…, ``x``, ``y``, ``z`` (cm), ``dx``, ``dy``, ``dz``, ``x_ref`` … ``dz_ref``,
    ``e_pos`` (cm), ``e_ang`` (deg), ``s1``…, ``mu1``…), plus ``"summary"``: the dict of
    ``summary.json``. The GIL is released while it runs. Raises ``ScenarioError`` (bad file,
    unknown key, bad value, unreachable start), ``UrdfError`` or ``ModelError`` (the robot),
    ``ValueError``/``TypeError`` for values that are not numbers, strings, lists or dicts.
    """
