# The paper's three-segment simulation arm (Table I) on a movable 6-DOF base, with L = 0.12 m,
# the reading of Table I that fits the workspace of Fig. 6 (docs/CONVENTIONS.md, Planner).
name: paper-sim
segments:
  - {tendon_radius: 0.0134, length: 0.12, max_strain: 0.3, tendon_offset: 0.0, body_radius: 0.0134}
  - {tendon_radius: 0.0134, length: 0.12, max_strain: 0.3, tendon_offset: 0.0, body_radius: 0.0134}
  - {tendon_radius: 0.0134, length: 0.12, max_strain: 0.3, tendon_offset: 0.0, body_radius: 0.0134}
base:
  pose: [0, 0, 0, 0, 0, 0]
  locked: []
limits:
  tendon_speed: 0.02        # m/s
  base_linear_speed: 0.05   # m/s
  base_angular_speed: 0.5   # rad/s
