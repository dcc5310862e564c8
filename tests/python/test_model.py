"""fk, backbone, jacobian and fk_many against `tendril fk` and finite differences."""
import os

import numpy as np
import pytest

import tendril
from conftest import ROOT


def random_q(robot, rng, n=None):
    lo, hi = robot.bounds()
    lo, hi = lo.copy(), hi.copy()
    base = ~np.isfinite(lo)
    lo[base], hi[base] = -0.2, 0.2
    q = rng.uniform(lo, hi, size=(n, robot.dof) if n else robot.dof)
    return q


def test_robot_fields(robot):
    assert robot.name == "paper-sim"
    assert robot.num_segments == 3 and robot.dof == 15
    assert len(robot.segments) == 3
    assert robot.actuator_names()[6] == "l11"
    lo, hi = robot.bounds()
    s = robot.segments[0]
    assert lo[6] == pytest.approx(s["normal_length"] * (1 - s["max_strain"]))
    assert hi[6] == pytest.approx(s["normal_length"] * (1 + s["max_strain"]))


def test_straight_arm_is_a_line(robot):
    q = robot.neutral_q()
    tip = tendril.fk(robot, q)
    base = robot.base_pose[:3]
    assert np.linalg.norm(tip - base) == pytest.approx(robot.nominal_length, abs=1e-12)
    pts = tendril.backbone(robot, q, per_segment=4)
    assert pts.shape == (13, 3)
    np.testing.assert_allclose(pts[-1], tip, atol=1e-12)


def test_fk_and_jacobian_equal_the_command_line(robot, cli):
    rng = np.random.default_rng(7)
    for _ in range(3):
        q = random_q(robot, rng)
        out = cli("fk", "--robot", "paper-sim", "--q", ",".join("%.17g" % v for v in q),
                  json_out=True)
        # `tendril fk` writes 9 significant digits: within 5e-9 relative.
        np.testing.assert_allclose(tendril.fk(robot, q), out["tip"], rtol=6e-9, atol=1e-12)
        np.testing.assert_allclose(tendril.jacobian(robot, q), out["jacobian_tip"], rtol=6e-9,
                                   atol=1e-9)
        ends = tendril.backbone(robot, q, per_segment=1)[1:]
        np.testing.assert_allclose(ends, out["segment_ends"], rtol=6e-9, atol=1e-12)


def test_jacobian_is_the_derivative_of_fk(robot):
    rng = np.random.default_rng(3)
    q = random_q(robot, rng)
    J = tendril.jacobian(robot, q)
    h = 1e-7
    for j in range(robot.dof):
        if robot.base_locked[j] if j < 6 else False:
            continue
        dq = np.zeros(robot.dof)
        dq[j] = h
        fd = (tendril.fk(robot, q + dq) - tendril.fk(robot, q - dq)) / (2 * h)
        np.testing.assert_allclose(J[:, j], fd, atol=1e-6)
    # a point inside a segment: the Jacobian's position is that point of the backbone
    p, Jp = tendril.point(robot, q, 1, 0.5)
    assert Jp.shape == (3, robot.dof)
    np.testing.assert_allclose(p, tendril.backbone(robot, q, per_segment=2)[3], atol=1e-12)


def test_fk_many_equals_fk(robot):
    rng = np.random.default_rng(11)
    Q = random_q(robot, rng, 50)
    tips = tendril.fk_many(robot, Q)
    assert tips.shape == (50, 3)
    for q, tip in zip(Q, tips):
        np.testing.assert_array_equal(tip, tendril.fk(robot, q))
    assert tendril.fk_many(robot, np.zeros((0, robot.dof))).shape == (0, 3)
    # float32 and integer input are converted
    np.testing.assert_allclose(tendril.fk_many(robot, Q.astype(np.float32)), tips, atol=1e-6)


def test_bad_arrays_name_the_expected_shape_and_dtype(robot):
    q = robot.neutral_q()
    with pytest.raises(ValueError, match=r"q: expected .*shape \(15,\).*got shape \(14,\)"):
        tendril.fk(robot, q[:14])
    with pytest.raises(ValueError, match=r"got shape \(1, 15\)"):
        tendril.fk(robot, q[None, :])
    with pytest.raises(TypeError, match=r"q: expected .*got dtype complex128"):
        tendril.fk(robot, q.astype(complex))
    with pytest.raises(TypeError, match=r"got dtype <U"):
        tendril.fk(robot, ["a"] * 15)
    with pytest.raises(TypeError, match=r"got None"):
        tendril.jacobian(robot, None)
    bad = q.copy()
    bad[7] = np.nan
    with pytest.raises(ValueError, match=r"entry 7 is nan"):
        tendril.fk(robot, bad)
    with pytest.raises(ValueError, match=r"Q: expected .*shape \(k, 15\).*got shape \(4, 14\)"):
        tendril.fk_many(robot, np.zeros((4, 14)))
    with pytest.raises(IndexError, match=r"segment: 3 is not in 0..2"):
        tendril.point(robot, q, 3, 0.5)
    with pytest.raises(ValueError, match=r"per_segment"):
        tendril.backbone(robot, q, per_segment=0)


def test_bad_robot_files_raise_the_apps_message(tmp_path):
    with pytest.raises(tendril.ConfigError, match="missing.yaml"):
        tendril.Robot.load(str(tmp_path / "missing.yaml"))
    with open(os.path.join(ROOT, "config", "robots", "paper-sim.yaml")) as f:
        lines = f.read().splitlines()
    line_no = next(i for i, line in enumerate(lines) if "length: 0.12" in line)
    lines[line_no] = lines[line_no].replace("length: 0.12", "length: -0.12")
    bad = tmp_path / "bad.yaml"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(tendril.ConfigError, match=r"bad\.yaml:%d: " % (line_no + 1)) as e:
        tendril.Robot.load(str(bad))
    assert isinstance(e.value, ValueError)
