"""An independent check of cga-arm's closed loop: the paper's super-twisting controller and
the plant, written here from the paper's equations (section 4, eqs. 19-26, with the
corrections of docs/model.md) on Pinocchio's model of tests/data/paper_arm.urdf, integrated
by this file's own RK4, against `cga-arm simulate`'s run.csv sample by sample: the nominal
paper scenario and one perturbed run (plant masses x1.2, inertias x0.8, a joint-acceleration
disturbance). Nothing here calls cga_robotics.

cga-arm is the release binary of the workspace (`cargo build --release -p cga-arm`, which
.ci/run builds before the Python tests), or the path in $CGA_ARM.
"""

import csv
import os
import subprocess
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
URDF = ROOT / "cga-robotics" / "tests" / "data" / "paper_arm.urdf"

# The paper's gains (section 5) and the damping of J+ (docs/model.md, item 7).
K1 = np.array([7.0, 7.0, 5.0, 21.0, 22.0, 24.0])
SIGMA, RHO, BIG_SIGMA, LAMBDA = 80.0, 0.5, 6.0, 1e-3
DT = 1e-3
CM = 100.0  # the pose's position unit


def cga_arm():
    exe = os.environ.get("CGA_ARM") or str(ROOT / "target" / "release" / "cga-arm")
    if not Path(exe).is_file():
        pytest.fail(f"no cga-arm binary at {exe}: build it with `cargo build --release -p cga-arm`"
                    " or set CGA_ARM to its path")
    return exe


