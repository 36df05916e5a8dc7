"""Whole fixed-base robots of example-robot-data (a humanoid, a two-armed robot, a hand)
against Pinocchio, joint order matched by name: frame placements, frame Jacobians in the three
references, the mass matrix, RNEA and ABA with and without external wrenches, gravity, the
nonlinear effects, the Coriolis matrix, the centre of mass and its Jacobian.

Pinocchio's model is built with ``mimic=True``, so that its mimic joints follow their leaders
as ours do (its velocity vector then holds the independent joints only).
"""

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import cga_robotics as cr

from conftest import assert_close

erd = pytest.importorskip("example_robot_data")

GRAVITY = (0.0, 0.0, -9.81)
TOL = 1e-9


def robots_dir():
    """The URDF folder that the example-robot-data wheel installs."""
    for base in map(Path, pin.__path__ + [p for p in __import__("sys").path if p]):
        for parent in [base, *base.parents][:6]:
            d = parent / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
            if d.is_dir():
                return d
    pytest.skip("example-robot-data's robots folder not found")


ROBOTS = {
    "talos_full": "talos_data/robots/talos_full_v2.urdf",
    "baxter": "baxter_description/urdf/baxter.urdf",
    "allegro_hand": "allegro_hand_description/urdf/allegro_right_hand.urdf",
}


class Pair:
    """Our whole-tree model and Pinocchio's of the same URDF, and the index maps."""

    def __init__(self, rel):
        path = robots_dir() / rel
        self.ours = cr.Model.from_urdf(path, gravity=GRAVITY)
        self.pm = pin.buildModelFromUrdf(str(path), mimic=True)
        self.pm.gravity = pin.Motion(np.array([*GRAVITY, 0, 0, 0]))
        self.pd = self.pm.createData()
        # our coordinate i is Pinocchio's velocity index idx[i]
        self.idx = np.array([self.pm.joints[self.pm.getJointId(n)].idx_v for n in self.ours.joint_names])
        assert self.ours.nv == self.pm.nv, (self.ours.nv, self.pm.nv)
        assert sorted(self.idx) == list(range(self.pm.nv))

    def to_pin_v(self, x):
        out = np.zeros(self.pm.nv)
        out[self.idx] = x
        return out

    def to_pin_q(self, q):
        return pin.integrate(self.pm, pin.neutral(self.pm), self.to_pin_v(q))

    def from_pin_v(self, x):
        return np.asarray(x)[..., self.idx]

    def from_pin_matrix(self, m):
        return np.asarray(m)[np.ix_(self.idx, self.idx)]

    def states(self, n, seed):
        rng = np.random.default_rng(seed)
        lim = self.ours.position_limits
        lo = np.where(np.isfinite(lim[:, 0]), lim[:, 0], -np.pi)
        hi = np.where(np.isfinite(lim[:, 1]), lim[:, 1], np.pi)
        nv = self.ours.nv
        for _ in range(n):
            yield (
                rng.uniform(lo, hi),
                rng.uniform(-1, 1, nv),
                rng.uniform(-1, 1, nv),
            )

    def link_frames(self):
        """Names of the links that both models have as frames."""
        ours = set(self.ours.frame_names)
        return [f.name for f in self.pm.frames if f.type == pin.FrameType.BODY and f.name in ours]

    def body_links(self):
        """Links that are the child of a movable joint (Pinocchio's joint frames)."""
        names = set(self.ours.frame_names)
        out = []
        for jid in range(1, self.pm.njoints):
            for f in self.pm.frames:
                if f.parentJoint == jid and f.type == pin.FrameType.BODY and f.name in names:
                    if np.allclose(f.placement.homogeneous, np.eye(4), atol=1e-12):
                        out.append((jid, f.name))
                        break
        return out


@pytest.fixture(scope="module", params=sorted(ROBOTS))
def pair(request):
    return Pair(ROBOTS[request.param])


