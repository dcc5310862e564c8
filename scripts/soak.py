#!/usr/bin/env python3
"""Soak benchmark of the GUI (docs/PERFORMANCE.md, Soak): not part of the test suite.

Runs `tendril gui` under Xvfb for --minutes with a recording on, drags an obstacle with real X
events (xdotool) every --drag-every seconds, and samples every --sample seconds the process's
resident memory, the planner's overruns and loops, and the recording's size. At the end it quits
the app with Ctrl+Q, checks that the recording loads (`tendril replay --info`) and prints a
summary: RSS growth after the first minute, overruns per minute in the first and the last fifth,
bytes recorded per minute. Exit code 0 when the RSS growth after the first minute is at most
--max-rss-growth-mb and the app exited cleanly, 1 otherwise.

Usage: scripts/soak.py [--minutes 30] [--scenario S] [--out DIR]
Needs Xvfb and xdotool (Debian: xvfb, xdotool), as the GUI end-to-end tests do.
"""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


# a1-moving-obstacles' arm and target, its two spheres where they pass the arm, standing still.
SOAK_SCENARIO = """name: soak
description: the soak benchmark's scene (scripts/soak.py)
robot: paper-sim
planner: {preset: paper, method: pf, k: 5.0, eta: 3.0e-7, rho0: 0.025, sigma: 0.04167, mu: 2.5,
          psp_per_segment: 3, distance_from: backbone, psp_mode: fixed, escape: none}
sim: {dt: 0.001, duration: 20.0, seed: 1}
initial:
  base: [0, 0, 0, 0, 0, 0]
  tendons: [[0.11895, 0.12035, 0.1207], [0.12, 0.11951, 0.12049], [0.11965, 0.12021, 0.12014]]
target: {at_tip: true}
obstacles:
  - {center: [-0.025, 0.0319, 0.3587], radius: 0.01}
  - {center: [0.047, 0.0619, 0.335], radius: 0.01}
"""


def free_display():
    for n in range(140, 200):
        if not os.path.exists("/tmp/.X11-unix/X%d" % n) and not os.path.exists("/tmp/.X%d-lock" % n):
            return ":%d" % n
    raise SystemExit("soak: no free X display in :140..:199")


