#!/usr/bin/env python3
"""Least-squares fit of the planner cycle's CPU time against (PSP, obstacle) pairs.

Usage: tendril_benchmarks --benchmark_filter=Sweep --benchmark_format=json > sweep.json
       scripts/bench_fit.py sweep.json
Fits t = a + b * N + c * pairs + d * obstacles (pairs = N * psp_per_segment * obstacles:
the fixed PSPs; obstacles: the closest-point searches of the whole-body mode, one per segment
in reach of an obstacle, about one per obstacle in this sweep) per mode; prints
the coefficients, R^2 and the largest relative residual, plus the whole sweep as a table.
"""
import json
import re
import sys


def solve(rows, cols):
    # Normal equations of a small least-squares problem (no numpy needed).
    n = len(cols[0])
    ata = [[sum(r[i] * r[j] for r in rows) for j in range(n)] for i in range(n)]
    atb = [sum(r[i] * y for r, y in zip(rows, cols[1])) for i in range(n)]
    for i in range(n):  # Gauss-Jordan
        p = ata[i][i]
        for j in range(n):
            ata[i][j] /= p
        atb[i] /= p
        for k in range(n):
            if k != i:
                f = ata[k][i]
                for j in range(n):
                    ata[k][j] -= f * ata[i][j]
                atb[k] -= f * atb[i]
    return atb


def main():
    data = json.load(open(sys.argv[1]))
    points = {0: [], 1: []}
    for b in data["benchmarks"]:
        m = re.search(r"N:(\d+)/psp:(\d+)/obst:(\d+)/wholebody:(\d+)", b["name"])
        if not m:
            continue
        n, psp, obst, wb = map(int, m.groups())
        us = b["cpu_time"] / 1000.0 if b.get("time_unit", "ns") == "ns" else b["cpu_time"]
        points[wb].append((n, psp, obst, n * psp * obst, us))
    for wb, pts in points.items():
        if not pts:
            continue
        rows = [(1.0, p[0], p[3], p[2]) for p in pts]
        ys = [p[4] for p in pts]
        a, bn, c, dn = solve(rows, (rows[0], ys))
        pred = [a + bn * r[1] + c * r[2] + dn * r[3] for r in rows]
        mean = sum(ys) / len(ys)
        ss_res = sum((y - f) ** 2 for y, f in zip(ys, pred))
        ss_tot = sum((y - mean) ** 2 for y in ys)
        worst = max(abs(y - f) / y for y, f in zip(ys, pred))
        mode = "whole-body" if wb else "paper"
        print(f"{mode}: t = {a:.2f} us + {bn:.3f} us * N + {c * 1000:.2f} ns * pairs + "
              f"{dn * 1000:.1f} ns * obstacles   "
              f"R^2 = {1 - ss_res / ss_tot:.4f}, worst relative residual {worst:.0%}")
    print("\n| N | PSPs/seg | obstacles | paper us | whole-body us |\n|---|---|---|---|---|")
    whole = {(p[0], p[1], p[2]): p[4] for p in points[1]}
    for p in sorted(points[0]):
        w = whole.get((p[0], p[1], p[2]))
        print(f"| {p[0]} | {p[1]} | {p[2]} | {p[4]:.2f} | {w:.2f} |" if w else "")


if __name__ == "__main__":
    main()
