"""read_recording against `tendril run --record` and its --csv of the same run."""
import csv

import numpy as np
import pytest

import tendril


@pytest.fixture(scope="module")
def recorded(cli, tmp_path_factory):
    folder = tmp_path_factory.mktemp("recording")
    rec, table = folder / "a1.tendrilrec", folder / "a1.csv"
    summary = cli("run", "--scenario", "a1-moving-obstacles", "--duration", "3", "--record",
                  str(rec), "--csv", str(table), json_out=True)
    with open(table) as f:
        rows = list(csv.DictReader(f))
    return rec, rows, summary


def test_cycles_and_values_equal_the_run(recorded):
    path, rows, summary = recorded
    r = tendril.read_recording(str(path))
    n = summary["cycles"]
    assert n == 3000 and len(r["t"]) == n == len(rows)
    assert not r["truncated"] and r["corrupt_block_at"] == -1
    assert r["header"]["version"] == 3  # zstd blocks (docs/CONVENTIONS.md, Recordings)
    assert r["header"]["scenario"] == "a1-moving-obstacles" and r["header"]["dof"] == 15
    assert r["q"].shape == (n, 15) and r["tip"].shape == (n, 3)
    assert r["obstacles"].shape == (n, 2, 4)
    names = tendril.Robot.load("paper-sim").actuator_names()
    csv_q = np.array([[float(row[k]) for k in names] for row in rows])
    csv_tip = np.array([[float(row["tip_" + a]) for a in "xyz"] for row in rows])
    csv_w = np.array([float(row["w"]) for row in rows])
    # the CSV has 9 significant digits
    np.testing.assert_allclose(r["q"], csv_q, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(r["tip"], csv_tip, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(r["w"], csv_w, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(r["t"], [float(row["time"]) for row in rows], atol=1e-6)
    # the paper's kinematic plant measures no coil axis
    assert r["tip_axis"].shape == (n, 3) and np.isnan(r["tip_axis"]).all()
    robot = tendril.Robot.load(r["header"]["robot"])
    np.testing.assert_allclose(tendril.fk_many(robot, r["q"]), r["tip"], atol=1e-12)
    # the recorded scenario loads back
    sc = tendril.Scenario.from_yaml(r["header"]["scenario_yaml"], "recording", recorded=True)
    assert sc.name == "a1-moving-obstacles"


def test_the_realistic_plants_coil_axis_is_read_with_its_cycles(cli, tmp_path):
    rec = tmp_path / "realistic.tendrilrec"
    cli("run", "--scenario", "a1-moving-obstacles", "--robot", "paper-sim-realistic",
        "--duration", "0.5", "--record", str(rec), json_out=True)
    r = tendril.read_recording(str(rec))
    axis = r["tip_axis"]
    measured = ~np.isnan(axis).any(axis=1)
    # the simulated tracker measures every cycle; each a unit vector near the tip's tangent (+z)
    assert measured.all()
    np.testing.assert_allclose(np.linalg.norm(axis[measured], axis=1), 1, atol=1e-9)
    assert (axis[measured][:, 2] > 0.5).all()


def test_a_file_cut_short_reads_to_its_last_whole_cycle(recorded, tmp_path):
    path, _, _ = recorded
    whole = tendril.read_recording(str(path))
    data = path.read_bytes()
    cut = tmp_path / "cut.tendrilrec"
    cut.write_bytes(data[: len(data) * 2 // 3 + 5])
    r = tendril.read_recording(str(cut))
    assert r["truncated"] and r["warning"]
    n = len(r["t"])
    assert 0 < n < len(whole["t"]) and n % 250 == 0  # its whole blocks of 250 cycles
    np.testing.assert_array_equal(r["q"], whole["q"][:n])


def test_foreign_and_missing_files_raise(tmp_path):
    foreign = tmp_path / "foreign.tendrilrec"
    foreign.write_bytes(b"not a recording at all\n" * 10)
    with pytest.raises(tendril.ConfigError, match="foreign.tendrilrec"):
        tendril.read_recording(str(foreign))
    with pytest.raises(tendril.ConfigError, match="missing.tendrilrec"):
        tendril.read_recording(str(tmp_path / "missing.tendrilrec"))


def test_obstacle_ids_and_tables(recorded, cli, tmp_path):
    path, _, _ = recorded
    r = tendril.read_recording(str(path))
    assert r["obstacle_tables"] == []  # a1: two spheres numbered in order
    assert (r["obstacle_ids"] == [0, 1]).all()
    tube = tmp_path / "tube.tendrilrec"
    cli("run", "--scenario", "tube-reach", "--duration", "0.2", "--record", str(tube))
    t = tendril.read_recording(str(tube))
    assert len(t["t"]) == 200
    kinds = {o["kind"] for o in t["obstacle_tables"][0]["obstacles"]}
    assert kinds - {"sphere"}  # the tube is a mesh, known by its table
    # Its shape by the scenario's keys of its kind: the file and scale, no radius.
    (mesh,) = [o for o in t["obstacle_tables"][0]["obstacles"] if o["kind"] == "mesh"]
    assert mesh["mesh"].endswith("tube.obj") and mesh["scale"] == 1.0 and "radius" not in mesh
    ids = [o["id"] for o in t["obstacle_tables"][0]["obstacles"]]
    assert len(set(ids)) == len(ids)
    assert all("name" not in o for o in t["obstacle_tables"][0]["obstacles"])


def test_obstacle_names_in_tables(cli, tmp_path):
    # A named sphere (docs/KEYS.md, Obstacles: name): its table names it.
    sc = tmp_path / "named.yaml"
    sc.write_text("name: named\nrobot: paper-sim\nsim: {dt: 0.001, duration: 0.05}\n"
                  "target: {at_tip: true}\nobstacles:\n"
                  "  - {name: ball, center: [0.06, 0.0, 0.25], radius: 0.01}\n"
                  "  - {center: [-0.06, 0.0, 0.25], radius: 0.01}\n")
    rec = tmp_path / "named.tendrilrec"
    cli("run", "--scenario", str(sc), "--record", str(rec))
    r = tendril.read_recording(str(rec))
    obstacles = r["obstacle_tables"][0]["obstacles"]
    assert [o.get("name") for o in obstacles] == ["ball", None]
