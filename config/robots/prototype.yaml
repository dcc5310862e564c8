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
# Three EPOS4 on one USB-serial line (MAXON SERIAL V2), 128:1 gearboxes (docs/DEVICES.md).
drives:
  gear_ratio: 128
  pulley_radius: 0.005
  counts_per_turn: 2048
  node_ids: [1, 2, 3]
  baud: 115200
  max_accel: 0.2
  reply_timeout: 0.02
# NDI Aurora: tip coil (first enabled handle) and obstacle coil (second). The field generator
# origin is 5 cm below the arm base; to_base maps tracker coordinates into the world frame.
tracker:
  baud: 115200
  to_base: {translation: [0.0, 0.0, -0.05], rpy: [0.0, 0.0, 0.0]}
  tip_tool: 0
  obstacle_tool: 1
  obstacle_radius: 0.01
  max_frame_age: 0.08
  max_rms_mm: 2.0
  max_jump: 0.03
