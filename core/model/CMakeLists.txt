# The robot file and constant-curvature kinematics (docs/CONVENTIONS.md, Kinematics).
tendril_layer(tendril_model STATIC DEPS tendril_base)
tendril_source_dir(robot_model.cc)
