# The paper's single-segment tendon-driven prototype (Section V), base fixed to the table.
name: prototype
segments:
  - {tendon_radius: 0.0134, length: 0.12, max_strain: 0.3, tendon_offset: 0.0, body_radius: 0.0134}
base:
  pose: [0, 0, 0, 0, 0, 0]
  locked: all
limits:
  tendon_speed: 0.01
  base_linear_speed: 0.05
  base_angular_speed: 0.5
