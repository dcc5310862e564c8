# Whole-body mode on A1's arm reaching into a tube: the tube (assets/tube.obj, 21,000
# triangles, inner radius 45 mm) stands upright with its mouth 11 mm above the initial tip;
# the target moves 6 cm up its axis. Distances to the tube are exact (the GeometryScene).
name: tube-reach
description: Whole-body - the tip reaches 6 cm into a tube mesh without touching its wall.
robot: paper-sim
planner: {preset: paper, method: pf, k: 5.0, eta: 3.0e-7, rho0: 0.025, sigma: 0.04167, mu: 0.25, psp_per_segment: 3,
          distance_from: surface, psp_mode: closest, slowdown: {clearance: 0.02, min_scale: 0.1},
          escape: circulate, escape_speed: 0.01}
sim: {dt: 0.001, duration: 12.0, seed: 1}
initial:
  base: [0, 0, 0, 0, 0, 0]
  tendons: [[0.11895, 0.12035, 0.1207], [0.12, 0.11951, 0.12049], [0.11965, 0.12021, 0.12014]]
# from the initial tip (0.0250, 0.0119, 0.3587) up the tube's axis, from t = 1 s at 1 cm/s
target: {at_tip: true, line_to: [0.0250, 0.0119, 0.4300], speed: 0.01, start_time: 1.0}
obstacles:
  - {mesh: ../../assets/tube.obj, scale: 1.0, pose: [0.0250, 0.0119, 0.3700, 0, 0, 0]}
