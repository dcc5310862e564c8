# Paper Fig. 3 (simulation A): a static target at the initial tip position and two obstacles
# moving at constant velocity in the XY plane near the tip. The arm dodges them and returns.
name: a1-moving-obstacles
description: Two obstacles cross near the tip of the three-segment arm; the target is static.
robot: paper-sim
planner: {preset: paper, method: pf, k: 5.0, eta: 3.0e-7, rho0: 0.025, sigma: 0.04167, mu: 2.5, psp_per_segment: 3,
          distance_from: backbone, psp_mode: fixed, escape: none}
sim: {dt: 0.001, duration: 20.0, seed: 1}
initial:
  base: [0, 0, 0, 0, 0, 0]
  tendons: [[0.11895, 0.12035, 0.1207], [0.12, 0.11951, 0.12049], [0.11965, 0.12021, 0.12014]]
target: {at_tip: true}   # the tip starts on the target: (0.0250, 0.0119, 0.3587)
obstacles:
  # passes 20 mm beside the tip (centre to backbone) at t = 8 s, moving along +x
  - {center: [-0.055, 0.0319, 0.3587], radius: 0.01, velocity: [0.01, 0.0, 0.0]}
  # crosses along -y past the upper part of segment 3, 22 mm from the backbone at t = 12 s
  - {center: [0.047, 0.1019, 0.335], radius: 0.01, velocity: [0.0, -0.0075, 0.0]}