def run_cga_arm(tmp_path, name, toml):
    cfg = tmp_path / f"{name}.toml"
    cfg.write_text(toml)
    out = tmp_path / name
    subprocess.run([cga_arm(), "simulate", "--config", str(cfg), "--out", str(out),
                    "--no-figures"], check=True, capture_output=True)
    with open(out / "run.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    return {h: data[:, i] for i, h in enumerate(header)}


def reference(t):
    """x_ref = (7 cos 2t, 24, 14 + 5 sin 2t) cm, the direction (0, 1, -1)/sqrt 2, and the
    first two time derivatives."""
    s, c = np.sin(2 * t), np.cos(2 * t)
    d = np.array([0.0, 1.0, -1.0]) / np.sqrt(2.0)
    x = np.concatenate([[7 * c, 24.0, 14 + 5 * s], d])
    xd = np.array([-14 * s, 0.0, 10 * c, 0, 0, 0])
    xdd = np.array([-28 * c, 0.0, -20 * s, 0, 0, 0])
    return x, xd, xdd


class Arm:
    """Pinocchio's model of the paper arm, with the tool frame."""

    def __init__(self, mass_scale=1.0, inertia_scale=1.0):
        self.model = pin.buildModelFromUrdf(str(URDF))
        self.model.gravity.linear = np.array([0.0, -9.81, 0.0])
        for i in range(1, self.model.njoints):
            y = self.model.inertias[i]
            self.model.inertias[i] = pin.Inertia(y.mass * mass_scale, y.lever,
                                                 y.inertia * inertia_scale)
        self.data = self.model.createData()
        self.tool = self.model.getFrameId("tool")

    def pose(self, q):
        """The pose x1 (tool point in cm, unit tool z axis) and its 6x5 Jacobian: the
        point's rows from the frame Jacobian, the direction's as d' = w x d."""
        J6 = pin.computeFrameJacobian(self.model, self.data, q, self.tool,
                                      pin.LOCAL_WORLD_ALIGNED)
        M = self.data.oMf[self.tool]
        d = M.rotation[:, 2]
        skew = np.array([[0, -d[2], d[1]], [d[2], 0, -d[0]], [-d[1], d[0], 0]])
        J = np.vstack([CM * J6[:3], -skew @ J6[3:]])
        return np.concatenate([CM * M.translation, d]), J


class PaperController:
    """Block control (eq. 21, 23) with super-twisting (eq. 25-26), mu' = -Sigma sign(s)."""

    def __init__(self, arm):
        self.arm, self.mu = arm, np.zeros(arm.model.nv)

    def step(self, t, q, qd, dt):
        x, J = self.arm.pose(q)
        xr, xrd, xrdd = reference(t)
        A = J.T @ J + LAMBDA**2 * np.eye(len(q))
        pinv = lambda v: np.linalg.solve(A, J.T @ v)
        x3_ref = pinv(-K1 * (x - xr) + xrd)
        s = qd - x3_ref
        delta_j = pinv(-K1 * (J @ qd - xrd) + xrdd)
        u1 = -SIGMA * np.abs(s) ** RHO * np.sign(s) + self.mu
        tau = pin.rnea(self.arm.model, self.arm.data, q, qd, delta_j + u1)
        self.mu = self.mu - BIG_SIGMA * np.sign(s) * dt
        return tau, s, self.mu.copy(), xr


def closed_loop(q0, seconds, mass_scale=1.0, inertia_scale=1.0, disturbance=(0.0, 3.0, 0.0)):
    """The loop: the controller at 1 kHz on the nominal arm, its torque held over each
    period, the (scaled) plant q'' = ABA(q, q', tau) + A sin(w t + phi) by classical RK4."""
    ctl = PaperController(Arm())
    plant = Arm(mass_scale, inertia_scale)
    amp, w, phi = disturbance

    def f(t, q, qd, tau):
        return qd, pin.aba(plant.model, plant.data, q, qd, tau) + amp * np.sin(w * t + phi)

    q, qd = np.array(q0, dtype=float), np.zeros(len(q0))
    out = {k: [] for k in ("q", "qd", "tau", "e_pos", "s", "mu")}
    steps = int(round(seconds / DT))
    for k in range(steps + 1):
        t = k * DT
        # mu is integrated after use, over the time to the next step (none after the last)
        tau, s, mu, xr = ctl.step(t, q, qd, DT if k < steps else 0.0)
        x, _ = plant.pose(q)
        for name, v in (("q", q), ("qd", qd), ("tau", tau), ("s", s), ("mu", mu)):
            out[name].append(np.array(v))
        out["e_pos"].append(np.linalg.norm(x[:3] - xr[:3]))
        if k == steps:
            break
        k1 = f(t, q, qd, tau)
        k2 = f(t + DT / 2, q + DT / 2 * k1[0], qd + DT / 2 * k1[1], tau)
        k3 = f(t + DT / 2, q + DT / 2 * k2[0], qd + DT / 2 * k2[1], tau)
        k4 = f(t + DT, q + DT * k3[0], qd + DT * k3[1], tau)
        q = q + DT / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        qd = qd + DT / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    return {k: np.array(v) for k, v in out.items()}


def columns(run, name, n=5):
    return np.stack([run[f"{name}{j}"] for j in range(1, n + 1)], axis=1)


def compare(ours, theirs, what):
    """Sample by sample: the integral state mu to 0.05 (each sign(s) that differs between
    the runs moves it by 2 Sigma dt = 0.012; measured: none differs), joint angles to 1e-5 rad, rates and s to 5e-3 rad/s, torques to 2.5e-2 N.m, the
    position error to 1e-4 cm. The runs start equal to 1e-13 and drift apart because
    sigma |s|^(1/2) is not Lipschitz at s = 0: a rounding difference d in an s near zero
    moves the control by sigma sqrt(d), 8e-5 rad/s^2 for d = 1e-12. Measured on the perturbed
    run: 1.1e-6 rad, 6.7e-4 rad/s, 2.5e-3 N.m (peak torque 1.6 N.m), 9.9e-6 cm; on the
    nominal run 5.7e-9 rad, 3.2e-6 rad/s, 2.4e-5 N.m, 5.8e-9 cm."""
    n = len(ours["e_pos"])
    assert len(theirs["t"]) == n, f"{what}: {len(theirs['t'])} samples, expected {n}"
    worst = {}
    for name, tol in (("mu", 0.05), ("q", 1e-5), ("qd", 5e-3), ("s", 5e-3), ("tau", 2.5e-2)):
        d = np.abs(ours[name] - columns(theirs, name))
        worst[name] = float(d.max())
        k = int(np.unravel_index(d.argmax(), d.shape)[0])
        assert worst[name] <= tol, f"{what}: {name} differs by {worst[name]:.3e} at t = {k * DT} s"
    worst["e_pos"] = float(np.abs(ours["e_pos"] - theirs["e_pos"]).max())
    assert worst["e_pos"] <= 1e-4, f"{what}: e_pos differs by {worst['e_pos']:.3e} cm"
    return worst


def test_the_start_is_the_inverse_kinematics_of_the_reference_plus_the_offset(tmp_path):
    run = run_cga_arm(tmp_path, "start", "duration = 0.01\n")
    q0 = columns(run, "q")[0]
    x, _ = Arm().pose(q0 - 0.2 * np.array([1, -1, 1, -1, 1]))
    assert np.abs(x - reference(0.0)[0]).max() < 1e-8


def test_nominal_paper_run_agrees_sample_by_sample(tmp_path):
    run = run_cga_arm(tmp_path, "nominal", "duration = 2.0\n")
    ours = closed_loop(columns(run, "q")[0], 2.0)
    compare(ours, run, "nominal")
    # and both track: the paper scenario's error after 2 s
    assert ours["e_pos"][-1] < 0.01


def test_perturbed_run_agrees_sample_by_sample(tmp_path):
    toml = """duration = 2.0
[mismatch]
mass_scale = 1.2
inertia_scale = 0.8
[disturbance]
kind = "acceleration"
amplitude = 3.0
frequency = 3.0
phase = 0.5
"""
    run = run_cga_arm(tmp_path, "perturbed", toml)
    ours = closed_loop(columns(run, "q")[0], 2.0, 1.2, 0.8, (3.0, 3.0, 0.5))
    compare(ours, run, "perturbed")
