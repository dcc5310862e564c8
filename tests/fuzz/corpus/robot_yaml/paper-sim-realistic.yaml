name: paper-sim-realistic
segments:
  - {tendon_radius: 0.0134, length: 0.12, max_strain: 0.3, tendon_offset: 0.0, body_radius: 0.0134}
  - {tendon_radius: 0.0134, length: 0.12, max_strain: 0.3, tendon_offset: 0.0, body_radius: 0.0134}
  - {tendon_radius: 0.0134, length: 0.12, max_strain: 0.3, tendon_offset: 0.0, body_radius: 0.0134}
base:
  pose: [0, 0, 0, 0, 0, 0]
  locked: []
limits:
  tendon_speed: 0.02
  base_linear_speed: 0.05
  base_angular_speed: 0.5
plant_model:
  tendon_stiffness: 10000
  pretension: 5
  slack: 0.00015
  backlash: 0.00015
  bending_stiffness: 0.05
  mass_per_length: 0.03
  tracker_axis_noise: 0.0
estimation: {homing_tolerance: 0.005, max_offset: 0.006, mismatch_time: 0.5}
