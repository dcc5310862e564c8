"""Reach tasks and records against `tendril bench --reach`, and scripts/reach_dask.py on a
two-worker LocalCluster (bounded: every subprocess and the study have timeouts)."""
import json
import os
import subprocess
import sys

import pytest

import tendril
from conftest import ROOT

SEED = 3


def comparable(line):
    """A record without its wall-clock figures: plan_ms keeps only how many plans were made."""
    r = json.loads(line)
    r["plan_ms"] = len(r["plan_ms"])
    return r


def test_a_record_is_the_command_lines_line(cli, tmp_path):
    out = tmp_path / "cli.jsonl"
    cli("bench", "--reach", "6", "--seed", str(SEED), "--task", "2", "--mode", "pf-paper",
        "--json", str(out), timeout=300)
    task = tendril.reach_task(2, SEED)
    line = tendril.reach_record_json(tendril.run_reach(task, "pf-paper"))
    assert line == out.read_text()  # no global plans in pf-paper: byte for byte
    import pickle
    again = pickle.loads(pickle.dumps(task))
    assert (again.k, again.seed) == (2, SEED)
    assert (again.target == task.target).all() and again.obstacles.shape[1] == 4
    with pytest.raises(ValueError, match="mode: must be one of pf-paper"):
        tendril.run_reach(task, "fast")


def test_reach_dask_equals_tendril_bench(cli, tmp_path):
    expected = tmp_path / "cli.jsonl"
    cli("bench", "--reach", "6", "--seed", str(SEED), "--json", str(expected), timeout=1200)
    got = tmp_path / "dask.jsonl"
    env = dict(os.environ)
    p = subprocess.run(
        [sys.executable, os.path.join(ROOT, "scripts", "reach_dask.py"), "--reach", "6",
         "--seed", str(SEED), "--workers", "2", "--json", str(got), "--timeout", "1200"],
        capture_output=True, text=True, timeout=1500, env=env)
    assert p.returncode == 0, p.stderr
    want_lines = expected.read_text().splitlines()
    got_lines = got.read_text().splitlines()
    assert len(got_lines) == len(want_lines) == 6 * len(tendril.reach_modes())
    for w, g in zip(want_lines, got_lines):
        assert comparable(g) == comparable(w)
    # the table of --reach-merge, but for the plan-time column (wall clock)
    merged = cli("bench", "--reach-merge", str(expected))
    want_rows = [row.rsplit("|", 2)[0] for row in merged.splitlines() if row.startswith("| ")]
    got_rows = [row.rsplit("|", 2)[0] for row in p.stdout.splitlines() if row.startswith("| ")]
    assert got_rows == want_rows


def test_reach_dask_refuses_bad_arguments(tmp_path):
    script = os.path.join(ROOT, "scripts", "reach_dask.py")
    for args, message in [(["--reach", "0"], "--reach must be in"),
                          (["--reach", "2", "--mode", "fast"], "--mode must be one of"),
                          (["--reach", "2", "--sweep", "k=-1"], "'k' must be > 0"),
                          (["--reach", "2", "--sweep", "kk=1"], "unknown planner parameter")]:
        p = subprocess.run([sys.executable, script, *args, "--json", str(tmp_path / "x.jsonl")],
                           capture_output=True, text=True, timeout=120)
        assert p.returncode == 2, (args, p.stderr)
        assert message in p.stderr, (args, p.stderr)
