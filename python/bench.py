#!/usr/bin/env python3
"""Benchmarks of the Python module (docs/PYTHON.md, Performance); figures, not tests.

  PYTHONPATH=build/release/python python3 python/bench.py [--tendril build/release/app/tendril]

fk per call, fk_many throughput (one core), Simulation.step(1000) against the same cycles in
C++ (`tendril run`: the difference of an 11 s and a 1 s run, so that loading and start-up
cancel), and read_recording of a 20,000-cycle recording. Each figure is the best of several
repeats; the machine's load is printed with them.
"""
import argparse
import os
import subprocess
import tempfile
import time
import timeit

import numpy as np

import tendril

SCENARIO = "a1-moving-obstacles"


def best(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def cli_seconds(binary, duration, repeats, extra=()):
    def run():
        subprocess.run([binary, "run", "--scenario", SCENARIO, "--duration", str(duration),
                        *extra], check=True, capture_output=True, timeout=600)
    return best(run, repeats)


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
    per_call = min(timeit.repeat(lambda: tendril.fk(robot, q), number=n, repeat=args.repeats)) / n
    print("fk: %.2f us per call (3-segment arm, numpy q)" % (per_call * 1e6))

    rng = np.random.default_rng(1)
    lo, hi = robot.bounds()
    lo, hi = np.where(np.isfinite(lo), lo, -0.1), np.where(np.isfinite(hi), hi, 0.1)
    Q = rng.uniform(lo, hi, size=(1000000, robot.dof))
    t = best(lambda: tendril.fk_many(robot, Q), args.repeats)
    print("fk_many: %.2f million configurations per second (one core)" % (len(Q) / t / 1e6))

    def steps():
        sim = tendril.Simulation(tendril.Scenario.load(SCENARIO))
        sim.step(1000)  # warm: the first second, as in the C++ run's difference
        t0 = time.perf_counter()
        sim.step(10000)
        return (time.perf_counter() - t0) / 10
    py = min(steps() for _ in range(args.repeats))
    cpp = (cli_seconds(args.tendril, 11, args.repeats) - cli_seconds(args.tendril, 1,
                                                                     args.repeats)) / 10
    print("Simulation.step(1000): %.1f ms; the same cycles in C++ (tendril run): %.1f ms "
          "(%+.1f %%)" % (py * 1e3, cpp * 1e3, 100 * (py - cpp) / cpp))

    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "a1.tendrilrec")
        subprocess.run([args.tendril, "run", "--scenario", SCENARIO, "--record", path],
                       check=True, capture_output=True, timeout=600)
        cycles = len(tendril.read_recording(path)["t"])
        t = best(lambda: tendril.read_recording(path), args.repeats)
        print("read_recording: %.3f s for %d cycles (%.1f MB)" %
              (t, cycles, os.path.getsize(path) / 1e6))
    print("load average after: %.2f %.2f %.2f" % os.getloadavg())


if __name__ == "__main__":
    main()
