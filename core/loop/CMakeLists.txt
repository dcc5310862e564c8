# The plant interface, the simulated plant, a Simulation (world -> plant -> plan -> command) and
# its run metrics.
tendril_layer(tendril_loop STATIC DEPS tendril_world)
