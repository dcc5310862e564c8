# Teleoperation logic: device samples to target motion (docs/TELEOP.md). No devices, no GL.
tendril_layer(tendril_teleop STATIC DEPS tendril_model)
