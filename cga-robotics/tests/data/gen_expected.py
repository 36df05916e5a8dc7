#!/usr/bin/env python3
"""Expected values for the URDF test robots, computed by a route independent of the Rust code.

Reads a URDF with xml.etree and follows URDF semantics directly with plain 4x4 homogeneous
transforms in numpy (no robotics library, nothing from cga-robotics):

* a link's pose is its parent's pose times the joint origin (xyz, then R = Rz(yaw) Ry(pitch)
  Rx(roll)) times the joint motion (rotation about / translation along the joint axis, which is
  given in the joint frame = the child link frame and normalised here);
* every link hanging by fixed joints from the child link of movable joint i is part of body i
  (mass summed, centre of mass combined, inertia combined about it by the parallel-axis
  theorem); the root link and the links fixed to it are the base, which moves nothing;
* each `<inertial>` tensor is given in its own rotated frame: it becomes R I R^T in the world.

Per state it writes the fields of `paper_arm.json` (which Pinocchio 4.1.0 computed):
tool position and z axis, joint axes, link centres of mass, the tool's position, angular
(world axes, Pinocchio LOCAL_WORLD_ALIGNED) and z-axis Jacobians, the mass matrix, the
Christoffel-symbol Coriolis matrix and C qd, gravity torques, inverse and forward dynamics.

Two routes are computed and asserted against each other to 1e-7:
* Jacobians: analytic (s x (x - p) for revolute, s for prismatic) against central finite
  differences of the forward kinematics;
* dynamics: M = sum m Jv^T Jv + Jw^T (R I R^T) Jw against the columns of a recursive
  Newton-Euler (RNEA, written here in world coordinates), M e_k = rnea(q, 0, e_k) - g;
  C qd = rnea(q, qd, 0) - g against the Christoffel symbols of dM/dq (dM/dq by the complex-step
  derivative, exact to rounding); inverse dynamics rnea(q, qd, qdd) against M qdd + C qd + g.

Before writing anything it runs the same model on `paper_arm.urdf` at the states of
`paper_arm.json` and checks that it reproduces Pinocchio's numbers to 1e-9 relative (this
validates the script), printing the maximum error of each field.

Usage: python3 gen_expected.py   (from any directory; needs numpy). CI does not run it: the
tests read the committed JSON files.
"""

import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
CHECK_TOL = 1e-7  # agreement required between the two routes inside this script
ORACLE_TOL = 1e-9  # agreement required with Pinocchio's paper_arm.json (relative)


# ---------------------------------------------------------------------------------------------
# URDF parsing
# ---------------------------------------------------------------------------------------------


def floats(text, n, default):
    if text is None:
        return np.array(default, dtype=float)
    v = [float(x) for x in text.split()]
    assert len(v) == n, text
    return np.array(v, dtype=float)


def rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rpy_matrix(rpy):
    """URDF: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    return rot_z(y) @ rot_y(p) @ rot_x(r)


def homogeneous(R, t):
    T = np.eye(4, dtype=np.result_type(R, t))
    T[:3, :3] = R
    T[:3, 3] = t
    return T


def origin_transform(elem):
    """The <origin> child of elem as a 4x4 transform (identity when absent)."""
    o = elem.find("origin") if elem is not None else None
    xyz = floats(o.get("xyz") if o is not None else None, 3, [0, 0, 0])
    rpy = floats(o.get("rpy") if o is not None else None, 3, [0, 0, 0])
    return homogeneous(rpy_matrix(rpy), xyz)


def axis_angle_matrix(axis, angle):
    """Rodrigues' formula; works for a complex angle (complex-step derivatives)."""
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * (K @ K)


