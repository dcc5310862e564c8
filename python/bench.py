#!/usr/bin/env python3
"""Benchmarks of the Python module (docs/PYTHON.md, Performance); figures, not tests.

  PYTHONPATH=build/release/python python3 python/bench.py [--tendril build/release/app/tendril]

fk per call, fk_many throughput (one core), Simulation.step(1000) against the same cycles in
C++ (`tendril run`: the difference of an 11 s and a 1 s run, so that loading and start-up
cancel), and read_recording of a 20,000-cycle recording. Each figure is the best of several
repeats, as CPU time of the process (of the child for `tendril run`) and as wall time: on a
loaded machine the wall time measures the load, the CPU time the code. The machine's load is
printed with them.
"""
import argparse
import os
import resource
import subprocess
import tempfile
import time

import numpy as np

import tendril

SCENARIO = "a1-moving-obstacles"


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def best(fn, repeats):
    """(CPU seconds, wall seconds) of fn, the best of `repeats`, its children's CPU included."""
    cpu, wall = [], []
    for _ in range(repeats):
        c0, k0, w0 = time.process_time(), children_cpu(), time.perf_counter()
        fn()
        wall.append(time.perf_counter() - w0)
        cpu.append(time.process_time() - c0 + children_cpu() - k0)
    return min(cpu), min(wall)


def cli_run(binary, duration):
    subprocess.run([binary, "run", "--scenario", SCENARIO, "--duration", str(duration)],
                   check=True, capture_output=True, timeout=600)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--tendril", default=os.path.join(here, "..", "build", "release", "app",
                                                     "tendril"))
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args()
    print("load average before: %.2f %.2f %.2f" % os.getloadavg())

    robot = tendril.Robot.load("paper-sim")
    q = tendril.Scenario.load(SCENARIO).initial_q
    n = 200000

    def calls():
        for _ in range(n):
            tendril.fk(robot, q)
    cpu, wall = best(calls, args.repeats)
    print("fk: %.2f us per call CPU (%.2f us wall; 3-segment arm, numpy q)" %
          (cpu / n * 1e6, wall / n * 1e6))

    rng = np.random.default_rng(1)
    lo, hi = robot.bounds()
    lo, hi = np.where(np.isfinite(lo), lo, -0.1), np.where(np.isfinite(hi), hi, 0.1)
    Q = rng.uniform(lo, hi, size=(1000000, robot.dof))
    cpu, wall = best(lambda: tendril.fk_many(robot, Q), args.repeats)
    print("fk_many: %.2f million configurations per second CPU (%.2f wall; one thread)" %
          (len(Q) / cpu / 1e6, len(Q) / wall / 1e6))

    sims = []

    def python_steps():
        sims[-1].step(10000)
    py_cpu, py_wall = [], []
    for _ in range(args.repeats):
        sims.append(tendril.Simulation(tendril.Scenario.load(SCENARIO)))
        sims[-1].step(1000)  # the first second, as in the C++ runs' difference
        c, w = best(python_steps, 1)
        py_cpu.append(c / 10)
        py_wall.append(w / 10)
    long_cpu, long_wall = best(lambda: cli_run(args.tendril, 11), args.repeats)
    short_cpu, short_wall = best(lambda: cli_run(args.tendril, 1), args.repeats)
    cpp_cpu, cpp_wall = (long_cpu - short_cpu) / 10, (long_wall - short_wall) / 10
    print("Simulation.step(1000): %.1f ms CPU (%.1f wall); the same cycles in C++ (tendril run): "
          "%.1f ms CPU (%.1f wall): %+.1f %% CPU" %
          (min(py_cpu) * 1e3, min(py_wall) * 1e3, cpp_cpu * 1e3, cpp_wall * 1e3,
           100 * (min(py_cpu) - cpp_cpu) / cpp_cpu))

    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "a1.tendrilrec")
        subprocess.run([args.tendril, "run", "--scenario", SCENARIO, "--record", path],
                       check=True, capture_output=True, timeout=600)
        cycles = len(tendril.read_recording(path)["t"])
        cpu, wall = best(lambda: tendril.read_recording(path), args.repeats)
        print("read_recording: %.3f s CPU (%.3f wall) for %d cycles (%.1f MB)" %
              (cpu, wall, cycles, os.path.getsize(path) / 1e6))
    print("load average after: %.2f %.2f %.2f" % os.getloadavg())


if __name__ == "__main__":
    main()
