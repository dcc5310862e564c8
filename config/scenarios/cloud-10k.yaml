# Whole-body mode on A1's arm beside a 10,000-point cloud (assets/cloud-10k.xyz, points of
# radius 2 mm): a back wall and a floor far from the arm, and 50 points 30-36 mm from the
# backbone of segment 2, within rho0 of its surface. The target moves 3 cm along +x. The
# broad phase looks at the 50 points, not the 10,000 (docs/ARCHITECTURE.md, Distances).
name: cloud-10k
description: Whole-body - a 10,000-point cloud, 50 points near the arm; the target moves 3 cm.
robot: paper-sim
planner: {preset: paper, method: pf, k: 5.0, eta: 3.0e-7, rho0: 0.025, sigma: 0.04167, mu: 0.25, psp_per_segment: 3,
          distance_from: surface, psp_mode: closest, slowdown: {clearance: 0.02, min_scale: 0.1},
          escape: circulate, escape_speed: 0.01}
sim: {dt: 0.001, duration: 6.0, seed: 1}
initial:
  base: [0, 0, 0, 0, 0, 0]
  tendons: [[0.11895, 0.12035, 0.1207], [0.12, 0.11951, 0.12049], [0.11965, 0.12021, 0.12014]]
target: {at_tip: true, line_to: [0.0550, 0.0119, 0.3587], speed: 0.01, start_time: 1.0}
obstacles:
  - {points: ../../assets/cloud-10k.xyz, radius: 0.002}
