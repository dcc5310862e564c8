# Scenario files (docs/CONVENTIONS.md, Scenario and robot files) and the live world.
tendril_layer(tendril_world STATIC DEPS tendril_planner)
