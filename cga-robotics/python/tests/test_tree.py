"""Whole fixed-base robots of example-robot-data (a humanoid, a two-armed robot, a hand)
against Pinocchio, joint order matched by name: frame placements, frame Jacobians in the three
references, the mass matrix, RNEA and ABA with and without external wrenches, gravity, the
nonlinear effects, the Coriolis matrix, the centre of mass and its Jacobian.

Mimic joints: see ``Pair``.
"""

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import cga_robotics as cr

from conftest import assert_close

GRAVITY = (0.0, 0.0, -9.81)
TOL = 1e-9


def robots_dir():
    """The URDF folder that the example-robot-data wheel (PyPI) installs under site-packages."""
    import site
    import sys

    for base in [*site.getsitepackages(), *sys.path]:
        d = Path(base) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if d.is_dir():
            return d
    raise RuntimeError("example-robot-data is not installed (pip install example-robot-data)")


ROBOTS = {
    "talos_full": "talos_data/robots/talos_full_v2.urdf",
    "baxter": "baxter_description/urdf/baxter.urdf",
    "allegro_hand": "allegro_hand_description/urdf/allegro_right_hand.urdf",
}


def mimic_tags(path):
    """joint -> (leader, multiplier, offset) of the URDF's <mimic> tags (read with the
    standard library, not by the code under test)."""
    import xml.etree.ElementTree as ET

    out = {}
    for j in ET.parse(path).getroot().iter("joint"):
        m = j.find("mimic")
        if m is not None and j.get("type") != "fixed":
            out[j.get("name")] = (
                m.get("joint"),
                float(m.get("multiplier", 1.0)),
                float(m.get("offset", 0.0)),
            )
    return out


class Pair:
    """Our whole-tree model and Pinocchio's of the same URDF.

    Pinocchio's model keeps every joint a coordinate (its mimic support does not cover these
    robots' algorithms); ours has the mimic joints follow their leaders. The map between them,
    ``q_pin = S q + c``, is read from the URDF here, and Pinocchio's results are reduced by the
    chain rule (``M = Sᵀ M_pin S``, ``τ = Sᵀ τ_pin``, ``J = J_pin S``, ``C = Sᵀ C_pin S``,
    ``q̈ = (Sᵀ M_pin S)⁻¹ (τ − Sᵀ h_pin)``). Without mimic joints ``S`` is a permutation.
    """

    def __init__(self, rel):
        path = robots_dir() / rel
        self.ours = cr.Model.from_urdf(path, gravity=GRAVITY)
        self.pm = pin.buildModelFromUrdf(str(path))
        self.pm.gravity = pin.Motion(np.array([*GRAVITY, 0, 0, 0]))
        self.pd = self.pm.createData()
        coord = {n: i for i, n in enumerate(self.ours.joint_names)}
        mimic = mimic_tags(path)
        self.S = np.zeros((self.pm.nv, self.ours.nv))
        self.c = np.zeros(self.pm.nv)
        for jid in range(1, self.pm.njoints):
            name = self.pm.names[jid]
            k = self.pm.joints[jid].idx_v
            if name in mimic:
                leader, mult, off = mimic[name]
                self.S[k, coord[leader]] = mult
                self.c[k] = off
            else:
                self.S[k, coord[name]] = 1.0
        assert np.count_nonzero(self.S) == self.pm.nv

    def to_pin_v(self, x):
        return self.S @ x

    def to_pin_q(self, q):
        return pin.integrate(self.pm, pin.neutral(self.pm), self.S @ q + self.c)

    def reduce_v(self, x):
        return self.S.T @ np.asarray(x)

    def reduce_matrix(self, m):
        return self.S.T @ np.asarray(m) @ self.S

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
        """(Pinocchio joint, link) for the links that are the child of a movable joint and
        whose frame is the joint's."""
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
                assert_close(j, j_pin @ pair.S, TOL, f"{name} {ref}")


def test_dynamics(pair):
    pm, pd = pair.pm, pair.pd
    for q, v, a in pair.states(4, 2):
        pq, pv, pa = pair.to_pin_q(q), pair.to_pin_v(v), pair.to_pin_v(a)
        m_pin = pin.crba(pm, pd, pq)
        m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
        assert_close(pair.ours.mass_matrix(q), pair.reduce_matrix(m_pin), TOL, "M")
        assert_close(pair.ours.rnea(q, v, a), pair.reduce_v(pin.rnea(pm, pd, pq, pv, pa)), TOL, "rnea")
        h = pair.reduce_v(pin.nonLinearEffects(pm, pd, pq, pv))
        assert_close(pair.ours.nonlinear_effects(q, v), h, TOL, "h")
        tau = pair.ours.rnea(q, v, a)
        qdd = np.linalg.solve(pair.reduce_matrix(m_pin), tau - h)
        assert_close(pair.ours.aba(q, v, tau), qdd, 1e-8, "aba")
        assert_close(pair.ours.gravity(q), pair.reduce_v(pin.computeGeneralizedGravity(pm, pd, pq)), TOL, "g")
        assert_close(
            pair.ours.coriolis_matrix(q, v),
            pair.reduce_matrix(pin.computeCoriolisMatrix(pm, pd, pq, pv)),
            TOL,
            "C",
        )
        assert_close(pair.ours.center_of_mass(q), pin.centerOfMass(pm, pd, pq), TOL, "com")
        assert_close(pair.ours.com_jacobian(q), pin.jacobianCenterOfMass(pm, pd, pq) @ pair.S, TOL, "Jcom")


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
        assert_close(tau, pair.reduce_v(tau_pin), TOL, "rnea f_ext")
        m = pin.crba(pm, pd, pq)
        m = np.triu(m) + np.triu(m, 1).T
        h_f = pair.reduce_v(pin.rnea(pm, pd, pq, pv, np.zeros(pm.nv), fext))
        qdd = np.linalg.solve(pair.reduce_matrix(m), tau - h_f)
        assert_close(pair.ours.aba(q, v, tau, f_ext=f_ext), qdd, 1e-8, "aba f_ext")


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


def test_a_model_pickles(pair):
    import pickle

    back = pickle.loads(pickle.dumps(pair.ours))
    q = next(pair.states(1, 6))[0]
    assert back.joint_names == pair.ours.joint_names
    assert back.frame_names == pair.ours.frame_names
    # the description's unit quaternions are normalised again on reading: rounding only
    assert_close(back.mass_matrix(q), pair.ours.mass_matrix(q), 1e-14, "pickled M")
    assert_close(back.gravity(q), pair.ours.gravity(q), 1e-14, "pickled g")
    assert_close(back.frame_pose(q, pair.link_frames()[-1]), pair.ours.frame_pose(q, pair.link_frames()[-1]), 1e-14, "pickled pose")
