"""cr.simulate: the columns of run.csv and the summary, from a TOML file or a dict."""

import numpy as np
import pytest

import cga_robotics as cr
from conftest import DATA

SHORT = {"duration": 0.3, "seed": 7}


def csv_columns(n):
    cols = ["t"]
    for name in ("q", "qd", "tau"):
        cols += [f"{name}{i}" for i in range(1, n + 1)]
    cols += ["x", "y", "z", "dx", "dy", "dz", "x_ref", "y_ref", "z_ref", "dx_ref", "dy_ref", "dz_ref"]
    cols += ["e_pos", "e_ang"]
    for name in ("s", "mu"):
        cols += [f"{name}{i}" for i in range(1, n + 1)]
    return cols


def stacked(run, name, n):
    return np.stack([run[f"{name}{i}"] for i in range(1, n + 1)], axis=1)


@pytest.fixture(scope="module")
def run():
    return cr.simulate(dict(SHORT))


def test_columns_and_summary(run):
    assert list(run) == csv_columns(5) + ["summary"]
    samples = len(run["t"])
    assert samples == 301  # t = 0, 1 ms, ..., 0.3 s
    for k in csv_columns(5):
        assert run[k].shape == (samples,) and run[k].dtype == np.float64
    assert np.allclose(np.diff(run["t"]), 1e-3, rtol=1e-9)
    s = run["summary"]
    assert s["joints"] == 5 and s["samples"] == samples and s["stopped"] is None
    assert len(s["peak_tau"]) == 5
    assert s["max_e_pos_cm"] == pytest.approx(np.max(run["e_pos"]))


def test_columns_agree_with_the_model(run):
    """x, y, z (cm) and dx, dy, dz are the tool pose of q; e_pos is |pos - pos_ref|."""
    m = cr.Model.paper_arm()
    pose = m.tool_pose(stacked(run, "q", 5))
    pos = np.stack([run[k] for k in ("x", "y", "z")], axis=1)
    ref = np.stack([run[k] for k in ("x_ref", "y_ref", "z_ref")], axis=1)
    z = np.stack([run[k] for k in ("dx", "dy", "dz")], axis=1)
    assert np.max(np.abs(pos - 100 * pose[:, :3, 3])) < 1e-9
    assert np.max(np.abs(z - pose[:, :3, 2])) < 1e-12
    assert np.max(np.abs(run["e_pos"] - np.linalg.norm(pos - ref, axis=1))) < 1e-9
    # the reference of the paper: x_ref = 7 cos 2t, y_ref = 24, z_ref = 14 + 5 sin 2t
    t = run["t"]
    assert np.allclose(ref[:, 0], 7 * np.cos(2 * t)) and np.allclose(ref[:, 2], 14 + 5 * np.sin(2 * t))


def test_toml_file_and_dict_agree(tmp_path, run):
    path = tmp_path / "scenario.toml"
    path.write_text("duration = 0.3\nseed = 7\n")
    from_file = cr.simulate(path)
    from_str = cr.simulate(str(path))
    for k in csv_columns(5):
        assert np.array_equal(from_file[k], run[k]), k
        assert np.array_equal(from_str[k], run[k]), k
    assert from_file["summary"] == run["summary"]


def test_dict_with_tables_arrays_and_a_urdf(tmp_path):
    scenario = {
        "controller": "computed-torque",
        "duration": 0.2,
        "seed": 1,
        "robot": {"urdf": DATA / "paper_arm.urdf", "tool": "tool", "gravity": np.array([0.0, -9.81, 0.0])},
        "computed_torque": {"kp": [400] * 6, "kd": np.full(6, 40.0), "lambda": 1e-3},
        "initial": {"offset": (0.1, -0.1, 0.1, -0.1, 0.1)},
    }
    run = cr.simulate(scenario)
    assert len(run["t"]) == 201
    assert np.all(np.isfinite(run["tau1"]))
    # the TOML file form of the same robot, with its path relative to the file
    (tmp_path / "arm.urdf").write_text((DATA / "paper_arm.urdf").read_text())
    (tmp_path / "s.toml").write_text(
        'controller = "computed-torque"\nduration = 0.2\nseed = 1\n'
        'robot = { urdf = "arm.urdf", tool = "tool", gravity = [0.0, -9.81, 0.0] }\n'
        "[initial]\noffset = [0.1, -0.1, 0.1, -0.1, 0.1]\n"
    )
    again = cr.simulate(tmp_path / "s.toml")
    assert np.array_equal(again["tau3"], run["tau3"])


def test_bad_scenarios(tmp_path):
    with pytest.raises(cr.ScenarioError, match="unknown field `durration`"):
        cr.simulate({"durration": 1.0})
    with pytest.raises(cr.ScenarioError, match="duration"):
        cr.simulate({"duration": -1.0})
    with pytest.raises(ValueError, match="`duration` is not finite"):
        cr.simulate({"duration": float("nan")})
    with pytest.raises(cr.ScenarioError, match="super_twisting.k1"):
        cr.simulate({"super_twisting": {"k1": [1.0, 2.0]}})
    with pytest.raises(cr.ScenarioError, match="config file .*missing.toml"):
        cr.simulate(tmp_path / "missing.toml")
    (tmp_path / "bad.toml").write_text("duration = [\n")
    with pytest.raises(cr.ScenarioError, match="bad.toml"):
        cr.simulate(tmp_path / "bad.toml")
    with pytest.raises(cr.UrdfError, match="robot"):
        cr.simulate({"robot": {"urdf": str(tmp_path / "none.urdf"), "tool": "tool"}})
    with pytest.raises(TypeError, match="expected a path"):
        cr.simulate(42)
    with pytest.raises(TypeError, match="keys"):
        cr.simulate({1: 2})


def test_the_robust_controller_and_effort_limits_from_python():
    run = cr.simulate({
        "controller": "robust-super-twisting",
        "duration": 0.5,
        "saturation": {"torque_limit": [0.3]},
    })
    tau = np.stack([run[f"tau{j}"] for j in range(1, 6)])
    assert np.abs(tau).max() <= 0.3
    s = run["summary"]
    assert s["effort_limits"] == [0.3] * 5
    # joint 1 starts at its limit (the paper scenario asks for about 1.3 N.m at t = 0)
    assert s["saturated_time"][0] > 0.0
    first = s["saturation"][0]
    assert first["joint"] == 1 and first["start"] == 0.0 and first["duration"] > 0.0
    # an unknown name lists the accepted ones
    with pytest.raises(cr.ScenarioError, match="robust-super-twisting"):
        cr.simulate({"controller": "robust"})
