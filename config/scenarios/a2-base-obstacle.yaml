# Paper Fig. 4 (simulation A): one obstacle passes the bottom segment; the movable base gives
# way while the tip stays on its target.
name: a2-base-obstacle
description: An obstacle sweeps past the bottom segment; the base moves, the tip holds.
robot: paper-sim
planner: {preset: paper, method: pf, k: 5.0, eta: 3.0e-7, rho0: 0.025, sigma: 0.04167, mu: 2.5, psp_per_segment: 3,
          distance_from: backbone, psp_mode: fixed, escape: none}
sim: {dt: 0.001, duration: 20.0, seed: 1}
initial:
  base: [0, 0, 0, 0, 0, 0]
  tendons: [[0.11895, 0.12035, 0.1207], [0.12, 0.11951, 0.12049], [0.11965, 0.12021, 0.12014]]
target: {at_tip: true}
obstacles:
  # moves along +y past segment 1 at mid-height, 20 mm (centre to backbone) at t = 10 s
  - {center: [0.022, -0.10, 0.06], radius: 0.01, velocity: [0.0, 0.01, 0.0]}