def test_frames_and_jacobians(pair):
    links = pair.link_frames()
    assert len(links) > 10
    picks = links[:: max(1, len(links) // 12)]
    for q, _, _ in pair.states(3, 1):
        pq = pair.to_pin_q(q)
        pin.framesForwardKinematics(pair.pm, pair.pd, pq)
        pin.computeJointJacobians(pair.pm, pair.pd, pq)
        for name in links:
            fid = pair.pm.getFrameId(name)
            assert_close(pair.ours.frame_pose(q, name), pair.pd.oMf[fid].homogeneous, TOL, name)
        for name in picks:
            fid = pair.pm.getFrameId(name)
            for ref, pref in [
                ("world", pin.WORLD),
                ("local", pin.LOCAL),
                ("local_world_aligned", pin.LOCAL_WORLD_ALIGNED),
            ]:
                j_pin = pin.getFrameJacobian(pair.pm, pair.pd, fid, pref)
                j = pair.ours.frame_jacobian(q, name, reference=ref)
                assert_close(j, j_pin[:, pair.idx], TOL, f"{name} {ref}")


def test_dynamics(pair):
    pm, pd = pair.pm, pair.pd
    for q, v, a in pair.states(4, 2):
        pq, pv, pa = pair.to_pin_q(q), pair.to_pin_v(v), pair.to_pin_v(a)
        m_pin = pin.crba(pm, pd, pq)
        m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
        assert_close(pair.ours.mass_matrix(q), pair.from_pin_matrix(m_pin), TOL, "M")
        assert_close(pair.ours.rnea(q, v, a), pair.from_pin_v(pin.rnea(pm, pd, pq, pv, pa)), TOL, "rnea")
        tau = pair.ours.rnea(q, v, a)
        assert_close(pair.ours.aba(q, v, tau), pair.from_pin_v(pin.aba(pm, pd, pq, pv, pair.to_pin_v(tau))), 1e-8, "aba")
        assert_close(pair.ours.gravity(q), pair.from_pin_v(pin.computeGeneralizedGravity(pm, pd, pq)), TOL, "g")
        assert_close(
            pair.ours.nonlinear_effects(q, v), pair.from_pin_v(pin.nonLinearEffects(pm, pd, pq, pv)), TOL, "h"
        )
        assert_close(
            pair.ours.coriolis_matrix(q, v),
            pair.from_pin_matrix(pin.computeCoriolisMatrix(pm, pd, pq, pv)),
            TOL,
            "C",
        )
        assert_close(pair.ours.center_of_mass(q), pin.centerOfMass(pm, pd, pq), TOL, "com")
        assert_close(pair.ours.com_jacobian(q), pin.jacobianCenterOfMass(pm, pd, pq)[:, pair.idx], TOL, "Jcom")


def test_external_wrenches(pair):
    pm, pd = pair.pm, pair.pd
    bodies = pair.body_links()
    rng = np.random.default_rng(3)
    chosen = [bodies[i] for i in rng.choice(len(bodies), size=min(4, len(bodies)), replace=False)]
    for q, v, a in pair.states(2, 4):
        f_ext = {name: rng.uniform(-5, 5, 6) for _, name in chosen}
        fext = [pin.Force.Zero() for _ in range(pm.njoints)]
        for jid, name in chosen:
            fext[jid] = pin.Force(f_ext[name])
        pq, pv, pa = pair.to_pin_q(q), pair.to_pin_v(v), pair.to_pin_v(a)
        tau_pin = pin.rnea(pm, pd, pq, pv, pa, fext)
        tau = pair.ours.rnea(q, v, a, f_ext=f_ext)
        assert_close(tau, pair.from_pin_v(tau_pin), TOL, "rnea f_ext")
        qdd_pin = pin.aba(pm, pd, pq, pv, pair.to_pin_v(tau), fext)
        assert_close(pair.ours.aba(q, v, tau, f_ext=f_ext), pair.from_pin_v(qdd_pin), 1e-8, "aba f_ext")


def test_stacked_tree_calls_match_single_calls(pair):
    states = list(pair.states(20, 5))
    qs = np.array([s[0] for s in states])
    name = pair.link_frames()[-1]
    stacked = pair.ours.frame_jacobian(qs, name)
    for i in (0, 7, 19):
        assert_close(stacked[i], pair.ours.frame_jacobian(qs[i], name), 0.0, "stack")
    assert pair.ours.mass_matrix(qs).shape == (20, pair.ours.nv, pair.ours.nv)


def test_unknown_frame_is_a_value_error(pair):
    with pytest.raises(ValueError, match="no frame `nope`"):
        pair.ours.frame_pose(np.zeros(pair.ours.nv), "nope")
    with pytest.raises(ValueError, match="reference"):
        pair.ours.frame_jacobian(np.zeros(pair.ours.nv), pair.link_frames()[0], reference="body")
