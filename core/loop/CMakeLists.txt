# The plant interface, the simulated plant, a Simulation (world -> plant -> plan -> command) and
# its run metrics, and the global guide in the loop.
tendril_layer(tendril_loop STATIC DEPS tendril_world tendril_guide)
