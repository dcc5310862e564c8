# Kinematics, a Simulation or a recorded cycle -> the renderer's plain-data Scene, and the
# metrics panels drawn on top of it.
tendril_layer(tendril_scene STATIC DEPS tendril_record tendril_platform)
