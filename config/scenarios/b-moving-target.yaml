# Paper Fig. 5 (simulation B): two static obstacles near the straight path of a target moving
# at 0.001 m/s; the tendons approach their limits and the movable base takes over.
# mu is Table I's 2.5 1/m scaled by L_tableI / L = 0.1: w(x) weighs an absolute distance, and
# this arm is ten times the size of Table I's (with 2.5 the limit field holds the tip 6 cm
# behind the target; see the notes in README).
name: b-moving-target
description: The target moves 0.2 m along +x past two static obstacles.
robot: paper-sim
planner: {preset: paper, method: pf, k: 5.0, eta: 3.0e-7, rho0: 0.025, sigma: 0.04167, mu: 0.25, psp_per_segment: 3,
          distance_from: backbone, psp_mode: fixed, escape: none}
sim: {dt: 0.001, duration: 200.0, seed: 1}
initial:
  base: [0, 0, 0, 0, 0, 0]
  tendons: [[0.11895, 0.12035, 0.1207], [0.12, 0.11951, 0.12049], [0.11965, 0.12021, 0.12014]]
target: {at_tip: true, line_to: [0.2250, 0.0119, 0.3587], speed: 0.001}
obstacles:
  - {center: [0.080, 0.0419, 0.3587], radius: 0.01}   # 30 mm beside the path at x = 0.08
  - {center: [0.150, 0.0119, 0.3267], radius: 0.01}   # 32 mm below the path at x = 0.15
