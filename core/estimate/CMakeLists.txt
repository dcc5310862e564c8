# Knowing where the arm really is: homing from the tracked tip and the backbone observer
# (docs/USER_GUIDE.md, Homing and the backbone observer).
tendril_layer(tendril_estimate STATIC DEPS tendril_loop)
