# Whole-body mode on A1's arm: distances from the arm's surface, the closest point of
# every segment as an extra PSP, slowing near contact, and the global guide's path to follow
# (README, Global guide: the guided whole-body mode of the reach benchmark, with the limit field
# in the null space of the tip task below 80 % strain, and no circulation: a stall replans).
# An obstacle first crosses the middle segment between two fixed PSPs (in the paper's mode it
# reaches the arm's surface there); then the target moves to a point straight behind a second,
# static obstacle, along a line through it: from 14 s to 20 s it is inside that obstacle or too
# near it for the arm's tip ("no path: target inside obstacle 2"), and the arm waits in front
# of it; then the guide plans around.
name: wholebody-demo
description: Whole-body safety - an obstacle between PSPs, then a target behind an obstacle.
robot: paper-sim
planner: {preset: paper, method: pf, k: 5.0, eta: 3.0e-7, rho0: 0.025, sigma: 0.04167, mu: 0.25, psp_per_segment: 3,
          distance_from: surface, psp_mode: closest, slowdown: {clearance: 0.02, min_scale: 0.1},
          escape: none, escape_speed: 0.01, limit_nullspace_below: 0.8, guide: global}
sim: {dt: 0.001, duration: 40.0, seed: 1}
initial:
  base: [0, 0, 0, 0, 0, 0]
  tendons: [[0.11895, 0.12035, 0.1207], [0.12, 0.11951, 0.12049], [0.11965, 0.12021, 0.12014]]
# from the initial tip (0.0250, 0.0119, 0.3587) to 9 cm along +x, from t = 12 s at 1 cm/s
target: {at_tip: true, line_to: [0.1150, 0.0119, 0.3587], speed: 0.01, start_time: 12.0}
obstacles:
  # crosses along +y at the middle of segment 2 (between its PSPs at xi = 1/3 and 2/3), its
  # centre 16 mm from the backbone at t = 6 s
  - {center: [0.0254, -0.0569, 0.1797], radius: 0.01, velocity: [0.0, 0.01, 0.0]}
  # static, on the target's line halfway
  - {center: [0.0700, 0.0119, 0.3587], radius: 0.01}
