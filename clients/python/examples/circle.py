#!/usr/bin/env python3
"""Traces a circle with the target around the arm's tip, streaming set_target at 100 Hz, and
prints the tip error and clearance once a second. Against `tendril serve` (docs/INTERFACE.md):

    tendril serve --scenario a1-moving-obstacles &
    python3 clients/python/examples/circle.py --radius 0.02 --period 8 --duration 16
"""

import argparse
import math
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from tendril_client import TendrilClient  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, default=5560)
    ap.add_argument("--radius", type=float, default=0.02, help="m")
    ap.add_argument("--period", type=float, default=8.0, help="s per turn")
    ap.add_argument("--duration", type=float, default=16.0, help="s")
    a = ap.parse_args()
    with TendrilClient(a.host, a.port) as arm:
        first = arm.next_state(timeout=3)
        if first is None:
            sys.exit("no state from %s:%d" % (a.host, a.port))
        cx, cy, cz = first["tip"]
        t0 = time.monotonic()
        next_print = 0
        worst = 0.0
        while True:
            t = time.monotonic() - t0
            if t > a.duration:
                break
            ang = 2 * math.pi * t / a.period
            # the circle starts at the tip: centre one radius to -x
            arm.set_target([cx - a.radius + a.radius * math.cos(ang),
                            cy + a.radius * math.sin(ang), cz])
            s = arm.latest_state(timeout=0.1)
            if s is not None:
                worst = max(worst, s["tip_error_m"])
                if t >= next_print:
                    print("t %5.1f s  tip error %6.2f mm  clearance %s" % (
                        t, 1000 * s["tip_error_m"],
                        "none" if s["min_clearance_m"] is None
                        else "%.1f mm" % (1000 * s["min_clearance_m"])))
                    next_print += 1
            time.sleep(0.01)
        print("worst tip error %.2f mm" % (1000 * worst))


if __name__ == "__main__":
    main()
