#!/usr/bin/env python3
"""A fake tracker: streams an obstacle's pose at 100 Hz along a line across the arm, as a
motion-capture system feeding a real obstacle would, and prints the arm's clearance to it and
the haptic feedback vector. Against `tendril serve` (docs/INTERFACE.md):

    tendril serve --scenario a1-moving-obstacles &
    python3 clients/python/examples/fake_tracker.py --obstacle-id 0 --speed 0.01
"""

import argparse
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from tendril_client import TendrilClient  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, default=5560)
    ap.add_argument("--obstacle-id", type=int, default=0,
                    help="the stable id of the obstacle to move (the state's obstacle_ids)")
    ap.add_argument("--speed", type=float, default=0.01, help="m/s along +x")
    ap.add_argument("--offset", type=float, default=0.02, help="m beside the tip along +y")
    ap.add_argument("--span", type=float, default=0.08, help="m travelled, centred on the tip")
    a = ap.parse_args()
    with TendrilClient(a.host, a.port) as arm:
        first = arm.next_state(timeout=3)
        if first is None:
            sys.exit("no state from %s:%d" % (a.host, a.port))
        tx, ty, tz = first["tip"]
        t0 = time.monotonic()
        closest = None
        next_print = 0
        while True:
            t = time.monotonic() - t0
            x = tx - a.span / 2 + a.speed * t
            if x > tx + a.span / 2:
                break
            arm.move_obstacle(obstacle_id=a.obstacle_id, center=[x, ty + a.offset, tz])
            s = arm.latest_state(timeout=0.1)
            if s is not None and s["min_clearance_m"] is not None:
                c = s["min_clearance_m"]
                closest = c if closest is None else min(closest, c)
                if t >= next_print:
                    f = s["feedback"]
                    print("t %5.1f s  clearance %5.1f mm  feedback (%+.2f, %+.2f, %+.2f)%s" % (
                        t, 1000 * c, f[0], f[1], f[2], "  HOLD" if s["holding"] else ""))
                    next_print += 1
            time.sleep(0.01)
        if closest is not None:
            print("closest approach %.1f mm" % (1000 * closest))


if __name__ == "__main__":
    main()
