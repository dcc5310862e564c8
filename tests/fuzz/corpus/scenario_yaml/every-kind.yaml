name: kinds
robot: paper-sim
sim: {dt: 0.001, duration: 1.0}
target: {at_tip: true}
obstacles:
  - {center: [0.1, 0, 0.2], radius: 0.01, velocity: [0.01, 0, 0]}
  - {box: {size: [0.1, 0.2, 0.3]}, pose: [0, 0, 0.5, 0.1, 0.2, 0.3], velocity: [0.01, 0, 0]}
  - {capsule: {a: [0, 0, 0], b: [0, 0, 0.1], radius: 0.02}}
  - {mesh: assets/environment_cell.obj, scale: 0.1, pose: [0.1, 0.2, 0.3, 0, 0, 1.5]}
  - {points: assets/cloud-10k.xyz, radius: 0.003}
  - {points: [[1, 2, 3], [4, 5, 6]], radius: 0.002}