class Model:
    def __init__(self, urdf_path, tool_link):
        root = ET.parse(urdf_path).getroot()
        self.name = root.get("name")
        self.tool_link = tool_link
        self.links = {}
        for link in root.findall("link"):
            inertial = link.find("inertial")
            if inertial is None:
                self.links[link.get("name")] = (0.0, np.eye(4), np.zeros((3, 3)))
                continue
            mass = float(inertial.find("mass").get("value"))
            i = inertial.find("inertia")
            g = {k: float(i.get(k, "0")) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
            inertia = np.array(
                [
                    [g["ixx"], g["ixy"], g["ixz"]],
                    [g["ixy"], g["iyy"], g["iyz"]],
                    [g["ixz"], g["iyz"], g["izz"]],
                ]
            )
            self.links[link.get("name")] = (mass, origin_transform(inertial), inertia)
        self.joints = {}
        self.children = {name: [] for name in self.links}
        parent_of = {}
        for j in root.findall("joint"):
            name = j.get("name")
            kind = j.get("type")
            assert kind in ("revolute", "continuous", "prismatic", "fixed"), kind
            parent = j.find("parent").get("link")
            child = j.find("child").get("link")
            axis_elem = j.find("axis")
            axis = floats(axis_elem.get("xyz") if axis_elem is not None else None, 3, [1, 0, 0])
            axis = axis / np.linalg.norm(axis)
            lim = j.find("limit")
            limits = None
            if kind in ("revolute", "prismatic") and lim is not None:
                limits = (float(lim.get("lower", "0")), float(lim.get("upper", "0")))
            self.joints[name] = dict(
                name=name, kind=kind, parent=parent, child=child,
                origin=origin_transform(j), axis=axis, limits=limits,
            )
            assert child not in parent_of, f"{child} has two parents"
            parent_of[child] = name
            self.children[parent].append(name)
        roots = [l for l in self.links if l not in parent_of]
        assert len(roots) == 1, roots
        self.root = roots[0]
        # the movable joints from the root to the tool, in order
        path = []
        link = tool_link
        while link != self.root:
            jn = parent_of[link]
            path.append(jn)
            link = self.joints[jn]["parent"]
        path.reverse()
        self.chain = [jn for jn in path if self.joints[jn]["kind"] != "fixed"]
        self.index = {jn: k for k, jn in enumerate(self.chain)}
        # every movable joint must be on the chain (this script handles no branches)
        for jn, j in self.joints.items():
            assert j["kind"] == "fixed" or jn in self.index, f"movable branch {jn}"
        self.n = len(self.chain)
        # which body every link belongs to (-1: the base)
        self.body_of = {}

        def assign(link, body):
            self.body_of[link] = body
            for jn in self.children[link]:
                assign(self.joints[jn]["child"], self.index.get(jn, body))

        assign(self.root, -1)
        self.body_links = [[l for l, b in self.body_of.items() if b == k] for k in range(self.n)]

    def kind(self, k):
        return "prismatic" if self.joints[self.chain[k]]["kind"] == "prismatic" else "revolute"

    # -----------------------------------------------------------------------------------------
    # kinematics at q (q may be complex for complex-step differentiation)
    # -----------------------------------------------------------------------------------------

    def link_poses(self, q):
        dtype = np.result_type(q, float)
        poses = {self.root: np.eye(4, dtype=dtype)}
        stack = [self.root]
        while stack:
            link = stack.pop()
            for jn in self.children[link]:
                j = self.joints[jn]
                T = poses[link] @ j["origin"]
                if jn in self.index:
                    qi = q[self.index[jn]]
                    if j["kind"] == "prismatic":
                        motion = homogeneous(np.eye(3, dtype=dtype), j["axis"] * qi)
                    else:
                        motion = homogeneous(axis_angle_matrix(j["axis"], qi), np.zeros(3, dtype=dtype))
                    T = T @ motion
                poses[j["child"]] = T
                stack.append(j["child"])
        return poses

    def kinematics(self, q):
        """Joint axes, bodies (mass, com, world inertia about the com) and the tool pose at q."""
        poses = self.link_poses(q)
        axes = []
        for jn in self.chain:
            T = poses[self.joints[jn]["child"]]
            axes.append((T[:3, 3], T[:3, :3] @ self.joints[jn]["axis"]))
        bodies = []
        for k in range(self.n):
            parts = []
            for l in self.body_links[k]:
                m, T_in, I = self.links[l]
                T = poses[l] @ T_in
                R = T[:3, :3]
                parts.append((m, T[:3, 3], R @ I @ R.T))
            m = sum(p[0] for p in parts)
            if m > 0:
                c = sum(p[0] * p[1] for p in parts) / m
            else:
                c = poses[self.joints[self.chain[k]]["child"]][:3, 3]
            I = np.zeros((3, 3), dtype=np.result_type(q, float))
            for mi, ci, Ii in parts:
                d = ci - c
                I = I + Ii + mi * ((d @ d) * np.eye(3) - np.outer(d, d))
            bodies.append((m, c, I))
        return axes, bodies, poses[self.tool_link]

    def point_jacobian(self, axes, x, upto):
        """Linear velocity Jacobian of a point x fixed to body `upto` (world axes)."""
        J = np.zeros((3, self.n), dtype=np.result_type(x, float))
        for k in range(upto + 1):
            p, s = axes[k]
            J[:, k] = s if self.kind(k) == "prismatic" else np.cross(s, x - p)
        return J

    def angular_jacobian(self, axes, upto):
        J = np.zeros((3, self.n), dtype=np.result_type(axes[0][1], float))
        for k in range(upto + 1):
            if self.kind(k) == "revolute":
                J[:, k] = axes[k][1]
        return J

    def mass_matrix(self, q):
        """Route 1: M = sum_i m_i Jv_i^T Jv_i + Jw_i^T (R_i I_i R_i^T) Jw_i."""
        axes, bodies, _ = self.kinematics(q)
        M = np.zeros((self.n, self.n), dtype=np.result_type(q, float))
        for i, (m, c, I) in enumerate(bodies):
            Jv = self.point_jacobian(axes, c, i)
            Jw = self.angular_jacobian(axes, i)
            M = M + m * Jv.T @ Jv + Jw.T @ I @ Jw
        return M

    # -----------------------------------------------------------------------------------------
    # route 2: recursive Newton-Euler in world coordinates
    # -----------------------------------------------------------------------------------------

    def rnea(self, q, qd, qdd, gravity):
        axes, bodies, _ = self.kinematics(q)
        n = self.n
        w = np.zeros(3)  # angular velocity of the previous body
        dw = np.zeros(3)  # its angular acceleration
        a_prev = -np.asarray(gravity, dtype=float)  # acceleration of the previous reference point
        p_prev = np.zeros(3)  # previous reference point (on the previous body)
        forces, moments = [], []
        for i in range(n):
            p, s = axes[i]
            r = p - p_prev
            # acceleration of the point of the previous body that coincides with p
            a_p = a_prev + np.cross(dw, r) + np.cross(w, np.cross(w, r))
            if self.kind(i) == "revolute":
                w_new = w + s * qd[i]
                dw_new = dw + s * qdd[i] + np.cross(w, s * qd[i])
            else:
                w_new, dw_new = w, dw
                a_p = a_p + s * qdd[i] + 2 * np.cross(w, s * qd[i])
            w, dw, a_prev, p_prev = w_new, dw_new, a_p, p
            m, c, I = bodies[i]
            rc = c - p
            a_c = a_p + np.cross(dw, rc) + np.cross(w, np.cross(w, rc))
            f = m * a_c
            nc = I @ dw + np.cross(w, I @ w)  # moment about the com
            forces.append(f)
            moments.append(nc + np.cross(rc, f))  # about p
        tau = np.zeros(n)
        F = np.zeros(3)
        N = np.zeros(3)
        p_next = None
        for i in reversed(range(n)):
            p, s = axes[i]
            if p_next is not None:
                N = N + np.cross(p_next - p, F)
            F = F + forces[i]
            N = N + moments[i]
            tau[i] = s @ (F if self.kind(i) == "prismatic" else N)
            p_next = p
        return tau

    # -----------------------------------------------------------------------------------------
    # one state
    # -----------------------------------------------------------------------------------------

    def state(self, q, qd, qdd, tau_in, gravity):
        q, qd, qdd, tau_in = (np.asarray(v, dtype=float) for v in (q, qd, qdd, tau_in))
        n = self.n
        axes, bodies, T_tool = self.kinematics(q)
        x = T_tool[:3, 3]
        z = T_tool[:3, 2]
        last = n - 1
        Jp = self.point_jacobian(axes, x, last)
        Jw = self.angular_jacobian(axes, last)
        Jz = np.zeros((3, n))
        for k in range(n):
            if self.kind(k) == "revolute":
                Jz[:, k] = np.cross(axes[k][1], z)

        # finite-difference check of the analytic Jacobians
        h = 1e-6
        for k in range(n):
            e = np.zeros(n)
            e[k] = h
            Tp = self.kinematics(q + e)[2]
            Tm = self.kinematics(q - e)[2]
            check("FD position Jacobian", (Tp[:3, 3] - Tm[:3, 3]) / (2 * h), Jp[:, k])
            check("FD z-axis Jacobian", (Tp[:3, 2] - Tm[:3, 2]) / (2 * h), Jz[:, k])
            W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ T_tool[:3, :3].T
            check("FD angular Jacobian", np.array([W[2, 1], W[0, 2], W[1, 0]]), Jw[:, k])

        M = self.mass_matrix(q)
        g = self.rnea(q, np.zeros(n), np.zeros(n), gravity)
        # mass matrix: Jacobian sum against RNEA columns
        M_rnea = np.column_stack([self.rnea(q, np.zeros(n), np.eye(n)[k], [0, 0, 0]) for k in range(n)])
        check("M (Jacobian sum) vs M (RNEA)", M, M_rnea, floor=1e-12)
        check("M symmetric", M, M.T, floor=1e-12)

        # Christoffel symbols from dM/dq by the complex-step derivative
        hc = 1e-30
        dM = np.zeros((n, n, n))  # dM[k] = dM/dq_k
        for k in range(n):
            qc = q.astype(complex)
            qc[k] += 1j * hc
            dM[k] = self.mass_matrix(qc).imag / hc
        # C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k
        C = np.zeros((n, n))
        for i in range(n):
            for j in range(n):
                C[i, j] = sum(0.5 * (dM[k][i, j] + dM[j][i, k] - dM[i][j, k]) * qd[k] for k in range(n))
        Cqd = C @ qd
        Cqd_rnea = self.rnea(q, qd, np.zeros(n), gravity) - g
        check("C qd (Christoffel) vs C qd (RNEA)", Cqd, Cqd_rnea, floor=1e-12)
        Mdot = sum(dM[k] * qd[k] for k in range(n))
        check("Mdot - 2C skew", Mdot - 2 * C, -(Mdot - 2 * C).T, floor=1e-12)

        tau = self.rnea(q, qd, qdd, gravity)
        check("inverse dynamics: RNEA vs M qdd + C qd + g", tau, M @ qdd + Cqd + g, floor=1e-12)
        qdd_fd = np.linalg.solve(M, tau_in - Cqd - g)
        check("forward dynamics: RNEA(q, qd, qdd_fd) vs tau_in", self.rnea(q, qd, qdd_fd, gravity), tau_in, floor=1e-12)

        return {
            "q": q.tolist(),
            "qd": qd.tolist(),
            "qdd": qdd.tolist(),
            "tau_in": tau_in.tolist(),
            "tool_position": x.tolist(),
            "tool_z_axis": z.tolist(),
            "joint_axes": [{"point": p.tolist(), "direction": s.tolist()} for p, s in axes],
            "link_com": [c.tolist() for _, c, _ in bodies],
            "jacobian_position": Jp.tolist(),
            "jacobian_angular": Jw.tolist(),
            "jacobian_z_axis": Jz.tolist(),
            "mass_matrix": M.tolist(),
            "coriolis_matrix": C.tolist(),
            "coriolis_times_qd": Cqd.tolist(),
            "gravity": g.tolist(),
            "inverse_dynamics_tau": tau.tolist(),
            "forward_dynamics_qdd": qdd_fd.tolist(),
        }


WORST = {}


def check(what, a, b, tol=CHECK_TOL, floor=1.0):
    """Assert max|a - b| <= tol * max(floor, max|b|); floor 1e-12 makes it a relative check."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    scale = max(floor, float(np.max(np.abs(b))) if b.size else floor)
    err = float(np.max(np.abs(a - b))) / scale if a.size else 0.0
    WORST[what] = max(WORST.get(what, 0.0), err)
    assert err <= tol, f"{what}: error {err:.3e} > {tol:.0e}\n{a}\n{b}"


def relative_error(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    scale = float(np.max(np.abs(b)))
    diff = float(np.max(np.abs(a - b)))
    return diff / scale if scale > 0 else diff


def reproduce_oracle():
    """Run the model on paper_arm.urdf at paper_arm.json's states; return the max error."""
    oracle = json.loads((HERE / "paper_arm.json").read_text())
    model = Model(HERE / oracle["robot"], oracle["tool_frame"])
    worst = {}
    for s in oracle["states"]:
        mine = model.state(s["q"], s["qd"], s["qdd"], s["tau_in"], oracle["gravity"])
        for key, ref in s.items():
            if key == "joint_axes":
                a = [[*ax["point"], *ax["direction"]] for ax in mine[key]]
                b = [[*ax["point"], *ax["direction"]] for ax in ref]
            else:
                a, b = mine[key], ref
            worst[key] = max(worst.get(key, 0.0), relative_error(a, b))
    print("gen_expected.py reproducing paper_arm.json (Pinocchio 4.1.0), max relative error per field")
    print("  (max over states of max|mine - pinocchio| / max|pinocchio|):")
    for key, err in worst.items():
        print(f"  {key:24s} {err:.3e}")
    overall = max(worst.values())
    print(f"  overall max relative error: {overall:.3e}")
    assert overall <= ORACLE_TOL, f"does not reproduce paper_arm.json: {overall:.3e}"
    return overall


def generate(urdf_name, tool_link, seed, gravity=(0.0, 0.0, -9.81), count=10):
    model = Model(HERE / urdf_name, tool_link)
    rng = np.random.default_rng(seed)
    n = model.n
    states = []
    for s in range(count):
        if s == 0:
            q = np.zeros(n)
        else:
            q = np.zeros(n)
            for k, jn in enumerate(model.chain):
                lim = model.joints[jn]["limits"]
                lo, hi = lim if lim is not None else (-np.pi, np.pi)
                q[k] = rng.uniform(lo, hi)
        qd = rng.uniform(-1.5, 1.5, n)
        qdd = rng.uniform(-3.0, 3.0, n)
        tau_in = rng.uniform(-2.0, 2.0, n)
        states.append(model.state(q, qd, qdd, tau_in, gravity))
    out = {
        "robot": urdf_name,
        "tool_frame": tool_link,
        "gravity": list(gravity),
        "generator": f"gen_expected.py (numpy {np.__version__}), plain 4x4 transforms and RNEA; "
        "not Pinocchio",
        "seed": seed,
        "notes": "Same fields and meanings as paper_arm.json. coriolis_matrix is the Christoffel-symbol "
        "C (from dM/dq by complex-step differentiation), for which dM/dt - 2C is skew; any valid C "
        "gives the same coriolis_times_qd, which was cross-checked against RNEA(q, qd, 0) - g. "
        "joint_axes: point = the joint frame origin (child link frame), direction = the unit axis, "
        "world. link_com: the centre of mass of the body moved by each movable joint, with the links "
        "attached to it by fixed joints merged in. jacobian_position is d(tool_position)/dq in world "
        "axes; jacobian_angular is the tool's angular velocity Jacobian in world axes "
        "(LOCAL_WORLD_ALIGNED); jacobian_z_axis is d(tool_z_axis)/dq; mass_matrix = sum m Jv^T Jv + "
        "Jw^T (R I R^T) Jw per body at its com (checked against RNEA columns); inverse_dynamics_tau = "
        "M qdd + C qd + g; forward_dynamics_qdd = M^-1 (tau_in - C qd - g). State 0 is q = 0.",
        "states": states,
    }
    path = HERE / urdf_name.replace(".urdf", ".json")
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path.name}: {n} joints, {count} states")


def main():
    reproduce_oracle()
    generate("rotated_arm.urdf", "tool", seed=20260101)
    generate("prismatic_arm.urdf", "tip", seed=20260102)
    print("internal cross-checks, max error (FD: relative to max(1, |value|); dynamics: relative to max|value|):")
    for what, err in WORST.items():
        print(f"  {what:45s} {err:.3e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
