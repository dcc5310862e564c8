# paper-sim with a plant that is not the planner's model (selects RealisticPlant for `sim`).
# The paper's three-segment simulation arm (Table I) on a movable 6-DOF base, with L = 0.12 m,
# the reading of Table I that fits the workspace of Fig. 6 (docs/CONVENTIONS.md, Planner).
name: paper-sim-realistic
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
# How this arm differs from the constant-curvature model (README.md, "A plant that is not the
# model"): tendons of EA 10 kN (a 0.5 mm aramid or Dyneema braid) at 5 N pretension with 0.15 mm
# slack and 0.15 mm friction play each, and a backbone of EI 0.05 N m^2 (a 2 mm nitinol rod
# with spacer disks) weighing 0.03 kg/m.
plant_model:
  tendon_stiffness: 10000    # EA [N]
  pretension: 5              # [N]
  slack: 0.00015             # dead band half-width [m]
  backlash: 0.00015          # friction play half-width [m]
  bending_stiffness: 0.05    # EI [N m^2]
  mass_per_length: 0.03      # [kg/m]
  tracker_axis_noise: 0.0    # [rad]