def read_state(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def rss_kb(pid):
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return -1


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=30)
    ap.add_argument("--scenario", default="",
                    help="scenario name or file (default: a1's arm and target with its two spheres "
                         "held still, so that the drags keep them in view for the whole run)")
    ap.add_argument("--drag-every", type=float, default=5.0, help="seconds between drags")
    ap.add_argument("--sample", type=float, default=10.0, help="seconds between samples")
    ap.add_argument("--out", default="", help="folder for the recording and samples (kept)")
    ap.add_argument("--tendril", default=os.path.join(ROOT, "build/release/app/tendril"))
    ap.add_argument("--max-rss-growth-mb", type=float, default=1.0)
    a = ap.parse_args()
    if not (0.1 <= a.minutes <= 24 * 60):
        raise SystemExit("soak: --minutes must be in [0.1, 1440]")
    for tool in ("Xvfb", "xdotool"):
        if not shutil.which(tool):
            raise SystemExit("soak: %s is not installed (Debian package %s)" % (tool, tool.lower()))
    if not os.access(a.tendril, os.X_OK):
        raise SystemExit("soak: %s is not built (scripts/build.sh build/release)" % a.tendril)
    out = a.out or tempfile.mkdtemp(prefix="tendril-soak-")
    os.makedirs(out, exist_ok=True)
    if not a.scenario:
        a.scenario = os.path.join(out, "soak.yaml")
        with open(a.scenario, "w") as f:
            f.write(SOAK_SCENARIO)
    display = free_display()
    env = dict(os.environ, DISPLAY=display, XDG_CONFIG_HOME=out)
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "1280x800x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    app = None
    try:
        for _ in range(100):
            if os.path.exists("/tmp/.X11-unix/X" + display[1:]):
                break
            time.sleep(0.1)
        state = os.path.join(out, "state.json")
        rec = os.path.join(out, "soak.trec")
        log = open(os.path.join(out, "app.log"), "w")
        app = subprocess.Popen([a.tendril, "gui", "--scenario", a.scenario, "--record", rec,
                                "--dump-state", state, "--size", "1280x800"],
                               env=env, stdout=log, stderr=subprocess.STDOUT)
        t_start = time.time()
        while read_state(state) is None:
            if app.poll() is not None or time.time() - t_start > 60:
                raise SystemExit("soak: the app did not start; see %s/app.log" % out)
            time.sleep(0.2)

        def xdo(*args):
            return subprocess.run(["xdotool"] + list(args), env=env, capture_output=True,
                                  text=True).stdout.strip()

        win = xdo("search", "--sync", "--name", "Tendril").splitlines()[0]
        xdo("windowfocus", "--sync", win)
        samples, drags, missed = [], 0, 0
        t0 = time.time()
        next_drag, next_sample = t0 + 2, t0
        end = t0 + a.minutes * 60
        while time.time() < end:
            now = time.time()
            if app.poll() is not None:
                raise SystemExit("soak: the app exited (code %s) after %.0f s; see %s/app.log"
                                 % (app.returncode, now - t0, out))
            if now >= next_sample:
                s = read_state(state) or {}
                p = s.get("planner", {})
                samples.append({"t_s": round(now - t0, 1), "rss_kb": rss_kb(app.pid),
                                "overruns": p.get("overruns", -1), "loops": p.get("loops", -1),
                                "period_error_p99_us": p.get("period_error_p99_us", -1),
                                "recording_bytes": os.path.getsize(rec) if os.path.exists(rec) else 0,
                                "drags": drags})
                next_sample += a.sample
            if now >= next_drag:
                s = read_state(state) or {}
                obstacles = [o for o in s.get("obstacles", []) if o.get("pixel")]
                if obstacles:
                    o = obstacles[drags % len(obstacles)]
                    x, y = o["pixel"]
                    # Each obstacle back and forth: out on its odd drags, back on its even ones.
                    out_and_back = (drags // len(obstacles)) % 2 == 0
                    dx, dy = (40, 20) if out_and_back else (-40, -20)
                    if 420 < x < 900 and 80 < y < 560:  # clear of the panels
                        xdo("mousemove", "--window", win, str(int(x)), str(int(y)))
                        time.sleep(0.2)
                        xdo("mousedown", "1")
                        for i in range(1, 9):
                            xdo("mousemove", "--window", win, str(int(x + dx * i / 8)),
                                str(int(y + dy * i / 8)))
                            time.sleep(0.05)
                        xdo("mouseup", "1")
                        drags += 1
                    else:
                        missed += 1
                next_drag += a.drag_every
            time.sleep(0.05)
        xdo("key", "--window", win, "ctrl+q")
        try:
            code = app.wait(timeout=60)
        except subprocess.TimeoutExpired:
            app.kill()
            code = -1
        app = None
        info = subprocess.run([a.tendril, "replay", rec, "--info"], capture_output=True, text=True)
    finally:
        if app is not None:
            app.send_signal(signal.SIGINT)
            try:
                app.wait(timeout=20)
            except subprocess.TimeoutExpired:
                app.kill()
        xvfb.terminate()
        xvfb.wait()

    with open(os.path.join(out, "samples.jsonl"), "w") as f:
        for s in samples:
            f.write(json.dumps(s) + "\n")
    after_minute = [s for s in samples if s["t_s"] >= 60] or samples
    growth_mb = (samples[-1]["rss_kb"] - after_minute[0]["rss_kb"]) / 1024.0
    fifth = max(1, len(samples) // 5)

    def per_minute(part, key):
        dt = (part[-1]["t_s"] - part[0]["t_s"]) / 60.0
        return (part[-1][key] - part[0][key]) / dt if dt > 0 else 0.0

    first, last = samples[:fifth + 1], samples[-fifth - 1:]
    summary = {
        "minutes": a.minutes, "scenario": a.scenario, "drags": drags, "drags_skipped": missed,
        "rss_mb_at_1_min": round(after_minute[0]["rss_kb"] / 1024.0, 2),
        "rss_mb_at_end": round(samples[-1]["rss_kb"] / 1024.0, 2),
        "rss_growth_after_1_min_mb": round(growth_mb, 2),
        "overruns_per_min_first_fifth": round(per_minute(first, "overruns"), 2),
        "overruns_per_min_last_fifth": round(per_minute(last, "overruns"), 2),
        "period_error_p99_us_end": samples[-1]["period_error_p99_us"],
        "recording_mb": round(samples[-1]["recording_bytes"] / 1e6, 2),
        "recording_mb_per_hour": round(per_minute(samples, "recording_bytes") * 60 / 1e6, 1),
        "exit_code": code, "recording_loads": info.returncode == 0, "out": out,
    }
    print(json.dumps(summary, indent=2))
    ok = code == 0 and info.returncode == 0 and growth_mb <= a.max_rss_growth_mb
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
