# The paper's simulation arm exactly as Table I prints it: L = 0.012 m (a stubby segment; the
# limit-field gain 2 sigma / (zeta L)^2 is about 6,430 1/s).
name: paper-table1
segments:
  - {tendon_radius: 0.0134, length: 0.012, max_strain: 0.3, tendon_offset: 0.0, body_radius: 0.0134}
  - {tendon_radius: 0.0134, length: 0.012, max_strain: 0.3, tendon_offset: 0.0, body_radius: 0.0134}
  - {tendon_radius: 0.0134, length: 0.012, max_strain: 0.3, tendon_offset: 0.0, body_radius: 0.0134}
base:
  pose: [0, 0, 0, 0, 0, 0]
  locked: []
limits:
  tendon_speed: 0.002
  base_linear_speed: 0.05
  base_angular_speed: 0.5
