# Paper Fig. 6 (experiment): the single-segment prototype, PSP at the tip only, the target on a
# straight line, one static obstacle (radius 0.01 m) near the path; the experiment's gains
# k = 0.1 and eta = 2e-9. sigma is Table I's 0.04167 / 100: against k = 0.1 Table I's sigma
# holds the tendons at L and the tip 6 cm off the line (the paper does not print the sigma of
# its experiment).
name: e-prototype-line
description: The prototype's tip follows a straight line past an obstacle marked by a coil.
robot: prototype
planner: {preset: paper, method: pf, k: 0.1, eta: 2.0e-9, rho0: 0.025, sigma: 0.0004, mu: 2.5, psp_per_segment: 1,
          distance_from: backbone, psp_mode: fixed, escape: none}
sim: {dt: 0.001, duration: 90.0, seed: 1}
initial:
  base: [0, 0, 0, 0, 0, 0]
  tendons: [[0.11179, 0.12216, 0.12605]]   # bent toward phi = 0.27 rad, kappa = 5.3
target: {at_tip: true, line_to: [0.0347, -0.0563, 0.1075], speed: 0.001}
obstacles:
  - {center: [0.052, -0.012, 0.1075], radius: 0.01}
